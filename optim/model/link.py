"""Air-to-ground link of the battery-weight paper [1]: path loss and received power (Eq. 4), rate (Eq. 5).

The path loss is the model of Al-Hourani et al. [2] as written in [1]: the elevation angle
enters in degrees through the sigmoid term, the distance is the flight height H (the sensor
under the UAV); its distance term B_0 is the free-space loss of Friis [3]
(:func:`free_space_path_loss_dB`, also the near-field law of the hop links in
:mod:`optim.model.propagation`). Powers in dB units carry the suffix ``_dBm`` or ``_dB``.

Units of the transmission time (seed note 6). Eq. 5 of [1] divides E_A2G by
``10^(P_uav-t/10) + P(0)``. With the transmit power in dBm the first term is in mW while
P(0) is in W. ``units="si"`` (default) converts consistently (40 dBm = 10 W);
``units="paper"`` keeps the literal reading (40 dBm -> 10,000 added to P(0) in W), which is
what the throughput curves of [1], Fig. 2(a) show.

References
----------
.. [1] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
   (the battery paper; its DOI is not recorded in the seed text).
.. [2] A. Al-Hourani, S. Kandeepan, S. Lardner, "Optimal LAP Altitude for Maximum Coverage",
   IEEE Wireless Commun. Lett. 3(6), 569-572, 2014, :doi:`10.1109/LWC.2014.2342736`.
.. [3] H. T. Friis, "A Note on a Simple Transmission Formula", Proc. IRE 34(5), 254-256,
   1946, :doi:`10.1109/JRPROC.1946.234568`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Speed of light [m/s].
SPEED_OF_LIGHT = 299_792_458.0

#: Readings of the transmit-power term of Eq. 5 (see the module docstring).
UNITS = ("si", "paper")


@dataclass(frozen=True)
class LinkParameters:
    """Radio settings of [1], section IV (suburban environment of [2]).

    Attributes
    ----------
    transmit_power_dBm : float
        UAV transmit power P_uav-t [dBm].
    noise_power_dBm : float
        Noise power sigma^2 at the sensor [dBm].
    carrier_frequency : float
        Carrier frequency f [Hz].
    eta_los_dB : float
        Mean excess loss of line-of-sight links eta_LOS [dB].
    eta_nlos_dB : float
        Mean excess loss of non-line-of-sight links eta_NLOS [dB].
    env_a : float
        Environment constant a0 [-].
    env_b : float
        Environment constant b0 [1/deg].
    elevation_angle_deg : float
        Elevation angle theta0 of the sensor; [1] uses 0 [deg].
    """

    # the radio of [1], section IV
    transmit_power_dBm: float = 40.0
    noise_power_dBm: float = -80.0
    carrier_frequency: float = 2.0e9

    # the suburban environment of [2]
    eta_los_dB: float = 0.1
    eta_nlos_dB: float = 21.0
    env_a: float = 5.0188
    env_b: float = 0.3511
    elevation_angle_deg: float = 0.0


def free_space_path_loss_dB(distance, frequency):
    """Free-space path loss between isotropic antennas (Friis [3]).

    Parameters
    ----------
    distance : array_like
        Separation d [m].
    frequency : array_like
        Carrier frequency f [Hz].

    Returns
    -------
    numpy.ndarray
        PL = 20 lg(4 pi d f / c), negative below d = lambda / 4 pi, where the far-field formula no
        longer holds, and -inf at d = 0 [dB].

    Notes
    -----
    .. math:: \\frac{P_r}{P_t} = G_t G_r \\left(\\frac{c}{4\\pi d f}\\right)^2
    """
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(4.0 * np.pi * np.asarray(distance, dtype=float)
                               * np.asarray(frequency, dtype=float) / SPEED_OF_LIGHT)


def air_to_ground_path_loss_dB(height, elevation_angle_deg=0.0, carrier_frequency=2.0e9, eta_los_dB=0.1,
                               eta_nlos_dB=21.0, env_a=5.0188, env_b=0.3511):
    """Mean air-to-ground path loss ([1], Eq. 4; [2], Eq. 5).

    Parameters
    ----------
    height : array_like
        Flight height H, the link distance in [1] [m].
    elevation_angle_deg : array_like
        Elevation angle theta0 [deg].
    carrier_frequency : array_like
        Carrier frequency f [Hz].
    eta_los_dB, eta_nlos_dB : array_like
        Mean excess losses of LoS and NLoS links [dB].
    env_a, env_b : array_like
        Environment constants a0 [-] and b0 [1/deg].

    Returns
    -------
    numpy.ndarray
        Path loss PL [dB].

    Notes
    -----
    .. math:: PL = \\frac{A_0}{1 + a_0 e^{-b_0(\\theta_0 - a_0)}} + B_0, \\quad
              A_0 = \\eta_{LOS} - \\eta_{NLOS}, \\quad
              B_0 = 20\\lg H + 20\\lg\\frac{4\\pi f}{c} + \\eta_{NLOS}
    """
    theta = np.asarray(elevation_angle_deg, dtype=float)
    a0 = np.asarray(env_a, dtype=float)
    big_a = np.asarray(eta_los_dB, dtype=float) - np.asarray(eta_nlos_dB, dtype=float)
    big_b = free_space_path_loss_dB(height, carrier_frequency) + np.asarray(eta_nlos_dB, dtype=float)
    return big_a / (1.0 + a0 * np.exp(-np.asarray(env_b, dtype=float) * (theta - a0))) + big_b


def received_power_dBm(height, link=None):
    """Received power at the ground sensor ([1], Eq. 4).

    Parameters
    ----------
    height : array_like
        Flight height H [m].
    link : LinkParameters, optional
        Radio settings; [1], section IV by default [-].

    Returns
    -------
    numpy.ndarray
        P_r [dBm].

    Notes
    -----
    .. math:: P_r = P_{uav-t} - \\frac{A_0}{1 + a_0 e^{-b_0(\\theta_0 - a_0)}} - B_0
    """
    p = LinkParameters() if link is None else link
    return p.transmit_power_dBm - air_to_ground_path_loss_dB(
        height, p.elevation_angle_deg, p.carrier_frequency, p.eta_los_dB, p.eta_nlos_dB, p.env_a, p.env_b)


def spectral_efficiency(height, link=None):
    """Shannon spectral efficiency of the hovering link ([1], Eq. 5 without tau).

    Parameters
    ----------
    height, link
        As in :func:`received_power_dBm`: flight height H [m], radio settings [-].

    Returns
    -------
    numpy.ndarray
        log2(1 + 10^(P_r/10) / 10^(sigma^2/10)) [bit/s/Hz].
    """
    p = LinkParameters() if link is None else link
    snr_dB = received_power_dBm(height, p) - p.noise_power_dBm
    return np.log2(1.0 + 10.0 ** (snr_dB / 10.0))


def transmit_power_term(transmit_power_dBm=40.0, units="si"):
    """The transmit-power term added to P(0) in the transmission time of [1], Eq. 5.

    Parameters
    ----------
    transmit_power_dBm : array_like
        Transmit power P_uav-t [dBm].
    units : {"si", "paper"}
        ``"si"``: 10^((P - 30)/10), the power in W. ``"paper"``: 10^(P/10) as printed (the
        power in mW, added to watts) [-].

    Returns
    -------
    numpy.ndarray
        Term added to the hovering power: the literal number with ``"paper"``, the power with
        ``"si"`` [W].
    """
    p = np.asarray(transmit_power_dBm, dtype=float)
    if units == "si":
        return 10.0 ** ((p - 30.0) / 10.0)
    if units == "paper":
        return 10.0 ** (p / 10.0)
    raise ValueError(f"units: '{units}' unknown; allowed: {', '.join(UNITS)}")


def transmission_time(available_energy, hover_power, transmit_power_dBm=40.0, units="si"):
    """Time for data transmission while hovering tau ([1], after Eq. 5).

    Parameters
    ----------
    available_energy : array_like
        E_A2G [J].
    hover_power : array_like
        Hovering power P(0) [W].
    transmit_power_dBm : array_like
        Transmit power P_uav-t [dBm].
    units : {"si", "paper"}
        Reading of the transmit-power term (see :func:`transmit_power_term`) [-].

    Returns
    -------
    numpy.ndarray
        tau [s].

    Notes
    -----
    .. math:: \\tau = \\frac{E_{A2G}}{10^{P_{uav-t}/10} + P(0)}
    """
    return np.asarray(available_energy, dtype=float) / (
        transmit_power_term(transmit_power_dBm, units) + np.asarray(hover_power, dtype=float))


def achievable_rate(available_energy, hover_power, height, link=None, units="si"):
    """Achievable throughput over the hovering time ([1], Eq. 5).

    Parameters
    ----------
    available_energy, hover_power : array_like
        As in :func:`transmission_time`: E_A2G [J] and hovering power P(0) [W].
    height : array_like
        Flight height H [m].
    link : LinkParameters, optional
        Radio settings [-].
    units : {"si", "paper"}
        Reading of the transmit-power term of tau [-].

    Returns
    -------
    numpy.ndarray
        R = tau log2(1 + SNR) [bit/Hz].

    Notes
    -----
    .. math:: R = \\tau\\log_2\\left(1 + \\frac{10^{P_r/10}}{10^{\\sigma^2/10}}\\right)
    """
    p = LinkParameters() if link is None else link
    return transmission_time(available_energy, hover_power, p.transmit_power_dBm, units) * spectral_efficiency(height, p)
