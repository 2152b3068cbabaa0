"""The vertex enumeration of :func:`optim.design.search_panel.panel_optimum`, as one compiled loop.

Every design row has a convex polygon of feasible (battery mass x, panel area y) cut out by the
limit lines a x + b y <= c of :func:`optim.design.search_panel._half_planes`; its optimum sits at
a vertex. :func:`best_vertices` visits the rows one by one: every pair of limit lines of
:data:`~optim.design.search_panel.PAIRS` is intersected, each intersection is checked against every limit with the vertex
tolerance, and the best feasible vertex by the search's lexicographic order (objective, then TJT,
cost, E_A2G, ties within 1e-12 relative) is kept, the first pair in that order among equals.
Rows whose bounds prove that no vertex can pass the checks (:func:`_empty_rows`, one pass over
all rows; with a stock battery most rows without a feasible vertex) are not enumerated.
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
def _keys(terms, r, x, y, objective):  # pragma: no cover
    """(first, second, third) key of the vertex (x, y) of row r, non-finite as inf."""
    energy = terms[0, r] * x + terms[1, r] * y + terms[2, r]
    tjt = terms[3, r] * x / (terms[4, r] * y)
    cost = terms[5, r] * x + terms[6, r] * y
    if objective == 0:
        k0, k1, k2 = -energy, tjt, cost
    elif objective == 1:
        k0, k1, k2 = tjt, cost, -energy
    else:
        k0, k1, k2 = cost, tjt, -energy
    return (k0 if np.isfinite(k0) else np.inf, k1 if np.isfinite(k1) else np.inf,
            k2 if np.isfinite(k2) else np.inf)


@numba.njit(cache=True, nogil=True)
def _within(key, best):  # pragma: no cover
    """Whether ``key`` ties with or beats ``best`` (1e-12 relative) [-]."""
    return key <= best + 1e-12 * max(1.0, abs(best))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _empty_rows(a, b, c, tolerance):  # pragma: no cover
    """Whether each row provably has no vertex that passes every limit check [-].

    A vertex that passes the check of a bound x <= c (a = 1, b = 0; likewise x >= -c, y <= c,
    y >= -c) lies within c + 3 tol |c| of it, so the bounds give a box around every feasible
    vertex (rows without all four bounds are not decided here). A vertex in that box that passes
    the check of another limit a x + b y <= c has a x + b y <= c + 2 tol s, s = |a| max|x| +
    |b| max|y| + |c| over the box (the check's own tolerance, and its rounding far below tol s).
    So a limit whose smallest a x + b y over the box exceeds c + 2 tol s cuts every vertex off;
    and each limit with b != 0 bounds y over the box's x range: y <= (c + 2 tol s - min a x) / b
    for b > 0, y >= the same for b < 0, taken here with 3 tol s (the rounding of the ratio, a few
    ulp of 3 s / |b|, within the extra tol s / |b|). Bounds on y that cross, or a largest y not
    above 0 (every vertex has y > 0), leave nothing. The loops run over the rows of one limit at
    a time, without branches.
    """
    limits, rows = a.shape
    inf = np.inf
    x_lo, x_hi = np.full(rows, -inf), np.full(rows, inf)
    y_lo, y_hi = np.full(rows, -inf), np.full(rows, inf)
    for k in range(limits):
        ak_row, bk_row, ck_row = a[k], b[k], c[k]
        for r in range(rows):
            ak, bk, ck = ak_row[r], bk_row[r], ck_row[r]
            finite = np.isfinite(ck)
            slack = 4.0 * tolerance * abs(ck)
            above, below = ck + slack, -ck - slack
            xh, xl, yh, yl = x_hi[r], x_lo[r], y_hi[r], y_lo[r]
            x_hi[r] = above if (finite & (bk == 0.0) & (ak == 1.0) & (above < xh)) else xh
            x_lo[r] = below if (finite & (bk == 0.0) & (ak == -1.0) & (below > xl)) else xl
            y_hi[r] = above if (finite & (ak == 0.0) & (bk == 1.0) & (above < yh)) else yh
            y_lo[r] = below if (finite & (ak == 0.0) & (bk == -1.0) & (below > yl)) else yl
    x_abs = np.maximum(np.abs(x_lo), np.abs(x_hi))
    y_abs = np.maximum(np.abs(y_lo), np.abs(y_hi))
    y_least, y_most = y_lo.copy(), y_hi.copy()  # bounds on y of every vertex that passes all checks
    cut = np.zeros(rows, dtype=np.bool_)
    for k in range(limits):
        ak_row, bk_row, ck_row = a[k], b[k], c[k]
        for r in range(rows):
            ak, bk, ck = ak_row[r], bk_row[r], ck_row[r]
            use = np.isfinite(ck) & np.isfinite(ak) & np.isfinite(bk)
            least_x = ak * x_lo[r] if ak > 0 else ak * x_hi[r]
            least = least_x + (bk * y_lo[r] if bk > 0 else bk * y_hi[r])
            size = abs(ak) * x_abs[r] + abs(bk) * y_abs[r] + abs(ck)
            cut[r] = cut[r] | (use & (least > ck + 2.0 * tolerance * size))
            bound = (ck + 3.0 * tolerance * size - least_x) / bk  # inf or NaN where b = 0: not used
            most, least_y = y_most[r], y_least[r]
            y_most[r] = bound if (use & (bk > 0) & (bound < most)) else most
            y_least[r] = bound if (use & (bk < 0) & (bound > least_y)) else least_y
    empty = np.empty(rows, dtype=np.bool_)
    for r in range(rows):
        boxed = np.isfinite(x_lo[r]) & np.isfinite(x_hi[r]) & np.isfinite(y_lo[r]) & np.isfinite(y_hi[r])
        empty[r] = boxed & (cut[r] | (y_least[r] > y_most[r]) | ~(y_most[r] > 0))
    return empty


@numba.njit(cache=True, nogil=True)
def _best_vertices(a, b, c, terms, pair_i, pair_j, check_order, mirror_k, mirror_l, skip_bits, objective, tolerance,
                   out_pick, out_x, out_y):  # pragma: no cover
    limits, rows = a.shape
    n_pairs = pair_i.shape[0]
    # the feasible vertices of the row, in pair order: pair, coordinates, keys
    found = np.empty(n_pairs, dtype=np.int64)
    xs = np.empty(n_pairs)
    ys = np.empty(n_pairs)
    keys = np.empty((3, n_pairs))
    mask = np.empty(n_pairs, dtype=np.bool_)
    # the row's limits that can cut a vertex (not c = inf with a = b = 0), in check order
    pa = np.empty(limits)
    pb = np.empty(limits)
    pc = np.empty(limits)
    pc_abs = np.empty(limits)
    inf = np.inf
    empty = _empty_rows(a, b, c, tolerance)
    for r in range(rows):
        out_pick[r] = -1
        if empty[r]:
            continue
        n_present = 0
        for k in check_order:  # the limits that cut most vertices first: the same verdict, sooner
            if not (c[k, r] == inf and a[k, r] == 0.0 and b[k, r] == 0.0):
                pa[n_present], pb[n_present], pc[n_present] = a[k, r], b[k, r], c[k, r]
                pc_abs[n_present] = abs(c[k, r]) if np.isfinite(c[k, r]) else 0.0
                n_present += 1
        mirrored = 0  # bit m: limit line mirror_l[m] is line mirror_k[m] negated in this row
        for m in range(mirror_k.shape[0]):
            k, l = mirror_k[m], mirror_l[m]
            if a[l, r] == -a[k, r] and b[l, r] == -b[k, r] and c[l, r] == -c[k, r]:
                mirrored |= 1 << m
        best = inf  # the best first key among the feasible vertices so far
        n_found = 0
        for v in range(n_pairs):
            if skip_bits[v] & mirrored:
                continue  # the same vertex as an earlier pair's, to the bit: never the first among equals
            i, j = pair_i[v], pair_j[v]
            ci, cj = c[i, r], c[j, r]
            if not (np.isfinite(ci) and np.isfinite(cj)):
                continue
            ai, bi, aj, bj = a[i, r], b[i, r], a[j, r], b[j, r]
            det = ai * bj - aj * bi
            scale = abs(ai * bj) + abs(aj * bi)
            if not abs(det) > 1e-14 * scale:
                continue
            y = (ai * cj - aj * ci) / det
            if not y > 0:
                continue
            x = (ci * bj - cj * bi) / det
            if best < inf and not _within(_keys(terms, r, x, y, objective)[0], best):
                continue  # worse than a feasible vertex beyond the tie tolerance: never picked
            feasible = True
            for k in range(n_present):
                ax = pa[k] * x
                by = pb[k] * y
                if not (pc[k] - (ax + by) >= -(tolerance * (abs(ax) + abs(by) + pc_abs[k]))):
                    feasible = False
                    break
            if not feasible:
                continue
            found[n_found], xs[n_found], ys[n_found] = v, x, y
            keys[0, n_found], keys[1, n_found], keys[2, n_found] = _keys(terms, r, x, y, objective)
            mask[n_found] = True
            best = min(best, keys[0, n_found])
            n_found += 1
        if n_found == 0:
            continue
        # the search's lexicographic order over the feasible vertices: the best first key, then
        # among those within the tolerance the best second key, then the third
        for level in range(3):
            best = inf
            for f in range(n_found):
                if mask[f] and keys[level, f] < best:
                    best = keys[level, f]
            for f in range(n_found):
                if mask[f] and not _within(keys[level, f], best):
                    mask[f] = False
        for f in range(n_found):
            if mask[f]:
                out_pick[r] = found[f]
                out_x[r], out_y[r] = xs[f], ys[f]
                break


def best_vertices(a, b, c, terms, pair_index, objective, tolerance, check_order=None):
    """The best feasible vertex of every row's polygon.

    Parameters
    ----------
    a, b, c : numpy.ndarray
        (limits, rows) coefficients of the limits a x + b y <= c (c = inf: no such limit), in the
        units of each limit [-, -, -].
    terms : numpy.ndarray
        (7, rows): E_A2G = t0 x + t1 y + t2, TJT = t3 x / (t4 y), cost = t5 x + t6 y [-].
    pair_index : numpy.ndarray
        (pairs, 2) limit pairs, :data:`optim.design.search_panel.PAIRS` [-].
    objective : {"energy", "tjt", "cost"}
        What is optimised first [-].
    tolerance : float
        Relative tolerance of a vertex on a limit line [-].
    check_order : numpy.ndarray of int, optional
        The limits in the order they are checked at a vertex (those that cut most vertices first;
        any order gives the same verdict), their column order by default [-].

    Returns
    -------
    tuple of numpy.ndarray
        (pick, battery mass x, area y), where pick is an index into ``pair_index``, -1 where no
        vertex is feasible, and x and y are NaN where pick is -1 [-], [kg], [m^2].
    """
    rows = a.shape[1]
    pick = np.full(rows, -1, dtype=np.int64)
    x = np.full(rows, np.nan)
    y = np.full(rows, np.nan)
    if rows:
        mirror_k, mirror_l, skip_bits = _mirrors(a.shape[0], pair_index)
        _best_vertices(np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float),
                       np.ascontiguousarray(c, dtype=float), np.ascontiguousarray(terms, dtype=float),
                       np.ascontiguousarray(pair_index[:, 0]), np.ascontiguousarray(pair_index[:, 1]),
                       np.arange(a.shape[0]) if check_order is None else np.asarray(check_order, dtype=np.int64),
                       mirror_k, mirror_l, skip_bits, OBJECTIVES.index(objective), float(tolerance), pick, x, y)
    return pick, x, y


def _mirrors(limits, pair_index):
    """The limit pairs (k, l) that are not vertex pairs (parallel lines) and, for each vertex pair,
    the bits of those under which it is skipped [-].

    Where line l is line k negated (a, b and c each of opposite sign, as the battery bounds of a
    stock battery), the vertex of l with a line j is that of k with j to the bit (the negations are
    exact, so the determinant and both numerators change sign together): the pair with l is
    skipped when the pair with k comes earlier, which the search would pick first among equals.
    """
    index = {(int(i), int(j)): v for v, (i, j) in enumerate(pair_index)}
    mirrors = [(k, l) for k in range(limits) for l in range(k + 1, limits) if (k, l) not in index][:63]
    skip_bits = np.zeros(len(pair_index), dtype=np.int64)
    for m, (k, l) in enumerate(mirrors):
        for v, (i, j) in enumerate(pair_index):
            if l in (i, j):
                other = int(j if i == l else i)
                twin = index.get((min(k, other), max(k, other)))
                if twin is not None and twin < v:
                    skip_bits[v] |= 1 << m
    return (np.array([k for k, _ in mirrors], dtype=np.int64), np.array([l for _, l in mirrors], dtype=np.int64),
            skip_bits)
