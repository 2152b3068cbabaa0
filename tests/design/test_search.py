"""The joint design search: the papers' winners, binding constraints and proofs of optimality.

Every question here uses the paper's panel model (no panel mass, the flat 100 USD charging
system of [1]), the model the papers' tables and these re-derivations assume; the catalog panel
(mass rho_A A, cost fixed + p_A A), the search's default, is proved in tests/test_panel_search.py.
"""

import json

import numpy as np
import pandas as pd
import pytest

from optim.model import chain
from optim.design import search
from optim.design.ranking import best_cell, rank_drones


def paper_scenario(**kw):
    """A search question under the paper's panel model."""
    return search.Scenario(panel_model="paper", **kw)


def test_objective_tjt_gives_table3_winner(drones, cells):
    best = search.evaluate(drones, cells, paper_scenario(objective="tjt")).best.iloc[0]
    assert best["drone"] == "Yuneec Mantis Q" and best["cell_id"] == 25 and best["hops"] == 3
    assert round(best["tjt_h"], 2) == 13.99 and best["binding"] == "stock"


@pytest.mark.parametrize("payload, cost", [(0.0, 1800.0), (0.2, 2400.0)])
def test_objective_cost_consistency_with_table8_and_table9_winners(drones, cells, payload, cost):
    """Consistency check, not evidence: the catalog prices were filled from Tables 8-9 of [1]; what
    this checks is the hop count (3 and 4) and that the search picks the cheapest chain."""
    best = search.evaluate(drones, cells, paper_scenario(objective="cost", payload=payload)).best.iloc[0]
    assert best["drone"] == "Yuneec Mantis Q" and best["cost_usd"] == cost and best["cell_id"] == 25


def test_stock_battery_reproduces_chain_model_for_every_drone(drones, cells):
    """At stock battery, no payload, datasheet speed the node flies exactly the datasheet time:
    the smallest feasible n is Eq. (2) and the TJT is Eq. (3), for all 39 drones."""
    cell = cells[cells["cell_id"] == 25]
    res = search.evaluate(drones, cell, paper_scenario(objective="tjt", max_hops=200))
    per_drone = res.best.sort_values("hops").groupby("drone").first()
    ref = rank_drones(drones, best_cell(cells), 100e3).set_index("drone")
    ref = ref[ref["status"] != "skipped"]
    assert set(per_drone.index) == set(ref.index) and len(ref) == 39
    assert (per_drone.loc[ref.index, "hops"].to_numpy() == ref["hops"].to_numpy()).all()
    assert np.allclose(per_drone.loc[ref.index, "tjt_h"], ref["tjt_h"], rtol=1e-12)


def test_payload_uses_eq8_hops(drones, cells):
    res = search.evaluate(drones, cells[cells["cell_id"] == 25], paper_scenario(objective="tjt", payload=0.2,
                                                                                  max_hops=400))
    first = res.best.sort_values("hops").groupby("drone").first()
    ref = rank_drones(drones, best_cell(cells), 100e3, 0.2).set_index("drone")
    ref = ref[ref["status"] != "skipped"]
    assert (first.loc[ref.index, "hops"].to_numpy() == ref["hops"].to_numpy()).all()
    # the default payload reading is rank's (speed): the Mantis Q takes 20.88 h as in Table 6 of [1]
    assert round(first.loc["Yuneec Mantis Q", "tjt_h"], 2) == 20.88
    assert np.allclose(first.loc[ref.index, "tjt_h"], ref["tjt_h"], rtol=1e-12)


def test_resize_with_tjt_limit_sits_on_the_limit(drones, cells):
    sc = paper_scenario(objective="energy", max_tjt=20 * 3600.0, resize=(0.5, 2.0))
    best = search.evaluate(drones, cells, sc).best.iloc[0]
    assert best["binding"] == "max-tjt"
    assert best["tjt_h"] == pytest.approx(20.0, rel=1e-9)
    assert 0.5 < best["battery_ratio"] < 2.0


