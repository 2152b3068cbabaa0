"""The search kernel's chunk, all scenarios solved at once, against the search scenario by scenario.

:func:`optim.sweep.search_kernel.run_search_chunk` stacks the designs of every scenario of a chunk
(:mod:`optim.design.search_batch`); :func:`optim.sweep.evaluate_scenario` runs
:func:`optim.design.search.evaluate` on one scenario. Both must list the same designs (rows,
ids, hop counts, status, reason, binding) with the same numbers: the second solver here is the
per-scenario path, whose own answers the design tests check against the papers. Floats are
compared to 1e-9 relative (the requirement; the two paths do the same floating-point operations
per row, so in practice they agree to the bit, which :func:`test_identical_bits` checks on the
bundled catalogs).
"""

import textwrap

import numpy as np
import pandas as pd
import pyarrow as pa
import pytest

from optim import sweep
from optim.design.node_energy import bisect
from optim.sweep import kernels, search_kernel

#: (name, [grid] and [model] and [catalogs] lines, chunk size): shapes a spec allows.
SHAPES = [
    ("tjt-paper-panel", """
        [grid]
        distance_km = [25, 100]
        payload_kg = [0, 0.2]
        max_tjt_h = [300]
        [model]
        objective = "tjt"
        panel_model = "paper"
        """, 3),
    ("cost-panel-range", """
        [grid]
        distance_km = [25, 200]
        payload_kg = [0, 0.2]
        max_tjt_h = [6, 48, 500]
        [model]
        objective = "cost"
        charging_cost_usd = 100
        panel_model = "catalog"
        panel_area_range_cm2 = [5, 2500]
        max_hops = 60
        """, 5),
    ("energy-resize-budget", """
        [grid]
        distance_km = [50, 150]
        payload_kg = [0, 0.1]
        max_tjt_h = [0.05, 24, 100]
        budget_usd = [2000, 20000]
        [model]
        objective = "energy"
        resize = [0.5, 2.0]
        exponent = 1.5
        max_hops = 40
        battery_cost_per_Wh = 0.5
        """, 7),
    ("tjt-min-energy-radio", """
        [grid]
        distance_km = [30, 80]
        payload_kg = [0.05]
        min_energy_kJ = [0, 5, 50]
        panel_area_cm2 = [100, 400]
        [model]
        objective = "tjt"
        resize = [0.3, 1.5]
        radio_range_km = 4
        hops = "paper"
        profile = "round-trip"
        height_m = 30
        reserve = 0.1
        max_hops = 80
        [catalogs]
        cell_ids = [1, 5, 25]
        """, 4),
    ("energy-panel-range-budget", """
        [grid]
        distance_km = [40, 120]
        payload_kg = [0, 0.2]
        max_tjt_h = [12, 200]
        budget_usd = [5000]
        [model]
        objective = "energy"
        panel_area_range_cm2 = [10, 800]
        max_panel_area_cm2 = 600
        areal_density_kg_m2 = 2.5
        panel_price_usd_per_m2 = 300
        max_hops = 30
        payload_model = "time"
        """, 8),
    ("cost-unbounded-n", """
        [grid]
        distance_km = [20, 60]
        payload_kg = [0, 0.3]
        [model]
        objective = "cost"
        resize = [0.5, 1.0]
        irradiance_ratio = 0.5
        [catalogs]
        drone_ids = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 20, 30, 40]
        """, 4),
]


def _spec(tmp_path, name, body, chunk):
    path = tmp_path / f"{name}.toml"
    path.write_text(textwrap.dedent(body) + f"\n[run]\nchunk_size = {chunk}\n")
    return sweep.load_spec(path)


def _per_scenario(spec, index):
    drones, cells = kernels.catalogs(spec)
    first, stop = spec.chunk_range(index)
    frame = kernels._typed(pd.concat([sweep.evaluate_scenario(spec, s, drones, cells) for s in range(first, stop)],
                                     ignore_index=True))
    return kernels.SearchKernel().designs_table(frame), kernels.scenario_fronts(frame)


def _assert_same(batch, single, rtol):
    assert batch.schema.equals(single.schema)
    assert batch.num_rows == single.num_rows
    for name in batch.column_names:
        a, b = batch.column(name), single.column(name)
        if pa.types.is_floating(a.type):
            x, y = a.to_numpy(zero_copy_only=False), b.to_numpy(zero_copy_only=False)
            assert np.array_equal(np.isnan(x), np.isnan(y)), name
            ok = ~np.isnan(x)
            np.testing.assert_allclose(x[ok], y[ok], rtol=rtol, atol=0, err_msg=name)
        else:
            assert a.equals(b), name


