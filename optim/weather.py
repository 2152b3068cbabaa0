"""Weather files: read a typical year or a measured series into one hourly frame, and check it.

Formats (detected from the content, not the file name):

``tmy3``
    NSRDB TMY3 CSV (first line: station id, name, state, time zone, latitude, longitude,
    altitude; second line the column header), read with ``pvlib.iotools.read_tmy3``.
``epw``
    EnergyPlus weather (first line ``LOCATION,...``), read with ``pvlib.iotools.read_epw``.
``pvgis``
    PVGIS TMY, CSV (first line ``Latitude (decimal degrees): ...``) or JSON, read with
    ``pvlib.iotools.read_pvgis_tmy``.
``csv``
    The toolkit's own series: a ``time`` column (ISO-8601, UTC without an offset; the start of
    each hour) and ``ghi_W_m2``, optionally ``dni_W_m2``, ``dhi_W_m2``, ``temp_air_C``,
    ``wind_speed_m_s``, ``wind_direction_deg`` (the columns of
    :func:`optim.solar_io.read_irradiance_csv` plus the weather; the charging power's cell
    temperature, :func:`optim.design.robust.weather_irradiance`, needs the air temperature and
    the wind speed).

``sand-point`` names the TMY3 file pvlib ships for Sand Point, Alaska (55.3 N; ``703165TY.csv``).

The frame (:attr:`Weather.data`) has one row per hour, indexed by the timezone-aware start of the
hour, with columns ``ghi``, ``dni``, ``dhi`` [W/m^2], ``temp_air`` [C], ``wind_speed`` [m/s] and
``wind_direction`` [deg] (NaN where a CSV gives none). TMY3 labels each hour by its end: its
rows are moved back one hour. A typical meteorological year (TMY3, EPW, PVGIS TMY) is put on
the non-leap year :data:`TYPICAL_YEAR`; :func:`match_window` maps any requested window onto it
by month, day and hour and says so. Checks, each one line naming the file (and line and column
where the file has them): unknown format, a missing column, gaps (a missing hour or an empty
value), negative irradiance or more than the sun gives, a window outside a measured series.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path

from optim.errors import InputError

#: Year onto which typical-year files are put (not a leap year) [-].
TYPICAL_YEAR = 2001
#: Rows of a typical year (365 days) [-].
HOURS_PER_YEAR = 8760
#: Bundled example files (name -> file of ``pvlib/data``).
BUNDLED = {"sand-point": "703165TY.csv"}
#: Formats :func:`read_weather` reads.
FORMATS = ("tmy3", "epw", "pvgis", "csv")
COLUMNS = ("ghi", "dni", "dhi", "temp_air", "wind_speed", "wind_direction")
IRRADIANCE = ("ghi", "dni", "dhi")
#: Column names as each format prints them (for messages), and the first data line.
_FILE_NAMES = {
    "tmy3": {"ghi": "GHI (W/m^2)", "dni": "DNI (W/m^2)", "dhi": "DHI (W/m^2)", "temp_air": "Dry-bulb (C)",
             "wind_speed": "Wspd (m/s)", "wind_direction": "Wdir (degrees)"},
    "epw": {c: c for c in COLUMNS},
    "pvgis": {"ghi": "G(h)", "dni": "Gb(n)", "dhi": "Gd(h)", "temp_air": "T2m", "wind_speed": "WS10m",
              "wind_direction": "WD10m"},
    "csv": {"ghi": "ghi_W_m2", "dni": "dni_W_m2", "dhi": "dhi_W_m2", "temp_air": "temp_air_C",
            "wind_speed": "wind_speed_m_s", "wind_direction": "wind_direction_deg"},
}
_FIRST_LINE = {"tmy3": 3, "epw": 9}
_REQUIRED = {"tmy3": COLUMNS, "epw": COLUMNS, "pvgis": COLUMNS[:5], "csv": ("ghi",)}
#: Missing-value codes of the formats (TMY3 User's Manual: -9900; EnergyPlus EPW: 9999 for
#: irradiance, 99.9 C, 999 m/s and deg): such a value is a gap.
_MISSING_CODE = {"tmy3": dict.fromkeys(COLUMNS, -9900.0),
                 "epw": {"ghi": 9999.0, "dni": 9999.0, "dhi": 9999.0, "temp_air": 99.9, "wind_speed": 999.0,
                         "wind_direction": 999.0}}


@dataclass(frozen=True)
class Weather:
    """An hourly weather series and where it comes from.

    Attributes
    ----------
    data : pandas.DataFrame
        Hourly frame (module docstring) [-].
    path : str
        File read [-].
    format : str
        One of :data:`FORMATS` [-].
    typical : bool
        True for a typical meteorological year (dates matched by month, day and hour) [-].
    latitude, longitude : float
        Site (NaN where the file gives none) [deg].
    altitude : float
        Site altitude (0 where the file gives none) [m].
    name : str
        Station name or the file name [-].
    """

    data: object
    path: str
    format: str
    typical: bool
    latitude: float = math.nan
    longitude: float = math.nan
    altitude: float = 0.0
    name: str = ""


def resolve(source):
    """Path of a weather file: a bundled name (:data:`BUNDLED`) or a file path.

    Parameters
    ----------
    source : str or Path
        ``sand-point`` or a path [-].

    Returns
    -------
    pathlib.Path
        Existing file [-].
    """
    text = str(source)
    if text in BUNDLED:
        import pvlib

        return Path(pvlib.__file__).resolve().parent / "data" / BUNDLED[text]
    path = Path(text)
    if not path.is_file():
        what = "is a folder" if path.is_dir() else "no such file"
        raise InputError(f"{path}: {what}; allowed: a weather file (EPW, TMY3, PVGIS TMY, CSV) or "
                         + ", ".join(BUNDLED))
    return path


def detect_format(path):
    """Format of a weather file from its first lines.

    Parameters
    ----------
    path : Path
        The file [-].

    Returns
    -------
    str
        One of :data:`FORMATS` [-].
    """
    try:
        with open(path, "rb") as handle:
            head = handle.read(4096)
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    text = head.decode("utf-8", errors="replace").lstrip("\ufeff")
    lines = [l for l in text.splitlines() if l.strip()]
    first = lines[0] if lines else ""
    second = lines[1] if len(lines) > 1 else ""
    if first.startswith("LOCATION,"):
        return "epw"
    if second.startswith("Date (MM/DD/YYYY)") and first.count(",") == 6:
        return "tmy3"
    if first.startswith("Latitude (decimal degrees):"):
        return "pvgis"
    if first.lstrip().startswith("{") and '"outputs"' in text:
        return "pvgis-json"
    header = next((l for l in lines if not l.lstrip().startswith("#")), "")
    names = [c.strip() for c in header.split(",")]
    if "time" in names:
        return "csv"
    raise InputError(f"{path}: unknown weather format (first line '{first[:40]}'); allowed: EPW, TMY3, "
                     "PVGIS TMY (csv or json), or a CSV with columns time, ghi_W_m2[, dni_W_m2, dhi_W_m2, "
                     "temp_air_C, wind_speed_m_s]")


def read_weather(source, year=TYPICAL_YEAR):
    """Read and check a weather file.

    Parameters
    ----------
    source : str or Path
        A file, or ``sand-point`` for pvlib's bundled Sand Point TMY3 [-].
    year : int
        Year onto which a typical year is put (a non-leap year) [-].

    Returns
    -------
    Weather
        The hourly series and its site [-].
    """
    import pandas as pd

    path = resolve(source)
    fmt = detect_format(path)
    if fmt == "csv":
        frame, rows = _read_csv(path)
        meta = {}
    else:
        frame, meta = _read_with_pvlib(path, fmt, year)
        fmt = "pvgis" if fmt == "pvgis-json" else fmt
        rows = None
    names = _FILE_NAMES[fmt]
    missing = [names[c] for c in _REQUIRED[fmt] if c not in frame.columns]
    if missing:
        raise InputError(f"{path}: missing column {', '.join(missing)}; required: "
                         + ", ".join(names[c] for c in _REQUIRED[fmt]))
    data = pd.DataFrame({c: (pd.to_numeric(frame[c], errors="coerce").astype(float) if c in frame.columns
                             else math.nan) for c in COLUMNS},
                        index=frame.index)
    if fmt == "tmy3":  # TMY3 labels an hour by its end
        data.index = data.index - pd.Timedelta(hours=1)
    if fmt == "pvgis":  # each month from its own year: put them all on `year`
        keep = ~((data.index.month == 2) & (data.index.day == 29))
        data = data[keep]
        data.index = pd.DatetimeIndex([t.replace(year=year) for t in data.index])
        data = data.sort_index()
    ends = len(data) > 0 and (data.index[-1].month, data.index[-1].day, data.index[-1].hour) == (12, 31, 23)
    if fmt != "csv" and len(data) < HOURS_PER_YEAR and not ends:
        # cut short (not gapped): pvlib moves the last row of a TMY3 to the next year, a "gap" back in time
        raise InputError(f"{path}: {len(data)} hourly rows; allowed: a typical year of {HOURS_PER_YEAR} "
                         "(every hour of 365 days)")
    _check(path, fmt, data, rows)
    where = lambda key, default: float(meta.get(key, default))  # noqa: E731
    return Weather(data=data, path=str(path), format=fmt, typical=fmt != "csv",
                   latitude=where("latitude", math.nan), longitude=where("longitude", math.nan),
                   altitude=where("altitude", 0.0), name=str(meta.get("Name", path.name)).strip('"'))


def _read_with_pvlib(path, fmt, year):
    import pandas as pd
    import pvlib

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", getattr(pd.errors, "Pandas4Warning", DeprecationWarning))
        warnings.simplefilter("ignore", pd.errors.DtypeWarning)  # text in a number column: checked below
        try:
            if fmt == "tmy3":
                data, meta = pvlib.iotools.read_tmy3(str(path), coerce_year=year, map_variables=True)
            elif fmt == "epw":
                data, meta = pvlib.iotools.read_epw(str(path), coerce_year=year)
            else:
                data, meta = pvlib.iotools.read_pvgis_tmy(str(path), map_variables=True,
                                                          pvgis_format="json" if fmt == "pvgis-json" else "csv")
                inputs = meta.get("inputs", meta) if isinstance(meta, dict) else {}
                loc = inputs.get("location", inputs)
                meta = {"latitude": loc.get("latitude", math.nan), "longitude": loc.get("longitude", math.nan),
                        "altitude": loc.get("elevation", 0.0)}
        except Exception as exc:  # the readers raise many kinds; the message is what matters
            reason = " ".join(str(exc).split())[:120] or type(exc).__name__
            raise InputError(f"{path}: not a readable {fmt.split('-')[0].upper()} file ({reason})") from None
    return data, meta


def _read_csv(path):
    """The toolkit's CSV: returns (frame indexed by UTC hour start, file line of each row)."""
    import csv

    import pandas as pd

    from optim.solar_io import iso_stamp

    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read as UTF-8 text ({exc})") from None
    numbered = [(n, l) for n, l in enumerate(text.splitlines(), start=1)
                if l.strip() and not l.lstrip().startswith("#")]
    rows = list(csv.reader(l for _, l in numbered))
    header = [c.strip() for c in rows[0]]
    to_col = {v: k for k, v in _FILE_NAMES["csv"].items()}
    if "ghi_W_m2" not in header:
        raise InputError(f"{path}:{numbered[0][0]}: missing column ghi_W_m2; required: time, ghi_W_m2")
    times, values, lines = [], {to_col[h]: [] for h in header if h in to_col}, []
    for (lineno, _), row in zip(numbered[1:], rows[1:]):
        if len(row) != len(header):
            raise InputError(f"{path}:{lineno}: {len(row)} fields, the header has {len(header)}")
        cells = dict(zip(header, (c.strip() for c in row)))
        stamp = iso_stamp(cells["time"])
        if stamp is None:
            raise InputError(f"{path}:{lineno}: column time: '{cells['time'][:40]}' is not an ISO-8601 "
                             "date-time; allowed e.g. 2026-06-01T05:00Z")
        times.append(stamp.tz_localize("UTC") if stamp.tzinfo is None else stamp.tz_convert("UTC"))
        for name, col in to_col.items():
            if name in cells:
                cell = cells[name]
                if cell == "":
                    raise InputError(f"{path}:{lineno}: column {name}: empty value (a gap); allowed: a number "
                                     "every hour")
                try:
                    values[col].append(float(cell))
                except ValueError:
                    raise InputError(f"{path}:{lineno}: column {name}: '{cell[:40]}' is not a number") from None
        lines.append(lineno)
    if len(times) < 2:
        raise InputError(f"{path}: need at least two hourly rows")
    return pd.DataFrame(values, index=pd.DatetimeIndex(times)), lines


