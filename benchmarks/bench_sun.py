"""Real sun at constant-sun speed: ``optim design --sun clear-sky`` against constant sun, and a
clear-sky sweep's chunk computation in designs per second.

Rows:

- ``optim design clear-sky vs constant sun``: the wall time of the bundled-catalog command under
  Tromsø's clear sky from 15 March (journeys of up to 390 days, so a year of clear sky at one
  minute) over the same command under constant sun, each a fresh process (imports included:
  pvlib's is about 0.6 s of it); the runs alternate so that a busy machine slows both alike.
  Target ratio <= 3.
- ``clear-sky sweep designs/s``: every chunk of ``studies/specs/clear_sky.toml`` (48 scenarios,
  about 1.2 million designs) computed in this process from a cold start (the clear-sky series
  built once, as in a sweep's worker), nothing written; ratio = designs/s / 1e5, target >= 1.
  The baseline column is the same spec under constant sun.
- ``weather sweep designs/s``: the same for ``studies/specs/weather.toml`` (16 scenarios, about
  430,000 designs under the Sand Point TMY3 year, one start), target >= 1e5 designs/s.
"""

import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "studies" / "specs" / "clear_sky.toml"
WEATHER = ROOT / "studies" / "specs" / "weather.toml"
CLEAR_SKY = ["--sun", "clear-sky", "--site", "69.65,18.96", "--start", "2025-03-15T05:09Z"]
TARGET_RATE = 1e5


def _alternating(argvs, repeats):
    """Median wall time of each command [s], the commands run in turn ``repeats`` times."""
    times = [[] for _ in argvs]
    for _ in range(repeats):
        for argv, out in zip(argvs, times):
            t = time.perf_counter()
            subprocess.run(argv, check=True, capture_output=True)
            out.append(time.perf_counter() - t)
    return [statistics.median(t) for t in times]


def _chunks(spec, scenarios=None):
    """Wall time [s] and designs of the spec's chunks (or of ``scenarios`` only), caches cold."""
    from optim.design import robust
    from optim.sweep import kernels

    robust._IRRADIANCE.clear()
    t = time.perf_counter()
    if scenarios is None:
        n = sum(len(kernels.run_chunk(spec, c)[0]) for c in range(spec.n_chunks))
    else:
        n = sum(len(kernels.evaluate_scenario(spec, s)) for s in scenarios)
    return time.perf_counter() - t, n


def run(small=False):
    import dataclasses

    from optim.sweep.spec import load_spec

    design = [sys.executable, "-m", "optim", "design"]
    t_sun, t_const = _alternating([design + CLEAR_SKY, design], 1 if small else 5)
    rows = [{"name": "optim design clear-sky vs constant sun", "toolkit_s": t_sun,
             "baseline": "optim design (constant sun)", "baseline_s": t_const, "ratio": t_sun / t_const,
             "n": 1 if small else 5,
             "note": "target ratio <= 3; Tromsø from 2025-03-15T05:09Z, bundled catalogs, median of fresh processes"}]

    for title, path in (("clear-sky", SPEC), ("weather", WEATHER)):
        spec = load_spec(path)
        constant = dataclasses.replace(spec, model={k: v for k, v in spec.model.items()
                                                    if k not in ("sun", "site", "start", "weather")})
        scenarios = [0] if small else None  # --small: the first scenario only
        t_sweep, n_sweep = _chunks(spec, scenarios)
        t_base, n_base = _chunks(constant, scenarios)
        rate = n_sweep / t_sweep
        rows.append({"name": f"{title} sweep designs/s", "toolkit_s": t_sweep,
                     "baseline": "the same chunks under constant sun", "baseline_s": t_base,
                     "ratio": rate / TARGET_RATE, "n": n_sweep,
                     "note": f"target ratio >= 1 (1e5 designs/s); {rate:.3g} designs/s under {title}, "
                             f"{n_base / t_base:.3g} under constant sun; {spec.n_scenarios if scenarios is None else 1} "
                             f"scenarios of {path.name}, computed, not written"})
    return rows
