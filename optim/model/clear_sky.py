"""A site and its clear sky: solar position and clear-sky irradiance from pvlib [1].

:class:`Site` holds a place and a panel orientation; :func:`clear_sky_irradiance` gives the
clear-sky GHI/DNI/DHI (Ineichen-Perez [2] with pvlib's Linke turbidity climatology, or the
data-free Haurwitz or simplified Solis models) and the plane-of-array irradiance (isotropic-sky
transposition) at given instants. :mod:`optim.model.solar` samples it into charging profiles;
the names are also reachable as ``optim.model.solar.<name>``.

References
----------
.. [1] W. F. Holmgren, C. W. Hansen, M. A. Mikofski, J. Open Source Softw. 3(29) (2018) 884.
.. [2] P. Ineichen, R. Perez, Solar Energy 73 (2002) 151-157.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from optim.errors import InputError

#: Clear-sky models accepted by :class:`Site`.
CLEAR_SKY_MODELS = ("ineichen", "haurwitz", "simplified_solis")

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


def clear_sky_irradiance(site, times):
    """Clear-sky and plane-of-array irradiance of a site at given instants (pvlib [1]).

    Parameters
    ----------
    site : Site
        Location, clear-sky model and panel orientation [-].
    times : pandas.DatetimeIndex
        Timezone-aware instants [-].

    Returns
    -------
    pandas.DataFrame
        Indexed by ``times`` with columns ``zenith`` [deg] (apparent), ``azimuth`` [deg],
        ``ghi``, ``dni``, ``dhi`` and ``poa`` [W/m^2]; irradiance is zero at night.
    """
    import pandas as pd
    import pvlib

    location = pvlib.location.Location(site.latitude, site.longitude, altitude=site.altitude)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=pd.errors.Pandas4Warning)
        position = location.get_solarposition(times)
        if site.model == "ineichen":
            sky = location.get_clearsky(times, model="ineichen", solar_position=position)
        elif site.model == "simplified_solis":
            sky = location.get_clearsky(times, model="simplified_solis", solar_position=position)
        else:
            ghi = location.get_clearsky(times, model="haurwitz", solar_position=position)["ghi"]
            split = pvlib.irradiance.erbs(ghi, position["apparent_zenith"], times)
            sky = pd.DataFrame({"ghi": ghi, "dni": split["dni"], "dhi": split["dhi"]})
        sky = sky.fillna(0.0).clip(lower=0.0)
        if site.tilt == 0.0:
            poa = sky["ghi"].to_numpy(float)
        else:
            total = pvlib.irradiance.get_total_irradiance(
                site.tilt, site.azimuth, position["apparent_zenith"], position["azimuth"],
                sky["dni"], sky["ghi"], sky["dhi"], albedo=site.albedo, model="isotropic")
            poa = total["poa_global"].fillna(0.0).clip(lower=0.0).to_numpy(float)
    up = position["apparent_zenith"].to_numpy(float) < 90.0
    return pd.DataFrame({
        "zenith": position["apparent_zenith"].to_numpy(float),
        "azimuth": position["azimuth"].to_numpy(float),
        "ghi": np.where(up, sky["ghi"].to_numpy(float), 0.0),
        "dni": np.where(up, sky["dni"].to_numpy(float), 0.0),
        "dhi": np.where(up, sky["dhi"].to_numpy(float), 0.0),
        "poa": np.where(up, poa, 0.0),
    }, index=times)
