"""Tests of optim.design.pareto against a brute force, against moocore, and by properties."""

import itertools

import moocore
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optim.design.pareto import merge_fronts, nondominated_mask, pareto_front


def _minimisation_form(points, sense):
    points = np.asarray(points, dtype=float)
    if sense is None:
        return points.copy()
    signs = np.array([1.0 if s == "min" else -1.0 for s in sense])
    return points * signs


def _dominated_by(dominators, points):
    """For each row of ``points``, whether some row of ``dominators`` dominates it (blocks)."""
    result = np.zeros(len(points), dtype=bool)
    rows = max(1, 2_000_000 // max(1, len(points)))
    for start in range(0, len(dominators), rows):
        block = dominators[start : start + rows, None, :]
        no_worse = (block <= points[None, :, :]).all(axis=2)
        better = (block < points[None, :, :]).any(axis=2)
        result |= (no_worse & better).any(axis=0)
    return result


def brute_force_mask(points, sense=None, keep_duplicates=True):
    """O(N^2) reference: NaN rows excluded, exact duplicates by the flag."""
    values = _minimisation_form(points, sense)
    valid = ~np.isnan(values).any(axis=1)
    mask = np.zeros(len(values), dtype=bool)
    rows = np.flatnonzero(valid)
    good = values[rows]
    mask[rows] = ~_dominated_by(good, good)
    if not keep_duplicates:
        front = np.flatnonzero(mask)
        for position, row in enumerate(front):
            if (values[front[:position]] == values[row]).all(axis=1).any():
                mask[row] = False
    return mask


def _random_sets(rng, n_objectives, count):
    for trial in range(count):
        n = int(rng.integers(0, 40))
        if trial % 2:
            points = rng.integers(0, 4, size=(n, n_objectives)).astype(float)
        else:
            points = np.round(rng.random((n, n_objectives)), 1)
        if n and trial % 3 == 0:
            points[rng.integers(0, n, size=2), rng.integers(0, n_objectives)] = np.nan
        if n > 2 and trial % 4 == 0:
            points[-1] = points[0]
        sense = [str(s) for s in rng.choice(["min", "max"], size=n_objectives)]
        yield points, sense if trial % 5 else None


@pytest.mark.parametrize("n_objectives", [1, 2, 3, 4])
@pytest.mark.parametrize("keep_duplicates", [True, False])
def test_matches_brute_force_on_small_sets(n_objectives, keep_duplicates):
    rng = np.random.default_rng(n_objectives * 10 + keep_duplicates)
    for points, sense in _random_sets(rng, n_objectives, 300):
        expected = brute_force_mask(points, sense, keep_duplicates)
        got = nondominated_mask(points, sense, keep_duplicates=keep_duplicates)
        assert got.dtype == bool and got.shape == (len(points),)
        np.testing.assert_array_equal(got, expected, err_msg=f"{points!r} {sense}")


@pytest.mark.parametrize("n_objectives", [2, 3])
def test_matches_brute_force_with_infinities(n_objectives):
    rng = np.random.default_rng(7)
    for _ in range(200):
        points = rng.choice([-np.inf, 0.0, 1.0, 2.0, np.inf], size=(12, n_objectives))
        for keep in (True, False):
            np.testing.assert_array_equal(
                nondominated_mask(points, keep_duplicates=keep),
                brute_force_mask(points, None, keep),
            )


def test_edge_cases():
    assert nondominated_mask(np.empty((0, 2))).shape == (0,)
    np.testing.assert_array_equal(nondominated_mask([[3.0, 4.0]]), [True])
    np.testing.assert_array_equal(nondominated_mask([[np.nan, 4.0]]), [False])
    np.testing.assert_array_equal(nondominated_mask(np.full((3, 3), np.nan)), [False] * 3)
    np.testing.assert_array_equal(
        nondominated_mask([[1, 1], [1, 1], [0, 2]], keep_duplicates=False), [True, False, True]
    )
    np.testing.assert_array_equal(nondominated_mask([[1, 2], [1, 1], [2, 1]]), [False, True, False])
    np.testing.assert_array_equal(nondominated_mask([[1, 2], [1, 1]], ["min", "max"]), [True, False])
    np.testing.assert_array_equal(nondominated_mask([[2.0], [1.0], [1.0]]), [False, True, True])


def test_rejects_bad_input():
    with pytest.raises(ValueError, match="sense"):
        nondominated_mask([[1.0, 2.0]], ["min", "best"])
    with pytest.raises(ValueError, match="sense"):
        nondominated_mask([[1.0, 2.0]], ["min"])
    with pytest.raises(ValueError, match="shape"):
        nondominated_mask([1.0, 2.0])


def _check_against_moocore(points, sense, keep_duplicates):
    maximise = [s == "max" for s in sense]
    valid = ~np.isnan(points).any(axis=1)
    expected = np.zeros(len(points), dtype=bool)
    expected[valid] = moocore.is_nondominated(
        points[valid], maximise=maximise, keep_weakly=keep_duplicates
    )
    got = nondominated_mask(points, sense, keep_duplicates=keep_duplicates)
    np.testing.assert_array_equal(got, expected)
    return got


def _check_certificates(points, sense, mask):
    """No front row is dominated; every other valid row has a dominator on the front."""
    values = _minimisation_form(points, sense)
    valid = ~np.isnan(values).any(axis=1)
    front = values[mask]
    excluded = values[valid & ~mask]
    if values.shape[1] == 2:
        order = np.lexsort((values[valid, 1], values[valid, 0]))
        all_x, all_y = values[valid][order, 0], values[valid][order, 1]
        running = np.minimum.accumulate(all_y)
        left = np.searchsorted(all_x, front[:, 0], side="left")
        # Dominated by a point of smaller x, or by a point of equal x and smaller y.
        by_smaller_x = (left > 0) & (running[np.maximum(left - 1, 0)] <= front[:, 1])
        by_equal_x = all_y[left] < front[:, 1]
        assert not (by_smaller_x | by_equal_x).any()
        order = np.lexsort((front[:, 1], front[:, 0]))
        front_x, front_y = front[order, 0], front[order, 1]
        # The front point with the largest x not above q's x has the smallest y among them.
        owner = np.searchsorted(front_x, excluded[:, 0], side="right") - 1
        assert (owner >= 0).all()
        fx, fy = front_x[owner], front_y[owner]
        dominated = (fy <= excluded[:, 1]) & ((fx < excluded[:, 0]) | (fy < excluded[:, 1]))
        assert dominated.all()
    else:
        assert not _dominated_by(values[valid], front).any()
        assert _dominated_by(front, excluded).all()


@pytest.mark.parametrize("n_objectives,n_points", [(2, 300_000), (3, 100_000)])
@pytest.mark.parametrize("digits", [2, 4])
def test_matches_moocore_on_large_sets(n_objectives, n_points, digits):
    rng = np.random.default_rng(n_objectives + digits)
    points = np.round(rng.random((n_points, n_objectives)), digits)
    points[rng.integers(0, n_points, 50)] = np.nan
    points[-1000:] = points[:1000]
    sense = ["min", "max", "min"][:n_objectives]
    for keep in (False, True):
        mask = _check_against_moocore(points, sense, keep)
    _check_certificates(points, sense, mask)


def _curve_with_dominated(rng, n_front, n_dominated, spread):
    t = rng.permutation(n_front) / n_front
    curve = np.c_[t, (1.0 - t) ** 2]
    above = curve[rng.integers(0, n_front, n_dominated)] + rng.random((n_dominated, 2)) * spread
    points = np.r_[curve, above, curve[:100]]
    return points[rng.permutation(len(points))]


@pytest.mark.parametrize("spread", [0.05, 0.001])
def test_large_front_matches_moocore(spread):
    rng = np.random.default_rng(3)
    points = _curve_with_dominated(rng, 20_000, 300_000, spread)
    points[:, 1] *= -1.0
    sense = ["min", "max"]
    mask = _check_against_moocore(points, sense, True)
    assert mask.sum() == 20_100
    _check_against_moocore(points, sense, False)
    _check_certificates(points, sense, mask)


def test_large_uniform_with_nan_and_infinities_matches_moocore():
    rng = np.random.default_rng(5)
    points = rng.random((1_000_000, 2))
    points[rng.integers(0, len(points), 1000), 1] = np.nan
    points[rng.integers(0, len(points), 1000), 0] = np.inf
    points[10] = [0.5, -np.inf]
    mask = _check_against_moocore(points, ["max", "min"], True)
    _check_certificates(points, ["max", "min"], mask)


def test_large_four_objectives_matches_moocore():
    rng = np.random.default_rng(9)
    points = np.round(rng.random((30_000, 4)), 1)
    _check_against_moocore(points, ["min", "max", "min", "max"], True)
    _check_against_moocore(points, ["min", "max", "min", "max"], False)


def _design_table(rng, n):
    return pd.DataFrame(
        {
            "design_id": rng.permutation(n),
            "tjt_h": np.round(rng.random(n) * 10, 1),
            "cost_usd": np.round(rng.random(n) * 100, 0),
            "e_a2g_J": np.round(rng.random(n) * 5, 1),
        },
        index=rng.permutation(n) + 1000,
    )


OBJECTIVES = {"tjt_h": "min", "cost_usd": "min", "e_a2g_J": "max"}


def test_pareto_front_rows_and_order():
    rng = np.random.default_rng(11)
    table = _design_table(rng, 2000)
    front = pareto_front(table, OBJECTIVES)
    values = table[list(OBJECTIVES)].to_numpy()
    expected = brute_force_mask(values, list(OBJECTIVES.values()))
    assert sorted(front.index) == sorted(table.index[expected])
    pd.testing.assert_frame_equal(front, table.loc[front.index])
    keys = list(zip(front["tjt_h"], front["cost_usd"], -front["e_a2g_J"]))
    assert keys == sorted(keys)
    with pytest.raises(KeyError):
        pareto_front(table, {"missing": "min"})


def test_merge_fronts_equals_front_of_union_and_ignores_order():
    rng = np.random.default_rng(12)
    table = _design_table(rng, 3000)
    chunks = [table.iloc[i : i + 500] for i in range(0, 3000, 500)]
    fronts = [pareto_front(chunk, OBJECTIVES) for chunk in chunks]
    merged = merge_fronts(fronts, OBJECTIVES, key="design_id")
    whole = pareto_front(table, OBJECTIVES)
    assert sorted(merged.index) == sorted(whole.index)
    for permutation in itertools.islice(itertools.permutations(range(len(fronts))), 0, 720, 97):
        shuffled = [fronts[i].sample(frac=1.0, random_state=i) for i in permutation]
        pd.testing.assert_frame_equal(merge_fronts(shuffled, OBJECTIVES, key="design_id"), merged)
    no_key = merge_fronts(fronts, OBJECTIVES)
    pd.testing.assert_frame_equal(merge_fronts(fronts[::-1], OBJECTIVES), no_key)
    assert sorted(no_key.index) == sorted(whole.index)


def test_merge_fronts_keeps_smallest_key_among_duplicates():
    a = pd.DataFrame({"design_id": [5, 1], "t": [1.0, 2.0], "c": [2.0, 1.0]})
    b = pd.DataFrame({"design_id": [3], "t": [1.0], "c": [2.0]}, index=[7])
    objectives = {"t": "min", "c": "min"}
    for fronts in ([a, b], [b, a]):
        merged = merge_fronts(fronts, objectives, key="design_id", keep_duplicates=False)
        assert merged["design_id"].tolist() == [3, 1]
        both = merge_fronts(fronts, objectives, key="design_id")
        assert both["design_id"].tolist() == [3, 5, 1]


point_sets = st.integers(1, 3).flatmap(
    lambda k: st.lists(
        st.tuples(*[st.integers(0, 5)] * k), min_size=0, max_size=30
    )
)


@settings(max_examples=300, deadline=None)
@given(points=st.one_of(point_sets, st.lists(st.tuples(*[st.integers(0, 3)] * 4), max_size=30)),
       seed=st.integers(0, 2**32 - 1))
def test_property_front_is_exact_and_order_free(points, seed):
    k = len(points[0]) if points else 2
    values = np.array(points, dtype=float).reshape(len(points), k)
    mask = nondominated_mask(values)
    front = values[mask]
    assert not _dominated_by(values, front).any()
    assert _dominated_by(front, values[~mask]).all()
    permutation = np.random.default_rng(seed).permutation(len(values))
    np.testing.assert_array_equal(nondominated_mask(values[permutation]), mask[permutation])
    single = nondominated_mask(values, keep_duplicates=False)
    assert len(np.unique(values[single], axis=0)) == single.sum() == len(np.unique(front, axis=0))
