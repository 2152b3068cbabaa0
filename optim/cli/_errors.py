"""Library parameter names -> command-line flags, for the one-line error report.

The library (:mod:`optim.api`, the design and model layers) names the parameter at fault in
:attr:`optim.errors.InputError.parameter`; only the command line knows its flags. A name
listed here maps to its flag; any other identifier ``some_name`` maps to ``--some-name``; a
name that is not an identifier (``radio frequency [Hz]``, a spec key) is shown as it is.
"""

from __future__ import annotations

import re

#: API keyword or model field -> flag, where the flag is not simply the hyphenated name.
FLAG_FOR = {
    "distance_km": "--distance", "distance": "--distance",
    "payload_kg": "--payload", "payload": "--payload",
    "max_tjt_h": "--max-tjt", "max_tjt": "--max-tjt",
    "budget_usd": "--budget",
    "panel_area_cm2": "--panel-area", "panel_area": "--panel-area", "panel_areas": "--panel-area",
    "charging_cost_usd": "--charging-cost", "charging_system_cost": "--charging-cost",
    "antenna_height_m": "--antenna-height", "hover_height_m": "--hover-height",
    "min_energy_kj": "--min-energy", "min_e_a2g": "--min-energy",
    "resize_battery": "--resize-battery", "resize": "--resize-battery",
    "height_m": "--height", "battery_cost_usd_per_wh": "--battery-cost", "battery_cost_per_Wh": "--battery-cost",
    "airframe_mass_kg": "--airframe-mass", "speed_m_s": "--speed", "climb_speed_m_s": "--climb-speed",
    "accel_m_s2": "--accel", "acceleration": "--accel", "energy_density_wh_kg": "--energy-density",
    "dc_efficiency": "--dc-efficiency", "efficiency": "--dc-efficiency",
    "max_battery_mass_kg": "--max-battery-mass",
    "irradiance_w_m2": "--irradiance-W-m2", "tilt_deg": "--tilt", "azimuth_deg": "--azimuth",
    "gantt_png": "--gantt", "hops_rule": "--hops", "sort": "--sort", "radio_range": "--radio-range-km",
    "panel_tiles": "--panel-tiles", "panel_area_range_cm2": "--panel-area-range", "max_panel_area_cm2": "--max-panel-area",
    "panel_price_usd_per_m2": "--panel-price", "areal_density_kg_m2": "--areal-density",
    "sql": "SQL",  # optim query's SQL argument
}

#: API keywords set by a positional argument whose value the message already names (``optim query DIR``,
#: ``optim report DIR``): the message is shown without them.
POSITIONAL = frozenset(("folder",))

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def flag_for(parameter):
    """The flag that sets ``parameter`` (``max_tjt`` -> ``--max-tjt``) [-]."""
    if parameter in FLAG_FOR:
        return FLAG_FOR[parameter]
    if _IDENTIFIER.match(str(parameter)):
        return "--" + str(parameter).replace("_", "-")
    return str(parameter)


def describe(exc):
    """The message of an :class:`optim.errors.OptimError` with its parameter shown as a flag [-]."""
    if not hasattr(exc, "render"):
        return str(exc)
    parameter = exc.parameter
    return exc.render(None if parameter is None or parameter in POSITIONAL else flag_for(parameter), flag_for)
