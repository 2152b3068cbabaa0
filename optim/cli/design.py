"""``optim design``: the best designs for one scenario (drone, cell, panel, hops, battery).

Parses the flags, calls :func:`optim.run_design` and prints.
"""

from __future__ import annotations

import argparse

from optim.api_defaults import DEFAULTS
from optim.cli._common import (PRICE_CAP, START_HELP, add_catalogs, add_format, add_weather, catalogs, non_negative, positive,
                               positive_int)


class Range(tuple):
    """(LO, HI) as parsed from ``LO:HI``; :attr:`text` is what was typed, echoed in an error about it."""

    text = ""


def _lo_hi(text, example, unit=""):
    """Two numbers LO:HI, or an argparse error naming the example."""
    lo, sep, hi = text.partition(":")
    try:
        lo, hi = float(lo), float(hi)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not LO:HI (two numbers{unit}, e.g. {example})") from None
    if not sep:
        raise argparse.ArgumentTypeError(f"'{text}' is not LO:HI (two numbers{unit}, e.g. {example})")
    pair = Range((lo, hi))
    pair.text = text
    return pair


def resize_range(text):
    """LO:HI battery mass range as fractions of the stock battery."""
    pair = lo, hi = _lo_hi(text, "0.5:2")
    if not (0 <= lo <= hi) or hi <= 0 or hi != hi or hi == float("inf"):
        raise argparse.ArgumentTypeError(f"'{text}': allowed LO:HI with 0 <= LO <= HI, HI > 0 and finite")
    return pair


def area_range(text):
    """LO:HI panel areas [cm2]: 0 < LO <= HI, finite."""
    pair = lo, hi = _lo_hi(text, "5:2500", " in cm2")
    if not (0 < lo <= hi < float("inf")):
        raise argparse.ArgumentTypeError(f"'{text}': allowed LO:HI with 0 < LO <= HI, finite [cm2]")
    return pair


#: Scenario field (or the API keyword of a limit) -> the flag that sets it, for text that spells them: the
#: explanation of an infeasible question (lines, not errors) and the few errors without ``parameter``.
#: Scenario.check() errors carry ``parameter`` and are reported by optim.cli._errors like every other.
FIELD_FLAGS = {
    "distance": "--distance", "payload": "--payload", "max_tjt": "--max-tjt", "budget": "--budget",
    "min_e_a2g": "--min-energy", "objective": "--objective", "resize": "--resize-battery", "max_hops": "--max-hops",
    "panel_areas": "--panel-area", "panel_tiles": "--panel-tiles", "exponent": "--exponent", "profile": "--profile",
    "height": "--height", "reserve": "--reserve", "charging_system_cost": "--charging-cost",
    "battery_cost_per_Wh": "--battery-cost", "sun": "--sun", "site": "--site", "start": "--start",
    "charge_efficiency": "--charge-efficiency", "radio_range": "--radio-range-km", "hops_rule": "--hops",
    "payload_model": "--payload-model", "panel_model": "--panel-model", "panel_area_range": "--panel-area-range",
    "max_panel_area": "--max-panel-area", "panel_areal_density": "--areal-density",
    "panel_price_per_area": "--panel-price",
    "max_tjt_h": "--max-tjt", "budget_usd": "--budget", "min_energy_kj": "--min-energy",
}
#: Field names replaced anywhere in a message (the others only where the message starts with them).
_ANYWHERE = ("max_tjt", "max_hops", "min_e_a2g", "budget", "panel_model", "max_tjt_h", "budget_usd", "min_energy_kj")


def to_flags(text):
    """A message of the design search with its field names spelt as this command's flags [-]."""
    import re

    head, sep, rest = text.partition(" ")
    key = head.rstrip(":")
    if key in FIELD_FLAGS and key not in _ANYWHERE:
        text = FIELD_FLAGS[key] + head[len(key):] + sep + rest
    return re.sub(r"\b(" + "|".join(_ANYWHERE) + r")\b", lambda m: FIELD_FLAGS[m.group(1)], text)


