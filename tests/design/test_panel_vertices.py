"""The compiled vertex enumeration of the exact panel solve against an independent numpy one.

:func:`optim.design.panel_vertices.best_vertices` (a compiled loop over rows) must pick the same
vertex as :func:`_reference`, the vectorised numpy enumeration the search used before: all pairs of
limit lines of a block of rows as (rows x vertices) arrays, every limit checked at every vertex,
the lexicographic pick by masks. Both see the same coefficients; the picks must be identical and
the vertex coordinates equal within 1e-12 relative (the same operations in the same order).
"""

import numpy as np
import pytest

from optim.design import panel_vertices, search, search_batch, search_panel
from optim.design.search_panel import CHECK_ORDER, LIMITS, PAIRS, TERMS, VERTEX_TOLERANCE


def _reference(a, b, c, t, objective, block=2_000):
    """(pick into PAIRS or -1, battery x, area y) of every row by masks over (rows x vertices) arrays."""
    rows = a.shape[0]
    if rows > block:
        parts = [_reference(a[s:s + block], b[s:s + block], c[s:s + block], {k: v[s:s + block] for k, v in t.items()},
                            objective, block) for s in range(0, rows, block)]
        return tuple(np.concatenate([part[i] for part in parts]) for i in range(3))
    active = [j for j in range(len(LIMITS)) if np.isfinite(c[:, j]).any()]
    a, b, c = a[:, active], b[:, active], c[:, active]
    names = [LIMITS[j] for j in active]
    pairs = [(i, j) for i in range(len(active)) for j in range(i + 1, len(active))
             if not (names[i].startswith("battery") and names[j].startswith("battery"))
             and not ({names[i], names[j]} <= {"area-min", "area-max", "lift"})]
    ii = np.array([i for i, _ in pairs])
    jj = np.array([j for _, j in pairs])
    index = {(int(i), int(j)): k for k, (i, j) in enumerate(PAIRS)}
    global_pair = np.array([index[(active[i], active[j])] for i, j in pairs])
    ai, bi, ci, aj, bj, cj = a[:, ii], b[:, ii], c[:, ii], a[:, jj], b[:, jj], c[:, jj]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        det = ai * bj - aj * bi
        scale = np.abs(ai * bj) + np.abs(aj * bi)
        ok = np.isfinite(ci) & np.isfinite(cj) & (np.abs(det) > 1e-14 * scale)
        x = np.where(ok, (ci * bj - cj * bi) / det, np.nan)
        y = np.where(ok, (ai * cj - aj * ci) / det, np.nan)
        feasible = ok & (y > 0)
        c_abs = np.where(np.isfinite(c), np.abs(c), 0.0)
        for j in range(a.shape[1]):
            ax, by = a[:, j, None] * x, b[:, j, None] * y
            feasible &= c[:, j, None] - (ax + by) >= -(VERTEX_TOLERANCE * (np.abs(ax) + np.abs(by) + c_abs[:, j, None]))
        energy = t["e_slope"][:, None] * x + t["e_area"][:, None] * y + t["e_const"][:, None]
        tjt = t["tjt_num"][:, None] * x / (t["tjt_den"][:, None] * y)
        cost = t["cost_x"][:, None] * x + t["cost_y"][:, None] * y
    keys = {"energy": (-energy, tjt, cost), "tjt": (tjt, cost, -energy), "cost": (cost, tjt, -energy)}
    mask = feasible.copy()
    for key in keys[objective]:
        key = np.where(np.isfinite(key), key, np.inf)
        best = np.min(np.where(mask, key, np.inf), axis=1, keepdims=True)
        mask &= key <= best + 1e-12 * np.maximum(1.0, np.abs(best))
    found = mask.any(axis=1)
    pick = np.argmax(mask, axis=1)
    r = np.arange(rows)
    return (np.where(found, global_pair[pick], -1), np.where(found, x[r, pick], np.nan),
            np.where(found, y[r, pick], np.nan))


def _compare(a, b, c, t, objective):
    """Compiled and reference picks of limits (a, b, c), each (limits, rows), and terms t."""
    rows = a.shape[1]
    terms = np.stack([np.broadcast_to(t[k], (rows,)) for k in TERMS])
    pick, x, y = panel_vertices.best_vertices(a, b, c, terms, PAIRS, objective, VERTEX_TOLERANCE, CHECK_ORDER)
    ref_pick, ref_x, ref_y = _reference(a.T, b.T, c.T, {k: np.broadcast_to(t[k], (rows,)) for k in TERMS}, objective)
    np.testing.assert_array_equal(pick, ref_pick)
    np.testing.assert_allclose(x, ref_x, rtol=1e-12, atol=0)
    np.testing.assert_allclose(y, ref_y, rtol=1e-12, atol=0)
    return pick


