"""``optim query``: read-only SQL (DuckDB) over a sweep's designs, pareto and scenarios tables."""

from __future__ import annotations

from optim.cli._common import add_format


def register(sub):
    p = sub.add_parser(
        "query", help="run read-only SQL over a sweep's designs.parquet, pareto.csv and scenarios",
        description="Run SQL (DuckDB dialect) over the output folder of 'optim sweep'. Tables: "
                    "designs (designs.parquet), pareto (pareto.csv) and scenarios (one row per "
                    "scenario: grid values, n_designs, n_feasible, n_unpriced, statuses, reason, not_evaluated). "
                    "One SELECT or EXPLAIN statement runs (several are refused); nothing can be written. "
                    "Result columns named alike are renamed apart (a, a_1) with a warning on stderr; list, "
                    "struct and map values print as JSON text in every format.",
        epilog="example: optim query out \"SELECT drone, count(*) AS n FROM pareto "
               "WHERE front = 'tjt-cost' GROUP BY drone ORDER BY n DESC\"",
    )
    p.add_argument("dir", metavar="DIR", help="output folder of 'optim sweep'")
    p.add_argument("sql", metavar="SQL", help="the query: one statement (several, separated by ';', are refused)")
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    import optim
    from optim.cli import tables

    frame = optim.query_sweep(args.dir, args.sql)
    tables.warn("query", frame.attrs.get("warnings", ()))
    tables.emit(frame, args.format, floatfmt="{:.6g}")
    return 0