def register(sub):
    p = sub.add_parser(
        "design", help="best designs for one scenario: drone x cell x panel x hops with optimal battery mass",
        description="Enumerate drone x cell x panel area x hop count and solve the battery mass exactly "
                    "for each; print the best designs and the constraint that binds.",
    )
    p.add_argument("--distance", type=positive, default=DEFAULTS["distance_km"], metavar="KM", help="chain length (default 100 km)")
    p.add_argument("--payload", type=non_negative, default=DEFAULTS["payload_kg"], metavar="KG", help="payload per node (default 0)")
    p.add_argument("--max-tjt", type=positive, metavar="H", help="time limit on the TJT")
    p.add_argument("--budget", type=positive, metavar="USD", help="limit on the chain cost")
    p.add_argument("--min-energy", type=non_negative, default=0.0, metavar="KJ",
                   help="least energy left for communication per node (default 0: the hop must close)")
    p.add_argument("--objective", choices=("energy", "tjt", "cost"), default=DEFAULTS["design_objective"],
                   help="maximise E_A2G, or minimise TJT (default) or cost")
    p.add_argument("--resize-battery", type=resize_range, metavar="LO:HI",
                   help="battery mass range as fractions of the stock battery (default: stock battery)")
    p.add_argument("--max-hops", type=positive_int, metavar="N", help="upper bound on the number of drones")
    p.add_argument("--panel-area", type=positive, nargs="+", metavar="CM2",
                   help=f"panel areas to try (default {DEFAULTS['panel_area_cm2']:g} cm2)")
    p.add_argument("--panel-tiles", type=positive_int, nargs="+", metavar="N",
                   help="instead of --panel-area: numbers of cells per panel to try")
    p.add_argument("--exponent", type=float, choices=(1.0, 1.5), default=1.0,
                   help="mass exponent of the datasheet power model (1 = Eq. 8 of the selection paper, default; 1.5 = momentum "
                        "theory)")
    p.add_argument("--profile", choices=("chain-hop", "round-trip"), default="chain-hop",
                   help="mission profile (default chain-hop)")
    p.add_argument("--height", type=non_negative, default=0.0, metavar="M", help="climb height (default 0)")
    p.add_argument("--reserve", type=non_negative, default=0.0, metavar="FRACTION",
                   help="battery reserve fraction, in [0, 1) (default 0)")
    p.add_argument("--charging-cost", type=non_negative, default=DEFAULTS["charging_cost_usd"], metavar="USD",
                   help=f"charging system per node (default {DEFAULTS['charging_cost_usd']:g} USD, as the paper; {PRICE_CAP})")
    p.add_argument("--battery-cost", type=non_negative, default=0.0, metavar="USD_PER_WH",
                   help=f"battery cost per Wh (default 0; {PRICE_CAP})")
    p.add_argument("--rotorcraft", action="store_true",
                   help="also consider the rotorcraft entries (the battery paper's reference UAV; having no stock "
                        "battery, their battery mass is solved in [0, m_b,max] of the entry, 20 kg, whatever "
                        "--resize-battery; --height 0 or >= V_v^2/a = 8 m)")
    p.add_argument("--sun", choices=("constant", "clear-sky", "weather"), default="constant",
                   help="constant: the paper's endless sunshine (default); clear-sky: the real sun of --site from "
                        "--start; weather: the --weather file")
    p.add_argument("--site", metavar="LAT,LON[,ALT]",
                   help="site for --sun clear-sky (degrees, metres); for --sun weather the file's site by default")
    p.add_argument("--start", metavar="ISO-DATETIME|sunrise[:DATE]|dawn[:DATE]", help=START_HELP + " (real sun)")
    add_weather(p)
    p.add_argument("--charge-efficiency", type=positive, default=1.0, metavar="FRACTION",
                   help="fraction of the panel power stored (default 1)")
    p.add_argument("--tjt", choices=("closed-form", "simulated"), default="closed-form",
                   help="closed-form: Eq. 3, or the lead's schedule under a real sun (default); simulated: the "
                        "makespan of the Fig. 2 protocol with --airborne drones in the air (column makespan_h): "
                        "--objective tjt ranks by it, other objectives drop designs whose makespan exceeds --max-tjt")
    p.add_argument("--airborne", type=positive_int, default=DEFAULTS["airborne"], metavar="K",
                   help="drones airborne at once in --tjt simulated (default 1, as the paper)")
    p.add_argument("--radio-range-km", type=positive, metavar="R",
                   help="longest hop the radio closes (default: flight range only, as the papers)")
    p.add_argument("--radio", metavar="MODULE",
                   help="bound the hop by the link budget of a radio module ('default': Digi XBee-PRO 900HP)")
    p.add_argument("--relay", choices=("ground", "hover"), default="ground",
                   help="with --radio: relays landed (antenna near the ground, default) or hovering at --hover-height")
    p.add_argument("--antenna-height", type=non_negative, metavar="M",
                   help=f"with --radio: antenna height of a landed node (default {DEFAULTS['antenna_height_m']:g} m)")
    p.add_argument("--hover-height", type=positive, metavar="M",
                   help=f"with --radio --relay hover: height of a hovering relay (default "
                        f"{DEFAULTS['hover_height_m']:g} m)")
    p.add_argument("--hops", choices=("ceil", "paper"), default="ceil",
                   help="smallest hop count: ceil = Eq. 2 (default); paper = Table 3's floor(D/s)+1")
    p.add_argument("--payload-model", choices=("speed", "time"), default="speed",
                   help="a payload shortens the speed (default, as optim rank; reproduces Table 6) or the flight time")
    p.add_argument("--panel-model", choices=("catalog", "paper"), default="catalog",
                   help="the panel has the cell catalog's mass and price per area (default), or none, as the "
                        "selection paper's tables")
    p.add_argument("--panel-area-range", type=area_range, metavar="LO:HI",
                   help="solve the panel area exactly in LO..HI cm2 (instead of --panel-area)")
    p.add_argument("--max-panel-area", type=positive, metavar="CM2", help="largest panel a drone may carry")
    p.add_argument("--areal-density", type=non_negative, metavar="KG_M2",
                   help="panel mass per area for every cell (default: the cell catalog's; not with --panel-model "
                        "paper)")
    p.add_argument("--panel-price", type=non_negative, metavar="USD_M2",
                   help=f"cell price per area for every cell (default: the cell catalog's; {PRICE_CAP}; not with "
                        "--panel-model paper)")
    p.add_argument("--top", type=positive_int, default=DEFAULTS["top"], metavar="K", help="designs to print (default 10)")
    p.add_argument("--per", choices=("drone", "cell", "none"), default="none",
                   help="list only the best design of each drone (or cell), so the top K are not one drone with K "
                        "cells (default none: every design)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress lines on stderr (a long real-sun search writes one every few seconds); the "
                        "result on stdout is the same")
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


