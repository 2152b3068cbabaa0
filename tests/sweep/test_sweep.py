"""optim sweep: spec validation, chunked outputs, fronts, resume and refusals."""

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from optim import sweep
from optim.errors import InputError
from optim.sweep.stop import Interrupted

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "studies" / "specs" / "small.toml"


@pytest.fixture(scope="module")
def spec():
    return sweep.load_spec(SMALL)


@pytest.fixture(scope="module")
def clean(spec, tmp_path_factory):
    out = tmp_path_factory.mktemp("clean") / "run"
    manifest = sweep.run_sweep(spec, out, progress=False)
    return out, manifest


def test_files_and_manifest(clean, spec):
    out, manifest = clean
    for name in ("designs.parquet", "pareto.csv", "manifest.json", "fronts_cost_tjt.png", "fronts_energy_tjt.png"):
        assert (out / name).stat().st_size > 0, name
    for i in range(spec.n_chunks):
        assert (out / "chunks" / f"chunk-{i:05d}.parquet").is_file()
        assert (out / "chunks" / f"front-{i:05d}.parquet").is_file()
    on_disk = json.loads((out / "manifest.json").read_text())
    assert on_disk["status"] == "complete"
    assert on_disk["sha256"] == spec.sha256 and len(spec.sha256) == 64
    assert on_disk["optim_version"]
    assert on_disk["catalogs"]["drones"]["version"] and on_disk["catalogs"]["cells"]["version"]
    assert [c["index"] for c in on_disk["chunks"]] == list(range(spec.n_chunks))
    assert "unknown-price" in json.dumps(on_disk["fronts"])


def test_row_count_is_the_sum_of_evaluated_designs(clean, spec):
    out, manifest = clean
    designs = pd.read_parquet(out / "designs.parquet")
    expected = sum(len(sweep.evaluate_scenario(spec, s)) for s in range(spec.n_scenarios))
    assert len(designs) == expected == manifest["counts"]["designs_rows"]
    assert list(designs["scenario_id"].unique()) == list(range(spec.n_scenarios))
    assert designs["design_id"].is_unique
    assert list(designs.columns) == list(sweep.SWEEP_COLUMNS) + list(__import__("optim.design.search").design.search.DESIGN_COLUMNS)


def _dominates(a, b):
    return bool(np.all(a <= b) and np.any(a < b))


@pytest.mark.parametrize("front_name", list(sweep.FRONTS))
def test_pareto_rows_nondominated_and_rest_dominated(clean, front_name):
    out, _ = clean
    designs = pd.read_parquet(out / "designs.parquet")
    front = pd.read_csv(out / "pareto.csv")
    objectives = sweep.FRONTS[front_name]
    signs = np.array([1.0 if s == "min" else -1.0 for s in objectives.values()])
    cols = list(objectives)
    front = front[front["front"] == front_name]
    assert len(front) > 0
    for sid, group in designs.groupby("scenario_id"):
        ok = group[group["feasible"] & group["cost_usd"].notna()]
        f = front[front["scenario_id"] == sid]
        fv = f[cols].to_numpy(float) * signs
        for i in range(len(fv)):
            assert not any(_dominates(fv[j], fv[i]) for j in range(len(fv)) if j != i)
        tied = {i for ids in f["tied_design_ids"] if isinstance(ids, str) for i in ids.split()}
        rest = ok[~ok["design_id"].isin(f["design_id"]) & ~ok["design_id"].isin(tied)]
        rv = rest[cols].to_numpy(float) * signs
        # CSV round-trip at %.10g: compare with a relative tolerance
        fv_lo = fv - 1e-9 * np.abs(fv)
        for row in rv:
            assert np.any(np.all(fv_lo <= row, axis=1) & np.any(fv < row - 1e-12 * np.abs(row), axis=1)), row
        assert f["design_id"].isin(ok["design_id"]).all()
    assert front["cost_usd"].notna().all()


def test_pareto_sorted_and_fixed_format(clean):
    out, _ = clean
    text = (out / "pareto.csv").read_text()
    assert "\r" not in text
    front = pd.read_csv(out / "pareto.csv")
    key = front.assign(neg=-front["e_a2g_J"])[["front", "scenario_id", "tjt_h", "cost_usd", "neg", "drone_id",
                                               "cell_id", "panel_area_cm2", "hops"]]
    assert key.equals(key.sort_values(list(key.columns), kind="mergesort"))
    assert list(front.columns[-2:]) == list(sweep.TIE_COLUMNS)


