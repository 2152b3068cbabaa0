"""Solar charging of a landed drone: constant sun, clear sky for a site, or a measured series.

The selection paper [1] charges every battery under "a hypothetical endless sunshine" (Section 3,
Eq. 4): the panel delivers its rated power P_c at all times. This module keeps that model as the
default special case and adds the real sun:

constant sun (:class:`ConstantIrradiance`)
    The plane-of-array irradiance is a constant G (1000 W/m^2, the cells' rating reference, by
    default), so the charging power is ``power_per_area x area x G / 1000`` (Eq. 4 of [1]).
clear sky (:class:`ClearSkyIrradiance`)
    For a :class:`Site` (latitude, longitude, altitude) the solar position and the clear-sky
    irradiance come from pvlib [2]: the Ineichen-Perez model [3] with pvlib's shipped monthly
    Linke turbidity (default), or the data-free Haurwitz or simplified Solis models. The
    plane-of-array irradiance of a panel with tilt and azimuth (flat by default) is the
    isotropic-sky transposition of ``pvlib.irradiance.get_total_irradiance``.
measured series (:class:`SeriesIrradiance`, read by :func:`optim.solar_io.read_irradiance_csv`)
    A user CSV of plane-of-array (or, for a flat panel, global horizontal) irradiance on a
    regular time grid, continued periodically beyond its end; or the hourly effective
    irradiance of a weather file (:func:`optim.design.robust.weather_irradiance`), each value
    held over its hour (``hold=True``), a typical year repeating.

Cell efficiency is taken from the catalog: a cell rated ``power_per_area`` at the 1000 W/m^2
reference delivers ``power_per_area x POA / 1000`` per square metre; an optional charge
efficiency (charger and battery) multiplies it. A :class:`PowerProfile`
(:mod:`optim.model.solar_power`, re-exported here) is an irradiance profile
times that constant "power scale" [m^2] = power_per_area x area x efficiency / 1000; the scale
may be an array, so one irradiance profile serves a whole array of designs.

Integration. The irradiance is sampled on a fine grid (``step``, 60 s by default). On each
grid step the power is taken constant and equal to the trapezoidal mean of the step's end
values, so the cumulative energy H(t) is piecewise linear and exactly the trapezoidal integral
at the grid points. :func:`charge_end_time` inverts H with :func:`numpy.searchsorted` and a
linear interpolation inside the step, vectorised over energies, start times and power scales.
The charge ends at the first instant the energy is reached; at night the power is zero, H is
flat and charging simply pauses until sunrise. The clear-sky profile is computed lazily, in
whole-day blocks, for as many days as a charge needs (and kept for later calls).
:meth:`IrradianceProfile.curve` hands H and its inverse on a fixed horizon to
:func:`optim.model.charging.lead_journey_time`, the lead's whole journey for arrays of designs
and starts.

Times. Inside the module time is in seconds [s] since a profile's ``start`` instant. A start
instant is an ISO-8601 string or timestamp; without a timezone it is taken as UTC.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] W. F. Holmgren, C. W. Hansen, M. A. Mikofski, "pvlib python: a python package for
   modeling solar energy systems", J. Open Source Softw. 3(29) (2018) 884, :doi:`10.21105/joss.00884`.
.. [3] P. Ineichen, R. Perez, "A new airmass independent formulation for the Linke turbidity
   coefficient", Solar Energy 73 (2002) 151-157, :doi:`10.1016/S0038-092X(02)00045-2`.
"""

from __future__ import annotations

import abc
import math

import numpy as np

from optim.errors import InputError
from optim.model.clear_sky import (  # noqa: F401 (re-exported)
    CLEAR_SKY_MODELS,
    Site,
    clear_sky_arrays,
    clear_sky_irradiance,
)
from optim.solar_io import parse_time

#: Irradiance at which cells are rated (standard test conditions) [W/m^2].
REFERENCE_IRRADIANCE = 1000.0
#: Default grid step of the sampled profiles [s].
PROFILE_STEP = 60.0
#: Seconds per day [s].
DAY = 86400.0
#: Longest charge the lazily extended clear-sky profile searches before giving up [s].
MAX_HORIZON = 400 * DAY
#: End of the validity of the NREL SPA solar position, 6000-01-01 00:00 UTC [s since 1970].
SPA_END = 127174492800.0
#: Keys of one inverse from which the grid's index table is built (once built, it serves any
#: 256 keys or more), and its levels per grid point [-].
TABLE_KEYS, TABLE_BUCKETS = 20000, 2