def _check(path, fmt, data, rows):
    """Regular hourly grid, no empty value, irradiance from 0 to the sun's most [W/m^2]."""
    import numpy as np

    from optim.solar_io import MAX_IRRADIANCE

    def line(i):
        if rows is not None:
            return f"{path}:{rows[i]}"
        if fmt in _FIRST_LINE:
            return f"{path}:{_FIRST_LINE[fmt] + i}"
        return f"{path}: row {i + 1}"

    names = _FILE_NAMES[fmt]
    step = (data.index[1:] - data.index[:-1]).total_seconds().to_numpy(float)
    bad = np.flatnonzero(step != 3600.0)
    if bad.size:
        i = int(bad[0])
        what = "a gap" if step[i] > 3600 else "not hourly (repeated or unsorted time)"
        raise InputError(f"{line(i + 1)}: {what}: {data.index[i + 1]} follows {data.index[i]}; "
                         "allowed: one row every hour")
    for col in COLUMNS:
        values = data[col].to_numpy(float)
        code = _MISSING_CODE.get(fmt, {}).get(col)
        if code is not None:
            coded = np.flatnonzero(values == code)
            if coded.size:
                raise InputError(f"{line(int(coded[0]))}: column {names[col]}: {code:g} is the format's "
                                 "missing-value code (a gap); allowed: a measured value every hour")
        if col in _REQUIRED[fmt] or not np.all(np.isnan(values)):
            nan = np.flatnonzero(~np.isfinite(values))
            if nan.size:
                raise InputError(f"{line(int(nan[0]))}: column {names[col]}: empty, not a number or not finite "
                                 "(a gap); allowed: a number every hour")
        if col in IRRADIANCE:
            neg = np.flatnonzero(values < 0)
            if neg.size:
                raise InputError(f"{line(int(neg[0]))}: column {names[col]}: {values[neg[0]]:g} is negative; "
                                 "allowed: an irradiance >= 0 W/m2")
            high = np.flatnonzero(values > MAX_IRRADIANCE)
            if high.size:
                raise InputError(f"{line(int(high[0]))}: column {names[col]}: {values[high[0]]:g} is more than the "
                                 f"sun gives; allowed: an irradiance from 0 to {MAX_IRRADIANCE:g} W/m2")


