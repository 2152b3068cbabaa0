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


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: subprocess kills, clusters, wheels, studies, benchmarks at small "
                                       "size; left out by `make check`, run by `make test`")
