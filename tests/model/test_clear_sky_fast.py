"""The clear sky at the speed of a constant sun, checked against pvlib's own chain and the answers
recorded before :func:`optim.model.clear_sky.solar_position` replaced pvlib's per-instant SPA.

``data/clear_sky_designs.npz`` holds every design column of three searches (Tromsø from
15 March, the bundled catalogs: the ``optim design --sun clear-sky`` example; a tilted panel at
650 m in Madrid with a TJT limit; a Berlin start window of 24 starts, median TJT) and of three
scenarios of a Tromsø sweep (:data:`SWEEP`; for the largest, 278,620 designs, every fourth
design and the columns that depend on the sun: not cost and E_A2G), written by the implementation that called
``pvlib.location.Location.get_solarposition`` and ``get_clearsky`` for every minute of the grid
and scheduled every journey to its end or the horizon (commit 92404de).
"""

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from optim import api
from optim.model import clear_sky, solar

DATA = Path(__file__).parent / "data" / "clear_sky_designs.npz"
CASES = {
    "tromso": dict(sun="clear-sky", site=(69.65, 18.96), start="2025-03-15T05:09Z"),
    "madrid-tilt": dict(sun="clear-sky", site=(40.0, -3.7, 650.0), start="2025-06-01T00:00Z", tilt_deg=30.0,
                        azimuth_deg=160.0, max_tjt_h=500.0, distance_km=60.0),
    "berlin-window": dict(sun="clear-sky", site=(52.4, 13.05), start_window="2025-09-01:2025-09-01",
                          start_step="hourly", quantile=0.5, distance_km=40.0, payload_kg=0.1),
}
#: The answers may move by floating-point noise only: 1e-9 relative (the brief's bound on TJT).
RTOL = 1e-9


def _pvlib_chain(site, times):
    """The former implementation: pvlib's Location at every instant (an independent path)."""
    import pvlib

    location = pvlib.location.Location(site.latitude, site.longitude, altitude=site.altitude)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        position = location.get_solarposition(times)
        if site.model == "haurwitz":
            ghi = location.get_clearsky(times, model="haurwitz", solar_position=position)["ghi"]
            split = pvlib.irradiance.erbs(ghi, position["apparent_zenith"], times)
            sky = pd.DataFrame({"ghi": ghi, "dni": split["dni"], "dhi": split["dhi"]})
        else:
            sky = location.get_clearsky(times, model=site.model, solar_position=position)
        sky = sky.fillna(0.0).clip(lower=0.0)
        if site.tilt == 0.0:
            poa = sky["ghi"].to_numpy(float)
        else:
            poa = pvlib.irradiance.get_total_irradiance(
                site.tilt, site.azimuth, position["apparent_zenith"], position["azimuth"], sky["dni"], sky["ghi"],
                sky["dhi"], albedo=site.albedo, model="isotropic")["poa_global"].fillna(0.0).clip(lower=0.0)
    up = position["apparent_zenith"].to_numpy(float) < 90.0
    return position, np.where(up, np.asarray(poa, dtype=float), 0.0)


@pytest.mark.parametrize("site", [
    clear_sky.Site(69.65, 18.96),
    clear_sky.Site(40.0, -3.7, 650.0, tilt=30.0, azimuth=160.0),
    clear_sky.Site(-33.9, 151.2, model="haurwitz", tilt=20.0, azimuth=0.0),
    clear_sky.Site(0.5, -78.0, 2800.0, model="simplified_solis"),
], ids=["tromso", "madrid-tilt", "sydney-haurwitz", "quito-solis"])
def test_every_minute_of_a_year_matches_pvlib(site):
    # 2025-03-15 to 2026-04-19: both equinoxes, both solstices, a wrap of the right ascension
    times = pd.Timestamp("2025-03-15T05:09Z") + pd.to_timedelta(np.arange(400 * 1440) * 60.0, unit="s")
    position, poa = _pvlib_chain(site, times)
    fast = clear_sky.clear_sky_irradiance(site, times)
    # 1e-9 deg: pvlib's own rounding noise is about 3e-10 deg (module docstring)
    assert np.abs(fast["zenith"].to_numpy() - position["apparent_zenith"].to_numpy()).max() < 1e-9
    # the azimuth as an arc on the sky (d_azimuth x cos(elevation)): it is undefined at the zenith
    daz = (fast["azimuth"].to_numpy() - position["azimuth"].to_numpy() + 180.0) % 360.0 - 180.0
    assert np.abs(daz * np.cos(np.radians(position["elevation"].to_numpy()))).max() < 1e-9
    assert np.array_equal(fast["poa"].to_numpy() > 0, poa > 0)
    # irradiance within 1e-8 W/m2 (a 1e-9 deg zenith moves it by less near the horizon)
    np.testing.assert_allclose(fast["poa"].to_numpy(), poa, rtol=0, atol=1e-7)


