"""Robust ranking under a real sun: the TJT of every design for every start of a window.

Under clear sky or real weather the total journey time depends on when the first drone leaves:
a journey started at dusk waits for the morning. For a start window (every hour or every day
from its first to its last date) this module builds the sun once and the starts' offsets on it;
:func:`optim.model.charging.lead_journey_time` then computes the TJT of all designs for all
starts at once (shape starts x designs), and the ranking uses a quantile over the starts
(P90 by default under weather), reported with the median and the worst start.

Weather. The panel's power under a weather file is pvlib's plane-of-array irradiance and Faiman
cell temperature with the PVWatts temperature coefficient (:func:`optim.model.panel.charging_power`),
held over each hour of the file; it is linear in the cell's rated power and the area, so one
"effective irradiance" series serves every design (its power scale is that of Eq. 4 of [1]). A
typical meteorological year repeats: a start is matched to the typical year by month, day and
hour (29 February reads 28 February) and a journey continues into the typical year's next days,
across 31 December into 1 January. A measured series must contain every start; it is continued
periodically past its end as :class:`optim.model.solar.SeriesIrradiance` documents.

Quantile. ``tjt_pQ`` is :func:`numpy.quantile` (linear interpolation) of the starts' TJTs; a
journey that does not end within the search horizon counts as infinitely long.

Size. The design search evaluates the journeys in blocks of whole designs
(:data:`BLOCK_DESIGN_STARTS` design-starts, each design with all its starts, so its quantiles are
exact), so its memory does not grow with the window; its time does, about 2e5 design-starts a second
on a 2-core machine. A window whose starts x designs exceed :data:`MAX_DESIGN_STARTS` (2e7, about
two minutes) is refused by :func:`check_design_starts` before the journeys are computed (without a
hop limit, from a lower bound of the designs: :mod:`optim.design.hop_bound`): a year of hourly
starts (8760) with the bundled catalogs' ~6000 designs is 5e7.

Progress. The blocks are counted as they end (:mod:`optim.design.progress`): ``evaluate(...,
progress=callable)`` and ``optim.run_design(progress=...)`` hand out design-starts done and planned,
their rate and the time left; ``optim design`` prints them on stderr every few seconds.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from optim.errors import InputError

#: Start spacings of a window.
START_STEPS = ("hourly", "daily")
#: Default quantile under weather (P90) [-].
DEFAULT_QUANTILE = 0.9
#: Farthest a given site may lie from a weather file's own [km].
MAX_SITE_DISTANCE_KM = 200.0
#: The note a table over a typical year carries.
TYPICAL_NOTE = "TMY: dates matched by month, day, hour"
#: Most design-starts (starts x designs) whose journeys are evaluated at once [-]: the design
#: search takes a window's designs in blocks of this many // starts (all starts of a design in one
#: block, so its quantiles are exact); a journey takes about 160 bytes while evaluated.
BLOCK_DESIGN_STARTS = 50_000
#: Most design-starts (starts x designs) a search over a start window evaluates [-]; beyond it the
#: search is refused before any journey is computed (:func:`check_design_starts`). About 2e5
#: design-starts a second were measured on a 2-core machine: the limit is about 2 minutes.
MAX_DESIGN_STARTS = 20_000_000


def quantile_label(quantile):
    """Column stem of a quantile: 0.9 -> ``p90``, 0.5 -> ``p50``, 0.975 -> ``p97.5``, 1 -> ``p100``."""
    return "p" + f"{100.0 * float(quantile):.6g}"


def parse_window(window, name="start_window"):
    """A start window ``FIRST:LAST`` (ISO dates or date-times) as a pair of strings.

    Parameters
    ----------
    window : str or tuple
        ``"2025-09-01:2025-09-30"`` or ``(first, last)``; a date-only ``LAST`` includes that whole
        day [-].
    name : str
        Parameter name for messages [-].

    Returns
    -------
    tuple
        (first, last) as given [-].
    """
    if isinstance(window, str):
        # split on the ':' between the dates, not inside a time of day
        parts = window.split(":")
        cut = next((i for i in range(1, len(parts)) if len(parts[i]) >= 8 and parts[i][:4].isdigit()
                    and "-" in parts[i]), None)
        if cut is None:
            raise InputError(f"'{window}': allowed: FIRST:LAST, ISO dates such as 2025-09-01:2025-09-30",
                             parameter=name)
        window = (":".join(parts[:cut]), ":".join(parts[cut:]))
    if len(window) != 2:
        raise InputError(f"{window!r}: allowed: (first, last)", parameter=name)
    return tuple(str(w).strip() for w in window)


def check_meant(sun, start_window, start_step, quantile, tilt, azimuth=180.0):
    """Refuse a real-sun option that would do nothing (the answer would ignore it).

    Parameters
    ----------
    sun : str
        ``constant``, ``clear-sky``, ``series`` or ``weather`` [-].
    start_window : object or None
        The start window, if any [-].
    start_step : str
        Spacing of the window's starts [-].
    quantile : float or None
        Quantile over the window's starts [-].
    tilt : float
        Panel tilt (a constant sun or a series is already the panel's irradiance) [deg].
    azimuth : float
        Panel azimuth; 180 (south) is the default, another one turns only a tilted panel [deg].
    """
    if start_window is None and quantile is not None:
        raise InputError("only with {start_window} FIRST:LAST (a quantile of its starts' TJT)",
                         parameter="quantile", value=quantile, refs=("start_window",))
    if start_window is None and start_step != "hourly":
        raise InputError("only with {start_window} FIRST:LAST", parameter="start_step", value=start_step,
                         refs=("start_window",))
    if sun in ("constant", "series") and tilt:
        raise InputError("only with {sun} clear-sky or weather: " + (
            "the constant sun is the panel's irradiance" if sun == "constant" else
            "the series is the panel's irradiance (poa_W_m2) or a flat one's (ghi_W_m2)"),
            parameter="tilt", value=f"{tilt:g}", refs=("sun",))
    if azimuth != 180.0 and 0.0 <= azimuth < 360.0 and not tilt:  # a flat panel faces no azimuth: it was silently
        # the same answer (one outside [0, 360) is the plane-of-array model's to refuse, with its range)
        raise InputError("only with {tilt} > 0 (a flat panel faces no direction)", parameter="azimuth",
                         value=f"{azimuth:g}", refs=("tilt",))


def start_times(window, step="hourly", tz="UTC", name="start_window"):
    """The start instants of a window.

    Parameters
    ----------
    window : str or tuple
        See :func:`parse_window` [-].
    step : {"hourly", "daily"}
        Spacing of the starts [-].
    tz : str or tzinfo
        Time zone of dates given without one (a weather file's own) [-].
    name : str
        Parameter name for messages [-].

    Returns
    -------
    pandas.DatetimeIndex
        Timezone-aware starts, from the first instant up to (not including) the end [-].
    """
    import pandas as pd

    if step not in START_STEPS:
        raise InputError(f"'{step}': allowed: {'|'.join(START_STEPS)}", parameter="start_step")
    first, last = parse_window(window, name)
    bounds = []
    for text in (first, last):
        try:
            stamp = pd.Timestamp(text)
            if stamp is pd.NaT:
                raise ValueError
        except (ValueError, TypeError):
            raise InputError(f"'{text}': not an ISO-8601 date or date-time", parameter=name) from None
        date_only = "T" not in text and " " not in text
        stamp = stamp.tz_localize(tz) if stamp.tzinfo is None else stamp
        bounds.append((stamp, date_only))
    (t0, _), (t1, whole_day) = bounds
    t1 = t1.tz_convert(t0.tz)  # FIRST and LAST may carry two offsets (a DST change between them)
    if whole_day:
        t1 = t1 + pd.Timedelta(days=1)
    if not t1 > t0:
        raise InputError(f"{first}:{last}: the last start must come after the first", parameter=name)
    return pd.date_range(t0, t1, freq="h" if step == "hourly" else "D", inclusive="left")


def start_count(scenario):
    """Number of starts of a scenario's window, 1 without one; no sun is built [-].

    Parameters
    ----------
    scenario : optim.design.scenario.Scenario
        With ``sun``, ``start_window``, ``start_step`` and ``weather`` [-].

    Returns
    -------
    int
        The length of :func:`start_times` (in the weather file's time zone under ``weather``) [-].
    """
    if scenario.start_window is None:
        return 1
    tz = _read_cached(scenario.weather).data.index.tz if scenario.sun == "weather" else "UTC"
    return len(start_times(scenario.start_window, scenario.start_step, tz))


def check_design_starts(scenario, starts, designs, at_least=False):
    """The refusal of a window whose starts x designs exceed :data:`MAX_DESIGN_STARTS`, or None.

    Parameters
    ----------
    scenario : optim.design.scenario.Scenario
        The question, with its ``start_window`` and ``start_step`` [-].
    starts : int
        Starts of the window (:func:`start_count`) [-].
    designs : float
        Designs to evaluate for every start, or a lower bound of their number [-].
    at_least : bool
        ``designs`` is a lower bound (the count is not known yet) [-].

    Returns
    -------
    optim.errors.InputError or None
        One line naming ``start_window``, the counts and the limit, and what to do [-].
    """
    total = float(starts) * float(designs)
    if scenario.start_window is None or not total > MAX_DESIGN_STARTS:
        return None
    step = scenario.start_step
    fix = ("give {start_step} daily or a shorter window" if step == "hourly" else "give a shorter window")
    return InputError(f"{starts} {step} starts x {'at least ' if at_least else ''}{int(designs)} designs = "
                      f"{total:.3g} design-starts, more than the limit {MAX_DESIGN_STARTS:.3g}; {fix}",
                      parameter="start_window", value=":".join(str(w) for w in parse_window(scenario.start_window)),
                      refs=("start_step",))


@dataclass
class RealSun:
    """The sun of a design question and its starts' offsets on it.

    Attributes
    ----------
    irradiance : optim.model.solar.IrradianceProfile
        Irradiance profile (effective irradiance under weather) [-].
    offsets : numpy.ndarray
        Start of each journey, seconds since the profile's start [s].
    starts : pandas.DatetimeIndex
        The start instants [-].
    note : str
        What a table should say about the dates ("" or :data:`TYPICAL_NOTE` ...) [-].
    quantile : float or None
        Quantile ranked on over a start window (None for a single start) [-].
    """

    irradiance: object
    offsets: np.ndarray
    starts: object
    note: str = ""
    quantile: float | None = None

    def from_start(self, k=0):
        """The irradiance profile with t = 0 at start ``k`` (for the simulator) [-]."""
        from optim.model import solar

        if self.offsets[k] == 0:
            return self.irradiance
        if isinstance(self.irradiance, solar.SeriesIrradiance):
            return self.irradiance.shifted(self.offsets[k])
        return solar.ClearSkyIrradiance(self.irradiance.site, self.starts[k], step=self.irradiance.step)


def _weather_offsets(weather, starts, name):
    """Seconds from the first row of a weather series to each start (typical year: matched)."""
    import pandas as pd

    index = weather.data.index
    local = starts.tz_convert(index.tz)
    if weather.typical:
        day = np.where((local.month == 2) & (local.day == 29), 28, local.day)
        matched = pd.DatetimeIndex([pd.Timestamp(year=index[0].year, month=m, day=d, hour=h, minute=mi, second=s,
                                                 tz=index.tz)
                                    for m, d, h, mi, s in zip(local.month, day, local.hour, local.minute,
                                                              local.second)])
        return (matched - index[0]).total_seconds().to_numpy(float)
    first, end = index[0], index[-1] + pd.Timedelta(hours=1)
    if local.min() < first or local.max() >= end:
        raise InputError(f"{local.min()} to {local.max()}: outside the dates of {weather.path} ({first} to "
                         f"{end}); allowed: starts inside the file", parameter=name)
    return (local - first).total_seconds().to_numpy(float)


def weather_irradiance(weather, site=None, tilt=0.0, azimuth=180.0, temperature_model="faiman"):
    """Effective irradiance series of a weather file (module docstring), held over each hour.

    Parameters
    ----------
    weather : optim.weather.Weather
        The file read [-].
    site : tuple, optional
        The file's own site by default, or (latitude, longitude[, altitude]): latitude [deg],
        longitude [deg] and optional altitude [m].
    tilt, azimuth : float
        Panel orientation, flat by default [deg].
    temperature_model : str
        ``faiman`` or ``none`` [-].

    Returns
    -------
    optim.model.solar.SeriesIrradiance
        Periodic series starting at the file's first hour [-].
    """
    from optim.model import panel, solar

    if site is not None:
        lat, lon, *alt = site
        alt = alt[0] if alt else 0.0
        km = _distance_km(lat, lon, weather.latitude, weather.longitude)
        if km > MAX_SITE_DISTANCE_KM:  # the file's sky with another place's sun: a wrong file or a sign slip
            raise InputError(f"{km:.0f} km from the site of {weather.path} ({weather.latitude:g},"
                             f"{weather.longitude:g}); allowed: a site within {MAX_SITE_DISTANCE_KM:g} km of the "
                             "weather's (its irradiance is that sky's)", parameter="site",
                             value=",".join(f"{v:g}" for v in site))
    else:
        lat, lon, alt = weather.latitude, weather.longitude, weather.altitude
    if not (math.isfinite(lat) and math.isfinite(lon)):
        raise InputError(f"{weather.path} gives no latitude and longitude; give the site", parameter="site")
    if temperature_model == "faiman":
        from optim.weather import _FILE_NAMES

        absent = [_FILE_NAMES[weather.format][c] for c in ("temp_air", "wind_speed")
                  if c not in weather.data or bool(weather.data[c].isna().all())]
        if absent:
            raise InputError(f"{weather.path}: no column {', '.join(absent)}: the cell temperature (Faiman) needs "
                             "them; allowed: a weather file with the air temperature and wind speed every hour")
    power = panel.charging_power(weather.data, solar.REFERENCE_IRRADIANCE, 1.0, lat, lon, alt, tilt=tilt,
                                 azimuth=azimuth, temperature_model=temperature_model)
    return solar.SeriesIrradiance(power.index, power["effective_irradiance"].to_numpy(float), hold=True,
                                  source=weather.path)


def _distance_km(lat1, lon1, lat2, lon2):
    """Great-circle distance [km] (haversine, 6371 km sphere); 0 where the file gives no site."""
    if not all(math.isfinite(v) for v in (lat2, lon2)):
        return 0.0
    p1, p2, dl = math.radians(lat1), math.radians(lat2), math.radians(lon2 - lon1)
    h = math.sin((p2 - p1) / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2 * 6371.0 * math.asin(min(1.0, math.sqrt(h)))


_WEATHER = {}
_IRRADIANCE = {}


def _read_cached(source):
    """:func:`optim.weather.read_weather`, kept while the file is unchanged (one search reads it once)."""
    from optim import weather as weather_io

    path = weather_io.resolve(source)
    stat = path.stat()
    key = (str(path), stat.st_mtime_ns, stat.st_size)
    if key not in _WEATHER:
        _WEATHER.clear()
        _IRRADIANCE.clear()
        _WEATHER[key] = weather_io.read_weather(source)
    return _WEATHER[key]


def real_sun(scenario):
    """The :class:`RealSun` of a scenario under ``clear-sky`` or ``weather``.

    Parameters
    ----------
    scenario : optim.design.scenario.Scenario
        With ``sun``, ``site``, ``start`` or ``start_window``, ``weather``, ``tilt``,
        ``azimuth``, ``quantile`` [-].

    Returns
    -------
    RealSun
        Profile, offsets, starts, note and quantile [-].
    """
    import pandas as pd

    from optim.model import solar
    from optim.solar_io import parse_time

    window = scenario.start_window
    if scenario.sun == "weather":
        w = _read_cached(scenario.weather)
        tz = w.data.index.tz
        if window is not None:
            starts = start_times(window, scenario.start_step, tz)
        else:
            stamp = pd.Timestamp(parse_time(scenario.start)) if scenario.start is not None else None
            if stamp is None:
                raise InputError("sun weather: needs {start} or {start_window}", parameter="start",
                                 refs=("start", "start_window"))
            starts = pd.DatetimeIndex([stamp])
        offsets = _weather_offsets(w, starts, "start_window" if window is not None else "start")
        key = (scenario.weather, scenario.site, scenario.tilt, scenario.azimuth)
        if key not in _IRRADIANCE:
            _IRRADIANCE.clear()
            _IRRADIANCE[key] = weather_irradiance(w, scenario.site, scenario.tilt, scenario.azimuth)
        irradiance = _IRRADIANCE[key]
        note = TYPICAL_NOTE if w.typical else ""
        quantile = DEFAULT_QUANTILE if scenario.quantile is None else scenario.quantile
    else:
        lat, lon, *alt = scenario.site
        site = solar.Site(latitude=lat, longitude=lon, altitude=alt[0] if alt else 0.0, tilt=scenario.tilt,
                          azimuth=scenario.azimuth, model=getattr(scenario, "clear_sky_model", "ineichen"))
        if window is not None:
            starts = start_times(window, scenario.start_step, "UTC")
        else:
            starts = pd.DatetimeIndex([parse_time(scenario.start)])
        origin = starts[0]
        key = ("clear-sky", site, origin)
        if key not in _IRRADIANCE:  # kept: one search builds the sun once, and its grid grows once
            _IRRADIANCE.clear()
            try:
                _IRRADIANCE[key] = solar.ClearSkyIrradiance(site, origin)
            except InputError as exc:  # its origin is the window's first start: name the window
                if window is None or exc.parameter != "start":
                    raise
                raise InputError(exc.reason, parameter="start_window") from None
        irradiance = _IRRADIANCE[key]
        offsets = (starts - origin).total_seconds().to_numpy(float)
        note = ""
        quantile = DEFAULT_QUANTILE if scenario.quantile is None else scenario.quantile
    return RealSun(irradiance, offsets, starts, note, quantile if window is not None else None)


def tjt_quantiles(tjt, quantile):
    """Median, quantile and worst TJT over the starts (axis 0).

    Parameters
    ----------
    tjt : numpy.ndarray
        TJT of every start (rows) and design (columns), ``inf`` for a journey not over [s].
    quantile : float
        Quantile in (0, 1] [-].

    Returns
    -------
    tuple of numpy.ndarray
        (median, quantile, worst) per design, by :func:`numpy.quantile` with linear interpolation,
        ``inf`` wherever the interpolation reaches an endless journey [s].
    """
    big = np.finfo(float).max / 4
    finite = np.where(np.isposinf(tjt), big, tjt)
    p50, pq = np.quantile(finite, [0.5, quantile], axis=0)
    worst = np.max(tjt, axis=0)
    back = lambda x: np.where(x >= big / 2, np.inf, x)  # noqa: E731
    return back(p50), back(pq), worst


def tjt_by_start(designs, scenario, drones, cells):
    """The TJT of every start for rows of a design table (datasheet drones), for plots of the spread.

    Parameters
    ----------
    designs : pandas.DataFrame
        Rows of :func:`optim.design.search.evaluate` (``drone_id``, ``cell_id``,
        ``panel_area_cm2``, ``hops``, ``battery_energy_Wh``) [-].
    scenario : optim.design.scenario.Scenario
        The real-sun scenario the rows were evaluated under [-].
    drones, cells : pandas.DataFrame
        Catalogs (SI) [-].

    Returns
    -------
    numpy.ndarray
        TJT, shape (starts, rows): the matrix whose quantiles are the table's columns [s].
    """
    from optim.design.node_energy import travel_speed
    from optim.model import charging, solar

    d = drones.set_index("drone_id").loc[designs["drone_id"].to_numpy()]
    v = travel_speed(d["speed"].to_numpy(float), d["mass"].to_numpy(float), scenario.payload,
                     scenario.payload_model)
    ppa = cells.set_index("cell_id").loc[designs["cell_id"].to_numpy(), "power_per_area"].to_numpy(float)
    area = designs["panel_area_cm2"].to_numpy(float) * 1e-4
    scale = solar.power_scale(ppa, area, scenario.charge_efficiency)
    n = designs["hops"].to_numpy(float)
    sun = real_sun(scenario)
    return charging.lead_journey_time(sun.irradiance, scale, designs["battery_energy_Wh"].to_numpy(float) * 3600.0,
                                      scenario.distance / n / v, n, sun.offsets[:, None])


def check_sun(sun, site, start, weather=None, start_window=None, suns=("constant", "clear-sky", "weather")):
    """Check the sun keywords against each other, as every layer asks them (design, API, sweep spec).

    Parameters
    ----------
    sun : str
        ``constant``, ``clear-sky`` or ``weather`` (those of ``suns``) [-].
    site : str or tuple or None
        ``"LAT,LON[,ALT]"`` or (lat [deg], lon [deg][, alt [m]]) [-].
    start : str or datetime or None
        Departure instant, ISO 8601 [-].
    weather : str or None
        Weather file or bundled name [-].
    start_window : object or None
        ``FIRST:LAST`` of the starts [-].
    suns : tuple of str
        The suns allowed [-].

    Returns
    -------
    tuple
        (site as (lat, lon[, alt]) or None, start as ISO 8601 text or None) [-].

    Raises
    ------
    InputError
        One line naming the keyword at fault and the ones it needs or excludes [-].
    """
    if sun not in suns:
        raise InputError(f"allowed: {'|'.join(suns)}", parameter="sun", value=f"'{sun}'")
    if sun == "constant":
        if site is not None or start is not None:
            raise InputError("only with {sun} clear-sky" + ("" if site is not None else " or weather"),
                             parameter="site" if site is not None else "start", refs=("sun",))
        for name, value, suns in (("weather", weather, "weather"), ("start_window", start_window, "clear-sky or weather")):
            if value is not None:  # a weather file under clear-sky is refused too (below): it needs sun weather
                raise InputError("only with {sun} " + suns, parameter=name, refs=("sun",))
        return None, None
    if sun == "weather" and weather is None:
        raise InputError("{sun} weather needs {weather} FILE|sand-point", parameter="weather",
                         refs=("sun", "weather"))
    if sun == "clear-sky" and weather is not None:
        raise InputError("only with {sun} weather", parameter="weather", refs=("sun",))
    if (site is None and sun == "clear-sky") or (start is None and start_window is None):
        raise InputError("{sun} " + sun + " needs " + ("{site} LAT,LON[,ALT] and " if sun == "clear-sky" else "")
                         + "{start} ISO-DATETIME or {start_window} FIRST:LAST",
                         parameter="site" if site is None and sun == "clear-sky" else "start",
                         refs=("sun", "site", "start", "start_window"))
    if start is not None and start_window is not None:
        raise InputError("and {start_window}: give one of them", parameter="start", refs=("start_window",))
    from optim.solar_io import parse_site, parse_time

    if site is not None:  # "LAT,LON[,ALT]" or (lat, lon[, alt]), checked as --site is
        s = parse_site(site)
        site = (s.latitude, s.longitude) + ((s.altitude,) if isinstance(site, str) or len(site) == 3 else ())
    if start is not None:
        start = start.isoformat() if hasattr(start, "isoformat") else parse_time(start).isoformat()
    return site, start
