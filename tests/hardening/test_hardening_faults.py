"""Hardening (issue 7, part 4): faults during a sweep.

- a ``python -m optim sweep`` process killed with SIGKILL at random moments (fixed seeds)
  resumes with ``--resume`` to a byte-identical ``pareto.csv`` (and the same designs);
- a solver that raises one of the toolkit's errors or does not converge in one scenario is
  recorded with its status in ``designs.parquet`` and the sweep goes on; any other exception (a
  bug: ZeroDivisionError, TypeError, a foreign RuntimeError) stops the sweep;
- a full disk (ENOSPC) or a read-only folder (EROFS) in the middle of a sweep, and an output
  path that cannot be created, give one clear error line and exit status 2, leave the chunks
  written before intact (and no temporary file), and the run resumes.

The dask engine does not exist yet, so "a dask worker killed mid-sweep" is not tested here.
Tests run as root, where ``chmod`` does not stop writes: a read-only folder is simulated by
making ``os.replace`` fail with EROFS, and an unwritable output path by a parent that is a
regular file.
"""

import errno
import json
import os
import random
import signal
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from optim import sweep
from optim.design import search
from optim.errors import OptimError

ROOT = Path(__file__).resolve().parents[2]
SPEC = """[grid]
distance_km = [50, 100, 200]
payload_kg = [0, 0.1, 0.2, 0.3]
max_tjt_h = [300]

[model]
objective = "tjt"
resize = [0.5, 2.0]
max_hops = 60

[catalogs]
drone_ids = [3, 6, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
cell_ids = [1, 25]

[run]
chunk_size = 1
"""
N_CHUNKS = 12


def _sweep_cmd(spec, out, *extra):  # the sweep's own files: report.html is tested in test_report.py
    return [sys.executable, "-m", "optim", "sweep", str(spec), "--out", str(out), "--quiet", "--no-report", *extra]


def _run(spec, out, *extra):
    return subprocess.run(_sweep_cmd(spec, out, *extra), cwd=ROOT, capture_output=True, text=True, timeout=300)


def _valid_chunks(out):
    return sum(1 for i in range(N_CHUNKS) if (out / "chunks" / f"chunk-{i:05d}.parquet").exists()
               and (out / "chunks" / f"front-{i:05d}.parquet").exists())


def _temporaries(out):
    return sorted(str(p.relative_to(out)) for p in out.rglob("*.tmp"))