# ---------------------------------------------------------------------------------------
# exact ties: one row per tie, with its count and the other designs
# ---------------------------------------------------------------------------------------
NEAR = """[grid]
distance_km = [5, 8, 100]
payload_kg = [0, 0.2]

[model]
objective = "tjt"
panel_model = "paper"   # the panel weighs and costs nothing here, so with n = 1 the cell does not matter

[catalogs]
drone_ids = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
cell_ids = [1, 25, 3, 12]

[run]
chunk_size = {chunk}
"""


@pytest.fixture(scope="module")
def near(tmp_path_factory):
    """A sweep where short chains need no recharge (n = 1): every cell gives the same design."""
    folder = tmp_path_factory.mktemp("near")
    outs = {}
    for chunk in (1, 4):
        path = folder / f"near{chunk}.toml"
        path.write_text(NEAR.format(chunk=chunk), encoding="utf-8")
        outs[chunk] = folder / f"run{chunk}"
        sweep.run_sweep(sweep.load_spec(path), outs[chunk], figures=False)
    return outs


@pytest.mark.parametrize("front_name", list(sweep.FRONTS))
def test_exact_ties_are_one_row_with_their_count(near, front_name):
    """Re-derive each front by brute force from designs.parquet and group it by exact values."""
    out = near[1]
    designs = pd.read_parquet(out / "designs.parquet")
    front = pd.read_csv(out / "pareto.csv", keep_default_na=False, dtype={"tied_design_ids": str})
    front = front[front["front"] == front_name]
    objectives = sweep.FRONTS[front_name]
    cols, signs = list(objectives), np.array([1.0 if s == "min" else -1.0 for s in objectives.values()])
    collapsed = 0
    for sid, group in designs[designs["feasible"] & designs["cost_usd"].notna()].groupby("scenario_id"):
        v = group[cols].to_numpy(float) * signs
        dominated = [any(_dominates(v[j], v[i]) for j in range(len(v))) for i in range(len(v))]
        on_front = group[~np.array(dominated)]
        ties = on_front.groupby(cols, sort=False)
        rows = front[front["scenario_id"] == sid]
        assert len(rows) == ties.ngroups
        for _, tie in ties:
            first = tie.sort_values(list(sweep.kernels.DESIGN_KEY)).iloc[0]
            row = rows[rows["design_id"] == first["design_id"]]
            assert len(row) == 1, first["design_id"]
            assert int(row["ties"].iloc[0]) == len(tie)
            others = row["tied_design_ids"].iloc[0].split()
            assert others == [d for d in tie.sort_values(list(sweep.kernels.DESIGN_KEY))["design_id"]][1:]
            collapsed += len(tie) - 1
    assert collapsed >= 3  # the spec has n = 1 ties: one per cell
    assert (front["ties"] >= 1).all()


def test_ties_collapse_whatever_the_chunking(near):
    assert (near[1] / "pareto.csv").read_bytes() == (near[4] / "pareto.csv").read_bytes()
    manifest = json.loads((near[1] / "manifest.json").read_text())
    front = pd.read_csv(near[1] / "pareto.csv")
    assert manifest["counts"]["pareto_rows"] == front.groupby("front").size().to_dict()


def test_collapse_ties_keeps_nan_and_scenarios_apart():
    from optim.sweep.pareto_csv import collapse_ties

    front = pd.DataFrame({"scenario_id": [0, 0, 0, 1, 1, 1], "design_id": ["a", "b", "c", "d", "e", "f"],
                          "tjt_h": [1.0, 1.0, 2.0, 1.0, np.nan, np.nan], "cost_usd": [5.0, 5.0, 4.0, 5.0, 3.0, 3.0]})
    out = collapse_ties(front, ["tjt_h", "cost_usd"])
    assert out["design_id"].tolist() == ["a", "c", "d", "e", "f"]
    assert out["ties"].tolist() == [2, 1, 1, 1, 1]
    assert out["tied_design_ids"].tolist() == ["b", "", "", "", ""]
    assert len(collapse_ties(front.iloc[:0], ["tjt_h"])) == 0


