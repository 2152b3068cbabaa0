"""Catalog data (Tables 1-2 of the selection paper) and the loader's schema checks."""

import math

import numpy as np
import pandas as pd
import pytest

from optim import catalog
from optim.errors import InputError

# Table 1 of [1] prints the range s = v t_f rounded to 0.01 km; it is not stored in the catalog
# but checked here against speed x time (drone id -> printed range).
TABLE1_RANGE_KM = {
    3: 4.00, 6: 5.25, 10: 2.70, 13: 5.00, 15: 3.60, 17: 2.38, 20: 2.67, 22: 6.67, 23: 5.13, 24: 39.60,
    25: 5.00, 26: 3.60, 27: 11.00, 28: 15.83, 29: 16.00, 30: 4.50, 32: 3.00, 33: 4.67, 34: 13.07,
    35: 23.33, 36: 17.92, 37: 27.08, 38: 13.33, 39: 9.00, 40: 22.67, 41: 9.00, 42: 23.00, 43: 29.50,
    44: 36.00, 45: 35.75, 46: 34.80, 47: 12.08, 48: 23.33, 49: 28.17, 50: 46.67, 51: 36.00, 52: 41.85,
    53: 43.33, 54: 52.67,
}


def test_all_54_drones_and_25_cells(drones, cells):
    assert len(drones) == 54 and drones["drone_id"].tolist() == list(range(1, 55))
    assert len(cells) == 25 and cells["cell_id"].tolist() == list(range(1, 26))
    assert drones.attrs["catalog"]["version"] and cells.attrs["catalog"]["version"]
    assert (drones["source"].str.len() > 0).all() and (cells["source"].str.len() > 0).all()


def test_table1_range_column_equals_speed_times_time(drones):
    with_speed = drones[np.isfinite(drones["speed"])]
    assert set(with_speed["drone_id"]) == set(TABLE1_RANGE_KM)  # the 39 drones of Table 3
    for row in with_speed.itertuples():
        # printed to 0.01 km: the rounded value must be the printed one
        assert abs(row.flight_range / 1e3 - TABLE1_RANGE_KM[row.drone_id]) <= 0.005 + 1e-9, row.model


def test_units_converted_once_at_load(drones):
    mantis = drones[drones["model"] == "Yuneec Mantis Q"].iloc[0]
    assert mantis["battery_energy"] == pytest.approx(2.8 * 3.7 * 3600)  # 2800 mAh x 3.7 V in J
    assert mantis["battery_energy_Wh"] == pytest.approx(10.36)
    assert mantis["speed"] == pytest.approx(20.0)  # 72 km/h
    assert mantis["flight_time"] == pytest.approx(33 * 60)
    assert mantis["mass"] == pytest.approx(0.48)  # Table 4
    assert mantis["price_usd"] == pytest.approx(500)  # Table 8 c0 600 minus the 100 USD charging system


def test_cell25_exact_power_and_rounded_printed_figure(cells):
    c25 = cells[cells["cell_id"] == 25].iloc[0]
    # seed note 1: 0.25 W on 39 x 39 mm, Table 2 prints the rounded 1.64 W / 100 cm^2
    assert c25["power_per_area"] == pytest.approx(0.25 / 15.21e-4, rel=1e-12)
    assert round(c25["power_per_area"] / 100, 2) == c25["power_per_100cm2_W"] == 1.64
    others = cells[cells["cell_id"] != 25]
    assert np.allclose(others["power_per_area"], others["power_per_100cm2_W"] * 100)


def test_masses_and_prices_only_from_the_paper(drones):
    known_mass = dict(zip(drones.loc[drones["mass"].notna(), "model"], drones.loc[drones["mass"].notna(), "mass"]))
    assert known_mass == pytest.approx({
        "Overmax OV-X-Bee Drone 2.4": 0.1, "Hubsan X4 H107D": 0.035, "DJI Ryze Tello": 0.08,
        "Yuneec Mantis Q": 0.48, "Yuneec Breeze": 0.385, "Overmax X-Bee Drone 8.0": 0.52,
        "Syma X8 PRO": 0.76, "Hubsan H501A": 0.5, "Yuneec Typhoon Q500": 1.7,
    })
    priced = drones[drones["price_usd"].notna()]
    assert set(priced["model"]) == {"Yuneec Mantis Q", "Overmax OV-X-Bee Drone 2.4", "Hubsan X4 H107D",
                                    "Hubsan H501A", "Overmax X-Bee Drone 8.0"}
    assert all("price:" in s for s in priced["source"])


