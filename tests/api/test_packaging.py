"""What a built wheel and sdist hold, and a wheel installed into a fresh environment, run from elsewhere.

The start-up cost of ``optim --help`` is checked by ``tests/cli/test_cli_startup.py``.
"""

import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest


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


def test_wheel_metadata_has_the_package_version_and_the_license(root, tmp_path):
    """The version was written twice (pyproject.toml and optim/__init__.py), free to drift apart, and the
    MIT license had no text in the repository, the sdist or the wheel."""
    import optim

    wheel = _build_wheel(root, tmp_path)
    assert wheel.name == f"optim-{optim.__version__}-py3-none-any.whl"
    info = f"optim-{optim.__version__}.dist-info"
    with zipfile.ZipFile(wheel) as archive:
        metadata = archive.read(f"{info}/METADATA").decode()
        names = set(archive.namelist())
    assert f"\nVersion: {optim.__version__}\n" in metadata and "\nLicense: MIT\n" in metadata
    assert f"{info}/licenses/LICENSE" in names and "MIT License" in (root / "LICENSE").read_text(encoding="utf-8")
    assert {f"optim/studies/specs/{p.name}" for p in (root / "studies" / "specs").glob("*.toml")} <= names


def test_sdist_holds_every_tracked_file(root, tmp_path):
    """An sdist is a checkout for someone without git: it lacked docs/ (the README links it) and
    benchmarks/ (tests/benchmarks runs it), so its own test suite failed."""
    import optim

    tracked = subprocess.run(["git", "-C", str(root), "ls-files"], capture_output=True, text=True)
    if tracked.returncode != 0:
        pytest.skip(f"not a git checkout: {tracked.stderr.strip()}")
    expected = {n for n in tracked.stdout.splitlines() if not n.startswith(".ci/")}  # CI's entry point only
    sdist = _build_sdist(root, tmp_path)
    prefix = f"optim-{optim.__version__}/"
    assert sdist.name == f"optim-{optim.__version__}.tar.gz"
    with tarfile.open(sdist) as archive:
        members = {m.name.removeprefix(prefix) for m in archive.getmembers() if m.isfile()}
        info = archive.extractfile(prefix + "PKG-INFO").read().decode()
    assert sorted(expected - members) == []
    assert not [n for n in members if n.startswith(("studies/output/", "benchmarks/results/"))]
    assert f"\nVersion: {optim.__version__}\n" in info


def _build_sdist(root, folder):
    """The sdist as hatchling (the build backend) writes it; hatchling installed into FOLDER if missing."""
    env = None
    if subprocess.run([sys.executable, "-c", "import hatchling"], capture_output=True).returncode != 0:
        target = folder / "hatchling"
        install = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--target", str(target),
                                  "hatchling>=1.25"], capture_output=True, text=True)
        assert install.returncode == 0, install.stderr
        env = {"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"}
    build = subprocess.run([sys.executable, "-m", "hatchling", "build", "-t", "sdist", "-d", str(folder / "dist")],
                           cwd=root, env=env, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    return next((folder / "dist").glob("optim-*.tar.gz"))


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
    # the README's spec path names the checkout; elsewhere the error names the spec inside the installation
    missing = subprocess.run([str(optim_exe), "sweep", "studies/specs/small.toml", "--out", "s"], cwd=work, env=env,
                             capture_output=True, text=True)
    bundled = Path(site) / "optim" / "studies" / "specs" / "small.toml"
    assert missing.returncode == 2 and missing.stderr.endswith(f"a spec of that name is bundled: {bundled}\n")
    run(optim_exe, "sweep", bundled, "--out", work / "small", "--no-report", "--no-figures", "--quiet")
    assert (work / "small" / "pareto.csv").read_bytes() == _checkout_sweep(root, tmp_path / "checkout")


def _checkout_sweep(root, out):
    """pareto.csv of studies/specs/small.toml swept from the checkout in this process [bytes]."""
    import optim

    optim.run_sweep(root / "studies" / "specs" / "small.toml", out, figures=False)
    return (out / "pareto.csv").read_bytes()
    assert (work / "example" / "battery_study.csv").is_file()