@pytest.mark.parametrize("name,body,chunk", SHAPES, ids=[s[0] for s in SHAPES])
def test_chunk_equals_the_search_scenario_by_scenario(tmp_path, name, body, chunk):
    spec = _spec(tmp_path, name, body, chunk)
    statuses = set()
    for index in range(spec.n_chunks):
        table, front = search_kernel.run_search_chunk(spec, index)
        single, single_front = _per_scenario(spec, index)
        _assert_same(table, single, 1e-9)
        _assert_same(kernels.SearchKernel().front_table(front), kernels.SearchKernel().front_table(single_front), 1e-9)
        statuses |= set(table.column("status").to_pylist())
    assert "ok" in statuses  # every shape has feasible designs to compare


def test_a_rejected_scenario_is_one_error_row_among_the_others(tmp_path):
    """A time limit no chain meets leaves the energy objective unbounded: that scenario alone is an
    error row, as scenario by scenario; the chunk's other scenarios keep their designs."""
    spec = _spec(tmp_path, "rejected", """
        [grid]
        distance_km = [100]
        max_tjt_h = [2, 100]
        [model]
        objective = "energy"
        resize = [0, 2]
        """, 2)
    table, _ = search_kernel.run_search_chunk(spec, 0)
    frame = table.to_pandas()
    errors = frame[frame["status"] == "error"]
    assert len(errors) >= 1 and (frame["status"] == "ok").any()
    assert errors["reason"].str.contains("unbounded in the number of drones").all()
    assert (errors["design_id"] == "").all()
    _assert_same(table, _per_scenario(spec, 0)[0], 0.0)


def test_a_chunk_of_rejected_scenarios_only(tmp_path):
    """Every scenario of the chunk rejected inside the solve (an energy objective whose 2 or 3 h
    limit leaves n unbounded with a battery range from 0): one error row each, with the message, as
    scenario by scenario (it raised an IndexError before)."""
    spec = _spec(tmp_path, "all-rejected", """
        [grid]
        distance_km = [50]
        max_tjt_h = [2, 3]
        [model]
        objective = "energy"
        resize = [0, 2]
        [catalogs]
        drone_ids = [3]
        cell_ids = [25]
        """, 2)
    table, front = search_kernel.run_search_chunk(spec, 0)
    assert table.column("status").to_pylist() == ["error"] * 2 and len(front) == 0
    assert all("unbounded in the number of drones" in r for r in table.column("reason").to_pylist())
    _assert_same(table, _per_scenario(spec, 0)[0], 0.0)


def test_identical_bits(tmp_path):
    """On the bundled catalogs the chunk and the per-scenario path agree exactly (no tolerance)."""
    for name, body, chunk in SHAPES[:3]:
        spec = _spec(tmp_path, name, body, chunk)
        _assert_same(search_kernel.run_search_chunk(spec, 0)[0], _per_scenario(spec, 0)[0], 0.0)


def test_grouped_bisection_takes_each_groups_own_steps():
    """bisect with groups equals bisecting every group alone, to the bit."""
    rng = np.random.default_rng(5)
    groups = np.repeat(np.arange(4), [3, 1, 5, 2])
    target = rng.uniform(0.1, 0.9, len(groups)) ** np.where(groups % 2 == 0, 1.0, 7.0)
    fun = lambda m: target - m  # noqa: E731
    lo, hi = np.zeros(len(groups)), np.ones(len(groups))
    together = bisect(fun, lo, hi, groups=groups)
    for g in range(4):
        rows = groups == g
        alone = bisect(lambda m, rows=rows: target[rows] - m, lo[rows], hi[rows])
        assert np.array_equal(together[rows], alone)
    assert np.allclose(together, target, rtol=1e-12)


def test_design_ids_match_the_format():
    ids = search_kernel.design_ids(np.array([3, 12345]), np.array([7, 81]), np.array([25, 1]),
                                   np.array([100.0, 1234.56789012]), np.array([4, 60]))
    assert ids.to_pylist() == [f"s{3:05d}-d7-c25-a{100.0:g}-n4", f"s12345-d81-c1-a{round(1234.56789012, 6):g}-n60"]


def test_a_solver_failure_marks_only_its_scenario(tmp_path, monkeypatch):
    """One of the toolkit's errors in the joint solve: the chunk is solved scenario by scenario, the
    failing scenario is one 'failed' row and the others are what they are without the failure."""
    from optim.design import search
    from optim.errors import OptimError

    spec = _spec(tmp_path, *SHAPES[0][:2], 4)
    clean, _ = search_kernel.run_search_chunk(spec, 0)
    original = search._solve

    def flaky(p, scenario, n, meter=None):
        if np.any((p["s_distance"] == 100e3) & (p["s_payload"] == 0.2)):
            raise OptimError("bisection did not converge")
        return original(p, scenario, n, meter)

    monkeypatch.setattr(search, "_solve", flaky)
    table, front = search_kernel.run_search_chunk(spec, 0)
    import pyarrow.compute as pc

    failed = table.filter(pc.equal(table.column("scenario_id"), 3))
    assert failed.column("status").to_pylist() == ["failed"]
    assert failed.column("reason").to_pylist() == ["OptimError: bisection did not converge"]

    def others(t):
        return t.filter(pc.not_equal(t.column("scenario_id"), 3)).replace_schema_metadata(None).combine_chunks()

    assert others(clean).num_rows > 0 and others(table).equals(others(clean))
    assert 3 not in set(front["scenario_id"])


