"""The selection-paper study writes every table and figure under its own folder."""

import importlib.util

import pandas as pd


def _load(root):
    spec = importlib.util.spec_from_file_location("selection_paper", root / "studies" / "selection_paper.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_study_writes_tables_and_figures(root, tmp_path):
    out = _load(root).main(out=tmp_path / "sp", small=True)
    names = {p.name for p in out.iterdir()}
    assert {f"table{i}.csv" for i in range(3, 10)} <= names
    assert {"fig5_tjt_matrix.png", "fig10_range_reduction.png", "summary.md"} <= names
    assert not [n for n in names if n.endswith(".tmp")]
    t3 = pd.read_csv(out / "table3.csv")
    assert len(t3) == 39 and t3["difference_h"].abs().max() < 0.005
    for png in ("fig5_tjt_matrix.png", "fig10_range_reduction.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    t8 = pd.read_csv(out / "table8.csv")
    assert t8["misprint"].tolist() == [False, True, False]
    assert list(tmp_path.iterdir()) == [tmp_path / "sp"]  # nothing outside its folder


def test_optim_study_runs_it_by_name(cli, tmp_path):
    status, out, err = cli("study", "selection-paper", "--out", tmp_path / "x", "--small")
    assert status == 0 and "selection-paper: wrote" in out
    assert (tmp_path / "x" / "table3.csv").is_file()
    status, out, err = cli("study", "no-such-study")
    assert status == 2 and "unknown; allowed:" in err
