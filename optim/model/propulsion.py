"""Rotary-wing propulsion power: Zeng's level-flight model and the vertical-flight model.

The functions are pure and written once for two backends (:mod:`optim.model._xp`): they
broadcast over numpy arrays of every numeric argument and build expressions from CasADi
symbols (IPOPT, automatic differentiation). Masses are in kg, speeds in m/s, powers in W; the
gravitational acceleration defaults to the 9.8 m/s^2 of [1].

Each term of the power model is written once:

- :func:`blade_profile_power` P0 and :func:`forward_profile_power` P0 (1 + 3V^2/U_tip^2);
- :func:`ideal_induced_power` sqrt((m g)^3 / (2 rho A)), from which P1 = (1 + k) x it
  (:func:`induced_power_hover`) and the P2 = P0 + k x it of vertical flight
  (:func:`vertical_base_power`) are made;
- :func:`parasite_power` d0 rho s A V^3 / 2 (fuselage drag).

Rotor parameters of catalog entries are read by :mod:`optim.rotorcraft_catalog`.

Parameters common to this module
--------------------------------
speed : array_like or casadi.SX
    Horizontal speed V [m/s].
mass : array_like or casadi.SX
    Total mass m = m0 + m_b [kg].
rotor : Rotor, optional
    Rotor and fuselage parameters; the :class:`Rotor` defaults ([2], Table I) if None [-].
gravity : float
    Gravitational acceleration g; :data:`GRAVITY` (9.8, as in [1]) by default [m/s^2].

A function taking only these documents its result alone: the quantity and its unit in the
summary line, the equation below it. Every function returns a numpy.ndarray (a float for
:func:`blade_profile_power`) for numpy arguments and a casadi.SX for CasADi ones.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eqs. 2-3 (full entry in
   :mod:`optim.model.link`).
.. [2] Y. Zeng, J. Xu, R. Zhang, "Energy Minimization for Wireless Communication With
   Rotary-Wing UAV", IEEE Trans. Wireless Commun. 18(4), 2329-2345, 2019,
   :doi:`10.1109/TWC.2019.2902559` (Eq. 12, Eq. 64, Table I).
"""

from __future__ import annotations

from dataclasses import dataclass

from optim.model import _xp as xp

#: Gravitational acceleration used by [1] [m/s^2].
GRAVITY = 9.8


@dataclass(frozen=True)
class Rotor:
    """Rotor and fuselage parameters of Zeng's rotary-wing power model ([2], Table I).

    Attributes
    ----------
    air_density : float
        Air density rho [kg/m^3].
    rotor_radius : float
        Rotor radius R [m].
    disc_area : float
        Rotor disc area A [m^2].
    blade_angular_velocity : float
        Blade angular velocity Omega [rad/s].
    tip_speed : float
        Tip speed of the rotor blade U_tip [m/s].
    solidity : float
        Rotor solidity s [-].
    fuselage_drag_ratio : float
        Fuselage drag ratio d0 [-].
    induced_power_correction : float
        Incremental correction factor to induced power k [-].
    profile_drag_coefficient : float
        Profile drag coefficient delta [-].
    number_of_blades : int
        Number of blades b (informative) [-].
    blade_chord : float
        Blade or aerofoil chord length c (informative) [m].
    fuselage_flat_plate_area : float
        Fuselage equivalent flat plate area S_FP (informative) [m^2].
    """

    air_density: float = 1.225
    rotor_radius: float = 0.4
    disc_area: float = 0.503
    blade_angular_velocity: float = 300.0
    tip_speed: float = 120.0
    solidity: float = 0.05
    fuselage_drag_ratio: float = 0.6
    induced_power_correction: float = 0.1
    profile_drag_coefficient: float = 0.012
    number_of_blades: int = 4
    blade_chord: float = 0.0157
    fuselage_flat_plate_area: float = 0.0151


def _rotor(rotor):
    return Rotor() if rotor is None else rotor


def blade_profile_power(rotor=None):
    """Blade profile power in hover P0 [W] ([2], Eq. 64; [1], after Eq. 2).

    .. math:: P_0 = \\frac{\\delta}{8} \\rho s A \\Omega^3 R^3
    """
    r = _rotor(rotor)
    return (r.profile_drag_coefficient / 8.0 * r.air_density * r.solidity * r.disc_area
            * r.blade_angular_velocity ** 3 * r.rotor_radius ** 3)


def forward_profile_power(speed, rotor=None):
    """Blade profile power at horizontal speed V [W], the first term of [1], Eq. 2 ([2], Eq. 12).

    .. math:: P_0 \\left(1 + \\frac{3V^2}{U_{tip}^2}\\right)
    """
    r = _rotor(rotor)
    v = xp.asarray(speed)
    return blade_profile_power(r) * (1.0 + 3.0 * v ** 2 / r.tip_speed ** 2)


