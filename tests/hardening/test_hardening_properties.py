"""Hardening (issue 7, part 2): properties that hold for every input, checked with hypothesis.

Each property is bounded (``max_examples``, ``deadline=None``); the file runs in well under a
minute. Oracles are independent of the code under test where possible: closed-form TJT for
random designs, brute-force dominance for the Pareto masks, a dense grid and scipy's bounded
scalar search for the battery optimum.
"""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from optim import catalog
from optim.design import battery
from optim.model import chain
from optim.model import energy
from optim.design import search
from optim.design.pareto import nondominated_mask

DRONES = catalog.load_drones()
CELLS = catalog.load_cells()
RULES = [(h, p) for h in chain.HOP_RULES for p in chain.PAYLOAD_MODELS]
SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)

distances = st.lists(st.floats(100.0, 500e3), min_size=2, max_size=6, unique=True).map(sorted)
payloads = st.lists(st.floats(0.0, 2.0), min_size=2, max_size=5, unique=True).map(sorted)


# ---------------------------------------------------------------------------------------
# TJT and hop count are monotone in distance and payload, under every rule
# ---------------------------------------------------------------------------------------
def _grid(rule, model, ds, ps):
    g = chain.chain_grid(DRONES, CELLS, ds, ps, hops=rule, payload_model=model)
    shape = (len(DRONES), len(CELLS), len(ds), len(ps))
    return g["tjt"].to_numpy().reshape(shape), g["hops"].to_numpy().reshape(shape)


def _non_decreasing(values, axis):
    a = np.moveaxis(values, axis, -1)
    lo, hi = a[..., :-1], a[..., 1:]
    both = np.isfinite(lo) & np.isfinite(hi)
    return bool(np.all(hi[both] >= lo[both] * (1 - 1e-12)))


@pytest.mark.parametrize("rule,model", RULES, ids=[f"{h}-{p}" for h, p in RULES])
@settings(max_examples=25, **SETTINGS)
@given(ds=distances, ps=payloads)
def test_tjt_and_hops_never_decrease(rule, model, ds, ps):
    tjt, hops = _grid(rule, model, ds, ps)
    assert np.isfinite(tjt).sum() > 0
    for axis in (2, 3):  # distance, payload
        assert _non_decreasing(hops, axis), (rule, model, axis)
        assert _non_decreasing(tjt, axis), (rule, model, axis)


@pytest.mark.parametrize("rule", chain.HOP_RULES)
@settings(max_examples=200, **SETTINGS)
@given(d=st.floats(1e-3, 1e7), s=st.floats(1e-3, 1e7), k=st.floats(1.0, 10.0))
def test_hop_count_monotone_and_covers(rule, d, s, k):
    n1 = float(chain.hop_count(d, s, rule))
    n2 = float(chain.hop_count(d * k, s, rule))
    n3 = float(chain.hop_count(d, s / k, rule))
    assert n1 >= 1 and n1 == int(n1)
    assert n2 >= n1 and n3 >= n1
    assert n1 * s >= d * (1 - 1e-9)  # n hops of length s cover D


@pytest.mark.parametrize("rule", chain.HOP_RULES)
@settings(max_examples=8, **SETTINGS)
@given(ds=st.lists(st.floats(20e3, 400e3), min_size=2, max_size=3, unique=True).map(sorted))
def test_search_best_tjt_never_decreases_with_distance(rule, ds):
    drones = DRONES[DRONES["drone_id"].isin(range(3, 30))]
    cells = CELLS[CELLS["cell_id"].isin([1, 25])]
    best = []
    for d in ds:
        r = search.evaluate(drones, cells, search.Scenario(distance=d, objective="tjt", max_hops=400, hops_rule=rule))
        best.append(r.best["tjt_h"].iloc[0])
    assert all(b2 >= b1 * (1 - 1e-12) for b1, b2 in zip(best, best[1:])), best


# ---------------------------------------------------------------------------------------
# E_A2G of the reference UAV is concave on [0, 20] kg and the solvers find its maximum
# ---------------------------------------------------------------------------------------
@st.composite
def missions(draw):
    """The battery-weight paper's ranges around its reference UAV (H 100-500 m, m0 5.5 kg, ...)."""
    a = draw(st.floats(1.0, 4.0))
    vv = draw(st.floats(2.0, 6.0))
    h = draw(st.floats(max(100.0, vv * vv / a), 500.0))
    return dict(height=h, airframe_mass=draw(st.floats(2.0, 10.0)), distance=draw(st.floats(5e3, 60e3)),
                speed=draw(st.floats(10.0, 30.0)), climb_speed=vv, acceleration=a,
                energy_density=draw(st.floats(100.0, 250.0)) * 3600.0, efficiency=draw(st.floats(0.8, 1.0)))


