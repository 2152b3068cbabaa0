"""Reading the sun's inputs: ISO-8601 instants, local calendar days, ``LAT,LON[,ALT]`` sites and
measured irradiance CSVs.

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

#: Largest irradiance a file may give [W/m^2]: the sun gives 1361 W/m^2 above the atmosphere and
#: cloud edges lift the ground's for minutes to about 1.4 times the clear sky; more is a unit slip.
MAX_IRRADIANCE = 2000.0


def parse_time(text, name="start"):
    """Parse an ISO-8601 instant; a value without timezone is taken as UTC.

    Only ISO 8601 is accepted (``2025-09-21T06:00+03:00``, ``2025-09-21T03:00Z``,
    ``2025-09-21``): ``09/10/2025`` is refused rather than guessed as month/day or day/month.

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
    import datetime as dt

    import pandas as pd

    if isinstance(text, str):
        try:
            dt.datetime.fromisoformat(text.strip())
        except ValueError:
            raise InputError(f"'{text}': not an ISO-8601 date-time; allowed e.g. 2025-09-21T06:00+03:00 or "
                             "2025-09-21T03:00Z", parameter=name) from None
    try:
        stamp = pd.Timestamp(text)
    except (ValueError, TypeError) as exc:
        raise InputError(f"'{text}': not an ISO-8601 date-time ({exc})".splitlines()[0], parameter=name) from None
    if stamp is pd.NaT or (isinstance(stamp, float) and math.isnan(stamp)):
        raise InputError(f"'{text}': not an ISO-8601 date-time", parameter=name)
    return stamp.tz_localize("UTC") if stamp.tzinfo is None else stamp.tz_convert("UTC")


def iso_stamp(text):
    """An ISO-8601 date-time of a file's cell as a :class:`pandas.Timestamp`, or None if it is not one.

    ``06/07/2025`` (June or July?) and other formats pandas would guess are None, as
    :func:`parse_time` refuses them.

    Parameters
    ----------
    text : str
        The cell [-].

    Returns
    -------
    pandas.Timestamp or None
        The instant as written (timezone-aware if the text has an offset) [-].
    """
    import datetime as dt

    import pandas as pd

    try:
        dt.datetime.fromisoformat(str(text).strip())
        stamp = pd.Timestamp(str(text).strip())
    except (ValueError, TypeError):
        return None
    return None if stamp is pd.NaT else stamp


#: Sun elevation of each event [deg]: the upper limb on the horizon with standard refraction
#: (-50', the almanac convention), and the centre 6 deg below it for civil dawn.
SUN_EVENT_ELEVATION = {"sunrise": -50.0 / 60.0, "dawn": -6.0}


def is_zoned(text):
    """Whether an ISO-8601 text names its time zone (``Z`` or an offset); a bare date counts as not [-]."""
    import datetime as dt

    try:
        return dt.datetime.fromisoformat(str(text).strip()).tzinfo is not None
    except ValueError:
        return False


def local_day(date, timezone="UTC", name="date"):
    """Start instant and length of one calendar day in a time zone: 23 h or 25 h on a DST change.

    The day runs from its first instant (local midnight; where the clock skips midnight, the
    first time after the gap; where midnight comes twice, the first of the two) to the first
    instant of the next day.

    Parameters
    ----------
    date : str or datetime-like
        The day, ISO 8601 (``2025-03-30``); a date-time with an offset (``2025-03-30T00:00+01:00``)
        keeps that fixed offset, whose days are 24 h [-].
    timezone : str
        IANA time zone (``"Europe/Berlin"``) of a date without offset; UTC by default [-].
    name : str
        Parameter name the error message gives [-].

    Returns
    -------
    tuple
        (start, length): a timezone-aware :class:`pandas.Timestamp` [-] and the day's length [s].
    """
    import datetime as dt

    import pandas as pd

    try:
        dt.datetime.fromisoformat(str(date).strip())  # 30/03/2025 is refused, not guessed
        day = pd.Timestamp(str(date).strip())
    except ValueError:
        raise InputError(f"'{date}': not an ISO-8601 date", parameter=name) from None
    zone = day.tz if day.tzinfo is not None else timezone
    midnight = day.tz_localize(None).normalize()
    try:
        start, end = (m.tz_localize(zone, ambiguous=True, nonexistent="shift_forward")
                      for m in (midnight, midnight + pd.Timedelta(days=1)))
    except KeyError:  # zoneinfo's and pytz's unknown-zone errors
        raise InputError(f"'{timezone}': not a known time zone; allowed e.g. UTC or Europe/Berlin",
                         parameter="timezone") from None
    return start, (end - start).total_seconds()