def _chunk_rows(drones, cells, scenarios, monkeypatch):
    """The (p, n, scenario, area_lo, area_hi) of every call of panel_optimum while the scenarios are solved."""
    calls = []
    original = search_panel.panel_optimum

    def spy(p, n, scenario, area_lo, area_hi):
        calls.append((p, n, scenario, area_lo, area_hi))
        return original(p, n, scenario, area_lo, area_hi)

    monkeypatch.setattr(search_panel, "panel_optimum", spy)
    search_batch.evaluate_chunk(drones, cells, scenarios)
    return calls


def _cost_vs_tjt_scenarios(root):
    from optim import sweep

    spec = sweep.load_spec(root / "studies" / "specs" / "cost_vs_tjt.toml")
    return [spec.scenario(v) for v in spec.scenario_values()]


BUNDLED = {
    "tjt, budget": dict(objective="tjt", budget=3000.0, panel_area_range=(5e-4, 0.25), payload=0.1, max_hops=40),
    "energy, max_tjt and budget": dict(objective="energy", max_tjt=48 * 3600.0, budget=20000.0,
                                       panel_area_range=(5e-4, 0.25), resize=(0.5, 2.0)),
    "cost, max_tjt, resized": dict(objective="cost", max_tjt=24 * 3600.0, panel_area_range=(1e-4, 0.25),
                                   resize=(0.5, 2.0), panel_model="catalog", max_hops=60),
}


@pytest.mark.parametrize("name", list(BUNDLED))
def test_identical_picks_on_bundled_catalog_rows(drones, cells, monkeypatch, name):
    """Every row the search hands to the panel solve on the bundled catalogs: the same vertex."""
    sc = search.Scenario(**BUNDLED[name])
    calls = _chunk_rows(drones, cells, [sc, search.Scenario(**dict(BUNDLED[name], distance=25e3))], monkeypatch)
    for p, n, scenario, lo, hi in calls:
        rows = len(n)
        a, b, c, t = search_panel._half_planes(p, np.asarray(n, float), scenario, np.broadcast_to(lo, (rows,)),
                                               np.broadcast_to(hi, (rows,)))
        pick = _compare(a, b, c, t, scenario.objective)
        assert (pick >= 0).any() and (pick < 0).any()  # both feasible and infeasible rows were compared


def test_identical_picks_on_the_cost_vs_tjt_chunk(drones, cells, monkeypatch, root):
    """All 56 scenarios of studies/specs/cost_vs_tjt.toml as one chunk (343k rows)."""
    calls = _chunk_rows(drones, cells, _cost_vs_tjt_scenarios(root), monkeypatch)
    total = 0
    for p, n, scenario, lo, hi in calls:
        rows = len(n)
        a, b, c, t = search_panel._half_planes(p, np.asarray(n, float), scenario, np.broadcast_to(lo, (rows,)),
                                               np.broadcast_to(hi, (rows,)))
        _compare(a, b, c, t, scenario.objective)
        total += rows
    assert total > 300_000


def _random_planes(rng, rows, ties):
    """Random limit lines with the structure of _half_planes: fixed-sign bounds, inf for absent limits."""
    a = np.zeros((len(LIMITS), rows))
    b = np.zeros_like(a)
    c = np.full_like(a, np.inf)
    draw = (lambda *s: rng.integers(1, 5, size=s).astype(float)) if ties else (lambda *s: rng.uniform(0.1, 10.0, s))
    lo, hi = draw(rows), draw(rows) + 5.0
    a[0], c[0] = -1.0, -lo
    a[1], c[1] = 1.0, hi
    b[2], c[2] = -1.0, -draw(rows) * 0.1
    b[3], c[3] = 1.0, draw(rows) * 2.0
    for j in range(4, len(LIMITS)):
        present = rng.random(rows) < 0.7
        sign = np.where(rng.random(rows) < 0.5, -1.0, 1.0)
        a[j] = np.where(present, sign * draw(rows), 0.0)
        b[j] = np.where(present, draw(rows) * np.where(rng.random(rows) < 0.3, -1.0, 1.0), 0.0)
        c[j] = np.where(present, draw(rows) * np.where(rng.random(rows) < 0.2, -1.0, 4.0), np.inf)
    # exactly parallel copies of a limit line now and then (degenerate vertices, det = 0)
    copy = rng.random(rows) < 0.1
    a[5, copy], b[5, copy] = a[4, copy] * 2.0, b[4, copy] * 2.0
    t = {"e_slope": draw(rows), "e_area": -draw(rows), "e_const": -draw(rows), "tjt_num": draw(rows),
         "tjt_den": draw(rows), "cost_x": draw(rows), "cost_y": draw(rows)}
    if ties:
        t["cost_x"][rng.random(rows) < 0.3] = 0.0  # whole edges of equal cost: ties broken by TJT, E_A2G
    return a, b, c, t


