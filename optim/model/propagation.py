"""Propagation of a hop between two relay nodes: free space, two-ray ground reflection,
air-to-ground, and the radio horizon.

Free space is the law of Friis [3] (computed by :func:`optim.model.link.free_space_path_loss_dB`);
two-ray ground reflection [4] applies between two antennas a few decimetres above the ground,
free space up to the crossover distance and the d^-4 law beyond; the air-to-ground model of
Al-Hourani et al. [2] (the path loss of Eq. 4 of the battery paper [1],
:mod:`optim.model.link`) applies when one node hovers at a height. A smooth earth with the
effective radius of the standard atmosphere [5] bounds every hop by the radio horizon. The
link budget that turns these losses into hop ranges is :mod:`optim.model.radio`, which
re-exports every name here.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eq. 4 (full entry in
   :mod:`optim.model.link`).
.. [2] Al-Hourani, Kandeepan, Lardner, Optimal LAP altitude for maximum coverage, 2014,
   :doi:`10.1109/LWC.2014.2342736`.
.. [3] Friis, A note on a simple transmission formula, 1946, :doi:`10.1109/JRPROC.1946.234568`.
.. [4] T. S. Rappaport, "Wireless Communications: Principles and Practice", 2nd ed.,
   Prentice Hall, 2002, ISBN 0-13-042232-0, section 4.6 (two-ray ground reflection model).
.. [5] ITU-R Recommendation P.834, "Effects of tropospheric refraction on radiowave
   propagation" (effective earth radius factor k = 4/3 of the standard atmosphere; an ITU
   recommendation, no DOI).
"""

from __future__ import annotations

import numpy as np

from optim.model.link import SPEED_OF_LIGHT, LinkParameters, air_to_ground_path_loss_dB, free_space_path_loss_dB

#: Mean earth radius [m].
EARTH_RADIUS = 6_371_000.0
#: Effective earth radius factor of the standard atmosphere ([5]) [-].
STANDARD_EARTH_FACTOR = 4.0 / 3.0
#: Path-loss models of a hop (see :func:`path_loss_dB`).
LINK_MODELS = ("free-space", "two-ray", "air-to-ground")


def _check_model(model):
    if model not in LINK_MODELS:
        from optim.errors import InputError

        raise InputError(f"link model '{model}': allowed: {'|'.join(LINK_MODELS)}")


def check_heights(**heights):
    """Raise InputError unless every height is finite and >= 0.

    Parameters
    ----------
    **heights : array_like
        Heights by the name the message uses [m].
    """
    from optim.errors import InputError

    for name, value in heights.items():
        arr = np.asarray(value, dtype=float)
        bad = ~np.isfinite(arr) | (arr < 0)
        if np.any(bad):
            first = arr[bad].flat[0] if arr.ndim else float(arr)
            raise InputError(f"{name}: got {first:g} m, allowed: a finite height >= 0 m")


def wavelength(frequency):
    """Carrier wavelength lambda = c / f.

    Parameters
    ----------
    frequency : array_like
        Carrier frequency f [Hz].

    Returns
    -------
    numpy.ndarray
        lambda [m].
    """
    return SPEED_OF_LIGHT / np.asarray(frequency, dtype=float)


def two_ray_crossover_distance(tx_height, rx_height, frequency):
    """Distance where the two-ray d^-4 law meets free space, d_c = 4 pi h_t h_r / lambda ([4], 4.6).

    Parameters
    ----------
    tx_height, rx_height : array_like
        Antenna heights above the ground h_t, h_r [m].
    frequency : array_like
        Carrier frequency f [Hz].

    Returns
    -------
    numpy.ndarray
        d_c [m].
    """
    return 4.0 * np.pi * np.asarray(tx_height, dtype=float) * np.asarray(rx_height, dtype=float) / wavelength(frequency)


