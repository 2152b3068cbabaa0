"""One chunk of a ``kernel = "search"`` sweep, all its scenarios solved at once.

The scenarios of a chunk differ only in the grid's values, so their discrete designs are one flat
set of rows for :func:`optim.design.search_batch.evaluate_chunk` (the battery optimum and the exact
panel area vectorised over the whole chunk), and the chunk's table is built column by column
(:func:`chunk_table`, no Python loop over designs) with the rows, ids and types that
:func:`optim.sweep.kernels.evaluate_scenario` gives scenario by scenario. Under a real sun, or when
the joint solve raises one of the toolkit's errors, the chunk is evaluated scenario by scenario, so
a failing scenario is recorded alone and the sweep goes on.
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError, OptimError
from optim.sweep.spec import catalogs, spec_message


def _per_scenario(spec, first, stop, drones, cells):
    """The chunk's designs by :func:`optim.sweep.kernels.evaluate_scenario` (pyarrow.Table) [-]."""
    import pandas as pd

    from optim.sweep import kernels

    frame = kernels._typed(pd.concat([kernels.evaluate_scenario(spec, s, drones, cells) for s in range(first, stop)],
                                     ignore_index=True))
    return kernels.SearchKernel().designs_table(frame)


def run_search_chunk(spec, chunk_index):
    """(designs as a pyarrow.Table of :func:`optim.sweep.kernels._schema`, local fronts as a pandas.DataFrame)
    of chunk ``chunk_index`` of the sweep ``spec`` [-]."""
    from optim.design import search_batch

    drones, cells = catalogs(spec)
    first, stop = spec.chunk_range(chunk_index)
    values = spec.scenario_values()[first:stop]
    scenarios = [spec.scenario(v) for v in values]
    if any(s.sun != "constant" for s in scenarios):
        table = _per_scenario(spec, first, stop, drones, cells)
    else:
        try:
            q, sol, n, outcome = search_batch.evaluate_chunk(drones, cells, scenarios)
        except OptimError:  # a solver failure: scenario by scenario, so only the failing one is marked
            table = _per_scenario(spec, first, stop, drones, cells)
        else:
            table = chunk_table(first, values, q, sol, n, outcome)
    return table, chunk_fronts(table)


def _outcome_row(outcome):
    """(status, reason) of a scenario without designs, as :func:`optim.sweep.kernels.evaluate_scenario` [-]."""
    if outcome is None:
        return "empty", "no designs"
    if isinstance(outcome, str):
        return "empty", outcome
    if isinstance(outcome, InputError):
        return "error", spec_message(outcome)
    return "failed", f"{type(outcome).__name__}: {spec_message(outcome)}"


#: Rows from which design ids are written by the compiled loops even when numba is not yet
#: loaded (loading it costs a process about 0.5 s and 100 MiB; the chain kernel names only its
#: front rows) [-].
COMPILED_IDS_FROM = 100_000


def design_ids(scenario_id, drone_id, cell_id, panel_area_cm2, hops):
    """``s<scenario:05d>-d<drone>-c<cell>-a<area:g>-n<hops>`` of every row (the area rounded to 1e-6 cm2) [-].

    The bytes are written by the compiled loops of :mod:`optim.sweep.id_bytes` (pyarrow.StringArray)
    in a process that has numba loaded or for many rows; else each distinct part is formatted by
    Python once and the parts joined by pyarrow (the same strings: tested).
    """
    import sys

    area = np.round(np.asarray(panel_area_cm2, dtype=float), 6)
    if len(area) < COMPILED_IDS_FROM and "numba" not in sys.modules:
        return _joined_ids(scenario_id, drone_id, cell_id, area, hops)
    from optim.sweep import id_bytes

    return id_bytes.design_ids(scenario_id, drone_id, cell_id, area, hops)


def _strings(values, fmt):
    """pyarrow string array of ``fmt(v)`` for every v, formatting each distinct value once [-]."""
    import pyarrow as pa

    values = np.asarray(values)
    unique, inverse = np.unique(values, return_inverse=True)
    return pa.array([fmt(u) for u in unique.tolist()], type=pa.string()).take(pa.array(inverse.ravel()))


