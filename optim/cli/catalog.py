"""``optim catalog show|path|validate``: see, copy and check the drone and solar-cell catalogs.

``path`` prints where the bundled files are (copy one to start your own), ``show`` prints a
catalog as a table, CSV (the file itself: metadata, header and rows) or JSON, ``validate``
checks a file as the other commands would read it and says how many rows it holds.
"""

from __future__ import annotations

from pathlib import Path

from optim.api_catalog import KINDS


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


def _rows(frame, fmt):
    """Print a frame as csv or json through the one table writer [-]."""
    from optim.cli import tables

    tables.emit(frame, fmt)


def _path(args):
    import optim

    paths = optim.catalog_paths(args.kind)
    if args.format != "table":
        _rows(paths, args.format)
        return 0
    for path in paths["path"]:
        print(path)
    return 0


def _show(args):
    import optim
    from optim.cli import tables as report

    frame = optim.catalog_table(args.kind, args.file)  # checked as the other commands read it
    path = args.file or optim.catalog_paths(args.kind)["path"].iloc[0]
    if args.format == "csv":
        print(Path(path).read_text(encoding="utf-8-sig"), end="")
        return 0
    if args.format == "json":
        print(report.to_json(report.records(frame)))
        return 0
    shown = frame.drop(columns=[c for c in frame.columns if "source" in c])

    report.emit(shown, "table", floatfmt="{:g}", title=f"{path} ({len(frame)} rows; the source columns: "
                                                        "--format csv)")
    return 0


def _validate(args):
    import optim

    row = optim.validate_catalog(args.file, args.kind, added=args.added)
    if args.format != "table":
        _rows(row, args.format)
        return 0
    verdict = row.iloc[0]
    if args.added:
        print(f"{args.file}: valid {verdict['kind']} catalog to add: {verdict['new_rows']} new rows, "
              f"{verdict['merged_rows']} {verdict['kind']} in the merged catalog")
        return 0
    version = "?" if verdict["version"] is None else verdict["version"]
    print(f"{args.file}: valid {verdict['kind']} catalog, {verdict['rows']} rows (version {version})")
    return 0
