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


def add_format(parser, default="table"):
    parser.add_argument(
        "--format", choices=("table", "csv", "json"), default=default,
        help=f"output format (default {default})",
    )


def add_catalogs(parser):
    parser.add_argument("--drones", metavar="PATH", help="drone catalog CSV (default: bundled catalogs/drones.csv)")
    parser.add_argument("--cells", metavar="PATH", help="solar-cell catalog CSV (default: bundled catalogs/cells.csv)")