def _joined_ids(scenario_id, drone_id, cell_id, area, hops):
    """:func:`design_ids` by Python's formatting of each distinct part and a pyarrow join [-]."""
    import pyarrow as pa
    import pyarrow.compute as pc

    if len(area) == 0:
        return pa.array([], type=pa.string())
    parts = [_strings(scenario_id, lambda v: f"s{v:05d}"), _strings(drone_id, lambda v: f"-d{v}"),
             _strings(cell_id, lambda v: f"-c{v}"), _strings(area, lambda v: f"-a{v:g}"),
             _strings(hops, lambda v: f"-n{v}")]
    return pc.binary_join_element_wise(*parts, "")


def _object_keys(values):
    """Integers equal wherever two elements of a contiguous object array are the same object, or None.

    The addresses of the elements: one object is one string, so equal addresses mean equal values
    (equal strings held by different objects only start more runs). None where numpy does not
    lend the array's buffer.
    """
    try:
        return np.frombuffer(values, dtype=np.intp)
    except (TypeError, ValueError, BufferError):
        return None


def _run_heads(key):
    """Start of every run of equal values of ``key`` (an array of at least one element) [-]."""
    change = np.empty(len(key), dtype=bool)
    change[0] = True
    np.not_equal(key[1:], key[:-1], out=change[1:])
    return np.flatnonzero(change)


def _run_decoded(head_values, heads, rows):
    """The string array of ``rows`` rows that repeats ``head_values[i]`` from ``heads[i]`` to the next head [-]."""
    import pyarrow as pa
    import pyarrow.compute as pc

    ends = np.empty(len(heads), dtype=np.int64)
    ends[:-1] = heads[1:]
    ends[-1] = rows
    return pc.run_end_decode(pa.RunEndEncodedArray.from_arrays(pa.array(ends), head_values))


def _string_array(values, key=None):
    """pyarrow string array of an object array of str, each run of equal values converted once [-].

    The string columns of a chunk (drone, binding, status, ...) change value only every few
    hundred rows, so the run heads are converted and repeated along the runs; values that change
    often are converted one by one. ``key``: integers equal wherever the values are (the drone
    id of the drone's name), compared instead of the strings; without it the runs are those of
    the same string object (:func:`_object_keys`), else of equal strings.
    """
    import pyarrow as pa

    values = np.ascontiguousarray(values, dtype=object)
    if len(values) < 2:
        return pa.array(values, type=pa.string())
    if key is None:
        key = _object_keys(values)
    heads = _run_heads(values if key is None else key)
    if len(heads) > len(values) // 8:
        return pa.array(values, type=pa.string())
    return _run_decoded(pa.array(values[heads], type=pa.string()), heads, len(values))


def _coded_strings(labels, code):
    """pyarrow string array of ``labels[code]`` (a tuple of str and integer codes) [-]."""
    import pyarrow as pa

    table = pa.array(labels, type=pa.string())
    code = np.asarray(code)
    if len(code) < 2:
        return table.take(code)
    heads = _run_heads(code)
    if len(heads) > len(code) // 8:
        return table.take(code)
    return _run_decoded(table.take(code[heads]), heads, len(code))


def _float_array(values):
    """pyarrow float64 array of a numpy array, NaN as null (``pa.array(..., from_pandas=True)``) [-].

    Without NaN the numpy buffer is used as it is; with NaN a validity bitmap is added to it.
    """
    import pyarrow as pa

    values = np.ascontiguousarray(values, dtype=np.float64)
    nan = np.isnan(values)
    nulls = int(np.count_nonzero(nan))
    if nulls == 0:
        return pa.array(values, type=pa.float64())
    valid = np.packbits(~nan, bitorder="little")
    return pa.Array.from_buffers(pa.float64(), len(values), [pa.py_buffer(valid), pa.py_buffer(values)],
                                 null_count=nulls)


