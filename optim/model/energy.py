"""Battery energy and the energy left for communication E_A2G of [1], with its derivatives.

Mission profiles
----------------
``profile="round-trip"`` (the paper's): climb to H (Stage 1), fly D horizontally (Stage 2),
spend E_A2G, fly D back (Stage 3) and descend (Stage 4). Stage 4 is counted as the mirror
of Stage 1 (accelerate, cruise, decelerate with thrusts m(a+g), m g, m(g-a)), which is what
the closed form of [1], Eq. 7 integrates (seed note 7); hence the factor 2 on both legs.

``profile="one-way"``: climb once and fly one horizontal leg; E_A2G is the energy left on
arrival (a relay-chain hop). The descent is not counted. Every energy is then half of the
round-trip one.

Every function broadcasts over numpy arrays of all its numeric arguments and, written with
:mod:`optim.model._xp`, also builds CasADi expressions from CasADi symbols (the IPOPT method of
:mod:`optim.design.battery_convex` calls :func:`available_energy` with symbols). The total mass
is m = m0 + m_b; derivatives with respect to m_b equal those with respect to m. The power
terms come from :mod:`optim.model.propulsion`, each written once there.

Validity: the vertical profile needs 0 < a < g (the deceleration thrust m(g - a) must stay
positive) and H >= V_v^2 / a (room for the acceleration and deceleration phases). The
functions compute the formulas as given; :class:`optim.design.battery.Mission` checks the domain.

Parameters common to this module
--------------------------------
battery_mass : array_like
    Battery mass m_b [kg].
mass : array_like
    Total mass m = m0 + m_b [kg].
airframe_mass : array_like
    Mass without battery m0 (airframe, payload, communication system); 5.5 kg in [1] [kg].
height : array_like
    Flight height H [m].
distance : array_like
    Horizontal distance D of one leg; 40 km in [1] [m].
speed : array_like
    Horizontal speed V (the mean speed V-bar of [1]) [m/s].
climb_speed : array_like
    Vertical cruise speed V_v [m/s].
acceleration : array_like
    Magnitude a of the vertical acceleration and deceleration, 0 < a < g [m/s^2].
energy_density : array_like
    Specific energy rho_e of the cells (150 Wh/kg = 540 kJ/kg in [1]) [J/kg].
efficiency : array_like
    DC-DC conversion efficiency eta_DC-DC [-].
rotor : Rotor, optional
    Rotor parameters, :class:`optim.model.propulsion.Rotor` ([2], Table I) if None [-].
profile : {"round-trip", "one-way"}
    Mission profile, see above [-].
gravity : float
    Gravitational acceleration g [m/s^2].

A function taking only these gives its result and unit in the summary line and the
equation below it; results are numpy arrays (CasADi expressions for CasADi arguments).

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eqs. 1 and 6-9 (full entry in
   :mod:`optim.model.link`).
.. [2] Zeng, Xu, Zhang, the rotary-wing energy paper, Table I (full entry in
   :mod:`optim.model.propulsion`).
"""

from __future__ import annotations

from optim.errors import InputError
from optim.model import _xp as xp
from optim.model.propulsion import (
    GRAVITY,
    Rotor,
    forward_induced_power_derivatives,
    hover_power,
    ideal_induced_power_derivatives,
    level_flight_power,
    vertical_base_power,
    vertical_flight_power,
)

#: 1 Wh/kg in J/kg.
WH_PER_KG = 3600.0
#: Energy density of LiPo cells used by [1] (150 Wh/kg) [J/kg].
PAPER_ENERGY_DENSITY = 150.0 * WH_PER_KG
#: DC-DC conversion efficiency used by [1] [-].
PAPER_EFFICIENCY = 0.9

#: Number of climbs and of horizontal legs counted by each mission profile.
PROFILES = {"round-trip": 2, "one-way": 1}


def profile_legs(profile):
    """Number of vertical and of horizontal legs a mission profile counts.

    Parameters
    ----------
    profile : {"round-trip", "one-way"}
        Mission profile [-].

    Returns
    -------
    int
        2 for ``"round-trip"`` ([1], Eq. 6), 1 for ``"one-way"`` [-].
    """
    try:
        return PROFILES[profile]
    except KeyError:
        raise InputError(f"'{profile}' unknown; allowed: {', '.join(PROFILES)}", parameter="profile") from None


