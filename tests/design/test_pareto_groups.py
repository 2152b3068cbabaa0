"""The fronts of many groups in one call against nondominated_mask group by group (the same rows),
and against brute force on small sets."""

import numpy as np
import pytest

from optim.design.pareto import nondominated_mask
from optim.design.pareto_groups import grouped_nondominated_mask


def _group_by_group(values, starts, sense, keep_duplicates):
    bounds = list(starts) + [len(values)]
    mask = np.zeros(len(values), dtype=bool)
    for low, high in zip(bounds[:-1], bounds[1:]):
        if high > low:
            mask[low:high] = nondominated_mask(values[low:high], sense, keep_duplicates=keep_duplicates)
    return mask


def _random_sets(rng):
    """Coarse values (ties and duplicates), NaN, infinities and signed zeros, empty and large groups."""
    for trial in range(150):
        k = 1 + trial % 4
        n = int(rng.integers(0, 300))
        values = rng.integers(0, int(rng.integers(2, 12)), size=(n, k)).astype(float)
        for special in (np.nan, np.inf, -np.inf, -0.0):
            values[rng.random((n, k)) < 0.03] = special
        groups = int(rng.integers(1, 8))
        starts = np.sort(np.concatenate([[0], rng.integers(0, n + 1, groups - 1)])) if n else np.array([0])
        sense = [("min", "max")[int(rng.integers(0, 2))] for _ in range(k)]
        yield values, starts, sense
    big = rng.random((30_000, 3))  # one group past the pre-filter's threshold
    yield big, np.array([0, 5, 25_000]), ["min", "max", "min"]


@pytest.mark.parametrize("keep_duplicates", [True, False])
def test_equals_nondominated_mask_group_by_group(keep_duplicates):
    rng = np.random.default_rng(2027)
    for values, starts, sense in _random_sets(rng):
        got = grouped_nondominated_mask(values, starts, sense, keep_duplicates=keep_duplicates)
        assert np.array_equal(got, _group_by_group(values, starts, sense, keep_duplicates)), (values.shape, starts)


def test_equals_brute_force_per_group():
    from tests.design.test_pareto import brute_force_mask

    rng = np.random.default_rng(11)
    for _ in range(100):
        values = rng.integers(0, 4, size=(int(rng.integers(1, 60)), 3)).astype(float)
        starts = np.unique(np.concatenate([[0], rng.integers(0, len(values), 3)]))
        bounds = list(starts) + [len(values)]
        for keep in (True, False):
            got = grouped_nondominated_mask(values, starts, keep_duplicates=keep)
            for low, high in zip(bounds[:-1], bounds[1:]):
                assert np.array_equal(got[low:high], brute_force_mask(values[low:high], keep_duplicates=keep))


def test_rejects_bad_groups():
    with pytest.raises(ValueError, match="starts"):
        grouped_nondominated_mask(np.zeros((4, 2)), [1, 2])
    with pytest.raises(ValueError, match="starts"):
        grouped_nondominated_mask(np.zeros((4, 2)), [0, 3, 2])
    with pytest.raises(ValueError, match="objectives"):
        grouped_nondominated_mask(np.zeros(4), [0])
