"""``optim study NAME|PATH|all``: run the batch studies (bundled in the package, or a script path).

Parses the flags and calls :func:`optim.run_study`; the studies are found by
:func:`optim.api_run.studies_dir` (``optim/studies`` of an installed wheel, else the checkout's
``studies/``).
"""

from __future__ import annotations


def register(sub):
    p = sub.add_parser("study", help="run a batch study (reproductions of the papers, cost-vs-tjt, ...)",
                       description="Run one bundled study by name or a study script by path, or all of them. "
                                   "Each writes only under its own output folder.")
    p.add_argument("name", metavar="NAME|PATH|all", help="study name (see the error of an unknown name), a study "
                                                        "script path, or 'all'")
    p.add_argument("--out", metavar="DIR", help="output folder (default studies/output/NAME, under the working "
                                                "directory when installed; with 'all': DIR/NAME)")
    p.add_argument("--small", action="store_true", help="run at a small size (seconds)")
    p.set_defaults(run=run)


def run(args):
    import optim

    optim.run_study(args.name, args.out, small=args.small,
                    on_done=lambda name, folder: print(f"{name}: wrote {folder}", flush=True))
    return 0