def test_resume_after_deleting_chunks_and_outputs_is_byte_identical(clean, spec, tmp_path):
    out, _ = clean
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    for name in ("pareto.csv", "designs.parquet", "fronts_cost_tjt.png"):
        (copy / name).unlink()
    (copy / "chunks" / "chunk-00001.parquet").unlink()
    (copy / "chunks" / "front-00003.parquet").write_bytes(b"truncated")
    (copy / "chunks" / "chunk-00002.arrow").write_bytes(b"an earlier version's checkpoint")
    manifest = sweep.run_sweep(spec, copy, resume=True, progress=False, figures=False)
    assert manifest["counts"]["chunks_kept"] == spec.n_chunks - 2
    assert (copy / "pareto.csv").read_bytes() == (out / "pareto.csv").read_bytes()
    assert (copy / "designs.parquet").read_bytes() == (out / "designs.parquet").read_bytes()  # kept row groups copied
    assert not list((copy / "chunks").glob("*.arrow"))


def test_resume_with_a_chunk_that_cannot_be_copied_names_it(clean, spec, tmp_path):
    """A kept chunk file of this sweep whose footer holds what designs.parquet cannot copy (here a
    page index, as another Parquet writer may add) stops the run with one line naming the file."""
    import pyarrow.parquet as pq

    out, _ = clean
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / "designs.parquet").unlink()
    chunk = copy / "chunks" / "chunk-00001.parquet"
    table = pq.read_table(chunk)
    pq.write_table(table, chunk, write_page_index=True)  # same rows and tags, another layout
    with pytest.raises(InputError) as err:
        sweep.run_sweep(spec, copy, resume=True, progress=False, figures=False)
    message = str(err.value)
    assert message.startswith(f"{chunk}: cannot be copied into designs.parquet (a footer with an offset index)")
    assert "--resume" in message and "\n" not in message
    assert not (copy / "designs.parquet").exists() and not list(copy.rglob("*.tmp"))


def test_interrupted_run_then_resume(clean, spec, tmp_path, monkeypatch):
    out, _ = clean
    target = tmp_path / "killed"
    original = sweep.run_chunk
    calls = []

    def dying(s, index):
        calls.append(index)
        if index == 2:
            raise KeyboardInterrupt
        return original(s, index)

    monkeypatch.setattr(sweep.engines, "run_chunk", dying)
    with pytest.raises(KeyboardInterrupt) as err:
        sweep.run_sweep(spec, target, progress=False, figures=False)
    assert isinstance(err.value, Interrupted) and (err.value.chunks_done, err.value.chunks_total) == (2, spec.n_chunks)
    assert json.loads((target / "manifest.json").read_text())["status"] == "interrupted"
    assert not list(target.rglob("*.tmp")) and not (target / ".optim-sweep.lock").exists()
    assert not (target / "pareto.csv").exists()
    assert not (target / "chunks" / "chunk-00002.parquet").exists()
    with pytest.raises(InputError, match="resume it"):
        sweep.run_sweep(spec, target, progress=False)
    monkeypatch.setattr(sweep.engines, "run_chunk", original)
    manifest = sweep.run_sweep(spec, target, resume=True, progress=False, figures=False)
    assert manifest["counts"]["chunks_kept"] == 2
    assert (target / "pareto.csv").read_bytes() == (out / "pareto.csv").read_bytes()


def test_failed_scenario_recorded_and_sweep_goes_on(tmp_path, cli):
    """A scenario the search rejects (an energy objective whose 2 h limit leaves the hop count
    unbounded with a battery range from 0) is one error row with its reason; the others are computed."""
    text = SMALL.read_text().replace("max_tjt_h = [300]", "max_tjt_h = [2, 300]").replace(
        'objective = "tjt"', 'objective = "energy"\nresize = [0, 2]')
    path = tmp_path / "unbounded.toml"
    path.write_text(text)
    status, out, err = cli("sweep", path, "--out", tmp_path / "o", "--quiet")
    assert status == 0, err
    designs = pd.read_parquet(tmp_path / "o" / "designs.parquet")
    spec = sweep.load_spec(path)
    alone = {i: sweep.evaluate_scenario(spec, i)["status"].tolist() for i in range(spec.n_scenarios)}
    rejected = sorted(i for i, s in alone.items() if s == ["error"])
    assert 0 < len(rejected) < spec.n_scenarios  # the scenario-by-scenario path rejects some, not all
    errors = designs[designs["status"] == "error"]
    assert errors["scenario_id"].tolist() == rejected
    assert errors["reason"].str.contains("unbounded in the number of drones").all()
    assert set(designs["scenario_id"]) == set(range(spec.n_scenarios))
    manifest = json.loads((tmp_path / "o" / "manifest.json").read_text())
    assert manifest["counts"]["scenarios_not_evaluated"] == len(rejected)