def test_solar_position_of_few_and_unordered_instants_matches_pvlib():
    import pvlib

    site = clear_sky.Site(52.4, 13.05, 40.0)
    times = pd.DatetimeIndex(["2025-12-21T11:00Z", "2025-06-21T03:30Z", "2024-02-29T23:59Z"])
    ref = pvlib.location.Location(52.4, 13.05, altitude=40.0).get_solarposition(times)
    unix = np.asarray((times - pd.Timestamp("1970-01-01", tz="UTC")) / pd.Timedelta("1s"))
    got = clear_sky.solar_position(site, unix)
    for key in ("apparent_zenith", "zenith", "apparent_elevation", "azimuth"):
        np.testing.assert_allclose(got[key], ref[key].to_numpy(), rtol=0, atol=1e-9)


def _recorded():
    with np.load(DATA) as data:
        out = {}
        for key in data.files:
            case, column = key.split("/")
            out.setdefault(case, {})[column] = data[key]
        return out


def _assert_recorded(designs, want):
    """Every recorded column equal (strings) or within :data:`RTOL` (numbers, NaN where NaN)."""
    assert len(designs) == len(want["tjt_h"])
    for column, values in want.items():
        got = designs[column].to_numpy()
        if values.dtype.kind == "U":
            assert np.array_equal(got.astype(str), values), column
        else:
            np.testing.assert_allclose(got.astype(float), values, rtol=RTOL, atol=0, equal_nan=True, err_msg=column)


def _sampled(designs, case):
    """The recorded rows of ``designs``: all, or every k-th of a large scenario (``rows/<case>``)."""
    rows = _recorded().get("rows", {}).get(case)
    if rows is None:
        return designs
    assert len(designs) == rows[0]
    return designs.iloc[::rows[1]]


@pytest.mark.parametrize("case", sorted(CASES))
def test_designs_unchanged_from_the_recorded_answers(case):
    # top=1: the hop counts of rows without a limit as recorded, bounded by the best design (a longer
    # list, the default top 10, bounds them by its 10th best and evaluates more: the same rows and more)
    designs = api.run_design(top=1, **CASES[case]).designs
    want = _recorded()[case]
    _assert_recorded(designs, want)
    listed = api.run_design(**CASES[case]).designs
    key = ["drone_id", "cell_id", "panel_area_cm2", "hops"]
    common = listed.merge(designs[key + ["tjt_h"]], on=key, suffixes=("", "_top1"))
    assert len(common) == len(designs)  # every design of the shorter bound is still evaluated, the same
    np.testing.assert_allclose(common["tjt_h"], common["tjt_h_top1"], rtol=0, atol=0, equal_nan=True)


#: Three scenarios of a Tromsø sweep as first recorded (``[model]`` sun clear-sky, site and start as in
#: ``studies/specs/clear_sky.toml``): 25 km at 500 h; 25 km at 5000 h (278,620 designs, up to 1,500
#: hops, most of them past the 10,000 h horizon); 200 km with 0.3 kg at 500 h.
SWEEP = {0: dict(distance_km=25.0, payload_kg=0.0, max_tjt_h=500.0),
         1: dict(distance_km=25.0, payload_kg=0.0, max_tjt_h=5000.0),
         46: dict(distance_km=200.0, payload_kg=0.3, max_tjt_h=500.0)}


@pytest.mark.parametrize("scenario", sorted(SWEEP))
def test_sweep_scenarios_unchanged_from_the_recorded_answers(scenario):
    designs = api.run_design(sun="clear-sky", site=(69.65, 18.96), start="2025-03-15T05:09:00+00:00",
                             **SWEEP[scenario]).designs
    _assert_recorded(_sampled(designs, f"sweep-{scenario}"), _recorded()[f"sweep-{scenario}"])