def test_interior_optimum_of_the_reference_uav_has_zero_derivative(drones, cells):
    """Zeng's rotor entry: the one-way E_A2G is strictly concave, its optimum is interior."""
    from optim.model import energy
    from optim.rotorcraft_catalog import reference_uav

    uav = reference_uav()
    sc = paper_scenario(distance=80e3, objective="energy", max_tjt=5000 * 3600.0, max_hops=1, height=100.0)
    res = search.evaluate(drones.iloc[:0], cells[cells["cell_id"] == 25], sc, {"reference-uav": uav})
    row = res.best.iloc[0]
    assert row["model_kind"] == "rotor" and row["binding"] == "interior"
    de = energy.available_energy_derivative(row["battery_mass_kg"], 100.0, uav.airframe_mass, 80e3 / row["hops"],
                                            25.0, rotor=uav.rotor, profile="one-way")
    assert abs(de) < 1e-3  # J/kg, against a slope scale of rho_e eta = 486 kJ/kg
    e = energy.available_energy(row["battery_mass_kg"], 100.0, uav.airframe_mass, 80e3 / row["hops"], 25.0,
                                rotor=uav.rotor, profile="one-way")
    assert row["e_a2g_J"] == pytest.approx(float(e), rel=1e-12)


def test_unbounded_energy_question_is_refused(drones, cells):
    from optim.errors import InputError

    with pytest.raises(InputError, match="unbounded in the number of drones"):
        search.evaluate(drones, cells, paper_scenario(objective="energy"))


def test_infeasible_explained(drones, cells):
    lines = search.explain_infeasible(drones, cells, paper_scenario(objective="tjt", max_tjt=5 * 3600.0))
    assert lines == ["max_tjt excludes everything: it would have to be at least 13.99 h (Yuneec Mantis Q, 3 drones)"]


def test_unreachable_energy_explained_without_a_bound_on_the_drones(drones, cells):
    """min_e_a2g alone (no max_tjt, budget, max_hops): the energy objective is unbounded, so the line
    quotes the most any design leaves at its fewest drones, and more drones (max_hops) leave more."""
    import re

    sc = paper_scenario(objective="tjt", min_e_a2g=1e9)
    [line] = search.explain_infeasible(drones, cells, sc)
    assert line.startswith("min_e_a2g excludes everything at the fewest drones each design needs")
    fewest = search.evaluate(drones, cells, paper_scenario(objective="tjt")).designs
    most = fewest.loc[fewest["feasible"], "e_a2g_J"].max()
    assert f"the most any leaves is {most / 1e3:.3f} kJ" in line
    [bounded] = search.explain_infeasible(drones, cells, paper_scenario(objective="tjt", min_e_a2g=1e9, max_hops=30))
    more = float(re.search(r"leaves is ([0-9.]+) kJ", bounded).group(1))
    assert bounded.startswith("min_e_a2g excludes everything: ") and more > most / 1e3


def test_row_order_does_not_change_the_answer(drones, cells):
    sc = paper_scenario(objective="energy", max_tjt=60 * 3600.0, resize=(0.5, 1.5), payload=0.1, exponent=1.5)
    a = search.evaluate(drones, cells, sc).best.iloc[:5]
    b = search.evaluate(drones.iloc[::-1], cells.iloc[::-1], sc).best.iloc[:5]
    cols = ["drone", "cell_id", "hops", "battery_mass_kg", "e_a2g_J"]
    pd.testing.assert_frame_equal(a[cols].reset_index(drop=True), b[cols].reset_index(drop=True))


# ------------------------------------------------------------------------------------------
# proofs of optimality on random small instances
# ------------------------------------------------------------------------------------------
def _random_instances(drones, cells, count, seed, objective=None):
    rng = np.random.default_rng(seed)
    with_mass = drones[drones["mass"].notna()]
    for _ in range(count):
        d = with_mass.iloc[rng.choice(len(with_mass), size=2, replace=False)]
        c = cells.iloc[rng.choice(len(cells), size=1)]
        lo = rng.uniform(0.2, 1.0)
        sc = paper_scenario(
            distance=rng.uniform(5e3, 60e3), payload=float(rng.choice([0.0, 0.05, 0.1, 0.2])),
            max_tjt=rng.uniform(5, 200) * 3600.0, budget=None,
            objective=objective or str(rng.choice(["energy", "tjt"])),
            resize=(lo, lo + rng.uniform(0.1, 2.5)), exponent=float(rng.choice([1.0, 1.5])), max_hops=8,
            min_e_a2g=float(rng.choice([0.0, 200.0])), battery_cost_per_Wh=0.0,
            payload_model=str(rng.choice(["speed", "time"])),
        )
        yield d, c, sc


