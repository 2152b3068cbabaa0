"""``optim study NAME|PATH|all``: run the batch studies (bundled in the package, or a script path).

Parses the flags and calls :func:`optim.run_study`; the studies are found by
:func:`optim.api_study.studies_dir` (``optim/studies`` of an installed wheel, else the checkout's
``studies/``).
"""

from __future__ import annotations

from optim.cli._common import OUTPUT_FOLDER_HELP, add_format


def register(sub):
    from optim.api_study import study_names

    p = sub.add_parser("study", help="run a batch study (reproductions of the papers, cost-vs-tjt, ...)",
                       description="Run one bundled study by name or a study script by path, or all of them. "
                                   "Each writes only under its own output folder.")
    p.add_argument("name", metavar="NAME|PATH|all", help=f"a bundled study ({', '.join(study_names())}), a study "
                                                        "script path, or 'all'")
    p.add_argument("--out", metavar="DIR", help="output folder (default studies/output/NAME, under the working "
                                                f"directory when installed; with 'all': DIR/NAME); {OUTPUT_FOLDER_HELP}")
    p.add_argument("--small", action="store_true", help="run at a small size (seconds)")
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    import time

    import optim

    done, t0 = [], [time.perf_counter()]

    def on_done(name, folder):
        now = time.perf_counter()
        done.append({"study": name, "folder": str(folder), "seconds": now - t0[0]})
        t0[0] = now
        if args.format == "table":  # progress as each study ends; csv and json print one table at the end
            print(f"{name}: wrote {folder}", flush=True)

    optim.run_study(args.name, args.out, small=args.small, on_done=on_done)
    if args.format != "table":
        import pandas as pd

        from optim.cli.tables import emit

        emit(pd.DataFrame(done, columns=["study", "folder", "seconds"]), args.format)
    return 0
