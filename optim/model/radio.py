"""Radio-link budget of a relay chain's hops: path loss, noise, SNR, rate and the largest hop.

A hop between two relay nodes loses power by free space (Friis [3], computed by
:func:`optim.model.link.free_space_path_loss_dB`), by two-ray ground reflection [4] between
two antennas a few decimetres above the ground, or by the air-to-ground model [2] (the path
loss of Eq. 4 of the battery paper [1], :mod:`optim.model.link`) when one node hovers at a
height. A smooth earth with the effective radius of the standard atmosphere [5] bounds every
hop by the radio horizon. A link budget with the radio module of [6] as default (half-wave
dipoles [7], the Shannon limit [8] as the required SNR) turns each path loss into the largest
hop distance that closes the link (:func:`largest_hop_distance`, :func:`radio_range_for`).

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper (IEEE Wireless Commun. Lett.), Eq. 4
   and 5; full entry in :mod:`optim.model.link`.
.. [2] Al-Hourani, Kandeepan, Lardner, Optimal LAP altitude for maximum coverage, 2014,
   :doi:`10.1109/LWC.2014.2342736`.
.. [3] Friis, A note on a simple transmission formula, 1946, :doi:`10.1109/JRPROC.1946.234568`.
.. [4] T. S. Rappaport, "Wireless Communications: Principles and Practice", 2nd ed.,
   Prentice Hall, 2002, ISBN 0-13-042232-0, section 4.6 (two-ray ground reflection model).
.. [5] ITU-R Recommendation P.834, "Effects of tropospheric refraction on radiowave
   propagation" (effective earth radius factor k = 4/3 of the standard atmosphere; an ITU
   recommendation, no DOI).
.. [6] Digi International, "XBee-PRO 900HP" datasheet (RF module, 902-928 MHz; no DOI).
.. [7] C. A. Balanis, "Antenna Theory: Analysis and Design", 3rd ed., Wiley, 2005,
   ISBN 0-471-66782-X, section 4.6 (half-wave dipole directivity 1.643 = 2.15 dBi).
.. [8] C. E. Shannon, "A Mathematical Theory of Communication", Bell Syst. Tech. J. 27,
   379-423 and 623-656, 1948, :doi:`10.1002/j.1538-7305.1948.tb01338.x`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optim.model.link import SPEED_OF_LIGHT, LinkParameters, air_to_ground_path_loss_dB, free_space_path_loss_dB

#: Mean earth radius [m].
EARTH_RADIUS = 6_371_000.0
#: Effective earth radius factor of the standard atmosphere ([5]) [-].
STANDARD_EARTH_FACTOR = 4.0 / 3.0
#: Thermal noise density k T0 at T0 = 290 K, 10 lg(1.380649e-23 x 290 / 1e-3) = -173.98, rounded [dBm/Hz].
THERMAL_NOISE_DENSITY_dBm = -174.0
#: Path-loss models of a hop (see :func:`path_loss_dB`).
LINK_MODELS = ("free-space", "two-ray", "air-to-ground")
#: Gain of a half-wave dipole ([7], section 4.6) [dBi].
HALF_WAVE_DIPOLE_GAIN_dBi = 2.15
#: Bisection steps of :func:`link_range` (each halves the bracket) [-].
_BISECTION_STEPS = 200
#: Upper end of the bisection bracket for the air-to-ground model [m].
_FAR = 1.0e8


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
        PL [dB]; continuous at d_c = 4 pi h_t h_r / lambda.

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
        Sum of the two tangent lengths sqrt(2 k R h + h^2) [m]; about 4.12 (sqrt h1 + sqrt h2)
        km for k = 4/3 and heights in metres.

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
        PL [dB] with the elevation angle theta = atan((H - h_r) / r) in degrees and the slant
        distance sqrt(r^2 + (H - h_r)^2).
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


@dataclass(frozen=True)
class RadioParameters:
    """Radio of a relay node and the requirement of its link budget.

    The defaults are the Digi XBee-PRO 900HP [6] at its 200 kbps RF data rate: transmit
    power 24 dBm (250 mW), the 902-928 MHz ISM band (915 MHz, its centre, is used), receiver
    sensitivity -101 dBm at 200 kbps. Not from the datasheet, and named as such: the antennas
    are half-wave dipoles (2.15 dBi [7]); the noise bandwidth equals the data rate (the
    datasheet gives no channel bandwidth), so the Shannon requirement is 0 dB; the fade
    margin is 10 dB (a design choice).

    Noise power, in this order: ``noise_power_dBm`` if given; else thermal noise
    -174 dBm/Hz + 10 lg B + ``noise_figure_dB`` if a noise figure is given; else the
    datasheet sensitivity minus the Shannon SNR 2^(R/B) - 1 (the noise level at which the
    sensitivity is the Shannon limit of the data rate, so that without ``required_snr_dB`` the
    link closes where P_r = sensitivity + margin); else thermal noise with a 0 dB noise
    figure. The sensitivity holds at ``data_rate``: change the two together.

    Attributes
    ----------
    name : str
        Radio module [-].
    transmit_power_dBm : float
        Transmit power P_t [dBm].
    frequency : float
        Carrier frequency f [Hz].
    bandwidth : float
        Noise bandwidth B of the Shannon rate [Hz].
    data_rate : float
        Required rate R [bit/s].
    sensitivity_dBm : float or None
        Receiver sensitivity at ``data_rate`` [dBm].
    noise_power_dBm : float or None
        Noise power N, overrides everything else [dBm].
    noise_figure_dB : float or None
        Receiver noise figure for the thermal noise [dB].
    required_snr_dB : float or None
        Required SNR; None for the Shannon limit 2^(R/B) - 1 [dB].
    tx_gain_dBi, rx_gain_dBi : float
        Antenna gains G_t, G_r [dBi].
    fade_margin_dB : float
        Fade margin M [dB].
    """

    name: str = "Digi XBee-PRO 900HP (200 kbps)"
    transmit_power_dBm: float = 24.0
    frequency: float = 915e6
    bandwidth: float = 200e3
    data_rate: float = 200e3
    sensitivity_dBm: float | None = -101.0
    noise_power_dBm: float | None = None
    noise_figure_dB: float | None = None
    required_snr_dB: float | None = None
    tx_gain_dBi: float = HALF_WAVE_DIPOLE_GAIN_dBi
    rx_gain_dBi: float = HALF_WAVE_DIPOLE_GAIN_dBi
    fade_margin_dB: float = 10.0

    def __post_init__(self):
        from optim.errors import InputError, check_positive

        check_positive("radio frequency [Hz]", self.frequency)
        check_positive("radio bandwidth [Hz]", self.bandwidth)
        check_positive("radio data rate [bit/s]", self.data_rate)
        check_positive("fade margin [dB]", self.fade_margin_dB, allow_zero=True)
        if self.noise_figure_dB is not None:
            check_positive("noise figure [dB]", self.noise_figure_dB, allow_zero=True)
        for name in ("transmit_power_dBm", "tx_gain_dBi", "rx_gain_dBi", "sensitivity_dBm",
                     "noise_power_dBm", "required_snr_dB"):
            value = getattr(self, name)
            if value is not None and not np.isfinite(float(value)):
                raise InputError(f"radio {name}: got {value}, allowed: a finite number")


#: Radio modules by name (the ``name`` of :func:`radio_module`); ``default`` is the first.
RADIO_MODULES = {
    "xbee-pro-900hp": RadioParameters(),
    "xbee-pro-900hp-10k": RadioParameters(name="Digi XBee-PRO 900HP (10 kbps)", bandwidth=10e3, data_rate=10e3,
                                          sensitivity_dBm=-110.0),
}
DEFAULT_RADIO = "xbee-pro-900hp"


def radio_module(name="default"):
    """Radio parameters of a named module.

    Parameters
    ----------
    name : str or RadioParameters
        Key of :data:`RADIO_MODULES`, ``"default"`` (the XBee-PRO 900HP at 200 kbps [6]) or
        parameters, returned as they are [-].

    Returns
    -------
    RadioParameters
        The module's parameters [-].
    """
    if isinstance(name, RadioParameters):
        return name
    key = DEFAULT_RADIO if name in (None, "default") else str(name).lower()
    if key not in RADIO_MODULES:
        from optim.errors import InputError

        raise InputError(f"radio '{name}': unknown; allowed: default|{'|'.join(RADIO_MODULES)}")
    return RADIO_MODULES[key]


def shannon_required_snr_dB(data_rate, bandwidth):
    """Smallest SNR that carries a rate over a bandwidth, SNR_req = 2^(R/B) - 1 (Shannon [8]).

    Parameters
    ----------
    data_rate : array_like
        Rate R [bit/s].
    bandwidth : array_like
        Bandwidth B [Hz].

    Returns
    -------
    numpy.ndarray
        10 lg(2^(R/B) - 1) [dB] (inf where 2^(R/B) overflows).
    """
    q = np.asarray(data_rate, dtype=float) / np.asarray(bandwidth, dtype=float)
    with np.errstate(over="ignore"):
        return 10.0 * np.log10(np.expm1(q * np.log(2.0)))


def required_snr_dB(radio=None):
    """Required SNR of a radio: its ``required_snr_dB`` or the Shannon limit [8].

    Parameters
    ----------
    radio : RadioParameters or str, optional
        Radio, or a module name for :func:`radio_module` [-].

    Returns
    -------
    float
        SNR_req [dB]: 10 lg(2^(R/B) - 1) unless the radio sets it.
    """
    r = radio_module(radio)
    if r.required_snr_dB is not None:
        return float(r.required_snr_dB)
    return float(shannon_required_snr_dB(r.data_rate, r.bandwidth))


def noise_power_dBm(radio=None):
    """Noise power N of a radio's receiver [dBm], by the precedence of :class:`RadioParameters`.

    Parameters
    ----------
    radio : RadioParameters or str, optional
        The receiving radio (None: the default module [6]) [-].
    """
    r = radio_module(radio)
    if r.noise_power_dBm is not None:
        return float(r.noise_power_dBm)
    thermal = THERMAL_NOISE_DENSITY_dBm + 10.0 * np.log10(r.bandwidth)
    if r.noise_figure_dB is not None:
        return float(thermal + r.noise_figure_dB)
    if r.sensitivity_dBm is not None:
        return float(r.sensitivity_dBm - shannon_required_snr_dB(r.data_rate, r.bandwidth))
    return float(thermal)


def max_path_loss_dB(radio=None):
    """Largest path loss that closes the link, P_t + G_t + G_r - (N + SNR_req + M).

    Parameters
    ----------
    radio : RadioParameters or str, optional
        Radio whose budget is closed [-].

    Returns
    -------
    float
        PL_max [dB]; -inf if the required SNR is infinite.
    """
    r = radio_module(radio)
    return float(r.transmit_power_dBm + r.tx_gain_dBi + r.rx_gain_dBi
                 - (noise_power_dBm(r) + required_snr_dB(r) + r.fade_margin_dB))


def received_snr_dB(distance, radio=None, model="two-ray", tx_height=0.3, rx_height=0.3, environment=None):
    """Mean received SNR of one hop, P_t + G_t + G_r - PL(d) - N.

    Parameters
    ----------
    distance : array_like
        Hop distance [m].
    radio : RadioParameters or str, optional
        Radio [-].
    model : {"free-space", "two-ray", "air-to-ground"}
        Path-loss model, see :func:`path_loss_dB` [-].
    tx_height, rx_height : array_like
        Antenna heights [m].
    environment : LinkParameters, optional
        Environment of the air-to-ground model [-].

    Returns
    -------
    numpy.ndarray
        SNR [dB].
    """
    r = radio_module(radio)
    pl = path_loss_dB(distance, model, tx_height, rx_height, r.frequency, environment)
    return r.transmit_power_dBm + r.tx_gain_dBi + r.rx_gain_dBi - pl - noise_power_dBm(r)


def shannon_rate(distance, radio=None, model="two-ray", tx_height=0.3, rx_height=0.3, environment=None):
    """Shannon rate of one hop at its mean SNR, B log2(1 + SNR) ([8]; [1], Eq. 5 per second).

    Parameters
    ----------
    distance, radio, model, tx_height, rx_height, environment
        The hop, as in :func:`received_snr_dB` (distance [m], heights [m], the rest [-]).

    Returns
    -------
    numpy.ndarray
        Capacity [bit/s] (an upper bound on what the module carries).
    """
    r = radio_module(radio)
    snr = received_snr_dB(distance, r, model, tx_height, rx_height, environment)
    return r.bandwidth * np.log2(1.0 + 10.0 ** (snr / 10.0))


@dataclass(frozen=True)
class LinkRange:
    """Outcome of :func:`link_range`.

    Attributes
    ----------
    distance : numpy.ndarray
        Largest hop distance, capped by the radio horizon [m].
    budget_distance : numpy.ndarray
        Largest distance the link budget alone allows [m].
    horizon : numpy.ndarray
        Radio horizon of the two antennas [m].
    horizon_limited : numpy.ndarray
        True where the horizon, not the budget, sets ``distance`` [-].
    snr_dB : numpy.ndarray
        Mean received SNR at ``distance`` [dB].
    required_snr_dB : float
        SNR_req + fade margin that the budget distance meets exactly [dB].
    """

    distance: np.ndarray
    budget_distance: np.ndarray
    horizon: np.ndarray
    horizon_limited: np.ndarray
    snr_dB: np.ndarray
    required_snr_dB: float


def _no_link(radio, pl_max):
    from optim.errors import InputError

    raise InputError(
        f"radio link: the budget of {radio.name} leaves {pl_max:.1f} dB of path loss; a passive "
        f"channel loses >= 0 dB, so the required SNR {required_snr_dB(radio):.1f} dB + margin "
        f"{radio.fade_margin_dB:g} dB is met at no distance, not even at zero distance")


def link_range(radio=None, model="two-ray", tx_height=0.3, rx_height=0.3, *,
               earth_radius_factor=STANDARD_EARTH_FACTOR, horizon=True, environment=None):
    """Largest hop distance that closes the link budget, capped by the radio horizon.

    Parameters
    ----------
    radio : RadioParameters or str, optional
        Radio and requirement; the default module [6] if None [-].
    model : {"free-space", "two-ray", "air-to-ground"}
        Path-loss model [-]; for ``"air-to-ground"`` ``tx_height`` is the hovering node.
    tx_height, rx_height : array_like
        Antenna heights above the ground [m].
    earth_radius_factor : float
        k of the radio horizon, 4/3 by default [5] [-].
    horizon : bool
        Cap the distance at the radio horizon [-].
    environment : LinkParameters, optional
        Environment of the air-to-ground model [-].

    Returns
    -------
    LinkRange
        Distances, horizon flag and the SNR at the distance [-].

    Notes
    -----
    Free space and two-ray are inverted in closed form: d = (lambda / 4 pi) 10^(PL_max/20)
    below d_c, d = sqrt(h_t h_r) 10^(PL_max/40) beyond. The air-to-ground loss grows
    monotonically with the ground distance and is inverted by bisection to machine precision.
    An InputError is raised when PL_max < 0 dB (no link at any distance).
    """
    r = radio_module(radio)
    _check_model(model)
    check_heights(tx_height=tx_height, rx_height=rx_height)
    pl_max = max_path_loss_dB(r)
    if not pl_max >= 0.0:
        _no_link(r, pl_max)
    ht, hr = np.broadcast_arrays(np.asarray(tx_height, dtype=float), np.asarray(rx_height, dtype=float))
    lam = wavelength(r.frequency)
    d_free = lam / (4.0 * np.pi) * 10.0 ** (pl_max / 20.0)
    if model == "free-space":
        budget = np.broadcast_to(d_free, ht.shape).astype(float)
    elif model == "two-ray":
        d_c = two_ray_crossover_distance(ht, hr, r.frequency)
        budget = np.where(d_free < d_c, d_free, np.sqrt(ht * hr) * 10.0 ** (pl_max / 40.0))
    else:
        def loss(x):
            return air_to_ground_link_path_loss_dB(x, ht, hr, r.frequency, environment)

        lo = np.zeros(ht.shape)
        hi = np.full(ht.shape, _FAR)
        closes_far = loss(hi) <= pl_max
        for _ in range(_BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            ok = loss(mid) <= pl_max
            lo = np.where(ok, mid, lo)
            hi = np.where(ok, hi, mid)
        budget = np.where(closes_far, _FAR, lo)
        budget = np.where(loss(np.zeros(ht.shape)) <= pl_max, budget, 0.0)
    d_h = radio_horizon(ht, hr, earth_radius_factor)
    limited = budget > d_h if horizon else np.zeros(ht.shape, dtype=bool)
    distance = np.where(limited, d_h, budget)
    snr = received_snr_dB(distance, r, model, ht, hr, environment)
    return LinkRange(np.asarray(distance, dtype=float), np.asarray(budget, dtype=float),
                     np.asarray(d_h, dtype=float), np.asarray(limited, dtype=bool),
                     np.asarray(snr, dtype=float), required_snr_dB(r) + r.fade_margin_dB)


def largest_hop_distance(radio=None, model="two-ray", tx_height=0.3, rx_height=0.3, *,
                         earth_radius_factor=STANDARD_EARTH_FACTOR, horizon=True, environment=None):
    """Largest hop distance that closes the link, capped by the radio horizon.

    Parameters
    ----------
    radio, model, tx_height, rx_height, earth_radius_factor, horizon, environment
        As in :func:`link_range` (heights [m], the rest [-]).

    Returns
    -------
    numpy.ndarray
        :attr:`LinkRange.distance` [m]; :func:`link_range` also gives the flag and the SNR.
    """
    return link_range(radio, model, tx_height, rx_height, earth_radius_factor=earth_radius_factor,
                      horizon=horizon, environment=environment).distance


#: Relay placements: landed to charge, or hovering at a height.
RELAY_PLACEMENTS = ("ground", "hover")


def relay_geometry(relay="ground", antenna_height=0.3, hover_height=100.0):
    """Link model and antenna heights of a hop for a relay placement.

    Parameters
    ----------
    relay : {"ground", "hover"}
        ``"ground"``: both nodes have landed (two-ray between two antennas ``antenna_height``
        above the ground). ``"hover"``: the relay hovers at ``hover_height`` and talks to a
        landed neighbour (air-to-ground [2]); two hovering neighbours would see at least this
        range [-].
    antenna_height : array_like
        Antenna height of a landed node [m].
    hover_height : array_like
        Height of a hovering relay [m].

    Returns
    -------
    tuple
        (model [-], tx_height [m], rx_height [m]).
    """
    if relay not in RELAY_PLACEMENTS:
        from optim.errors import InputError

        raise InputError(f"relay '{relay}': allowed: {'|'.join(RELAY_PLACEMENTS)}")
    if relay == "ground":
        return "two-ray", antenna_height, antenna_height
    return "air-to-ground", hover_height, antenna_height


def radio_range_for(radio="default", relay="ground", antenna_height=0.3, hover_height=100.0, *,
                    model=None, earth_radius_factor=STANDARD_EARTH_FACTOR, environment=None):
    """Radio range of a relay chain's hop: the bound on the hop length.

    Parameters
    ----------
    radio : RadioParameters or str
        Radio or module name (``"default"``: XBee-PRO 900HP at 200 kbps [6]) [-].
    relay : {"ground", "hover"}
        Relay placement, see :func:`relay_geometry` [-].
    antenna_height : array_like
        Antenna height of a landed node [m].
    hover_height : array_like
        Height of a hovering relay [m].
    model : str, optional
        Path-loss model overriding the placement's (e.g. ``"free-space"``) [-].
    earth_radius_factor : float
        k of the radio horizon [-].
    environment : LinkParameters, optional
        Environment of the air-to-ground model [-].

    Returns
    -------
    numpy.ndarray
        Largest hop distance, capped by the radio horizon [m].
    """
    default_model, ht, hr = relay_geometry(relay, antenna_height, hover_height)
    return largest_hop_distance(radio, model or default_model, ht, hr, earth_radius_factor=earth_radius_factor,
                                environment=environment)
