"""The approximations of [1]: Eq. 10 (horizontal), Eqs. 11-12 (vertical), Eqs. 13-14 (quadratic E_A2G).

Each approximation is written once here and built from the exact terms of
:mod:`optim.model.energy` and :mod:`optim.model.propulsion` (no term is transcribed again).
Like those modules, every function broadcasts over numpy arrays and builds CasADi expressions
from CasADi symbols. The names are also reachable as ``optim.model.energy.<name>``.

Parameters common to this module
--------------------------------
mass, battery_mass, airframe_mass, height, distance, speed, climb_speed, energy_density, \
efficiency, rotor, profile, gravity
    The common parameters of :mod:`optim.model.energy`
    [kg, kg, kg, m, m, m/s, m/s, J/kg, -, -, -, m/s^2]; here ``climb_speed`` is the mean
    vertical speed V-bar_v of Eqs. 11-12, which [1] sets to V_v.
printed_second_derivative : bool
    Use h''(0) as printed in [1], with the sign error described in
    :func:`vertical_energy_taylor` [-].

Each function gives its result and unit in the summary line; the one-way profile halves
every propulsion term of the printed (round-trip) formulas.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eqs. 10-14 (full entry in
   :mod:`optim.model.link`).
"""

from __future__ import annotations

from optim.model.energy import (
    GRAVITY,
    PAPER_EFFICIENCY,
    PAPER_ENERGY_DENSITY,
    _cruise_power_terms,
    _f,
    _rotor,
    profile_legs,
)
from optim.model.propulsion import forward_profile_power, parasite_power, vertical_flight_power


def horizontal_energy_approx(mass, distance, speed, rotor=None, profile="round-trip", gravity=GRAVITY):
    """Approximate E_hF [J] with varsigma_1 ~ v0 / V ([1], Eq. 10); larger than the exact value.

    .. math:: E_{hF} \\approx \\frac{2P_0D}{V}\\left(1 + \\frac{3V^2}{U_{tip}^2}\\right)
              + \\frac{(1+k)m^2g^2D}{\\rho A V^2} + d_0\\rho s A V^2 D
    """
    r = _rotor(rotor)
    m, D, V = _f(mass), _f(distance), _f(speed)
    leg = (forward_profile_power(V, r) + parasite_power(V, r)) * D / V + 0.5 * _phi(D, V, r, gravity) * m ** 2
    return profile_legs(profile) * leg


def _phi(D, V, r, g):
    """Phi = (1 + k) g^2 D / (rho A V^2) of [1], Eq. 13: P1 (v0 / V) D / V = Phi m^2 / 2 (Eq. 10)."""
    return (1.0 + r.induced_power_correction) * g ** 2 * D / (r.air_density * r.disc_area * V ** 2)


# --------------------------------------------------------------------------------------
# Approximate vertical energy, Eqs. 11-12
# --------------------------------------------------------------------------------------
def vertical_energy_approx(mass, height, climb_speed=4.0, rotor=None, profile="round-trip", gravity=GRAVITY):
    """Approximate E_vF [J], the whole height flown at the mean vertical speed ([1], Eq. 11).

    .. math:: E_{vF} \\approx \\left(2P_2 + mg\\bar V_v + mg\\sqrt{\\bar V_v^2
              + \\frac{2mg}{\\rho A}}\\right)\\frac{H}{\\bar V_v}

    that is, twice (round trip) the vertical power of Eq. 3 at a = 0 times H / V-bar_v.
    """
    vv = _f(climb_speed)
    return profile_legs(profile) * vertical_flight_power(vv, 0.0, mass, rotor, gravity) * _f(height) / vv


def vertical_energy_taylor(airframe_mass, height, climb_speed=4.0, rotor=None, profile="round-trip",
                           gravity=GRAVITY, printed_second_derivative=False):
    """Taylor coefficients h(0) [J], h'(0) [J/kg], h''(0) [J/kg^2] of Eq. 11 at m_b = 0 ([1], Eq. 12).

    With :math:`\\zeta_3 = \\sqrt{\\bar V_v^2 + 2m_0g/(\\rho A)}`:

    .. math::
        h(0) = \\left(\\frac{\\delta}{4}\\rho sA\\Omega^3R^3 + 2k\\sqrt{\\frac{(m_0g)^3}{2\\rho A}}
               + m_0g\\bar V_v + m_0g\\zeta_3\\right)\\frac{H}{\\bar V_v}

        h'(0) = \\frac{3kgH}{2\\bar V_v}\\sqrt{\\frac{2m_0g}{\\rho A}} + gH + \\frac{gH\\zeta_3}{\\bar V_v}
                + \\frac{m_0g^2H}{\\bar V_v\\rho A\\zeta_3}

        h''(0) = \\frac{3kgH}{4\\bar V_v}\\sqrt{\\frac{2g}{m_0\\rho A}} + \\frac{2g^2H}{\\bar V_v\\rho A\\zeta_3}
                 - \\frac{m_0g^3H}{\\bar V_v\\rho^2A^2\\zeta_3^3}

    [1] prints the last term of h''(0) with a ``+`` sign. Differentiating
    :math:`m_0 g^2 H/(\\bar V_v\\rho A\\zeta_3)` gives
    :math:`g^2H/(\\bar V_v\\rho A\\zeta_3) - m_0g^3H/(\\bar V_v\\rho^2A^2\\zeta_3^3)`, so the sign is
    ``-``; ``printed_second_derivative=True`` reproduces the printed coefficient.
    """
    r = _rotor(rotor)
    m0, vv = _f(airframe_mass), _f(climb_speed)
    time = profile_legs(profile) * _f(height) / vv
    p, dp, d2p = _cruise_power_terms(m0, vv, r, gravity, printed_second_derivative)
    return time * p, time * dp, time * d2p



