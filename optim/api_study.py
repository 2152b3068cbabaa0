"""The public Python API of the batch studies: the bundled ones by name, or a study script by path.

Split from :mod:`optim.api_run` (re-exported there and as ``optim.run_study``,
``optim.study_names``); only the standard library is imported at start-up. A study is a script
with ``main(out=..., small=...)``: the reproductions of the selection paper [1] and the battery
paper [2], the cost-vs-TJT study and the others of ``studies/``.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long Range
   Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, the battery-weight paper (full entry in
   :mod:`optim.model.link`).
"""

from __future__ import annotations

from pathlib import Path

from optim.errors import InputError


def studies_dir():
    """The folder of the bundled studies: ``optim/studies`` of an installed wheel, else the checkout's [-]."""
    from importlib import resources

    packaged = Path(str(resources.files("optim") / "studies"))
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[1] / "studies"


def bundled_instead(path, folder):
    """The file of ``folder`` named as ``path``, where ``path`` does not exist and that file does.

    A command of the README run outside the checkout (``optim sweep studies/specs/small.toml``
    after a ``pip install``) names a file that ships inside the package; the error says where.

    Parameters
    ----------
    path : str or Path
        The file asked for [-].
    folder : Path
        A folder of bundled files (:func:`studies_dir` or its ``specs``) [-].

    Returns
    -------
    Path or None
        The bundled file of that name, or None where ``path`` exists or nothing of its name is bundled [-].
    """
    path = Path(path)
    if path.exists():
        return None
    bundled = Path(folder) / path.name
    return bundled if bundled.is_file() and bundled.resolve() != path.resolve() else None


def installed_studies():
    """True when the studies come from the installed package, not a checkout [-]."""
    return studies_dir().parent.name == "optim"


def study_names():
    """Names of the bundled studies (``studies/*.py`` with a ``main``), hyphenated [-]."""
    folder = studies_dir()
    if not folder.is_dir():
        return []
    return sorted(p.stem.replace("_", "-") for p in folder.glob("*.py")
                  if not p.name.startswith("_") and "def main(" in p.read_text(encoding="utf-8"))


def _load_study(path):
    import importlib.util

    spec = importlib.util.spec_from_file_location(f"optim_study_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not callable(getattr(module, "main", None)):
        raise InputError(f"{path}: a study script must define main(out=None, small=False)")
    return module


def study_targets(name):
    """``[(name, path)]`` of a study name, a study script path, or ``"all"`` [-]."""
    names = study_names()
    folder = studies_dir()
    if name == "all":
        return [(n, folder / f"{n.replace('-', '_')}.py") for n in names]
    candidate = Path(name)
    if candidate.suffix == ".py":
        if not candidate.is_file():
            bundled = bundled_instead(candidate, folder)
            also = "" if bundled is None else f"; a study of that name is bundled: {bundled.stem.replace('_', '-')}"
            raise InputError(f"{candidate}: no such study script{also}")
        return [(candidate.stem.replace("_", "-"), candidate)]
    key = str(name).replace("_", "-")
    if key in names:
        return [(key, folder / f"{key.replace('-', '_')}.py")]
    raise InputError(f"study '{name}': unknown; allowed: {', '.join(names + ['all'])} or a path to a .py file")


def run_study(name, out=None, *, small=False, on_done=None):
    """Run one bundled study, a study script, or all of them.

    Parameters
    ----------
    name : str or Path
        Study name (:func:`study_names`), path of a script defining ``main(out, small)``, or ``"all"`` [-].
    out : str or Path, optional
        Output folder (with ``"all"``: one sub-folder per study). By default each study's own
        ``studies/output/NAME``; for an installed package ``./studies/output/NAME`` under the
        working directory, never inside the installation [-].
    small : bool
        Run at a small size (seconds) [-].
    on_done : callable, optional
        Called with ``(name, folder)`` as each study ends [-].

    Returns
    -------
    list of tuple
        ``(name, output folder)`` per study run [-].
    """
    targets = study_targets(name)
    done = []
    for study, path in targets:
        folder = None
        if out is not None:
            folder = Path(out) / study if name == "all" else Path(out)
        elif path.parent == studies_dir() and installed_studies():
            folder = Path.cwd() / "studies" / "output" / study.replace("-", "_")
        done.append((study, _load_study(path).main(out=folder, small=small)))
        if on_done is not None:
            on_done(*done[-1])
    return done
