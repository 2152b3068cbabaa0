"""Reading the sun's inputs: ISO-8601 instants, ``LAT,LON[,ALT]`` sites and measured irradiance CSVs.

Parsing and file reading, not physics: the profiles these feed are in :mod:`optim.model.solar`
(which uses :func:`parse_time` for its ``start`` instants). Every error is one
:class:`optim.errors.InputError` line that names the parameter (``start``, ``site``; callers
pass their own ``name``) or the file, row and column. Only the standard library is imported at
module level; pandas and the model classes are imported where they are used.
"""

from __future__ import annotations

import math
from pathlib import Path

from optim.errors import InputError


def parse_time(text, name="start"):
    """Parse an ISO-8601 instant; a value without timezone is taken as UTC.

    Parameters
    ----------
    text : str or datetime-like
        The instant, e.g. ``"2025-03-20T05:30:00+01:00"`` [-].
    name : str
        Parameter name the error message gives (a caller may pass its own) [-].

    Returns
    -------
    pandas.Timestamp
        The instant in UTC [-].
    """
    import pandas as pd

    try:
        stamp = pd.Timestamp(text)
    except (ValueError, TypeError) as exc:
        raise InputError(f"'{text}': not an ISO-8601 date-time ({exc})".splitlines()[0], parameter=name) from None
    if stamp is pd.NaT or (isinstance(stamp, float) and math.isnan(stamp)):
        raise InputError(f"'{text}': not an ISO-8601 date-time", parameter=name)
    return stamp.tz_localize("UTC") if stamp.tzinfo is None else stamp.tz_convert("UTC")


def parse_site(text, name="site", **kwargs):
    """Parse ``"LAT,LON[,ALT]"`` into a :class:`Site`.

    Parameters
    ----------
    text : str
        Latitude [deg], longitude [deg] and optional altitude [m], comma separated.
    name : str
        Parameter name the error message gives [-].
    **kwargs
        Further :class:`Site` fields (model, tilt, azimuth, albedo).

    Returns
    -------
    optim.model.solar.Site
        The validated site [-].
    """
    from optim.model.solar import Site

    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) not in (2, 3):
        raise InputError(f"'{text}': allowed: LAT,LON or LAT,LON,ALT (degrees, metres)", parameter=name)
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InputError(f"'{text}': allowed: LAT,LON or LAT,LON,ALT (numbers)", parameter=name) from None
    try:
        return Site(*values, **kwargs)
    except InputError as exc:
        raise InputError(f"'{text}': {exc}", parameter=name) from None


def read_irradiance_csv(path, start=None):
    """Read a measured irradiance series and check it.

    Parameters
    ----------
    path : str or Path
        CSV file with a ``time`` column (ISO-8601, with offset; UTC if none) and one irradiance
        column: ``poa_W_m2`` (plane of array) or ``ghi_W_m2`` (global horizontal, taken as the
        irradiance of a flat panel) [-].
    start : str or pandas.Timestamp, optional
        Time origin of the returned profile; the first sample by default [-].

    Returns
    -------
    optim.model.solar.SeriesIrradiance
        The profile, continued periodically beyond the last sample [-].

    Raises
    ------
    InputError
        One line naming file, row and column for: a missing column, an unparsable time, times
        not strictly increasing (unsorted or duplicate), irregular spacing (a gap), a negative
        or non-finite irradiance.
    """
    import csv

    import pandas as pd

    from optim.model.solar import SeriesIrradiance

    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = [r for r in csv.reader(line for line in handle if not line.lstrip().startswith("#"))]
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise InputError(f"{path}: empty irradiance file; expected columns time and poa_W_m2 or ghi_W_m2")
    header = [c.strip() for c in rows[0]]
    if "time" not in header:
        raise InputError(f"{path}: no 'time' column; expected columns time and poa_W_m2 or ghi_W_m2")
    column = next((c for c in ("poa_W_m2", "ghi_W_m2") if c in header), None)
    if column is None:
        raise InputError(f"{path}: no irradiance column; allowed: poa_W_m2 or ghi_W_m2")
    it, iv = header.index("time"), header.index(column)
    times, values = [], []
    for number, row in enumerate(rows[1:], start=2):
        if len(row) <= max(it, iv):
            raise InputError(f"{path}: row {number}: missing values")
        try:
            stamp = pd.Timestamp(row[it].strip())
            if stamp is pd.NaT:
                raise ValueError
        except (ValueError, TypeError):
            raise InputError(f"{path}: row {number}, column time: '{row[it]}' is not an ISO-8601 date-time") from None
        stamp = stamp.tz_localize("UTC") if stamp.tzinfo is None else stamp.tz_convert("UTC")
        try:
            value = float(row[iv])
        except ValueError:
            raise InputError(f"{path}: row {number}, column {column}: '{row[iv]}' is not a number") from None
        if not math.isfinite(value) or value < 0:
            raise InputError(f"{path}: row {number}, column {column}: {row[iv].strip()}; allowed: a finite irradiance >= 0")
        if times:
            if stamp <= times[-1]:
                what = "duplicate" if stamp == times[-1] else "earlier than the row before (unsorted)"
                raise InputError(f"{path}: row {number}, column time: {row[it].strip()} is {what}")
            step = (stamp - times[-1]).total_seconds()
            if len(times) >= 2:
                first = (times[1] - times[0]).total_seconds()
                if abs(step - first) > 1e-6 * first:
                    raise InputError(f"{path}: row {number}, column time: {row[it].strip()} leaves a gap "
                                     f"({step:g} s after the row before, the series steps {first:g} s)")
        times.append(stamp)
        values.append(value)
    if len(times) < 2:
        raise InputError(f"{path}: need at least two rows of irradiance")
    return SeriesIrradiance(pd.DatetimeIndex(times), values, start=start)