def parasite_power(speed, rotor=None):
    """Fuselage drag (parasite) power [W], the last term of [1], Eq. 2 ([2], Eq. 12).

    .. math:: \\frac{d_0 \\rho s A V^3}{2}
    """
    r = _rotor(rotor)
    v = xp.asarray(speed)
    return 0.5 * r.fuselage_drag_ratio * r.air_density * r.solidity * r.disc_area * v ** 3


def ideal_induced_power(mass, rotor=None, gravity=GRAVITY):
    """Momentum-theory induced power of hover X(m) [W] ([1], after Eqs. 2 and 3).

    .. math:: X(m) = \\sqrt{\\frac{(m g)^3}{2 \\rho A}}

    from which P1 = (1 + k) X and P2 = P0 + k X are made.
    """
    r = _rotor(rotor)
    weight = xp.asarray(mass) * gravity
    return weight * xp.sqrt(weight) / xp.sqrt(2.0 * r.air_density * r.disc_area)


def ideal_induced_power_derivatives(mass, rotor=None, gravity=GRAVITY):
    """First and second mass derivatives of :func:`ideal_induced_power`, dX/dm [W/kg] and d^2X/dm^2 [W/kg^2].

    .. math:: X \\propto m^{3/2}: \\quad X' = \\frac{3}{2}\\frac{X}{m}
              = \\frac{3 g \\sqrt{m g}}{2\\sqrt{2\\rho A}}, \\quad X'' = \\frac{3}{4}\\frac{X}{m^2}
    """
    r = _rotor(rotor)
    c = gravity / xp.sqrt(2.0 * r.air_density * r.disc_area)
    root_weight = xp.sqrt(xp.asarray(mass) * gravity)
    return 1.5 * c * root_weight, 0.75 * c * gravity / root_weight


def induced_power_hover(mass, rotor=None, gravity=GRAVITY):
    """Induced power in hover P1 = P_i [W] ([2], Eq. 64; [1], after Eq. 2).

    .. math:: P_1 = (1 + k) \\sqrt{\\frac{(m g)^3}{2 \\rho A}}
    """
    return (1.0 + _rotor(rotor).induced_power_correction) * ideal_induced_power(mass, rotor, gravity)


def vertical_base_power(mass, rotor=None, gravity=GRAVITY):
    """The P2 of vertical flight [W] ([1], Eq. 3).

    .. math:: P_2 = P_0 + k\\sqrt{\\frac{(m g)^3}{2\\rho A}}

    P2 keeps the weight m g (not the thrust), as printed in [1].
    """
    r = _rotor(rotor)
    return blade_profile_power(r) + r.induced_power_correction * ideal_induced_power(mass, r, gravity)


def induced_velocity_hover(mass, rotor=None, gravity=GRAVITY):
    """Mean rotor induced velocity in hover v0 [m/s] ([2], Eq. 64; [1], after Eq. 2).

    .. math:: v_0 = \\sqrt{\\frac{m g}{2 \\rho A}}
    """
    r = _rotor(rotor)
    return xp.sqrt(xp.asarray(mass) * gravity / (2.0 * r.air_density * r.disc_area))


def induced_velocity_factor(speed, mass, rotor=None, gravity=GRAVITY):
    """Induced-velocity factor of forward flight varsigma_1 = v_i / v0 [-] ([1], after Eq. 7); 1 in hover.

    .. math:: \\varsigma_1 = \\left(\\sqrt{1 + \\frac{V^4}{4 v_0^4}} - \\frac{V^2}{2 v_0^2}\\right)^{1/2}
              = \\left(\\sqrt{1 + x^2} + x\\right)^{-1/2}, \\quad x = \\frac{V^2}{2 v_0^2}

    The second form avoids the cancellation of the first at high speed.
    """
    v0 = induced_velocity_hover(mass, rotor, gravity)
    x = xp.asarray(speed) ** 2 / (2.0 * v0 ** 2)
    return 1.0 / xp.sqrt(xp.sqrt(1.0 + x * x) + x)