#: Least time between two progress lines on stderr, and before the first: a search that ends sooner
#: writes none [s].
PROGRESS_EVERY_S = 3.0


def progress_for(stream):
    """The design search's progress reporter: a line on ``stream`` every :data:`PROGRESS_EVERY_S`
    seconds (design-starts done / planned, per second, time left) and a summary, nothing for a
    search that ends within the first interval [-]."""
    from optim.progress import Lines

    return Lines(stream, every_s=PROGRESS_EVERY_S, quiet_if_short=True)


#: API keyword (or Scenario field) -> the destination of the LO:HI option that sets it (a :class:`Range`).
_RANGES = {"resize_battery": "resize_battery", "resize": "resize_battery",
           "panel_area_range_cm2": "panel_area_range", "panel_area_range": "panel_area_range"}


def run(args):
    from optim.errors import InputError

    try:
        return _run(args)
    except InputError as exc:
        typed = getattr(getattr(args, _RANGES.get(exc.parameter, ""), None), "text", None)
        if typed:  # the range as typed (LO:HI), not as the Python pair the library was given
            raise InputError(exc.template, parameter=exc.parameter, value=typed, refs=exc.refs) from None
        if exc.parameter is not None:
            raise  # the command line reports it under its flag
        raise InputError(to_flags(str(exc))) from None


