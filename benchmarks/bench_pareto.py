"""Benchmark: 2-objective non-dominated sets against moocore and paretoset.

``run(small=False)`` returns rows ``{"name", "toolkit_s", "baseline", "baseline_s", "ratio",
"n", "note"}``; times are whole calls (median of several runs, ``time.perf_counter``, same
process), ``ratio`` is baseline_s / toolkit_s. Every library's mask is checked equal to the
toolkit's before a row is reported.

- ``pareto-uniform``: :func:`optim.design.pareto.nondominated_mask` on 10^7 uniform random points in
  the unit square (10^5 with ``small``), seed 2026; the front has a few dozen points.
- ``pareto-large-front``: 10^6 points (10^4) whose front is 40,000 (400) points on the convex
  curve y = (1 - x)^2, the others a random front point plus a uniform offset in [0, 0.05]^2.

Baselines: ``moocore.is_nondominated(points, keep_weakly=True)`` (C, sort-and-sweep) and
``paretoset.paretoset(points, distinct=False)`` (numba; compiled on a tiny input before timing).
paretoset's time grows with the front size, so on the large front it is timed once.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import median_time  # noqa: E402  (benchmarks/timing.py)


def _uniform(n, seed=2026):
    import numpy as np

    return np.random.default_rng(seed).random((n, 2))


def _large_front(n, n_front, seed=2026):
    import numpy as np

    rng = np.random.default_rng(seed)
    t = (rng.permutation(n_front) + rng.random(n_front)) / n_front
    curve = np.c_[t, (1.0 - t) ** 2]
    above = curve[rng.integers(0, n_front, n - n_front)] + rng.random((n - n_front, 2)) * 0.05
    points = np.r_[curve, above]
    return points[rng.permutation(n)]


def _rows(name, points, repeats, repeats_paretoset, note):
    import moocore
    import numpy as np
    from paretoset import paretoset

    from optim.design.pareto import nondominated_mask

    toolkit_s, mask = median_time(lambda: nondominated_mask(points), repeats)
    baselines = [
        ("moocore", lambda: moocore.is_nondominated(points, keep_weakly=True), repeats),
        ("paretoset", lambda: paretoset(points, distinct=False), repeats_paretoset),
    ]
    rows = []
    for baseline, fn, count in baselines:
        baseline_s, expected = median_time(fn, count)
        if not np.array_equal(np.asarray(expected, dtype=bool), mask):
            raise AssertionError(f"{name}: toolkit and {baseline} fronts differ")
        rows.append({
            "name": name,
            "toolkit_s": toolkit_s,
            "baseline": baseline,
            "baseline_s": baseline_s,
            "ratio": baseline_s / toolkit_s,
            "n": len(points),
            "note": f"{note}; front {int(mask.sum())} points; baseline median of {count}",
        })
    return rows


def run(small=False):
    """Run the Pareto-front benchmarks.

    Parameters
    ----------
    small : bool
        10^5 uniform points and 10^4 points with a 400-point front instead of 10^7 and 10^6
        with a 40,000-point front [-].

    Returns
    -------
    list of dict
        Benchmark rows (times per call [s]).
    """
    import numpy as np
    from paretoset import paretoset

    paretoset(np.random.default_rng(0).random((100, 2)), distinct=False)
    n_uniform = 100_000 if small else 10_000_000
    n_points, n_front = (10_000, 400) if small else (1_000_000, 40_000)
    rows = _rows("pareto-uniform", _uniform(n_uniform), 7, 5, "uniform unit square")
    rows += _rows(
        "pareto-large-front",
        _large_front(n_points, n_front),
        7,
        3 if small else 1,
        "convex front plus dominated points",
    )
    return rows


if __name__ == "__main__":
    import sys

    for row in run(small="--small" in sys.argv):
        print(row)