MASS = np.linspace(0.0, 20.0, 4001)


@settings(max_examples=60, **SETTINGS)
@given(p=missions())
def test_e_a2g_concave_in_battery_mass(p):
    e = energy.available_energy(MASS, **p)
    # midpoint concavity straight from E_A2G, independent of the derivative code
    assert np.all(e[1:-1] - 0.5 * (e[:-2] + e[2:]) >= -1e-9 * np.abs(e).max())
    assert np.all(energy.available_energy_second_derivative(MASS, **p) < 0)


@settings(max_examples=40, **SETTINGS)
@given(p=missions())
def test_bisection_finds_the_maximum(p):
    from scipy.optimize import minimize_scalar

    mission = battery.Mission(**p, min_battery_mass=0.0, max_battery_mass=20.0)
    res = battery.bisection(mission)
    m = float(res.battery_mass)
    e = energy.available_energy(MASS, **p)
    assert 0.0 <= m <= 20.0
    assert float(res.e_a2g) >= e.max() - 1e-9 * abs(e.max())  # no grid point beats it
    ref = minimize_scalar(lambda x: -float(energy.available_energy(x, **p)), bounds=(0.0, 20.0), method="bounded",
                          options={"xatol": 1e-10})
    assert float(res.e_a2g) >= -ref.fun - 1e-9 * abs(ref.fun)
    assert m == pytest.approx(ref.x, abs=1e-4)
    if str(res.at_bound) == "":
        assert abs(float(energy.available_energy_derivative(m, **p))) <= 1e-6 * p["energy_density"]


@settings(max_examples=15, **SETTINGS)
@given(p=missions())
def test_ipopt_finds_the_same_maximum(p):
    mission = battery.Mission(**p, min_battery_mass=0.0, max_battery_mass=20.0)
    exact = battery.bisection(mission)
    res = battery.ipopt(mission)
    # "infeasible": even the best battery leaves E_A2G < 0 (the mission cannot be flown); both agree
    assert str(res.status) == str(exact.status) and str(res.status) in ("optimal", "infeasible"), res.status
    assert float(res.battery_mass) == pytest.approx(float(exact.battery_mass), abs=1e-5)
    assert float(res.e_a2g) == pytest.approx(float(exact.e_a2g), rel=1e-9)


# ---------------------------------------------------------------------------------------
# the search's optimum is never beaten by a random feasible design
# ---------------------------------------------------------------------------------------
FLYING = DRONES[np.isfinite(DRONES["speed"]) & np.isfinite(DRONES["price_usd"])].reset_index(drop=True)


@st.composite
def random_designs(draw):
    d = draw(st.sampled_from(FLYING.index.tolist()))
    c = draw(st.sampled_from(CELLS.index.tolist()))
    drone, cell = FLYING.loc[d], CELLS.loc[c]
    distance = draw(st.floats(5e3, 300e3))
    n_min = int(chain.hop_count(distance, drone["flight_range"]))
    n = draw(st.integers(n_min, n_min + 30))
    return drone, cell, distance, n


@settings(max_examples=40, **SETTINGS)
@given(design=random_designs(), objective=st.sampled_from(["tjt", "cost"]),
       resize=st.sampled_from([None, (0.5, 2.0)]))
def test_search_optimum_never_beaten(design, objective, resize):
    drone, cell, distance, n = design
    p_c = cell["power_per_area"] * chain.PAPER_PANEL_AREA
    # the random design with its stock battery, from Eqs. 2, 3, 4 and 11 directly
    tjt = distance / drone["speed"] + (n - 1) * drone["battery_energy"] / p_c
    cost = n * (drone["price_usd"] + chain.PAPER_CHARGING_SYSTEM_COST)
    scenario = search.Scenario(distance=distance, objective=objective, max_hops=n + 30, resize=resize)
    result = search.evaluate(FLYING, CELLS, scenario)
    best = result.best.iloc[0]
    if objective == "tjt":
        assert best["tjt_h"] * 3600.0 <= tjt * (1 + 1e-9)
    else:
        assert best["cost_usd"] <= cost * (1 + 1e-12)
    # and no other feasible design of the search beats its own optimum
    ok = result.designs[result.designs["feasible"]]
    key = "tjt_h" if objective == "tjt" else "cost_usd"
    assert best[key] <= ok[key].min()


