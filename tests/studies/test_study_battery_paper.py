"""The battery-paper study writes its figures, tables and comparison."""

import importlib.util

import pandas as pd


def _load(root):
    spec = importlib.util.spec_from_file_location("battery_paper", root / "studies" / "battery_paper.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_study_small(tmp_path, root):
    out = _load(root).main(out=tmp_path / "bp", small=True)
    assert out == tmp_path / "bp"
    names = {"fig2.png", "fig2.csv", "fig3.png", "fig3.csv", "comparison.md"}
    assert names <= {p.name for p in out.iterdir()}
    for name in names:
        assert (out / name).stat().st_size > 0
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]
    fig2 = pd.read_csv(out / "fig2.csv")
    assert set(fig2["model"]) == {"exact", "approx"} and set(fig2["height_m"]) == {100.0, 300.0, 500.0}
    text = (out / "comparison.md").read_text()
    for needle in ("16.5 kg", "14.5 kg", "10.5 kg", "1.5 kg", "beyond 20 kg", "16.01 kg", "17.72 kg"):
        assert needle in text
