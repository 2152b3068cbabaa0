"""``optim sweep SPEC.toml --out DIR [--engine local|dask]``: a chunked, resumable design-space sweep."""

from __future__ import annotations


def register(sub):
    from optim.cli._common import OUTPUT_FOLDER_HELP

    p = sub.add_parser(
        "sweep", help="sweep a grid of scenarios (TOML spec) into per-scenario Pareto fronts",
        description="Evaluate every scenario of a TOML spec (the product of its grids), chunk by chunk, and write "
                    "designs.parquet, pareto.csv (tjt-cost and tjt-cost-energy fronts), figures, manifest.json and report.html. "
                    "The spec is validated in full before anything is written; one sweep at a time writes into a folder, and "
                    "Ctrl-C or SIGTERM stops it cleanly, to be continued with --resume. With --engine dask the chunks are "
                    "tasks on a Dask cluster (a LocalCluster of --workers processes, or the scheduler at "
                    "--scheduler); the outputs are byte-identical to --engine local.",
    )
    p.add_argument("spec", metavar="SPEC.toml", help="sweep spec (see the optim.sweep module documentation)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (new, empty, or an earlier run with --resume); "
                                                              f"{OUTPUT_FOLDER_HELP}")
    p.add_argument("--resume", action="store_true", help="continue an interrupted run: keep its valid chunks")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.add_argument("--format", choices=("table", "csv", "json"), default="table",
                   help="the closing counts as a line (table, default) or one csv/json row on stdout")
    p.add_argument("--no-report", dest="report", action="store_false",
                   help="do not write DIR/report.html at the end (see optim report)")
    p.add_argument("--no-figures", dest="figures", action="store_false",
                   help="skip the PNG front figures drawn at the end (about half of a small search sweep's time); "
                        "the other files are the same")
    p.add_argument("--engine", choices=("local", "dask"), default="local",
                   help="local: in this process (default); dask: chunks as tasks on a Dask cluster")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="--engine dask: start a LocalCluster of N worker processes (default: the CPU count)")
    where.add_argument("--scheduler", metavar="ADDR",
                       help="--engine dask: use the running scheduler at ADDR, e.g. tcp://host:8786 (the output "
                            "folder must be on a file system every worker shares)")
    p.set_defaults(run=run)


#: What to do about an output folder that cannot take the sweep, in flags.
_REMEDIES = {"other": "use another --out", "other-or-empty": "use another --out or empty it",
             "resume-or-other": "use --resume or another --out", "wait-or-other": "wait for it or use another --out"}


class _Bar:
    """A progress bar on a terminal, redrawn in place after every chunk."""

    def __init__(self, stream):
        self.stream = stream

    def __call__(self, p):
        from optim.sweep.progress import describe

        if p.final:
            self.stream.write("\n" + describe(p) + "\n")
        else:
            width = 30
            filled = int(width * p.chunks_done / max(p.chunks_total, 1))
            self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {describe(p)}\x1b[K")
        self.stream.flush()


def progress_for(stream, quiet):
    """The sweep's progress reporter: none when quiet, a bar on a terminal, else a line every 5 s."""
    from optim.sweep.progress import Lines

    if quiet:
        return None
    if hasattr(stream, "isatty") and stream.isatty():
        return _Bar(stream)
    return Lines(stream, every_s=5.0)


def run(args):
    import sys
    from pathlib import Path

    import optim
    from optim.errors import InputError
    from optim.sweep import OutDirError
    from optim.sweep.stop import Interrupted

    if args.engine != "dask" and (args.workers is not None or args.scheduler is not None):
        raise InputError("--workers/--scheduler: allowed only with --engine dask")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers {args.workers}: allowed: an integer >= 1")
    try:
        result = optim.run_sweep(args.spec, args.out, resume=args.resume,
                                 progress=progress_for(sys.stderr, args.quiet), engine=args.engine,
                                 workers=args.workers, scheduler=args.scheduler, figures=args.figures)
    except OutDirError as exc:
        remedy = "" if exc.remedy is None else f"; {_REMEDIES[exc.remedy]}"
        raise InputError(f"{exc.problem}{remedy}") from None
    except Interrupted as exc:
        print(f"\noptim sweep: {exc.describe()}, kept in {args.out}; resume with --resume", file=sys.stderr)
        return exc.exit_code
    counts = result.manifest["counts"]
    if args.report:
        try:
            optim.write_report(args.out)
        except KeyboardInterrupt:
            print(f"\noptim sweep: the sweep is complete in {args.out}; report.html not written (optim report "
                  f"{args.out} writes it)", file=sys.stderr)
            return 130
        except Exception as exc:  # noqa: BLE001 - the sweep's files are whole: say so in one line, exit non-zero
            print(f"optim sweep: the sweep is complete in {args.out}, but report.html was not written "
                  f"({type(exc).__name__}: {exc}); retry with optim report {args.out}, or skip it with --no-report",
                  file=sys.stderr)
            return 1
    if args.format != "table":  # one row of counts, the same facts as the table line
        import pandas as pd

        from optim.cli.tables import emit

        row = {"out": str(args.out), "scenarios": counts["scenarios"], "designs_rows": counts["designs_rows"],
               **{f"pareto_rows_{k}": v for k, v in counts["pareto_rows"].items()},
               "report": str(Path(args.out) / "report.html") if args.report else None}
        emit(pd.DataFrame([row]), args.format)
    elif not args.quiet:
        report = ", report.html" if args.report else ""
        print(f"{counts['scenarios']} scenarios, {counts['designs_rows']} design rows, "
              f"{counts['pareto_rows']['tjt-cost']} tjt-cost front rows: wrote {args.out}{report}")
    return 0
