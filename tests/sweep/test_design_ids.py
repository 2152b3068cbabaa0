"""Design ids written by the compiled loops of optim.sweep.id_bytes against Python's own formatting.

The id of a design is ``f"s{scenario:05d}-d{drone}-c{cell}-a{area:g}-n{hops}"`` with the area
rounded to 1e-6 cm2 (numpy.round); every id must be exactly that string, on every row of the
bundled chunks and on a million random values over 1e-5..1e7 cm2, decimal ties included.
"""

import numpy as np
import pytest

from optim.sweep import id_bytes, search_kernel


def _python_ids(scenario, drone, cell, area, hops):
    rounded = np.round(np.asarray(area, dtype=float), 6).tolist()
    return [f"s{s:05d}-d{d}-c{c}-a{v:g}-n{n}"
            for s, d, c, v, n in zip(np.asarray(scenario).tolist(), np.asarray(drone).tolist(),
                                     np.asarray(cell).tolist(), rounded, np.asarray(hops).tolist())]


def _check(scenario, drone, cell, area, hops):
    """Both ways of writing ids (compiled loops; Python parts joined by pyarrow) give Python's strings."""
    want = _python_ids(scenario, drone, cell, area, hops)
    rounded = np.round(np.asarray(area, dtype=float), 6)
    for got in (search_kernel.design_ids(scenario, drone, cell, area, hops).to_pylist(),
                id_bytes.design_ids(scenario, drone, cell, rounded, hops).to_pylist(),
                search_kernel._joined_ids(scenario, drone, cell, rounded, hops).to_pylist()):
        bad = [(g, w) for g, w in zip(got, want) if g != w]
        assert not bad, bad[:5]
        assert len(got) == len(want)


def test_random_values_over_twelve_decades():
    rng = np.random.default_rng(2026)
    rows = 1_000_000
    area = 10.0 ** rng.uniform(-5, 7, rows)
    # a quarter on the 1e-6 grid with few digits: decimal ties of the 6-digit rounding (x.xxxxx5)
    tie = rng.random(rows) < 0.25
    area[tie] = rng.integers(1, 10**7, tie.sum()) / 10.0 ** rng.integers(0, 7, tie.sum())
    scenario = rng.integers(0, 200_000, rows)
    drone = rng.integers(-3, 5000, rows)
    cell = rng.integers(0, 100, rows)
    hops = rng.integers(1, 20_000, rows)
    _check(scenario, drone, cell, area, hops)
    _, _, ok = id_bytes._parts(np.round(area, 6))
    fixed = (np.round(area, 6) >= 1e-4) & (np.round(area, 6) < 9.999995e5)
    assert ok[fixed].mean() > 0.95  # the compiled path writes nearly all, Python only the doubtful ones
    assert (~ok[fixed]).sum() > 100  # and the doubtful ones do occur


def test_long_and_sparse_parts():
    """Parts longer than 8 bytes (copied in blocks of 16) and ids spread wider than the rows (a table
    of the distinct values) against Python's formatting; both layouts of the same rows agree."""
    rng = np.random.default_rng(7)
    rows = 20_000
    area = 10.0 ** rng.uniform(-2, 5, rows)
    wide = (rng.integers(0, 10**8, rows), rng.integers(-10**12, 10**12, rows), rng.integers(0, 10**6, rows),
            area, rng.integers(1, 10**9, rows))
    _check(*wide)
    _, _, lengths, _, stride = id_bytes._part_tables([np.asarray(a, dtype=np.int64) for a in wide[:3] + wide[4:]])
    assert stride == 16 and len(lengths) <= 4 * rows  # entries of the distinct values, not of the spans
    # narrow spans: an entry for every integer of the span, copied as one 8-byte word
    narrow = (rng.integers(40, 60, rows), rng.integers(-1, 12, rows), rng.integers(1, 26, rows), area,
              rng.integers(1, 300, rows))
    _check(*narrow)
    assert id_bytes._part_tables([np.asarray(a, dtype=np.int64) for a in narrow[:3] + narrow[4:]])[4] == 8


@pytest.mark.parametrize("value", [0.0, -0.0, -3.25, 1e-5, 9.99999e-5, 9.999995e-5, 1e-4, 0.1, 1.0, 5.0, 10.0, 100.0,
                                   999999.0, 999999.4, 999999.5, 1e6, 1e7, 123456.5, 2500.0, 0.000125, 1234.565,
                                   np.nan, np.inf, -np.inf, 5e-7, 4e-7])
def test_edge_values(value):
    area = np.full(3, value)
    _check(np.array([0, 7, 99999]), np.array([-1, 0, 12]), np.array([1, 2, 3]), area, np.array([1, 10, 60]))


def test_no_rows():
    ids = search_kernel.design_ids(*(np.zeros(0, dtype=np.int64),) * 3, np.zeros(0), np.zeros(0, dtype=np.int64))
    assert len(ids) == 0
    assert len(search_kernel._joined_ids(*(np.zeros(0, dtype=np.int64),) * 3, np.zeros(0),
                                         np.zeros(0, dtype=np.int64))) == 0


def test_few_ids_are_written_without_loading_numba(monkeypatch):
    import sys

    monkeypatch.delitem(sys.modules, "numba", raising=False)
    monkeypatch.setattr(id_bytes, "design_ids", lambda *a: pytest.fail("the compiled loops ran"))
    ids = search_kernel.design_ids(np.array([3]), np.array([7]), np.array([25]), np.array([123.4567891]), np.array([2]))
    assert ids.to_pylist() == ["s00003-d7-c25-a123.457-n2"]




@pytest.mark.parametrize("which", ["cost_vs_tjt", "fixed_panel"])
def test_every_row_of_the_bundled_chunks(root, tmp_path, which):
    from optim import sweep

    if which == "cost_vs_tjt":
        text = (root / "studies" / "specs" / "cost_vs_tjt.toml").read_text().replace("chunk_size = 4",
                                                                                       "chunk_size = 10000")
    else:
        text = (root / "studies" / "specs" / "fixed_panel.toml").read_text()
    path = tmp_path / "spec.toml"
    path.write_text(text)
    import pyarrow.compute as pc

    table, _ = search_kernel.run_search_chunk(sweep.load_spec(path), 0)
    table = table.filter(pc.not_equal(table.column("design_id"), ""))  # not the rows of scenarios without designs
    assert table.num_rows > (300_000 if which == "cost_vs_tjt" else 40_000)
    col = {name: table.column(name).to_numpy() for name in ("scenario_id", "drone_id", "cell_id", "panel_area_cm2",
                                                            "hops")}
    want = _python_ids(*(col[k] for k in ("scenario_id", "drone_id", "cell_id", "panel_area_cm2", "hops")))
    assert table.column("design_id").to_pylist() == want
