"""The panel as a decision of the design search: its mass and cost, the lift rule, the exact area.

The exact joint optimum of (panel area, battery mass) of :mod:`optim.design.search_panel` is
checked against an independent re-derivation of the node model (written here from the model
contract, not from optim.model.node) on a fine brute-force grid over (area, battery mass), and
against IPOPT over the continuous pair for each discrete choice (drone, cell, n).
"""

import numpy as np
import pytest

from optim.design import search
from optim.errors import InputError
from optim.model import feasibility, panel

GRID = 301  # grid points per axis of the brute force


def _stock(d, sc):
    return d["battery_mass"] if np.isfinite(d["battery_mass"]) else d["battery_energy"] / sc.energy_density


def _fixed_cost(cells, sc):
    """Charging system less the cells: [1]'s 100 USD for 100 cm2 of cell 25 (Section 4), cell 25 at
    4 USD per rated W (0.25 W on 39 x 39 mm)."""
    return sc.charging_system_cost - 4.0 * 0.25 / 0.039**2 * 0.01


def _values(d, cell, sc, n, area, mb, fixed):
    """E_A2G, TJT, cost, load and take-off mass of (area, battery) from the model contract (numpy or CasADi)."""
    stock = _stock(d, sc)
    e = d["battery_energy"] / stock  # J per kg of battery
    rho, price_area = cell["panel_areal_density"], cell["panel_price_per_area"]
    load = sc.payload + rho * area
    mass = d["mass"] + load + (mb - stock)
    power = d["battery_energy"] / d["flight_time"] * mass / d["mass"]  # alpha = 1, Eq. 8 of [1]
    e_a2g = e * mb - power * (sc.distance / n) / d["speed"]
    v = d["speed"] * d["mass"] / (d["mass"] + sc.payload) if sc.payload_model == "speed" else d["speed"]
    tjt = sc.distance / v + (n - 1) * e * mb / (cell["power_per_area"] * area)
    cost = n * (d["price_usd"] + fixed + price_area * area + sc.battery_cost_per_Wh * e * mb / 3600.0)
    return {"energy": e_a2g, "tjt": tjt, "cost": cost, "load": load, "mass": mass}


def _independent(d, cell, sc, n, area, mb, fixed):
    """The values of :func:`_values` and the feasibility of (area, battery), re-derived."""
    v = _values(d, cell, sc, n, area, mb, fixed)
    e_a2g, tjt, cost, load, mass = (v[k] for k in ("energy", "tjt", "cost", "load", "mass"))
    stock = _stock(d, sc)
    lo, hi = (sc.resize if sc.resize is not None else (1.0, 1.0))
    ok = (e_a2g >= sc.min_e_a2g - 1e-6) & (mb >= lo * stock * (1 - 1e-12)) & (mb <= hi * stock * (1 + 1e-12))
    ok &= (area >= sc.panel_area_range[0] * (1 - 1e-12)) & (area <= sc.panel_area_range[1] * (1 + 1e-12))
    ok &= n <= (sc.max_hops or np.inf)
    if sc.max_tjt is not None:
        ok &= tjt <= sc.max_tjt * (1 + 1e-9)
    if sc.budget is not None:
        ok &= cost <= sc.budget * (1 + 1e-9)
    if np.isfinite(d["max_payload"]):
        ok &= load <= d["max_payload"] * (1 + 1e-9)
    elif not np.isfinite(d["max_takeoff_mass"]):
        ok &= load <= 0.2 * (1 + 1e-9)  # the lift rule: 0.2 kg where no limit is known
    if np.isfinite(d["max_takeoff_mass"]):
        ok &= mass <= d["max_takeoff_mass"] * (1 + 1e-9)
    return {"energy": e_a2g, "tjt": tjt, "cost": cost}, ok


