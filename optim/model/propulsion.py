"""Rotary-wing propulsion power: Zeng's level-flight model and the vertical-flight model.

The functions are pure and broadcast over numpy arrays of every numeric argument. Masses are
in kg, speeds in m/s, powers in W; the gravitational acceleration defaults to the 9.8 m/s^2
of [1].

Rotor parameters are bundled in ``catalogs/rotorcraft.toml``; :func:`reference_uav` returns
the UAV of the numerical section of [1] (airframe mass 5.5 kg, rotor of Table I of [2]).

References
----------
.. [1] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
.. [2] Y. Zeng, J. Xu, R. Zhang, "Energy Minimization for Wireless Communication With
   Rotary-Wing UAV", IEEE Trans. Wireless Commun. 18(4), 2329-2345, 2019.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from optim.errors import InputError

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
        Number of blades b [-] (informative).
    blade_chord : float
        Blade or aerofoil chord length c [m] (informative).
    fuselage_flat_plate_area : float
        Fuselage equivalent flat plate area S_FP [m^2] (informative).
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


@dataclass(frozen=True)
class Rotorcraft:
    """A catalog entry of ``catalogs/rotorcraft.toml``.

    Attributes
    ----------
    name : str
        Entry name (the TOML table name) [-].
    model : str
        Description [-].
    airframe_mass : float
        Mass without battery m0 [kg].
    max_battery_mass : float
        Largest battery mass the rotors can lift m_b,max [kg] (NaN where unknown).
    rotor : Rotor
        Rotor parameters [-].
    source : str
        Where the rotor parameters come from [-].
    airframe_mass_source : str
        Where the airframe mass comes from [-].
    """

    name: str
    model: str
    airframe_mass: float
    max_battery_mass: float
    rotor: Rotor
    source: str
    airframe_mass_source: str


# TOML key -> (Rotor field, required)
_ROTOR_KEYS = {
    "air_density_kg_m3": "air_density",
    "rotor_radius_m": "rotor_radius",
    "rotor_disc_area_m2": "disc_area",
    "blade_angular_velocity_rad_s": "blade_angular_velocity",
    "tip_speed_m_s": "tip_speed",
    "rotor_solidity": "solidity",
    "fuselage_drag_ratio": "fuselage_drag_ratio",
    "induced_power_correction": "induced_power_correction",
    "profile_drag_coefficient": "profile_drag_coefficient",
}
_OPTIONAL_ROTOR_KEYS = {
    "number_of_blades": "number_of_blades",
    "blade_chord_m": "blade_chord",
    "fuselage_flat_plate_area_m2": "fuselage_flat_plate_area",
}


def _number(path, entry, key, value, *, allow_zero=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{path}: [{entry}] {key}: '{value}' is not a number")
    value = float(value)
    if not math.isfinite(value) or (value < 0 if allow_zero else value <= 0):
        raise InputError(f"{path}: [{entry}] {key}: {value:g} is out of range; allowed: a finite number "
                         + (">= 0" if allow_zero else "> 0"))
    return value


def load_rotorcraft(path=None):
    """Read and check a rotorcraft catalog.

    Parameters
    ----------
    path : str or Path, optional
        TOML file; the bundled ``catalogs/rotorcraft.toml`` by default [-].

    Returns
    -------
    dict of str to Rotorcraft
        Entries by name, in file order [-].

    Raises
    ------
    InputError
        File missing, not TOML, metadata missing, a key missing or out of range.
    """
    from optim.catalog import catalog_dir

    path = Path(path) if path is not None else catalog_dir() / "rotorcraft.toml"
    try:
        with open(path, "rb") as handle:
            data = tomllib.load(handle)
    except FileNotFoundError:
        raise InputError(f"{path}: no such rotorcraft catalog file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, expected a rotorcraft catalog TOML file") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text") from None
    for key in ("catalog", "version"):
        if key not in data:
            raise InputError(f"{path}: top-level key '{key}' missing (a catalog carries catalog = "
                             "\"rotorcraft\" and version = \"...\")")
    if data["catalog"] != "rotorcraft":
        raise InputError(f"{path}: catalog = '{data['catalog']}', expected 'rotorcraft'")
    entries = {}
    for name, table in data.items():
        if not isinstance(table, dict):
            continue
        missing = [k for k in ("airframe_mass_kg", "source", *_ROTOR_KEYS) if k not in table]
        if missing:
            raise InputError(f"{path}: [{name}] missing key(s) " + ", ".join(missing))
        rotor_args = {field: _number(path, name, key, table[key]) for key, field in _ROTOR_KEYS.items()}
        for key, field in _OPTIONAL_ROTOR_KEYS.items():
            if key in table:
                value = _number(path, name, key, table[key])
                rotor_args[field] = int(value) if field == "number_of_blades" else value
        max_battery = table.get("max_battery_mass_kg")
        entries[name] = Rotorcraft(
            name=name,
            model=str(table.get("model", name)),
            airframe_mass=_number(path, name, "airframe_mass_kg", table["airframe_mass_kg"]),
            max_battery_mass=(math.nan if max_battery is None
                              else _number(path, name, "max_battery_mass_kg", max_battery)),
            rotor=Rotor(**rotor_args),
            source=str(table["source"]),
            airframe_mass_source=str(table.get("airframe_mass_source", table["source"])),
        )
    if not entries:
        raise InputError(f"{path}: no rotorcraft entries (expected tables such as [reference-uav])")
    return entries


def reference_uav(path=None):
    """The UAV of the numerical section of [1]: m0 = 5.5 kg with the rotor of [2], Table I.

    Parameters
    ----------
    path : str or Path, optional
        Rotorcraft catalog; the bundled one by default [-].

    Returns
    -------
    Rotorcraft
        Entry ``reference-uav`` [-].
    """
    entries = load_rotorcraft(path)
    if "reference-uav" not in entries:
        raise InputError(f"{path or 'catalogs/rotorcraft.toml'}: no [reference-uav] entry")
    return entries["reference-uav"]


def _rotor(rotor):
    return Rotor() if rotor is None else rotor


def blade_profile_power(rotor=None):
    """Blade profile power in hover P0 ([2], Eq. 64; [1], after Eq. 2).

    Parameters
    ----------
    rotor : Rotor, optional
        Rotor parameters; :class:`Rotor` defaults ([2], Table I) if omitted [-].

    Returns
    -------
    float
        P0 [W].

    Notes
    -----
    .. math:: P_0 = \\frac{\\delta}{8} \\rho s A \\Omega^3 R^3
    """
    r = _rotor(rotor)
    return (r.profile_drag_coefficient / 8.0 * r.air_density * r.solidity * r.disc_area
            * r.blade_angular_velocity ** 3 * r.rotor_radius ** 3)


def induced_power_hover(mass, rotor=None, gravity=GRAVITY):
    """Induced power in hover P1 = P_i ([2], Eq. 64; [1], after Eq. 2).

    Parameters
    ----------
    mass : array_like
        Total mass m [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    numpy.ndarray
        P1 [W].

    Notes
    -----
    .. math:: P_1 = (1 + k) \\sqrt{\\frac{(m g)^3}{2 \\rho A}}
    """
    r = _rotor(rotor)
    weight = np.asarray(mass, dtype=float) * gravity
    return (1.0 + r.induced_power_correction) * weight ** 1.5 / np.sqrt(2.0 * r.air_density * r.disc_area)


def induced_velocity_hover(mass, rotor=None, gravity=GRAVITY):
    """Mean rotor induced velocity in hover v0 ([2], Eq. 64; [1], after Eq. 2).

    Parameters
    ----------
    mass : array_like
        Total mass m [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    numpy.ndarray
        v0 [m/s].

    Notes
    -----
    .. math:: v_0 = \\sqrt{\\frac{m g}{2 \\rho A}}
    """
    r = _rotor(rotor)
    return np.sqrt(np.asarray(mass, dtype=float) * gravity / (2.0 * r.air_density * r.disc_area))


def induced_velocity_factor(speed, mass, rotor=None, gravity=GRAVITY):
    """Induced-velocity factor of forward flight varsigma_1 ([1], after Eq. 7).

    Parameters
    ----------
    speed : array_like
        Horizontal speed V [m/s].
    mass : array_like
        Total mass m [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    numpy.ndarray
        varsigma_1 = v_i / v0 [-]; 1 in hover.

    Notes
    -----
    .. math:: \\varsigma_1 = \\left(\\sqrt{1 + \\frac{V^4}{4 v_0^4}} - \\frac{V^2}{2 v_0^2}\\right)^{1/2}
              = \\left(\\sqrt{1 + x^2} + x\\right)^{-1/2}, \\quad x = \\frac{V^2}{2 v_0^2}

    The second form avoids the cancellation of the first at high speed.
    """
    v0 = induced_velocity_hover(mass, rotor, gravity)
    x = np.asarray(speed, dtype=float) ** 2 / (2.0 * v0 ** 2)
    return 1.0 / np.sqrt(np.sqrt(1.0 + x * x) + x)


def level_flight_power(speed, mass, rotor=None, gravity=GRAVITY):
    """Propulsion power of straight level flight at speed V ([1], Eq. 2; [2], Eq. 12).

    Parameters
    ----------
    speed : array_like
        Horizontal speed V [m/s].
    mass : array_like
        Total mass m = m0 + m_b [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    numpy.ndarray
        P(V) [W].

    Notes
    -----
    .. math:: P(V) = P_0 \\left(1 + \\frac{3V^2}{U_{tip}^2}\\right)
              + P_1 \\left(\\sqrt{1 + \\frac{V^4}{4v_0^4}} - \\frac{V^2}{2v_0^2}\\right)^{1/2}
              + \\frac{d_0 \\rho s A V^3}{2}

    with :math:`P_1 = (1+k)\\sqrt{(mg)^3/(2\\rho A)}`: [1] scales Zeng's weight W to m g, so P1
    grows as (m g)^1.5.
    """
    r = _rotor(rotor)
    v = np.asarray(speed, dtype=float)
    return (blade_profile_power(r) * (1.0 + 3.0 * v ** 2 / r.tip_speed ** 2)
            + induced_power_hover(mass, r, gravity) * induced_velocity_factor(v, mass, r, gravity)
            + 0.5 * r.fuselage_drag_ratio * r.air_density * r.solidity * r.disc_area * v ** 3)


def hover_power(mass, rotor=None, gravity=GRAVITY):
    """Hovering power P(0) ([1], Eq. 2 at V = 0, used in Eq. 5).

    Parameters
    ----------
    mass : array_like
        Total mass m [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    numpy.ndarray
        P(0) = P0 + P1 [W].
    """
    return blade_profile_power(rotor) + induced_power_hover(mass, rotor, gravity)


def hover_power_derivatives(mass, rotor=None, gravity=GRAVITY):
    """First and second derivative of the hovering power with respect to the mass.

    Parameters
    ----------
    mass : array_like
        Total mass m [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    tuple of numpy.ndarray
        dP(0)/dm [W/kg] and d^2P(0)/dm^2 [W/kg^2].

    Notes
    -----
    .. math:: \\frac{dP(0)}{dm} = \\frac{3}{2}\\frac{P_1}{m}, \\quad
              \\frac{d^2P(0)}{dm^2} = \\frac{3}{4}\\frac{P_1}{m^2}
    """
    m = np.asarray(mass, dtype=float)
    p1 = induced_power_hover(m, rotor, gravity)
    return 1.5 * p1 / m, 0.75 * p1 / m ** 2


def vertical_flight_power(climb_speed, acceleration, mass, rotor=None, gravity=GRAVITY):
    """Propulsion power of vertical flight ([1], Eq. 3, after its ref. [16]).

    Parameters
    ----------
    climb_speed : array_like
        Vertical speed V_v (instantaneous) [m/s].
    acceleration : array_like
        Vertical acceleration a (> 0 accelerating upwards, < 0 decelerating) [m/s^2].
    mass : array_like
        Total mass m [kg].
    rotor : Rotor, optional
        Rotor parameters [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    numpy.ndarray
        P_v(V_v, a) [W].

    Notes
    -----
    .. math:: P_v = P_2 + \\frac{T}{2}\\left(V_v + \\sqrt{V_v^2 + \\frac{2T}{\\rho A}}\\right),
              \\quad T = m (a + g), \\quad P_2 = P_0 + k\\sqrt{\\frac{(m g)^3}{2\\rho A}}

    P2 keeps the weight m g (not the thrust T), as printed in [1].
    """
    r = _rotor(rotor)
    m = np.asarray(mass, dtype=float)
    vv = np.asarray(climb_speed, dtype=float)
    rho_a = r.air_density * r.disc_area
    thrust = m * (np.asarray(acceleration, dtype=float) + gravity)
    p2 = blade_profile_power(r) + r.induced_power_correction * (m * gravity) ** 1.5 / np.sqrt(2.0 * rho_a)
    return p2 + 0.5 * thrust * (vv + np.sqrt(vv ** 2 + 2.0 * thrust / rho_a))