def _rotor(rotor):
    return Rotor() if rotor is None else rotor


_f = xp.asarray


# --------------------------------------------------------------------------------------
# Eq. 1
# --------------------------------------------------------------------------------------
def battery_energy(battery_mass, energy_density=PAPER_ENERGY_DENSITY, efficiency=PAPER_EFFICIENCY):
    """Usable battery energy E_b [J] ([1], Eq. 1).

    .. math:: E_b = \\rho_e \\cdot 3600 \\cdot m_b \\cdot \\eta_{DC-DC}

    with rho_e in Wh/kg; here the energy density is already in J/kg.
    """
    return _f(energy_density) * _f(battery_mass) * _f(efficiency)


# --------------------------------------------------------------------------------------
# Vertical flight, Eq. 7 (closed form; tests check it against quadrature of Eq. 3)
# --------------------------------------------------------------------------------------
def _zeta(m, vv2, beta, want_d2=True):
    """zeta = sqrt(V_v^2 + beta m), beta = 2 alpha / (rho A), of [1], Eq. 7 and its two derivatives in m."""
    z = xp.sqrt(vv2 + beta * m)
    dz = 0.5 * beta / z
    return z, dz, (-dz * dz / z if want_d2 else None)


def _cruise_power_terms(m, vv, r, g, printed_second_derivative=False, want=(True, True, True), induced=None):
    """P_v(V_v, 0) of [1], Eq. 3 (constant-speed climb, thrust m g) and its derivatives in m.

    dP/dm = k X' + g V_v / 2 + g (zeta + m zeta') / 2 and
    d^2P/dm^2 = k X'' + g (2 zeta' + s m zeta'') / 2 with s = 1 (s = -1 is the sign printed in
    Eq. 12 of [1], see :func:`vertical_energy_taylor`). ``want`` selects which of the three are
    computed (None for the others); ``induced`` passes X' and X'' when already at hand.
    """
    k = r.induced_power_correction
    dx, d2x = ideal_induced_power_derivatives(m, r, g) if induced is None else induced
    z, dz, d2z = _zeta(m, vv * vv, 2.0 * g / (r.air_density * r.disc_area), want[2])
    sign = -1.0 if printed_second_derivative else 1.0
    p = vertical_flight_power(vv, 0.0, m, r, g) if want[0] else None
    dp = k * dx + 0.5 * g * vv + 0.5 * g * (z + m * dz) if want[1] else None
    d2p = k * d2x + 0.5 * g * (2.0 * dz + sign * m * d2z) if want[2] else None
    return p, dp, d2p


def _vertical_stage_constants(H, vv, a, r, g):
    """The mass-independent quantities of one climb: times, V_v^2 and (beta, k1, k2) of both phases."""
    rho_a = r.air_density * r.disc_area
    phases = tuple(((2.0 / rho_a) * alpha, alpha * vv / (4.0 * a), alpha * alpha / (2.0 * a * rho_a))
                   for alpha in (a + g, g - a))
    ta2 = 2.0 * vv / a  # time of the acceleration and deceleration phases together
    return {"vv": vv, "vv2": vv * vv, "tc": H / vv - vv / a, "ta2": ta2, "g_vv_ta2": 0.25 * g * vv * ta2,
            "phases": phases}