def _random_instances(drones, cells, count, seed):
    rng = np.random.default_rng(seed)
    usable = drones[drones["mass"].notna() & drones["price_usd"].notna() & drones["speed"].notna()]
    for _ in range(count):
        d = usable.iloc[rng.choice(len(usable), size=2, replace=False)]
        c = cells.iloc[rng.choice(len(cells), size=1)]
        objective = str(rng.choice(["tjt", "cost", "energy"]))
        resize = None
        if rng.uniform() < 0.6:
            lo = rng.uniform(0.3, 1.0)
            resize = (lo, lo + rng.uniform(0.1, 1.5))
        sc = search.Scenario(
            distance=rng.uniform(5e3, 60e3), payload=float(rng.choice([0.0, 0.05, 0.1])),
            max_tjt=rng.uniform(3, 150) * 3600.0 if objective != "tjt" or rng.uniform() < 0.5 else None,
            budget=float(rng.uniform(1500, 12000)) if rng.uniform() < 0.4 else None,
            objective=objective, resize=resize, max_hops=6, min_e_a2g=float(rng.choice([0.0, 200.0])),
            battery_cost_per_Wh=float(rng.choice([0.0, 0.5])), payload_model=str(rng.choice(["speed", "time"])),
            panel_area_range=(rng.uniform(5, 50) * 1e-4, rng.uniform(100, 1500) * 1e-4),
        )
        if sc.objective == "energy" and sc.max_tjt is None and sc.budget is None:
            continue
        yield d, c, sc


def _grid(d, cell, sc, n, fixed):
    stock = _stock(d, sc)
    lo, hi = sc.resize if sc.resize is not None else (1.0, 1.0)
    mb = np.linspace(lo * stock, hi * stock, GRID if hi > lo else 1)
    area = np.linspace(*sc.panel_area_range, GRID)
    A, M = np.meshgrid(area, mb, indexing="ij")
    values, ok = _independent(d, cell, sc, n, A, M, fixed)
    return values, ok, (area[1] - area[0], mb[1] - mb[0] if len(mb) > 1 else 0.0)


def _sign(objective):
    return -1.0 if objective == "energy" else 1.0  # minimise sign x value


def test_exact_panel_equals_brute_force_grid_on_random_instances(drones, cells):
    """Per (drone, cell, n): the exact design is feasible by the re-derivation, never beaten by any
    feasible grid point, and within the grid's resolution of the grid's best (the objective's change
    over one grid step around the exact optimum, x3 for the polygon's corners)."""
    checked = compared = 0
    for d_rows, c_rows, sc in _random_instances(drones, cells, 120, seed=11):
        res = search.evaluate(d_rows, c_rows, sc)
        cell = c_rows.iloc[0]
        fixed = _fixed_cost(cells, sc)
        sign = _sign(sc.objective)
        for _, d in d_rows.iterrows():
            rows = res.designs[res.designs["drone_id"] == d["drone_id"]]
            for _, row in rows.iterrows():
                n = int(row["hops"])
                values, ok, (dA, dm) = _grid(d, cell, sc, n, fixed)
                if not ok.any():
                    continue  # no feasible grid point: nothing to compare (a thin polygon may escape the grid)
                assert row["feasible"], (sc, d["model"], n)
                A, m = row["panel_area_cm2"] * 1e-4, row["battery_mass_kg"]
                mine, mine_ok = _independent(d, cell, sc, n, A, m, fixed)
                assert mine_ok
                exact = sign * mine[sc.objective]
                assert mine["tjt"] == pytest.approx(row["tjt_h"] * 3600.0, rel=1e-9)
                assert mine["cost"] == pytest.approx(row["cost_usd"], rel=1e-9)
                assert mine["energy"] == pytest.approx(row["e_a2g_J"], rel=1e-9, abs=1e-6)
                best_grid = (sign * values[sc.objective])[ok].min()
                assert exact <= best_grid + 1e-9 * abs(best_grid) + 1e-9  # never beaten by the grid
                step = max(abs(sign * _independent(d, cell, sc, n, A + sa * dA, m + sm * dm, fixed)[0][sc.objective]
                               - exact) for sa in (-1, 1) for sm in (-1, 1))
                assert best_grid - exact <= 3 * step + 1e-9 * abs(exact), (sc, d["model"], n)
                compared += 1
        checked += 1
    assert checked >= 100 and compared >= 300