def match_window(weather, start, end):
    """The hours of a window, from a measured series or matched onto a typical year.

    Parameters
    ----------
    weather : Weather
        The series [-].
    start, end : str or pandas.Timestamp
        Window [start, end); without a timezone, in the file's time zone [-].

    Returns
    -------
    tuple
        (frame indexed by the window's hours, note): for a typical year each hour takes the file's
        row of the same month, day and hour (29 February reads 28 February) and the note says so;
        for a measured series the note is empty [-].
    """
    import numpy as np
    import pandas as pd

    data = weather.data
    tz = data.index.tz
    bounds = []
    for name, value in (("start", start), ("end", end)):
        try:
            stamp = pd.Timestamp(value)
            if stamp is pd.NaT:
                raise ValueError
        except (ValueError, TypeError):
            raise InputError(f"window {name} '{value}': not an ISO-8601 date-time") from None
        bounds.append(stamp.tz_localize(tz) if stamp.tzinfo is None else stamp.tz_convert(tz))
    t0, t1 = bounds
    if not t1 > t0:
        raise InputError(f"window {t0} to {t1}: the end must be after the start")
    hours = pd.date_range(t0.floor("h"), t1, freq="h", inclusive="left")
    if not weather.typical:
        first, last = data.index[0], data.index[-1] + pd.Timedelta(hours=1)
        if t0 < first or t1 > last:
            raise InputError(f"window {t0} to {t1}: outside the dates of {weather.path} ({first} to {last}); "
                             "allowed: a window inside the file")
        return data.loc[hours], ""
    key = lambda idx: (np.asarray(idx.month) * 100 + np.asarray(idx.day)) * 100 + np.asarray(idx.hour)  # noqa: E731
    leap = (hours.month == 2) & (hours.day == 29)
    wanted = key(hours) - np.where(leap, 100, 0)  # 29 Feb -> 28 Feb
    position = pd.Series(np.arange(len(data)), index=key(data.index))
    frame = data.iloc[position.loc[wanted].to_numpy()].copy()
    frame.index = hours
    note = (f"{weather.name or weather.path} is a typical meteorological year: the hours of {t0} to {t1} "
            "are matched to it by month, day and hour" + (" (29 February read as 28 February)" if leap.any() else ""))
    return frame, note


def check_quantile(quantile, name="quantile"):
    """A quantile of a distribution over start times must lie in (0, 1].

    Parameters
    ----------
    quantile : float
        The quantile (0.9 = P90) [-].
    name : str
        Parameter name for the message [-].

    Returns
    -------
    float
        The quantile [-].
    """
    try:
        q = float(quantile)
    except (TypeError, ValueError):
        raise InputError("not a number; allowed: a number in (0, 1]", parameter=name, value=f"'{quantile}'") from None
    if not (math.isfinite(q) and 0 < q <= 1):
        raise InputError("allowed: a number in (0, 1]", parameter=name, value=quantile)
    return q