def _independent_energy(mb, d, sc, n):
    """E_A2G re-derived from the model contract, not from optim.model.node."""
    stock = d["battery_energy"] / sc.energy_density
    mass = d["mass"] + sc.payload + (mb - stock)
    power = d["battery_energy"] / d["flight_time"] * (mass / d["mass"]) ** sc.exponent
    return d["battery_energy"] * mb / stock - power * (sc.distance / n) / d["speed"]


def _travel_speed(d, sc):
    """Speed of the D / v term: reduced by m_d / (m_d + m_p) under the speed reading (Table 6 of [1])."""
    if sc.payload_model == "speed":
        return d["speed"] * d["mass"] / (d["mass"] + sc.payload)
    return d["speed"]


def _grid_best(d, cell, sc, n, points=4001):
    stock = d["battery_energy"] / sc.energy_density
    mb = np.linspace(sc.resize[0] * stock, sc.resize[1] * stock, points)
    e = _independent_energy(mb, d, sc, n)
    tc = d["battery_energy"] * mb / stock / (cell["power_per_area"] * 0.01)
    tjt = sc.distance / _travel_speed(d, sc) + (n - 1) * tc
    ok = (e >= sc.min_e_a2g) & (tjt <= sc.max_tjt)
    if not ok.any():
        return None
    if sc.objective == "energy":
        return e[ok].max(), mb[ok][np.argmax(e[ok])], (mb[1] - mb[0])
    # TJT grows by (n - 1) E_0 / (m_b0 P_c) per kg of battery: one grid step costs at most this much
    slope = (n - 1) * d["battery_energy"] / stock / (cell["power_per_area"] * 0.01)
    return tjt[ok].min(), mb[ok][np.argmin(tjt[ok])], slope * (mb[1] - mb[0])


def test_search_equals_brute_force_grid_on_200_instances(drones, cells):
    checked = 0
    for d_rows, c_rows, sc in _random_instances(drones, cells, 200, seed=7):
        res = search.evaluate(d_rows, c_rows, sc)
        cell = c_rows.iloc[0]
        grid_best, steps = None, []
        for _, d in d_rows.iterrows():
            for n in range(1, sc.max_hops + 1):
                g = _grid_best(d, cell, sc, n)
                if g is None:
                    continue
                steps.append(g[2])
                better = grid_best is None or (g[0] > grid_best[0] if sc.objective == "energy" else g[0] < grid_best[0])
                if better:
                    grid_best = g
        if grid_best is None:
            assert len(res.best) == 0
            continue
        assert len(res.best) > 0
        top = res.best.iloc[0]
        if sc.objective == "energy":
            value, step = top["e_a2g_J"], grid_best[2]
            assert value >= grid_best[0] - 1e-6 * abs(grid_best[0])  # never beaten by the grid
            # and the grid comes within its resolution (slope x step) of the exact optimum
            assert value - grid_best[0] <= 2 * step * d_rows["battery_energy"].max() / (d_rows["battery_energy"].min() / sc.energy_density) + 1e-6
        else:
            exact = top["tjt_h"] * 3600.0
            assert exact <= grid_best[0] * (1 + 1e-9)  # never beaten by the grid
            # and not reported too low: the grid's best lies within one grid step of the exact optimum
            # (the grid's best n may differ from the search's, so the largest slope of any n bounds it)
            assert grid_best[0] - exact <= max(steps) * (1 + 1e-9) + 1e-6
        checked += 1
    assert checked >= 150