def test_exact_panel_equals_ipopt_over_the_continuous_pair(drones, cells):
    """IPOPT over (area, battery) for each discrete choice finds the search's optimum (1e-6 relative)."""
    import casadi

    from optim.design.solvers import ipopt_solver, solve_nlp

    x = casadi.SX.sym("x", 2)  # area [dm2], battery [kg]
    compared = 0
    for d_rows, c_rows, sc in _random_instances(drones, cells, 25, seed=5):
        res = search.evaluate(d_rows, c_rows, sc)
        cell = c_rows.iloc[0]
        fixed = _fixed_cost(cells, sc)
        for _, d in d_rows.iterrows():
            rows = res.designs[res.designs["drone_id"] == d["drone_id"]]
            for _, row in rows.iterrows():
                n = int(row["hops"])
                if n > sc.max_hops:  # listed with its reason, not a choice to optimise
                    assert not row["feasible"]
                    continue
                values = _values(d, cell, sc, n, x[0] * 1e-2, x[1], fixed)
                stock = _stock(d, sc)
                lo, hi = sc.resize if sc.resize is not None else (1.0, 1.0)
                scale = {"tjt": 3600.0, "cost": 1000.0, "energy": -1000.0}[sc.objective]
                g = [values["energy"] / 1000.0, values["tjt"] / 3600.0, values["cost"] / 1000.0, values["load"],
                     values["mass"]]
                lift = (d["max_payload"] if np.isfinite(d["max_payload"]) else
                        np.inf if np.isfinite(d["max_takeoff_mass"]) else 0.2)
                mtow = d["max_takeoff_mass"] if np.isfinite(d["max_takeoff_mass"]) else np.inf
                ubg = [np.inf, (sc.max_tjt or np.inf) / 3600.0, (sc.budget or np.inf) / 1000.0, lift, mtow]
                solver = ipopt_solver(x, values[sc.objective] / scale, constraints=casadi.vertcat(*g),
                                      options={"ipopt.tol": 1e-12, "ipopt.constr_viol_tol": 1e-12, "ipopt.bound_relax_factor": 0.0,
                                               "ipopt.max_iter": 3000})
                a_lo, a_hi = sc.panel_area_range
                best = None
                for start in (0.1, 0.5, 0.9):  # a few starts: IPOPT is local, the problem is not convex for tjt
                    out = solve_nlp(solver, x0=[(a_lo + start * (a_hi - a_lo)) * 100, stock * (lo + start * (hi - lo))],
                                    lbx=[a_lo * 100, lo * stock], ubx=[a_hi * 100, hi * stock],
                                    lbg=[sc.min_e_a2g / 1000.0, -np.inf, -np.inf, -np.inf, -np.inf], ubg=ubg)
                    if out.success and (best is None or out.objective < best):
                        best = out.objective
                if best is None:
                    continue  # IPOPT reports the choice infeasible (or fails): nothing to compare
                assert row["feasible"], (sc, d["model"], n)
                got = {"tjt": row["tjt_h"] * 3600.0, "cost": row["cost_usd"], "energy": row["e_a2g_J"]}[sc.objective]
                assert got / scale <= best + 1e-6 * max(1.0, abs(best)), (sc, d["model"], n)
                assert got / scale == pytest.approx(best, rel=1e-6, abs=1e-6), (sc, d["model"], n)
                compared += 1
    assert compared >= 40


def test_panel_mass_and_cost_follow_the_catalog(drones, cells):
    """Default search: mass rho_A A and cost c_fixed + p_A A from the catalog, 100 USD kept for cell 25."""
    sc = search.Scenario(objective="tjt", panel_areas=(0.01, 0.05))
    res = search.evaluate(drones[drones["model"] == "Yuneec Mantis Q"], cells[cells["cell_id"] == 25], sc).designs
    small = res[res["panel_area_cm2"].round(6) == 100].iloc[0]
    big = res[res["panel_area_cm2"].round(6) == 500].iloc[0]
    cell25 = cells[cells["cell_id"] == 25].iloc[0]
    assert small["panel_mass_kg"] == pytest.approx(cell25["panel_areal_density"] * 0.01, rel=1e-12)  # 3.6 kg/m2
    drone_price = float(drones.loc[drones["model"] == "Yuneec Mantis Q", "price_usd"].iloc[0])
    # the paper's 100 USD charging system for 100 cm2 of cell 25 ([1] Section 4), per drone
    assert small["cost_usd"] == pytest.approx(small["hops"] * (drone_price + 100.0), rel=1e-12)
    extra = cell25["panel_price_per_area"] * 0.04
    assert big["cost_usd"] == pytest.approx(big["hops"] * (drone_price + 100.0 + extra), rel=1e-12)


