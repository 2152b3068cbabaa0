"""The vertex enumeration of :func:`optim.design.search_panel.panel_optimum`, as one compiled loop.

Every design row has a convex polygon of feasible (battery mass x, panel area y) cut out by the
limit lines a x + b y <= c of :func:`optim.design.search_panel._half_planes`; its optimum sits at
a vertex. :func:`best_vertices` visits the rows one by one: every pair of limit lines of
:data:`~optim.design.search_panel.PAIRS` is intersected, each intersection is checked against every limit with the vertex
tolerance, and the best feasible vertex by the search's lexicographic order (objective, then TJT,
cost, E_A2G, ties within 1e-12 relative) is kept, the first pair in that order among equals.
This is arithmetic on the coefficients only (no physics) with the same floating-point operations,
in the same order, as the numpy enumeration the tests check it against.

The module imports numba, so it is imported only by :func:`~optim.design.search_panel.panel_optimum`
(never at ``import optim``); the loop is compiled on the first call and cached on disk
(``cache=True``), so later processes load it compiled.
"""

from __future__ import annotations

import numba
import numpy as np

#: Objectives in the order of the kernel's ``objective`` code [-].
OBJECTIVES = ("energy", "tjt", "cost")


@numba.njit(cache=True, nogil=True)
def _best_vertices(a, b, c, terms, pair_i, pair_j, objective, tolerance, out_pick, out_x, out_y):  # pragma: no cover
    limits, rows = a.shape
    n_pairs = pair_i.shape[0]
    xs = np.empty(n_pairs)
    ys = np.empty(n_pairs)
    keys = np.empty((3, n_pairs))
    mask = np.empty(n_pairs, dtype=np.bool_)
    inf = np.inf
    for r in range(rows):
        any_feasible = False
        for v in range(n_pairs):
            i, j = pair_i[v], pair_j[v]
            ai, bi, ci, aj, bj, cj = a[i, r], b[i, r], c[i, r], a[j, r], b[j, r], c[j, r]
            det = ai * bj - aj * bi
            scale = abs(ai * bj) + abs(aj * bi)
            ok = np.isfinite(ci) and np.isfinite(cj) and abs(det) > 1e-14 * scale
            if not ok:
                mask[v] = False
                continue
            x = (ci * bj - cj * bi) / det
            y = (ai * cj - aj * ci) / det
            feasible = y > 0
            if feasible:
                for k in range(limits):
                    ck = c[k, r]
                    ax = a[k, r] * x
                    by = b[k, r] * y
                    c_abs = abs(ck) if np.isfinite(ck) else 0.0
                    if not (ck - (ax + by) >= -(tolerance * (abs(ax) + abs(by) + c_abs))):
                        feasible = False
                        break
            mask[v] = feasible
            if not feasible:
                continue
            any_feasible = True
            xs[v], ys[v] = x, y
            energy = terms[0, r] * x + terms[1, r] * y + terms[2, r]
            tjt = terms[3, r] * x / (terms[4, r] * y)
            cost = terms[5, r] * x + terms[6, r] * y
            if objective == 0:
                k0, k1, k2 = -energy, tjt, cost
            elif objective == 1:
                k0, k1, k2 = tjt, cost, -energy
            else:
                k0, k1, k2 = cost, tjt, -energy
            keys[0, v] = k0 if np.isfinite(k0) else inf
            keys[1, v] = k1 if np.isfinite(k1) else inf
            keys[2, v] = k2 if np.isfinite(k2) else inf
        if not any_feasible:
            out_pick[r] = -1
            continue
        for level in range(3):
            best = inf
            for v in range(n_pairs):
                if mask[v] and keys[level, v] < best:
                    best = keys[level, v]
            limit = best + 1e-12 * max(1.0, abs(best))
            for v in range(n_pairs):
                if mask[v] and not (keys[level, v] <= limit):
                    mask[v] = False
        pick = -1
        for v in range(n_pairs):
            if mask[v]:
                pick = v
                break
        out_pick[r] = pick
        if pick >= 0:
            out_x[r], out_y[r] = xs[pick], ys[pick]


def best_vertices(a, b, c, terms, pair_index, objective, tolerance):
    """The best feasible vertex of every row's polygon.

    Parameters
    ----------
    a, b, c : numpy.ndarray
        (limits, rows) coefficients of the limits a x + b y <= c (c = inf: no such limit)
        [-, -, -] (units of each limit).
    terms : numpy.ndarray
        (7, rows): E_A2G = t0 x + t1 y + t2, TJT = t3 x / (t4 y), cost = t5 x + t6 y [-].
    pair_index : numpy.ndarray
        (pairs, 2) limit pairs, :data:`optim.design.search_panel.PAIRS` [-].
    objective : {"energy", "tjt", "cost"}
        What is optimised first [-].
    tolerance : float
        Relative tolerance of a vertex on a limit line [-].

    Returns
    -------
    tuple of numpy.ndarray
        (pick [-]: index into ``pair_index``, -1 where no vertex is feasible; battery mass x [kg];
        area y [m^2]; x and y NaN where pick is -1).
    """
    rows = a.shape[1]
    pick = np.full(rows, -1, dtype=np.int64)
    x = np.full(rows, np.nan)
    y = np.full(rows, np.nan)
    if rows:
        _best_vertices(np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float),
                       np.ascontiguousarray(c, dtype=float), np.ascontiguousarray(terms, dtype=float),
                       np.ascontiguousarray(pair_index[:, 0]), np.ascontiguousarray(pair_index[:, 1]),
                       OBJECTIVES.index(objective), float(tolerance), pick, x, y)
    return pick, x, y
