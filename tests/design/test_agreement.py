"""Commands agree: every path that builds a chain gives the same hops, TJT, cost and status.

One question (catalog drone, cell 25, D, payload, payload reading, hop rule, a 30 h limit, a budget)
asked through every path that answers it:

- ``rank``: :func:`optim.design.ranking.rank_drones` (the reference);
- ``select``: step 4 of :func:`optim.design.ranking.select` (the 7-step method of [1]);
- ``search``: :func:`optim.design.search.evaluate` at the stock battery under constant sun, the
  smallest hop count of each drone;
- ``fastchain``: the sweep's chain kernel :func:`optim.design.fastchain.evaluate`;
- ``simulate``: the discrete-event simulator :func:`optim.model.schedule.simulate_chain` with
  no airborne limit (K = n), whose makespan is Eq. (3) of [1] when the lead never waits (it is
  an independent computation: event times, not the formula).

- ``api_rank`` / ``api_design``: the public API (:func:`optim.rank_drones`, :func:`optim.run_design`),
  keywords in the JSON units (km, kg, h, USD);
- ``cli_rank``: ``optim rank --format json``, through the real command line (in-process);
- ``sweep_search`` / ``sweep_chain``: one scenario of a sweep spec (a dict) through the sweep's
  ``search`` kernel (:func:`optim.sweep.evaluate_scenario`) and its ``chain`` kernel.

A path is one function in :data:`PATHS` returning a frame indexed by drone id with any of the
columns ``status``, ``reason``, ``hops``, ``tjt_s``, ``cost_usd``; a path that does not report a quantity
leaves the column out. More paths (the API, the sweep layer) are added by appending to PATHS.

Tolerance: relative 1e-12 on TJT and cost (the paths evaluate the same expressions in different
orders, so they may differ by rounding, a few ulp); hops and status exactly.
"""

import math

import numpy as np
import pandas as pd
import pytest

from optim.design import fastchain, search
from optim.design.ranking import rank_drones, select
from optim.model import chain
from optim.model.schedule import simulate_chain

CELL = 25  # the best cell (step 1 of [1])
MAX_TJT = 30 * 3600.0  # the paper's limit (Section 3 of [1]) [s]
CASES = [(d, p, m, h, None) for d in (10e3, 42e3, 100e3) for p in (0.0, 0.2) for m in ("speed", "time")
         for h in ("ceil", "paper")]
# with a budget [USD] (Table 8 of [1]: the Mantis Q chain costs 1800 USD, the Overmax 2.4 3750 USD)
CASES += [(100e3, p, "speed", "ceil", 3000.0) for p in (0.0, 0.2)]


def _frame(ids, **cols):
    return pd.DataFrame(cols, index=pd.Index(np.asarray(ids, dtype=np.int64), name="drone_id"))


def path_rank(drones, cells, D, payload, model, hops, budget):
    cell = cells[cells["cell_id"] == CELL].iloc[0]
    r = rank_drones(drones, cell, D, payload, max_tjt=MAX_TJT, budget=budget, hops=hops, payload_model=model)
    r = r[r["status"] != "skipped"]
    return _frame(r["drone_id"], status=r["status"].to_numpy(object), reason=r["reason"].to_numpy(object),
                  hops=r["hops"].to_numpy(float), tjt_s=r["tjt_h"].to_numpy(float) * 3600.0,
                  cost_usd=r["cost_usd"].to_numpy(float))


def path_select(drones, cells, D, payload, model, hops, budget):
    r = select(drones, cells, D, payload, max_tjt=MAX_TJT, budget=budget, hops=hops, payload_model=model).with_payload
    r = r[r["status"] != "skipped"]
    if budget is not None:  # the method applies the budget at step 7, not in its step-4 table
        return _frame(r["drone_id"], hops=r["hops"].to_numpy(float), tjt_s=r["tjt_h"].to_numpy(float) * 3600.0,
                      cost_usd=r["cost_usd"].to_numpy(float))
    return _frame(r["drone_id"], status=r["status"].to_numpy(object), reason=r["reason"].to_numpy(object),
                  hops=r["hops"].to_numpy(float), tjt_s=r["tjt_h"].to_numpy(float) * 3600.0,
                  cost_usd=r["cost_usd"].to_numpy(float))