def _vertical_stage_terms(m, H, vv, a, r, g, want=(True, True, True), constants=None):
    """Energy of one climb (Stage 1, [1], Eq. 7) and its first two derivatives in m (Eqs. 8-9).

    The stage is a cruise at V_v for H / V_v - V_v / a, plus two phases of V_v / a with thrust
    m alpha (alpha = a + g accelerating, g - a decelerating): each adds P2 V_v / a, the
    m g V_v^2 / (2a) that the cruise term lacks, and the integral of the induced term, with
    k1 = alpha V_v / (4a), k2 = alpha^2 / (2 a rho A) and beta = 2 alpha / (rho A).
    ``want`` selects which of (E, E', E'') are computed (None for the others); ``constants``
    (from :func:`_vertical_stage_constants`) saves recomputing the mass-independent part.
    """
    want_e, want_d1, want_d2 = want
    c = _vertical_stage_constants(H, vv, a, r, g) if constants is None else constants
    vv, vv2, tc, ta2 = c["vv"], c["vv2"], c["tc"], c["ta2"]
    k = r.induced_power_correction
    dx, d2x = ideal_induced_power_derivatives(m, r, g)
    pc, dpc, d2pc = _cruise_power_terms(m, vv, r, g, False, want, (dx, d2x))
    e = pc * tc + vertical_base_power(m, r, g) * ta2 + m * c["g_vv_ta2"] if want_e else None
    de = dpc * tc + k * dx * ta2 + c["g_vv_ta2"] if want_d1 else None
    d2e = d2pc * tc + k * d2x * ta2 if want_d2 else None
    for beta, k1, k2 in c["phases"]:
        z, dz, d2z = _zeta(m, vv2, beta, want_d2)
        vz = vv + z
        lam = xp.log(vz / xp.sqrt(beta * m))  # ln((V_v + zeta) / xi)
        if want_e:
            e = e + m * (k1 * z + k2 * m * lam)
        if not (want_d1 or want_d2):
            continue
        q = dz / vz
        mq = m * q  # m d(lam)/dm = mq - 1/2
        if want_d1:
            de = de + k1 * (z + m * dz) + k2 * m * (2.0 * lam + mq - 0.5)
        if want_d2:
            d2e = d2e + k1 * (2.0 * dz + m * d2z) + k2 * (2.0 * lam + 4.0 * mq - 1.5 + m * m * (d2z / vz - q * q))
    return e, de, d2e


def vertical_energy(mass, height, climb_speed=4.0, acceleration=2.0, rotor=None,
                    profile="round-trip", gravity=GRAVITY):
    """Propulsion energy of the vertical flights E_vF [J] in closed form ([1], Eq. 7).

    The round trip counts two mirrored stages (Stages 1 and 4), the one-way profile one climb.
    For the round trip,

    .. math::
        E_{vF} = 2P_2\\left(\\frac{H}{V_v} + \\frac{V_v}{a}\\right)
        + m g \\sqrt{V_v^2 + \\frac{2mg}{\\rho A}} \\left(\\frac{H}{V_v} - \\frac{V_v}{a}\\right)
        + m g H
        + \\sum_{\\alpha \\in \\{a+g,\\, g-a\\}} m\\alpha\\left(\\frac{V_v}{2a}\\zeta_\\alpha
        + \\frac{m\\alpha}{a\\rho A}\\ln\\frac{V_v + \\zeta_\\alpha}{\\xi_\\alpha}\\right)

    with :math:`\\zeta_\\alpha = \\sqrt{V_v^2 + 2m\\alpha/(\\rho A)}`,
    :math:`\\xi_\\alpha = \\sqrt{2m\\alpha/(\\rho A)}`. It is Eq. 3 integrated over an
    acceleration (V_v/a), a cruise (H/V_v - V_v/a) and a deceleration (V_v/a) phase.
    """
    r = _rotor(rotor)
    e, _, _ = _vertical_stage_terms(_f(mass), _f(height), _f(climb_speed), _f(acceleration), r, gravity)
    return profile_legs(profile) * e


# --------------------------------------------------------------------------------------
# Horizontal flight, Eq. 7 and Eq. 10
# --------------------------------------------------------------------------------------
def _horizontal_leg_terms(m, D, V, r, g, want=(True, True, True)):
    """Energy of one horizontal leg P(V) D / V ([1], Eq. 7) and its first two derivatives in m (Eq. 8).

    ``want`` selects which of (E, E', E'') are computed (None for the others).
    """
    t = D / V
    e = t * level_flight_power(V, m, r, g) if want[0] else None
    if not (want[1] or want[2]):
        return e, None, None
    d1, d2 = forward_induced_power_derivatives(V, m, r, g, want[2])
    return e, t * d1 if want[1] else None, t * d2 if want[2] else None


