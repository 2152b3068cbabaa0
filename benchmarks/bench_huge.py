"""Benchmark (``--huge`` only): a chain-kernel sweep of 1.03e9 designs, its rate and peak memory.

``large.toml`` with 100 distances (10 to 1000 km) and 29 panel areas (10 to 290 cm^2):
765,600 scenarios x 54 drones x 25 cells = 1.03e9 designs, ``chunk_size = 200``. ``optim sweep
--no-report`` runs in a fresh child (every file written: chunk files, designs.parquet,
pareto.csv), then ``optim report`` on its folder in another (time and peak in the note); the row
gives its wall time, designs/s and peak resident set size (``ru_maxrss`` of the child), target
under 400 MiB, against ``large.toml`` itself (1.4e7 designs) as the baseline. It needs about
1 GB of disk in the temporary folder and minutes.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_sweep import LARGE, _sweep_child, _tiny_spec  # noqa: E402  (benchmarks/bench_sweep.py)

#: Run by ``benchmarks/run.py --huge`` only.
HUGE = True


def _huge_spec(folder, small):
    distances = [10 * (k + 1) for k in range(3 if small else 100)]
    areas = [10 * (k + 1) for k in range(2 if small else 29)]
    text = (LARGE.read_text()
            .replace("distance_km = [10, 25, 50, 75, 100, 150, 200, 300, 400, 500]", f"distance_km = {distances}")
            .replace("panel_area_cm2 = [50, 100, 200, 400]", f"panel_area_cm2 = {areas}"))
    path = Path(folder) / "huge.toml"
    path.write_text(text)
    return path


def run(small=False):
    from optim import catalog, sweep
    from optim.design import fastchain

    per = fastchain.Catalog.from_frames(catalog.drones(), catalog.cells()).designs_per_scenario
    with tempfile.TemporaryDirectory() as tmp:
        path = _huge_spec(tmp, small)
        spec = sweep.load_spec(path)
        n = spec.n_scenarios * per
        ref = _tiny_spec(tmp, 2) if small else LARGE
        t_ref, rss_ref = _sweep_child(ref, Path(tmp) / "ref")
        n_ref = sweep.load_spec(ref).n_scenarios * per
        t, rss = _sweep_child(path, Path(tmp) / "huge")
        size = sum(p.stat().st_size for p in (Path(tmp) / "huge").rglob("*") if p.is_file())
        t_report, rss_report = _sweep_child(path, Path(tmp) / "huge", ("report", "{out}"))
    return [{"name": f"huge chain sweep, {n:.3g} designs (optim sweep, all files)", "toolkit_s": t,
             "baseline": f"{ref.name}, {n_ref:.3g} designs", "baseline_s": t_ref,
             "ratio": rss / rss_ref, "n": n,
             "note": f"{n / t / 1e6:.2f} M designs/s end to end; peak RSS {rss:.0f} MiB (target < 400) vs {rss_ref:.0f} "
                     f"MiB for {ref.name} (ratio = RSS ratio); {spec.n_chunks} chunks of {spec.chunk_size} scenarios; "
                     f"{size / 2**20:.0f} MiB written; then optim report: {t_report:.1f} s, peak RSS "
                     f"{rss_report:.0f} MiB"}]