def path_search(drones, cells, D, payload, model, hops, budget):
    sc = search.Scenario(distance=D, payload=payload, max_tjt=MAX_TJT, budget=budget, objective="tjt", hops_rule=hops,
                         panel_model="paper",  # rank is the paper's model: no panel mass
                         payload_model=model)
    d = search.evaluate(drones, cells[cells["cell_id"] == CELL], sc).designs
    first = d.sort_values("hops", kind="stable").groupby("drone_id").first()
    return _frame(first.index, status=first["status"].to_numpy(object), reason=first["reason"].to_numpy(object),
                  hops=first["hops"].to_numpy(float), tjt_s=first["tjt_h"].to_numpy(float) * 3600.0,
                  cost_usd=first["cost_usd"].to_numpy(float))


def path_fastchain(drones, cells, D, payload, model, hops, budget):
    cat = fastchain.Catalog.from_frames(drones, cells[cells["cell_id"] == CELL])
    one = lambda v: np.array([v], dtype=float)  # noqa: E731
    sc = fastchain.Scenarios(distance=one(D), payload=one(payload), max_tjt=one(MAX_TJT),
                             budget=one(np.inf if budget is None else budget),
                             panel_area=one(chain.PAPER_PANEL_AREA))
    res = fastchain.evaluate(cat, sc, fastchain.Options(hops_rule=hops, payload_model=model))
    code = res["status"][0]
    status = np.where(code == 2, "skipped", np.where(res["feasible"][0, :, 0], "ok", "infeasible")).astype(object)
    keep = code != 2
    return _frame(cat.drone_id[keep], status=status[keep], hops=res["hops"][0][keep],
                  tjt_s=res["tjt"][0, :, 0][keep], cost_usd=res["cost"][0][keep])


def path_simulate(drones, cells, D, payload, model, hops, budget):
    cell = cells[cells["cell_id"] == CELL].iloc[0]
    power = float(chain.panel_power(cell["power_per_area"]))
    ids, n, tjt = [], [], []
    for row in drones.itertuples(index=False):
        if not math.isfinite(row.speed) or (payload > 0 and not math.isfinite(row.mass)):
            continue
        ratio = chain.payload_range_ratio(row.mass, payload) if payload > 0 else 1.0
        v, t_f = chain.payload_flight(row.speed, row.flight_time, ratio, model)
        result = simulate_chain(D, float(v), float(t_f), row.battery_energy, power, hops=hops,
                                slots="range")  # Eq. 3's chain: with no airspace limit its makespan is Eq. 3
        ids.append(row.drone_id)
        n.append(result.hops)
        tjt.append(result.makespan)
    return _frame(ids, hops=np.asarray(n, dtype=float), tjt_s=np.asarray(tjt))


def _first_design(d):
    first = d.sort_values("hops", kind="stable").groupby("drone_id").first()
    return _frame(first.index, status=first["status"].to_numpy(object), reason=first["reason"].to_numpy(object),
                  hops=first["hops"].to_numpy(float), tjt_s=first["tjt_h"].to_numpy(float) * 3600.0,
                  cost_usd=first["cost_usd"].to_numpy(float))


def path_api_rank(drones, cells, D, payload, model, hops, budget):
    import optim

    r = optim.rank_drones(distance_km=D / 1e3, cell=CELL, payload_kg=payload, max_tjt_h=MAX_TJT / 3600.0,
                          budget_usd=budget, hops=hops, payload_model=model, drones=drones, cells=cells)
    r = r[r["status"] != "skipped"]
    return _frame(r["drone_id"], status=r["status"].to_numpy(object), reason=r["reason"].to_numpy(object),
                  hops=r["hops"].to_numpy(float), tjt_s=r["tjt_h"].to_numpy(float) * 3600.0,
                  cost_usd=r["cost_usd"].to_numpy(float))


