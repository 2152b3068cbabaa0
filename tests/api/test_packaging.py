"""Start-up cost of the command line, and the catalogs, studies and examples of a built, installed wheel."""

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest


def test_help_imports_nothing_heavy():
    code = ("import sys, optim.cli; optim.cli.build_parser().format_help(); "
            "heavy = {'numpy', 'pandas', 'scipy', 'cvxpy', 'casadi', 'matplotlib', 'pvlib', 'dask', 'numba'}; "
            "print(sorted(heavy & set(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_help_lists_commands():
    out = subprocess.run([sys.executable, "-m", "optim", "--help"], capture_output=True, text=True, check=True).stdout
    for command in ("rank", "select", "study"):
        assert command in out


def test_wheel_contains_catalogs_and_finds_them(root, tmp_path):
    wheel = _build_wheel(root, tmp_path)
    names = zipfile.ZipFile(wheel).namelist()
    assert "optim/catalogs/drones.csv" in names and "optim/catalogs/cells.csv" in names
    target = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(target)
    code = "from optim import catalog; print(catalog.catalog_dir(), len(catalog.load_drones()), len(catalog.load_cells()))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=tmp_path, env={"PYTHONPATH": str(target), "PATH": ""}).stdout
    folder, n_drones, n_cells = out.split()
    assert folder == str(target / "optim" / "catalogs") and (n_drones, n_cells) == ("54", "25")


def _build_wheel(root, folder):
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                            "-w", str(folder), str(root)], capture_output=True, text=True)
    if build.returncode != 0:  # hatchling not in this environment: build in isolation
        build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(folder), str(root)],
                               capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    return next(folder.glob("optim-*.whl"))


@pytest.mark.slow
def test_installed_wheel_runs_the_studies_and_an_example(root, tmp_path):
    """Build the wheel, install it into a fresh virtual environment, run studies and an example elsewhere.

    The fresh environment has no system site-packages. The wheel is installed with ``--no-deps``;
    the third-party dependencies (numpy, pandas, ...) come from this test's own environment through
    a ``.pth`` file that appends its site-packages *after* the fresh one, so ``optim`` itself is
    imported from the installed wheel (checked), never from the checkout. Every command runs in a
    temporary folder outside the checkout, with no PYTHONPATH.
    """
    import sysconfig

    wheel = _build_wheel(root, tmp_path / "dist")
    names = zipfile.ZipFile(wheel).namelist()
    assert {f"optim/studies/{p.name}" for p in (root / "studies").glob("*.py")} <= set(names)
    assert "optim/studies/data/selection_paper_published.csv" in names
    assert not [n for n in names if n.startswith("optim/studies/output/")]
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    python, optim_exe = venv / "bin" / "python", venv / "bin" / "optim"
    install = subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", "--no-index", str(wheel)],
                             capture_output=True, text=True)
    assert install.returncode == 0, install.stderr
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    Path(site, "zz_shared_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n", encoding="utf-8")
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {"PATH": f"{venv / 'bin'}:/usr/bin:/bin", "HOME": str(tmp_path), "MPLBACKEND": "Agg"}

    def run(*argv):
        done = subprocess.run(list(map(str, argv)), cwd=work, env=env, capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, (argv, done.stdout, done.stderr)
        return done.stdout

    where = run(python, "-c", "import optim, optim.api_run as a; print(optim.__file__); print(a.studies_dir())")
    module, studies = where.split()
    assert module.startswith(site) and studies == str(Path(site) / "optim" / "studies")
    out = run(optim_exe, "study", "selection-paper", "--small")  # default folder: ./studies/output/NAME
    assert (work / "studies" / "output" / "selection_paper" / "table3.csv").is_file(), out
    assert not (Path(site) / "optim" / "studies" / "output").exists()  # never inside the installation
    out = run(optim_exe, "study", "all", "--small", "--out", work / "all")
    for name in (p.stem.replace("_", "-") for p in (root / "studies").glob("*.py")):
        assert f"{name}: wrote" in out and (work / "all" / name).is_dir()
    run(python, root / "examples" / "battery_study.py", work / "example")
    assert (work / "example" / "battery_study.csv").is_file()
