"""``optim study NAME|PATH|all``: run the batch studies of ``studies/``."""

from __future__ import annotations

from pathlib import Path


def studies_dir():
    """The ``studies/`` folder of the checkout [-]."""
    return Path(__file__).resolve().parents[2] / "studies"


def available():
    """Names of the bundled studies (``studies/*.py`` with a ``main``), hyphenated [-]."""
    folder = studies_dir()
    if not folder.is_dir():
        return []
    return sorted(p.stem.replace("_", "-") for p in folder.glob("*.py")
                  if not p.name.startswith("_") and "def main(" in p.read_text(encoding="utf-8"))


def register(sub):
    p = sub.add_parser("study", help="run a batch study (reproductions of the papers, cost-vs-tjt, ...)",
                       description="Run one study of studies/ by name or path, or all of them. "
                                   "Each writes only under its own output folder.")
    p.add_argument("name", metavar="NAME|PATH|all", help="study name (see --list), a study script path, or 'all'")
    p.add_argument("--out", metavar="DIR", help="output folder (default studies/output/NAME; with 'all': DIR/NAME)")
    p.add_argument("--small", action="store_true", help="run at a small size (seconds)")
    p.set_defaults(run=run)


def _load(path):
    import importlib.util

    from optim.errors import InputError

    spec = importlib.util.spec_from_file_location(f"optim_study_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not callable(getattr(module, "main", None)):
        raise InputError(f"{path}: a study script must define main(out=None, small=False)")
    return module


def run(args):
    from optim.errors import InputError

    names = available()
    if args.name == "all":
        targets = [(n, studies_dir() / f"{n.replace('-', '_')}.py") for n in names]
    else:
        candidate = Path(args.name)
        if candidate.suffix == ".py":
            if not candidate.is_file():
                raise InputError(f"{candidate}: no such study script")
            targets = [(candidate.stem.replace("_", "-"), candidate)]
        elif args.name.replace("_", "-") in names:
            n = args.name.replace("_", "-")
            targets = [(n, studies_dir() / f"{n.replace('-', '_')}.py")]
        else:
            raise InputError(f"study '{args.name}': unknown; allowed: {', '.join(names + ['all'])} or a path to a .py file")
    for name, path in targets:
        module = _load(path)
        out = None
        if args.out:
            out = Path(args.out) / name if args.name == "all" else Path(args.out)
        folder = module.main(out=out, small=args.small)
        print(f"{name}: wrote {folder}")
    return 0