def path_api_design(drones, cells, D, payload, model, hops, budget):
    import optim

    result = optim.run_design(distance_km=D / 1e3, payload_kg=payload, max_tjt_h=MAX_TJT / 3600.0, budget_usd=budget,
                              objective="tjt", hops=hops, payload_model=model, panel_model="paper", drones=drones,
                              cells=cells[cells["cell_id"] == CELL])
    return _first_design(result.designs)


def path_cli_rank(drones, cells, D, payload, model, hops, budget, *, _cache={}):
    """``optim rank --format json`` on a catalog file holding the same drones (written once)."""
    import json
    import tempfile
    from pathlib import Path

    key = id(drones)
    if key not in _cache:
        folder = Path(tempfile.mkdtemp(prefix="agreement-"))
        _cache[key] = _write_catalog(drones, folder / "drones.csv")
    argv = ["rank", "--distance", f"{D / 1e3!r}", "--payload", f"{payload!r}", "--cell", str(CELL), "--hops", hops,
            "--payload-model", model, "--max-tjt", f"{MAX_TJT / 3600.0!r}", "--drones", str(_cache[key]),
            "--format", "json"]
    if budget is not None:
        argv += ["--budget", f"{budget!r}"]
    status, out, err = run_cli_plain(argv)
    assert status == 0, err
    rows = pd.DataFrame(json.loads(out))
    rows = rows[rows["status"] != "skipped"]
    return _frame(rows["drone_id"], status=rows["status"].to_numpy(object), reason=rows["reason"].to_numpy(object),
                  hops=rows["hops"].to_numpy(float), tjt_s=rows["tjt_h"].to_numpy(float) * 3600.0,
                  cost_usd=rows["cost_usd"].astype(float).to_numpy())


def _spec(D, payload, model, hops, budget, kernel):
    from optim.api_run import load_sweep_spec

    grid = {"distance_km": [D / 1e3], "payload_kg": [payload], "max_tjt_h": [MAX_TJT / 3600.0]}
    if budget is not None:
        grid["budget_usd"] = [budget]
    model_keys = {"hops": hops, "payload_model": model}
    if kernel == "search":  # the chain kernel is the paper's model; the search's panel model pinned to it
        model_keys.update(objective="tjt", panel_model="paper")
    return load_sweep_spec({"grid": grid, "model": model_keys,
                            "catalogs": {"cell_ids": [CELL]}, "run": {"kernel": kernel}})


def path_sweep_search(drones, cells, D, payload, model, hops, budget):
    from optim import sweep

    d = sweep.evaluate_scenario(_spec(D, payload, model, hops, budget, "search"), 0, drones,
                                cells[cells["cell_id"] == CELL])
    return _first_design(d[d["status"] != "skipped"])


def path_sweep_chain(drones, cells, D, payload, model, hops, budget):
    from optim.sweep import kernels

    spec = _spec(D, payload, model, hops, budget, "chain")
    cat = fastchain.Catalog.from_frames(drones, cells[cells["cell_id"] == CELL])
    sc, _ = kernels.chain_scenarios(spec, 0, 1)
    res = fastchain.evaluate(cat, sc, kernels.chain_options(spec))
    code = res["status"][0]
    status = np.where(code == 2, "skipped", np.where(res["feasible"][0, :, 0], "ok", "infeasible")).astype(object)
    keep = code != 2
    return _frame(cat.drone_id[keep], status=status[keep], hops=res["hops"][0][keep],
                  tjt_s=res["tjt"][0, :, 0][keep], cost_usd=res["cost"][0][keep])


#: Catalog column, frame field and the factor frame = column x factor, for the fields the probes change.
PROBE_COLUMNS = (("mass_kg", "mass", 1.0), ("price_usd", "price_usd", 1.0),
                 ("max_takeoff_mass_kg", "max_takeoff_mass", 1.0), ("max_payload_kg", "max_payload", 1.0))