def test_paper_panel_model_keeps_the_table_3_tjt(drones, cells):
    """The paper's model (no panel mass) still gives Table 3's winner; the catalog model is slower to cover
    the same 100 km with the same panel because the panel is payload."""
    one = drones[drones["model"] == "Yuneec Mantis Q"]
    c25 = cells[cells["cell_id"] == 25]
    paper = search.evaluate(one, c25, search.Scenario(objective="tjt", panel_model="paper")).best.iloc[0]
    counted = search.evaluate(one, c25, search.Scenario(objective="tjt")).best.iloc[0]
    assert paper["panel_mass_kg"] == 0.0 and counted["panel_mass_kg"] > 0
    assert counted["hop_length_km"] <= paper["hop_length_km"]


def test_lift_rule_marks_absurd_loads(drones, cells):
    """150 kg on drones without a lift limit: every one lift unverified (never feasible)."""
    sc = search.Scenario(objective="tjt", payload=150.0, max_hops=2000, distance=42e3, panel_model="paper")
    res = search.evaluate(drones, cells[cells["cell_id"] == 25], sc)
    no_limit = ~np.isfinite(drones["max_payload"]) & ~np.isfinite(drones["max_takeoff_mass"])
    ids = set(drones.loc[no_limit, "drone_id"])
    rows = res.designs[res.designs["drone_id"].isin(ids)]
    assert len(rows) and (rows["status"] != "ok").all()
    assert (rows["status"] == "lift unverified").any()
    assert not res.best["drone_id"].isin(ids).any()


def test_huge_panel_is_not_feasible(drones, cells):
    """10 m2 of panel on a small drone weighs 36 kg: over its lift, never feasible."""
    sc = search.Scenario(objective="tjt", panel_areas=(10.0,))
    res = search.evaluate(drones, cells[cells["cell_id"] == 25], sc)
    assert len(res.best) == 0
    assert np.allclose(res.designs["panel_mass_kg"], 36.0, rtol=1e-12)  # 3.6 kg/m2 x 10 m2


def test_panel_optimum_below_the_upper_bound_at_100_km(drones, cells):
    """Acceptance: at D = 100 km some optima sit below the area bound, fixed by a named limit."""
    sc = search.Scenario(objective="cost", max_tjt=100 * 3600.0, panel_area_range=(1e-4, 0.25))
    best = search.evaluate(drones, cells[cells["cell_id"].isin([1, 17, 21, 25])], sc).best
    below = best[best["panel_area_cm2"] < 2500 * (1 - 1e-9)]
    assert len(below) > 0
    assert set(below["panel_binding"]) <= {"max-tjt", "lift", "hop", "budget", "mtow", "area-min"} | {
        f"{a}+{b}" for a in ("hop", "max-tjt", "budget", "mtow") for b in ("hop", "max-tjt", "budget", "mtow")}
    top = best.iloc[0]
    assert top["panel_binding"] == "max-tjt" and top["tjt_h"] == pytest.approx(100.0, rel=1e-9)


@pytest.mark.parametrize("kw, name", [({"panel_areal_density": -1.0}, "panel_areal_density"),
                                      ({"panel_price_per_area": -5.0}, "panel_price_per_area"),
                                      ({"max_panel_area": 0.0}, "max_panel_area"),
                                      ({"panel_area_range": (0.02, 0.01)}, "panel_area_range"),
                                      ({"panel_model": "free"}, "panel_model")])
def test_bad_panel_input_names_the_parameter(kw, name):
    with pytest.raises(InputError) as err:
        search.Scenario(**kw).check()
    assert str(err.value).startswith(name) and "\n" not in str(err.value)


