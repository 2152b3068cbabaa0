"""Fronts of many groups of rows in one call: the Pareto front of every scenario of a sweep's chunk.

:func:`grouped_nondominated_mask` is :func:`optim.design.pareto.nondominated_mask` of every group
of consecutive rows (the tests check it row by row on the bundled chunk and on random sets): the
checks, the sign of each objective and the NaN rows are handled once for all groups, and each
group goes straight to the front sweep of its size, instead of a full call per group.
"""

from __future__ import annotations

import numpy as np

from optim.design.pareto import _PREFILTER_MIN_ROWS, _front_positions, _signs, nondominated_mask

__all__ = ["grouped_nondominated_mask"]


def grouped_nondominated_mask(objectives, starts, sense=None, *, keep_duplicates=True):
    """:func:`optim.design.pareto.nondominated_mask` of every group of consecutive rows.

    Parameters
    ----------
    objectives : array_like, shape (N, k)
        One row per point, one column per objective, converted to float64 [-].
    starts : array_like of int
        First row of every group, ascending, the first 0; a group ends where the next starts [-].
    sense : sequence of str, optional
        ``"min"`` or ``"max"`` per column; all ``"min"`` when omitted [-].
    keep_duplicates : bool, optional
        As :func:`optim.design.pareto.nondominated_mask` [-].

    Returns
    -------
    numpy.ndarray of bool, shape (N,)
        ``True`` for the rows on the front of their group [-].

    Raises
    ------
    ValueError
        If ``objectives`` is not two-dimensional with at least one column, ``starts`` is not
        ascending from 0, or ``sense`` is malformed.
    """
    values = np.asarray(objectives, dtype=np.float64)
    if values.ndim != 2 or values.shape[1] == 0:
        raise ValueError(f"objectives: got shape {values.shape}, allowed: (N, k) with k >= 1 objectives")
    n_rows, n_objectives = values.shape
    signs = _signs(sense, n_objectives)
    bounds = np.append(np.asarray(starts, dtype=np.intp), n_rows)
    if len(bounds) < 2 or bounds[0] != 0 or (np.diff(bounds) < 0).any():
        raise ValueError(f"starts: got {list(bounds[:-1])[:5]}..., allowed: ascending first rows of the groups from 0")
    mask = np.zeros(n_rows, dtype=bool)
    nan = np.isnan(values[:, 0])
    for column in range(1, n_objectives):
        nan |= np.isnan(values[:, column])
    some_nan = bool(nan.any())
    signed = values * signs
    for low, high in zip(bounds[:-1].tolist(), bounds[1:].tolist()):
        if high - low >= _PREFILTER_MIN_ROWS and n_objectives >= 2:  # large: with the exact pre-filter
            mask[low:high] = nondominated_mask(values[low:high], sense, keep_duplicates=keep_duplicates)
        elif some_nan:
            index = np.flatnonzero(~nan[low:high]) + low
            if len(index):
                mask[index[_front_positions(signed[index], keep_duplicates)]] = True
        elif high > low:
            mask[_front_positions(signed[low:high], keep_duplicates) + low] = True
    return mask
