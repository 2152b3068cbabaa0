"""Charging power and energy of a panel under an irradiance profile of :mod:`optim.model.solar`.

A :class:`PowerProfile` is an irradiance profile times a constant "power scale" [m^2] =
power_per_area x area x charge efficiency / 1000 (:func:`power_scale`, Eq. 4 of [1] under the constant sun); the scale
may be an array, so one irradiance profile serves a whole array of designs.
:func:`charge_end_time` inverts the cumulative energy, vectorised over energies, start times and
scales; :func:`daily_energy` is the clear-sky energy of a calendar day. Split from
:mod:`optim.model.solar`, which re-exports every name; times in seconds since the profile's start.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError
from optim.model import chain
from optim.model.solar import (
    PROFILE_STEP,
    REFERENCE_IRRADIANCE,
    ClearSkyIrradiance,
    ConstantIrradiance,
)
from optim.solar_io import local_day


def power_scale(power_per_area, panel_area=0.01, charge_efficiency=1.0):
    """Stored charging power per unit plane-of-array irradiance, P / POA ([1] Eq. 4 with Table 2's rating).

    :func:`optim.model.chain.panel_power` at 1 W/m^2: the scale every real-sun recharge takes
    (:class:`PowerProfile`, the design search's journeys).

    Parameters
    ----------
    power_per_area : array_like
        Cell power per area at 1000 W/m^2 (catalog column ``power_per_area``) [W/m^2].
    panel_area : array_like
        Panel area [m^2].
    charge_efficiency : array_like
        Fraction of the panel power stored in the battery, in (0, 1] [-].

    Returns
    -------
    numpy.ndarray
        The scale [m^2].
    """
    return chain.panel_power(power_per_area, panel_area, 1.0, charge_efficiency) / REFERENCE_IRRADIANCE


class PowerProfile:
    """Charging power of a panel under an irradiance profile.

    Parameters
    ----------
    irradiance : IrradianceProfile
        The sun [-].
    power_per_area : array_like
        Cell power per area at 1000 W/m^2 (catalog column ``power_per_area``) [W/m^2].
    panel_area : array_like
        Panel area; the paper's 100 cm^2 by default [m^2].
    charge_efficiency : array_like
        Fraction of the panel power stored in the battery, in (0, 1] [-].

    Notes
    -----
    P(t) = power_per_area x panel_area x charge_efficiency x POA(t) / 1000 ([1] Eq. 4 with
    Table 2's rating); ``scale`` = P / POA [m^2] may be an array (one entry per design).
    """

    def __init__(self, irradiance, power_per_area, panel_area=0.01, charge_efficiency=1.0):
        self.irradiance = irradiance
        ppa = np.asarray(power_per_area, dtype=float)
        area = np.asarray(panel_area, dtype=float)
        eff = np.asarray(charge_efficiency, dtype=float)
        for name, value in (("power_per_area", ppa), ("panel_area", area)):
            if np.any(~np.isfinite(value) | (value <= 0)):
                raise InputError("allowed: a finite number > 0", parameter=name)
        if np.any(~np.isfinite(eff) | (eff <= 0) | (eff > 1)):
            raise InputError("allowed: a number in (0, 1]", parameter="charge_efficiency")
        self.scale = power_scale(ppa, area, eff)

    @property
    def start(self):
        """Time origin of the profile (UTC timestamp or None) [-]."""
        return self.irradiance.start

    @property
    def peak_power(self):
        """Largest charging power [W]."""
        return self.scale * self.irradiance.peak

    def power(self, t):
        """Charging power at times ``t`` [s] since start; returns [W]."""
        return self.scale * self.irradiance.irradiance(t)

    def energy(self, t0, t1):
        """Energy charged between ``t0`` and ``t1`` [s]; returns [J]."""
        return self.scale * (self.irradiance.cumulative(t1) - self.irradiance.cumulative(t0))


def constant_power_profile(power_per_area, panel_area=0.01, irradiance=REFERENCE_IRRADIANCE,
                           charge_efficiency=1.0):
    """The paper's endless sunshine as a :class:`PowerProfile` ([1] Eq. 4).

    Parameters
    ----------
    power_per_area : array_like
        Cell power per area at 1000 W/m^2 [W/m^2].
    panel_area : array_like
        Panel area [m^2].
    irradiance : float
        Constant plane-of-array irradiance [W/m^2].
    charge_efficiency : array_like
        Charge efficiency [-].

    Returns
    -------
    PowerProfile
        Constant power power_per_area x area x efficiency x irradiance / 1000 [-].
    """
    return PowerProfile(ConstantIrradiance(irradiance), power_per_area, panel_area, charge_efficiency)


def charge_end_time(energy, start, power_profile):
    """Time at which a panel has accumulated ``energy`` when it starts charging at ``start``.

    Parameters
    ----------
    energy : array_like
        Energy to accumulate, >= 0 [J].
    start : array_like
        Start of the charge, seconds since the profile's start [s].
    power_profile : PowerProfile
        Charging power over time; its ``scale`` broadcasts with ``energy`` and ``start`` [-].

    Returns
    -------
    numpy.ndarray
        End of the charge (same time origin), broadcast over the three inputs; under constant sun it
        is start + energy / P ([1] Eq. 4), and under a real sun charging pauses at night [s].

    Notes
    -----
    With H the cumulative irradiance (module docstring), the end time t solves
    scale x (H(t) - H(start)) = energy; H is inverted with ``numpy.searchsorted``.
    """
    energy = np.asarray(energy, dtype=float)
    start = np.asarray(start, dtype=float)
    if np.any(~np.isfinite(energy) | (energy < 0)):
        raise InputError("energy: allowed: a finite energy >= 0 J to charge")
    if np.any(~np.isfinite(start) | (start < 0)):
        raise InputError("start: allowed: a finite time >= 0 s since the profile start")
    profile = power_profile.irradiance
    energy, start, scale = np.broadcast_arrays(energy, start, power_profile.scale)
    h_start = profile.cumulative(start)
    end = profile.inverse_cumulative(h_start + energy / scale)
    return np.where(energy > 0, np.maximum(end, start), start)


def daily_energy(site, date, power_per_area, panel_area=0.01, charge_efficiency=1.0,
                 timezone="UTC", step=PROFILE_STEP):
    """Clear-sky energy a panel collects over one calendar day at a site (23 h or 25 h on a DST change).

    Parameters
    ----------
    site : Site
        Location, clear-sky model and panel orientation [-].
    date : str or array_like of str
        Calendar day(s), e.g. ``"2025-06-21"`` [-].
    power_per_area : float
        Cell power per area at 1000 W/m^2 [W/m^2].
    panel_area : float
        Panel area [m^2].
    charge_efficiency : float
        Charge efficiency [-].
    timezone : str
        Time zone of the calendar day, UTC by default: the day runs from its local midnight to the
        next (:func:`optim.solar_io.local_day`) [-].
    step : float
        Grid step [s].

    Returns
    -------
    numpy.ndarray or float
        Energy over the day(s), a trapezoidal integral on the grid [J].
    """
    dates = np.atleast_1d(np.asarray(date, dtype=object))
    out = np.empty(dates.size)
    for k, day in enumerate(dates):
        start, length = local_day(day, timezone)
        profile = PowerProfile(ClearSkyIrradiance(site, start, step=step), power_per_area,
                               panel_area, charge_efficiency)
        out[k] = float(profile.energy(0.0, length))
    return out if np.ndim(date) else float(out[0])