def two_ray_path_loss_dB(distance, tx_height, rx_height, frequency):
    """Two-ray ground-reflection path loss, free space up to d_c and d^-4 beyond ([4], Eq. 4.52).

    Parameters
    ----------
    distance : array_like
        Ground distance d [m].
    tx_height, rx_height : array_like
        Antenna heights h_t, h_r [m].
    frequency : array_like
        Carrier frequency f [Hz].

    Returns
    -------
    numpy.ndarray
        PL, continuous at d_c = 4 pi h_t h_r / lambda [dB].

    Notes
    -----
    .. math:: PL = 40\\lg d - 20\\lg(h_t h_r) \\quad (d \\ge d_c), \\qquad
              PL = 20\\lg\\frac{4\\pi d}{\\lambda} \\quad (d < d_c)
    """
    d = np.asarray(distance, dtype=float)
    ht = np.asarray(tx_height, dtype=float)
    hr = np.asarray(rx_height, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        far = 40.0 * np.log10(d) - 20.0 * np.log10(ht * hr)
    near = free_space_path_loss_dB(d, frequency)
    return np.where(d >= two_ray_crossover_distance(ht, hr, frequency), far, near)


def two_ray_exact_path_loss_dB(distance, tx_height, rx_height, frequency, reflection_coefficient=-1.0):
    """Path loss of the exact two-ray field sum, direct plus ground-reflected ray ([4], Eq. 4.47).

    Parameters
    ----------
    distance, tx_height, rx_height, frequency : array_like
        As in :func:`two_ray_path_loss_dB`: d [m], h_t [m], h_r [m], f [Hz].
    reflection_coefficient : array_like
        Ground reflection coefficient Gamma; -1 for grazing incidence [-].

    Returns
    -------
    numpy.ndarray
        PL [dB].

    Notes
    -----
    .. math:: \\frac{P_r}{P_t} = \\left(\\frac{\\lambda}{4\\pi}\\right)^2
              \\left|\\frac{e^{-jkd_1}}{d_1} + \\Gamma\\frac{e^{-jkd_2}}{d_2}\\right|^2,\\quad
              d_{1,2} = \\sqrt{d^2 + (h_t \\mp h_r)^2}
    """
    d = np.asarray(distance, dtype=float)
    ht = np.asarray(tx_height, dtype=float)
    hr = np.asarray(rx_height, dtype=float)
    lam = wavelength(frequency)
    d1 = np.hypot(d, ht - hr)
    d2 = np.hypot(d, ht + hr)
    delta = 4.0 * ht * hr / (d1 + d2)  # d2 - d1 without cancellation
    field = (1.0 + np.asarray(reflection_coefficient, dtype=float) * (d1 / d2)
             * np.exp(-2j * np.pi * delta / lam)) / d1
    with np.errstate(divide="ignore"):
        return -20.0 * np.log10(lam / (4.0 * np.pi) * np.abs(field))


def radio_horizon(tx_height, rx_height, earth_radius_factor=STANDARD_EARTH_FACTOR, earth_radius=EARTH_RADIUS):
    """Line-of-sight distance between two antennas over a smooth earth ([5]).

    Parameters
    ----------
    tx_height, rx_height : array_like
        Antenna heights above the ground h_1, h_2 [m].
    earth_radius_factor : array_like
        k: 1 for the geometric earth, 4/3 for the standard refractive atmosphere [5] [-].
    earth_radius : float
        Earth radius R [m].

    Returns
    -------
    numpy.ndarray
        Sum of the two tangent lengths sqrt(2 k R h + h^2), about 4.12 (sqrt h1 + sqrt h2) km for
        k = 4/3 and heights in metres [m].

    Notes
    -----
    .. math:: d_h = \\sqrt{2kRh_1 + h_1^2} + \\sqrt{2kRh_2 + h_2^2}
              \\approx \\sqrt{2kRh_1} + \\sqrt{2kRh_2}
    """
    r = np.asarray(earth_radius_factor, dtype=float) * earth_radius
    h1 = np.asarray(tx_height, dtype=float)
    h2 = np.asarray(rx_height, dtype=float)
    return np.sqrt(2.0 * r * h1 + h1 ** 2) + np.sqrt(2.0 * r * h2 + h2 ** 2)


def air_to_ground_link_path_loss_dB(horizontal_distance, tx_height, rx_height, frequency, environment=None):
    """Air-to-ground path loss to a node at a horizontal distance ([2], Eq. 5; [1], Eq. 4).

    Parameters
    ----------
    horizontal_distance : array_like
        Ground distance r between the hovering node and the other node [m].
    tx_height : array_like
        Height of the hovering node H [m].
    rx_height : array_like
        Antenna height of the other node h_r [m].
    frequency : array_like
        Carrier frequency f [Hz].
    environment : LinkParameters, optional
        Source of eta_LOS, eta_NLOS, a0, b0 (suburban of [1] by default; its power and
        frequency fields are not used) [-].

    Returns
    -------
    numpy.ndarray
        PL with the elevation angle theta = atan((H - h_r) / r) in degrees and the slant distance
        sqrt(r^2 + (H - h_r)^2) [dB].
    """
    e = LinkParameters() if environment is None else environment
    r = np.asarray(horizontal_distance, dtype=float)
    dh = np.asarray(tx_height, dtype=float) - np.asarray(rx_height, dtype=float)
    theta = np.degrees(np.arctan2(dh, r))
    return air_to_ground_path_loss_dB(np.hypot(r, dh), theta, frequency, e.eta_los_dB, e.eta_nlos_dB, e.env_a, e.env_b)


def path_loss_dB(distance, model="two-ray", tx_height=0.3, rx_height=0.3, frequency=915e6, environment=None):
    """Path loss of one hop under a named model.

    Parameters
    ----------
    distance : array_like
        Ground distance of the hop [m].
    model : {"free-space", "two-ray", "air-to-ground"}
        Friis [3], two-ray ground reflection [4] or air-to-ground [2] with ``tx_height`` the
        hovering node [-].
    tx_height, rx_height : array_like
        Antenna heights [m].
    frequency : array_like
        Carrier frequency [Hz].
    environment : LinkParameters, optional
        Environment of the air-to-ground model [-].

    Returns
    -------
    numpy.ndarray
        PL [dB].
    """
    _check_model(model)
    if model == "free-space":
        return free_space_path_loss_dB(distance, frequency) + 0.0 * np.asarray(tx_height) * np.asarray(rx_height)
    if model == "two-ray":
        return two_ray_path_loss_dB(distance, tx_height, rx_height, frequency)
    return air_to_ground_link_path_loss_dB(distance, tx_height, rx_height, frequency, environment)
