"""The robust-design study runs on a small window and writes its tables, figure and findings."""

import importlib.util

import numpy as np
import pandas as pd


def load_study(root):
    spec = importlib.util.spec_from_file_location("robust_design", root / "studies" / "robust_design.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_small_study(root, tmp_path):
    out = load_study(root).main(out=tmp_path / "robust", small=True)
    names = {p.name for p in out.iterdir()}
    assert names == {"rankings.csv", "rank_changes.csv", "tjt_distribution.png", "findings.md"}
    table = pd.read_csv(out / "rankings.csv")
    assert set(table["payload_kg"]) == {0.0, 0.2}
    # every real-sun TJT is at least Eq. 3 at 1000 W/m2 (clear sky and the TMY never exceed it at
    # Sand Point) and the P90 at least the median
    for col in ("clear_sky_h", "tmy_p50_h", "tmy_p90_h"):
        assert (table[col] >= table["constant_h"]).all()
    assert (table["tmy_p90_h"] >= table["tmy_p50_h"] - 1e-9).all()
    # Table 4 of [1] at 0 kg: Yuneec Mantis Q first under endless sunshine, 3 drones, TJT 13.99 h
    # (printed to 0.01 h, so within 0.005 h)
    zero = table[table["payload_kg"] == 0.0].sort_values("constant_h")
    first = zero.iloc[0]
    assert first["drone"] == "Yuneec Mantis Q" and first["hops"] == 3
    assert abs(first["constant_h"] - 13.99) <= 0.005
    changes = pd.read_csv(out / "rank_changes.csv")
    assert set(changes["ranking"]) == {"clear_sky", "tmy_p50", "tmy_p90"}
    assert np.all(changes["ranks_changed"] >= 0) and np.all(changes["ranks_changed"] <= changes["designs"])
    text = (out / "findings.md").read_text()
    assert "TMY: dates matched by month, day, hour" in text and "tjt_distribution.png" in text
    assert not any(p.name.endswith(".tmp") for p in out.iterdir())