def test_index_table_is_searchsorted():
    sun = solar.ClearSkyIrradiance(solar.Site(52.4, 13.05), "2025-10-01T00:00Z")
    sun._ensure(30 * 86400.0)
    c = sun.grid_cumulative
    rng = np.random.default_rng(3)
    keys = np.concatenate((rng.uniform(-1.0, 1.1 * c[-1], 60000), c[rng.integers(0, c.size, 20000)],
                           [0.0, c[-1], np.nan, np.inf, -np.inf]))
    assert keys.size >= solar.TABLE_KEYS
    np.testing.assert_array_equal(sun._first_at_least(keys), np.searchsorted(c, keys, side="left"))


def test_journeys_match_a_hop_by_hop_schedule():
    # an independent schedule: one design at a time, hop by hop, to the end (no early stop)
    from optim.model import charging

    sun = solar.ClearSkyIrradiance(solar.Site(52.4, 13.05), "2025-10-01T00:00Z")
    rng = np.random.default_rng(7)
    size = 30000  # enough keys for the index table
    n = rng.integers(1, 60, size).astype(float)
    need = rng.uniform(0.0, 4e6, size)  # up to about a clear October day per recharge [J/m2]
    flight = rng.uniform(0.0, 4000.0, size)
    start = rng.uniform(0.0, 2 * 86400.0, size)
    horizon = 20 * 86400.0
    tjt = charging.lead_journey_time(sun, 1.0, need, flight, n, start, horizon=horizon)
    assert np.isinf(tjt).sum() > 1000 and np.isfinite(tjt).sum() > 1000
    for i in rng.choice(size, 150, replace=False):
        t = start[i]
        for k in range(int(n[i])):
            t += flight[i]
            if k < n[i] - 1 and need[i] > 0:
                t = max(float(sun.inverse_cumulative(sun.cumulative(t) + need[i])), t)
        want = t - start[i] if t - start[i] <= horizon else np.inf
        assert tjt[i] == pytest.approx(want, rel=1e-12) or (np.isinf(want) and np.isinf(tjt[i])), i


def test_index_table_of_a_grown_grid_is_searchsorted():
    sun = solar.ClearSkyIrradiance(solar.Site(69.65, 18.96), "2025-03-15T05:09Z")
    sun._ensure(10 * 86400.0)
    rng = np.random.default_rng(5)
    sun._first_at_least(rng.uniform(0.0, sun.grid_cumulative[-1], solar.TABLE_KEYS))  # the table, 10 days
    sun._extend(4)  # the grid grows by less than half: the table is kept
    c = sun.grid_cumulative
    old_top = sun._table[2] * sun._table[1]
    keys = np.concatenate((rng.uniform(0.0, c[-1], 5000), np.nextafter(old_top, [-np.inf, np.inf]),
                           np.linspace(old_top * (1 - 1e-12), old_top * (1 + 1e-12), 101)))
    np.testing.assert_array_equal(sun._first_at_least(keys), np.searchsorted(c, keys, side="left"))


def test_grid_whose_step_does_not_divide_the_knots_and_poa_alone():
    # 7 s steps: not a divisor of the knot step, so the general interpolation; 60 s: the regular one
    site = clear_sky.Site(40.0, -3.7, 650.0, tilt=30.0, azimuth=160.0)
    for step in (7.0, 60.0):
        times = pd.Timestamp("2025-06-20T18:00Z") + pd.to_timedelta(np.arange(int(86400 / step)) * step, unit="s")
        position, poa = _pvlib_chain(site, times)
        fast = clear_sky.clear_sky_irradiance(site, times)
        assert np.abs(fast["zenith"].to_numpy() - position["apparent_zenith"].to_numpy()).max() < 1e-9
        np.testing.assert_allclose(fast["poa"].to_numpy(), poa, rtol=0, atol=1e-7)
        unix = np.asarray((times - pd.Timestamp("1970-01-01", tz="UTC")) / pd.Timedelta("1s"))
        alone = clear_sky.clear_sky_arrays(site, unix, poa_only=True)
        assert list(alone) == ["poa"] and np.array_equal(alone["poa"], fast["poa"].to_numpy())
