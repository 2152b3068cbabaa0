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


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory):
    """Output folder of studies/specs/small.toml (4 scenarios), run once per test session."""
    from optim import sweep

    out = tmp_path_factory.mktemp("small-sweep") / "out"
    sweep.run_sweep(sweep.load_spec(ROOT / "studies" / "specs" / "small.toml"), out, progress=False, figures=False)
    return out