def test_inner_battery_solve_equals_ipopt(drones, cells):
    """The inner 1-D solve equals CasADi/IPOPT on the same problem to 1e-6 kg."""
    import casadi

    from optim.design.solvers import ipopt_solver, solve_nlp

    x = casadi.SX.sym("mb")
    par = casadi.SX.sym("p", 9)
    e0, stock, mref, pref, extra, hop, speed, alpha, ppanel = [par[i] for i in range(9)]
    mass = mref + extra + x - stock
    e_a2g = e0 * x / stock - pref * (mass / mref) ** alpha * hop / speed
    tjt_term = e0 * x / stock / ppanel  # charge time
    solver = ipopt_solver(x, -e_a2g / e0, parameters=par, constraints=casadi.vertcat(e_a2g / e0, tjt_term),
                          options={"ipopt.tol": 1e-12, "ipopt.bound_relax_factor": 0.0, "ipopt.max_iter": 500})
    compared = 0
    worst = 0.0
    for d_rows, c_rows, sc in _random_instances(drones, cells, 120, seed=11):
        if sc.objective != "energy":
            continue
        res = search.evaluate(d_rows, c_rows, sc)
        for _, row in res.designs[res.designs["feasible"]].iterrows():
            d = d_rows.set_index("model").loc[row["drone"]]
            st = d["battery_energy"] / sc.energy_density
            n = row["hops"]
            ppanel = c_rows.iloc[0]["power_per_area"] * 0.01
            p = [d["battery_energy"], st, d["mass"], d["battery_energy"] / d["flight_time"], sc.payload,
                 sc.distance / n, d["speed"], sc.exponent, ppanel]
            tc_max = (sc.max_tjt - sc.distance / _travel_speed(d, sc)) / (n - 1) if n > 1 else 1e30
            out = solve_nlp(solver, x0=[st * sum(sc.resize) / 2], lbx=[sc.resize[0] * st], ubx=[sc.resize[1] * st],
                            p=p, lbg=[sc.min_e_a2g / d["battery_energy"], -1e30], ubg=[1e30, tc_max])
            assert out.success, out.status
            worst = max(worst, abs(out.x[0] - row["battery_mass_kg"]))
            compared += 1
    assert compared >= 200
    assert worst <= 1e-6, worst


def test_clear_sky_tjt_never_below_constant_sun_and_limit_binds(drones, cells):
    base = dict(objective="energy", max_tjt=200 * 3600.0, resize=(0.5, 2.0))
    sun = dict(sun="clear-sky", site=(69.65, 18.96, 0.0), start="2025-03-15T05:09:00+00:00")
    const = search.evaluate(drones, cells, paper_scenario(**base)).best.iloc[0]
    real = search.evaluate(drones, cells, paper_scenario(**base, **sun)).best.iloc[0]
    assert real["drone"] == "Yuneec Mantis Q" and real["binding"] == "max-tjt"
    assert real["tjt_h"] == pytest.approx(200.0, rel=1e-6)
    # less sun: the battery that fits the same limit is smaller, so less energy is left
    assert real["battery_mass_kg"] < const["battery_mass_kg"] and real["e_a2g_J"] < const["e_a2g_J"]
    stock = search.evaluate(drones, cells, paper_scenario(objective="tjt", **sun)).best
    stock_const = search.evaluate(drones, cells, paper_scenario(objective="tjt")).best
    merged = stock.merge(stock_const, on=["drone", "cell_id", "hops"], suffixes=("_real", "_const"))
    assert len(merged) > 0 and (merged["tjt_h_real"] >= merged["tjt_h_const"] - 1e-9).all()


def test_clear_sky_needs_site_and_start():
    from optim.errors import InputError

    with pytest.raises(InputError) as err:
        paper_scenario(sun="clear-sky").check()
    assert str(err.value) == ("sun clear-sky: needs site (latitude, longitude[, altitude]) and start (ISO 8601) "
                              "or start_window")


