"""Argument types and output helpers shared by the sub-commands (standard library only)."""

from __future__ import annotations

import argparse
import math


def _number(text, *, low=None, low_open=True, high=None, integer=False):
    try:
        value = int(text) if integer else float(text)
    except ValueError:
        kind = "an integer" if integer else "a number"
        raise argparse.ArgumentTypeError(f"'{text}' is not {kind}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"'{text}' is not finite")
    if low is not None and (value <= low if low_open else value < low):
        raise argparse.ArgumentTypeError(f"{text} is out of range: allowed {'>' if low_open else '>='} {low:g}")
    if high is not None and value > high:
        raise argparse.ArgumentTypeError(f"{text} is out of range: allowed <= {high:g}")
    return value


def positive(text):
    """A finite number > 0."""
    return _number(text, low=0.0)


def non_negative(text):
    """A finite number >= 0."""
    return _number(text, low=0.0, low_open=False)


def positive_int(text):
    """An integer >= 1."""
    return _number(text, low=1, low_open=False, integer=True)


def fraction(text):
    """A number in (0, 1]."""
    return _number(text, low=0.0, high=1.0)


#: The rule of every output path, as the help texts say it; :func:`optim.io.check_output_file` enforces the
#: first (a file an option names), the sweep and the studies make their folders (not imported: io is not needed
#: for --help).
OUTPUT_FILE_HELP = "its folder must exist: a missing one is refused, never made"
OUTPUT_FOLDER_HELP = "made if missing, with its parents"
OUTPUT_RULE = ("Output paths: the folder of a file an option names (report --output, simulate --gantt) must "
               "exist: a missing one is refused, never made; an output folder (sweep --out, study --out) is "
               f"{OUTPUT_FOLDER_HELP}.")

#: The cap on every price option, as optim.model.chain.MAX_PRICE_USD (not imported: it loads numpy).
PRICE_CAP = "at most 1e+12: more than any chain could cost"


def add_format(parser, default="table"):
    parser.add_argument(
        "--format", choices=("table", "csv", "json"), default=default,
        help=f"output format (default {default})",
    )


def add_catalogs(parser):
    group = parser.add_argument_group(
        "catalogs", "Replace a catalog (--drones, --cells) or add your rows to it (--add-drones, --add-cells: a "
                    "drone with a catalog model name replaces that row; a clashing id is refused; the '# catalog' "
                    "and '# version' lines may be left out). 'optim catalog show|path|validate' shows the files.")
    group.add_argument("--drones", metavar="PATH", help="drone catalog CSV (default: bundled catalogs/drones.csv)")
    group.add_argument("--cells", metavar="PATH", help="solar-cell catalog CSV (default: bundled catalogs/cells.csv)")
    group.add_argument("--add-drones", metavar="PATH", help="drones added to the catalog (your own)")
    group.add_argument("--add-cells", metavar="PATH", help="cells added to the catalog (your own)")


def catalogs(args):
    """The ``drones=``, ``cells=`` arguments of the API for ``--drones/--cells/--add-drones/--add-cells``.

    Paths are passed as they are (the API caches them); with an addition, the merged frame
    (:func:`optim.load_drones` / :func:`optim.load_cells` with ``add=``).
    """
    drones, cells = args.drones, args.cells
    if getattr(args, "add_drones", None):
        import optim

        drones = optim.load_drones(drones, add=args.add_drones)
    if getattr(args, "add_cells", None):
        import optim

        cells = optim.load_cells(cells, add=args.add_cells)
    return {"drones": drones, "cells": cells}


START_HELP = ("departure of the first drone: ISO-8601 with zone (2025-09-21T06:00+03:00, ...Z), or "
              "sunrise[:YYYY-MM-DD] / dawn[:YYYY-MM-DD] at --site (pvlib; default date today)")


def add_weather(parser, orientation=True):
    """The real-weather options of every command that takes --sun: file, start window, quantile.

    ``orientation`` also adds --tilt and --azimuth (a command that has them already passes False).
    Values are checked by the API, so a bad one is one line naming its flag.
    """
    parser.add_argument("--weather", metavar="FILE",
                        help="weather file for --sun weather: EPW, TMY3, PVGIS TMY or the toolkit's CSV, or "
                             "'sand-point' (pvlib's bundled TMY3 of Sand Point, Alaska)")
    parser.add_argument("--start-window", metavar="FIRST:LAST",
                        help="starts from FIRST to LAST (ISO dates, e.g. 2025-09-01:2025-09-30; without a zone in the "
                             "weather file's zone, UTC under clear sky) instead of --start: "
                             "the TJT of every start, ranked by --quantile (a TMY matches dates by month, day, hour); "
                             "at most 2e7 starts x designs (a year of hourly starts is refused: --start-step daily)")
    parser.add_argument("--start-step", choices=("hourly", "daily"), default="hourly",
                        help="spacing of the starts in --start-window (default hourly)")
    parser.add_argument("--quantile", metavar="Q",
                        help="quantile of the starts' TJT to rank by, in (0, 1] (default 0.9, P90); median and worst "
                             "are reported too")
    if orientation:
        parser.add_argument("--tilt", type=non_negative, default=0.0, metavar="DEG",
                            help="panel tilt under a real sun (default 0, flat on the landed drone)")
        parser.add_argument("--azimuth", type=non_negative, default=180.0, metavar="DEG",
                            help="panel azimuth under a real sun (default 180, south)")