def horizontal_energy(mass, distance, speed, rotor=None, profile="round-trip", gravity=GRAVITY):
    """Propulsion energy of the horizontal flights E_hF [J] ([1], Eq. 7).

    .. math:: E_{hF} = 2\\left[P_0\\left(1 + \\frac{3V^2}{U_{tip}^2}\\right) + P_1\\varsigma_1
              + \\frac{d_0\\rho s A V^3}{2}\\right]\\frac{D}{V}

    (factor 1 instead of 2 for the one-way profile): :func:`optim.model.propulsion.level_flight_power`
    times the flight time D / V.
    """
    r = _rotor(rotor)
    e, _, _ = _horizontal_leg_terms(_f(mass), _f(distance), _f(speed), r, gravity)
    return profile_legs(profile) * e


# --------------------------------------------------------------------------------------
# E_A2G, Eqs. 6-9
# --------------------------------------------------------------------------------------
def available_energy_constants(height, climb_speed=4.0, acceleration=2.0, energy_density=PAPER_ENERGY_DENSITY,
                               efficiency=PAPER_EFFICIENCY, rotor=None, gravity=GRAVITY):
    """The parts of E_A2G and its derivatives that do not depend on the mass ([1], Eqs. 1, 7-9).

    Returns a dict of opaque values for the ``constants`` argument of
    :func:`available_energy_with_derivatives`, which then skips recomputing them on every
    evaluation (iterative solvers).
    """
    r = _rotor(rotor)
    return {"vertical": _vertical_stage_constants(_f(height), _f(climb_speed), _f(acceleration), r, gravity),
            "deb": _f(energy_density) * _f(efficiency)}


def _available_terms(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                     energy_density, efficiency, rotor, profile, gravity, want=(True, True, True), constants=None):
    r = _rotor(rotor)
    if constants is None:
        constants = available_energy_constants(height, climb_speed, acceleration, energy_density, efficiency, r,
                                               gravity)
    mb = _f(battery_mass)
    m = _f(airframe_mass) + mb
    legs = profile_legs(profile)
    ev, dev, d2ev = _vertical_stage_terms(m, _f(height), _f(climb_speed), _f(acceleration), r, gravity, want,
                                          constants["vertical"])
    eh, deh, d2eh = _horizontal_leg_terms(m, _f(distance), _f(speed), r, gravity, want)
    e = battery_energy(mb, energy_density, efficiency) - legs * (ev + eh) if want[0] else None
    de = constants["deb"] - legs * (dev + deh) if want[1] else None
    d2e = -legs * (d2ev + d2eh) if want[2] else None
    return e, de, d2e


def available_energy(battery_mass, height, airframe_mass=5.5, distance=40e3, speed=25.0, climb_speed=4.0,
                     acceleration=2.0, energy_density=PAPER_ENERGY_DENSITY, efficiency=PAPER_EFFICIENCY,
                     rotor=None, profile="round-trip", gravity=GRAVITY):
    """Energy available for communication E_A2G [J] ([1], Eqs. 6-7); negative when the battery
    cannot even fly the mission.

    .. math:: E_{A2G} = E_b(m_b) - E_{vF}(m) - E_{hF}(m), \\quad m = m_0 + m_b
    """
    return _available_terms(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                            energy_density, efficiency, rotor, profile, gravity, (True, False, False))[0]


def available_energy_with_derivatives(battery_mass, height, airframe_mass=5.5, distance=40e3, speed=25.0,
                                      climb_speed=4.0, acceleration=2.0, energy_density=PAPER_ENERGY_DENSITY,
                                      efficiency=PAPER_EFFICIENCY, rotor=None, profile="round-trip",
                                      gravity=GRAVITY, *, want=(True, True, True), constants=None):
    """E_A2G and its first two derivatives in one evaluation ([1], Eqs. 7-9).

    Parameters
    ----------
    battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration, \
energy_density, efficiency, rotor, profile, gravity
        Common parameters of this module [kg, m, kg, m, m/s, m/s, m/s^2, J/kg, -, -, -, m/s^2].
    want : tuple of bool
        Which of the three to compute; the others are returned as None [-].
    constants : dict, optional
        :func:`available_energy_constants` of the same parameters, computed once [-].

    Returns
    -------
    tuple of numpy.ndarray
        E_A2G [J], dE_A2G/dm_b [J/kg], d^2E_A2G/dm_b^2 [J/kg^2].
    """
    return _available_terms(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                            energy_density, efficiency, rotor, profile, gravity, want, constants)