def test_radio_range_bounds_the_hop_count(drones, cells):
    res = search.evaluate(drones, cells[cells["cell_id"] == 25], paper_scenario(objective="tjt", radio_range=5e3,
                                                                                  max_hops=400))
    first = res.best.sort_values("hops").groupby("drone").first()
    mantis = first.loc["Yuneec Mantis Q"]
    assert mantis["hops"] == 20 and mantis["hop_limit"] == "radio"
    # Eq. 3 of [1] from Table 1's datasheet (2800 mAh x 3.70 V, 72 km/h) and cell 25's 0.25 W on
    # 39 x 39 mm (seed note 1): the same arithmetic in another order, so rounding only
    t_c = 2.8 * 3.7 * 3600.0 / (0.25 * 100.0 / 15.21)
    assert mantis["tjt_h"] * 3600.0 == pytest.approx(100e3 / 20.0 + 19 * t_c, rel=1e-12)
    hubsan = first.loc["Hubsan X4 H107D"]  # 5.25 km range: 20 hops either way
    assert hubsan["hops"] == 20 and hubsan["hop_limit"] == "flight"
    assert (first["hops"] >= 20).all()


def test_discrete_optimum_equals_exhaustive_ipopt(drones, cells):
    """Exhaustive IPOPT over every discrete choice (drone x cell x n) finds the search's optimum."""
    import casadi

    from optim.design.solvers import ipopt_solver, solve_nlp

    x = casadi.SX.sym("mb")
    par = casadi.SX.sym("p", 9)
    e0, stock, mref, pref, extra, hop, speed, alpha, ppanel = [par[i] for i in range(9)]
    e_a2g = e0 * x / stock - pref * ((mref + extra + x - stock) / mref) ** alpha * hop / speed
    solver = ipopt_solver(x, -e_a2g / e0, parameters=par, constraints=casadi.vertcat(e_a2g / e0, e0 * x / stock / ppanel),
                          options={"ipopt.tol": 1e-12, "ipopt.bound_relax_factor": 0.0, "ipopt.max_iter": 500})
    instances = 0
    for d_rows, c_rows, sc in _random_instances(drones, cells, 300, seed=23, objective="energy"):
        if sc.objective != "energy":
            continue
        res = search.evaluate(d_rows, c_rows, sc)
        best_ipopt = -np.inf
        cell = c_rows.iloc[0]
        for _, d in d_rows.iterrows():
            st = d["battery_energy"] / sc.energy_density
            for n in range(1, sc.max_hops + 1):
                tc_max = (sc.max_tjt - sc.distance / _travel_speed(d, sc)) / (n - 1) if n > 1 else 1e30
                if tc_max < 0:
                    continue
                p = [d["battery_energy"], st, d["mass"], d["battery_energy"] / d["flight_time"], sc.payload,
                     sc.distance / n, d["speed"], sc.exponent, cell["power_per_area"] * 0.01]
                out = solve_nlp(solver, x0=[st * sum(sc.resize) / 2], lbx=[sc.resize[0] * st],
                                ubx=[sc.resize[1] * st], p=p, lbg=[sc.min_e_a2g / d["battery_energy"], -1e30],
                                ubg=[1e30, tc_max])
                if out.success:  # infeasible choices: IPOPT reports Infeasible_Problem_Detected
                    best_ipopt = max(best_ipopt, -out.objective * d["battery_energy"])
        if not np.isfinite(best_ipopt):
            assert len(res.best) == 0
            continue
        assert len(res.best) > 0
        assert res.best.iloc[0]["e_a2g_J"] == pytest.approx(best_ipopt, rel=1e-7, abs=1e-6)
        instances += 1
    assert instances >= 200


def test_simulated_ranking_branch_and_bound_equals_simulating_everything(drones, cells):
    subset = drones[drones["drone_id"].isin([3, 13, 24, 28, 35])]
    c = cells[cells["cell_id"].isin([20, 25])]
    sc = paper_scenario(objective="tjt", max_hops=14, distance=40e3)
    res = search.evaluate(subset, c, sc)
    top, examined = search.rank_simulated(res.best, subset, c, sc, airborne=1, top=4)
    rows = res.best.copy()
    rows["_speed"] = subset.set_index("model").loc[rows["drone"], "speed"].to_numpy(float)
    every = [search.simulated_makespan(r, subset, c, sc, 1) for r in rows.itertuples(index=False)]
    bound = search.simulated_lower_bound(rows, c, sc)
    assert (np.asarray(every) >= bound - 1e-6).all()  # the bound holds for every design
    order = np.lexsort((np.arange(len(every)), every))[:4]
    assert np.allclose(top["makespan_h"], np.asarray(every)[order] / 3600.0, rtol=1e-12)
    assert examined < len(rows)  # the bound pruned
    assert (top["makespan_h"].diff().dropna() >= 0).all()


