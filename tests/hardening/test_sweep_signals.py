"""Sweep outputs others can read, one sweep per folder, and a clean stop on SIGINT/SIGTERM.

- Files honour the umask: under umask 022 every output is ``-rw-r--r--`` (mkstemp alone gives
  ``0600``); under 077 they stay private.
- A second sweep into a folder a running sweep holds is refused with one line naming the other
  process (pid and host); the lock a SIGKILLed run leaves behind blocks nothing.
- SIGINT (Ctrl-C) and SIGTERM stop a sweep with exit 130 / 143, one line ending in 'resume with
  --resume', no temporary file, the manifest status ``interrupted``; the resumed run writes the
  same bytes as an uninterrupted one.
"""

import json
import os
import signal
import socket
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from optim import sweep
from optim.sweep.store import LOCK_NAME, OutDirError, SweepLock

from test_hardening_faults import N_CHUNKS, ROOT, SMALL, clean, spec_path  # noqa: F401 - fixtures shared
from test_hardening_faults import _run  # with --no-report
from test_hardening_faults import _sweep_cmd as _cmd


def _leftovers(out):
    """Temporary files and the lock, anywhere under ``out`` [-]."""
    return sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.name.endswith(".tmp") or p.name == LOCK_NAME)


# ---------------------------------------------------------------------------------------
# file modes
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_outputs_honour_the_umask(tmp_path, mask, mode):
    out = tmp_path / "run"
    command = [sys.executable, "-m", "optim", "sweep", str(SMALL), "--out", str(out), "--quiet"]  # with the report
    done = subprocess.run(["sh", "-c", f'umask {mask:03o} && exec "$@"', "sh", *command], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    files = [p for p in out.rglob("*") if p.is_file()]
    names = {p.name for p in files}
    assert {"manifest.json", "designs.parquet", "pareto.csv", "report.html", "chunk-00000.parquet",
            "front-00000.parquet", "fronts_cost_tjt.png"} <= names
    modes = {str(p.relative_to(out)): stat.filemode(p.stat().st_mode) for p in files}
    assert set(modes.values()) == {stat.filemode(stat.S_IFREG | mode)}, modes
    folders = {stat.S_IMODE(p.stat().st_mode) for p in [out, *out.rglob("*")] if p.is_dir()}
    assert folders == {0o777 & ~mask}


def test_atomic_write_keeps_umask_mode_and_leaves_nothing_on_failure(tmp_path):
    from optim import io

    old = os.umask(0o027)
    try:
        io.write_text(tmp_path / "a.txt", "x")
        with pytest.raises(RuntimeError):
            with io.atomic_path(tmp_path / "b.txt") as tmp:
                Path(tmp).write_text("half")
                raise RuntimeError("stop")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


# ---------------------------------------------------------------------------------------
# one sweep per folder
# ---------------------------------------------------------------------------------------
HOLDER = ("import sys, time; from optim.sweep.store import SweepLock\n"
          "lock = SweepLock(sys.argv[1]).acquire(); print('held', flush=True); time.sleep(300)\n")


def _holder(out):
    proc = subprocess.Popen([sys.executable, "-c", HOLDER, str(out)], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "held"
    return proc


def test_second_sweep_into_a_held_folder_is_refused_naming_the_holder(tmp_path):
    out = tmp_path / "run"
    proc = _holder(out)
    try:
        spec = sweep.load_spec(SMALL)
        for resume in (False, True):
            with pytest.raises(OutDirError) as err:
                sweep.run_sweep(spec, out, resume=resume)
            assert f"pid {proc.pid} on {socket.gethostname()}" in str(err.value)
            assert err.value.remedy == "wait-or-other"
        done = _run(SMALL, out, "--resume")
        assert done.returncode == 2
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and f"a running sweep holds it (pid {proc.pid} " in lines[0], done.stderr
        assert "wait for it or use another --out" in lines[0]
        assert "Traceback" not in done.stderr
        assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME]  # the refused runs wrote nothing
    finally:
        proc.kill()
        proc.wait(timeout=30)
        proc.stdout.close()


def test_stale_lock_of_a_killed_run_does_not_block(spec_path, clean, tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(_cmd(spec_path, out), cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while not (out / "chunks" / "front-00001.parquet").exists():
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.005)
        info = json.loads((out / LOCK_NAME).read_text())
        assert info["pid"] == proc.pid
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=60)
    assert not (clean / "report.html").exists()  # --no-report
    assert (out / LOCK_NAME).exists()  # stale: nobody holds it
    done = _run(spec_path, out, "--resume")
    assert done.returncode == 0, done.stderr
    assert (out / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()
    assert _leftovers(out) == []


def test_stale_lock_alone_counts_as_an_empty_folder(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / LOCK_NAME).write_text('{"pid": 1, "host": "elsewhere", "since": "2026-01-01T00:00:00+00:00"}\n')
    manifest = sweep.run_sweep(sweep.load_spec(SMALL), out, figures=False)
    assert manifest["status"] == "complete"
    assert not (out / LOCK_NAME).exists()


def test_lock_is_exclusive_within_one_process_too(tmp_path):
    with SweepLock(tmp_path):
        with pytest.raises(OutDirError, match=f"pid {os.getpid()} "):
            SweepLock(tmp_path).acquire()
    with SweepLock(tmp_path):  # released on exit: taken again
        pass
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------
# SIGINT and SIGTERM
# ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("signum, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_stops_cleanly_and_resume_is_identical(signum, code, spec_path, clean, tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(_cmd(spec_path, out), cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not (out / "chunks" / "front-00002.parquet").exists():
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.005)
        proc.send_signal(signum)
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        proc.kill()
        proc.communicate()
    assert proc.returncode == code, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    name = signal.Signals(signum).name
    assert lines[0].startswith(f"optim sweep: stopped by {name} after ") and lines[0].endswith("resume with --resume")
    assert "Traceback" not in stderr
    assert _leftovers(out) == []
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "interrupted"
    assert not (out / "pareto.csv").exists() and not (out / "designs.parquet").exists()
    kept = int(lines[0].split(" after ")[1].split(" of ")[0])
    assert 3 <= kept < N_CHUNKS
    done = _run(spec_path, out, "--resume")
    assert done.returncode == 0, done.stderr
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"]["chunks_kept"] == kept
    assert (out / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()
    assert (out / "designs.parquet").read_bytes() == (clean / "designs.parquet").read_bytes()


def test_library_stop_is_a_keyboard_interrupt_and_restores_handlers(tmp_path, monkeypatch):
    from optim.sweep import engines
    from optim.sweep.stop import Interrupted

    before = signal.getsignal(signal.SIGTERM)
    calls = []
    real = engines.run_chunk

    def stop_at_second(spec, index):
        calls.append(index)
        if index == 1:
            os.kill(os.getpid(), signal.SIGTERM)
        return real(spec, index)

    monkeypatch.setattr(engines, "run_chunk", stop_at_second)
    out = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt) as err:
        sweep.run_sweep(sweep.load_spec(SMALL), out, figures=False)
    assert isinstance(err.value, Interrupted) and err.value.signum == signal.SIGTERM
    assert err.value.chunks_done in (1, 2) and err.value.chunks_total == 4
    assert signal.getsignal(signal.SIGTERM) is before
    assert _leftovers(out) == []
    assert json.loads((out / "manifest.json").read_text())["status"] == "interrupted"


def test_the_dask_engines_workers_log_nothing_below_critical():
    """The one stop line above was, now and then on a loaded machine, 31 lines more: a worker whose
    scheduler had closed logged its failed heartbeat as an ERROR traceback. The LocalCluster of the
    dask engine (engines.local_cluster) keeps its processes to CRITICAL records."""
    code = ("import logging\n"
            "from dask.distributed import Client\n"
            "from optim.sweep.engines import local_cluster\n"
            "if __name__ == '__main__':\n"
            "    with local_cluster(1) as cluster, Client(cluster) as client:\n"
            "        client.run(lambda: logging.getLogger('distributed.worker').error('an error in a worker'))\n"
            "        client.run(lambda: logging.getLogger('distributed.worker').critical('a critical one'))\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "an error in a worker" not in done.stderr
    assert "a critical one" in done.stderr  # the check sees the workers' log


def test_ctrl_c_at_a_terminal_stops_a_dask_sweep_cleanly(spec_path, clean, tmp_path):
    """Ctrl-C reaches the whole process group, LocalCluster workers included: one line, no traceback."""
    out = tmp_path / "run"
    proc = subprocess.Popen(_cmd(spec_path, out, "--engine", "dask", "--workers", "2"), cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not (out / "chunks" / "front-00002.parquet").exists():
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)
        os.killpg(proc.pid, signal.SIGINT)  # as a terminal does
        _, stderr = proc.communicate(timeout=120)
    finally:
        proc.kill()
        proc.communicate()
    assert proc.returncode == 130, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].endswith("resume with --resume"), stderr
    assert _leftovers(out) == []
    done = _run(spec_path, out, "--resume")
    assert done.returncode == 0, done.stderr
    assert (out / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()