def available_energy_derivative(battery_mass, height, airframe_mass=5.5, distance=40e3, speed=25.0,
                                climb_speed=4.0, acceleration=2.0, energy_density=PAPER_ENERGY_DENSITY,
                                efficiency=PAPER_EFFICIENCY, rotor=None, profile="round-trip",
                                gravity=GRAVITY):
    """First derivative g(m_b) = dE_A2G/dm_b [J/kg] ([1], Eq. 8, corrected).

    .. math:: \\frac{\\partial E_{A2G}}{\\partial m_b} = \\rho_e\\eta_{DC-DC}
              - \\frac{\\partial E_{vF}}{\\partial m_b} - \\frac{\\partial E_{hF}}{\\partial m_b}

    The printed dE_vF/dm_b of [1] contains the term
    :math:`\\frac{V_v}{2}(\\zeta_1 - \\zeta_2) - \\frac{V_v g}{2a}(\\zeta_1 + \\zeta_2)`. The
    derivative of :math:`m(a+g)\\frac{V_v}{2a}\\zeta_1 + m(g-a)\\frac{V_v}{2a}\\zeta_2` contributes
    :math:`\\frac{V_v}{2a}[(a+g)\\zeta_1 + (g-a)\\zeta_2]
    = \\frac{V_v}{2}(\\zeta_1 - \\zeta_2) + \\frac{V_v g}{2a}(\\zeta_1 + \\zeta_2)`: the second
    sign must be ``+``. This function implements the correct derivative (checked against
    automatic differentiation in the tests). The other printed terms, and dE_hF/dm_b, are
    right.
    """
    return _available_terms(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                            energy_density, efficiency, rotor, profile, gravity, (False, True, False))[1]


def available_energy_second_derivative(battery_mass, height, airframe_mass=5.5, distance=40e3, speed=25.0,
                                       climb_speed=4.0, acceleration=2.0, energy_density=PAPER_ENERGY_DENSITY,
                                       efficiency=PAPER_EFFICIENCY, rotor=None, profile="round-trip",
                                       gravity=GRAVITY):
    """Second derivative d^2E_A2G/dm_b^2 [J/kg^2] ([1], Eq. 9).

    .. math:: \\frac{\\partial^2 E_{A2G}}{\\partial m_b^2} = -\\left(\\frac{\\partial^2 E_{vF}}{\\partial m_b^2}
              + \\frac{\\partial^2 E_{hF}}{\\partial m_b^2}\\right)
    """
    return _available_terms(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                            energy_density, efficiency, rotor, profile, gravity, (False, False, True))[2]


# --------------------------------------------------------------------------------------
# Hover time
# --------------------------------------------------------------------------------------
def hover_time(battery_mass, height, airframe_mass=5.5, distance=40e3, speed=25.0, climb_speed=4.0,
               acceleration=2.0, energy_density=PAPER_ENERGY_DENSITY, efficiency=PAPER_EFFICIENCY,
               rotor=None, profile="round-trip", gravity=GRAVITY):
    """Time the UAV can hover on E_A2G, E_A2G / P(0) with m = m0 + m_b [s] ([1], Fig. 2(c));
    negative where E_A2G < 0."""
    e = available_energy(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                         energy_density, efficiency, rotor, profile, gravity)
    return e / hover_power(_f(airframe_mass) + _f(battery_mass), rotor, gravity)


# The approximations (Eqs. 10-14) live in optim.model.energy_approx; re-exported for callers.
from optim.model.energy_approx import (  # noqa: E402
    approximate_optimum_battery_mass,
    available_energy_quadratic,
    horizontal_energy_approx,
    quadratic_coefficients,
    vertical_energy_approx,
    vertical_energy_taylor,
)