def test_a_journey_past_the_horizon_is_infeasible_not_an_infinite_ok(drones, cells, monkeypatch):
    """Under a real sun and no max_tjt, a lead whose recharges would not end within the 400 days
    searched is marked infeasible with its reason, never listed as feasible with TJT inf; with a
    longer horizon such designs get finite TJTs beyond 400 days, and the others do not move."""
    from optim.model import charging, feasibility, solar

    days = f"{solar.MAX_HORIZON / 86400:.0f} days"
    assert feasibility.REASONS["no_arrival"].startswith(f"the journey does not end within {days}")

    one = (drones[drones["model"] == "Yuneec Mantis Q"], cells[cells["cell_id"] == 25])
    # Tromso from 1 October: the polar night stretches the recharges of the many 2 km hops
    question = paper_scenario(objective="tjt", sun="clear-sky", site=(69.65, 18.96, 0.0),
                              start="2025-10-01T08:00:00+00:00", radio_range=2e3)
    res = search.evaluate(*one, question).designs.sort_values("hops")
    late = np.isinf(res["tjt_h"].to_numpy())
    assert late.any() and (~late).any()
    assert (res.loc[late, "status"] == "infeasible").all() and not res.loc[late, "feasible"].any()
    assert (res.loc[late, "reason"] == feasibility.REASONS["no_arrival"]).all()
    assert (res.loc[~late, "status"] == "ok").all() and (res.loc[~late, "tjt_h"] <= 400 * 24).all()
    for module, name in ((charging, "HORIZON"), (solar, "MAX_HORIZON")):  # the sun searched further
        monkeypatch.setattr(module, name, 1000 * 86400.0)
    longer = search.evaluate(*one, question).designs.sort_values("hops")
    now = late & np.isfinite(longer["tjt_h"].to_numpy())  # the longest stay beyond even 1000 days
    assert now.any() and (longer.loc[now, "tjt_h"] > 400 * 24).all() and (longer.loc[now, "status"] == "ok").all()
    pd.testing.assert_series_equal(longer.loc[~late, "tjt_h"], res.loc[~late, "tjt_h"])


def test_a_wide_battery_range_never_passes_a_battery_short_of_min_energy(drones, cells):
    """The stock battery's tolerance is its own energy's, not the range top's: with resize (1, 1e6) the
    tolerance was 1e-9 x 1e6 x the stock energy (216 J for the Typhoon Q500), so a stock battery 100 J short
    of min_e_a2g was reported feasible ('battery-min') instead of being enlarged to meet it."""
    cell = cells[cells["cell_id"] == 25]
    stock = search.evaluate(drones, cell, paper_scenario(objective="tjt", max_hops=12)).designs
    row = stock[(stock["drone"] == "Yuneec Typhoon Q500") & (stock["hops"] == 12)].iloc[0]
    target = row["e_a2g_J"] + 100.0
    wide = search.evaluate(drones, cell, paper_scenario(objective="tjt", max_hops=12, resize=(1.0, 1e6),
                                                        min_e_a2g=target)).designs
    ok = wide[wide["feasible"]]
    assert len(ok) > 0 and (ok["e_a2g_J"] >= target - 1e-6).all()
    got = wide[(wide["drone"] == "Yuneec Typhoon Q500") & (wide["hops"] == 12)].iloc[0]
    assert got["battery_ratio"] > 1.0 and got["binding"] == "min-energy"