@pytest.fixture(scope="module")
def spec_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("spec") / "faults.toml"
    path.write_text(SPEC, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def clean(spec_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("clean") / "run"
    done = _run(spec_path, out)
    assert done.returncode == 0, done.stderr
    return out


def _kill_at(spec_path, out, wait_for, delay):
    """Start a sweep, wait until ``wait_for(out)`` holds, sleep ``delay`` s, SIGKILL it."""
    proc = subprocess.Popen(_sweep_cmd(spec_path, out, *(["--resume"] if out.exists() else [])), cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while not wait_for(out):
            assert proc.poll() is None, "the sweep ended before the kill point"
            assert time.monotonic() < deadline
            time.sleep(0.002)
        time.sleep(delay)
        running = proc.poll() is None
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=60)
    return running


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_sigkill_at_random_moments_then_resume_is_identical(seed, spec_path, clean, tmp_path):
    rng = random.Random(seed)
    out = tmp_path / "run"
    kills = 0
    for _ in range(2):  # killed twice: during the first run and during the first resume
        done_before = _valid_chunks(out) if out.exists() else 0
        target = min(N_CHUNKS - 3, done_before + rng.randint(1, 4))
        kills += _kill_at(spec_path, out, lambda o: o.is_dir() and _valid_chunks(o) >= target, rng.uniform(0.0, 0.15))
    assert kills >= 1
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "running"
    assert not (out / "pareto.csv").exists()
    kept = _valid_chunks(out)
    done = _run(spec_path, out, "--resume")
    assert done.returncode == 0, done.stderr
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "complete"
    assert manifest["counts"]["chunks_kept"] >= kept - 1  # a chunk caught between its two files is redone
    assert manifest["counts"]["chunks_kept"] >= 1
    assert (out / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()
    pd.testing.assert_frame_equal(pd.read_parquet(out / "designs.parquet"), pd.read_parquet(clean / "designs.parquet"))


def test_sigkill_while_writing_the_final_files_then_resume(spec_path, clean, tmp_path):
    out = tmp_path / "run"
    assert _kill_at(spec_path, out, lambda o: (o / "designs.parquet").exists(), 0.0)
    done = _run(spec_path, out, "--resume")
    assert done.returncode == 0, done.stderr
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"]["chunks_kept"] == N_CHUNKS
    assert (out / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()


def test_resume_leaves_no_temporary_file(spec_path, clean, tmp_path):
    """A kill can leave a half-written ``.*.tmp`` beside a chunk; the resumed run must not keep it."""
    out = tmp_path / "run"
    _kill_at(spec_path, out, lambda o: o.is_dir() and _valid_chunks(o) >= 2, 0.0)
    (out / "chunks" / ".chunk-00005.parquet.abc123.tmp").write_bytes(b"half a chunk")  # as a kill leaves it
    done = _run(spec_path, out, "--resume")
    assert done.returncode == 0, done.stderr
    assert _temporaries(out) == []


# ---------------------------------------------------------------------------------------
# a solver that fails or does not converge
# ---------------------------------------------------------------------------------------
SMALL = ROOT / "studies" / "specs" / "small.toml"


class SolverError(OptimError):
    """A solver failure the toolkit raises on purpose (an OptimError that is not bad input)."""


def _rows_of(p, distance, payload, max_tjt=None):
    """Some design rows of the battery solve (search._solve, shared by the per-scenario search and
    the sweep's chunks) belong to the scenario with these values."""
    hit = (p["s_distance"] == distance) & (p["s_payload"] == payload)
    if max_tjt is not None:
        hit &= p["s_max_tjt"] == max_tjt
    return bool(np.any(hit))


@pytest.mark.parametrize("failure", [SolverError("IPOPT: Maximum_Iterations_Exceeded"),
                                     SolverError("bisection did not converge in 80 iterations")],
                         ids=["raises", "no-convergence"])
def test_solver_failure_recorded_and_sweep_goes_on(failure, tmp_path, cli, monkeypatch):
    original = search._solve

    def flaky(p, scenario, n, meter=None):
        # scenario 2 of small.toml (the sweep's scenarios carry its 300 h limit)
        if _rows_of(p, 100e3, 0.0, 300 * 3600.0):
            raise failure
        return original(p, scenario, n, meter)

    monkeypatch.setattr(search, "_solve", flaky)
    status, out, err = cli("sweep", SMALL, "--out", tmp_path / "o", "--quiet")
    assert status == 0, err
    designs = pd.read_parquet(tmp_path / "o" / "designs.parquet")
    bad = designs[designs["scenario_id"] == 2]
    assert len(bad) == 1
    assert bad["status"].iloc[0] == "failed"
    assert bad["reason"].iloc[0] == f"{type(failure).__name__}: {failure}"
    assert not bad["feasible"].iloc[0]
    others = designs[designs["scenario_id"] != 2]
    assert set(others["scenario_id"]) == {0, 1, 3}
    # evaluated normally: ok, or infeasible with its reason (a limit is a constraint, the design is listed)
    assert others["status"].isin(["ok", "infeasible"]).all() and others["feasible"].any()
    assert (others["feasible"] == (others["status"] == "ok")).all()
    manifest = json.loads((tmp_path / "o" / "manifest.json").read_text())
    assert manifest["status"] == "complete"
    assert manifest["scenarios_not_evaluated"]["2"]["status"] == "failed"
    front = pd.read_csv(tmp_path / "o" / "pareto.csv")
    assert 2 not in set(front["scenario_id"]) and {0, 1, 3} <= set(front["scenario_id"])


@pytest.mark.parametrize("bug", [ZeroDivisionError("float division by zero"), TypeError("unsupported operand"),
                                 RuntimeError("IPOPT: Maximum_Iterations_Exceeded")],
                         ids=["ZeroDivisionError", "TypeError", "foreign-RuntimeError"])
def test_programming_error_in_the_kernel_stops_the_sweep(bug, tmp_path, monkeypatch):
    """An exception that is not the toolkit's own is a bug: it propagates (the CLI exits non-zero),
    no scenario is recorded as 'failed' and no pareto.csv is written."""
    original = search._solve

    def buggy(p, scenario, n, meter=None):
        if _rows_of(p, 100e3, 0.0):
            raise bug
        return original(p, scenario, n, meter)

    monkeypatch.setattr(search, "_solve", buggy)
    out = tmp_path / "o"
    with pytest.raises(type(bug), match=str(bug)):
        sweep.run_sweep(sweep.load_spec(SMALL), out, figures=False)
    assert json.loads((out / "manifest.json").read_text())["status"] == "running"
    assert not (out / "pareto.csv").exists() and not (out / "designs.parquet").exists()
    assert _temporaries(out) == []


def test_programming_error_exits_non_zero(tmp_path):
    """The same through the command line, in a child process: exit status 1 with the traceback."""
    code = ("import sys; from optim.design import search; from optim.cli import main\n"
            "def buggy(*a, **k): raise ZeroDivisionError('float division by zero')\n"
            "search._solve = buggy\n"
            f"sys.exit(main(['sweep', {str(SMALL)!r}, '--out', {str(tmp_path / 'o')!r}, '--quiet']))\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 1, (done.returncode, done.stderr)
    assert "ZeroDivisionError: float division by zero" in done.stderr
    assert not (tmp_path / "o" / "pareto.csv").exists()


def test_solver_failure_while_marking_the_paper_designs_does_not_abort(tmp_path, cli, monkeypatch):
    """The figures mark the paper's Table 8/9 designs with the same solver: if it fails there too,
    the sweep still completes (the marks are left out) instead of ending in a traceback."""
    original = search._solve

    def flaky(p, scenario, n, meter=None):
        if _rows_of(p, 100e3, 0.0):
            raise SolverError("IPOPT: Maximum_Iterations_Exceeded")
        return original(p, scenario, n, meter)

    monkeypatch.setattr(search, "_solve", flaky)
    status, out, err = cli("sweep", SMALL, "--out", tmp_path / "o", "--quiet")
    assert status == 0, err
    designs = pd.read_parquet(tmp_path / "o" / "designs.parquet")
    assert designs.loc[designs["scenario_id"] == 2, "status"].tolist() == ["failed"]
    assert (tmp_path / "o" / "pareto.csv").exists()


def test_nonconverged_designs_are_not_counted_feasible(tmp_path, cli, monkeypatch):
    """A solve that returns NaN (no convergence) for some designs: recorded, never on a front."""
    original = search._solve

    def nan_for_some(p, scenario, n, meter=None):
        sol = original(p, scenario, n, meter)
        if np.all(p["s_distance"] == 50e3):
            for key, value in sol.items():
                if hasattr(value, "dtype") and value.dtype.kind == "f":
                    value[::2] = float("nan")
            sol["feasible"][::2] = False
        return sol

    monkeypatch.setattr(search, "_solve", nan_for_some)
    status, out, err = cli("sweep", SMALL, "--out", tmp_path / "o", "--quiet")
    assert status == 0, err
    front = pd.read_csv(tmp_path / "o" / "pareto.csv")
    assert front["tjt_h"].notna().all() and front["cost_usd"].notna().all()
    designs = pd.read_parquet(tmp_path / "o" / "designs.parquet")
    assert set(designs["scenario_id"]) == {0, 1, 2, 3}


# ---------------------------------------------------------------------------------------
# a full disk, a read-only folder, an output path that cannot exist
# ---------------------------------------------------------------------------------------
def _fail_after(n_ok, err_no):
    state = {"calls": 0}

    def maybe_fail():
        state["calls"] += 1
        if state["calls"] > n_ok:
            raise OSError(err_no, os.strerror(err_no))

    return maybe_fail


@pytest.fixture(scope="module")
def small_clean(tmp_path_factory):
    out = tmp_path_factory.mktemp("small") / "run"
    sweep.run_sweep(sweep.load_spec(SMALL), out, progress=False)
    return out


def _check_failed_run(out, err, status, small_clean, reason):
    assert status == 2
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("optim sweep: error: ") and reason in lines[0], lines[0]
    assert str(out) in lines[0]
    assert _temporaries(out) == []
    assert not (out / "pareto.csv").exists()
    kept = sorted(p.name for p in (out / "chunks").iterdir())
    assert kept, "no chunk was written before the fault"
    for name in kept:  # the chunks written before the fault are whole and equal to a clean run's
        pd.testing.assert_frame_equal(_read_chunk(out / "chunks" / name), _read_chunk(small_clean / "chunks" / name))


def _read_chunk(path):
    """A chunk file (designs or front, Parquet) as a DataFrame; it must be whole to be read."""
    return pd.read_parquet(path)


@pytest.mark.parametrize("n_ok", [2, 5])
def test_disk_full_mid_sweep(n_ok, tmp_path, cli, monkeypatch, small_clean):
    from optim.sweep import store

    fail = _fail_after(n_ok, errno.ENOSPC)  # counts the chunk files' writes to disk: fronts and designs

    class FullDisk:  # a chunk file opened for writing, on a disk that fills up
        def __init__(self, file):
            self._file = file

        def write(self, data):
            fail()
            return self._file.write(data)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self._file.close()

    def full_disk_open(path, mode="r", *args, **kwargs):
        file = open(path, mode, *args, **kwargs)
        return FullDisk(file) if Path(path).parent.name == "chunks" and "w" in mode else file

    monkeypatch.setattr(store, "open", full_disk_open, raising=False)
    out = tmp_path / "o"
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet")
    _check_failed_run(out, err, status, small_clean, "No space left on device")
    monkeypatch.delattr(store, "open")
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet", "--resume")
    assert status == 0, err
    assert (out / "pareto.csv").read_bytes() == (small_clean / "pareto.csv").read_bytes()


def test_read_only_folder_mid_sweep(tmp_path, cli, monkeypatch, small_clean):
    from optim import io as optim_io

    fail = _fail_after(4, errno.EROFS)  # manifest, then the first chunk's two files, ...

    def replace(src, dst):
        fail()
        return os.replace(src, dst)

    proxy = types.SimpleNamespace(**{name: getattr(os, name) for name in dir(os) if not name.startswith("__")})
    proxy.replace = replace
    monkeypatch.setattr(optim_io, "os", proxy)
    out = tmp_path / "o"
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet")
    _check_failed_run(out, err, status, small_clean, "Read-only file system")


def test_output_folder_under_a_regular_file(tmp_path, cli):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    out = blocker / "sub"
    status, stdout, err = cli("sweep", SMALL, "--out", out, "--quiet")
    assert status == 2 and stdout == ""
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    assert str(out) in lines[0] and "cannot write" in lines[0]
    assert blocker.read_text() == "not a folder"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_manifest_unwritable_on_resume_keeps_chunks(tmp_path, cli, monkeypatch, small_clean):
    """Resuming into a folder that became read-only: one error line, every chunk untouched."""
    import shutil

    from optim import io as optim_io

    out = tmp_path / "o"
    shutil.copytree(small_clean, out)
    (out / "pareto.csv").unlink()
    before = {p.name: p.read_bytes() for p in (out / "chunks").iterdir()}
    proxy = types.SimpleNamespace(**{name: getattr(os, name) for name in dir(os) if not name.startswith("__")})
    proxy.replace = lambda src, dst: (_ for _ in ()).throw(OSError(errno.EROFS, os.strerror(errno.EROFS)))
    monkeypatch.setattr(optim_io, "os", proxy)
    status, _, err = cli("sweep", SMALL, "--out", out, "--quiet", "--resume")
    assert status == 2 and len(err.splitlines()) == 1 and "Read-only file system" in err
    assert {p.name: p.read_bytes() for p in (out / "chunks").iterdir()} == before
    assert _temporaries(out) == []