def run_cli_plain(argv):
    """Run the optim CLI in-process; return (status, stdout, stderr)."""
    import contextlib
    import io

    from optim.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(argv)
        except SystemExit as exc:
            status = exc.code
    return status, out.getvalue(), err.getvalue()


def _write_catalog(drones, path):
    """The drone frame (SI, as loaded) written back as a catalog CSV in the bundled file's units."""
    from optim import catalog

    bundled = catalog.catalog_dir() / "drones.csv"
    lines = bundled.read_text(encoding="utf-8").splitlines()
    header_at = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    extra = drones[~drones["drone_id"].isin(catalog.load_drones()["drone_id"])]
    import csv
    import io

    header = next(csv.reader([lines[header_at]]))
    base = {int(next(csv.reader([line]))[0]): line for line in lines[header_at + 1:] if line.strip()}
    out = lines[:header_at + 1] + [base[i] for i in sorted(base)]
    for row in extra.itertuples(index=False):
        src = next(csv.reader([base[24]]))  # the probes are Mantis Q copies (see _with_rule_probes)
        values = dict(zip(header, src))
        values[header[0]] = str(row.drone_id)
        values[header[1]] = row.model
        for column, field, scale in PROBE_COLUMNS:
            if column in values:
                v = getattr(row, field)
                values[column] = "" if not np.isfinite(v) else repr(float(v) / scale)
        buf = io.StringIO()
        csv.writer(buf, lineterminator="").writerow([values[h] for h in header])
        out.append(buf.getvalue())
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


#: Every path; the first is the reference.
PATHS = [path_rank, path_select, path_search, path_fastchain, path_simulate, path_api_rank, path_api_design,
         path_cli_rank, path_sweep_search, path_sweep_chain]


def _with_rule_probes(drones):
    """The catalog plus four copies of the Mantis Q that trip the lift, MTOW, unknown-mass and
    unknown-price rules (no catalog drone does within the 30 h limit)."""
    base = drones[drones["drone_id"] == 24].iloc[0]
    probes = []
    for new_id, change in ((901, {"max_payload": 0.1}), (902, {"max_takeoff_mass": 0.6}), (903, {"mass": np.nan}),
                           (904, {"price_usd": np.nan})):
        row = base.copy()
        row["drone_id"], row["model"] = new_id, f"probe {new_id}"
        for key, value in change.items():
            row[key] = value
        probes.append(row)
    out = pd.concat([drones, pd.DataFrame(probes)], ignore_index=True)
    out["drone_id"] = out["drone_id"].astype(drones["drone_id"].dtype)
    return out


@pytest.fixture(scope="module")
def answer(drones, cells):
    """``answer(case, path)``: the path's frame for the case, computed once per process when a test
    first asks (under pytest-xdist each worker computes only the cases of its own tests; the
    simulator's 26 cases are most of the module's time) [-]."""
    every = _with_rule_probes(drones)
    cache = {}

    def get(case, path):
        if (case, path.__name__) not in cache:
            cache[case, path.__name__] = path(every, cells, *case)
        return cache[case, path.__name__]

    return get


@pytest.mark.parametrize("case", CASES, ids=[f"{d / 1e3:g}km-{p:g}kg-{m}-{h}" + ("" if b is None else f"-{b:g}usd")
                                             for d, p, m, h, b in CASES])
