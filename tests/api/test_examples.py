"""The batch scripts of examples/ run as a user runs them (a fresh process, an output folder argument)."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

PNG = b"\x89PNG\r\n\x1a\n"


def _run(root, name, out):
    run = subprocess.run([sys.executable, str(root / "examples" / f"{name}.py"), str(out)], capture_output=True,
                         text=True, timeout=600, cwd=out.parent)
    assert run.returncode == 0, run.stderr
    assert f"wrote {out}" in run.stdout
    return out


def test_examples_folder_holds_the_four_scripts(root):
    assert {p.stem for p in (root / "examples").glob("*.py")} >= {"distance_sweep", "user_catalog", "battery_study",
                                                                 "sweep_and_query"}


def test_distance_sweep(root, tmp_path):
    out = _run(root, "distance_sweep", tmp_path / "ds")
    designs, best = pd.read_csv(out / "designs.csv"), pd.read_csv(out / "best.csv")
    assert (out / "distance_sweep.png").read_bytes()[:8] == PNG
    # one best row per distance, the fastest design of that distance
    assert best["distance_km"].tolist() == sorted(designs["distance_km"].unique())
    assert np.allclose(best["tjt_h"], designs.groupby("distance_km")["tjt_h"].min().to_numpy())
    assert best["tjt_h"].is_monotonic_increasing  # a longer chain never builds faster


def test_user_catalog(root, tmp_path):
    out = _run(root, "user_catalog", tmp_path / "uc")
    ranking, designs = pd.read_csv(out / "ranking.csv"), pd.read_csv(out / "designs.csv")
    assert set(ranking["drone"]) == {"Scout S1", "Scout S2", "Hopper H"}
    assert set(designs["drone"]) <= set(ranking["drone"]) and len(designs) > 0
    assert (designs["tjt_h"] <= 24).all()  # the script's max_tjt_h


def test_battery_study(root, tmp_path):
    out = _run(root, "battery_study", tmp_path / "bs")
    table = pd.read_csv(out / "battery_study.csv")
    assert (out / "battery_study.png").read_bytes()[:8] == PNG
    assert (table["status"] == "optimal").all()
    for _, group in table.groupby("height_m"):
        # a higher specific energy moves the optimum to a heavier battery ([2], Eq. 14) and more energy
        assert group["battery_mass_kg"].is_monotonic_increasing and group["e_a2g_J"].is_monotonic_increasing
    assert table["battery_mass_kg"].max() < 100.0  # interior optima, not the bound


@pytest.mark.parametrize("name", ["battery_study"])
def test_examples_default_to_a_temporary_folder(root, tmp_path, name):
    run = subprocess.run([sys.executable, str(root / "examples" / f"{name}.py")], capture_output=True, text=True,
                         timeout=600, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert list(tmp_path.iterdir()) == []  # nothing in the working directory


def test_sweep_and_query(root, tmp_path):
    out = _run(root, "sweep_and_query", tmp_path / "sq")
    cheapest, pareto = pd.read_csv(out / "cheapest.csv"), pd.read_csv(out / "sweep" / "pareto.csv")
    # the SQL answer re-derived with pandas from pareto.csv: the cheapest cost-front design per scenario
    front = pareto[pareto["front"] == "tjt-cost"].sort_values(["cost_usd", "tjt_h"], kind="stable")
    expected = front.groupby(["distance_km", "max_tjt_h"], sort=True).head(1).sort_values(["distance_km", "max_tjt_h"])
    assert len(cheapest) == 6 * 3  # every grid point of the script's numpy grid has a feasible chain
    assert cheapest["distance_km"].tolist() == expected["distance_km"].tolist()
    assert cheapest["drone"].tolist() == expected["drone"].tolist()
    assert np.array_equal(cheapest["cost_usd"].to_numpy(), expected["cost_usd"].to_numpy())
    assert (cheapest["tjt_h"] <= cheapest["max_tjt_h"] + 0.005).all()  # tjt_h is rounded to 0.01 h in the query
    assert (out / "report.html").read_text(encoding="utf-8").lstrip().lower().startswith("<!doctype html")