# --------------------------------------------------------------------------------------
# Quadratic approximation, Eqs. 13-14
# --------------------------------------------------------------------------------------
def quadratic_coefficients(height, airframe_mass=5.5, distance=40e3, speed=25.0, climb_speed=4.0,
                           energy_density=PAPER_ENERGY_DENSITY, efficiency=PAPER_EFFICIENCY, rotor=None,
                           profile="round-trip", gravity=GRAVITY, printed_second_derivative=False):
    """Coefficients c2 [J/kg^2] (< 0), c1 [J/kg], c0 [J] of E_A2G ~ c2 m_b^2 + c1 m_b + c0 ([1], Eq. 13).

    For the round trip, with :math:`\\Phi = (1+k)g^2D/(\\rho A V^2)`:

    .. math::
        E_{A2G} \\approx -\\left(\\tfrac12 h''(0) + \\Phi\\right)m_b^2
        + \\left(\\rho_e\\eta_{DC-DC} - h'(0) - 2\\Phi m_0\\right)m_b
        - \\frac{2P_0D}{V}\\left(1 + \\frac{3V^2}{U_{tip}^2}\\right) - \\Phi m_0^2 - h(0)
        - d_0\\rho sAV^2D

    The one-way profile halves every propulsion term.
    """
    r = _rotor(rotor)
    m0, D, V = _f(airframe_mass), _f(distance), _f(speed)
    half = profile_legs(profile) / 2.0
    h0, h1, h2 = vertical_energy_taylor(m0, height, climb_speed, r, profile, gravity, printed_second_derivative)
    phi = _phi(D, V, r, gravity)
    c2 = -(0.5 * h2 + half * phi)
    c1 = _f(energy_density) * _f(efficiency) - h1 - 2.0 * half * phi * m0
    c0 = -(horizontal_energy_approx(m0, D, V, r, profile, gravity) + h0)
    return c2, c1, c0


def available_energy_quadratic(battery_mass, height, airframe_mass=5.5, distance=40e3, speed=25.0,
                               climb_speed=4.0, energy_density=PAPER_ENERGY_DENSITY,
                               efficiency=PAPER_EFFICIENCY, rotor=None, profile="round-trip",
                               gravity=GRAVITY, printed_second_derivative=False):
    """Quadratic approximation of E_A2G [J] ([1], Eq. 13).

    .. math:: E_{A2G} \\approx c_2 m_b^2 + c_1 m_b + c_0
    """
    c2, c1, c0 = quadratic_coefficients(height, airframe_mass, distance, speed, climb_speed, energy_density,
                                        efficiency, rotor, profile, gravity, printed_second_derivative)
    mb = _f(battery_mass)
    return (c2 * mb + c1) * mb + c0


def approximate_optimum_battery_mass(height, airframe_mass=5.5, distance=40e3, speed=25.0, climb_speed=4.0,
                                     energy_density=PAPER_ENERGY_DENSITY, efficiency=PAPER_EFFICIENCY,
                                     rotor=None, profile="round-trip", gravity=GRAVITY,
                                     printed_second_derivative=False):
    """Closed-form approximate optimum m_b* [kg] ([1], Eq. 14), not clipped to [0, m_b,max].

    .. math:: m_b^* \\approx \\frac{\\rho_e\\eta_{DC-DC} - h'(0) - 2\\Phi m_0}{h''(0) + 2\\Phi}

    (printed as "n_b^*" in the extracted text of [1]).
    """
    c2, c1, _ = quadratic_coefficients(height, airframe_mass, distance, speed, climb_speed, energy_density,
                                       efficiency, rotor, profile, gravity, printed_second_derivative)
    return -c1 / (2.0 * c2)
