"""The public Python API: its names, its units and defaults, its errors, and the README example."""

import json
import math
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import optim
from optim.errors import InputError

#: The public names, frozen: a change here is a change of the API (update the README with it).
PUBLIC = (
    "load_drones", "load_cells", "load_catalogs", "catalog_paths", "catalog_table", "validate_catalog",
    "rank_drones", "select_drone",
    "optimise_battery",
    "run_design", "DesignResult", "hover_endurance",
    "simulate_chain", "SimulationResult",
    "resolve_start",
    "run_sweep", "SweepResult", "pareto_front", "best_per_scenario", "query_sweep", "write_report",
    "run_study", "study_names",
    "DEFAULTS",
    "OptimError", "InputError",
    "__version__",
)


def test_all_is_the_frozen_list_and_every_name_resolves():
    assert optim.__all__ == PUBLIC
    for name in PUBLIC:
        assert getattr(optim, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'design_chain'"):
        optim.design_chain  # noqa: B018


def test_facade_names_do_not_clash_with_the_sub_packages():
    import optim.design.search  # noqa: F401  (binds optim.design to the sub-package)
    import optim.sweep  # noqa: F401

    assert callable(optim.run_design) and callable(optim.run_sweep)
    assert not set(PUBLIC) & {"design", "sweep", "model", "cli", "api"}


def test_import_optim_is_light_and_help_lists_the_api():
    code = ("import sys, pydoc, optim; heavy = {'numpy', 'pandas', 'scipy', 'cvxpy', 'casadi', 'matplotlib', "
            "'pvlib', 'dask', 'numba'}; print(sorted(heavy & set(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
    text = subprocess.run([sys.executable, "-c", "import pydoc, optim; print(pydoc.plain(pydoc.render_doc(optim)))"],
                          capture_output=True, text=True, check=True).stdout
    listed = set(re.findall(r"^    (\w+)\(", text, re.M))
    assert {"rank_drones", "run_design", "optimise_battery", "simulate_chain", "run_sweep", "pareto_front",
            "best_per_scenario", "load_catalogs"} <= listed


def test_rank_reproduces_table3_of_the_selection_paper(published):
    """Table 3 of [1]: D = 100 km, cell 25, hop rule floor(D/s)+1; printed to 0.01 h (tolerance 0.005 h)."""
    table = optim.rank_drones(distance_km=100, cell=25, hops="paper")
    printed = published[(published["table"] == "3") & (published["quantity"] == "tjt_h")]
    ours = table.set_index("drone")["tjt_h"]
    assert len(printed) == 39
    diff = (ours.loc[printed["drone"]].to_numpy() - printed["value"].astype(float).to_numpy())
    assert np.abs(diff).max() < 0.005
    assert table.attrs["cell"] == 25


def test_keywords_carry_their_units(drones, cells):
    """distance_km=42, max_tjt_h=48, payload_kg=0.15 mean 42 km, 48 h, 0.15 kg: same as the SI scenario."""
    from optim.design import search

    api = optim.run_design(distance_km=42, max_tjt_h=48, payload_kg=0.15, top=5).best
    si = search.evaluate(drones, cells, search.Scenario(distance=42e3, max_tjt=48 * 3600.0, payload=0.15,
                                                        objective="tjt")).best.head(5)
    assert len(api) == 5
    pd.testing.assert_frame_equal(api.reset_index(drop=True), si.reset_index(drop=True))
    assert (api["tjt_h"] <= 48).all()


def test_defaults_are_the_command_lines(cli):
    """No keyword: the CLI's defaults (objective tjt, D = 100 km, top 10); same rows as ``optim design``."""
    status, out, _ = cli("design", "--format", "json")
    assert status == 0
    cli_rows = json.loads(out)
    result = optim.run_design()
    best = result.best
    assert len(best) == len(cli_rows) == optim.DEFAULTS["top"] == 10
    # the JSON rows are the API's columns, then the result's metadata as assumed_<key> columns
    assert list(best.columns) == [c for c in cli_rows[0] if not c.startswith("assumed_")]
    assert {k[len("assumed_"):]: v for k, v in cli_rows[0].items() if k.startswith("assumed_")} == \
        dict(result.meta, per="none")
    assert best["tjt_h"].is_monotonic_increasing  # ranked by TJT, not by energy
    assert best["drone"].tolist() == [r["drone"] for r in cli_rows]


def test_battery_columns_match_the_cli_json(cli):
    status, out, _ = cli("battery", "--format", "json")
    frame = optim.optimise_battery()
    assert status == 0 and list(frame.columns) == list(json.loads(out)[0])
    assert frame["height_m"].tolist() == [100.0, 300.0, 500.0]
    # a larger specific energy allows a larger optimum battery ([2], Eq. 14: m_b* grows with rho)
    bigger = optimise_battery_at(200.0)
    assert (bigger["battery_mass_kg"].to_numpy() > frame["battery_mass_kg"].to_numpy()).all()


def optimise_battery_at(energy_density_wh_kg):
    return optim.optimise_battery(energy_density_wh_kg=energy_density_wh_kg, max_battery_mass_kg=100.0)


@pytest.mark.parametrize("kwargs, parameter, flag", [
    ({"accel_m_s2": 12.0}, "accel_m_s2", "--accel"),
    ({"dc_efficiency": 1.5}, "dc_efficiency", "--dc-efficiency"),
    ({"height_m": [1.0]}, "height_m", "--height"),
    ({"airframe_mass_kg": float("nan")}, "airframe_mass_kg", "--airframe-mass"),
])
def test_errors_name_the_keyword_and_the_cli_its_flag(kwargs, parameter, flag):
    from optim.cli._errors import describe

    with pytest.raises(InputError) as info:
        optim.optimise_battery(**kwargs)
    assert info.value.parameter == parameter
    assert str(info.value).startswith(parameter + ": ")
    assert describe(info.value).startswith(flag + ": ")


@pytest.mark.parametrize("kwargs, message, flag", [
    ({"max_tjt_h": -1}, "max_tjt_h: got -1; allowed: a finite number > 0", "--max-tjt"),
    ({"min_energy_kj": -2.5}, "min_energy_kj: got -2.5; allowed: a finite number >= 0", "--min-energy"),
    ({"distance_km": float("nan")}, "distance_km: got nan; allowed: a finite number > 0", "--distance"),
    ({"budget_usd": 0}, "budget_usd: got 0; allowed: a finite number > 0", "--budget"),
    ({"panel_area_cm2": [100, -1]}, "panel_area_cm2: allowed: one or more values > 0", "--panel-area"),
    ({"panel_area_range_cm2": (50, 10)}, "panel_area_range_cm2 (50, 10): allowed: (lo, hi) with 0 < lo <= hi",
     "--panel-area-range"),
    ({"hops": "round"}, "hops 'round': allowed: ceil|paper", "--hops"),
    # keywords another one makes void were silently ignored
    ({"panel_area_cm2": 300, "panel_area_range_cm2": (50, 200)},
     "panel_area_range_cm2: replaces panel_area_cm2: give one of them", "--panel-area-range"),
    ({"panel_area_cm2": [300], "panel_tiles": [4]}, "panel_tiles: replaces panel_area_cm2: give one of them",
     "--panel-tiles"),
    ({"panel_model": "paper", "areal_density_kg_m2": 3}, "areal_density_kg_m2 3: applies to the catalog panel; "
     "panel_model paper's panel has no mass and no price; allowed: with panel_model catalog", "--areal-density"),
    ({"relay": "hover"}, "relay hover: applies to the link budget: add radio MODULE|default", "--relay"),
    ({"hover_height_m": 50}, "hover_height_m 50: applies to the link budget: add radio MODULE|default",
     "--hover-height"),
])
def test_design_errors_name_the_keyword_in_its_unit(kwargs, message, flag):
    """The scenario's own check speaks in SI fields (max_tjt in s); run_design reports the keyword the
    user gave, with the value as given (-1 h, not -3600 s), and the CLI maps it to its flag."""
    from optim.cli._errors import describe

    with pytest.raises(InputError) as info:
        optim.run_design(**kwargs)
    assert str(info.value) == message
    assert info.value.parameter == message.split(":")[0].split(" ")[0]
    assert describe(info.value).startswith(flag)


def test_flag_mapping_and_the_one_argument_form():
    from optim.cli._errors import describe, flag_for

    assert flag_for("max_tjt") == "--max-tjt" and flag_for("distance") == "--distance"
    assert flag_for("max_tjt_h") == "--max-tjt" and flag_for("payload_kg") == "--payload"
    assert flag_for("radio frequency [Hz]") == "radio frequency [Hz]"
    plain = InputError("d.csv:4: speed_kmh: empty")
    assert plain.parameter is None and str(plain) == describe(plain) == "d.csv:4: speed_kmh: empty"
    valued = InputError("above the lift limit", parameter="payload_kg", value="0.5")
    assert str(valued) == "payload_kg 0.5: above the lift limit"
    assert describe(valued) == "--payload 0.5: above the lift limit"
    ref = InputError("applies to the link budget: add {radio} MODULE", parameter="antenna_height_m", refs=("radio",))
    assert str(ref) == "antenna_height_m: applies to the link budget: add radio MODULE"
    assert describe(ref) == "--antenna-height: applies to the link budget: add --radio MODULE"


def test_unknown_cell_and_drone_name_the_keyword():
    with pytest.raises(InputError) as info:
        optim.rank_drones(cell=999)
    assert info.value.parameter == "cell" and "allowed: 1-25" in str(info.value)
    with pytest.raises(InputError) as info:
        optim.simulate_chain(drone=9999, cell=25, distance_km=10)
    assert info.value.parameter == "drone"


def test_simulator_matches_eq3_of_the_ranking():
    """Constant sun, no airborne limit, Eq. 3's chain: the makespan of Fig. 2 equals Eq. 3, as the ranking
    computes it."""
    sim = optim.simulate_chain(drone=3, cell=25, distance_km=10, airborne=1000, slots="range")
    ranked = optim.rank_drones(distance_km=10, cell=25).set_index("drone_id")
    assert sim.summary["makespan_h"] == pytest.approx(sim.summary["tjt_h"], rel=1e-9)
    assert sim.summary["tjt_h"] == pytest.approx(ranked.loc[3, "tjt_h"], rel=1e-9)
    assert len(sim.schedule) > 0


def test_simulator_says_why_the_lead_tjt_is_infinite():
    """Under a real sun a lead whose journey would not end within the horizon gets TJT inf and a
    warning that says so; a journey that ends gets neither."""
    kw = dict(drone=24, cell=25, distance_km=20, sun="clear-sky", site="69.65,18.96", start="2025-10-01T08:00Z",
              radio_range_km=2)
    tiny = optim.simulate_chain(panel_area_cm2=2, **kw)  # Tromso from 1 October: 9 recharges on 2 cm^2
    assert tiny.summary["tjt_h"] == float("inf") and math.isfinite(tiny.summary["makespan_h"])
    assert [w for w in tiny.warnings if w.startswith("tjt_h inf:")] == [
        "tjt_h inf: one drone flying all 10 hops with 9 recharges would not arrive within 400 days, the longest "
        "searched, under this sun (makespan_h is the chain's)"]
    normal = optim.simulate_chain(**kw)
    assert math.isfinite(normal.summary["tjt_h"]) and not any(w.startswith("tjt_h") for w in normal.warnings)


def test_simulator_payload_checks(tmp_path):
    """The checks that lived in ``optim simulate``: a payload needs a mass, within lift and take-off limits."""
    path = tmp_path / "d.csv"
    path.write_text("# catalog: drones\n# version: 1\n"
                    "drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,mass_kg,"
                    "price_usd,max_takeoff_mass_kg,max_payload_kg,source\n"
                    "1,Lifter,3000,11.1,20,50,1.0,300,1.3,0.4,test\n"
                    "2,Massless,3000,11.1,20,50,,300,,,test\n", encoding="utf-8")
    kw = {"cell": 25, "distance_km": 10, "drones": path}
    with pytest.raises(InputError, match=r"Lifter\): payload above max_payload_kg \(the lift limit.*\(0.4 kg\)") as info:
        optim.simulate_chain(drone=1, payload_kg=0.5, **kw)
    assert info.value.parameter == "payload_kg" and str(info.value).startswith("payload_kg 0.5: ")
    with pytest.raises(InputError, match=r"take-off mass above max_takeoff_mass_kg \(1.3 kg, drone 1 kg\)"):
        optim.simulate_chain(drone=1, payload_kg=0.35, **kw)
    with pytest.raises(InputError, match="Massless\\): mass_kg unknown: the take-off mass is needed with a payload"):
        optim.simulate_chain(drone=2, payload_kg=0.1, **kw)
    light = optim.simulate_chain(drone=1, payload_kg=0.2, airborne=1000, **kw).summary
    empty = optim.simulate_chain(drone=1, airborne=1000, **kw).summary
    assert light["tjt_h"] > empty["tjt_h"]  # Eq. 9: a payload shortens the range


def test_pareto_front_of_any_frame_against_brute_force():
    rng = np.random.default_rng(7)
    frame = pd.DataFrame({"a": rng.random(300), "b": rng.random(300), "g": rng.integers(0, 3, 300)})
    front = optim.pareto_front(frame, {"a": "min", "b": "max"})

    def dominated(i, rows):
        return ((rows["a"] <= rows.at[i, "a"]) & (rows["b"] >= rows.at[i, "b"])
                & ((rows["a"] < rows.at[i, "a"]) | (rows["b"] > rows.at[i, "b"]))).any()

    brute = sorted(i for i in frame.index if not dominated(i, frame))
    assert sorted(frame.reset_index().merge(front, on=["a", "b", "g"])["index"]) == brute
    grouped = optim.pareto_front(frame, {"a": "min", "b": "max"}, by="g")
    for g, rows in frame.groupby("g"):
        expect = {i for i in rows.index if not dominated(i, rows)}
        assert len(grouped[grouped["g"] == g]) == len(expect)
    with pytest.raises(InputError, match="'tjt_h' not in the frame"):
        optim.pareto_front(frame)


def test_best_per_scenario_against_groupby():
    frame = pd.DataFrame({"distance_km": [10, 10, 20, 20, 20], "tjt_h": [3.0, 1.0, 5.0, 4.0, np.nan],
                          "e_a2g_J": [1.0, 2.0, 9.0, 3.0, 99.0], "feasible": [True, True, True, False, True]})
    best = optim.best_per_scenario(frame, "distance_km")
    assert best["tjt_h"].tolist() == [1.0, 5.0]  # the infeasible 4.0 and the unknown TJT are never chosen
    energy = optim.best_per_scenario(frame, "distance_km", objective="energy")
    assert energy["e_a2g_J"].tolist() == [2.0, 99.0]


SPEC = {"grid": {"distance_km": [50]}, "model": {"objective": "tjt"}, "catalogs": {"drone_ids": [3, 6],
                                                                                  "cell_ids": [25]}}


def test_sweep_from_a_dict_equals_the_sweep_from_its_file(tmp_path):
    from optim.api_run import spec_to_toml

    (tmp_path / "s.toml").write_text(spec_to_toml(SPEC), encoding="utf-8")
    a = optim.run_sweep(SPEC, tmp_path / "a")
    b = optim.run_sweep(tmp_path / "s.toml", tmp_path / "b")
    assert a.manifest["counts"] == b.manifest["counts"] and a.manifest["counts"]["scenarios"] == 1
    pd.testing.assert_frame_equal(a.pareto(), b.pareto())
    pd.testing.assert_frame_equal(a.designs(), b.designs())
    with pytest.raises(InputError, match=r"\[grid\] distance_km: got -5"):
        optim.run_sweep({"grid": {"distance_km": [-5]}}, tmp_path / "c")
    assert not (tmp_path / "c").exists()


def test_a_dict_spec_speaks_of_its_tables_and_resolves_paths_from_the_working_folder(tmp_path, monkeypatch):
    """The dict goes through a temporary TOML file: its errors must not name that file, a relative
    weather file is the caller's (not the temporary folder's), and no spec file is recorded."""
    from optim import weather

    with pytest.raises(InputError) as info:
        optim.run_sweep({"grid": {"distance_km": [10], "max_tjt_h": [-1]}}, tmp_path / "x")
    assert str(info.value) == "spec: [grid] max_tjt_h: got -1; allowed: a number > 0"
    assert info.value.parameter == "spec"
    (tmp_path / "w").mkdir()
    (tmp_path / "w" / "site.csv").write_bytes(weather.resolve("sand-point").read_bytes())
    monkeypatch.chdir(tmp_path / "w")
    spec = {**SPEC, "model": {"objective": "tjt", "sun": "weather", "weather": "site.csv",
                              "start": "1990-06-01T12:00:00+00:00"}}
    result = optim.run_sweep(spec, tmp_path / "a")
    assert result.manifest["spec"]["model"]["weather"] == str(tmp_path / "w" / "site.csv")
    assert result.manifest["spec_file"] is None and result.manifest["counts"]["scenarios_not_evaluated"] == 0
    bundled = optim.run_sweep({**spec, "model": {**spec["model"], "weather": "sand-point"}}, tmp_path / "b")
    assert bundled.manifest["spec"]["model"]["weather"] == "sand-point"
    pd.testing.assert_frame_equal(result.pareto(), bundled.pareto())  # the same file's sun


def test_run_design_reports_why_nothing_is_feasible():
    result = optim.run_design(distance_km=100, max_tjt_h=1)
    assert len(result.best) == 0 and result.infeasible


def _readme_example(root):
    text = (root / "README.md").read_text(encoding="utf-8")
    section = text.split("## Python API", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_python_api_example_runs_as_written(root, tmp_path):
    code = _readme_example(root)
    assert "import optim" in code
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip()


@pytest.mark.parametrize("function, kwargs, message", [
    ("rank_drones", {"panel_area_cm2": 0}, "panel_area_cm2: got 0, allowed: a finite number > 0"),
    ("rank_drones", {"panel_area_cm2": float("nan")}, "panel_area_cm2: got nan, allowed: a finite number > 0"),
    ("rank_drones", {"charging_cost_usd": -500}, "charging_cost_usd: got -500, allowed: a finite number >= 0 and <= 1e+12"),
    ("select_drone", {"charging_cost_usd": -500}, "charging_cost_usd: got -500, allowed: a finite number >= 0 and <= 1e+12"),
])
def test_ranking_refuses_a_panel_or_charging_cost_the_cli_refuses(function, kwargs, message):
    """``optim rank --panel-area 0`` and ``--charging-cost -500`` are refused by the command line; the
    API ranked infinite or NaN TJTs as feasible and negative chain costs first."""
    with pytest.raises(InputError) as info:
        getattr(optim, function)(**kwargs)
    assert str(info.value) == message


@pytest.mark.parametrize("kwargs, parameter", [
    ({"tjt": "simulate"}, "tjt"),
    ({"tjt": "simulate", "max_tjt_h": 1}, "tjt"),
    ({"per": "drones", "max_tjt_h": 1}, "per"),
])
def test_run_design_refuses_an_unknown_tjt_or_per_even_when_nothing_is_feasible(kwargs, parameter):
    """A misspelt ``tjt`` was silently the closed form, and ``per`` was only checked when a design was feasible."""
    with pytest.raises(InputError) as info:
        optim.run_design(**kwargs)
    assert info.value.parameter == parameter and "allowed: " in str(info.value)


@pytest.mark.parametrize("kwargs, message", [
    ({"payload_kg": -1}, "payload_kg: got -1, allowed: a finite number >= 0"),
    ({"payload_kg": float("nan")}, "payload_kg: got nan, allowed: a finite number >= 0"),
    ({"radio_range_km": -1}, "radio_range_km: got -1, allowed: a finite length > 0"),
    ({"radio_range_km": float("nan")}, "radio_range_km: got nan, allowed: a finite length > 0"),
])
def test_simulator_refuses_a_negative_payload_and_names_the_radio_range_keyword(kwargs, message):
    """Before: payload_kg=-1 simulated a '-1 kg' chain, NaN was blamed on ``speed``, and a bad radio
    range read ``radio_range -1000: ... m`` (the model's field, in metres)."""
    with pytest.raises(InputError) as info:
        optim.simulate_chain(drone=24, cell=25, distance_km=100, **kwargs)
    assert str(info.value) == message


@pytest.mark.parametrize("call, message", [
    (lambda: optim.run_design(sun="sunny"), "sun 'sunny': allowed: constant|clear-sky|weather"),
    (lambda: optim.simulate_chain(drone=24, cell=25, distance_km=100, sun="sunny"),
     "sun 'sunny': allowed: constant|clear-sky|series|weather"),
])
def test_an_unknown_sun_is_named_as_such(call, message):
    """Before: run_design said ``start: sun sunny needs start ...`` and simulate_chain took any unknown
    sun for ``series`` (``sun series: needs irradiance_csv PATH``)."""
    with pytest.raises(InputError) as info:
        call()
    assert str(info.value) == message


@pytest.mark.parametrize("call", [
    lambda cells: optim.rank_drones(cells=cells), lambda cells: optim.rank_drones(cell=25, cells=cells),
    lambda cells: optim.select_drone(cells=cells), lambda cells: optim.run_design(cells=cells),
    lambda cells: optim.simulate_chain(drone=24, cell=25, distance_km=10, cells=cells),
])
def test_an_empty_cell_frame_is_refused_as_a_file_without_rows_is(call, cells):
    """A filtered-away cell frame raised IndexError (rank, select) or ValueError from min() (cell=25)."""
    with pytest.raises(InputError) as info:
        call(cells[cells["power_per_area"] > 1e9])
    assert info.value.parameter == "cells" and "no rows" in str(info.value)


@pytest.mark.parametrize("kwargs, message", [
    ({"resize_battery": (0.5,)}, "resize_battery (0.5,): allowed (lo, hi) with 0 <= lo <= hi, 0 < hi <= 1e+06"),
    ({"resize_battery": (0.5, 1, 2)},
     "resize_battery (0.5, 1, 2): allowed (lo, hi) with 0 <= lo <= hi, 0 < hi <= 1e+06"),
    ({"max_hops": 2.5}, "max_hops 2.5: allowed: an integer >= 1"),
])
def test_run_design_refuses_a_malformed_resize_range_and_a_fractional_max_hops(kwargs, message):
    """Before: ``ValueError: not enough values to unpack`` from the scenario's check, and max_hops=2.5
    passed the check (int(2.5) = 2) and then made every design infeasible."""
    with pytest.raises(InputError) as info:
        optim.run_design(**kwargs)
    assert str(info.value) == message


@pytest.mark.parametrize("call, parameter", [
    (lambda f: optim.pareto_front(f, {"tjt_h": "minimum"}), "objectives"),
    (lambda f: optim.pareto_front(f, by="distance"), "by"),
    (lambda f: optim.pareto_front(f, by=["drone", "distance"]), "by"),
    (lambda f: optim.best_per_scenario(f, by="distance"), "by"),
])
def test_fronts_name_a_bad_sense_or_a_missing_scenario_column(call, parameter):
    """Before: a raw ``ValueError: sense[0]`` from optim.design.pareto and a pandas ``KeyError: 'distance'``."""
    frame = pd.DataFrame({"drone": ["a", "b"], "tjt_h": [1.0, 2.0], "cost_usd": [2.0, 1.0]})
    with pytest.raises(InputError) as info:
        call(frame)
    assert info.value.parameter == parameter and "allowed: " in str(info.value)


@pytest.mark.parametrize("function", ["rank_drones", "run_design"])
@pytest.mark.parametrize("kwargs, message", [
    ({"antenna_height_m": -1}, "antenna_height_m: got -1, allowed: a finite height >= 0"),
    ({"relay": "hover", "hover_height_m": float("nan")}, "hover_height_m: got nan, allowed: a finite height > 0"),
    # a relay hovering at 0 m is landed (the CLI's --hover-height refused 0; the API ranked it, hover power paid)
    ({"relay": "hover", "hover_height_m": 0}, "hover_height_m: got 0, allowed: a finite height > 0"),
    ({"hover_height_m": 0.0}, "hover_height_m: got 0, allowed: a finite height > 0"),
])
def test_radio_heights_name_their_keyword(function, kwargs, message):
    """Before: ``antenna_height: got -1 m, ...`` (rank) or ``tx_height: ...`` (design), no parameter."""
    with pytest.raises(InputError) as info:
        getattr(optim, function)(radio="default", **kwargs)
    assert str(info.value) == message and info.value.parameter == message.split(":")[0]


@pytest.mark.parametrize("kwargs, parameter", [
    ({"link_model": "flat-earth"}, "link_model"), ({"frequency_mhz": -1}, "frequency_mhz"),
    ({"bandwidth_khz": 0}, "bandwidth_khz"),
    # parameter None ('relay_factor: got 2, ...'), 'fade margin [dB]', 'noise figure [dB]', 'radio required_snr_dB'
    ({"relay_factor": 2}, "relay_factor"), ({"fade_margin_db": -5}, "fade_margin_db"),
    ({"noise_figure_db": float("nan")}, "noise_figure_db"), ({"required_snr_db": float("inf")}, "required_snr_db"),
    ({"required_snr_db": -1e308}, "required_snr_db"),  # an OverflowError
])
def test_link_budget_keywords_name_themselves(kwargs, parameter):
    """Before: ``link model 'flat-earth': ...`` and ``radio frequency [Hz]: got -1e+06`` (Hz, not MHz)."""
    with pytest.raises(InputError) as info:
        optim.rank_drones(radio="default", **kwargs)
    assert info.value.parameter == parameter and str(info.value).startswith(parameter)


def test_a_front_refuses_an_objective_column_of_text():
    """Before: a raw pandas ``ValueError: could not convert string to float: 'a'``."""
    frame = pd.DataFrame({"drone": ["a", "b"], "tjt_h": [1.0, 2.0], "cost_usd": [2.0, 1.0]})
    with pytest.raises(InputError) as info:
        optim.pareto_front(frame, {"tjt_h": "min", "drone": "min"})
    assert info.value.parameter == "objectives"
    assert str(info.value) == "objectives: column 'drone' is not numeric (holds 'a'); allowed: columns of numbers"


@pytest.mark.parametrize("objective", ["energy", "tjt", "cost"])
def test_best_per_scenario_breaks_ties_as_run_design(objective):
    """A sweep's best per scenario is run_design's top design for the same scenario: equal objective
    values (E_A2G does not depend on the cell) are ordered as the search orders them (TJT, cost,
    -E_A2G, drone, cell, area, n), not by the row order of the frame."""
    result = optim.run_design(distance_km=42, payload_kg=0.15, max_tjt_h=48, objective=objective, per="none", top=1)
    frame = result.designs.sample(frac=1.0, random_state=0).assign(distance_km=42.0)
    best = optim.best_per_scenario(frame, "distance_km", objective=objective).iloc[0]
    top = result.best.iloc[0]
    assert (best["drone"], best["cell_id"], best["panel_area_cm2"], best["hops"]) == \
        (top["drone"], top["cell_id"], top["panel_area_cm2"], top["hops"])
    assert best["tjt_h"] == top["tjt_h"]


def test_simulate_chain_panel_model_catalog_is_run_designs_design():
    """simulate_chain(panel_model="catalog") weighs the panel as run_design's default does: the
    makespan with no airborne limit on Eq. 3's chain is the design's closed-form TJT; "paper" (default) is
    rank's."""
    design = optim.run_design(distance_km=100, payload_kg=0.15, per="drone", top=100).best
    row = design[design["drone"] == "Hubsan X4 H107D"].iloc[0]
    kw = dict(drone="Hubsan X4 H107D", cell=int(row["cell_id"]), distance_km=100, payload_kg=0.15, airborne=10_000)
    sim = optim.simulate_chain(panel_model="catalog", slots="range", **kw)
    assert sim.summary["hops"] == row["hops"] and sim.summary["makespan_h"] == pytest.approx(row["tjt_h"], rel=1e-9)
    ranked = optim.rank_drones(distance_km=100, payload_kg=0.15, cell=int(row["cell_id"]))
    ranked = ranked[ranked["drone"] == "Hubsan X4 H107D"].iloc[0]
    paper = optim.simulate_chain(**kw)
    assert paper.summary["hops"] == ranked["hops"] and paper.meta["panel_model"] == "paper"
    with pytest.raises(InputError) as err:
        optim.simulate_chain(panel_model="none", **kw)
    assert err.value.parameter == "panel_model"


def test_hover_endurance_of_a_design_is_the_relays_tau_for_every_model_kind(drones):
    """A hovering relay's endurance E_A2G / (P(0) + P_t) ([1] tau of Eq. 5, :mod:`optim.model.relay`):
    the rotorcraft entry has Zeng's P(0) at its design mass (it was NaN), and the radio's transmit
    power is added for every row, as ``rank --relay hover`` adds it (it was left out here)."""
    from optim.model import node, propulsion
    from optim.model import radio as link
    from optim.rotorcraft_catalog import reference_uav

    res = optim.run_design(rotorcraft=True, objective="energy", distance_km=40.0, max_hops=40, radio="default",
                           relay="hover", per="drone", top=40)
    best = res.best.set_index("drone")
    p_t = 10 ** ((link.radio_module("default").transmit_power_dBm - 30.0) / 10)
    uav = reference_uav()
    rotor = best.loc[uav.model]
    p0 = float(propulsion.hover_power(rotor["total_mass_kg"], uav.rotor))
    assert rotor["hover_endurance_h"] == pytest.approx(rotor["e_a2g_J"] / (p0 + p_t) / 3600.0, rel=1e-12)
    mantis = best.loc["Yuneec Mantis Q"]
    d = drones.set_index("model").loc["Yuneec Mantis Q"]
    p = float(node.calibrated_power(mantis["total_mass_kg"] / d["mass"], d["battery_energy"] / d["flight_time"], 1.0))
    assert mantis["hover_endurance_h"] == pytest.approx(mantis["e_a2g_J"] / (p + p_t) / 3600.0, rel=1e-12)
    assert best["hover_endurance_h"].notna().all()


def test_a_chain_longer_than_the_search_takes_is_refused_not_counted_in_wrapped_integers():
    """1e300 km listed every design with -2^63 drones and the reason 'hop too long'; the longest
    chain taken (1e9 km) still has exact hop counts, ceil(D / hop) of every feasible design."""
    with pytest.raises(InputError) as err:
        optim.run_design(distance_km=1e300)
    assert str(err.value) == "distance_km: got 1e+300; allowed: at most 1e+12 m (1e+09 km)"
    far = optim.run_design(distance_km=1e9, top=1).best.iloc[0]
    assert 0 < far["hops"] < 2 ** 53



def test_a_year_of_hourly_starts_names_start_window_and_the_cli_its_flag():
    """starts x designs over the limit: the project's InputError naming start_window, before any journey."""
    from optim.cli._errors import describe

    with pytest.raises(InputError) as info:
        optim.run_design(sun="clear-sky", site="45,10", start_window="2025-01-01:2025-12-31", distance_km=40,
                         payload_kg=0.15, max_hops=30)
    assert info.value.parameter == "start_window"
    assert str(info.value) == ("start_window 2025-01-01:2025-12-31: 8760 hourly starts x 3579 designs = 3.14e+07 "
                               "design-starts, more than the limit 2e+07; give start_step daily or a shorter window")
    assert describe(info.value).startswith("--start-window 2025-01-01:2025-12-31: ")
    assert describe(info.value).endswith("give --start-step daily or a shorter window")


# ---- progress of a real-sun search -----------------------------------------------------------------
DAY_WINDOW = dict(sun="clear-sky", site="45,10", start_window="2025-09-01:2025-09-01", distance_km=40, max_hops=12)


def test_run_design_reports_progress_and_answers_the_same():
    """A callable gets design-starts snapshots, the last final at the total; the tables are the same."""
    silent = optim.run_design(**DAY_WINDOW)
    seen = []
    reported = optim.run_design(**DAY_WINDOW, progress=seen.append)
    assert seen[-1].final and seen[-1].done == seen[-1].total == 24 * len(reported.designs)
    assert [p.done for p in seen] == sorted(p.done for p in seen)
    pd.testing.assert_frame_equal(reported.designs, silent.designs, check_exact=True)
    pd.testing.assert_frame_equal(reported.best, silent.best, check_exact=True)


def test_run_design_progress_counts_the_explanation_and_refuses_a_non_callable():
    """Nothing feasible: the searches that explain why are counted too (stage ``explaining``)."""
    seen = []
    res = optim.run_design(**DAY_WINDOW, max_tjt_h=1, progress=seen.append)
    assert res.infeasible and "explaining" in {p.stage for p in seen}
    assert seen[-1].final and seen[-1].done == seen[-1].total > 0
    assert sum(p.final for p in seen) == 1
    with pytest.raises(InputError) as info:
        optim.run_design(**DAY_WINDOW, progress="yes")
    assert info.value.parameter == "progress"


@pytest.mark.parametrize("function, kwargs", [
    ("rank_drones", {"hops": "round"}), ("rank_drones", {"payload_model": "mass"}), ("rank_drones", {"relay": "tree"}),
    ("select_drone", {"hops": "round"}), ("select_drone", {"payload_model": "mass"}),
    ("optimise_battery", {"objective": "range"}), ("optimise_battery", {"method": "newton"}),
    ("optimise_battery", {"units": "imperial"}), ("optimise_battery", {"profile": "loop"}),
])
def test_a_choice_keyword_names_itself(function, kwargs):
    """The message named the keyword but ``.parameter`` was None, so a script could not tell which one."""
    (name, value), = kwargs.items()
    with pytest.raises(InputError) as info:
        getattr(optim, function)(**kwargs)
    assert info.value.parameter == name and str(info.value).startswith(name) and f"'{value}'" in str(info.value)


def test_a_numpy_integer_is_a_number_everywhere_a_number_is():
    """``height_m=np.int64(100)`` raised ``TypeError: 'numpy.int64' object is not iterable`` (only int and float
    were read as one height), as ``panel_area_cm2=np.int64(100)`` did in run_design."""
    assert optim.optimise_battery(height_m=np.int64(100)).equals(optim.optimise_battery(height_m=100.0))
    mine = optim.run_design(distance_km=42, top=3, panel_area_cm2=np.int64(100)).best
    pd.testing.assert_frame_equal(mine, optim.run_design(distance_km=42, top=3, panel_area_cm2=100.0).best)


@pytest.mark.parametrize("cell", ["abc", 25.5, True])
def test_rank_drones_refuses_what_is_no_cell_id(cell):
    """'abc' was a raw ValueError from int(); 25.5 ranked cell 25 and True cell 1, silently."""
    with pytest.raises(InputError) as info:
        optim.rank_drones(cell=cell)
    assert info.value.parameter == "cell" and "allowed: an integer, one of 1-25" in str(info.value)


@pytest.mark.parametrize("kwargs, name", [({"drones": 5}, "drones"), ({"cells": ["cells.csv"]}, "cells")])
def test_a_catalog_keyword_that_is_no_path_nor_frame_names_itself(kwargs, name):
    """Before: ``TypeError: expected str, bytes or os.PathLike object, not int`` from open(), naming nothing."""
    with pytest.raises(InputError) as info:
        optim.rank_drones(**kwargs)
    assert info.value.parameter == name and "allowed: a catalog CSV path" in str(info.value)