# ---------------------------------------------------------------------------------------
# Pareto fronts: no dominated point kept, every excluded point dominated
# ---------------------------------------------------------------------------------------
def _dominates(a, b):
    return np.all(a <= b) and np.any(a < b)


@st.composite
def point_sets(draw):
    k = draw(st.integers(1, 4))
    n = draw(st.integers(0, 60))
    values = draw(hnp.arrays(np.float64, (n, k), elements=st.one_of(
        st.sampled_from([0.0, 1.0, 2.0, 3.0]),  # many ties and duplicates
        st.floats(-1e6, 1e6), st.just(math.nan))))
    sense = draw(st.lists(st.sampled_from(["min", "max"]), min_size=k, max_size=k))
    return values, sense


@settings(max_examples=200, **SETTINGS)
@given(ps=point_sets(), keep=st.booleans())
def test_front_holds_no_dominated_point_and_excludes_only_dominated(ps, keep):
    values, sense = ps
    mask = nondominated_mask(values, sense, keep_duplicates=keep)
    signs = np.array([1.0 if s == "min" else -1.0 for s in sense])
    v = values * signs
    valid = ~np.isnan(v).any(axis=1)
    assert not np.any(mask & ~valid)
    for i in np.flatnonzero(valid):
        dominated = any(_dominates(v[j], v[i]) for j in np.flatnonzero(valid) if j != i)
        if mask[i]:
            assert not dominated
        else:
            earlier_copy = any(np.array_equal(v[j], v[i]) and mask[j] for j in np.flatnonzero(valid) if j < i)
            assert dominated or (not keep and earlier_copy), (i, v[i])
    if not keep:  # exactly one copy of each front vector
        front = v[mask]
        assert len({tuple(r) for r in front}) == len(front)


# ---------------------------------------------------------------------------------------
# results do not depend on catalog row order
# ---------------------------------------------------------------------------------------
KEY = ["drone_id", "cell_id", "panel_area_cm2", "hops"]


@settings(max_examples=10, **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1), objective=st.sampled_from(["tjt", "cost"]),
       payload=st.sampled_from([0.0, 0.2]))
def test_results_independent_of_row_order(seed, objective, payload):
    rng = np.random.default_rng(seed)
    drones, cells = DRONES.iloc[:30], CELLS
    shuffled_d = drones.iloc[rng.permutation(len(drones))].reset_index(drop=True)
    shuffled_c = cells.iloc[rng.permutation(len(cells))].reset_index(drop=True)
    scenario = search.Scenario(distance=120e3, payload=payload, objective=objective, max_hops=40, resize=(0.5, 1.5))
    a = search.evaluate(drones, cells, scenario)
    b = search.evaluate(shuffled_d, shuffled_c, scenario)
    sort = lambda f: f.sort_values(KEY, kind="mergesort").reset_index(drop=True)  # noqa: E731
    pd.testing.assert_frame_equal(sort(a.designs), sort(b.designs))
    col = "tjt_h" if objective == "tjt" else "cost_usd"
    # with the panel counted, 0.2 kg of payload leaves drones without a lift limit nothing feasible
    assert len(a.best) == len(b.best)
    if len(a.best):
        assert a.best[col].iloc[0] == b.best[col].iloc[0]
    ga = chain.chain_grid(drones, cells, [50e3, 100e3], [payload])
    gb = chain.chain_grid(shuffled_d, shuffled_c, [50e3, 100e3], [payload])
    gkey = ["drone_id", "cell_id", "distance", "payload"]
    pd.testing.assert_frame_equal(ga.sort_values(gkey).reset_index(drop=True), gb.sort_values(gkey).reset_index(drop=True))


@settings(max_examples=10, **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1))
def test_catalog_file_row_order_does_not_matter(seed, tmp_path_factory):
    """Shuffled data rows in the CSV file load to the same catalog, up to row order."""
    text = catalog.catalog_dir().joinpath("drones.csv").read_text(encoding="utf-8").splitlines(keepends=True)
    head = [i for i, line in enumerate(text) if line.startswith("drone_id,")][0] + 1
    rows = text[head:]
    order = np.random.default_rng(seed).permutation(len(rows))
    path = tmp_path_factory.mktemp("order") / "d.csv"
    path.write_text("".join(text[:head] + [rows[i] for i in order]), encoding="utf-8")
    shuffled = catalog.load_drones(path).sort_values("drone_id").reset_index(drop=True)
    pd.testing.assert_frame_equal(shuffled, DRONES.sort_values("drone_id").reset_index(drop=True))
