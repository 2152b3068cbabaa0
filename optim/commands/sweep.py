"""``optim sweep SPEC.toml --out DIR``: a chunked, resumable design-space sweep into Pareto fronts."""

from __future__ import annotations


def register(sub):
    p = sub.add_parser(
        "sweep", help="sweep a grid of scenarios (TOML spec) into per-scenario Pareto fronts",
        description="Evaluate every scenario of a TOML spec (the product of its grids), chunk by chunk, and write "
                    "designs.parquet, pareto.csv (tjt-cost and tjt-cost-energy fronts), figures and manifest.json. "
                    "The spec is validated in full before anything is written.",
    )
    p.add_argument("spec", metavar="SPEC.toml", help="sweep spec (see the optim.sweep module documentation)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (new, empty, or an earlier run with --resume)")
    p.add_argument("--resume", action="store_true", help="continue an interrupted run: keep its valid chunks")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(run=run)


def run(args):
    from optim import sweep

    spec = sweep.load_spec(args.spec)
    sweep.check_out_dir(spec, args.out, args.resume)
    manifest = sweep.run_sweep(spec, args.out, resume=args.resume, progress=not args.quiet)
    counts = manifest["counts"]
    if not args.quiet:
        print(f"{counts['scenarios']} scenarios, {counts['designs_rows']} design rows, "
              f"{counts['pareto_rows']['tjt-cost']} tjt-cost front rows: wrote {args.out}")
    return 0