def test_a_spec_that_bounds_no_scenario_is_refused_before_anything_runs(tmp_path, cli):
    """An energy objective (the default) with no max_tjt_h, budget_usd or max_hops would reject every
    scenario: one line naming the spec and what to add, and no output folder."""
    for old, new, where in (('objective = "tjt"', 'objective = "energy"', "[model] objective: energy maximises"),
                            ('objective = "tjt"\n', "", "[model]: energy (the default objective) maximises")):
        path = tmp_path / "unbounded.toml"
        path.write_text(SMALL.read_text().replace("max_tjt_h = [300]\n", "").replace(old, new))
        status, out, err = cli("sweep", path, "--out", tmp_path / "o")
        assert status == 2 and out == "" and err.count("\n") == 1, err
        assert f"{path}:" in err and where in err, err
        assert "add [grid] max_tjt_h or budget_usd, or [model] max_hops" in err
        assert not (tmp_path / "o").exists()


BAD = [
    ("unknown key", ("chunk_size = 1", "chunk_size = 1\nchunks = 3"), "[run] chunks: unknown key", "chunks ="),
    ("unknown table", ("[run]", "[runs]"), "[runs]: unknown table", "[runs]"),
    ("wrong type", ("distance_km = [50, 100]", 'distance_km = [50, "100"]'), "[grid] distance_km", "distance_km ="),
    ("not a list", ("payload_kg = [0, 0.2]", "payload_kg = 0.2"), "[grid] payload_kg", "payload_kg ="),
    ("empty grid", ("payload_kg = [0, 0.2]", "payload_kg = []"), "empty grid", "payload_kg ="),
    ("negative", ("distance_km = [50, 100]", "distance_km = [-50, 100]"), "> 0", "distance_km ="),
    ("lo > hi", ('objective = "tjt"', 'objective = "tjt"\nresize = [2.0, 0.5]'), "LO 2 > HI 0.5", "resize ="),
    ("missing catalog", ("drone_ids", 'drones = "nowhere.csv"\ndrone_ids'), "[catalogs] drones: catalog file", "drones ="),
    ("bad choice", ('objective = "tjt"', 'objective = "fast"'), "[model] objective", "objective ="),
    ("too many", ("distance_km = [50, 100]", "distance_km = [" + ", ".join(str(i) for i in range(1, 6000)) + "]"),
     "scenarios", "[grid]"),
    ("bad toml", ("[grid]", "[grid"), "not valid TOML", None),
    ("unknown id", ("cell_ids = [1, 25]", "cell_ids = [1, 999]"), "[999] not in the catalog", "cell_ids ="),
    ("chunk zero", ("chunk_size = 1", "chunk_size = 0"), "[run] chunk_size", "chunk_size ="),
]


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_specs_one_line_exit_2_nothing_written(case, tmp_path, cli):
    _, (old, new), needle, line = case
    text = SMALL.read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    target = tmp_path / "out"
    status, out, err = cli("sweep", path, "--out", target)
    assert status == 2
    assert err.count("\n") == 1 and err.startswith("optim sweep: error: ")
    assert needle in err, err
    assert str(path) in err
    if line is not None:
        number = next(i for i, t in enumerate(path.read_text().splitlines(), 1) if t.startswith(line))
        assert f"{path}:{number}:" in err, err
    assert not target.exists()
    assert out == ""


