"""The Eq. 3 check study runs on a small subset and writes its tables, figures and findings."""

import importlib.util

import pandas as pd


def load_study(root):
    spec = importlib.util.spec_from_file_location("eq3_check", root / "studies" / "eq3_check.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_small_study(root, tmp_path):
    out = load_study(root).main(out=tmp_path / "eq3", small=True)
    names = {p.name for p in out.iterdir()}
    assert names == {"catalog_100km.csv", "distance_grid.csv", "norway_march.csv", "difference.png",
                     "gantt_k1.png", "gantt_norway.png", "findings.md"}
    table = pd.read_csv(out / "catalog_100km.csv")
    assert (table["free_minus_eq3_h"].abs() < 1e-9).all()
    assert (table["k1_minus_eq3_h"] >= -1e-9).all() and table["k1_minus_eq3_h"].max() > 1.0
    assert (table["k1_minus_bound_h"] >= -1e-9).all()
    norway = pd.read_csv(out / "norway_march.csv")
    assert (norway["real_sun_tjt_h"] >= norway["eq3_h"] - 1e-9).all()
    assert norway["simulated_h"].iloc[0] == norway["real_sun_tjt_h"].iloc[0]
    text = (out / "findings.md").read_text()
    assert "Fastest design" in text and "K = 1" in text
    assert not any(p.name.endswith(".tmp") for p in out.iterdir())