def forward_induced_power_derivatives(speed, mass, rotor=None, gravity=GRAVITY, second=True):
    """The induced term P1 varsigma_1 of [1], Eq. 2 and its mass derivatives (the E_hF part of Eq. 8).

    Parameters
    ----------
    speed, mass, rotor, gravity
        Common parameters of this module [m/s, kg, -, m/s^2].
    second : bool
        Compute the second derivative (None otherwise) [-].

    Returns
    -------
    tuple
        First and second derivative of P1 varsigma_1 in m (the term itself is evaluated by
        :func:`level_flight_power`) [W/kg], [W/kg^2].

    Notes
    -----
    With :math:`w = m g/(\\rho A) = 2v_0^2` and :math:`\\varsigma_2 = \\sqrt{w^2 + V^4}`,

    .. math:: P_1\\varsigma_1 = \\frac{(1+k) g}{\\sqrt 2}\\, m u, \\quad
              u = \\sqrt{\\varsigma_2 - V^2} = \\frac{w}{\\sqrt{\\varsigma_2 + V^2}}

    (the second form of u is free of cancellation); the derivatives follow from
    :math:`u' = \\varsigma_2'/(2u)`, :math:`\\varsigma_2' = w w'/\\varsigma_2`.
    """
    r = _rotor(rotor)
    m, v = xp.asarray(mass), xp.asarray(speed)
    dw = gravity / (r.air_density * r.disc_area)
    w = m * dw
    v2 = v * v
    s2 = xp.sqrt(w * w + v2 * v2)
    u = w / xp.sqrt(s2 + v2)
    du = (0.5 * dw) * w / (s2 * u)  # varsigma_2' / (2u), varsigma_2' = w w' / varsigma_2
    ci = (1.0 + r.induced_power_correction) * gravity / 2.0 ** 0.5
    if not second:
        return ci * (u + m * du), None
    d2s2 = dw * dw * v2 * v2 / (s2 * s2 * s2)
    d2u = (0.5 * d2s2 - du * du) / u
    return ci * (u + m * du), ci * (2.0 * du + m * d2u)


def level_flight_power(speed, mass, rotor=None, gravity=GRAVITY):
    """Propulsion power of straight level flight at speed V, P(V) [W] ([1], Eq. 2; [2], Eq. 12).

    .. math:: P(V) = P_0 \\left(1 + \\frac{3V^2}{U_{tip}^2}\\right)
              + P_1 \\left(\\sqrt{1 + \\frac{V^4}{4v_0^4}} - \\frac{V^2}{2v_0^2}\\right)^{1/2}
              + \\frac{d_0 \\rho s A V^3}{2}

    with :math:`P_1 = (1+k)\\sqrt{(mg)^3/(2\\rho A)}`: [1] scales Zeng's weight W to m g, so P1
    grows as (m g)^1.5.
    """
    r = _rotor(rotor)
    return (forward_profile_power(speed, r)
            + induced_power_hover(mass, r, gravity) * induced_velocity_factor(speed, mass, r, gravity)
            + parasite_power(speed, r))


def hover_power(mass, rotor=None, gravity=GRAVITY):
    """Hovering power P(0) = P0 + P1 [W] ([1], Eq. 2 at V = 0, used in Eq. 5)."""
    return blade_profile_power(rotor) + induced_power_hover(mass, rotor, gravity)


def hover_power_derivatives(mass, rotor=None, gravity=GRAVITY):
    """First and second mass derivatives of the hovering power, dP(0)/dm [W/kg] and d^2P(0)/dm^2 [W/kg^2].

    .. math:: \\frac{dP(0)}{dm} = \\frac{3}{2}\\frac{P_1}{m}, \\quad
              \\frac{d^2P(0)}{dm^2} = \\frac{3}{4}\\frac{P_1}{m^2}
    """
    scale = 1.0 + _rotor(rotor).induced_power_correction
    d1, d2 = ideal_induced_power_derivatives(mass, rotor, gravity)
    return scale * d1, scale * d2


def vertical_flight_power(climb_speed, acceleration, mass, rotor=None, gravity=GRAVITY):
    """Propulsion power of vertical flight ([1], Eq. 3, after its ref. [16]).

    Parameters
    ----------
    climb_speed : array_like or casadi.SX
        Vertical speed V_v (instantaneous) [m/s].
    acceleration : array_like or casadi.SX
        Vertical acceleration a (> 0 accelerating upwards, < 0 decelerating) [m/s^2].
    mass, rotor, gravity
        Common parameters of this module [kg, -, m/s^2].

    Returns
    -------
    numpy.ndarray or casadi.SX
        P_v(V_v, a) [W].

    Notes
    -----
    .. math:: P_v = P_2 + \\frac{T}{2}\\left(V_v + \\sqrt{V_v^2 + \\frac{2T}{\\rho A}}\\right),
              \\quad T = m (a + g)

    with P2 of :func:`vertical_base_power`.
    """
    r = _rotor(rotor)
    m, vv = xp.asarray(mass), xp.asarray(climb_speed)
    thrust = m * (xp.asarray(acceleration) + gravity)
    return (vertical_base_power(m, r, gravity)
            + 0.5 * thrust * (vv + xp.sqrt(vv ** 2 + 2.0 * thrust / (r.air_density * r.disc_area))))
