"""Start-up cost of the command line and the catalogs inside a built wheel."""

import subprocess
import sys
import zipfile


def test_help_imports_nothing_heavy():
    code = ("import sys, optim.cli; optim.cli.build_parser().format_help(); "
            "heavy = {'numpy', 'pandas', 'scipy', 'cvxpy', 'casadi', 'matplotlib', 'pvlib', 'dask'}; "
            "print(sorted(heavy & set(sys.modules)))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_help_lists_commands():
    out = subprocess.run([sys.executable, "-m", "optim", "--help"], capture_output=True, text=True, check=True).stdout
    for command in ("rank", "select", "study"):
        assert command in out


def test_wheel_contains_catalogs_and_finds_them(root, tmp_path):
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                            "-w", str(tmp_path), str(root)], capture_output=True, text=True)
    if build.returncode != 0:  # hatchling not in this environment: build in isolation
        build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(root)],
                               capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    wheel = next(tmp_path.glob("optim-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    assert "optim/catalogs/drones.csv" in names and "optim/catalogs/cells.csv" in names
    target = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(target)
    code = "from optim import catalog; print(catalog.catalog_dir(), len(catalog.load_drones()), len(catalog.load_cells()))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=tmp_path, env={"PYTHONPATH": str(target), "PATH": ""}).stdout
    folder, n_drones, n_cells = out.split()
    assert folder == str(target / "optim" / "catalogs") and (n_drones, n_cells) == ("54", "25")