@pytest.mark.parametrize("path", PATHS[1:], ids=[p.__name__ for p in PATHS[1:]])
def test_path_agrees_with_rank(answer, case, path):
    ref = answer(case, PATHS[0])
    got = answer(case, path)
    # without payload: every drone with a speed (39 in Table 1 of [1]) and the 4 probes; with one, those
    # with a mass too (Tables 4-7 of [1] give 9; the probe without a mass is skipped)
    assert len(ref) == (43 if case[1] == 0 else 12)
    assert sorted(got.index) == sorted(ref.index), "the same drones are evaluated (the others are skipped)"
    got = got.loc[ref.index]
    if "status" in got:
        assert (got["status"] == ref["status"]).all(), got[got["status"] != ref["status"]]
    if "reason" in got:  # one reason string per rule (optim.model.feasibility)
        assert (got["reason"] == ref["reason"]).all(), got[got["reason"] != ref["reason"]]
    assert (got["hops"] == ref["hops"]).all(), got[got["hops"] != ref["hops"]]
    np.testing.assert_allclose(got["tjt_s"], ref["tjt_s"], rtol=1e-12, atol=0)
    if "cost_usd" in got:
        np.testing.assert_allclose(got["cost_usd"], ref["cost_usd"], rtol=1e-12, atol=0, equal_nan=True)


def test_every_rule_is_exercised(answer):
    """The cases reach the limit and the lift rules, so the status and reason comparison is not vacuous."""
    from optim.model import feasibility

    seen = set()
    for case in CASES:
        seen |= set(answer(case, PATHS[0])["reason"])
    rules = ("over_max_tjt", "over_lift", "over_mtow", "over_budget", "price_unknown")
    assert {feasibility.REASONS[k] for k in rules} | {""} <= seen


def test_the_paths_answer_the_papers_question(answer):
    """The Mantis Q with 0.2 kg over 100 km: 4 drones, 20.88 h (Table 6 of [1]) on every path."""
    for path in PATHS:
        frame = answer((100e3, 0.2, "speed", "ceil", None), path)
        assert frame.loc[24, "hops"] == 4, path.__name__
        assert round(frame.loc[24, "tjt_s"] / 3600.0, 2) == 20.88, path.__name__


def test_real_sun_tjt_and_makespan_mean_the_same_in_design_and_simulate(drones, cells):
    """Under a clear sky ``tjt_h`` is the lead's schedule (n flights, n - 1 full recharges) and
    ``makespan_h`` the simulated protocol, in ``design`` and in the simulator alike, for the same chain
    (the design's hops of D / n, i.e. the simulator's slots at D / n)."""
    from optim.design.simulated import rank_simulated
    from optim.model import solar

    site, start = (69.65, 18.96, 0.0), "2025-03-15T05:09:00+00:00"
    sc = search.Scenario(objective="tjt", sun="clear-sky", site=site, start=start, panel_model="paper")
    c = cells[cells["cell_id"] == CELL]
    res = search.evaluate(drones, c, sc)
    top, _ = rank_simulated(res.best, drones, c, sc, airborne=1, top=1)
    best = res.best.iloc[0]
    d = drones.set_index("model").loc[best["drone"]]
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(*site), start), c.iloc[0]["power_per_area"],
                                 chain.PAPER_PANEL_AREA)
    sim = simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], profile, airborne_limit=1,
                         radio_range=100e3 / best["hops"])
    assert sim.hops == best["hops"] == 3
    assert sim.tjt_h == pytest.approx(best["tjt_h"], rel=1e-12)
    row = top[(top["drone"] == best["drone"]) & (top["hops"] == best["hops"])].iloc[0]
    assert sim.makespan_h == pytest.approx(row["makespan_h"], rel=1e-12)
    assert sim.peak_sun_tjt_h < sim.makespan_h < sim.tjt_h  # the names are three different quantities


# ------------------------------------------------------------------------------------------
# real sun: design and simulate give the same tjt_h for the same chain (hops of D / n)
# ------------------------------------------------------------------------------------------
REAL_SUNS = {
    "clear-sky": dict(sun="clear-sky", site="55.317,-160.517,7", start="2025-09-01T06:00:00+00:00"),
    "weather": dict(sun="weather", weather="sand-point", start="2025-09-01T06:00:00+00:00"),
    "weather-window": dict(sun="weather", weather="sand-point", start_window="2025-09-01:2025-09-02",
                           quantile=0.9),
}
REAL_D_KM = 42.0


