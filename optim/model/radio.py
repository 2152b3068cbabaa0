"""Radio-link budget of a relay chain's hops: noise, SNR, rate and the largest hop.

A hop loses power by free space [3], by two-ray ground reflection [4] between two antennas
a few decimetres above the ground, or by the air-to-ground model [2] (the path loss of Eq. 4
of the battery paper [1]) when one node hovers at a height, and the radio horizon of the
standard atmosphere [5] bounds it: these are :mod:`optim.model.propagation`, whose names are
importable from here too. A link budget with the radio module of [6] as default (half-wave
dipoles [7], the Shannon limit [8] as the required SNR) turns each path loss into the largest
hop distance that closes the link (:func:`largest_hop_distance`, :func:`radio_range_for`).

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eqs. 4 and 5 (full entry in
   :mod:`optim.model.link`).
.. [2] Al-Hourani et al., 2014, :doi:`10.1109/LWC.2014.2342736`.
.. [3] Friis, 1946, :doi:`10.1109/JRPROC.1946.234568`.
.. [4] Rappaport, Wireless Communications, section 4.6 (full entry in
   :mod:`optim.model.propagation`).
.. [5] ITU-R Recommendation P.834, k = 4/3 (full entry in :mod:`optim.model.propagation`).
.. [6] Digi International, "XBee-PRO 900HP" datasheet (RF module, 902-928 MHz; no DOI).
.. [7] C. A. Balanis, "Antenna Theory: Analysis and Design", 3rd ed., Wiley, 2005,
   ISBN 0-471-66782-X, section 4.6 (half-wave dipole directivity 1.643 = 2.15 dBi).
.. [8] C. E. Shannon, "A Mathematical Theory of Communication", Bell Syst. Tech. J. 27,
   379-423 and 623-656, 1948, :doi:`10.1002/j.1538-7305.1948.tb01338.x`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Re-exported: the propagation names (and the link names radio.py used to import) stay importable from here.
from optim.model.link import (  # noqa: F401
    SPEED_OF_LIGHT,
    LinkParameters,
    air_to_ground_path_loss_dB,
    free_space_path_loss_dB,
)
from optim.model.propagation import (  # noqa: F401
    EARTH_RADIUS,
    LINK_MODELS,
    STANDARD_EARTH_FACTOR,
    _check_model,
    air_to_ground_link_path_loss_dB,
    check_heights,
    path_loss_dB,
    radio_horizon,
    two_ray_crossover_distance,
    two_ray_exact_path_loss_dB,
    two_ray_path_loss_dB,
    wavelength,
)

#: Thermal noise density k T0 at T0 = 290 K, 10 lg(1.380649e-23 x 290 / 1e-3) = -173.98, rounded [dBm/Hz].
THERMAL_NOISE_DENSITY_dBm = -174.0
#: Gain of a half-wave dipole ([7], section 4.6) [dBi].
HALF_WAVE_DIPOLE_GAIN_dBi = 2.15
#: Largest magnitude of a link-budget term a user sets (fade margin, noise figure, required SNR) [dB]: a
#: budget spans about 200 dB (24 dBm transmitted, -174 dBm/Hz of thermal noise); a -1e308 dB required SNR
#: overflowed the range 10^(PL/20) (OverflowError), 1e308 dB printed a 300-digit path loss.
MAX_LINK_DB = 300.0
#: Carrier frequencies of the radio spectrum (ITU: 3 Hz to 3 THz) [Hz]; the top also bounds the noise bandwidth.
#: 1e308 MHz overflowed to inf Hz, 1e-300 MHz the free-space range (a RuntimeWarning, then a made-up hop).
MIN_FREQUENCY, MAX_FREQUENCY = 3.0, 3e12
#: Highest antenna of a landed node or hovering relay [m]: 100 km, the edge of space (Karman line); 1e308 m
#: overflowed the radio horizon (RuntimeWarnings on stderr). A relay far below it already closes no link.
MAX_RADIO_HEIGHT = 1e5
#: Largest ratio R / B of data rate to noise bandwidth [-]: beyond about 1024 the Shannon SNR 2^(R/B) - 1
#: overflows (inf dB), and the link closes at no distance for a reason no message could name.
MAX_RATE_PER_HZ = 1000.0
#: Bisection steps of :func:`link_range` (each halves the bracket) [-].
_BISECTION_STEPS = 200
#: Upper end of the bisection bracket for the air-to-ground model [m].
_FAR = 1.0e8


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
        10 lg(2^(R/B) - 1), inf where 2^(R/B) overflows [dB].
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
        SNR_req: 10 lg(2^(R/B) - 1) unless the radio sets it [dB].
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
        PL_max; -inf if the required SNR is infinite [dB].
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
        The hop, as in :func:`received_snr_dB`: distance [m], heights [m], the rest [-].

    Returns
    -------
    numpy.ndarray
        Capacity, an upper bound on what the module carries [bit/s].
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
        Path-loss model; for ``"air-to-ground"`` ``tx_height`` is the hovering node [-].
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
        As in :func:`link_range`: heights [m], the rest [-].

    Returns
    -------
    numpy.ndarray
        :attr:`LinkRange.distance` (:func:`link_range` also gives the flag and the SNR) [m].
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
        ``(model, tx_height, rx_height)`` [-], [m], [m].
    """
    if relay not in RELAY_PLACEMENTS:
        from optim.errors import InputError

        raise InputError(f"allowed: {'|'.join(RELAY_PLACEMENTS)}", parameter="relay", value=f"'{relay}'")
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
    distance = largest_hop_distance(radio, model or default_model, ht, hr, earth_radius_factor=earth_radius_factor,
                                    environment=environment)
    require_range(distance, radio_module(radio), model or default_model, relay, antenna_height, hover_height)
    return distance


def require_range(distance, radio, model, relay, antenna_height, hover_height):
    """Raise InputError naming the height that leaves a link no hop distance (a range of 0 m).

    With a budget of >= 0 dB of path loss (:func:`link_range` refuses less) only a height closes
    no distance: a 0 m antenna under two-ray, or a relay hovering so high that the air-to-ground
    loss straight down exceeds the budget.

    Parameters
    ----------
    distance : float
        Largest hop distance of the link [m].
    radio : RadioParameters
        The radio [-].
    model : str
        Path-loss model of the hop [-].
    relay : {"ground", "hover"}
        Relay placement [-].
    antenna_height, hover_height : float
        Antenna height of a landed node and height of a hovering relay [m].
    """
    if np.all(np.asarray(distance, dtype=float) > 0):
        return
    from optim.errors import InputError

    _, ht, hr = relay_geometry(relay, antenna_height, hover_height)
    blamed, value = ("antenna_height", antenna_height) if not antenna_height > 0 else (
        ("hover_height", hover_height) if relay == "hover" else (None, None))
    raise InputError(f"radio range 0 m: the link of {radio.name} ({model}, antennas at {ht:g} m and {hr:g} m) "
                     "closes at no hop distance", parameter=blamed, value=None if value is None else f"{value:g}")
