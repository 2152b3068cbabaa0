"""Rotorcraft catalog reader: ``catalogs/rotorcraft.toml`` to :class:`Rotorcraft` entries.

The I/O layer next to :mod:`optim.catalog`; the physics of the entries' rotors lives in
:mod:`optim.model.propulsion`. :func:`reference_uav` returns the UAV of the numerical
section of [1] (airframe mass 5.5 kg, rotor of Table I of [2]).

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Section IV (full entry in
   :mod:`optim.model.link`).
.. [2] Zeng, Xu, Zhang, 2019, :doi:`10.1109/TWC.2019.2902559`, Table I (full entry in
   :mod:`optim.model.propulsion`).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from optim.errors import InputError
from optim.model.propulsion import Rotor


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
        Largest battery mass the rotors can lift m_b,max (NaN where unknown) [kg].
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

