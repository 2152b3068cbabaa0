"""studies/specs/large.toml (>= 1e7 designs, run in full by make bench) at a small size: every grid cut
to its first two values. Killed with SIGKILL mid-run and resumed, pareto.csv is byte-identical."""

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

from optim import sweep

ROOT = Path(__file__).resolve().parents[2]
LARGE = ROOT / "studies" / "specs" / "large.toml"


def _small_copy(folder):
    text = LARGE.read_text()

    def first_two(match):
        values = [v.strip() for v in match.group(2).split(",")]
        return f"{match.group(1)}[{', '.join(values[:2])}]"

    text = re.sub(r"^(\w+ = )\[([^\]]*)\]", first_two, text, flags=re.M)
    text = text.replace("chunk_size = 200", "chunk_size = 4")
    path = folder / "large-small.toml"
    path.write_text(text)
    return path


def test_large_spec_small_size_killed_and_resumed(tmp_path):
    spec_path = _small_copy(tmp_path)
    spec = sweep.load_spec(spec_path)
    full = sweep.load_spec(LARGE)
    assert spec.kernel == full.kernel == "chain" and spec.n_scenarios == 2 ** 5 and spec.n_chunks == 8
    clean = tmp_path / "clean"
    sweep.run_sweep(spec, clean, progress=False)

    out = tmp_path / "killed"
    argv = [sys.executable, "-m", "optim", "sweep", str(spec_path), "--out", str(out), "--quiet"]
    proc = subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline:
        if (out / "chunks").is_dir() and len(list((out / "chunks").glob("front-*.parquet"))) >= 2:
            break
        time.sleep(0.001)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    assert not (out / "pareto.csv").exists()  # killed before the end
    done = subprocess.run(argv + ["--resume"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (out / "pareto.csv").read_bytes() == (clean / "pareto.csv").read_bytes()
    assert len((clean / "pareto.csv").read_text().splitlines()) > 1


def test_every_chunk_front_of_large_toml_is_already_merged():
    """The engines write a chain chunk's front as run_chunk returns it (ChainKernel.fresh_front): for
    each of large.toml's 53 chunks (10,560 scenarios, ties included) merging it alone changes
    nothing, rows, order and dtypes."""
    import pandas as pd

    from optim.sweep import kernels

    spec = sweep.load_spec(LARGE)
    kernel = kernels.kernel_of(spec)
    rows = 0
    for index in range(spec.n_chunks):
        front = sweep.run_chunk(spec, index)[1]
        assert kernel.fresh_front(front) is front
        pd.testing.assert_frame_equal(kernel.merge([front]), front, check_exact=True)
        rows += len(front)
    assert rows > 10_000
