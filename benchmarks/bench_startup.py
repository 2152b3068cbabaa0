"""Start-up of the commands people type, each in fresh processes (median of several runs):

- ``optim --help`` against ``python -c pass`` (the interpreter alone), target <= 0.3 s;
- ``optim design --distance 42`` (bundled catalogs, constant sun, the exact battery optimum of every
  design) against ``python -c "import numpy, pandas"`` (the imports no answer as a table avoids),
  target <= 0.5 s.
"""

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
    floor = _median_run([sys.executable, "-c", "import numpy, pandas"], repeats)
    design = _median_run([sys.executable, "-m", "optim", "design", "--distance", "42"], repeats)
    return [{"name": "optim --help start-up", "toolkit_s": tool, "baseline": "python -c pass", "baseline_s": base,
             "ratio": tool / base, "n": repeats, "note": f"target <= 0.3 s; measured {tool:.3f} s"},
            {"name": "optim design --distance 42, bundled catalogs", "toolkit_s": design,
             "baseline": "python -c 'import numpy, pandas'", "baseline_s": floor, "ratio": design / floor,
             "n": repeats, "note": f"target <= 0.5 s; measured {design:.3f} s, of which {floor:.3f} s the numpy and "
                                   f"pandas imports (pandas imports pyarrow)"}]
