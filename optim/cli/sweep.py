"""``optim sweep SPEC.toml --out DIR [--engine local|dask]``: a chunked, resumable design-space sweep."""

from __future__ import annotations


def register(sub):
    p = sub.add_parser(
        "sweep", help="sweep a grid of scenarios (TOML spec) into per-scenario Pareto fronts",
        description="Evaluate every scenario of a TOML spec (the product of its grids), chunk by chunk, and write "
                    "designs.parquet, pareto.csv (tjt-cost and tjt-cost-energy fronts), figures and manifest.json. "
                    "The spec is validated in full before anything is written. With --engine dask the chunks are "
                    "tasks on a Dask cluster (a LocalCluster of --workers processes, or the scheduler at "
                    "--scheduler); the outputs are byte-identical to --engine local.",
    )
    p.add_argument("spec", metavar="SPEC.toml", help="sweep spec (see the optim.sweep module documentation)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (new, empty, or an earlier run with --resume)")
    p.add_argument("--resume", action="store_true", help="continue an interrupted run: keep its valid chunks")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.add_argument("--engine", choices=("local", "dask"), default="local",
                   help="local: in this process (default); dask: chunks as tasks on a Dask cluster")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="--engine dask: start a LocalCluster of N worker processes (default: the CPU count)")
    where.add_argument("--scheduler", metavar="ADDR",
                       help="--engine dask: use the running scheduler at ADDR, e.g. tcp://host:8786 (the output "
                            "folder must be on a file system every worker shares)")
    p.set_defaults(run=run)


def run(args):
    import optim
    from optim.errors import InputError

    if args.engine != "dask" and (args.workers is not None or args.scheduler is not None):
        raise InputError("--workers/--scheduler: allowed only with --engine dask")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers {args.workers}: allowed: an integer >= 1")
    result = optim.run_sweep(args.spec, args.out, resume=args.resume, progress=not args.quiet, engine=args.engine,
                             workers=args.workers, scheduler=args.scheduler)
    counts = result.manifest["counts"]
    if not args.quiet:
        print(f"{counts['scenarios']} scenarios, {counts['designs_rows']} design rows, "
              f"{counts['pareto_rows']['tjt-cost']} tjt-cost front rows: wrote {args.out}")
    return 0