def chunk_table(first, values, q, sol, n, outcome):
    """The designs of a chunk as a pyarrow.Table of :func:`optim.sweep.kernels._schema`.

    Parameters
    ----------
    first : int
        Scenario id of the chunk's first scenario [-].
    values : list of dict
        The chunk's grid points (:meth:`optim.sweep.spec.Spec.scenario_values`) [-].
    q, sol, n, outcome
        The output of :func:`optim.design.search_batch.evaluate_chunk` [-].

    Returns
    -------
    pyarrow.Table
        Per scenario its designs, or one row with status error | failed | empty [-].
    """
    import pyarrow as pa
    import pyarrow.compute as pc

    from optim.design.search import design_columns
    from optim.model import feasibility
    from optim.sweep import kernels

    schema = kernels._schema()
    n_groups = len(values)
    if q is not None and len(q["group"]) == 0:  # every scenario of the chunk rejected inside the solve
        q = None
    columns = design_columns(q, sol, n) if q is not None else None
    group = q["group"] if q is not None else np.zeros(0, dtype=np.int64)
    counts = np.bincount(group, minlength=n_groups)
    head = [kernels._scenario_columns(first + i, v) for i, v in enumerate(values)]
    per_scenario = {name: np.array([h[name] for h in head], dtype=float)
                    for name in kernels.SWEEP_COLUMNS if name not in ("scenario_id", "design_id")}
    some_missing = bool((counts == 0).any())
    if not some_missing and (len(group) < 2 or bool((group[1:] >= group[:-1]).all())):
        # every scenario has designs and the rows come scenario by scenario: the rows as they are
        rows, reorder = len(group), False
        placeholder = None
        filled = {name: np.repeat(v, counts) for name, v in per_scenario.items()}
        filled["scenario_id"] = np.repeat(np.arange(first, first + n_groups, dtype=np.int64), counts)
    else:
        missing = np.flatnonzero(counts == 0)
        order = np.argsort(np.concatenate([group, missing]), kind="stable")
        placeholder = order >= len(group)  # rows standing for a scenario without designs
        design_row = np.where(placeholder, 0, order)
        scenario = np.concatenate([group, missing])[order]
        rows, reorder = len(order), True
        filled = {name: v[scenario] for name, v in per_scenario.items()}
        filled["scenario_id"] = (first + scenario).astype(np.int64)
        text = {"status": np.full(rows, "", dtype=object), "reason": np.full(rows, "", dtype=object)}
        for j in np.flatnonzero(placeholder):
            text["status"][j], text["reason"][j] = _outcome_row(outcome[scenario[j]])
    arrays = []
    for field in schema:
        name = field.name
        if name in filled:
            arrays.append(_float_array(filled[name]) if pa.types.is_floating(field.type)
                          else pa.array(filled[name], type=field.type))
            continue
        if name == "design_id":
            if columns is None:
                ids = pa.array([""] * rows, type=pa.string())
            else:
                at = (lambda v: v[design_row]) if reorder else (lambda v: v)
                ids = design_ids(filled["scenario_id"], at(columns["drone_id"]), at(columns["cell_id"]),
                                 at(columns["panel_area_cm2"]), at(columns["hops"]))
            if some_missing:
                ids = pc.if_else(pa.array(placeholder), pa.scalar("", pa.string()), ids)
            arrays.append(ids)
            continue
        if columns is None:
            value = None
        else:
            value = columns[name][design_row] if reorder else columns[name]
        if pa.types.is_string(field.type):
            if reorder:
                out = np.full(rows, "", dtype=object) if value is None else np.asarray(value, dtype=object).copy()
                if some_missing:
                    out[placeholder] = text[name][placeholder] if name in text else ""
                arrays.append(_string_array(out))
            elif name in ("status", "reason") and "rule" in sol:  # the rule's labels, taken by its code
                labels = feasibility.CODE_STATUS if name == "status" else feasibility.CODE_REASON
                arrays.append(_coded_strings(labels, sol["rule"]))
            else:
                key = None
                # the catalog's drone ids are unique (optim.catalog); rotor entries have none
                if name == "drone" and (columns["drone_id"] >= 0).all():
                    key = columns["drone_id"]
                elif name == "model_kind":
                    key = q["kind"]
                arrays.append(_string_array(value, key))
        elif pa.types.is_boolean(field.type):
            out = (np.zeros(rows, dtype=bool) if value is None else
                   np.where(placeholder, False, value) if some_missing else np.asarray(value, dtype=bool))
            arrays.append(pa.array(out, type=pa.bool_()))
        elif pa.types.is_integer(field.type):
            out = np.zeros(rows, dtype=np.int64) if value is None else value.astype(np.int64, copy=False)
            arrays.append(pa.array(out, type=field.type, mask=placeholder if some_missing else None))
        else:
            out = (np.full(rows, np.nan) if value is None else np.where(placeholder, np.nan, value.astype(float))
                   if some_missing else value.astype(float, copy=False))
            arrays.append(_float_array(out))
    return pa.Table.from_arrays(arrays, schema=schema)


