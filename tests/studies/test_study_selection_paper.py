"""The selection-paper study writes every table and figure under its own folder."""

import pandas as pd


def test_study_writes_tables_and_figures(selection_paper, tmp_path):
    out = selection_paper.main(out=tmp_path / "sp", small=True)
    names = {p.name for p in out.iterdir()}
    assert {f"table{i}.csv" for i in range(3, 10)} <= names
    assert {"fig5_tjt_matrix.png", "fig10_range_reduction.png", "summary.md"} <= names
    assert not [n for n in names if n.endswith(".tmp")]
    t3 = pd.read_csv(out / "table3.csv")
    assert len(t3) == 39 and t3["difference_h"].abs().max() < 0.005
    for name in ("no_by_flight_time", "no_by_battery", "no_by_range", "no_by_speed"):
        assert (t3[name] == t3[f"{name}_printed"]).all(), name  # the default tie rule, `partner`
    summary = (out / "summary.md").read_text()
    assert "tie rule `partner`" in summary and "156 of 156 printed entries reproduced" in summary
    assert "`catalog` 135, `tjt` 121" in summary and "changes 0 of these ranks" in summary
    for png in ("fig5_tjt_matrix.png", "fig10_range_reduction.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    t8 = pd.read_csv(out / "table8.csv")
    assert t8["misprint"].tolist() == [False, True, False]
    assert list(tmp_path.iterdir()) == [tmp_path / "sp"]  # nothing outside its folder


def test_study_script_takes_a_tie_rule(root, tmp_path):
    import subprocess
    import sys

    script = root / "studies" / "selection_paper.py"
    done = subprocess.run([sys.executable, script, "--out", tmp_path / "t", "--ties", "tjt"],
                          capture_output=True, text=True, cwd=root)
    assert done.returncode == 0, done.stderr
    t3 = pd.read_csv(tmp_path / "t" / "table3.csv").set_index("drone")
    assert t3.loc["Yuneec Mantis Q", ["no_by_speed", "no_by_speed_printed"]].tolist() == [33, 36]
    assert "tie rule `tjt`" in (tmp_path / "t" / "summary.md").read_text()
    done = subprocess.run([sys.executable, script, "--out", tmp_path / "u", "--ties", "random"],
                          capture_output=True, text=True, cwd=root)
    assert done.returncode == 2 and "invalid choice: 'random'" in done.stderr and not (tmp_path / "u").exists()


def test_optim_study_runs_it_by_name(cli, tmp_path):
    status, out, err = cli("study", "selection-paper", "--out", tmp_path / "x", "--small")
    assert status == 0 and "selection-paper: wrote" in out
    assert (tmp_path / "x" / "table3.csv").is_file()
    status, out, err = cli("study", "no-such-study")
    assert status == 2 and "unknown; allowed:" in err