def sun_event(site, date, kind="sunrise"):
    """The instant of sunrise or civil dawn at ``site`` on ``date``, by pvlib's solar position.

    The day runs from local solar midnight (00:00 UTC minus longitude / 15 h) to the next; the
    event is the morning crossing of :data:`SUN_EVENT_ELEVATION` by the sun's geometric
    elevation (pvlib NREL SPA), found on a one-minute grid and refined by linear interpolation
    (well under a minute of error).

    Parameters
    ----------
    site : optim.model.solar.Site or tuple
        Site, or (latitude, longitude, altitude): latitude [deg], longitude [deg] and altitude [m].
    date : str or datetime.date
        Calendar day, ISO 8601 ``YYYY-MM-DD`` [-].
    kind : {"sunrise", "dawn"}
        Upper limb on the horizon, or civil dawn (centre 6 deg below) [-].

    Returns
    -------
    pandas.Timestamp
        The event in UTC [-].
    """
    import datetime as dt

    import numpy as np
    import pandas as pd
    import pvlib

    if kind not in SUN_EVENT_ELEVATION:
        raise InputError(f"'{kind}': allowed: sunrise, dawn", parameter="start")
    lat, lon, alt = (site.latitude, site.longitude, site.altitude) if hasattr(site, "latitude") else site
    try:
        day = date if isinstance(date, dt.date) else dt.date.fromisoformat(str(date).strip())
    except ValueError:
        raise InputError(f"'{kind}:{date}': allowed: {kind}:YYYY-MM-DD", parameter="start") from None
    midnight = pd.Timestamp(day, tz="UTC") - pd.Timedelta(hours=lon / 15.0)
    times = pd.date_range(midnight, midnight + pd.Timedelta(hours=24), freq="1min")
    elevation = pvlib.solarposition.get_solarposition(times, lat, lon, alt)["elevation"].to_numpy()
    target = SUN_EVENT_ELEVATION[kind]
    up = np.flatnonzero((elevation[:-1] < target) & (elevation[1:] >= target))
    if up.size == 0:
        state = "polar day: the sun stays up" if elevation.min() >= target else "polar night: the sun stays down"
        raise InputError(f"'{kind}:{day.isoformat()}': no {kind} at {lat:g},{lon:g} that day ({state}); give "
                         "an ISO-8601 date-time", parameter="start")
    i = int(up[0])
    frac = (target - elevation[i]) / (elevation[i + 1] - elevation[i])
    return (times[i] + pd.Timedelta(seconds=60.0 * float(frac))).round("s")


def parse_site(text, name="site", **kwargs):
    """Parse ``"LAT,LON[,ALT]"`` into a :class:`Site`.

    Parameters
    ----------
    text : str or sequence of float
        Comma separated (or the two or three numbers): latitude [deg], longitude [deg] and optional
        altitude [m].
    name : str
        Parameter name the error message gives [-].
    **kwargs
        Further :class:`Site` fields: model [-], tilt [deg], azimuth [deg] and albedo [-].

    Returns
    -------
    optim.model.solar.Site
        The validated site [-].
    """
    from optim.model.solar import Site

    import numbers

    if not isinstance(text, str) and hasattr(text, "__iter__"):  # (lat, lon[, alt])
        parts = [p if isinstance(p, numbers.Real) and not isinstance(p, bool) else "?" for p in text]
        text = ",".join(map(str, text))
    else:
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
        or non-finite irradiance, one above :data:`MAX_IRRADIANCE`, a series without daylight.
    """
    import csv

    import pandas as pd

    from optim.model.solar import SeriesIrradiance

    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:  # a spreadsheet's byte order mark
            rows = [r for r in csv.reader(line for line in handle if not line.lstrip().startswith("#"))]
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: byte {exc.start}: not UTF-8 text; allowed: a UTF-8 CSV") from None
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
        stamp = iso_stamp(row[it])
        if stamp is None:
            raise InputError(f"{path}: row {number}, column time: '{row[it]}' is not an ISO-8601 date-time; "
                             "allowed e.g. 2025-06-21T05:00Z")
        stamp = stamp.tz_localize("UTC") if stamp.tzinfo is None else stamp.tz_convert("UTC")
        try:
            value = float(row[iv])
        except ValueError:
            raise InputError(f"{path}: row {number}, column {column}: '{row[iv]}' is not a number") from None
        if not math.isfinite(value) or value < 0:
            raise InputError(f"{path}: row {number}, column {column}: {row[iv].strip()}; allowed: a finite irradiance >= 0")
        if value > MAX_IRRADIANCE:
            raise InputError(f"{path}: row {number}, column {column}: {row[iv].strip()} is more than the sun gives; "
                             f"allowed: an irradiance from 0 to {MAX_IRRADIANCE:g} W/m2")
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
    if not any(values):
        raise InputError(f"{path}: column {column}: every irradiance is 0, no charge can finish; allowed: a series "
                         "with daylight")
    return SeriesIrradiance(pd.DatetimeIndex(times), values, start=start, source=path)