def chunk_fronts(table):
    """Per-scenario fronts (:data:`optim.sweep.kernels.FRONTS`) of a chunk's designs (pyarrow.Table).

    The same rows, order and types as :func:`optim.sweep.kernels.scenario_fronts` of the table as
    a DataFrame (tested): every scenario's front in one call per front
    (:func:`optim.design.pareto_groups.grouped_nondominated_mask`), the front rows sorted here by
    the keys of :func:`optim.sweep.kernels._sort_front` (a stable sort, as its mergesort) and only
    they converted to pandas, to the types of :func:`optim.sweep.kernels._front_typed`.

    Returns
    -------
    pandas.DataFrame
        ``front`` then the design columns [-].
    """
    import pandas as pd
    import pyarrow as pa

    from optim.design.pareto import _objective_columns
    from optim.design.pareto_groups import grouped_nondominated_mask
    from optim.sweep import kernels

    def column(name):
        return table.column(name).to_numpy(zero_copy_only=False)

    feasible = column("feasible").astype(bool)
    cost = column("cost_usd").astype(float)
    ok = np.flatnonzero(feasible & ~np.isnan(cost))
    at_ok = {"cost_usd": cost[ok]}
    for objectives in kernels.FRONTS.values():
        for name in objectives:
            if name not in at_ok:
                at_ok[name] = column(name)[ok].astype(float)
    scenario = column("scenario_id")[ok]
    starts = np.concatenate([[0], np.flatnonzero(np.diff(scenario)) + 1])  # each scenario's first row among ok
    picked, front = [], []
    for k, objectives in enumerate(kernels.FRONTS.values()):
        cols, senses = _objective_columns(objectives)
        values = np.column_stack([at_ok[c] for c in cols])
        keep = np.flatnonzero(grouped_nondominated_mask(values, starts, senses, keep_duplicates=True))
        picked.append(keep)
        front.append(np.full(len(keep), k))
    if not picked or sum(len(k) for k in picked) == 0:
        return kernels._sort_front(pd.DataFrame(columns=["front"] + kernels._columns()).pipe(kernels._front_typed))
    at, front = np.concatenate(picked), np.concatenate(front)  # positions among ok, which front
    names = list(kernels.FRONTS)
    rank = np.argsort(np.argsort(np.array(names, dtype=object), kind="stable"), kind="stable")
    rows = ok[at]
    keys = [rank[front], scenario[at], at_ok["tjt_h"][at], at_ok["cost_usd"][at], -at_ok["e_a2g_J"][at]]
    on_front = table.take(rows)
    keys += [on_front.column(name).to_numpy(zero_copy_only=False) for name in kernels.DESIGN_KEY]
    order = np.lexsort(keys[::-1])
    # the types of kernels._typed: integers nullable (Int64) but the scenario id, text as str
    frame = on_front.take(order).to_pandas(types_mapper=lambda t: pd.Int64Dtype() if pa.types.is_integer(t) else None)
    frame["scenario_id"] = frame["scenario_id"].astype(np.int64)
    frame.insert(0, "front", pd.array(np.array(names, dtype=object)[front[order]], dtype="str"))
    return frame
