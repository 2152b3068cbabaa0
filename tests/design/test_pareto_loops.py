"""The compiled three-objective sweep against the Python staircase loop it replaces in a sweep
(the same positions, bit for bit), and against brute force on small sets."""

import numpy as np
import pytest

from optim.design import pareto
from optim.design.pareto_loops import front_3d_sorted


def _python_sweep(values, keep_duplicates, monkeypatch):
    monkeypatch.setattr(pareto, "_compiled_front", lambda rows: False)
    return pareto._front_3d(values, keep_duplicates)


def _compiled_sweep(values, keep_duplicates, monkeypatch):
    monkeypatch.setattr(pareto, "_compiled_front", lambda rows: True)
    return pareto._front_3d(values, keep_duplicates)


def _sets(rng):
    """Random sets with coarse values (many ties and duplicates), fine values, and fronts."""
    for n in (1, 2, 3, 10, 100, 1000, 20_000):
        yield rng.integers(0, 5, size=(n, 3)).astype(float)
        yield rng.integers(0, 50, size=(n, 3)).astype(float)
        yield rng.random((n, 3))
        t = rng.random(n)
        yield np.column_stack([t, 1.0 - t, rng.random(n)])  # a 2-D front with a free third column
        yield np.column_stack([t, -t, np.round(rng.random(n), 1)])
    yield np.array([[0.0, 0.0, 0.0], [-0.0, 0.0, -0.0], [np.inf, -np.inf, 0.0], [-np.inf, np.inf, np.inf]])


@pytest.mark.parametrize("keep_duplicates", [True, False])
def test_compiled_sweep_equals_the_python_loop(keep_duplicates, monkeypatch):
    rng = np.random.default_rng(2026)
    for values in _sets(rng):
        expected = _python_sweep(values, keep_duplicates, monkeypatch)
        got = _compiled_sweep(values, keep_duplicates, monkeypatch)
        assert np.array_equal(got, expected), values.shape


def test_compiled_sweep_equals_brute_force(monkeypatch):
    from tests.design.test_pareto import brute_force_mask

    rng = np.random.default_rng(7)
    for _ in range(200):
        values = rng.integers(0, 4, size=(int(rng.integers(1, 40)), 3)).astype(float)
        for keep in (True, False):
            mask = np.zeros(len(values), dtype=bool)
            mask[_compiled_sweep(values, keep, monkeypatch)] = True
            assert np.array_equal(mask, brute_force_mask(values, keep_duplicates=keep))


def test_sorted_entry_point_returns_positions_in_the_sorted_order():
    xs, ys, zs = np.array([0.0, 1.0, 2.0]), np.array([2.0, 1.0, 3.0]), np.array([0.0, 0.0, 0.0])
    assert front_3d_sorted(xs, ys, zs, True).tolist() == [0, 1]  # (2, 3, 0) is dominated by (1, 1, 0)


def test_numba_is_loaded_only_where_it_pays(monkeypatch):
    import sys

    monkeypatch.delitem(sys.modules, "numba", raising=False)
    assert not pareto._compiled_front(10_000)
    assert pareto._compiled_front(pareto.COMPILED_FROM)
