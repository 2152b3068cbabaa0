"""studies/cost_vs_tjt.py at its small size."""

import importlib.util
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[2]


def _module():
    spec = importlib.util.spec_from_file_location("study_cost_vs_tjt", ROOT / "studies" / "cost_vs_tjt.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_small_study(tmp_path):
    module = _module()
    out = module.main(out=tmp_path / "s", small=True)
    assert out == tmp_path / "s"
    png = out / "cost_vs_tjt.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    for name in ("findings.md", "best_per_drone.csv", "sweep/pareto.csv", "sweep/manifest.json"):
        assert (out / name).stat().st_size > 0, name
    best = pd.read_csv(out / "best_per_drone.csv")
    at100 = best[(best["distance_km"] == 100) & (best["payload_kg"] == 0) & best["on_front"]]
    assert ("Yuneec Mantis Q", 3) in set(zip(at100["drone"], at100["hops"]))
    text = (out / "findings.md").read_text()
    # the panel is chosen: at 100 km / 0 kg the front has more than one design, each panel fixed by a named
    # limit, and some below the range's upper bound
    front = pd.read_csv(out / "front.csv")
    f100 = front[(front["distance_km"] == 100) & (front["payload_kg"] == 0)]
    assert len(f100) >= 2 and (f100["panel_area_cm2"] < 2500).any()
    assert set(f100["panel_binding"]) <= {"max-tjt", "lift", "hop", "budget", "mtow", "area-min", "area-max"}
    assert "| 100 | 0 | " + str(len(f100)) + " | " in text
    assert "| 8 | Yuneec Mantis Q | 3 | 1800 | 1800 | 13.99 | yes |" in text
    assert "3750" in text
    # a second run reuses the sweep and gives the same front
    first = (out / "sweep" / "pareto.csv").read_bytes()
    module.main(out=out, small=True)
    assert (out / "sweep" / "pareto.csv").read_bytes() == first
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["sweep", "cost_vs_tjt.png", "findings.md", "best_per_drone.csv", "front.csv", "spec_small.toml",
         "study.json"])