def path_design_real(drones, cells, sun):
    """``optim.run_design`` under a real sun: each drone at its smallest hop count, stock battery."""
    import optim

    res = optim.run_design(distance_km=REAL_D_KM, objective="tjt", max_hops=8, top=10**6, drones=drones,
                           cells=cells[cells["cell_id"] == CELL], **REAL_SUNS[sun])
    best = res.feasible.sort_values(["drone_id", "hops"]).drop_duplicates("drone_id")
    cols = [c for c in ("tjt_h", "tjt_p50_h", "tjt_p90_h", "tjt_worst_h") if c in best.columns]
    return best.set_index("drone_id")[["hops"] + cols]


def path_simulate_real(drones, cells, sun, hops):
    """``optim.simulate_chain`` on the design's chain: slots at D / n (``radio_range_km`` = D / n)."""
    import optim

    rows = []
    for drone_id, n in hops.items():
        sim = optim.simulate_chain(drone=int(drone_id), cell=CELL, distance_km=REAL_D_KM, airborne=None,
                                   radio_range_km=REAL_D_KM / n, drones=drones, cells=cells, **REAL_SUNS[sun])
        rows.append({"drone_id": drone_id, **{k: v for k, v in sim.summary.items()
                                              if k == "hops" or k.startswith("tjt_")}})
    return pd.DataFrame(rows).set_index("drone_id")


@pytest.mark.parametrize("sun", list(REAL_SUNS))
def test_real_sun_tjt_agrees_between_design_and_simulate(drones, cells, sun):
    design = path_design_real(drones, cells, sun).head(6)
    assert len(design) >= 3
    sim = path_simulate_real(drones, cells, sun, design["hops"])
    np.testing.assert_array_equal(sim["hops"], design["hops"])
    if sun == "weather-window":  # design ranks on the P90: the simulator's summary over the same starts
        for col in ("tjt_p50_h", "tjt_p90_h", "tjt_worst_h"):
            np.testing.assert_allclose(sim[col], design[col], rtol=1e-12)
    else:
        np.testing.assert_allclose(sim["tjt_h"], design["tjt_h"], rtol=1e-12)


# ------------------------------------------------------------------------------------------
# simulated makespan: design --tjt simulated and simulate ask the same question by default
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("distance_km, payload_kg, airborne", [
    (42.0, 0.0, 1), (42.0, 0.15, 1), (100.0, 0.0, 1), (20.0, 0.05, 1000),
    pytest.param(100.0, 0.15, 3, marks=pytest.mark.slow)])
def test_simulated_makespan_agrees_between_design_and_simulate(drones, cells, distance_km, payload_kg, airborne):
    """Every design ``run_design(tjt="simulated")`` ranks is simulated by ``simulate_chain`` with its own
    choices (drone, cell, panel area, payload, the catalog panel, stock battery, K) and the defaults of
    both (slots ``even``, the design's hops of D / n): the same hops and makespan to rounding. Before,
    the simulator put its relays a flight range apart (the Mantis Q at 42 km: 6.89 h, the design 4.18 h)."""
    import optim

    res = optim.run_design(distance_km=distance_km, payload_kg=payload_kg, tjt="simulated", airborne=airborne,
                           per="drone", top=4, drones=drones, cells=cells)
    assert len(res.best) >= 3 and res.meta["slots"] == "even"
    for row in res.best.itertuples():
        sim = optim.simulate_chain(drone=int(row.drone_id), cell=int(row.cell_id), distance_km=distance_km,
                                   payload_kg=payload_kg, panel_area_cm2=row.panel_area_cm2, panel_model="catalog",
                                   airborne=airborne, drones=drones, cells=cells)
        assert sim.summary["hops"] == row.hops and sim.summary["slots"] == "even"
        assert sim.summary["slot_spacing_km"] == pytest.approx(row.hop_length_km, rel=1e-12)
        assert sim.summary["makespan_h"] == pytest.approx(row.makespan_h, rel=1e-12), row.drone
        assert sim.summary["tjt_h"] == pytest.approx(row.tjt_h, rel=1e-12)
