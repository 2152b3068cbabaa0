"""Printing results as a table, CSV or JSON (one place for every command)."""

from __future__ import annotations

import datetime
import decimal
import json
import math
import sys


def _clean(value):
    """Make a value JSON-safe: NaN/inf/NaT/NA -> null, numpy scalars and arrays -> Python, dates and
    times -> ISO 8601 text, decimals -> float, any other object (an interval, bytes) -> its text."""
    if type(value).__name__ in ("NaTType", "NAType"):
        return None
    if hasattr(value, "tolist") and hasattr(value, "ndim") and value.ndim > 0:  # numpy array (a list column)
        value = value.tolist()
    elif hasattr(value, "item") and not isinstance(value, (list, dict, str)):
        try:
            value = value.item()
        except (ValueError, AttributeError):
            pass
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (datetime.date, datetime.time)):
        return value.isoformat()
    if isinstance(value, decimal.Decimal):
        return _clean(float(value))
    if isinstance(value, (bytes, bytearray)):
        return value.decode("utf-8", "backslashreplace")
    return str(value)


def to_json(obj):
    """Serialise records or a dict as JSON with NaN written as null."""
    return json.dumps(_clean(obj), indent=2, allow_nan=False)


def records(frame):
    """DataFrame -> list of dicts with JSON-safe values (NaN -> None)."""
    return [_clean(r) for r in frame.to_dict(orient="records")]


def _is_nested(value):
    return isinstance(value, (list, tuple, dict)) or (hasattr(value, "ndim") and getattr(value, "ndim", 0) > 0)


def nested_as_json(frame):
    """``frame`` with each list, array, struct or map cell as its JSON text (``[1, 2, 3]``, ``{"a": 1.5}``).

    CSV and table output would print numpy's text of an array (``[1 2 3]``, a nested one as
    ``[array([1, 2], dtype=int32) ...]``) and Python's of a dict (``{'a': 1.5}``) [-].
    """
    out = None
    for name in frame.columns[[dt == object for dt in frame.dtypes]]:
        col = frame[name]
        if any(_is_nested(v) for v in col):
            out = frame.copy() if out is None else out
            out[name] = [json.dumps(_clean(v), allow_nan=False) if _is_nested(v) else v for v in col]
    return frame if out is None else out


def missing_as_dash(frame):
    """``frame`` with the missing values of its text, integer and boolean columns as ``-``.

    ``to_string(na_rep="-")`` dashes a float NaN only: a NULL of ``optim query`` printed as ``None`` in a text
    column and ``<NA>`` in an integer one, beside ``-`` in a float one [-].
    """
    out = None
    for i in range(frame.shape[1]):
        column = frame.iloc[:, i]
        if column.dtype.kind in "fcmM":  # floats: na_rep; dates and durations: their own NaT
            continue
        missing = column.isna().to_numpy(dtype=bool)
        if missing.any():
            out = frame.copy() if out is None else out
            out.isetitem(i, column.astype(object).where(~missing, "-"))
    return frame if out is None else out


def emit(frame, fmt, *, stream=None, floatfmt="{:.2f}", title=None):
    """Print a DataFrame as ``table``, ``csv`` or ``json`` (nested values as JSON in all three)."""
    stream = stream or sys.stdout
    if fmt == "json":
        stream.write(to_json(records(frame)) + "\n")
        return
    frame = nested_as_json(frame)
    if fmt == "csv":
        frame.to_csv(stream, index=False, float_format="%.10g")
    else:
        if title:
            stream.write(title + "\n")
        if frame.empty:
            stream.write("(no rows)\n")
            return
        text = missing_as_dash(frame).to_string(
            index=False,
            na_rep="-",
            # fixed-point of 1e300 is a 300-digit column: huge values in exponent form
            float_format=lambda v: floatfmt.format(v) if not abs(v) >= 1e15 else f"{v:.4g}",
        )
        stream.write(text + "\n")


# ---- what was assumed --------------------------------------------------------------------------

#: Width the default tables and header lines fit in [characters].
WIDTH = 120

_HOPS = {"ceil": "hops = ceil(D / hop) (Eq. 2 of [1])", "paper": "hops = floor(D / s) + 1 (Table 3 of [1])"}
_PAYLOAD = {"speed": "payload shortens the speed (Table 6 of [1])",
            "time": "payload shortens the flight time (text of [1])"}


def _when(meta):
    """When the chain starts: one start, or a window of starts ranked by a quantile."""
    window = meta.get("start_window")
    if window:
        q = meta.get("quantile") or 0.9
        return (f"{meta.get('start_step') or 'hourly'} starts {window[0]} to {window[-1]}, ranked by the "
                f"P{100 * q:g} TJT (median and worst reported)")
    return f"from {meta.get('start')}" + (f" ({meta['start_rule']})" if meta.get("start_rule") else "")


def _orientation(meta):
    tilt = meta.get("tilt_deg") or 0.0
    return "flat" if not tilt else f"tilted {tilt:g} deg towards azimuth {meta.get('azimuth_deg', 180.0):g} deg"