TYPOS = [
    ("table", ("[run]", "[rnu]"), "[rnu]: unknown table (did you mean 'run'?); allowed: grid, model, catalogs, run"),
    ("grid key", ("payload_kg = [0, 0.2]", "paylod_kg = [0, 0.2]"), "[grid] paylod_kg: unknown key (did you mean "
     "'payload_kg'?); allowed: distance_km, payload_kg,"),
    ("model key", ('objective = "tjt"', 'objectve = "tjt"'), "[model] objectve: unknown key (did you mean 'objective'?)"),
    ("key in the wrong table", ("max_tjt_h = [300]", "max_tjt_h = [300]\nobjective = \"cost\""),
     "[grid] objective: unknown key here (it belongs in [model]); allowed: distance_km,"),
    ("nothing close", ("chunk_size = 1", "chunk_size = 1\ncolour = 3"), "[run] colour: unknown key; allowed: chunk_size, kernel"),
    ("repeated grid value", ("distance_km = [50, 100]", "distance_km = [50, 100, 50.0]"),
     "[grid] distance_km: a value is repeated (50); allowed: each value once"),
    ("repeated id", ("cell_ids = [1, 25]", "cell_ids = [1, 25, 1]"),
     "[catalogs] cell_ids: a value is repeated (1); allowed: each value once"),
]


@pytest.mark.parametrize("case", TYPOS, ids=[c[0] for c in TYPOS])
def test_a_misspelt_or_misplaced_spec_key_names_the_one_meant(case, tmp_path):
    """A typo in a table or key name was 'unknown key; allowed: <28 names>', with no hint of the one meant;
    a key in the wrong table gave the same line; a repeated grid value did not say which."""
    _, (old, new), needle = case
    path = tmp_path / "typo.toml"
    path.write_text(SMALL.read_text().replace(old, new, 1))
    with pytest.raises(InputError) as info:
        sweep.load_spec(path)
    assert needle in str(info.value) and str(info.value).startswith(f"{path}:"), info.value
    import tomllib

    from optim.api_run import load_sweep_spec

    with pytest.raises(InputError) as info:  # the dict spec's message is the same, without the file
        load_sweep_spec(tomllib.loads(path.read_text()))
    assert str(info.value).startswith("spec: ") and needle in str(info.value), info.value


def test_refuses_a_folder_with_a_different_sweep(clean, tmp_path, cli):
    out, _ = clean
    other = tmp_path / "other.toml"
    other.write_text(SMALL.read_text().replace("payload_kg = [0, 0.2]", "payload_kg = [0]"))
    before = sorted(p.name for p in out.iterdir())
    stamp = (out / "pareto.csv").stat().st_mtime_ns
    for extra in ((), ("--resume",)):
        status, _, err = cli("sweep", other, "--out", out, *extra)
        assert status == 2 and err.count("\n") == 1 and "different sweep" in err, err
    status, _, err = cli("sweep", SMALL, "--out", out)
    assert status == 2 and err.count("\n") == 1 and "use --resume or another --out" in err
    assert sorted(p.name for p in out.iterdir()) == before
    assert (out / "pareto.csv").stat().st_mtime_ns == stamp
    stray = tmp_path / "stray"
    stray.mkdir()
    (stray / "notes.txt").write_text("x")
    status, _, err = cli("sweep", SMALL, "--out", stray)
    assert status == 2 and "holds no sweep" in err


def test_spec_hash_is_canonical(tmp_path):
    text = SMALL.read_text()
    shuffled = tmp_path / "spec.toml"
    shuffled.write_text("# a comment\n" + text.replace("payload_kg = [0, 0.2]", "payload_kg = [0.0, 0.2]"))
    assert sweep.load_spec(shuffled).sha256 == sweep.load_spec(SMALL).sha256
    changed = tmp_path / "changed.toml"
    changed.write_text(text.replace("chunk_size = 1", "chunk_size = 2"))
    assert sweep.load_spec(changed).sha256 != sweep.load_spec(SMALL).sha256


def test_run_chunk_is_pure_and_fronts_merge(spec):
    a_designs, a_front = sweep.run_chunk(spec, 1)
    b_designs, b_front = sweep.run_chunk(spec, 1)
    assert a_designs.num_rows > 0 and a_designs.equals(b_designs)  # pyarrow.Table: same schema and values
    pd.testing.assert_frame_equal(a_front, b_front)
    fronts = [sweep.run_chunk(spec, i)[1] for i in range(spec.n_chunks)]
    merged = sweep.merge(fronts[::-1])
    assert merged.equals(sweep.merge(fronts))
    assert set(merged["scenario_id"]) == set(range(spec.n_scenarios))


