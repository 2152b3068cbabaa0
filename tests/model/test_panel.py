"""Panel mass, cost and power (optim.model.panel), re-derived independently here."""

import math

import numpy as np
import pytest

from optim.errors import InputError
from optim.model import panel

CELL25_POWER_PER_AREA = 0.25 / 15.21e-4  # 0.25 W on 39 x 39 mm (seed note 1, [1] Table 2) [W/m^2]


def test_mass_is_areal_density_times_area():
    assert panel.panel_mass(0.01, 3.6) == pytest.approx(0.036)
    assert np.allclose(panel.panel_mass(np.array([0.01, 0.02]), 2.0), [0.02, 0.04])


def test_charging_system_keeps_the_paper_100_usd_for_cell25():
    # [1] Section 4: the charging system with cell 25 (100 cm^2) costs about 100 USD; the cells'
    # part is 4 USD/W x 0.25 W / 15.21 cm^2 x 100 cm^2, the rest is fixed
    price_per_area = 4.0 * CELL25_POWER_PER_AREA
    fixed = panel.charging_system_fixed_cost(price_per_area)
    assert fixed == pytest.approx(100.0 - 4.0 * 0.25 / 15.21 * 100.0, rel=1e-12)
    assert panel.panel_cost(0.01, price_per_area, fixed) == pytest.approx(100.0, rel=1e-12)
    assert panel.panel_cost(0.02, price_per_area, fixed) > 100.0  # the per-area part grows with area


def test_derivation_rules():
    # 2.5 mm of epoxy at 1200 kg/m^3 = 3 kg/m^2; no thickness: 3 mm (median of Table 2's 12)
    assert np.allclose(panel.areal_density_from_thickness([2.5e-3, math.nan]), [3.0, 3.6])
    assert panel.price_per_area_from_power(100.0) == pytest.approx(400.0)


@pytest.mark.parametrize("call, name", [
    (lambda: panel.panel_mass(0.01, -1.0), "areal_density"),
    (lambda: panel.panel_cost(0.01, -5.0, 90.0), "price_per_area"),
    (lambda: panel.panel_cost(0.01, 5.0, -90.0), "fixed_cost"),
    (lambda: panel.panel_mass(-0.01, 1.0), "panel_area"),
    (lambda: panel.charging_system_fixed_cost(1e5), "price_per_area"),
    (lambda: panel.panel_properties({"cell_id": 1}, areal_density=-2.0), "areal_density"),
    (lambda: panel.panel_properties({"cell_id": 1}, areal_density=1.0, price_per_area=-2.0), "price_per_area"),
])
def test_negative_density_or_price_one_line(call, name):
    with pytest.raises(InputError) as err:
        call()
    assert str(err.value).startswith(name) and "\n" not in str(err.value)


def test_options_override_the_catalog(cells):
    c25 = cells[cells["cell_id"] == 25].iloc[0]
    from_catalog = panel.panel_properties(c25)
    assert from_catalog["areal_density"] == pytest.approx(3.6)
    assert from_catalog["areal_density_source"].startswith("derived")
    override = panel.panel_properties(c25, areal_density=1.5, price_per_area=200.0)
    assert override == {"areal_density": 1.5, "areal_density_source": "option",
                        "price_per_area": 200.0, "price_source": "option"}


def test_faiman_temperature_rederived():
    # Faiman (2008): T_cell = T_air + G / (u0 + u1 v), u0 = 25, u1 = 6.84 (pvlib defaults)
    g, ta, v = np.array([0.0, 400.0, 900.0]), np.array([5.0, 15.0, 30.0]), np.array([0.0, 2.0, 5.0])
    got = panel.cell_temperature(g, ta, v)
    assert np.allclose(got, ta + g / (25.0 + 6.84 * v), rtol=1e-12)
    assert (panel.cell_temperature(g, ta, v, model="none") == 25.0).all()


def test_power_temperature_coefficient_rederived():
    # PVWatts (Dobos 2014): P = p_c A G / 1000 (1 + gamma (T - 25))
    p = panel.cell_power(800.0, 45.0, CELL25_POWER_PER_AREA, 0.01, gamma=-0.0047)
    assert p == pytest.approx(CELL25_POWER_PER_AREA * 0.01 * 0.8 * (1 - 0.0047 * 20.0), rel=1e-12)
    rated = panel.cell_power(1000.0, 25.0, CELL25_POWER_PER_AREA, 0.01)
    assert rated == pytest.approx(0.25 / 15.21 * 100)  # 1.64 W on 100 cm2
    assert panel.cell_power(0.0, 25.0, CELL25_POWER_PER_AREA, 0.01) == 0.0


@pytest.mark.parametrize("kw, name", [({"tilt": 95.0}, "tilt"), ({"tilt": -1.0}, "tilt"),
                                      ({"azimuth": 360.0}, "azimuth"), ({"albedo": 1.5}, "albedo"),
                                      ({"model": "perezz"}, "transposition model")])
def test_bad_orientation_one_line(kw, name):
    import pandas as pd

    frame = pd.DataFrame({"ghi": [0.0, 100.0], "dni": [0.0, 50.0], "dhi": [0.0, 60.0]},
                         index=pd.date_range("2026-06-01", periods=2, freq="h", tz="UTC"))
    with pytest.raises(InputError, match=f"^{name}"):
        panel.plane_of_array(frame, 50.0, 10.0, **kw)


def test_tilt_needs_direct_and_diffuse():
    import pandas as pd

    frame = pd.DataFrame({"ghi": [0.0, 100.0], "dni": [math.nan] * 2, "dhi": [math.nan] * 2},
                         index=pd.date_range("2026-06-01", periods=2, freq="h", tz="UTC"))
    assert panel.plane_of_array(frame, 50.0, 10.0).tolist() == [0.0, 100.0]
    with pytest.raises(InputError, match="no dni and dhi"):
        panel.plane_of_array(frame, 50.0, 10.0, tilt=30.0)


def test_daily_energy_of_an_hourly_series_counts_the_real_hours_of_dst_days():
    """panel.daily_energy groups the hours by local date, so a 23-h or 25-h day of a DST zone sums
    its own hours: 1 W held over every hour of Europe/Berlin, 2025-03-29 to 2025-03-31 and
    2025-10-25 to 2025-10-27."""
    import pandas as pd

    for first, hours in (("2025-03-29", [24, 23, 24]), ("2025-10-25", [24, 25, 24])):
        start = pd.Timestamp(first, tz="Europe/Berlin")
        index = pd.date_range(start, start + pd.DateOffset(days=3), freq="h", inclusive="left")
        energy = panel.daily_energy(pd.Series(1.0, index=index))
        assert energy.tolist() == [3600.0 * h for h in hours]
