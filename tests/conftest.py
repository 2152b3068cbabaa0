import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def drones():
    from optim import catalog

    return catalog.load_drones()


@pytest.fixture(scope="session")
def cells():
    from optim import catalog

    return catalog.load_cells()


@pytest.fixture(scope="session")
def published():
    import pandas as pd

    return pd.read_csv(ROOT / "studies" / "data" / "selection_paper_published.csv", comment="#", dtype={"table": str})


@pytest.fixture(scope="session")
def selection_paper():
    """The study script ``studies/selection_paper.py`` as a module."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("selection_paper", ROOT / "studies" / "selection_paper.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_cli(argv, capsys):
    """Run the optim CLI in-process; return (status, stdout, stderr)."""
    from optim.cli import main

    try:
        status = main(argv)
    except SystemExit as exc:  # argparse usage errors
        status = exc.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


@pytest.fixture
def cli(capsys):
    return lambda *argv: run_cli(list(map(str, argv)), capsys)


@pytest.fixture
def journeys(monkeypatch):
    """A one-item list counting the design-starts whose real-sun journeys are computed
    (:func:`optim.model.charging.lead_journey_time`, which the search calls through its module) [-]."""
    import numpy as np

    from optim.model import charging

    done, real = [0], charging.lead_journey_time

    def counted(*args, **kwargs):
        tjt = real(*args, **kwargs)
        done[0] += np.size(tjt)
        return tjt
    monkeypatch.setattr(charging, "lead_journey_time", counted)
    return done


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory):
    """Output folder of studies/specs/small.toml (4 scenarios), run once per test session."""
    from optim import sweep

    out = tmp_path_factory.mktemp("small-sweep") / "out"
    sweep.run_sweep(sweep.load_spec(ROOT / "studies" / "specs" / "small.toml"), out, progress=False, figures=False)
    return out


#: What a user catalog's drone names add in :func:`hostile_sweep`: markup plotly and HTML would read [-].
HOSTILE_NAME = ' <b>& <i>x</i> <a href="x">y</a> <!--<script>'


@pytest.fixture(scope="session")
def hostile_name():
    return HOSTILE_NAME


@pytest.fixture(scope="session")
def hostile_sweep(tmp_path_factory):
    """A sweep whose user drone catalog names its drones ``<bundled name> HOSTILE_NAME`` (one scenario)."""
    import re

    from optim import sweep

    folder = tmp_path_factory.mktemp("hostile-sweep")
    text = (ROOT / "catalogs" / "drones.csv").read_text(encoding="utf-8")
    text = re.sub(r"\n(\d+),([^,\n]*),", lambda m: f'\n{m[1]},"{m[2]}{HOSTILE_NAME.replace(chr(34), 2 * chr(34))}",', text)
    (folder / "drones.csv").write_text(text, encoding="utf-8")
    (folder / "spec.toml").write_text('[grid]\ndistance_km = [50]\npayload_kg = [0]\n[model]\nobjective = "tjt"\n'
                                      'panel_model = "paper"\n[catalogs]\ndrones = "drones.csv"\n'
                                      'drone_ids = [3, 6, 24]\ncell_ids = [25]\n')
    out = folder / "out"
    sweep.run_sweep(sweep.load_spec(folder / "spec.toml"), out, progress=False, figures=False)
    return out


@pytest.fixture(scope="session")
def chain_sweep(tmp_path_factory):
    """Output folder of a two-scenario sweep of the chain kernel (no E_A2G, no tjt-cost-energy front)."""
    from optim import sweep

    folder = tmp_path_factory.mktemp("chain-sweep")
    (folder / "chain.toml").write_text('[grid]\ndistance_km = [50, 100]\npayload_kg = [0]\n[catalogs]\n'
                                       'drone_ids = [3, 6, 24]\ncell_ids = [25]\n[run]\nkernel = "chain"\n')
    out = folder / "out"
    sweep.run_sweep(sweep.load_spec(folder / "chain.toml"), out, progress=False, figures=False)
    return out



#: Test files whose every test is slow (subprocess kills, clusters, wheels, studies, benchmarks at
#: small size, the browser, the whole-catalog cross-command agreement): `make check` leaves them out.
SLOW_FILES = {
    "test_agreement.py", "test_benchmarks.py", "test_examples.py", "test_hardening_dask.py",
    "test_hardening_faults.py", "test_packaging.py", "test_report_browser.py", "test_sweep_cluster.py",
    "test_sweep_dask.py", "test_sweep_large.py", "test_sweep_signals.py", "test_sweep_plots.py",
}
#: Single slow tests in otherwise quick files (name without parameters).
SLOW_TESTS = {
    "test_discrete_optimum_equals_exhaustive_ipopt", "test_clear_sky_tjt_never_below_constant_sun_and_limit_binds",
    "test_tampered_manifest_cannot_send_reads_or_writes_outside", "test_search_equals_brute_force_grid_on_200_instances",
    "test_quantile_never_below_constant_sun_at_the_same_peak", "test_exact_panel_equals_brute_force_grid_on_random_instances",
    "test_exact_panel_equals_ipopt_over_the_continuous_pair", "test_inner_battery_solve_equals_ipopt",
    "test_bisection_agrees_with_ipopt_on_random_sets", "test_a_whole_sweep_runs_no_code",
    "test_every_sweep_output_is_inside_out", "test_any_chunk_equals_the_search_scenario_by_scenario",
    "test_any_chain_chunk_equals_the_chain_model_scenario_by_scenario",
    "test_every_minute_of_a_year_matches_pvlib", "test_rotorcraft_design_optimum_is_the_battery_commands",
    "test_random_values_over_twelve_decades", "test_sweep_scenarios_unchanged_from_the_recorded_answers",
    "test_a_year_of_hourly_starts_is_refused_in_one_line", "test_the_year_refused_from_the_bound_is_refused_by_the_hop_bound_too",
    "test_the_lower_bound_never_exceeds_the_count_under_clear_sky_and_for_cost",
    # the heaviest of the quick lane when it passed 60 s again (1.7-2.3 s each)
    "test_failed_scenario_recorded_and_sweep_goes_on", "test_pareto_rows_nondominated_and_rest_dominated",
    "test_every_row_of_the_bundled_chunks", "test_identical_picks_on_the_cost_vs_tjt_chunk",
    "test_study_and_report_offer_every_format", "test_approx_agrees_with_qp",
    "test_a_numpy_sweep_resumes_as_the_list_sweep",  # two sweeps, 1-2 s
    # the heaviest when the quick lane reached 55 s with 1368 tests (1.1-1.9 s each on a quiet machine)
    "test_fronts_of_the_bundled_chunk_equal_the_scenario_fronts", "test_identical_bits",
    "test_simulate_chain_panel_model_catalog_is_run_designs_design", "test_cli_formats_and_bad_sql",
    "test_simulator_says_why_the_lead_tjt_is_infinite",
}


def pytest_collection_modifyitems(config, items):
    """Mark the slow tests (the `slow` marker is registered in pyproject.toml)."""
    for item in items:
        if item.path.name in SLOW_FILES or item.path.name.startswith("test_study_") \
                or item.originalname in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