def test_progress_true_is_a_line_every_few_seconds_and_a_summary(spec, tmp_path, capsys):
    import time

    start = time.perf_counter()
    sweep.run_sweep(spec, tmp_path / "p", progress=True, figures=False)
    elapsed = time.perf_counter() - start
    lines = capsys.readouterr().err.splitlines()
    assert 1 <= len(lines) <= 1 + elapsed / 5.0  # at most one progress line per 5 s, then the summary
    assert all(line.startswith("sweep: ") for line in lines)
    assert lines[-1].startswith(f"sweep: {spec.n_chunks} chunks (0 kept from an earlier run), ")


def test_csv_lines_match_pandas_to_csv():
    """pareto.csv is built column-wise; its bytes equal pandas' to_csv with the same float format
    for every column type a front has (NaN, <NA>, inf, quotes, commas, line breaks, bools)."""
    from optim.sweep import pareto_csv

    frame = pd.DataFrame({
        "front": pd.array(["tjt-cost", "tjt-cost", "tjt-cost-energy", "x"], dtype="str"),
        "scenario_id": np.array([0, 1, 12345, 7], dtype="int64"),
        "hops": pd.array([3, None, 25, 1], dtype="Int64"),
        "tjt_h": [1.0 / 3.0, np.nan, 1e-7, 123456789012.5],
        "cost_usd": [1800.0, np.inf, -0.0, 2.5e-300],
        "feasible": [True, False, True, False],
        "reason": pd.array(["", 'a "quoted", text', "line\nbreak", None], dtype="str"),
    })
    expected = frame.to_csv(index=False, float_format=pareto_csv.FLOAT_FORMAT, lineterminator="\n")
    assert pareto_csv.csv_lines(frame, header=True) == expected
    assert pareto_csv.csv_lines(frame.iloc[:0], header=True) == frame.iloc[:0].to_csv(index=False, lineterminator="\n")
    joined = pd.concat([frame, frame.iloc[::-1]], ignore_index=True)  # columns of several chunks, as batches hold
    assert pareto_csv.csv_lines(joined, header=False) == joined.to_csv(index=False, header=False,
                                                                  float_format=pareto_csv.FLOAT_FORMAT, lineterminator="\n")


def test_pareto_csv_is_the_same_written_chunk_by_chunk_or_in_batches(clean, spec, tmp_path, monkeypatch):
    """ParetoWriter holds fronts and writes them in batches: the bytes equal those of a write per chunk."""
    from optim.sweep import pareto_csv

    out, _ = clean
    monkeypatch.setattr(pareto_csv.ParetoWriter, "BATCH_ROWS", 1)  # every chunk's front written at once
    manifest = sweep.run_sweep(spec, tmp_path / "each", progress=False, figures=False)
    assert manifest["counts"]["pareto_rows"] == json.loads((out / "manifest.json").read_text())["counts"]["pareto_rows"]
    assert (tmp_path / "each" / "pareto.csv").read_bytes() == (out / "pareto.csv").read_bytes()


def test_progress_is_silent_by_default_and_reports_to_a_callable(spec, tmp_path, capsys):
    seen = []
    sweep.run_sweep(spec, tmp_path / "quiet", figures=False)
    assert capsys.readouterr().err == ""
    sweep.run_sweep(spec, tmp_path / "calls", progress=seen.append, figures=False)
    assert capsys.readouterr().err == ""
    assert [p.chunks_done for p in seen] == list(range(1, spec.n_chunks + 1)) + [spec.n_chunks]
    assert seen[-1].final and not any(p.final for p in seen[:-1])
    assert seen[-1].designs == len(pd.read_parquet(tmp_path / "calls" / "designs.parquet"))
    assert all(p.chunks_total == spec.n_chunks and p.chunks_kept == 0 for p in seen)


