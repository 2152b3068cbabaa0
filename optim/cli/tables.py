"""Printing results as a table, CSV or JSON (one place for every command)."""

from __future__ import annotations

import json
import math
import sys


def _clean(value):
    """Make a value JSON-safe: NaN/inf -> null, numpy scalars -> Python."""
    if hasattr(value, "item") and not isinstance(value, (list, dict, str)):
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
    return value


def to_json(obj):
    """Serialise records or a dict as JSON with NaN written as null."""
    return json.dumps(_clean(obj), indent=2, allow_nan=False)


def records(frame):
    """DataFrame -> list of dicts with JSON-safe values (NaN -> None)."""
    return [_clean(r) for r in frame.to_dict(orient="records")]


def emit(frame, fmt, *, stream=None, floatfmt="{:.2f}", title=None):
    """Print a DataFrame as ``table``, ``csv`` or ``json``."""
    stream = stream or sys.stdout
    if fmt == "json":
        stream.write(to_json(records(frame)) + "\n")
    elif fmt == "csv":
        frame.to_csv(stream, index=False, float_format="%.10g")
    else:
        if title:
            stream.write(title + "\n")
        if frame.empty:
            stream.write("(no rows)\n")
            return
        text = frame.to_string(
            index=False,
            na_rep="-",
            float_format=lambda v: floatfmt.format(v),
        )
        stream.write(text + "\n")
