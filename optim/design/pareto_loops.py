"""The three-objective dimension sweep of :mod:`optim.design.pareto` as one compiled loop.

:func:`front_3d_sorted` is the staircase sweep of Kung, Luccio and Preparata [1]_ exactly as
``pareto._front_3d`` runs it in Python (the same comparisons in the same order, so the same
points), over arrays instead of lists: the staircase of the projections (y strictly increasing,
z strictly decreasing) is a pair of preallocated arrays shifted in place. Only the comparisons of
floats are done, no arithmetic, so the result cannot differ from the Python loop's.

The module imports numba: :mod:`optim.design.pareto` calls it only in a process that has loaded
numba already (the sweep's search kernel has) or for inputs large enough to repay loading it;
the loop is compiled on the first call and cached on disk (``cache=True``).

References
----------
.. [1] H. T. Kung, F. Luccio, F. P. Preparata, "On finding the maxima of a set of vectors",
   J. ACM 22(4) (1975) 469-476, :doi:`10.1145/321906.321910`.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _sweep(xs, ys, zs, keep_duplicates):  # pragma: no cover - compiled; checked against the Python loop
    n = xs.size
    stair_y = np.empty(n + 1)
    stair_z = np.empty(n + 1)
    m = 0
    on_front = np.empty(n, dtype=np.intp)
    count = 0
    group_front = np.empty(n, dtype=np.intp)
    start = 0
    while start < n:
        x_group = xs[start]
        stop = start + 1
        while stop < n and xs[stop] == x_group:
            stop += 1
        g = 0
        run_min = 0.0
        have_prev = False
        prev_y = 0.0
        prev_z = 0.0
        prev_status = False
        for position in range(start, stop):
            y_value = ys[position]
            z_value = zs[position]
            if have_prev and y_value == prev_y and z_value == prev_z:
                if prev_status and keep_duplicates:
                    on_front[count] = position
                    count += 1
                continue
            if position == start or z_value < run_min:
                run_min = z_value
                cut = np.searchsorted(stair_y[:m], y_value, side="right")
                status = not (cut > 0 and stair_z[cut - 1] <= z_value)
            else:
                status = False
            if status:
                on_front[count] = position
                count += 1
                group_front[g] = position
                g += 1
            prev_y, prev_z, prev_status, have_prev = y_value, z_value, status, True
        for i in range(g):
            position = group_front[i]
            y_value = ys[position]
            z_value = zs[position]
            low = np.searchsorted(stair_y[:m], y_value, side="left")
            high = low
            while high < m and stair_z[high] >= z_value:
                high += 1
            shift = 1 - (high - low)  # stair[low:high] = [point]
            if shift > 0:
                for j in range(m - 1, high - 1, -1):
                    stair_y[j + shift] = stair_y[j]
                    stair_z[j + shift] = stair_z[j]
            elif shift < 0:
                for j in range(high, m):
                    stair_y[j + shift] = stair_y[j]
                    stair_z[j + shift] = stair_z[j]
            stair_y[low] = y_value
            stair_z[low] = z_value
            m += shift
        start = stop
    return on_front[:count].copy()


def front_3d_sorted(xs, ys, zs, keep_duplicates):
    """Positions of the non-dominated points of lexicographically sorted 3-objective data.

    Parameters
    ----------
    xs, ys, zs : numpy.ndarray
        The three minimised objectives, NaN-free, sorted by (x, y, z) [-].
    keep_duplicates : bool
        Every copy of a front point (True), else the first [-].

    Returns
    -------
    numpy.ndarray of intp
        Positions in the sorted order, ascending [-].
    """
    return _sweep(np.ascontiguousarray(xs, dtype=np.float64), np.ascontiguousarray(ys, dtype=np.float64),
                  np.ascontiguousarray(zs, dtype=np.float64), bool(keep_duplicates))
