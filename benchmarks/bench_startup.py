"""``optim --help`` start-up time against ``python -c pass`` (the interpreter alone)."""

import statistics
import subprocess
import sys
import time


def _median_run(argv, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def run(small=False):
    repeats = 3 if small else 15
    base = _median_run([sys.executable, "-c", "pass"], repeats)
    tool = _median_run([sys.executable, "-m", "optim", "--help"], repeats)
    return [{"name": "optim --help start-up", "toolkit_s": tool, "baseline": "python -c pass", "baseline_s": base,
             "ratio": tool / base, "n": repeats, "note": f"target <= 0.3 s; measured {tool:.3f} s"}]