@pytest.mark.parametrize("objective", ["energy", "tjt", "cost"])
@pytest.mark.parametrize("ties", [False, True])
def test_identical_picks_on_random_rows(objective, ties):
    rng = np.random.default_rng(13 + 7 * ties + len(objective))
    a, b, c, t = _random_planes(rng, 50_000, ties)
    pick = _compare(a, b, c, t, objective)
    assert 0.05 < (pick >= 0).mean() < 0.95
    terms = np.stack([t[k] for k in TERMS])
    in_column_order = panel_vertices.best_vertices(a, b, c, terms, PAIRS, objective, VERTEX_TOLERANCE)[0]
    np.testing.assert_array_equal(in_column_order, pick)  # the order of the checks changes no verdict
    assert len(np.unique(pick)) > 10  # many different vertices picked


def test_empty_rows():
    a = np.zeros((len(LIMITS), 0))
    pick, x, y = panel_vertices.best_vertices(a, a, a, np.zeros((len(TERMS), 0)), PAIRS, "cost", VERTEX_TOLERANCE)
    assert pick.shape == x.shape == y.shape == (0,)


@pytest.mark.parametrize("ties", [False, True])
def test_rows_found_empty_have_no_feasible_vertex(drones, cells, monkeypatch, ties):
    """The compiled loop skips the rows its bounds prove empty: the reference finds no vertex in any
    of them, and on the bundled rows (stock batteries: a near-point battery range) the bounds decide
    most rows without a vertex."""
    rng = np.random.default_rng(29 + ties)
    a, b, c, t = _random_planes(rng, 20_000, ties)
    empty = panel_vertices._empty_rows(a, b, c, VERTEX_TOLERANCE)
    ref_pick = _reference(a.T, b.T, c.T, t, "cost")[0]
    assert (ref_pick[empty] == -1).all() and empty.any()
    sc = search.Scenario(objective="cost", max_tjt=24 * 3600.0, panel_area_range=(5e-4, 0.25),
                         panel_model="catalog", max_hops=60, payload=0.2 * ties)
    decided = none = 0
    for p, n, scenario, lo, hi in _chunk_rows(drones, cells, [sc], monkeypatch):
        rows = len(n)
        a, b, c, t = search_panel._half_planes(p, np.asarray(n, float), scenario, np.broadcast_to(lo, (rows,)),
                                               np.broadcast_to(hi, (rows,)))
        empty = panel_vertices._empty_rows(a, b, c, VERTEX_TOLERANCE)
        ref_pick = _reference(a.T, b.T, c.T, {k: np.broadcast_to(t[k], (rows,)) for k in TERMS}, "cost")[0]
        assert (ref_pick[empty] == -1).all()
        decided += int(empty.sum())
        none += int((ref_pick == -1).sum())
    assert none > 0 and decided > 0.9 * none


@pytest.mark.parametrize("objective", ["energy", "tjt", "cost"])
@pytest.mark.parametrize("ties", [False, True])
def test_identical_picks_where_bounds_are_one_line(objective, ties):
    """Rows whose battery range (or area range) is one point, its two bounds one line negated: the
    compiled loop skips the vertices that repeat an earlier pair's and still picks as the reference."""
    rng = np.random.default_rng(41 + 7 * ties + len(objective))
    a, b, c, t = _random_planes(rng, 30_000, ties)
    point = rng.random(a.shape[1]) < 0.5
    c[1, point] = -c[0, point]  # battery-max at the battery-min: a stock battery
    area_point = rng.random(a.shape[1]) < 0.3
    c[3, area_point] = -c[2, area_point]  # one panel area
    pick = _compare(a, b, c, t, objective)
    assert (pick[point] >= 0).any() and (pick[point] < 0).any()
    mirrored_pairs = {v for v, (i, j) in enumerate(PAIRS) if LIMITS[i] == "battery-max" or LIMITS[j] == "battery-max"}
    assert not np.isin(pick[point & ~area_point], list(mirrored_pairs)).any()  # the earlier twin is picked
