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
import re
import sys

from optim import __version__

#: Sub-commands in the order ``optim --help`` lists them.
COMMANDS = ("rank", "select", "battery", "design", "sweep", "study", "simulate", "report", "query", "catalog")


#: Namespace attribute holding the destinations already given on this command line.
_GIVEN = "_optim_given"


class _StoreOnce(argparse._StoreAction):
    """``store`` that refuses a single-valued option given twice (argparse lets the last one win)."""

    def __call__(self, parser, namespace, values, option_string=None):
        given = getattr(namespace, _GIVEN, None)
        if given is None:
            given = {}
            setattr(namespace, _GIVEN, given)
        if option_string is not None and self.dest in given:
            first, before = given[self.dest]
            parser.error(f"{option_string} given twice ({first} {_shown(before)}, then {_shown(values)}); "
                         "give it once")
        given[self.dest] = (option_string, values)
        super().__call__(parser, namespace, values, option_string)


def _shown(values):
    return " ".join(map(str, values)) if isinstance(values, list) else str(values)


#: A negative number as a command-line value: ``-3``, ``-0.5``, ``-.5``, ``-1e3``, ``-2.5E-4``, and
#: a comma list that starts with one (a southern site ``-33.9,18.4[,ALT]``).
_NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_NEGATIVE_NUMBER = re.compile(rf"^-{_NUMBER}(?:,[-+]?{_NUMBER})*$")


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line naming the command, exit status 2.

    A single-valued option given twice is refused, and an unknown option of a sub-command is
    reported by that sub-command with the closest option it has (``did you mean --distance?``).
    A negative number in exponent form (``-1e3``, ``-2.5E-4``) is a value, as ``-1000`` is
    (argparse's own pattern knows only ``-1000`` and ``-0.5`` and took ``-1e3`` for an option), and
    so is a comma list starting with one (``--site -33.9,18.4``). An option is spelt in full
    (``--distanc`` is refused, with the option meant): a shortened name that works today would
    stop working, or change meaning, when an option of the same start is added.
    """

    def __init__(self, *args, **kwargs):
        kwargs["allow_abbrev"] = False  # every parser: the top level and each sub-command's (parser_class)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER
        self.register("action", None, _StoreOnce)
        self.register("action", "store", _StoreOnce)

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")

    def parse_known_args(self, args=None, namespace=None):
        namespace, extras = super().parse_known_args(args, namespace)
        if extras and " " in self.prog:  # a sub-command: report its own unknown arguments
            self.error(self._unknown(extras))
        return namespace, extras

    def _unknown(self, extras):
        import difflib

        listed = f"unrecognized arguments: {' '.join(extras)}"
        options = [o for o in extras if o.startswith("-") and o != "-"]
        if not options:
            return listed
        name = options[0].split("=", 1)[0]
        known = [s for s in self._option_string_actions if s.startswith("--")]
        close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        return listed + (f" ({name}: did you mean {close[0]}?)" if close else "")


def build_parser():
    from optim.cli._common import OUTPUT_RULE

    parser = Parser(
        prog="optim",
        description="Design relay chains of small solar-recharging drones.",
        epilog="Run 'optim COMMAND --help' for the options of one command. " + OUTPUT_RULE,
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
    if hasattr(args, _GIVEN):
        delattr(args, _GIVEN)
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
