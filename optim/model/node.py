"""One relay node: mass, propulsion energy of a hop and energy left on arrival.

Two propulsion models (``../shared/MODEL.md`` §3):

``datasheet`` (every catalog drone)
    Calibrated to the datasheet: level-flight power at the datasheet speed V is
    ``P(m) = P_ref (m / m_ref)^alpha`` with ``P_ref = E_0 / t_f`` and ``m_ref`` the datasheet
    take-off mass, so that at the stock battery, no payload and the datasheet speed the node flies
    exactly the datasheet flight time t_f. ``alpha = 1`` (default) is the mass dependence behind
    Eq. (8) of [1] (flight time proportional to m_d / (m_d + m_p)); ``alpha = 3/2`` is
    momentum theory (induced power of a hovering rotor, P ∝ (m g)^{3/2}). The stock battery mass
    m_b0 is the catalog's, or estimated as E_0 / rho_e where unknown, and the battery energy
    scales with its mass from there: E_b(m_b) = E_0 m_b / m_b0. A climb to height H costs
    ``P(m) H / V_v + m g H`` (hover-power proxy during the climb time plus potential energy).
``rotor`` (entries with rotor parameters, e.g. the battery paper's reference UAV)
    Zeng's rotary-wing model and the vertical profile of [2] (:mod:`optim.model.energy`), with
    E_b(m_b) = rho_e m_b eta_DC (Eq. 1 of [2]).

Payload reading: the energy model here is the ``time`` reading of [1] Section 4 (speed V kept,
power P(m)); the design search's ``speed`` reading (its default, as ``rank``) flies at
V m_d / (m_d + m_p) with power P(m) m_d / (m_d + m_p), the same energy per metre, so these
functions serve both (:func:`optim.design.node_energy.travel_speed`).

Mission profiles: ``chain-hop`` (one way: the energy left on arrival after one hop is E_A2G) and
``round-trip`` (the battery paper's: out, communicate, back; twice the flight energy).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing Available
   Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
   (its DOI is not recorded in the seed text).
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError

GRAVITY = 9.8
PROFILES = {"chain-hop": 1, "round-trip": 2}
EXPONENTS = (1.0, 1.5)


def profile_legs(profile):
    """Flights per mission: 1 for ``chain-hop``, 2 for ``round-trip`` [-]."""
    try:
        return PROFILES[profile]
    except KeyError:
        raise InputError(f"profile '{profile}': allowed: {'|'.join(PROFILES)}") from None


def calibrated_power(mass_ratio, reference_power, exponent=1.0):
    """Level-flight power of a datasheet-calibrated node at its datasheet speed.

    Parameters
    ----------
    mass_ratio : array_like
        Take-off mass over datasheet take-off mass m / m_ref [-].
    reference_power : array_like
        Datasheet power P_ref = E_0 / t_f [W].
    exponent : float
        Mass exponent alpha: 1 ([1] Eq. 8) or 1.5 (momentum theory) [-].

    Returns
    -------
    numpy.ndarray
        Power P [W].

    Notes
    -----
    .. math:: P(m) = P_{ref} (m / m_{ref})^{\\alpha}, \\quad P_{ref} = E_0 / t_f
    """
    return np.asarray(reference_power, dtype=float) * np.asarray(mass_ratio, dtype=float) ** exponent


def datasheet_available_energy(battery_mass, *, stock_battery_mass, stock_energy, reference_mass,
                               reference_power, extra_mass, hop_length, speed, height=0.0,
                               climb_speed=4.0, exponent=1.0, legs=1, reserve=0.0, gravity=GRAVITY):
    """Energy left for communication after the hop(s), datasheet model, and its derivative.

    Parameters
    ----------
    battery_mass : array_like
        Battery mass m_b [kg].
    stock_battery_mass : array_like
        Stock battery mass m_b0 [kg].
    stock_energy : array_like
        Stock battery energy E_0 [J].
    reference_mass : array_like
        Datasheet take-off mass m_ref (with the stock battery); any positive value when neither the
        extra mass, the battery mass nor the height differ from the datasheet [kg].
    reference_power : array_like
        P_ref = E_0 / t_f [W].
    extra_mass : array_like
        Payload plus panel mass carried beyond the datasheet [kg].
    hop_length : array_like
        Hop length L [m].
    speed : array_like
        Flight speed V (the datasheet's) [m/s].
    height : array_like
        Climb height H (0: no climb, as in [1]) [m].
    climb_speed : array_like
        Vertical speed V_v [m/s].
    exponent : float
        Mass exponent alpha [-].
    legs : int
        1 (chain-hop) or 2 (round-trip) [-].
    reserve : float
        Fraction of the battery energy kept in reserve [-].
    gravity : float
        g [m/s^2].

    Returns
    -------
    tuple of numpy.ndarray
        E_A2G [J] and dE_A2G/dm_b [J/kg].

    Notes
    -----
    .. math::
        E_{A2G} = (1-r) E_0 \\frac{m_b}{m_{b0}} - \\ell \\left[P_{ref}\\left(\\frac{m}{m_{ref}}\\right)^{\\alpha}
        \\left(\\frac{L}{V} + \\frac{H}{V_v}\\right) + m g H\\right],
        \\quad m = m_{ref} + m_x + m_b - m_{b0}
    """
    mb = np.asarray(battery_mass, dtype=float)
    mref = np.asarray(reference_mass, dtype=float)
    delta = np.asarray(extra_mass, dtype=float) + mb - stock_battery_mass
    ratio = 1.0 + delta / mref
    duration = hop_length / speed + np.where(np.asarray(height) > 0, height / climb_speed, 0.0)
    energy_per_kg = (1.0 - reserve) * stock_energy / stock_battery_mass
    mass = mref + delta
    e = energy_per_kg * mb - legs * (reference_power * ratio ** exponent * duration + mass * gravity * height)
    de = energy_per_kg - legs * (exponent * reference_power * ratio ** (exponent - 1.0) * duration / mref
                                 + gravity * height)
    return e, de
