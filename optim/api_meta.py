"""What a result assumed: one flat metadata dict per result, computed by the API.

Every result of the public API carries the models that produced it (``DataFrame.attrs["meta"]``,
``DesignResult.meta``, ``SimulationResult.meta``): the sun, the payload reading, the hop rule, the
radio bound, the battery and panel model and the catalogs. The command line prints it as one
"Assumed:" line over each table and appends it as ``assumed_*`` columns to CSV and JSON
(:mod:`optim.cli.tables`); a new model option only adds a key here. Standard library only.
"""

from __future__ import annotations

import numbers


def catalog_name(frame):
    """``bundled`` for a bundled catalog, else the path(s) it was read from (for result metadata) [-]."""
    from optim import catalog

    path = str(frame.attrs.get("catalog", {}).get("path", "frame"))
    for kind in ("drones", "cells"):
        path = path.replace(str(catalog.catalog_dir() / f"{kind}.csv"), "bundled")
    return path


def meta(*, payload_model="speed", hops_rule="ceil", sun="constant", irradiance_w_m2=1000.0, site=None,
         start=None, irradiance_csv=None, radio=None, radio_range_km=None, relay="ground", resize_battery=None,
         exponent=1.0, panel_area_cm2=(100.0,), panel_tiles=None, charge_efficiency=1.0, drones=None, cells=None,
         **extra):
    """The metadata dict of one result.

    Parameters
    ----------
    payload_model : {"speed", "time"}
        What a payload shortens [-].
    hops_rule : {"ceil", "paper"}
        Hop count rule: Eq. 2 of [1] or Table 3's floor(D/s)+1 [-].
    sun : {"constant", "clear-sky", "series"}
        Sun model [-].
    irradiance_w_m2 : float
        Constant-sun irradiance [W/m^2].
    site : tuple or str, optional
        Site of the clear sky [deg], [deg], [m].
    start : str, optional
        First departure, ISO 8601 [-].
    irradiance_csv : str, optional
        Measured irradiance series [-].
    radio : str, optional
        Radio module whose link budget bounds the hop [-].
    radio_range_km : float, optional
        The radio bound on the hop (fixed or from the link budget) [km].
    relay : {"ground", "hover"}
        Relay placement [-].
    resize_battery : tuple, optional
        Battery mass range (LO, HI) as fractions of the stock battery [-].
    exponent : float
        Mass exponent of the datasheet power model [-].
    panel_area_cm2 : float or sequence of float
        Panel areas [cm^2].
    panel_tiles : sequence of int, optional
        Cells per panel instead of areas [-].
    charge_efficiency : float
        Fraction of the panel power stored [-].
    drones, cells : str
        Catalog names (:func:`catalog_name`) [-].
    **extra
        Further keys (a weather file, a quantile, ...) kept as given [-].

    Returns
    -------
    dict
        Flat JSON-safe dict [-].
    """
    if isinstance(site, (tuple, list)):
        site = ",".join(f"{v:g}" for v in site)
    if radio:
        bound = "link-budget"
    elif radio_range_km is not None:
        bound = "fixed"
    else:
        bound = "none"
    areas = (panel_area_cm2,) if isinstance(panel_area_cm2, numbers.Real) else tuple(panel_area_cm2 or ())
    out = {
        "sun": sun,
        "irradiance_w_m2": float(irradiance_w_m2) if sun == "constant" else None,
        "site": site if sun != "constant" else None,
        "start": None if start is None else str(start),
        "irradiance_csv": None if irradiance_csv is None else str(irradiance_csv),
        "payload_model": payload_model,
        "hops_rule": hops_rule,
        "radio_bound": bound,
        "radio": radio or None,
        "radio_range_km": None if radio_range_km is None else float(radio_range_km),
        "relay": relay,
        "battery_model": "stock" if resize_battery is None else
                         f"resized {resize_battery[0]:g}-{resize_battery[1]:g} x stock",
        "power_exponent": float(exponent),
        "panel": ("tiles " + " ".join(map(str, panel_tiles))) if panel_tiles else
                 ("area_cm2 " + " ".join(f"{a:g}" for a in areas)),
        "charge_efficiency": float(charge_efficiency),
        "drones_catalog": drones or "bundled",
        "cells_catalog": cells or "bundled",
    }
    out.update(extra)
    return out


def implausible(*, distance_km, payload_kg, masses_kg=(), ranges_km=(), one=None):
    """Warnings for legal values that look like unit slips; the computation still runs.

    Parameters
    ----------
    distance_km : float
        Chain length [km].
    payload_kg : float
        Payload per drone [kg].
    masses_kg : sequence of float
        Own masses of the drones considered (NaN where unknown) [kg].
    ranges_km : sequence of float
        Flight ranges of the drones considered (NaN where unknown) [km].
    one : str, optional
        The drone's name when a single drone is considered [-].

    Returns
    -------
    list of str
        One sentence per suspicious value [-].
    """
    masses = [float(m) for m in masses_kg if m == m]
    ranges = [float(r) for r in ranges_km if r == r]
    who = one or "every drone with a known mass"
    out = []
    if payload_kg > 0 and masses and payload_kg > max(masses):
        out.append(f"payload {payload_kg:g} kg is above the own mass of {who} ({max(masses):g} kg): "
                   "is it in grams?")
    if ranges and distance_km < min(ranges):
        where = one or "every drone"
        out.append(f"distance {distance_km:g} km is below one hop of {where} (flight range {min(ranges):.3g} km): "
                   "is it in metres?")
    return out