def test_cli_progress_lines_when_not_a_terminal(spec):
    """Not a terminal: one line every few seconds (chunks, designs/s, time left) and a summary."""
    import io

    from optim.cli.sweep import progress_for
    from optim.sweep.progress import Lines, Progress

    assert progress_for(io.StringIO(), quiet=True) is None
    stream = io.StringIO()
    report = progress_for(stream, quiet=False)
    assert isinstance(report, Lines)
    report.every_s = 0.0
    report(Progress(2, 8, 0, 1000, 1000, 4.0))
    report(Progress(8, 8, 0, 4000, 4000, 16.0, final=True))
    lines = stream.getvalue().splitlines()
    assert lines[0] == "sweep: 2/8 chunks, 1000 designs, 250 designs/s, 12 s left"
    assert lines[1].startswith("sweep: 8 chunks (0 kept from an earlier run), 4000 designs")


def test_scenario_errors_name_spec_keys_not_flags():
    from optim.errors import InputError

    assert sweep.spec_message(InputError("--max-tjt: got -1; allowed: a finite number > 0")) == \
        "[grid] max_tjt_h: got -1; allowed: a finite number > 0"
    assert sweep.spec_message(InputError("max_tjt: got -1; allowed: > 0")) == "[grid] max_tjt_h: got -1; allowed: > 0"
    assert sweep.spec_message(InputError("--sun clear-sky: needs --site LAT,LON[,ALT] and --start ISO-DATETIME")) == \
        "[model] sun clear-sky: needs [model] site LAT,LON[,ALT] and [model] start ISO-DATETIME"
    assert sweep.spec_message(InputError("--resize-battery 2:1: allowed LO:HI")) == "[model] resize 2:1: allowed LO:HI"
    plain = InputError("drone 3: no payload limit")
    assert sweep.spec_message(plain) == str(plain)


def test_rejected_scenario_reason_names_spec_keys(tmp_path):
    path = tmp_path / "energy.toml"
    path.write_text('[grid]\ndistance_km = [50]\nmax_tjt_h = [2]\n[model]\nobjective = "energy"\nresize = [0, 2.0]\n'
                    '[catalogs]\ndrone_ids = [3]\ncell_ids = [25]\n')
    row = sweep.evaluate_scenario(sweep.load_spec(path), 0)
    assert row["status"].tolist() == ["error"]
    reason = row["reason"].iloc[0]
    assert reason.startswith("[model] objective energy: unbounded")
    assert reason.endswith("give [model] max_hops") and "--" not in reason
    # the search's refusal of an energy objective without any bound, as a sweep would word it
    several = InputError("unbounded; give {max_tjt}, {budget} or {max_hops}", parameter="objective", value="energy",
                         refs=("max_tjt", "budget", "max_hops"))
    assert sweep.spec_message(several) == ("[model] objective energy: unbounded; give [grid] max_tjt_h, "
                                           "[grid] budget_usd or [model] max_hops")



YEAR = """[grid]
distance_km = [40]
payload_kg = [0.15]
max_tjt_h = [1, 100000]

[model]
objective = "tjt"
max_hops = 30
sun = "clear-sky"
site = [45, 10]
start_window = "2025-01-01:2025-12-31"

[run]
chunk_size = 1
"""


def test_a_year_of_hourly_starts_is_an_error_row_in_its_spec_words(tmp_path, cli):
    """The design count of a scenario is known only once its search starts (its limits bound the hops),
    so the scenario whose 8760 starts x 3579 designs exceed the limit is one error row naming
    [model] start_window and [model] start_step, refused before any journey; the other (a 1 h limit,
    one design per drone and cell) is computed and the sweep goes on."""
    path = tmp_path / "year.toml"
    path.write_text(YEAR)
    status, out, err = cli("sweep", path, "--out", tmp_path / "o", "--quiet", "--no-figures")
    assert status == 0, err
    designs = pd.read_parquet(tmp_path / "o" / "designs.parquet")
    errors = designs[designs["status"] == "error"]
    assert errors["scenario_id"].tolist() == [1]
    assert errors["reason"].tolist() == [
        "[model] start_window 2025-01-01:2025-12-31: 8760 hourly starts x 3579 designs = 3.14e+07 design-starts, "
        "more than the limit 2e+07; give [model] start_step daily or a shorter window"]
    computed = designs[designs["scenario_id"] == 0]
    assert len(computed) > 100 and (computed["status"] != "error").all()
    assert json.loads((tmp_path / "o" / "manifest.json").read_text())["counts"]["scenarios_not_evaluated"] == 1
