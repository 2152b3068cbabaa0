"""The charging panel of a node: its mass, its cost and its power under real weather.

Mass and cost
    A panel of area A made of one catalog cell weighs ``m = rho_A A`` and costs
    ``c = c_fixed + p_A A`` (charge controller, wiring and mount in the fixed part, the cells in
    the per-area part). Table 2 of [1] publishes neither rho_A nor p_A, so the bundled catalog
    derives them by the two rules below and marks them ``derived`` (see ``catalogs/cells.csv``):

    * areal density = encapsulated thickness x :data:`ENCAPSULANT_DENSITY` (the thickness
      Table 2 prints for 12 of its cells; the median of those, :data:`DEFAULT_THICKNESS`, for
      the others);
    * price per area = :data:`PRICE_PER_WATT` x the cell's power per area at 1000 W/m^2.

    The charging-system cost of [1] (about 100 USD with cell 25, Section 4 and Tables 8-9) is
    kept for the paper's 100 cm^2 panel of cell 25 and split into the per-area part of that
    panel and the remaining fixed part (:func:`charging_system_fixed_cost`).

Power under weather
    The irradiance on the panel plane is the global horizontal irradiance for a panel lying
    flat on a landed drone (the default) and pvlib's transposition [2]
    (``pvlib.irradiance.get_total_irradiance``, isotropic sky by default) for a tilted one. The
    cell temperature comes from pvlib's Faiman model [3] (``pvlib.temperature.faiman``) and the
    power from PVWatts [4] (``pvlib.pvsystem.pvwatts_dc``):
    ``P = p_c A POA / 1000 (1 + gamma (T_cell - 25 C))`` with p_c the cell's rated power per
    area [1] Table 2 and gamma the power temperature coefficient (:data:`TEMPERATURE_COEFFICIENT`).
    With the temperature model off, ``P = p_c A POA / 1000`` ([1] Eq. 4 with Table 2's rating).
    At night and in low light the irradiance, hence the power, is zero or small by itself.

Time convention: the rows of an hourly weather frame are labelled by the start of their hour
(:mod:`optim.weather`); the solar position is taken at the middle of the hour.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] W. F. Holmgren, C. W. Hansen, M. A. Mikofski, J. Open Source Softw. 3(29) (2018) 884,
   :doi:`10.21105/joss.00884`.
.. [3] D. Faiman, "Assessing the outdoor operating temperature of photovoltaic modules",
   Progress in Photovoltaics 16 (2008) 307-315, :doi:`10.1002/pip.813`.
.. [4] A. P. Dobos, "PVWatts Version 5 Manual", NREL/TP-6A20-62641 (2014), :doi:`10.2172/1158421`.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from optim.errors import InputError

#: Irradiance at which cells are rated (standard test conditions) [W/m^2].
REFERENCE_IRRADIANCE = 1000.0
#: Cell temperature of the rating [C].
REFERENCE_TEMPERATURE = 25.0
#: Density of the encapsulant, cast epoxy resin (epoxies span about 1100-1400 kg/m^3): a stated
#: material density, not a figure of [1] [kg/m^3].
ENCAPSULANT_DENSITY = 1200.0
#: Thickness of a cell for which Table 2 of [1] gives none: the median of the 12 it gives [m].
DEFAULT_THICKNESS = 3.0e-3
#: Price of small encapsulated cells per rated watt: a stated default; [1] gives no cell price
#: [USD/W].
PRICE_PER_WATT = 4.0
#: Charging-system cost with cell 25 on the paper's 100 cm^2 panel ([1] Section 4, Tables 8-9)
#: [USD].
PAPER_CHARGING_SYSTEM_COST = 100.0
#: Panel area of [1] (Section 3) [m^2].
PAPER_PANEL_AREA = 0.01
#: Cell 25 of [1] Table 2, the cell of its Tables 3-9: rated power [W] and area (39 x 39 mm) [m^2]
#: (seed note 1, ``catalogs/cells.csv``).
PAPER_CELL_RATED_POWER, PAPER_CELL_AREA = 0.25, 0.039 * 0.039
#: Power temperature coefficient of crystalline silicon, PVWatts' "standard" module ([4],
#: -0.47 %/C) [1/K].
TEMPERATURE_COEFFICIENT = -0.0047
#: Faiman heat-loss coefficients, pvlib's defaults ([3]): u0 [W/(m^2 K)], u1 [W s/(m^3 K)].
FAIMAN_U0, FAIMAN_U1 = 25.0, 6.84
#: Temperature models accepted by :func:`cell_temperature`.
TEMPERATURE_MODELS = ("faiman", "none")
#: Transposition models accepted by :func:`plane_of_array` (pvlib names).
TRANSPOSITION_MODELS = ("isotropic", "haydavies", "klucher", "reindl", "king")


def _nonnegative(value, name, unit):
    arr = np.asarray(value, dtype=float)
    if np.any(~np.isfinite(arr) | (arr < 0)):
        bad = arr[~np.isfinite(arr) | (arr < 0)].ravel()[0]
        raise InputError(f"{name} {bad:g}: allowed: a finite number >= 0 {unit}")
    return arr


def areal_density_from_thickness(thickness, density=ENCAPSULANT_DENSITY):
    """Derived areal density of an encapsulated cell: thickness x material density.

    Parameters
    ----------
    thickness : array_like
        Encapsulated thickness ([1] Table 2), NaN where unknown (then :data:`DEFAULT_THICKNESS`) [m].
    density : float
        Material density [kg/m^3].

    Returns
    -------
    numpy.ndarray
        Areal density [kg/m^2].
    """
    t = np.asarray(thickness, dtype=float)
    return np.where(np.isfinite(t), t, DEFAULT_THICKNESS) * _nonnegative(density, "density", "kg/m3")


def price_per_area_from_power(power_per_area, price_per_watt=PRICE_PER_WATT):
    """Derived price per area of a cell: price per rated watt x rated power per area.

    Parameters
    ----------
    power_per_area : array_like
        Rated power per area at 1000 W/m^2 [W/m^2].
    price_per_watt : float
        Price per rated watt [USD/W].

    Returns
    -------
    numpy.ndarray
        Price per area [USD/m^2].
    """
    return np.asarray(power_per_area, dtype=float) * _nonnegative(price_per_watt, "price_per_watt", "USD/W")


def paper_cell_price_per_area(price_per_watt=PRICE_PER_WATT):
    """Derived price per area of cell 25 ([1] Table 2: 0.25 W on 39 x 39 mm) [USD/m^2].

    Parameters
    ----------
    price_per_watt : float
        Price per rated watt [USD/W].

    Returns
    -------
    float
        About 657.5 USD/m^2 at 4 USD/W, i.e. 6.57 USD for the paper's 100 cm^2 panel [USD/m^2].
    """
    return float(price_per_area_from_power(PAPER_CELL_RATED_POWER / PAPER_CELL_AREA, price_per_watt))


def panel_mass(area, areal_density):
    """Mass of a panel, m = rho_A A.

    Parameters
    ----------
    area, areal_density : array_like
        Panel area [m^2] and its mass per area rho_A [kg/m^2].

    Returns
    -------
    numpy.ndarray
        Panel mass [kg].
    """
    return _nonnegative(area, "panel_area", "m2") * _nonnegative(areal_density, "areal_density", "kg/m2")


def charging_system_fixed_cost(price_per_area_cell25, total=PAPER_CHARGING_SYSTEM_COST,
                               area=PAPER_PANEL_AREA):
    """Fixed part of the charging-system cost: [1]'s ~100 USD minus the cells of its panel.

    Parameters
    ----------
    price_per_area_cell25 : float
        Price per area of cell 25 [USD/m^2].
    total : float
        Charging-system cost with cell 25 on ``area`` ([1] Section 4) [USD].
    area : float
        Panel area of that system ([1] Section 3) [m^2].

    Returns
    -------
    float
        Fixed part c_fixed, so that c_fixed + p_A(25) A = total [USD].
    """
    cells = float(_nonnegative(price_per_area_cell25, "price_per_area", "USD/m2")) * area
    if cells > total:
        raise InputError(f"price_per_area {price_per_area_cell25:g}: the cells of the {area * 1e4:g} cm2 panel "
                         f"would cost more than the {total:g} USD charging system; allowed: <= "
                         f"{total / area:g} USD/m2")
    return total - cells


def panel_cost(area, price_per_area, fixed_cost):
    """Cost of a charging system, c = c_fixed + p_A A.

    Parameters
    ----------
    area : array_like
        Panel area [m^2].
    price_per_area : array_like
        Price per area [USD/m^2].
    fixed_cost : array_like
        Fixed part (controller, wiring, mount) [USD].

    Returns
    -------
    numpy.ndarray
        Charging-system cost [USD].
    """
    return (_nonnegative(fixed_cost, "fixed_cost", "USD")
            + _nonnegative(price_per_area, "price_per_area", "USD/m2") * _nonnegative(area, "panel_area", "m2"))


def panel_properties(cell, areal_density=None, price_per_area=None):
    """Areal density and price per area of a catalog cell, an option overriding each.

    Parameters
    ----------
    cell : mapping
        One row of :func:`optim.catalog.load_cells` [-].
    areal_density : float, optional
        Override; the catalog's value (published or derived) by default [kg/m^2].
    price_per_area : float, optional
        Override; the catalog's value by default [USD/m^2].

    Returns
    -------
    dict
        ``areal_density`` [kg/m^2], ``price_per_area`` [USD/m^2] and their ``*_source`` ("option",
        or the catalog's source column) [-].
    """
    out = {}
    for key, override, unit in (("areal_density", areal_density, "kg/m2"),
                                ("price_per_area", price_per_area, "USD/m2")):
        source_key = "areal_density_source" if key == "areal_density" else "price_source"
        if override is not None:
            out[key] = float(_nonnegative(override, key, unit))
            out[source_key] = "option"
        else:
            value = float(cell[f"panel_{key}"])
            if not math.isfinite(value):
                raise InputError(f"cell {int(cell['cell_id'])}: the catalog gives no {key}; "
                                 f"allowed: a catalog value or an override [{unit}]")
            out[key] = value
            out[source_key] = str(cell[source_key])
    return out


def plane_of_array(weather, latitude, longitude, altitude=0.0, tilt=0.0, azimuth=180.0,
                   albedo=0.25, model="isotropic"):
    """Irradiance on the panel plane for each hour of a weather frame.

    Parameters
    ----------
    weather : pandas.DataFrame
        Hourly frame of :func:`optim.weather.read_weather` (``ghi``, ``dni``, ``dhi`` [W/m^2]),
        indexed by the timezone-aware start of each hour [-].
    latitude, longitude : float
        Site [deg].
    altitude : float
        Site altitude [m].
    tilt : float
        Panel tilt from horizontal, in [0, 90]; 0 (flat on a landed drone) by default [deg].
    azimuth : float
        Direction the tilted panel faces, clockwise from north, in [0, 360) [deg].
    albedo : float
        Ground reflectance, in [0, 1] [-].
    model : str
        pvlib sky-diffuse model, one of :data:`TRANSPOSITION_MODELS` [-].

    Returns
    -------
    pandas.Series
        Plane-of-array irradiance, exactly ``ghi`` for a flat panel [W/m^2].
    """
    import pandas as pd

    if not (math.isfinite(tilt) and 0 <= tilt <= 90):
        raise InputError("allowed: [0, 90] deg from horizontal", parameter="tilt", value=f"{tilt:g}")
    if not (math.isfinite(azimuth) and 0 <= azimuth < 360):
        raise InputError("allowed: [0, 360) deg clockwise from north", parameter="azimuth", value=f"{azimuth:g}")
    if not (math.isfinite(albedo) and 0 <= albedo <= 1):
        raise InputError(f"albedo {albedo:g}: allowed: 0-1")
    if model not in TRANSPOSITION_MODELS:
        raise InputError(f"transposition model '{model}': allowed: {', '.join(TRANSPOSITION_MODELS)}")
    ghi = weather["ghi"].astype(float)
    if tilt == 0:
        return ghi.rename("poa")
    missing = [c for c in ("dni", "dhi") if c not in weather or weather[c].isna().any()]
    if missing:
        raise InputError(f"tilt {tilt:g}: the weather has no {' and '.join(missing)}; allowed: tilt 0 "
                         "(horizontal, GHI only) or a file with direct and diffuse irradiance")
    import pvlib

    mid = weather.index + pd.Timedelta(minutes=30)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", getattr(pd.errors, "Pandas4Warning", DeprecationWarning))
        sun = pvlib.solarposition.get_solarposition(mid, latitude, longitude, altitude)
        extra = pvlib.irradiance.get_extra_radiation(mid) if model in ("haydavies", "reindl") else None
        poa = pvlib.irradiance.get_total_irradiance(
            tilt, azimuth, sun["apparent_zenith"].to_numpy(), sun["azimuth"].to_numpy(),
            weather["dni"].to_numpy(float), ghi.to_numpy(), weather["dhi"].to_numpy(float),
            dni_extra=None if extra is None else np.asarray(extra, dtype=float), albedo=albedo, model=model)
    return pd.Series(np.clip(np.nan_to_num(np.asarray(poa["poa_global"], dtype=float)), 0.0, None),
                     index=weather.index, name="poa")


def cell_temperature(poa, temp_air, wind_speed, model="faiman", u0=FAIMAN_U0, u1=FAIMAN_U1):
    """Cell temperature from pvlib's Faiman model, or the rating temperature when off.

    Parameters
    ----------
    poa : array_like
        Plane-of-array irradiance [W/m^2].
    temp_air : array_like
        Air temperature [C].
    wind_speed : array_like
        Wind speed at the file's height (10 m in TMY3 and EPW, used as given) [m/s].
    model : str
        ``faiman`` or ``none`` (every cell at the 25 C rating temperature) [-].
    u0 : float
        Constant heat-loss coefficient [W/(m^2 K)].
    u1 : float
        Wind heat-loss coefficient [W s/(m^3 K)].

    Returns
    -------
    numpy.ndarray
        Cell temperature [C].
    """
    if model not in TEMPERATURE_MODELS:
        raise InputError(f"temperature model '{model}': allowed: {', '.join(TEMPERATURE_MODELS)}")
    poa = np.asarray(poa, dtype=float)
    if model == "none":
        return np.full(poa.shape, REFERENCE_TEMPERATURE)
    import pvlib

    return np.asarray(pvlib.temperature.faiman(poa, np.asarray(temp_air, dtype=float),
                                               np.asarray(wind_speed, dtype=float), u0=u0, u1=u1), dtype=float)


def cell_power(poa, temp_cell, power_per_area, area, gamma=TEMPERATURE_COEFFICIENT):
    """Electrical power of a panel (PVWatts DC model via pvlib).

    Parameters
    ----------
    poa, temp_cell : array_like
        Plane-of-array irradiance [W/m^2] and cell temperature (:func:`cell_temperature`) [C].
    power_per_area : array_like
        Rated power per area at 1000 W/m^2 and 25 C ([1] Table 2) [W/m^2].
    area : array_like
        Panel area [m^2].
    gamma : float
        Power temperature coefficient [1/K].

    Returns
    -------
    numpy.ndarray
        P = p_c A POA / 1000 (1 + gamma (T_cell - 25)), never below zero [W].
    """
    import pvlib

    if not (math.isfinite(gamma) and -0.1 <= gamma <= 0.1):
        raise InputError(f"temperature coefficient {gamma:g}: allowed: -0.1 to 0.1 per K")
    pdc0 = np.asarray(power_per_area, dtype=float) * _nonnegative(area, "panel_area", "m2")
    power = pvlib.pvsystem.pvwatts_dc(np.asarray(poa, dtype=float), np.asarray(temp_cell, dtype=float),
                                      pdc0, gamma, temp_ref=REFERENCE_TEMPERATURE)
    return np.maximum(np.asarray(power, dtype=float), 0.0)


def charging_power(weather, power_per_area, area, latitude, longitude, altitude=0.0, tilt=0.0,
                   azimuth=180.0, temperature_model="faiman", gamma=TEMPERATURE_COEFFICIENT,
                   charge_efficiency=1.0, albedo=0.25, transposition="isotropic"):
    """Charging power of a panel for each hour of a weather frame.

    Parameters
    ----------
    weather : pandas.DataFrame
        Hourly frame of :func:`optim.weather.read_weather` [-].
    power_per_area : float
        Cell's rated power per area (catalog ``power_per_area``) [W/m^2].
    area : float
        Panel area [m^2].
    latitude, longitude : float
        Site [deg].
    altitude : float
        Site altitude [m].
    tilt, azimuth : float
        Panel orientation (:func:`plane_of_array`) [deg].
    temperature_model : str
        ``faiman`` or ``none`` [-].
    gamma : float
        Power temperature coefficient [1/K].
    charge_efficiency : float
        Fraction of the panel power stored, in (0, 1] [-].
    albedo : float
        Ground reflectance [-].
    transposition : str
        pvlib sky-diffuse model [-].

    Returns
    -------
    pandas.DataFrame
        Same index; ``poa`` [W/m^2], ``temp_cell`` [C], ``power`` [W] (charging power, held over the
        hour), ``effective_irradiance`` (``power`` = power_per_area x area x charge_efficiency x
        effective_irradiance / 1000, so that ``SeriesIrradiance(index, effective_irradiance)`` in a
        ``PowerProfile`` reproduces it) [W/m^2].
    """
    import pandas as pd

    from optim.model import solar

    if not (math.isfinite(charge_efficiency) and 0 < charge_efficiency <= 1):
        raise InputError(f"charge efficiency {charge_efficiency:g}: allowed: a number in (0, 1]")
    if temperature_model == "faiman":
        for col, what in (("temp_air", "air temperature"), ("wind_speed", "wind speed")):
            if col not in weather or weather[col].isna().any():
                raise InputError(f"temperature model faiman: the weather has no {col} ({what}); allowed: "
                                 "temperature model none, or a weather file with air temperature and wind speed")
    poa = plane_of_array(weather, latitude, longitude, altitude, tilt, azimuth, albedo, transposition)
    temp = cell_temperature(poa.to_numpy(), weather["temp_air"].to_numpy(float),
                            weather["wind_speed"].to_numpy(float), temperature_model)
    power = cell_power(poa.to_numpy(), temp, power_per_area, area, gamma) * charge_efficiency
    scale = float(solar.power_scale(float(power_per_area), float(area), charge_efficiency))
    return pd.DataFrame({"poa": poa.to_numpy(), "temp_cell": temp, "power": power,
                         "effective_irradiance": power / scale if scale > 0 else np.zeros_like(power)},
                        index=weather.index)


def daily_energy(power):
    """Energy per calendar day of an hourly power series.

    Parameters
    ----------
    power : pandas.Series
        Power held over each hour, indexed by the hour's start [W].

    Returns
    -------
    pandas.Series
        Energy per local calendar day, indexed by date [J].
    """
    return (power * 3600.0).groupby(power.index.date).sum()