class IrradianceProfile(abc.ABC):
    """Plane-of-array irradiance over time since ``start``; base class of the three sun models.

    Subclasses provide :meth:`irradiance` [W/m^2], :meth:`cumulative` H(t) [J/m^2] and its
    inverse :meth:`inverse_cumulative` [s]. ``start`` is a UTC :class:`pandas.Timestamp` or
    None (constant sun has no calendar).
    """

    start = None
    #: Largest irradiance the profile reaches [W/m^2].
    peak = REFERENCE_IRRADIANCE
    #: True where the profile can be dark (night shading in charts) [-].
    has_night = False

    @abc.abstractmethod
    def irradiance(self, t):
        """Irradiance at times ``t`` [s] since start; returns [W/m^2]."""

    @abc.abstractmethod
    def cumulative(self, t):
        """Cumulative irradiance H(t) [J/m^2] since start."""

    @abc.abstractmethod
    def inverse_cumulative(self, h):
        """Time [s] at which the cumulative irradiance reaches ``h`` [J/m^2]."""

    def curve(self, t_end):
        """H and its inverse valid on [0, t_end], for :mod:`optim.model.charging`.

        Parameters
        ----------
        t_end : float
            Latest time the caller needs [s].

        Returns
        -------
        tuple
            (H(t) [J/m^2], H^-1(h) [s]); the inverse is ``inf`` where ``h`` is not reached by
            the covered time (never for a periodic or constant profile) [-].
        """
        return self.cumulative, self.inverse_cumulative

    def peak_until(self, t_end):
        """Largest irradiance on [0, ``t_end``] [W/m^2], at least what any interval of it gathers per second.

        The profile's own samples bound its cumulative H: between two times H rises by at most
        this peak times their distance (a grid holds or averages its samples). A bound that must
        hold for every charge of a journey takes this (not the rating's 1000 W/m^2, which a tilted
        clear sky or a cold weather hour exceeds). The base class gives :attr:`peak`, the
        profile's whole peak (a periodic series: every period alike).

        Parameters
        ----------
        t_end : float
            End of the interval, seconds since start [s].

        Returns
        -------
        float
            The peak [W/m^2].
        """
        return float(self.peak)


class ConstantIrradiance(IrradianceProfile):
    """Endless sunshine of [1] (Section 3): a constant irradiance.

    Parameters
    ----------
    irradiance : float
        Plane-of-array irradiance G > 0; 1000 W/m^2 (the rating reference) by default [W/m^2].
    """

    def __init__(self, irradiance=REFERENCE_IRRADIANCE):
        if not (math.isfinite(irradiance) and irradiance > 0):
            raise InputError(f"got {irradiance}, allowed: a finite number > 0 W/m2", parameter="irradiance")
        self.value = float(irradiance)
        self.peak = self.value

    def irradiance(self, t):
        """Irradiance at times ``t`` [s] since start; returns [W/m^2]."""
        return np.full(np.shape(t), self.value)

    def cumulative(self, t):
        """H(t) = G t [J/m^2] for times ``t`` [s]."""
        return self.value * np.asarray(t, dtype=float)

    def inverse_cumulative(self, h):
        """Time [s] at which H reaches ``h`` [J/m^2]."""
        return np.asarray(h, dtype=float) / self.value