def _run(args):
    import sys

    import optim
    from optim.api import DESIGN_COLUMNS
    from optim.cli import tables as report

    start, start_rule = args.start, None
    if args.start is not None:
        start = optim.resolve_start(args.start, site=args.site)
        start_rule = args.start.split(":")[0] + " at the site" if start != args.start else None
    result = optim.run_design(
        distance_km=args.distance, payload_kg=args.payload, max_tjt_h=args.max_tjt, budget_usd=args.budget,
        min_energy_kj=args.min_energy, objective=args.objective, resize_battery=args.resize_battery,
        max_hops=args.max_hops, panel_area_cm2=args.panel_area, panel_tiles=args.panel_tiles,
        exponent=args.exponent, profile=args.profile, height_m=args.height, reserve=args.reserve,
        charging_cost_usd=args.charging_cost, battery_cost_usd_per_wh=args.battery_cost, sun=args.sun,
        site=args.site, start=start, charge_efficiency=args.charge_efficiency,
        radio_range_km=args.radio_range_km, radio=args.radio, relay=args.relay, hops=args.hops,
        payload_model=args.payload_model, antenna_height_m=args.antenna_height, hover_height_m=args.hover_height,
        rotorcraft=args.rotorcraft, tjt=args.tjt, airborne=args.airborne, top=args.top, per=args.per,
        **catalogs(args), panel_model=args.panel_model,
        panel_area_range_cm2=args.panel_area_range, max_panel_area_cm2=args.max_panel_area,
        areal_density_kg_m2=args.areal_density, panel_price_usd_per_m2=args.panel_price,
        weather=args.weather, start_window=args.start_window, start_step=args.start_step, quantile=args.quantile,
        tilt_deg=args.tilt, azimuth_deg=args.azimuth, progress=None if args.quiet else progress_for(sys.stderr),
    )
    meta = dict(result.meta, per=args.per)
    if start_rule:
        meta["start_rule"] = start_rule
    report.warn("design", result.warnings)
    if result.infeasible:
        if args.format == "json":
            print("[]")
            for line in result.infeasible:
                print(to_flags(line), file=sys.stderr)
        else:
            print("No design is feasible.")
            for line in result.infeasible:
                print(to_flags(line))
        return 1
    top = result.best
    columns = list(DESIGN_COLUMNS)
    if args.tjt == "simulated":
        columns.insert(columns.index("tjt_h") + 1, "makespan_h")
        if len(top) == 0:
            print(f"No design meets --max-tjt with the simulated makespan ({result.simulated} simulated).")
            return 1
    if "hover_endurance_h" in top.columns:
        columns.append("hover_endurance_h")
    robust = [c for c in top.columns if c.startswith("tjt_p") or c in ("tjt_worst_h", "starts")]
    at = columns.index("tjt_h") + 1
    columns[at:at] = [c for c in robust if c not in columns]
    if args.format in ("json", "csv"):
        report.emit(report.with_meta(top, meta), args.format)
        return 0
    per = {"none": "", "drone": ", best design per drone", "cell": ", best design per cell"}[args.per]
    title = (f"Best designs by {args.objective}{per} for D = {args.distance:g} km, payload {args.payload:g} kg "
             f"({len(result.designs)} designs evaluated, {len(result.feasible)} feasible"
             f"{_unpriced(result, args.objective)}, {len(result.skipped)} drones skipped for missing data)")
    if robust:
        title += f"; tjt_h is the {robust[1][4:-2].upper()} over {int(top['starts'].iloc[0])} starts"
    from optim.design.robust import TYPICAL_NOTE

    if TYPICAL_NOTE in result.notes:
        title += f". {TYPICAL_NOTE}"
    import textwrap

    title = textwrap.fill(title, width=report.WIDTH, subsequent_indent="  ") + "\n" + report.assumptions(meta)
    report.emit(top[columns], "table", title=title, floatfmt="{:.4g}")
    note = report.radio_note(meta, float((args.distance / top["hops"].astype(float)).max()) if len(top) else None)
    if note:
        print(note)
    if args.tjt == "simulated":
        print(textwrap.fill(
            f"makespan_h: makespan of the Fig. 2 protocol with at most {args.airborne} drone(s) airborne on the "
            f"design's chain ({result.simulated} designs simulated; slots even: n hops of D / n, as optim simulate "
            "by default); each recharge refills what a hop used, Eq. 3 (tjt_h) a full battery, so makespan_h can be "
            "below tjt_h (optim simulate --slots range: Eq. 3's chain)" + (
                "; ranked by makespan_h" if args.objective == "tjt" else
                "; designs whose simulated makespan exceeds --max-tjt are dropped"),
            width=report.WIDTH, subsequent_indent="  ", break_on_hyphens=False))
    return 0


def _unpriced(result, objective):
    """Why fewer designs are feasible under ``--objective cost``: designs without a price cannot be costed [-]."""
    if objective != "cost" or "cost_usd" not in result.designs.columns:
        return ""
    n = int(result.designs["cost_usd"].isna().sum())
    return f" ({n} without a price left out: --objective cost)" if n else ""
