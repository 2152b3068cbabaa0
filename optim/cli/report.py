"""``optim report``: one self-contained HTML page of a sweep's fronts, table, schedules and facts."""

from __future__ import annotations

from optim.api_defaults import DEFAULTS
from optim.cli._common import OUTPUT_FILE_HELP, _number, add_format, positive_int


def non_negative_int(text):
    """An integer >= 0."""
    return _number(text, low=0, low_open=False, integer=True)


def register(sub):
    p = sub.add_parser(
        "report", help="write DIR/report.html: fronts, table, schedules and facts of a sweep",
        description="Write one self-contained HTML file (scripts inlined: it opens from a file or an "
                    "e-mail attachment, no network) for the output folder of 'optim sweep': the "
                    "cost-vs-TJT and E_A2G-vs-TJT fronts of the scenario chosen by its grid values, "
                    "with the paper's Table 8/9 designs marked; a sortable table of that front; the "
                    "chain-building schedule of a chosen design; the manifest's facts.",
    )
    p.add_argument("dir", metavar="DIR", help="output folder of 'optim sweep'")
    p.add_argument("--output", metavar="HTML", help=f"file to write (default DIR/report.html); {OUTPUT_FILE_HELP}")
    p.add_argument("--max-points", type=positive_int, default=DEFAULTS["report_max_points"], metavar="N",
                   help="most points drawn per chart; a larger front is thinned for display only, "
                        f"the table keeps every row (default {DEFAULTS['report_max_points']})")
    p.add_argument("--max-schedules", type=non_negative_int, default=DEFAULTS["report_max_schedules"], metavar="N",
                   help="most chain-building schedules embedded, cost-front designs in scenario order "
                        f"(default {DEFAULTS['report_max_schedules']}; 0: none)")
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    import os
    import time

    import optim

    t0 = time.perf_counter()
    path = optim.write_report(args.dir, args.output, max_points=args.max_points, max_schedules=args.max_schedules)
    size, seconds = os.path.getsize(path), time.perf_counter() - t0
    if args.format == "table":
        print(f"wrote {path} ({size / 1e6:.2f} MB, {seconds:.1f} s)")
    else:
        import pandas as pd

        from optim.cli.tables import emit

        emit(pd.DataFrame([{"report": str(path), "bytes": size, "seconds": seconds}]), args.format)
    return 0
