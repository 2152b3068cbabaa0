"""Command line of optim.

Only :mod:`argparse` is imported at start-up; every sub-command lives in
``optim/cli/<name>.py``: it parses its flags, calls the public API (:mod:`optim.api`, which
imports numpy, pandas and the solvers inside its functions) and prints, so that
``optim --help`` answers at once.

Errors a user can cause are reported as one line ``optim <command>: error: <message>`` on
stderr with exit status 2; nothing is written in that case. An error that names a library
parameter is reported under the flag that sets it (:mod:`optim.cli._errors`).
"""

from __future__ import annotations

import argparse
import importlib
import sys

from optim import __version__

#: Sub-commands in the order ``optim --help`` lists them.
COMMANDS = ("rank", "select", "battery", "design", "sweep", "study", "simulate", "report", "query")


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit with status 2."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser():
    parser = Parser(
        prog="optim",
        description="Design relay chains of small solar-recharging drones.",
        epilog="Run 'optim COMMAND --help' for the options of one command.",
    )
    parser.add_argument("--version", action="version", version=f"optim {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"optim.cli.{name}")
        except ModuleNotFoundError as exc:  # a command not installed in this build
            if exc.name != f"optim.cli.{name}":
                raise
            continue
        module.register(sub)
    return parser


def main(argv=None):
    """Entry point of the ``optim`` console script; returns the exit status."""
    from optim.cli._errors import describe
    from optim.errors import OptimError

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 0
    try:
        return int(args.run(args) or 0)
    except OptimError as exc:
        print(f"optim {args.command}: error: {describe(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"optim {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