class _GridIrradiance(IrradianceProfile):
    """Irradiance sampled every ``step`` seconds from ``start``; piecewise-constant power per step."""

    has_night = True

    #: True: each sample's irradiance is held over the following step (an hourly weather file's
    #: hour); False: the trapezoidal mean of the step's two end samples.
    hold = False

    def _set_grid(self, values, kept=0):
        """Samples [W/m^2] and their cumulative H [J/m^2]; the first ``kept`` samples are the
        current grid's, so their H is reused and the running sum continues from it."""
        self.values = np.asarray(values, dtype=float)
        v = self.values[max(kept - 1, 0):]
        if self.hold:
            step_energy = v[:-1] * self.step
        else:
            step_energy = 0.5 * (v[1:] + v[:-1]) * self.step
        if not kept:
            self._table = None  # a new grid: the index table of :meth:`_first_at_least` is stale
        head = self.grid_cumulative[:kept] if kept else np.zeros(1)
        self.grid_cumulative = np.concatenate((head[:-1], np.cumsum(np.concatenate((head[-1:], step_energy)))))
        self.peak = float(self.values.max())

    def _locate(self, t):
        t = np.asarray(t, dtype=float)
        index = np.fmin(np.fmax(np.floor(t / self.step), 0.0), self.values.size - 2).astype(np.int64)
        return t, index

    def _cumulative_on_grid(self, t):
        t, i = self._locate(t)
        rate = (self.grid_cumulative[i + 1] - self.grid_cumulative[i]) / self.step
        return self.grid_cumulative[i] + rate * (t - i * self.step)

    def _inverse_on_grid(self, h):
        h = np.asarray(h, dtype=float)
        c = self.grid_cumulative
        j = np.minimum(np.maximum(self._first_at_least(h), 1), c.size - 1)
        below = c[j - 1]
        rise = c[j] - below
        with np.errstate(invalid="ignore", divide="ignore"):
            frac = np.where(rise > 0, (h - below) / rise, 1.0)
        return np.where(h <= 0, 0.0, (j - 1 + np.minimum(np.maximum(frac, 0.0), 1.0)) * self.step)

    def _first_at_least(self, h):
        """Index of the first grid point with H >= ``h`` [J/m^2]: ``numpy.searchsorted(H, h, "left")``.

        For many keys at once (the journeys of a sweep's designs) a table of that index at
        :data:`TABLE_BUCKETS` x the grid size equally spaced levels of H answers most keys with
        one comparison: between two levels whose indices differ by at most one, the answer is
        one of the two. The other keys (dim hours, a grid grown since the table) are searched.
        """
        c = self.grid_cumulative
        table = getattr(self, "_table", None)
        current = table is not None and c.size <= 1.5 * table[0]
        if h.size < (TABLE_KEYS if not current else 256) or not c[-1] > 0:
            return np.searchsorted(c, h, side="left")
        if not current:
            buckets = TABLE_BUCKETS * c.size
            width = float(c[-1]) / buckets
            table = self._table = (c.size, buckets, width,
                                   np.searchsorted(c, np.arange(buckets + 1) * width, side="left"))
        size, buckets, width, first = table
        with np.errstate(invalid="ignore"):
            b = np.floor(h / width)
            ok = (b >= 0) & (b < buckets)
        b = np.where(ok, b, 0).astype(np.int64)
        lo, hi = first[b], first[b + 1]
        # within the grid the table was built on (a grown grid keeps it as its prefix)
        ok &= (hi - lo <= 1) & (hi < size) & (b * width <= h) & (h <= (b + 1) * width)
        j = np.where(c[np.minimum(lo, c.size - 1)] >= h, lo, hi)
        if not ok.all():
            rest = ~ok
            j[rest] = np.searchsorted(c, h[rest], side="left")
        return j

    def irradiance(self, t):
        """Irradiance at times ``t`` [s] since start (linear between samples); returns [W/m^2]."""
        t = np.asarray(t, dtype=float)
        self._ensure(float(np.max(t)) if t.size else 0.0)
        grid = np.arange(self.values.size) * self.step
        return np.interp(t, grid, self.values)

    def _ensure(self, t_end):
        """Make the grid cover [0, t_end] (lazy extension); the base grid is fixed."""