def _ipc_bytes(table):
    """The Arrow IPC file of a table as a chunk is written (LZ4 buffers) [-]."""
    sink = pa.BufferOutputStream()
    with pa.ipc.new_file(sink, table.schema, options=pa.ipc.IpcWriteOptions(compression="lz4")) as writer:
        writer.write_table(table)
    return sink.getvalue().to_pybytes()


def test_float_columns_are_the_arrays_pandas_conversion_gives():
    """NaN becomes null as with pa.array(..., from_pandas=True), to the byte of the chunk file."""
    rng = np.random.default_rng(3)
    some = rng.random(1000)
    some[rng.random(1000) < 0.3] = np.nan
    for values in (some, np.full(17, np.nan), np.array([0.0, -0.0, np.inf, -np.inf, 1e-300]), np.zeros(0),
                   rng.random(2000)[::2]):
        got = search_kernel._float_array(values)
        want = pa.array(values, type=pa.float64(), from_pandas=True)
        assert got.equals(want) and got.null_count == want.null_count
        assert _ipc_bytes(pa.table({"x": got})) == _ipc_bytes(pa.table({"x": want}))


def test_string_columns_from_runs_equal_the_values():
    """Runs found on object identity, on an integer key or on the values give the strings themselves,
    equal strings held by distinct objects included."""
    rng = np.random.default_rng(4)
    labels = ["ok", "".join(["o", "k"]), "infeasible", "", "lift unverified"]  # two objects for "ok"
    values = np.empty(5000, dtype=object)
    values[:] = [labels[i] for i in np.repeat(rng.integers(0, len(labels), 50), 100)]
    want = pa.array(values.tolist(), type=pa.string())
    assert search_kernel._string_array(values).equals(want)
    assert search_kernel._string_array(values[::3]).equals(pa.array(values[::3].tolist(), type=pa.string()))
    code = rng.integers(0, 3, 4000).repeat(2)
    assert search_kernel._coded_strings(("a", "bb", ""), code).to_pylist() == [("a", "bb", "")[c] for c in code]
    changing = np.array([str(i) for i in range(100)], dtype=object)  # every row a new value
    assert search_kernel._string_array(changing).to_pylist() == changing.tolist()
    assert search_kernel._string_array(np.array(["x"], dtype=object)).to_pylist() == ["x"]


def test_chunk_fronts_equal_the_scenario_fronts_of_the_table(tmp_path):
    """The chunk's fronts are kernels.scenario_fronts of its table as a DataFrame (rows, order and dtypes),
    and merging them alone changes nothing."""
    for name, body, chunk in SHAPES:
        spec = _spec(tmp_path, name, body, chunk)
        table, front = search_kernel.run_search_chunk(spec, 0)
        want = kernels.scenario_fronts(kernels._typed(table.to_pandas()))
        pd.testing.assert_frame_equal(front, want, check_exact=True)
        assert list(front.dtypes) == list(want.dtypes)
        # already merged: the engines use it as it is (SearchKernel.fresh_front), skipping the reduction
        merged = kernels.merge([front])
        pd.testing.assert_frame_equal(merged, front, check_exact=True)
        assert list(merged.dtypes) == list(front.dtypes)
        assert kernels.kernel_of(spec).fresh_front(front) is front


def test_fronts_of_the_bundled_chunk_equal_the_scenario_fronts(root, tmp_path):
    """The cost-vs-TJT study's grid in one chunk (56 scenarios, compiled ids and sweeps): its fronts
    are kernels.scenario_fronts of its table, row for row with dtypes."""
    text = (root / "studies" / "specs" / "cost_vs_tjt.toml").read_text().replace("chunk_size = 4", "chunk_size = 10000")
    path = tmp_path / "spec.toml"
    path.write_text(text)
    table, front = search_kernel.run_search_chunk(sweep.load_spec(path), 0)
    assert table.num_rows > 300_000 and len(front) > 1000
    want = kernels.scenario_fronts(kernels._typed(table.to_pandas()))
    pd.testing.assert_frame_equal(front, want, check_exact=True)
    assert list(front.dtypes) == list(want.dtypes)
    pd.testing.assert_frame_equal(kernels.merge([front]), front, check_exact=True)  # SearchKernel.fresh_front
