"""Non-dominated sets (Pareto fronts) of design sweeps.

Definitions
-----------
Every objective is either minimised (``"min"``) or maximised (``"max"``). Writing each point in
minimisation form (maximised columns negated), a point ``p`` *dominates* a point ``q`` when ``p``
is no worse than ``q`` in every objective and strictly better in at least one::

    p <= q  in every column   and   p < q  in at least one column.

A point is *non-dominated* (on the front) when no other point of the set dominates it. Dominance
is a strict partial order, so every dominated point is dominated by some point of the front.

Ties, duplicates and NaN
------------------------
- Ties in some objectives are handled exactly: two points equal in the first objective are
  compared on the others, and a point is dominated by an equal-in-one, better-in-another point.
- Exact duplicates (equal in every objective) do not dominate each other. When one copy is on the
  front, all copies are (``keep_duplicates=True``) or only the copy with the smallest row index
  is (``keep_duplicates=False``).
- A row with a NaN in any objective is never on the front and never dominates another row: it is
  treated as absent. ``+inf`` and ``-inf`` are ordinary values (worst and best).

Algorithms and complexity
-------------------------
With ``N`` points, ``k`` objectives and ``F`` points on the front:

- ``k = 1``: the minimum, ``O(N)``.
- ``k = 2``: sort by the first objective and sweep the running minimum of the second, ``O(N log
  N)`` [1]_. Points with equal first objective form a group; a group's best second objective
  must beat every earlier group strictly, and only the group's points attaining it survive.
- ``k = 3``: the dimension sweep of Kung, Luccio and Preparata [1]_, ``O(N log N)``: points in
  lexicographic order, the non-dominated projections on the last two objectives of all points
  with a strictly smaller first objective kept as a staircase in sorted lists (binary search,
  each point inserted and removed at most once). Points with an equal first objective are
  compared among themselves on the last two objectives before the group joins the staircase.
- ``k > 3``: lexicographic order and a block-vectorised comparison of each block of points with
  the front found so far and with itself, ``O(N F k)`` time and bounded memory.

For ``k >= 2`` and large ``N`` an exact pre-filter runs first. A pivot is a row chosen from a
strided sample (the candidates minimise weighted sums of per-column ranks; the one dominating
most sample rows is taken). Every row strictly worse than the pivot in *every* objective is
dominated by a real row and is discarded in one vectorised pass, ``O(N k)``; rows equal to the
pivot in some objective are kept, so no front row or duplicate of one is ever discarded. For
``k = 2`` a pass may instead test each row against a staircase of pivots (the sample's front),
binned on the first objective so that each row meets one pivot, again by strict comparison with
a real row. The cheaper pass, by an estimate on the sample, repeats on the survivors while it
saves work. On uniform random data only a few thousand of ``10**7`` rows survive to be sorted.

Fronts combine as a reduction, ``front(A | B) = front(front(A) | front(B))``, which
:func:`merge_fronts` applies to chunked sweeps.

References
----------
.. [1] H. T. Kung, F. Luccio, F. P. Preparata, "On finding the maxima of a set of vectors",
   J. ACM 22(4) (1975) 469-476, :doi:`10.1145/321906.321910`.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right

import numpy as np

__all__ = ["merge_fronts", "nondominated_mask", "pareto_front"]

# Below this many rows the pre-filter is not worth its passes.
_PREFILTER_MIN_ROWS = 20_000
#: Rows from which the 3-objective sweep is run compiled even when numba is not yet loaded [-].
COMPILED_FROM = 2_000_000
# Rows in the strided sample used to choose pivots.
_SAMPLE_ROWS = 8192
_PREFILTER_MAX_PASSES = 12
# Relative costs per row of a one-pivot pass, of a staircase pass and of sorting a survivor.
_COST_PIVOT_PASS = 1.0
_COST_STAIRCASE_PASS = 5.0
_COST_SURVIVOR = 40.0
# A pass must save at least this share of the cost of sorting every current row.
_PREFILTER_MIN_SAVING = 0.05
# Rows per chunk of a pre-filter pass (keeps temporaries in cache).
_CHUNK_ROWS = 1 << 17
# Rows from which a pass is split over two threads.
_THREAD_MIN_ROWS = 1 << 21
# Bound on the boolean temporaries of the k > 3 comparison [elements].
_BLOCK_ELEMENTS = 1 << 21


def _signs(sense, n_objectives):
    """+1 for a minimised column, -1 for a maximised one."""
    if sense is None:
        return np.ones(n_objectives)
    if isinstance(sense, str):
        sense = [sense]
    sense = list(sense)
    if len(sense) != n_objectives:
        raise ValueError(
            f"sense: got {len(sense)} entries for {n_objectives} objectives, allowed: one per column"
        )
    signs = np.empty(n_objectives)
    for column, value in enumerate(sense):
        if value == "min":
            signs[column] = 1.0
        elif value == "max":
            signs[column] = -1.0
        else:
            raise ValueError(f"sense[{column}]: got {value!r}, allowed: 'min' or 'max'")
    return signs


def _chunked(survivors_of_chunk, n_rows):
    """Concatenate ``survivors_of_chunk(start, stop)`` over chunks, on two threads when large."""

    def run(low, high):
        parts = [
            survivors_of_chunk(start, min(start + _CHUNK_ROWS, high))
            for start in range(low, high, _CHUNK_ROWS)
        ]
        return np.concatenate(parts) if parts else np.empty(0, dtype=np.intp)

    if n_rows < _THREAD_MIN_ROWS or _cpu_count() < 2:
        return run(0, n_rows)
    from concurrent.futures import ThreadPoolExecutor

    middle = (n_rows // 2 // _CHUNK_ROWS) * _CHUNK_ROWS
    with ThreadPoolExecutor(max_workers=2) as pool:
        upper = pool.submit(run, middle, n_rows)
        lower = run(0, middle)
        return np.concatenate([lower, upper.result()])


def _cpu_count():
    """CPUs this process may run on."""
    import os

    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _survivors_of_pivot(values, pivot, signs):
    """Ascending rows of ``values`` not strictly worse than the row ``pivot`` in every column."""
    n_objectives = values.shape[1]
    compares = [np.less_equal if sign > 0 else np.greater_equal for sign in signs]

    def survivors_of_chunk(start, stop):
        keep = compares[0](values[start:stop, 0], pivot[0])
        for column in range(1, n_objectives):
            keep |= compares[column](values[start:stop, column], pivot[column])
        rows = np.flatnonzero(keep)
        rows += start
        return rows

    return _chunked(survivors_of_chunk, len(values))


def _staircase_tables(front):
    """Bin layout and per-bin dominating points of a 2-D minimisation staircase.

    ``front`` holds non-dominated points sorted by the first column. Returns ``None`` when the
    staircase cannot be binned (fewer than two distinct finite first values).
    """
    front = front[np.isfinite(front).all(axis=1)]
    if len(front) < 2 or not front[-1, 0] > front[0, 0]:
        return None
    n_bins = min(4 * len(front), 1 << 14)
    origin = front[0, 0]
    width = (front[-1, 0] - origin) / (n_bins - 1)
    if not (np.isfinite(width) and width > 0 and np.isfinite(1.0 / width)):
        return None
    edges = origin + np.arange(n_bins) * width
    # The point with the largest first value not above the bin's left edge has the smallest
    # second value among the points to the left of the bin.
    owner = np.searchsorted(front[:, 0], edges, side="right") - 1
    owner = np.maximum(owner, 0)
    return origin, 1.0 / width, n_bins, front[owner, 0].copy(), front[owner, 1].copy()


def _survivors_of_staircase(values, tables, signs):
    """Ascending rows of 2-D ``values`` not strictly worse in both columns than a staircase point.

    Each row is tested against the point of its bin; the test is a strict comparison with a real
    point, so the rounding of the bin index only affects how many rows are removed.
    """
    origin, scale, n_bins, bin_x, bin_y = tables
    sign_x, sign_y = signs
    bin_x = bin_x * sign_x
    bin_y = bin_y * sign_y
    origin = origin * sign_x
    scale = scale * sign_x
    worse_x = np.greater if sign_x > 0 else np.less
    worse_y = np.greater if sign_y > 0 else np.less
    last_bin = float(n_bins - 1)

    def survivors_of_chunk(start, stop):
        x = values[start:stop, 0]
        y = values[start:stop, 1]
        with np.errstate(over="ignore", invalid="ignore"):
            position = x - origin
            position *= scale
        np.fmax(position, 0.0, out=position)
        np.fmin(position, last_bin, out=position)
        bins = position.astype(np.intp)
        dominated = worse_x(x, bin_x[bins])
        dominated &= worse_y(y, bin_y[bins])
        rows = np.flatnonzero(~dominated)
        rows += start
        return rows

    return _chunked(survivors_of_chunk, len(values))


def _rank_candidates(sample):
    """Rows of a minimisation sample minimising weighted sums of per-column ranks."""
    n_sample, n_objectives = sample.shape
    ranks = np.empty(sample.shape)
    positions = np.arange(n_sample, dtype=float)
    for column in range(n_objectives):
        ranks[np.argsort(sample[:, column]), column] = positions
    weights = [np.ones(n_objectives)]
    for column in range(n_objectives):
        for factor in (0.25, 0.5, 2.0, 4.0):
            weight = np.ones(n_objectives)
            weight[column] = factor
            weights.append(weight)
    scores = ranks @ np.array(weights).T
    return sample[np.unique(np.argmin(scores, axis=0))]


def _strictly_dominated_share(candidates, sample):
    """For each candidate row, the share of sample rows strictly worse in every column."""
    counts = (sample[None, :, :] > candidates[:, None, :]).all(axis=2).sum(axis=1)
    return counts / len(sample)


def _prefilter_pass(current, signs):
    """Survivors (ascending rows) of the cheapest worthwhile pass over ``current``, or ``None``."""
    n_rows, n_objectives = current.shape
    step = max(1, n_rows // _SAMPLE_ROWS)
    sample = current[::step] * signs
    sample = sample[~np.isnan(sample).any(axis=1)]
    if len(sample) == 0:
        return None
    tables = None
    if n_objectives == 2:
        front = sample[_front_2d(sample[:, 0].copy(), sample[:, 1].copy(), True)]
        front = front[np.argsort(front[:, 0], kind="stable")]
        chosen = np.unique(np.linspace(0, len(front) - 1, min(len(front), 64)).astype(np.intp))
        candidates = front[chosen]
        tables = _staircase_tables(front)
    else:
        candidates = _rank_candidates(sample)
    shares = _strictly_dominated_share(candidates, sample)
    best = int(np.argmax(shares))
    cost_pivot = _COST_PIVOT_PASS + _COST_SURVIVOR * (1.0 - shares[best])
    cost_staircase = np.inf
    if tables is not None:
        kept = len(_survivors_of_staircase(sample, tables, np.ones(2)))
        cost_staircase = _COST_STAIRCASE_PASS + _COST_SURVIVOR * kept / len(sample)
    if min(cost_pivot, cost_staircase) > _COST_SURVIVOR * (1.0 - _PREFILTER_MIN_SAVING):
        return None
    if cost_staircase < cost_pivot:
        return _survivors_of_staircase(current, tables, signs)
    return _survivors_of_pivot(current, candidates[best] * signs, signs)


def _prefilter(values, signs):
    """Indices (ascending) of the rows that may be on the front; NaN rows excluded."""
    index = None
    current = values
    for _ in range(_PREFILTER_MAX_PASSES):
        if len(current) < _PREFILTER_MIN_ROWS:
            break
        survivors = _prefilter_pass(current, signs)
        if survivors is None:
            break
        index = survivors if index is None else index[survivors]
        current = values[index]
    if index is None:
        index = np.arange(len(values))
    finite = ~np.isnan(current).any(axis=1)
    if not finite.all():
        index = index[finite]
    return index


def _front_1d(values, keep_duplicates):
    """Positions of the minima of a NaN-free column."""
    positions = np.flatnonzero(values == values.min())
    return positions if keep_duplicates else positions[:1]


def _front_2d(x, y, keep_duplicates):
    """Positions (ascending) of the non-dominated points of NaN-free minimisation columns."""
    n_rows = len(x)
    order = np.argsort(x)
    xs = x[order]
    ys = y[order]
    new_group = np.empty(n_rows, dtype=bool)
    new_group[0] = True
    np.not_equal(xs[1:], xs[:-1], out=new_group[1:])
    if new_group.all():
        running = np.minimum.accumulate(ys)
        on_front = np.empty(n_rows, dtype=bool)
        on_front[0] = True
        np.less(ys[1:], running[:-1], out=on_front[1:])
        return np.sort(order[on_front])
    starts = np.flatnonzero(new_group)
    group_min = np.minimum.reduceat(ys, starts)
    running = np.minimum.accumulate(group_min)
    group_ok = np.empty(len(starts), dtype=bool)
    group_ok[0] = True
    np.less(group_min[1:], running[:-1], out=group_ok[1:])
    group_id = np.cumsum(new_group) - 1
    on_front = group_ok[group_id] & (ys == group_min[group_id])
    positions = np.flatnonzero(on_front)
    if keep_duplicates:
        return np.sort(order[positions])
    # All front points of one group are copies of each other: keep the smallest row.
    groups = group_id[positions]
    first = np.empty(len(positions), dtype=bool)
    first[:1] = True
    np.not_equal(groups[1:], groups[:-1], out=first[1:])
    return np.sort(np.minimum.reduceat(order[positions], np.flatnonzero(first)))


def _compiled_front(rows):
    """Whether the compiled sweep (:mod:`optim.design.pareto_loops`) runs: numba is loaded
    already, or ``rows`` [-] are enough to repay loading it (about 0.5 s)."""
    import sys

    return "numba" in sys.modules or rows >= COMPILED_FROM


def _front_3d(values, keep_duplicates):
    """Positions (ascending) of the non-dominated points of NaN-free 3-column minimisation data."""
    x, y, z = values[:, 0], values[:, 1], values[:, 2]
    order = np.lexsort((z, y, x))
    if _compiled_front(len(order)):
        from optim.design.pareto_loops import front_3d_sorted

        return np.sort(order[front_3d_sorted(x[order], y[order], z[order], keep_duplicates)])
    xs = x[order].tolist()
    ys = y[order].tolist()
    zs = z[order].tolist()
    n_rows = len(xs)
    stair_y: list[float] = []  # strictly increasing
    stair_z: list[float] = []  # strictly decreasing
    on_front = []
    start = 0
    while start < n_rows:
        x_group = xs[start]
        stop = start + 1
        while stop < n_rows and xs[stop] == x_group:
            stop += 1
        group_front = []
        run_min = 0.0
        prev_y = prev_z = None
        prev_status = False
        for position in range(start, stop):
            y_value = ys[position]
            z_value = zs[position]
            if y_value == prev_y and z_value == prev_z:
                if prev_status and keep_duplicates:
                    on_front.append(position)
                continue
            if position == start or z_value < run_min:
                run_min = z_value
                cut = bisect_right(stair_y, y_value)
                status = not (cut and stair_z[cut - 1] <= z_value)
            else:
                status = False
            if status:
                on_front.append(position)
                group_front.append(position)
            prev_y, prev_z, prev_status = y_value, z_value, status
        for position in group_front:
            y_value = ys[position]
            z_value = zs[position]
            low = bisect_left(stair_y, y_value)
            high = low
            length = len(stair_y)
            while high < length and stair_z[high] >= z_value:
                high += 1
            stair_y[low:high] = [y_value]
            stair_z[low:high] = [z_value]
        start = stop
    return np.sort(order[np.array(on_front, dtype=np.intp)])


def _dominated_by_any(dominators, points):
    """For each row of ``points``, whether some row of ``dominators`` dominates it."""
    result = np.zeros(len(points), dtype=bool)
    if len(dominators) == 0 or len(points) == 0:
        return result
    n_objectives = points.shape[1]
    rows = max(1, _BLOCK_ELEMENTS // (len(points) * n_objectives))
    for start in range(0, len(dominators), rows):
        block = dominators[start : start + rows, None, :]
        no_worse = (block <= points[None, :, :]).all(axis=2)
        better = (block < points[None, :, :]).any(axis=2)
        result |= (no_worse & better).any(axis=0)
    return result


def _front_blocks(values, keep_duplicates, block_rows=256):
    """Positions (ascending) of the non-dominated points of NaN-free minimisation data, any k."""
    order = np.lexsort(values.T[::-1])
    ordered = values[order]
    front_parts = []
    front_values = np.empty((0, values.shape[1]))
    for start in range(0, len(ordered), block_rows):
        block = ordered[start : start + block_rows]
        alive = ~_dominated_by_any(front_values, block)
        block_alive = block[alive]
        alive_inside = ~_dominated_by_any(block_alive, block_alive)
        kept = np.flatnonzero(alive)[alive_inside] + start
        front_parts.append(kept)
        front_values = np.concatenate([front_values, ordered[kept]])
    positions = np.concatenate(front_parts)
    if not keep_duplicates and len(positions) > 1:
        rows = ordered[positions]
        copy = np.zeros(len(positions), dtype=bool)
        copy[1:] = (rows[1:] == rows[:-1]).all(axis=1)
        positions = positions[~copy]
    return np.sort(order[positions])


def nondominated_mask(objectives, sense=None, *, keep_duplicates=True):
    """Mark the points of a set that no other point dominates.

    Parameters
    ----------
    objectives : array_like, shape (N, k)
        One row per point, one column per objective, converted to float64 [-].
    sense : sequence of str, optional
        ``"min"`` or ``"max"`` per column; all ``"min"`` when omitted [-].
    keep_duplicates : bool, optional
        Keep every copy of a non-dominated point (``True``) or only the copy with the smallest row
        index (``False``) [-].

    Returns
    -------
    numpy.ndarray of bool, shape (N,)
        ``True`` for the rows on the front (rows with a NaN objective are ``False``) [-].

    Raises
    ------
    ValueError
        If ``objectives`` is not two-dimensional with at least one column, or ``sense`` is
        malformed.

    Notes
    -----
    ``O(N log N)`` for ``k <= 3``, ``O(N F k)`` for ``k > 3`` with ``F`` front points; see the
    module documentation for the tie, duplicate and NaN rules.
    """
    values = np.asarray(objectives, dtype=np.float64)
    if values.ndim != 2 or values.shape[1] == 0:
        raise ValueError(
            f"objectives: got shape {values.shape}, allowed: (N, k) with k >= 1 objectives"
        )
    n_rows, n_objectives = values.shape
    signs = _signs(sense, n_objectives)
    mask = np.zeros(n_rows, dtype=bool)
    if n_rows == 0:
        return mask
    if n_rows >= _PREFILTER_MIN_ROWS and n_objectives >= 2:
        index = _prefilter(values, signs)
    else:
        index = np.flatnonzero(~np.isnan(values).any(axis=1))
    if len(index) == 0:
        return mask
    mask[index[_front_positions(values[index] * signs, keep_duplicates)]] = True
    return mask


def _front_positions(candidates, keep_duplicates):
    """Positions (ascending) of the non-dominated rows of NaN-free minimisation data (N >= 1, k >= 1)."""
    n_objectives = candidates.shape[1]
    if n_objectives == 1:
        return _front_1d(candidates[:, 0], keep_duplicates)
    if n_objectives == 2:
        return _front_2d(np.ascontiguousarray(candidates[:, 0]), np.ascontiguousarray(candidates[:, 1]),
                         keep_duplicates)
    if n_objectives == 3:
        return _front_3d(candidates, keep_duplicates)
    return _front_blocks(candidates, keep_duplicates)


def _objective_columns(objectives):
    """Column names and senses of an objectives mapping, checked."""
    if not objectives:
        raise ValueError("objectives: got an empty mapping, allowed: {column: 'min' or 'max'}")
    columns = list(objectives)
    senses = [objectives[column] for column in columns]
    _signs(senses, len(columns))
    return columns, senses


def pareto_front(frame, objectives, *, keep_duplicates=True):
    """Rows of a table that lie on the front of the given objectives.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per design [-].
    objectives : dict of str to str
        Column name to ``"min"`` or ``"max"``, e.g. ``{"tjt_h": "min", "cost_usd": "min"}``; the
        order of the keys is the sort order of the result [-].
    keep_duplicates : bool, optional
        Keep every row of a non-dominated objective vector, or only the first by position [-].

    Returns
    -------
    pandas.DataFrame
        The front rows with their original index, sorted best first by the first objective, then
        by the others (ascending for ``"min"``, descending for ``"max"``; stable) [-].

    Raises
    ------
    KeyError
        If an objective column is missing.
    ValueError
        If ``objectives`` is empty or a sense is not ``"min"``/``"max"``.
    """
    columns, senses = _objective_columns(objectives)
    missing = [column for column in columns if column not in frame.columns]
    if missing:
        raise KeyError(f"objectives: columns {missing} not in the table")
    values = frame[columns].to_numpy(dtype=np.float64)
    mask = nondominated_mask(values, senses, keep_duplicates=keep_duplicates)
    front = frame[mask]
    return front.sort_values(
        by=columns, ascending=[sense == "min" for sense in senses], kind="mergesort"
    )


def merge_fronts(fronts, objectives, *, key=None, keep_duplicates=True):
    """Front of the union of several fronts (or of any tables of the same columns).

    Since ``front(A | B) = front(front(A) | front(B))``, fronts of the chunks of a sweep merge into
    the front of the whole sweep, in any grouping.

    Parameters
    ----------
    fronts : iterable of pandas.DataFrame
        Tables with the objective columns (and ``key`` when given) [-].
    objectives : dict of str to str
        Column name to ``"min"`` or ``"max"`` [-].
    key : str, optional
        Column that breaks ties between rows with equal objectives, e.g. ``"design_id"``; without
        it, ties are broken by the index values [-].
    keep_duplicates : bool, optional
        Keep every row of a non-dominated objective vector, or only the first in the result
        order (smallest ``key``, else smallest index value) [-].

    Returns
    -------
    pandas.DataFrame
        The front rows with their original index, sorted best first by each objective in turn, then
        by ``key`` (or the index) ascending; the result does not depend on the order of ``fronts``
        nor on the row order within them whenever the tie-breaker (``key``, else the index) is
        unique among rows with equal objectives [-].

    Raises
    ------
    KeyError
        If an objective column or ``key`` is missing.
    ValueError
        If ``objectives`` is empty, a sense is malformed, or ``fronts`` is empty.
    """
    import pandas as pd

    columns, senses = _objective_columns(objectives)
    fronts = list(fronts)
    if not fronts:
        raise ValueError("fronts: got none, allowed: one or more tables")
    union = pd.concat(fronts)
    needed = columns + ([key] if key is not None else [])
    missing = [column for column in needed if column not in union.columns]
    if missing:
        raise KeyError(f"merge_fronts: columns {missing} not in the tables")
    ascending = [sense == "min" for sense in senses]
    union = union.sort_index(kind="mergesort")
    if key is not None:
        union = union.sort_values(by=key, kind="mergesort")
    for column, up in zip(reversed(columns), reversed(ascending)):
        union = union.sort_values(by=column, ascending=up, kind="mergesort", na_position="last")
    values = union[columns].to_numpy(dtype=np.float64)
    mask = nondominated_mask(values, senses, keep_duplicates=keep_duplicates)
    return union[mask]