def test_catalog_dir_is_the_checkout_folder(root):
    assert catalog.catalog_dir() == root / "catalogs"


def _write(tmp_path, text, name="d.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


HEADER = "# catalog: drones\n# version: 1\n"
COLS = "drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,source\n"


@pytest.mark.parametrize("body, message", [
    ("drone_id,model,battery_voltage_V,flight_time_min,source\n1,a,3.7,10,x\n", "missing required column(s) battery_capacity_mAh"),
    (COLS + "1,a,abc,3.7,10,30,x\n", "d.csv:4: column battery_capacity_mAh: 'abc' is not a number"),
    (COLS + "1,a,-5,3.7,10,30,x\n", "d.csv:4: column battery_capacity_mAh: -5 is out of range"),
    (COLS + "1,a,nan,3.7,10,30,x\n", "column battery_capacity_mAh: 'nan' is not finite"),
    (COLS + "1,a,100,3.7,10,30,x\n1,b,100,3.7,10,30,x\n", "d.csv:5: column drone_id: duplicate id 1 (first on line 4)"),
    # a model name is a key (--drone NAME, --add-drones replaces by name): a second 'A' was silently shadowed
    (COLS + "1,a,100,3.7,10,30,x\n2,A ,100,3.7,10,30,x\n", "d.csv:5: column model: duplicate model 'A' (first on line 4)"),
    (COLS, "has a header but no rows"),
    ("", "empty drones catalog (no header row)"),
    ("drone_id,model\n", "metadata line '# catalog: ...' missing"),
    (COLS.replace("speed_kmh", "speed_ms") + "1,a,100,3.7,10,30,x\n", "unknown column 'speed_ms'"),
    (COLS + "1,a,100,3.7,,30,x\n", "column flight_time_min: value missing"),
    (COLS + "1,a,100,3.7,10,30\n", "d.csv:4: 6 fields, the header has 7"),
])
def test_bad_catalogs_name_line_and_column(tmp_path, body, message):
    raw = body.startswith("drone_id,model\n") or not body
    path = _write(tmp_path, body if raw else HEADER + body)
    with pytest.raises(InputError) as err:
        catalog.load_drones(path)
    text = str(err.value)
    assert "\n" not in text and str(path) in text
    assert message in text, text


def test_row_numbers_are_file_lines(tmp_path):
    path = _write(tmp_path, HEADER + COLS + "1,a,100,3.7,10,30,x\n2,b,100,3.7,-1,30,x\n")
    with pytest.raises(InputError, match=r"d\.csv:5: column flight_time_min: -1 is out of range"):
        catalog.load_drones(path)


def test_missing_file_and_empty_file(tmp_path):
    with pytest.raises(InputError, match="no such drones catalog file"):
        catalog.load_drones(tmp_path / "none.csv")
    with pytest.raises(InputError, match="empty cells catalog"):
        catalog.load_cells(_write(tmp_path, "# catalog: cells\n# version: 1\n", "c.csv"))


def test_user_catalog_round_trip(tmp_path):
    path = _write(tmp_path, HEADER + COLS + "7,My drone,1000,7.4,20,36,datasheet\n")
    frame = catalog.load_drones(path)
    assert frame.loc[0, "flight_range"] == pytest.approx(10.0 * 1200)
    assert math.isnan(frame.loc[0, "mass"])


# --- panel areal density and price per area (derived: Table 2 of [1] gives neither) ----------

CELL_HEAD = ("# catalog: cells\n# version: 1\n"
             "cell_id,length_mm,width_mm,power_per_100cm2_W,areal_density_kg_m2,areal_density_source,"
             "price_usd_per_cm2,price_source,source\n")


def test_every_panel_density_and_price_is_derived_by_its_stated_rule(cells):
    # independent re-derivation: Table 2 prints a thickness for 12 cells; the others take the median
    thickness = {1: 0.8, 3: 2.5, 4: 3, 5: 3, 6: 9, 9: 3, 11: 3, 17: 2, 20: 2.5, 21: 2, 22: 3, 23: 3}
    median = float(np.median(list(thickness.values())))
    assert median == 3.0
    for row in cells.itertuples():
        t = thickness.get(row.cell_id, median)
        assert row.panel_areal_density == pytest.approx(t * 1e-3 * 1200.0, rel=1e-12), row.cell_id
        per_area = 0.25 / 15.21e-4 if row.cell_id == 25 else row.power_per_100cm2_W * 100
        # 4 USD/W x power per area, stored in USD/cm2 rounded to 1e-6
        assert abs(row.panel_price_per_area - 4.0 * per_area) <= 0.5e-6 * 1e4, row.cell_id
        assert row.areal_density_derived and row.price_derived
        assert row.areal_density_source.startswith("derived: ") and "1200 kg/m3" in row.areal_density_source
        assert row.price_source.startswith("derived: ") and "4 USD per rated W" in row.price_source
    # the papers count no panel mass: the design search's columns keep only non-derived figures
    assert cells["areal_density"].isna().all() and cells["price_per_area"].isna().all()


def test_user_cell_catalog_overrides_with_its_own_figures(tmp_path):
    path = _write(tmp_path, CELL_HEAD + "1,50,50,1.2,2.5,datasheet,0.05,,shop\n2,50,50,1.2,1,derived: my rule,,,x\n",
                  "c.csv")
    frame = catalog.load_cells(path)
    assert frame.loc[0, "areal_density"] == 2.5 and frame.loc[0, "panel_areal_density"] == 2.5
    assert frame.loc[0, "price_per_area"] == pytest.approx(500.0) and not frame.loc[0, "price_derived"]
    assert math.isnan(frame.loc[1, "areal_density"]) and frame.loc[1, "panel_areal_density"] == 1.0
    assert frame.loc[1, "areal_density_derived"] and math.isnan(frame.loc[1, "panel_price_per_area"])


@pytest.mark.parametrize("row, message", [
    ("1,50,50,1.2,-2.5,,,,x\n", "c.csv:4: column areal_density_kg_m2: -2.5 is out of range"),
    ("1,50,50,1.2,,,-0.01,,x\n", "c.csv:4: column price_usd_per_cm2: -0.01 is out of range"),
    ("1,50,50,1.2,,,abc,,x\n", "c.csv:4: column price_usd_per_cm2: 'abc' is not a number"),
    ("1,50,50,1.2,,datasheet,,,x\n", "c.csv:4: column areal_density_source: 'datasheet' describes a missing"),
    ("1,50,50,1.2,,,,derived: x,x\n", "c.csv:4: column price_source: 'derived: x' describes a missing"),
    # a derived value names its rule (the bundled catalog's 'derived: <rule>'): a bare mark was accepted
    ("1,50,50,1.2,2.5,derived,,,x\n", "c.csv:4: column areal_density_source: 'derived' names no rule"),
    ("1,50,50,1.2,,,0.05,derived:  ,x\n", "c.csv:4: column price_source: 'derived:' names no rule"),
    ("1,50,50,1.2,,,0.05,derived by hand,x\n", "c.csv:4: column price_source: 'derived by hand' names no rule"),
])
def test_bad_panel_columns_name_line_and_column(tmp_path, row, message):
    path = _write(tmp_path, CELL_HEAD + row, "c.csv")
    with pytest.raises(InputError) as err:
        catalog.load_cells(path)
    assert "\n" not in str(err.value) and message in str(err.value), str(err.value)


@pytest.mark.parametrize("kind", ["drones", "cells"])
def test_every_bundled_value_has_its_source_and_every_derived_one_its_rule(cli, kind):
    """The bundled catalogs pass their own rules: validate accepts them, every figure beyond Table 1/2 of [1]
    is named in the row's source, and every derived figure is 'derived: <rule>'."""
    path = catalog.catalog_dir() / f"{kind}.csv"
    status, out, err = cli("catalog", "validate", path)
    assert status == 0 and "valid" in out, err
    raw = pd.read_csv(path, comment="#", dtype=str, keep_default_na=False)
    assert (raw["source"].str.strip() != "").all() and raw["source"].str.contains(r"\[1\] Table [12]").all()
    if kind == "drones":
        for column, named in (("mass_kg", "mass:"), ("price_usd", "price:"), ("max_takeoff_mass_kg", "takeoff"),
                              ("max_payload_kg", "payload"), ("battery_mass_kg", "battery mass"),
                              ("max_panel_area_cm2", "panel")):
            if column in raw:
                given = raw[raw[column].str.strip() != ""]
                assert given["source"].str.contains(named, regex=False).all(), (column, given["model"].tolist())
    else:
        for column, source in (("areal_density_kg_m2", "areal_density_source"), ("price_usd_per_cm2", "price_source")):
            given = raw[raw[column].str.strip() != ""]
            assert len(given) == len(raw)  # every cell has both figures, derived
            assert given[source].str.match(r"derived: \S").all(), given.loc[~given[source].str.match(r"derived: \S"),
                                                                            "cell_id"].tolist()


RATED_HEAD = "# catalog: cells\n# version: 1\ncell_id,length_mm,width_mm,power_per_100cm2_W,rated_power_W,source\n"


@pytest.mark.parametrize("row, per_100cm2", [
    ("25,39,39,1.64,250,x\n", 250 / 15.21 * 100),   # the rating in mW: 1644 W per 100 cm2, loaded as such
    ("25,3.9,3.9,1.64,0.25,x\n", 0.25 / 0.1521 * 100),  # the size in cm: 164 W per 100 cm2, past the cap of 100
    ("1,10,10,1.5,100,x\n", 1e4),
])
def test_a_rated_power_that_contradicts_the_printed_one_is_refused(tmp_path, row, per_100cm2):
    """rated_power_W takes precedence over power_per_100cm2_W and was taken whatever it said."""
    path = _write(tmp_path, RATED_HEAD + row, "c.csv")
    with pytest.raises(InputError) as err:
        catalog.load_cells(path)
    assert str(err.value).startswith(f"{path}:4: column rated_power_W: ")
    assert f"is {per_100cm2:.4g} W per 100 cm2, power_per_100cm2_W says 1." in str(err.value)


def test_a_rated_power_that_the_printed_one_rounds_is_taken(tmp_path):
    """Cell 25 of [1] (0.25 W on 39 x 39 mm, printed 1.64) and a rating printed to one digit (0.149 -> 0.1)."""
    path = _write(tmp_path, RATED_HEAD + "25,39,39,1.64,0.25,x\n2,100,100,0.1,0.149,x\n", "c.csv")
    frame = catalog.load_cells(path)
    assert frame["power_per_area"].tolist() == pytest.approx([0.25 / 15.21e-4, 0.149 / 1e-2])


@pytest.mark.parametrize("cell, allowed", [
    (25.5, "not a cell id"), (True, "not a cell id"), ("abc", "not a cell id"), (float("nan"), "not a cell id"),
    ([25], "not a cell id"), (26, "no such cell"),
])
def test_find_cell_refuses_what_is_no_cell_id(cells, cell, allowed):
    """int() took 25.5 for cell 25 and True for cell 1, and raised a raw ValueError for 'abc'."""
    with pytest.raises(InputError) as err:
        catalog.find_cell(cells, cell)
    assert err.value.parameter == "cell" and f": {allowed}; allowed: " in str(err.value) and "1-25" in str(err.value)


@pytest.mark.parametrize("cell", [25, 25.0, np.int64(25), "25", " 25 "])
def test_find_cell_takes_an_integer_in_any_spelling(cells, cell):
    assert int(catalog.find_cell(cells, cell)["cell_id"]) == 25