@pytest.mark.parametrize("profile, battery_profile", [("round-trip", "round-trip"), ("chain-hop", "one-way")])
def test_rotorcraft_design_optimum_is_the_battery_commands(drones, cells, profile, battery_profile):
    """The same airframe (the reference UAV), H, D = 40 km and V = 25 m/s: the design search's exact
    battery solve for the rotor entry and ``optim battery`` (every exact method) give one optimum
    (interior for the round trip, the 20 kg bound one way).
    Tolerances: both solve to |dm| < 1e-9 kg on a flat maximum; E_A2G agrees to the solvers'
    resolution of that maximum (1e-12 relative)."""
    import optim
    from optim.rotorcraft_catalog import reference_uav

    uav = reference_uav()
    heights = [100.0, 300.0, 500.0]
    for method in ("bisection", "ipopt"):
        ref = optim.optimise_battery(height_m=heights, method=method, profile=battery_profile)
        for h, mb, e in zip(heights, ref["battery_mass_kg"], ref["e_a2g_J"]):
            sc = paper_scenario(distance=40e3, objective="energy", max_hops=1, height=h, profile=profile)
            res = search.evaluate(drones.iloc[:0], cells[cells["cell_id"] == 25], sc, {"reference-uav": uav})
            row = res.best.iloc[0]
            assert row["model_kind"] == "rotor" and row["hops"] == 1
            assert row["binding"] == {"": "interior", "upper": "battery-max"}[ref["at_bound"].iloc[heights.index(h)]]
            assert row["battery_mass_kg"] == pytest.approx(mb, abs=1e-6), (method, h)
            assert row["e_a2g_J"] == pytest.approx(e, rel=1e-12), (method, h)


@pytest.mark.parametrize("height", [0.001, 1.0, 7.99])
def test_rotor_entries_refuse_a_climb_without_cruise_phase_as_optim_battery_does(drones, cells, height):
    """E_vF of [2] (Eq. 7) is the accelerate / cruise / decelerate profile: below H = V_v^2 / a = 8 m
    its cruise time H / V_v - V_v / a is negative. ``optim battery`` refuses such a height; the
    design search computed the rotor entry's E_A2G from it (18.39 kg, 2.16 MJ at 1 mm)."""
    from optim.errors import InputError
    from optim.rotorcraft_catalog import reference_uav

    sc = paper_scenario(distance=40e3, objective="energy", max_hops=1, height=height, profile="round-trip")
    with pytest.raises(InputError, match=r">= climb_speed\^2 / acceleration = 8 m \(below it the climb profile has no cruise phase\)") as err:
        search.evaluate(drones.iloc[:0], cells[cells["cell_id"] == 25], sc, {"reference-uav": reference_uav()})
    assert err.value.parameter == "height"
    # no rotor entry: the datasheet drones' climb model has no such phase, the height stands
    assert len(search.evaluate(drones, cells[cells["cell_id"] == 25], sc).designs) > 0
    # H = 0 (no climb) and H = 8 m are the paper's model
    for ok in (0.0, 8.0):
        sc = paper_scenario(distance=40e3, objective="energy", max_hops=1, height=ok, profile="round-trip")
        assert len(search.evaluate(drones.iloc[:0], cells[cells["cell_id"] == 25], sc,
                                   {"reference-uav": reference_uav()}).best) == 1


@pytest.mark.parametrize("per, objective", [("none", "tjt"), ("drone", "tjt"), ("cell", "tjt"), ("none", "cost")])
def test_the_top_designs_without_a_limit_are_those_of_an_exhaustive_hop_range(per, objective):
    """With no limit on n the search bounds each row's n by an incumbent at the smallest n. Against
    the best design only, `optim design --top 20` left out the Mantis Q with cell 25 at 4 hops
    (100/72 + 3 x 6.303 h = 20.30 h), which `--max-hops 50` lists 13th: a list of K needs the K-th
    best as its incumbent. max_hops 60 enumerates every n the listed designs could use (theirs are below 60)."""
    import optim

    key = ["drone_id", "cell_id", "hops", "tjt_h", "cost_usd"]
    bounded = optim.run_design(top=20, per=per, objective=objective).best[key].reset_index(drop=True)
    exhaustive = optim.run_design(top=20, per=per, objective=objective, max_hops=60).best[key].reset_index(drop=True)
    assert len(bounded) >= 9 and exhaustive["hops"].max() < 60
    pd.testing.assert_frame_equal(bounded, exhaustive)
