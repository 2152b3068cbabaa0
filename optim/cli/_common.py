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
    (:func:`optim.catalog.add_rows`).
    """
    drones, cells = args.drones, args.cells
    if getattr(args, "add_drones", None):
        from optim import catalog

        drones = catalog.add_rows(catalog.drones(drones), args.add_drones, "drones")
    if getattr(args, "add_cells", None):
        from optim import catalog

        cells = catalog.add_rows(catalog.cells(cells), args.add_cells, "cells")
    return {"drones": drones, "cells": cells}


def resolve_start(site, start):
    """The ``--start`` text as an ISO-8601 instant with zone: ``sunrise|dawn[:DATE]`` computed for ``--site``.

    A date-time must name its zone (``Z`` or ``+03:00``): a bare time would silently be read as UTC
    while the user meant the site's clock. ``--site`` is checked first, so its error comes first.

    Parameters
    ----------
    site : str or None
        ``--site`` text, ``LAT,LON[,ALT]`` [deg], [deg], [m].
    start : str or None
        ``--start`` text: ISO 8601 with zone, or ``sunrise[:YYYY-MM-DD]`` / ``dawn[:YYYY-MM-DD]`` [-].

    Returns
    -------
    str or None
        The instant, ISO 8601 with zone [-].
    """
    from optim.errors import InputError

    if start is None:
        return None
    text = str(start).strip()
    word, _, date = text.partition(":")
    if word in ("sunrise", "dawn"):
        import datetime as dt

        from optim import solar_io

        if site is None:
            raise InputError(f"'{text}' needs {{site}} LAT,LON[,ALT]", parameter="start", refs=("site",))
        where = solar_io.parse_site(site)
        day = date or dt.datetime.now(dt.timezone.utc).date().isoformat()
        return solar_io.sun_event(where, day, word).isoformat()
    from optim import solar_io

    if site is not None:
        solar_io.parse_site(site)
    solar_io.parse_time(text)  # refuses what is not ISO 8601
    if not solar_io.is_zoned(text):
        raise InputError(f"'{text}' has no time zone; add one (e.g. {text}Z for UTC, {text}+03:00) or use "
                         "sunrise[:DATE] / dawn[:DATE]", parameter="start")
    return text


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