def test_continuous_area_refuses_models_that_are_not_affine(drones, cells):
    with pytest.raises(InputError, match="^panel_area_range: the exact panel solve needs exponent 1"):
        search.evaluate(drones, cells, search.Scenario(objective="tjt", exponent=1.5, panel_area_range=(0.001, 0.1)))


def test_lift_rule_threshold_is_the_papers_0_2_kg():
    """0.2 kg (the paper's own payload) stays verified; above it, unverified; a known limit decides otherwise."""
    got = feasibility.lift_unverified([0.2, 0.2001, 0.5, 0.5], [np.nan, np.nan, 1.0, np.nan], [np.nan, np.nan, np.nan, 3.0])
    assert got.tolist() == [False, True, False, False]
    assert panel.paper_cell_price_per_area() * 0.01 == pytest.approx(4.0 * 0.25 / 0.039**2 * 0.01)


def test_infeasible_huge_panel_is_explained_by_its_rule(drones, cells):
    sc = search.Scenario(objective="tjt", panel_areas=(10.0,), payload=0.0)
    lines = search.explain_infeasible(drones[drones["max_payload"].isna() & drones["max_takeoff_mass"].isna()],
                                      cells[cells["cell_id"] == 25], sc)
    assert lines[0] == f"every design fails the same rule: {feasibility.REASONS['lift_unverified']}"
    assert lines[1:] == ["the panel's own mass counts here (panel_model catalog); panel_model paper leaves it out, "
                         "as [1] does, and a drone catalog with max_payload_kg or max_takeoff_mass_kg sets the real "
                         "lift limit"]


def test_simulator_refuses_an_unverified_lift_and_bounds_its_chain(cli):
    """The issue's endless run: 50 kg on drone 3 (no lift limit) is refused in one line, exit 2."""
    status, out, err = cli("simulate", "--drone", "3", "--cell", "25", "--distance", "10", "--payload", "50")
    assert status == 2 and out == "" and err.count("\n") <= 1 and "lift unverified" in err
    from optim.model import schedule

    with pytest.raises(InputError, match="the simulator builds at most 1000"):
        schedule.simulate_chain(1e6, 1.0, 100.0, 1000.0, 1.0)  # 100 m hops over 1000 km: 10000 drones


def test_catalog_max_panel_area_caps_the_panel(drones, cells):
    """A drone row's max_panel_area_cm2 caps the continuous area (binding area-max) and fails a larger fixed one."""
    one = drones[drones["model"] == "Yuneec Mantis Q"].copy()
    one["max_panel_area"] = 50e-4
    c25 = cells[cells["cell_id"] == 25]
    best = search.evaluate(one, c25, search.Scenario(objective="tjt", panel_area_range=(5e-4, 0.25))).best.iloc[0]
    assert best["panel_area_cm2"] == pytest.approx(50.0, rel=1e-12) and best["panel_binding"] == "area-max"
    fixed = search.evaluate(one, c25, search.Scenario(objective="tjt", panel_areas=(0.01,))).designs
    assert (fixed["reason"] == feasibility.REASONS["over_panel_area"]).all()


def test_sweep_spec_panel_keys(tmp_path):
    from optim import sweep

    base = '[grid]\ndistance_km = [50]\n[model]\nobjective = "cost"\nmax_hops = 10\n'
    good = tmp_path / "good.toml"
    good.write_text(base + 'panel_area_range_cm2 = [5, 500]\nareal_density_kg_m2 = 2.0\npanel_model = "catalog"\n')
    spec = sweep.load_spec(good)
    assert spec.model["panel_area_range"] == pytest.approx((5e-4, 5e-2)) and spec.model["panel_areal_density"] == 2.0
    for extra, key in (("areal_density_kg_m2 = -1", "areal_density_kg_m2"),
                       ("panel_price_usd_per_m2 = -5", "panel_price_usd_per_m2"),
                       ("panel_area_range_cm2 = [500, 5]", "panel_area_range_cm2")):
        bad = tmp_path / "bad.toml"
        bad.write_text(base + extra + "\n")
        with pytest.raises(InputError) as err:
            sweep.load_spec(bad)
        assert key in str(err.value) and "\n" not in str(err.value)
