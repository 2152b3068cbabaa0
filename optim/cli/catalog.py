"""``optim catalog show|path|validate``: see, copy and check the drone and solar-cell catalogs.

``path`` prints where the bundled files are (copy one to start your own), ``show`` prints a
catalog as a table, CSV (the file itself: metadata, header and rows) or JSON, ``validate``
checks a file as the other commands would read it and says how many rows it holds.
"""

from __future__ import annotations

from pathlib import Path

KINDS = ("drones", "cells")


def register(sub):
    p = sub.add_parser(
        "catalog", help="show, locate or validate the drone and solar-cell catalogs",
        description="See the bundled catalogs (Tables 1 and 2 of the selection paper), copy them, and check your "
                    "own before using it with --drones/--cells (replace) or --add-drones/--add-cells (add rows; "
                    "the '# catalog' and '# version' lines may then be left out).",
    )
    verbs = p.add_subparsers(dest="verb", metavar="show|path|validate", required=True)
    show = verbs.add_parser("show", help="print a catalog (bundled by default)")
    show.add_argument("kind", choices=KINDS, help="which catalog")
    show.add_argument("--file", metavar="PATH", help="a catalog file instead of the bundled one")
    show.add_argument("--format", choices=("table", "csv", "json"), default="table",
                      help="table (catalog units), csv (the file itself, to copy) or json (default table)")
    path = verbs.add_parser("path", help="print the path of the bundled catalog files")
    path.add_argument("kind", nargs="?", choices=KINDS, help="one of them (default: both)")
    path.add_argument("--format", choices=("table", "csv", "json"), default="table",
                      help="one path a line (table, default), or csv/json rows of kind and path")
    check = verbs.add_parser("validate", help="check a catalog file as the other commands read it")
    check.add_argument("--format", choices=("table", "csv", "json"), default="table",
                       help="the verdict as a line (table, default), or one csv/json row")
    check.add_argument("file", metavar="PATH", help="the catalog file")
    check.add_argument("--kind", choices=KINDS,
                       help="drones or cells (default: the '# catalog:' line, else the id column of the header)")
    check.add_argument("--added", action="store_true",
                       help="check it as --add-drones/--add-cells would: metadata lines optional, ids must not clash "
                            "with the bundled catalog")
    p.set_defaults(run=run)


def run(args):
    return {"show": _show, "path": _path, "validate": _validate}[args.verb](args)


def _bundled(kind):
    from optim import catalog

    return catalog.catalog_dir() / f"{kind}.csv"


def _rows(rows, fmt):
    """Print rows (dicts) as csv or json through the one table writer [-]."""
    import pandas as pd

    from optim.cli import tables

    tables.emit(pd.DataFrame(rows), fmt)


def _path(args):
    kinds = (args.kind,) if args.kind else KINDS
    if args.format != "table":
        _rows([{"kind": kind, "path": str(_bundled(kind))} for kind in kinds], args.format)
        return 0
    for kind in kinds:
        print(_bundled(kind))
    return 0


def _kind_of(path):
    """``drones`` or ``cells`` from the file's ``# catalog:`` line or its id column [-]."""
    from optim.errors import InputError

    try:
        lines = Path(path).read_text(encoding="utf-8-sig").splitlines()
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError as exc:  # worded as the loader words it
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start}); save the catalog as UTF-8 CSV") from None
    for line in lines:
        text = line.strip()
        if text.startswith("#"):
            key, _, value = text.lstrip("#").partition(":")
            if key.strip() == "catalog" and value.strip() in KINDS:
                return value.strip()
            continue
        if text:
            first = text.split(",")[0].strip()
            if first in ("drone_id", "cell_id"):
                return "drones" if first == "drone_id" else "cells"
            break
    raise InputError(f"{path}: cannot tell drones from cells (no '# catalog:' line, header not starting with "
                     "drone_id or cell_id); give --kind drones|cells", parameter="kind")


def _show(args):
    import pandas as pd

    from optim.cli import tables as report

    path = args.file or _bundled(args.kind)
    from optim import catalog

    (catalog.load_drones if args.kind == "drones" else catalog.load_cells)(path)  # check it first
    if args.format == "csv":
        print(Path(path).read_text(encoding="utf-8-sig"), end="")
        return 0
    # only an empty cell is missing, as the loader reads it: a model 'NA' or a source 'n/a' stays text
    frame = pd.read_csv(path, comment=None, skiprows=_meta_lines(path), encoding="utf-8-sig",
                        keep_default_na=False, na_values=[""])
    if args.format == "json":
        print(report.to_json(report.records(frame)))
        return 0
    shown = frame.drop(columns=[c for c in frame.columns if "source" in c])

    report.emit(shown, "table", floatfmt="{:g}", title=f"{path} ({len(frame)} rows; the source columns: "
                                                        "--format csv)")
    return 0


def _meta_lines(path):
    n = 0
    for line in Path(path).read_text(encoding="utf-8-sig").splitlines():
        if line.strip() and not line.strip().startswith("#"):
            break
        n += 1
    return n


def _validate(args):
    from optim import catalog

    kind = args.kind or _kind_of(args.file)
    if args.added:
        base = catalog.drones() if kind == "drones" else catalog.cells()
        frame = catalog.add_rows(base, args.file, kind)
        if args.format != "table":
            _rows([{"file": args.file, "kind": kind, "valid": True, "new_rows": len(frame) - len(base),
                    "merged_rows": len(frame)}], args.format)
            return 0
        print(f"{args.file}: valid {kind} catalog to add: {len(frame) - len(base)} new rows, "
              f"{len(frame)} {kind} in the merged catalog")
        return 0
    frame = (catalog.load_drones if kind == "drones" else catalog.load_cells)(args.file)
    meta = frame.attrs.get("catalog", {})
    if args.format != "table":
        _rows([{"file": args.file, "kind": kind, "valid": True, "rows": len(frame),
                "version": meta.get("version")}], args.format)
        return 0
    print(f"{args.file}: valid {kind} catalog, {len(frame)} rows (version {meta.get('version', '?')})")
    return 0
