"""The result classes of the API (optim/api_results.py): a short summary as repr, every frame a field."""

from __future__ import annotations

import pytest

import optim
from optim.sweep import store


@pytest.fixture(scope="module")
def design():
    return optim.run_design(distance_km=42)


def test_design_repr_is_a_summary_of_the_fields(design):
    text = repr(design)
    best = design.best.iloc[0]
    lines = text.splitlines()
    assert lines[0] == "DesignResult: D = 42 km, payload 0 kg, objective tjt"
    assert f"{len(design.designs)} designs evaluated, {len(design.feasible)} feasible" in text
    assert f"{len(design.skipped)} drones skipped" in text
    assert f"best: {best['drone']}, cell {best['cell_id']}, " in text
    assert f"tjt {best['tjt_h']:.4g} h" in text and f"{best['hops']} hops" in text
    assert f".designs ({len(design.designs)} rows)" in text
    assert len(lines) <= 6  # not the frames in full: the best frame alone is 10 rows x 24 columns


def test_design_repr_says_why_nothing_is_feasible():
    result = optim.run_design(distance_km=42, max_tjt_h=1)
    assert len(result.best) == 0 and result.infeasible
    assert f"no feasible design: {result.infeasible[0]}" in repr(result)
    assert result.infeasible[0].startswith("max_tjt_h excludes everything: it would have to be at least ")


def test_simulation_repr_quotes_the_summary():
    sim = optim.simulate_chain(drone="Yuneec Mantis Q", cell=25, distance_km=100)
    text = repr(sim)
    s = sim.summary
    assert text.startswith(f"SimulationResult: {s['model']}, cell {s['cell_id']}, D = 100 km")
    assert f"{s['hops']} hops, {s['flights']} flights" in text and f"tjt {s['tjt_h']:.4g} h" in text
    assert f".schedule ({len(sim.schedule)} rows)" in text


def test_sweep_repr_quotes_the_manifest(small_sweep):
    manifest = store.read_manifest(small_sweep)
    text = repr(optim.SweepResult(out=small_sweep, manifest=manifest))
    counts = manifest["counts"]
    assert text.startswith(f"SweepResult: {small_sweep} (complete, engine local)")
    assert f"{counts['scenarios']} scenarios in {counts['chunks']} chunks" in text
    assert f"{counts['designs_rows']} design rows" in text
    for front, rows in counts["pareto_rows"].items():
        assert f"{front} {rows} rows" in text


def test_results_are_the_classes_the_api_modules_name():
    from optim import api, api_run

    assert optim.DesignResult is api.DesignResult
    assert optim.SimulationResult is api_run.SimulationResult and optim.SweepResult is api_run.SweepResult


def test_readme_shows_the_repr_as_printed(root, design):
    text = (root / "README.md").read_text(encoding="utf-8")
    block = text.split(">>> optim.run_design(distance_km=42)\n", 1)[1].split("```", 1)[0]
    assert block.rstrip("\n") == repr(design)


def _shared_dtypes(result):
    pareto, designs = result.pareto(), result.designs()
    return ({c: str(pareto[c].dtype) for c in pareto.columns if c in designs.columns},
            {c: str(designs[c].dtype) for c in pareto.columns if c in designs.columns}, pareto, designs)


def test_sweep_pareto_has_the_dtypes_of_designs(small_sweep, tmp_path):
    """pareto.csv is text: .pareto() guessed its dtypes, so cost_usd was int64 in one sweep and float64 in the
    next, reason NaN where designs() has '', and an empty front all object."""
    manifest = store.read_manifest(small_sweep)
    got, want, pareto, designs = _shared_dtypes(optim.SweepResult(out=small_sweep, manifest=manifest))
    assert got == want and {"cost_usd", "distance_km", "reason", "hops"} <= set(got)
    assert (pareto["reason"] == "").all() and pareto["tied_design_ids"].dtype == designs["drone"].dtype
    spec = tmp_path / "none.toml"
    spec.write_text('[grid]\ndistance_km = [50]\nmax_tjt_h = [0.01]\n[model]\nobjective = "tjt"\n'
                    '[catalogs]\ndrone_ids = [3, 6]\ncell_ids = [25]\n')
    empty = optim.run_sweep(spec, tmp_path / "o", figures=False)
    got, want, pareto, _ = _shared_dtypes(empty)
    assert len(pareto) == 0 and got == want