class ClearSkyIrradiance(_GridIrradiance):
    """Clear-sky plane-of-array irradiance of a :class:`Site` from ``start`` on (pvlib [2]).

    Parameters
    ----------
    site : Site
        Location, clear-sky model and panel orientation [-].
    start : str or pandas.Timestamp
        Time origin t = 0 (ISO-8601; UTC if no timezone) [-].
    step : float
        Sampling step of the grid; 60 s by default [s].

    Notes
    -----
    The grid is computed in whole-day blocks when a query reaches beyond it and kept, so a
    profile serves any number of charges and multi-day charges cost one pvlib call per block.
    """

    def __init__(self, site, start, step=PROFILE_STEP):
        if not isinstance(site, Site):
            raise InputError(f"site: got {type(site).__name__}, allowed: a Site(latitude, longitude, altitude)")
        if not (math.isfinite(step) and 0 < step <= 3600):
            raise InputError(f"step: got {step} s, allowed: a number in (0, 3600] s")
        self.site = site
        self.start = parse_time(start)
        self._unixtime = _unixtime(self.start)
        if self._unixtime + MAX_HORIZON >= SPA_END:  # NREL SPA holds for the years -2000 to 6000
            raise InputError(f"{self.start.isoformat()}: the sun's position (NREL SPA) holds until 6000, a charge "
                             "is searched 400 days on; allowed: a start before 5998-11-27", parameter="start")
        self.step = float(step)
        self._days = 0
        self._set_grid(np.zeros(1))
        self._extend(2)

    def _extend(self, days):
        per_day = int(round(DAY / self.step))
        first = self.values.size if self._days else 0
        count = self._days * per_day + days * per_day + 1 - first
        poa = clear_sky_arrays(self.site, self._unixtime + (first + np.arange(count)) * self.step, poa_only=True)["poa"]
        values = poa if not self._days else np.concatenate((self.values, poa))
        self._set_grid(values, kept=first)
        self._days += days

    def _ensure(self, t_end):
        while (self.values.size - 1) * self.step < t_end:
            if (self.values.size - 1) * self.step >= MAX_HORIZON:
                raise InputError(f"site {self.site.latitude:g}, {self.site.longitude:g} (clear sky): "
                                 f"the charge does not finish within {MAX_HORIZON / DAY:.0f} days")
            self._extend(max(self._days, 2))

    def cumulative(self, t):
        """H(t) [J/m^2] for times ``t`` [s] since start."""
        t = np.asarray(t, dtype=float)
        if t.size:
            self._ensure(float(np.max(t)))
        return self._cumulative_on_grid(t)

    def peak_until(self, t_end):
        """Largest sample on [0, ``t_end``] (the grid extended that far, at most 400 days) [W/m^2]."""
        t_end = min(float(t_end), MAX_HORIZON)
        self._ensure(t_end)
        return float(self.values[:int(math.floor(t_end / self.step)) + 2].max())

    def curve(self, t_end):
        """H and its inverse on [0, t_end]; the grid is extended (whole days) only as far as asked."""
        t_end = min(float(t_end), MAX_HORIZON)

        def cumulative(t):
            t = np.asarray(t, dtype=float)
            if t.size:
                self._ensure(min(float(np.max(t)), t_end))
            return self._cumulative_on_grid(t)

        def inverse(h):
            h = np.asarray(h, dtype=float)
            target = float(h.max()) if h.size else 0.0
            finite = math.isfinite(target)
            if not finite:
                wanted = h[np.isfinite(h)]
                target = float(wanted.max()) if wanted.size else 0.0
            while self.grid_cumulative[-1] < target and (self.values.size - 1) * self.step < t_end:
                # days still needed at the mean daily irradiance so far (+10 %), not a doubling
                per_day = self.grid_cumulative[-1] / max(self._days, 1)
                room = int(math.ceil((t_end - (self.values.size - 1) * self.step) / DAY))
                days = int(math.ceil(1.1 * (target - self.grid_cumulative[-1]) / per_day)) + 1 if per_day > 0 else 2
                self._extend(max(1, min(days, room, max(self._days, 2))))
            top = float(self.grid_cumulative[-1])
            if finite and target <= top:
                return self._inverse_on_grid(h)
            return np.where(h <= top, self._inverse_on_grid(np.minimum(h, top)), np.inf)

        return cumulative, inverse

    def inverse_cumulative(self, h):
        """First time [s] at which H reaches ``h`` [J/m^2] (extends the grid as needed)."""
        h = np.asarray(h, dtype=float)
        target = float(np.max(h)) if h.size else 0.0
        while self.grid_cumulative[-1] < target:
            before = self.grid_cumulative[-1]
            if (self.values.size - 1) * self.step >= MAX_HORIZON:
                raise InputError(
                    f"site {self.site.latitude:g}, {self.site.longitude:g} (clear sky) from "
                    f"{self.start.isoformat()}: the charge does not finish within "
                    f"{MAX_HORIZON / DAY:.0f} days ({before / 3.6e3:.3g} Wh/m2 available)")
            self._extend(max(self._days, 2))
        return self._inverse_on_grid(h)