def _sun(meta):
    if meta.get("sun") == "clear-sky":
        text = f"sun: clear sky (pvlib{' ' + meta['clear_sky_model'] if meta.get('clear_sky_model') else ''}) " \
               f"at {meta.get('site')} {_when(meta)}"
        return text
    if meta.get("sun") == "weather":
        return (f"sun: weather file {meta.get('weather')} (plane-of-array irradiance, Faiman cell temperature, "
                f"PVWatts power; charging stops at night), {_when(meta)}")
    if meta.get("sun") == "series":
        return f"sun: measured series {meta.get('irradiance_csv')}"
    if meta.get("sun") == "constant":
        irradiance = meta.get("irradiance_w_m2") or 1000.0
        return f"sun: constant {irradiance:g} W/m2, no nights (as the papers)"
    return f"sun: {meta.get('sun')}"


def _radio(meta):
    bound = meta.get("radio_bound")
    if bound == "link-budget":
        reach = meta.get("radio_range_km")
        name = "XBee-PRO 900HP (default)" if meta.get("radio") == "default" else meta.get("radio")
        return (f"radio: hop <= {reach:.3g} km, {name} link budget, {meta.get('relay')} relays"
                if reach is not None else f"radio: {meta.get('radio')} link budget, {meta.get('relay')} relays")
    if bound == "fixed":
        return f"radio: hop <= {meta['radio_range_km']:g} km (fixed range)"
    return "radio: none (any hop the drone can fly is assumed to close)"


#: The Assumed line's words for each slot convention of a simulated chain
#: (:data:`optim.model.schedule.SLOT_RULES`) [-].
SLOTS = {"even": "slots: even, n hops of D / n (the design's chain; --slots range: Eq. 3's chain)",
         "range": "slots: range, a hop apart and the rest in the last hop (Eq. 3's chain; --slots even: the design's)"}


def assumptions(meta):
    """The "Assumed:" header line(s) of a table, from a result's metadata dict [-]."""
    import textwrap

    if not meta:
        return ""
    parts = []
    if "sun" in meta:
        parts.append(_sun(meta))
    parts.append(_PAYLOAD.get(meta.get("payload_model"), f"payload: {meta.get('payload_model')}"))
    parts.append(_HOPS.get(meta.get("hops_rule"), f"hops: {meta.get('hops_rule')}"))
    if "radio_bound" in meta:
        parts.append(_radio(meta))
    if meta.get("slots") in SLOTS:
        parts.append(SLOTS[meta["slots"]])
    if "battery_model" in meta:
        exponent = meta.get("power_exponent", 1.0)
        power = "power ~ mass (Eq. 8 of [1])" if exponent == 1.0 else f"power ~ mass^{exponent:g} (momentum theory)"
        parts.append(f"battery: {meta['battery_model']}, E0 = capacity x voltage (Eq. 4 of [1]), {power}")
    if "panel" in meta:
        eta = meta.get("charge_efficiency", 1.0)
        if meta.get("panel_area_range_cm2"):
            lo, hi = meta["panel_area_range_cm2"]
            size = f"area optimised in {lo:g}-{hi:g} cm2"
        else:
            size = (f"{meta['panel'].replace('area_cm2 ', '').replace(' ', '/')}"
                    f"{' cm2' if meta['panel'].startswith('area') else ' cells'}")
        weight = {"catalog": "mass and price per area from the cell catalog (derived values marked there), "
                             "charging system fixed part + per-area part",
                  "paper": "no panel mass, charging system 100 USD (as [1]; --panel-model catalog weighs the panel, "
                           "the default of optim design)"}.get(meta.get("panel_model"))
        parts.append(f"panel: {_orientation(meta)}, {size}, cell power at 1000 W/m2 (Table 2 of [1]), charge efficiency {eta:g}"
                     + (f", {weight}" if weight else ""))
    catalogs = f"catalogs: drones {meta.get('drones_catalog', 'bundled')}, cells {meta.get('cells_catalog', 'bundled')}"
    parts.append(catalogs)
    return textwrap.fill("Assumed: " + "; ".join(parts) + ".", width=WIDTH, subsequent_indent="  ",
                         break_on_hyphens=False)


def radio_note(meta, longest_hop_km=None, link_budget=True):
    """One line under a table whose hops are not radio-bounded, pointing to ``--radio`` [-].

    ``link_budget=False`` for a command without ``--radio`` (``optim simulate``): the note then
    names ``--radio-range-km`` only, and where the link budget's range is read.
    """
    if not meta or meta.get("radio_bound") != "none":
        return ""
    import textwrap

    apart = f" up to {longest_hop_km:.3g} km apart" if longest_hop_km else ""
    add = ("add --radio default (the bundled XBee-PRO 900HP link budget) or --radio-range-km R." if link_budget else
           "add --radio-range-km R ('optim rank --radio default' gives the bundled XBee-PRO 900HP link budget's R "
           "as radio_range_km).")
    return textwrap.fill(f"Note: hops are bounded by the flight range only: two landed drones{apart} are assumed "
                         f"to hear each other; {add}", width=WIDTH, subsequent_indent="  ", break_on_hyphens=False)


def with_meta(frame, meta):
    """``frame`` with the metadata appended as constant ``assumed_<key>`` columns (for CSV and JSON) [-]."""
    out = frame.copy()
    for key, value in (meta or {}).items():
        out["assumed_" + key] = value if not isinstance(value, (list, tuple)) else " ".join(map(str, value))
    return out


def warn(command, lines):
    """Print warning lines ``optim CMD: warning: ...`` on stderr (the answer still comes) [-]."""
    for line in lines:
        print(f"optim {command}: warning: {line}", file=sys.stderr)
