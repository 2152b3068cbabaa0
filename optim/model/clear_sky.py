"""A site and its clear sky: solar position and clear-sky irradiance from pvlib [1].

:class:`Site` holds a place and a panel orientation; :func:`clear_sky_arrays` (and
:func:`clear_sky_irradiance`, the same as a frame) gives the solar position (pvlib's NREL SPA
[3], :func:`solar_position`), the clear-sky GHI/DNI/DHI (Ineichen-Perez [2] with pvlib's Linke
turbidity climatology, or the data-free Haurwitz or simplified Solis models) and the
plane-of-array irradiance (isotropic-sky transposition) at given instants.
:mod:`optim.model.solar` samples it into charging profiles; the names are also reachable as
``optim.model.solar.<name>``.

References
----------
.. [1] W. F. Holmgren, C. W. Hansen, M. A. Mikofski, J. Open Source Softw. 3(29) (2018) 884,
   :doi:`10.21105/joss.00884`.
.. [2] P. Ineichen, R. Perez, Solar Energy 73 (2002) 151-157, :doi:`10.1016/S0038-092X(02)00045-2`.
.. [3] I. Reda, A. Andreas, "Solar position algorithm for solar radiation applications",
   Solar Energy 76 (2004) 577-589, :doi:`10.1016/j.solener.2003.12.003`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from optim.errors import InputError

#: Clear-sky models accepted by :class:`Site`.
CLEAR_SKY_MODELS = ("ineichen", "haurwitz", "simplified_solis")
#: Spacing of the knots of the interpolated geocentric solar terms in :func:`solar_position` [s].
KNOT_STEP = 3600.0

@dataclass(frozen=True)
class Site:
    """A place on Earth and a panel orientation for clear-sky charging.

    Parameters
    ----------
    latitude : float
        Latitude, north positive, in [-90, 90] [deg].
    longitude : float
        Longitude, east positive, in [-180, 180] [deg].
    altitude : float
        Altitude above sea level [m].
    model : {"ineichen", "haurwitz", "simplified_solis"}
        Clear-sky model: Ineichen-Perez [2] with pvlib's Linke turbidity climatology, or one of
        the two data-free models [-].
    tilt : float
        Panel tilt from horizontal, 0 = flat, in [0, 180] [deg].
    azimuth : float
        Panel azimuth, 180 = facing south, in [0, 360] [deg].
    albedo : float
        Ground reflectance for the ground-reflected part of a tilted panel's irradiance [-].
    """

    latitude: float
    longitude: float
    altitude: float = 0.0
    model: str = "ineichen"
    tilt: float = 0.0
    azimuth: float = 180.0
    albedo: float = 0.25

    def __post_init__(self):
        checks = (
            ("latitude", self.latitude, -90.0, 90.0),
            ("longitude", self.longitude, -180.0, 180.0),
            ("altitude", self.altitude, -500.0, 9000.0),
            ("tilt", self.tilt, 0.0, 180.0),
            ("azimuth", self.azimuth, 0.0, 360.0),
            ("albedo", self.albedo, 0.0, 1.0),
        )
        for name, value, low, high in checks:
            if not (isinstance(value, (int, float)) and math.isfinite(value) and low <= value <= high):
                raise InputError(f"site {name} {value}: allowed: a number in [{low:g}, {high:g}]")
        if self.model not in CLEAR_SKY_MODELS:
            raise InputError(f"site model '{self.model}': allowed: {'|'.join(CLEAR_SKY_MODELS)}")


def solar_position(site, unixtime, azimuth=True):
    """Apparent zenith, zenith, apparent elevation and azimuth of the sun: pvlib's NREL SPA [3].

    The result is :func:`pvlib.solarposition.get_solarposition` (``nrel_numpy``, pvlib's
    defaults: pressure from the altitude, 12 C, delta_t 67 s) evaluated in two parts. The
    geocentric terms, which change with the Earth's orbit, the Moon and nutation (periods of
    days and longer: right ascension, declination, the nutation of sidereal time, the
    equatorial parallax), are evaluated by pvlib's SPA functions on knots every
    :data:`KNOT_STEP` from the first instant and interpolated by cubic Lagrange polynomials
    (on a regular grid of instants, one small matrix product per term); the sidereal time, the
    hour angle and everything topocentric are evaluated at every instant by pvlib's SPA
    functions. It agrees with pvlib to 1e-9 deg (a test compares every minute of a year): about
    3e-10 deg whatever the knot step from 300 s to 7200 s, so the rounding of pvlib's own
    per-instant sums, not the interpolation (under 1e-12 deg at hourly knots).

    Parameters
    ----------
    site : Site
        Location (latitude, longitude [deg], altitude [m]) [-].
    unixtime : array_like
        Instants, seconds since 1970-01-01 00:00 UTC [s].
    azimuth : bool
        Also the azimuth (not needed for a flat panel) [-].

    Returns
    -------
    dict of numpy.ndarray
        ``apparent_zenith``, ``zenith``, ``apparent_elevation`` and (if asked) ``azimuth`` [deg].
    """
    from pvlib import atmosphere, spa

    t = np.asarray(unixtime, dtype=float).ravel()
    shape = np.shape(unixtime)
    if t.size == 0:
        return {k: np.empty(shape) for k in ("apparent_zenith", "zenith", "apparent_elevation", "azimuth")}
    lat, lon, elev = site.latitude, site.longitude, site.altitude
    pressure = atmosphere.alt2pres(elev) / 100.0  # [hPa], as pvlib's spa_python passes it
    alpha, delta, xi, nut = _interpolated_geocentric(spa, t)
    jd = spa.julian_day(t)
    v = spa.mean_sidereal_time(jd, spa.julian_century(jd)) + nut
    H = spa.local_hour_angle(v, lon, alpha % 360.0)
    u_t = spa.uterm(lat)
    x, y = spa.xterm(u_t, lat, elev), spa.yterm(u_t, lat, elev)
    delta_alpha = spa.parallax_sun_right_ascension(x, xi, H, delta)
    delta_prime = spa.topocentric_sun_declination(delta, x, y, xi, delta_alpha, H)
    H_prime = spa.topocentric_local_hour_angle(H, delta_alpha)
    e0 = spa.topocentric_elevation_angle_without_atmosphere(lat, delta_prime, H_prime)
    e = spa.topocentric_elevation_angle(e0, spa.atmospheric_refraction_correction(pressure, 12.0, e0, 0.5667))
    out = {"apparent_zenith": spa.topocentric_zenith_angle(e), "zenith": spa.topocentric_zenith_angle(e0),
           "apparent_elevation": e}
    if azimuth:
        out["azimuth"] = spa.topocentric_azimuth_angle(spa.topocentric_astronomers_azimuth(H_prime, delta_prime, lat))
    return {k: v.reshape(shape) for k, v in out.items()}


def _lagrange(f):
    """Weights of the cubic through knots -1, 0, 1, 2 at fractions ``f`` in [0, 1) [-]: shape f.shape + (4,)."""
    f = np.asarray(f, dtype=float)[..., None]
    return np.concatenate((-f * (f - 1.0) * (f - 2.0) / 6.0, (f + 1.0) * (f - 1.0) * (f - 2.0) / 2.0,
                           -(f + 1.0) * f * (f - 2.0) / 2.0, (f + 1.0) * f * (f - 1.0) / 6.0), axis=-1)


def _interpolated_geocentric(spa, t):
    """The four geocentric terms of :func:`_geocentric` at instants ``t`` [s], interpolated."""
    origin = float(t.min()) - KNOT_STEP  # knot q at origin + q KNOT_STEP; an instant uses q - 1 .. q + 2
    step = t[1] - t[0] if t.size > 1 else 0.0
    per_knot = KNOT_STEP / step if step > 0 else 0.0
    regular = (per_knot >= 1 and per_knot == round(per_knot) and t[0] == origin + KNOT_STEP
               and bool(np.all(np.diff(t) == step)))
    if regular:  # instants t0 + k step: the weights of the P = KNOT_STEP / step phases, one product per term
        P = int(per_knot)
        intervals = -(-t.size // P)
        slow = _geocentric(spa, origin + np.arange(intervals + 3) * KNOT_STEP)
        windows = np.lib.stride_tricks.sliding_window_view(slow, 4, axis=0)  # (intervals, 4 terms, 4 knots)
        weights = _lagrange(np.arange(P) / P)  # (P, 4 knots)
        inter = np.einsum("itk,pk->tip", windows, weights).reshape(4, -1)[:, :t.size]
        return tuple(inter)
    u = (t - origin) / KNOT_STEP
    count = int(math.floor(float(u.max()))) + 3
    slow = _geocentric(spa, origin + np.arange(count) * KNOT_STEP)
    i = np.clip(np.floor(u).astype(np.int64), 1, count - 3)
    w = _lagrange(u - i)
    inter = sum(slow[i + k] * w[:, k + 1, None] for k in (-1, 0, 1, 2))
    return tuple(inter.T)


def _geocentric(spa, unixtime):
    """pvlib's SPA up to the geocentric sun (delta_t 67 s): columns alpha (unwrapped) [deg],
    delta [deg], equatorial parallax xi [deg] and the nutation term of sidereal time [deg]."""
    jd = spa.julian_day(unixtime)
    jce = spa.julian_ephemeris_century(spa.julian_ephemeris_day(jd, 67.0))
    jme = spa.julian_ephemeris_millennium(jce)
    R = spa.heliocentric_radius_vector(jme)
    theta = spa.geocentric_longitude(spa.heliocentric_longitude(jme))
    beta = spa.geocentric_latitude(spa.heliocentric_latitude(jme))
    x = [fun(jce) for fun in (spa.mean_elongation, spa.mean_anomaly_sun, spa.mean_anomaly_moon,
                              spa.moon_argument_latitude, spa.moon_ascending_longitude)]
    nutation = np.empty((2, len(jce)))
    spa.longitude_obliquity_nutation(jce, *x, nutation)
    delta_psi, delta_eps = nutation
    epsilon = spa.true_ecliptic_obliquity(spa.mean_ecliptic_obliquity(jme), delta_eps)
    lamd = spa.apparent_sun_longitude(theta, delta_psi, spa.aberration_correction(R))
    alpha = np.rad2deg(np.unwrap(np.deg2rad(spa.geocentric_sun_right_ascension(lamd, epsilon, beta))))
    delta = spa.geocentric_sun_declination(lamd, epsilon, beta)
    nut = spa.apparent_sidereal_time(0.0, delta_psi, epsilon)  # delta_psi cos(epsilon)
    return np.stack((alpha, delta, spa.equatorial_horizontal_parallax(R), nut), axis=-1)


def clear_sky_arrays(site, unixtime, poa_only=False):
    """Clear-sky and plane-of-array irradiance of a site at given instants (pvlib [1]).

    The solar position is :func:`solar_position`; the clear sky is pvlib's ``Location.get_clearsky``
    chain (Kasten-Young air mass, Linke turbidity of the UTC day, Spencer's extraterrestrial
    irradiance of the day of year), evaluated for the instants with the sun up.

    Parameters
    ----------
    site : Site
        Location, clear-sky model and panel orientation [-].
    unixtime : array_like
        Instants, seconds since 1970-01-01 00:00 UTC, one axis [s].
    poa_only : bool
        Only ``poa`` (the charging profiles' need) [-].

    Returns
    -------
    dict of numpy.ndarray
        ``zenith`` [deg] (apparent), ``azimuth`` [deg], ``ghi``, ``dni``, ``dhi`` and ``poa`` (or
        ``poa`` alone), the irradiance zero while the sun is down [W/m^2].
    """
    import pvlib

    t = np.asarray(unixtime, dtype=float)
    position = solar_position(site, t, azimuth=not (poa_only and site.tilt == 0.0))
    zenith = position["apparent_zenith"]
    up = zenith < 90.0
    out = {} if poa_only else {"zenith": zenith, "azimuth": position["azimuth"]}
    out.update({k: np.zeros(t.shape) for k in (("poa",) if poa_only else ("ghi", "dni", "dhi", "poa"))})
    if not up.any():
        return out
    z, when = zenith[up], t[up]
    doy, linke = _daily(site, when)
    dni_extra = pvlib.irradiance.get_extra_radiation(doy)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        if site.model == "ineichen":
            airmass = pvlib.atmosphere.get_absolute_airmass(
                pvlib.atmosphere.get_relative_airmass(z, "kastenyoung1989"), pvlib.atmosphere.alt2pres(site.altitude))
            sky = pvlib.clearsky.ineichen(z, airmass, linke, altitude=site.altitude, dni_extra=dni_extra)
        elif site.model == "simplified_solis":
            sky = pvlib.clearsky.simplified_solis(position["apparent_elevation"][up],
                                                  pressure=pvlib.atmosphere.alt2pres(site.altitude),
                                                  dni_extra=dni_extra)
        else:
            import pandas as pd

            ghi = pvlib.clearsky.haurwitz(pd.Series(z))["ghi"].to_numpy(float)
            split = pvlib.irradiance.erbs(ghi, z, doy)
            sky = {"ghi": ghi, "dni": split["dni"], "dhi": split["dhi"]}
        sky = {k: _nonnegative(sky[k]) for k in ("ghi", "dni", "dhi")}
        if site.tilt == 0.0:
            poa = sky["ghi"]
        else:
            total = pvlib.irradiance.get_total_irradiance(
                site.tilt, site.azimuth, z, position["azimuth"][up], sky["dni"], sky["ghi"], sky["dhi"],
                albedo=site.albedo, model="isotropic")
            poa = _nonnegative(total["poa_global"])
    for k, v in (*sky.items(), ("poa", poa)):
        if k in out:
            out[k][up] = v
    return out


def _nonnegative(values):
    """NaN (the sun too low for a model) as 0 and negative values clipped to 0 [W/m^2]."""
    values = np.asarray(values, dtype=float)
    return np.maximum(np.where(np.isnan(values), 0.0, values), 0.0)


def _daily(site, unixtime):
    """Day of year (UTC) [-] and pvlib's interpolated Linke turbidity [-] of each instant's UTC day."""
    import pandas as pd
    import pvlib

    day = np.floor(unixtime / 86400.0).astype(np.int64)
    days, index = np.unique(day, return_inverse=True)
    stamps = pd.DatetimeIndex(pd.to_datetime(days * 86400, unit="s", utc=True))
    doy = stamps.day_of_year.to_numpy(float)[index]
    if site.model != "ineichen":
        return doy, None
    with warnings.catch_warnings():  # pvlib reads DatetimeIndex.dayofyear
        warnings.simplefilter("ignore", getattr(pd.errors, "Pandas4Warning", DeprecationWarning))
        linke = pvlib.clearsky.lookup_linke_turbidity(stamps, site.latitude, site.longitude).to_numpy(float)
    return doy, linke[index]


def clear_sky_irradiance(site, times):
    """Clear-sky and plane-of-array irradiance of a site at given instants, as a frame.

    Parameters
    ----------
    site : Site
        Location, clear-sky model and panel orientation [-].
    times : pandas.DatetimeIndex
        Timezone-aware instants [-].

    Returns
    -------
    pandas.DataFrame
        Indexed by ``times``, the columns of :func:`clear_sky_arrays` [deg] and [W/m^2].
    """
    import pandas as pd

    times = pd.DatetimeIndex(times)
    epoch = pd.Timestamp("1970-01-01", tz="UTC")
    unixtime = np.asarray((times.tz_convert("UTC") - epoch) / pd.Timedelta("1s"), dtype=float)
    return pd.DataFrame(clear_sky_arrays(site, unixtime), index=times)
