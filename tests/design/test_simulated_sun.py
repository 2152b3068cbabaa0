"""The sun of ``tjt="simulated"`` under a real sun: the search's own, built once (optim.design.simulated).

Second path: the simulator's profile built here from the model layer (a clear-sky Site with the
panel's tilt and azimuth; the weather file's effective irradiance, shifted to the start by the
offset computed from the file's first hour), each design then simulated by
:func:`optim.design.simulated.simulated_makespan` on it.
"""

import numpy as np
import pandas as pd
import pytest

import optim
from optim import catalog
from optim.design import robust, simulated
from optim.errors import InputError
from optim.model import solar

BASE = dict(distance_km=40, tjt="simulated", top=3)


def _makespans_on(result, irradiance):
    """The makespans [h] of the result's best designs simulated on ``irradiance``."""
    drones, cells = catalog.load_drones(), catalog.load_cells()
    return np.array([simulated.simulated_makespan(row, drones, cells, result.scenario, 1, irradiance) / 3600.0
                     for row in result.best.itertuples(index=False)])


def test_a_tilted_panel_is_simulated_tilted():
    """It was simulated flat (the makespan of --tilt 60 --azimuth 90 was the flat panel's)."""
    start = "2025-06-01T06:00:00+00:00"
    tilted = optim.run_design(sun="clear-sky", site="45,10", start=start, tilt_deg=60, azimuth_deg=90, **BASE)
    sun = solar.ClearSkyIrradiance(solar.Site(45.0, 10.0, 0.0, tilt=60.0, azimuth=90.0), start)
    np.testing.assert_allclose(tilted.best["makespan_h"], _makespans_on(tilted, sun), rtol=1e-12)
    flat = solar.ClearSkyIrradiance(solar.Site(45.0, 10.0, 0.0), start)
    assert not np.allclose(tilted.best["makespan_h"], _makespans_on(tilted, flat), rtol=1e-3)


def test_a_weather_file_is_simulated_under_its_own_sky():
    """It was simulated under the constant 1000 W/m2 sun: 12.8 h for a 100 km chain whose lead alone
    takes 53.9 h under the file's sky."""
    from optim import weather

    start = "2025-06-01T06:00-09:00"
    result = optim.run_design(sun="weather", weather="sand-point", start=start, **BASE)
    w = weather.read_weather("sand-point")
    first = w.data.index[0]
    local = pd.Timestamp(start).tz_convert(first.tz)
    offset = (local.replace(year=first.year) - first).total_seconds()  # a typical year: the same month, day, hour
    sky = robust.weather_irradiance(w).shifted(offset)
    np.testing.assert_allclose(result.best["makespan_h"], _makespans_on(result, sky), rtol=1e-12)
    constant = solar.ConstantIrradiance(solar.REFERENCE_IRRADIANCE)
    assert (result.best["makespan_h"].to_numpy() > 1.5 * _makespans_on(result, constant)).all()


def test_the_sun_is_built_once_for_the_search_the_bound_and_every_design_simulated(monkeypatch):
    """The clear sky was built once for the search, once for the makespan bound and once per design simulated
    (12 for the top 10)."""
    built, real = [0], solar.ClearSkyIrradiance.__init__

    def counted(self, *args, **kwargs):
        built[0] += 1
        real(self, *args, **kwargs)
    monkeypatch.setattr(solar.ClearSkyIrradiance, "__init__", counted)
    robust._IRRADIANCE.clear()
    result = optim.run_design(sun="clear-sky", site="45,10", start="2025-12-01T06:00Z", distance_km=40,
                              tjt="simulated")
    assert result.simulated >= 10 and built[0] == 1


def test_a_start_window_is_refused_before_the_search(cli, journeys):
    """The simulator schedules one departure: a window was refused naming --start with 'None' (clear sky)
    or simulated under the constant sun (weather), after the search."""
    for sun in (("--sun", "clear-sky", "--site", "45,10"), ("--sun", "weather", "--weather", "sand-point")):
        status, out, err = cli("design", *sun, "--start-window", "2025-06-01:2025-06-03", "--tjt", "simulated")
        assert status == 2 and out == "" and journeys[0] == 0
        assert err == ("optim design: error: --tjt simulated: only with --start (one departure): the simulator "
                       "schedules one journey, not the starts of --start-window\n")
    with pytest.raises(InputError) as info:
        optim.run_design(sun="weather", weather="sand-point", start_window="2025-06-01:2025-06-03", tjt="simulated")
    assert info.value.parameter == "tjt" and journeys[0] == 0