class SeriesIrradiance(_GridIrradiance):
    """A measured irradiance series on a regular grid, continued periodically.

    Parameters
    ----------
    times : pandas.DatetimeIndex
        Regularly spaced, increasing, timezone-aware sample instants [-].
    values : array_like
        Plane-of-array irradiance at ``times``, finite and >= 0 [W/m^2].
    start : str or pandas.Timestamp, optional
        Time origin t = 0; the first sample by default [-].
    hold : bool
        True: each value is held over its step (the hourly rows of a weather file, labelled by
        the start of their hour); False (default): linear between samples (trapezoidal
        energy) [-].
    source : str
        What the series is (its file), for messages [-].

    Notes
    -----
    The series repeats with period ``len(times) x step`` (the step from the last sample back
    to the first is part of the period), so a series of whole days describes any later day; a
    charge that would end outside a series of part of a day is refused.
    """

    def __init__(self, times, values, start=None, hold=False, source="irradiance series"):
        import pandas as pd

        self.hold = bool(hold)
        self.source = str(source)
        times = pd.DatetimeIndex(times)
        values = np.asarray(values, dtype=float)
        if values.size < 2 or values.size != len(times):
            raise InputError("times, values: need at least two samples with one value each")
        seconds = (times - times[0]).total_seconds().to_numpy(float)
        step = np.diff(seconds)
        if np.any(step <= 0) or np.ptp(step) > 1e-6 * step[0]:
            raise InputError("times: samples must be increasing and regularly spaced")
        self.step = float(step[0])
        self.period = self.step * values.size
        self.series_start = times[0].tz_convert("UTC") if times.tz is not None else times[0].tz_localize("UTC")
        self.start = self.series_start if start is None else parse_time(start)
        self.offset = (self.start - self.series_start).total_seconds()
        self._set_grid(np.concatenate((values, values[:1])))
        self.period_energy = float(self.grid_cumulative[-1])
        self._h_offset = self._periodic_cumulative(self.offset)

    def shifted(self, seconds):
        """The same series with its time origin moved ``seconds`` [s] later (a later start)."""
        import copy

        out = copy.copy(self)
        out.offset = self.offset + float(seconds)
        out.start = self.start + _timedelta(seconds)
        out._h_offset = self._periodic_cumulative(out.offset)
        return out

    def _periodic_cumulative(self, u):
        u = np.asarray(u, dtype=float)
        cycles = np.floor(u / self.period)
        return cycles * self.period_energy + self._cumulative_on_grid(u - cycles * self.period)

    def irradiance(self, t):
        """Irradiance at times ``t`` [s] since start; returns [W/m^2]."""
        u = np.asarray(t, dtype=float) + self.offset
        u = u - np.floor(u / self.period) * self.period
        if self.hold:
            return self.values[np.clip(np.floor(u / self.step).astype(np.int64), 0, self.values.size - 2)]
        grid = np.arange(self.values.size) * self.step
        return np.interp(u, grid, self.values)

    def cumulative(self, t):
        """H(t) [J/m^2] for times ``t`` [s] since start."""
        return self._periodic_cumulative(np.asarray(t, dtype=float) + self.offset) - self._h_offset

    def inverse_cumulative(self, h):
        """First time [s] at which H reaches ``h`` [J/m^2]."""
        if self.period_energy <= 0:
            raise InputError("values: zero energy over the whole irradiance series, no charge can finish")
        g = np.asarray(h, dtype=float) + self._h_offset
        # remainder in (0, E_period]: an exact multiple is reached within the previous cycle; not
        # before the cycle of the start (an earlier start than the first sample: a negative cycle)
        first = min(0.0, math.floor(self.offset / self.period))
        cycles = np.maximum(np.ceil(g / self.period_energy) - 1.0, first)
        rem = g - cycles * self.period_energy
        u = cycles * self.period + self._inverse_on_grid(rem)
        part_days = abs(self.period / DAY - round(self.period / DAY)) > 1e-9
        if part_days and np.any((u > self.period * (1 + 1e-12)) | (u < 0)):
            raise InputError(f"{self.source}: the journey runs past the series' {self.period / 3600:g} h, not whole "
                             "days (repeated, day and night would shift); allowed: whole days or a series covering it")
        return u - self.offset


def _unixtime(stamp):
    """Seconds since 1970-01-01 00:00 UTC of a timezone-aware timestamp [s]."""
    import pandas as pd

    return float((stamp - pd.Timestamp("1970-01-01", tz="UTC")) / pd.Timedelta("1s"))


def _timedelta(seconds):
    import pandas as pd

    return pd.Timedelta(seconds=float(seconds))


#: The charging power of a panel under these profiles: names of :mod:`optim.model.solar_power`,
#: re-exported here on first use (PEP 562). An import at the end of this module made
#: ``import optim.model.solar_power`` fail in a fresh process: this module, run from its import,
#: asked the half-initialised solar_power for names it had yet to define.
POWER_NAMES = ("PowerProfile", "charge_end_time", "constant_power_profile", "daily_energy", "power_scale")


def __getattr__(name):
    """A name of :data:`POWER_NAMES`, from :mod:`optim.model.solar_power` (kept once loaded) [-]."""
    if name in POWER_NAMES:
        from optim.model import solar_power

        value = globals()[name] = getattr(solar_power, name)
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
