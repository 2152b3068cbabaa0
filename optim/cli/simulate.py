"""``optim simulate``: discrete-event simulation of building one chain (Fig. 2 of [1]), real sun optional.

Parses the flags, calls :func:`optim.simulate_chain` and prints.
"""

from __future__ import annotations

from optim.api_defaults import DEFAULTS
from optim.cli._common import (OUTPUT_FILE_HELP, START_HELP, add_catalogs, add_format, add_weather, catalogs, fraction, non_negative,
                               positive, positive_int)


def register(sub):
    p = sub.add_parser(
        "simulate", help="simulate building one chain: schedule, makespan vs Eq. 3, Gantt chart",
        description="Simulate the chain-building protocol of Fig. 2 of the selection paper for one "
                    "drone and cell: drones leapfrog from the base station, land and recharge from "
                    "their panels; at most K are airborne. The relays sit D / n apart (--slots even, "
                    "the chain optim design designs and simulates) or a flight range "
                    "apart (--slots range, the chain of Eq. 3: under constant sun with K large the "
                    "makespan equals Eq. 3); clear sky (pvlib) or a measured irradiance series "
                    "adds nights.",
    )
    p.add_argument("--drone", required=True, metavar="ID|NAME", help="drone id or model name")
    p.add_argument("--cell", type=int, required=True, metavar="ID", help="solar cell id")
    p.add_argument("--distance", type=positive, required=True, metavar="KM", help="chain length")
    p.add_argument("--payload", type=non_negative, default=DEFAULTS["payload_kg"], metavar="KG", help="payload per drone (default 0)")
    p.add_argument("--payload-model", choices=("speed", "time"), default="speed",
                   help="a payload shortens the speed (default) or the flight time")
    p.add_argument("--hops", choices=("ceil", "paper"), default="ceil", help="hop-count rule (default ceil, Eq. 2)")
    p.add_argument("--airborne", type=int, default=DEFAULTS["airborne"], metavar="K",
                   help="most drones airborne at once (default 1, as in the paper; K >= the hop count removes the limit)")
    p.add_argument("--radio-range-km", type=positive, metavar="R", help="radio range (default: the flight range)")
    p.add_argument("--slots", choices=("even", "range"), default="even",
                   help="where the relays sit: n hops of D / n (default, the design's chain, as optim design "
                        "simulates it) or a "
                        "hop (flight or radio range) apart with the rest in the last hop (Eq. 3's chain)")
    p.add_argument("--departure-energy", choices=("full", "hop"), default="full",
                   help="a drone leaves with a full battery (default) or the hop's energy")
    p.add_argument("--sun", choices=("constant", "clear-sky", "series", "weather"), default="constant",
                   help="constant sun (default), pvlib clear sky at --site, the --irradiance-csv series, or the --weather file")
    p.add_argument("--irradiance-W-m2", dest="irradiance", type=positive, default=DEFAULTS["irradiance_w_m2"], metavar="G",
                   help="constant-sun irradiance (default 1000 W/m2)")
    p.add_argument("--site", metavar="LAT,LON[,ALT]", help="site for clear sky (degrees, metres)")
    p.add_argument("--start", metavar="ISO-DATETIME|sunrise[:DATE]|dawn[:DATE]", help=START_HELP + " (first take-off)")
    p.add_argument("--clear-sky-model", choices=("ineichen", "haurwitz", "simplified_solis"),
                   default="ineichen", help="clear-sky model (default ineichen)")
    p.add_argument("--tilt", type=non_negative, default=0.0, metavar="DEG", help="panel tilt (default 0, flat)")
    p.add_argument("--azimuth", type=non_negative, default=DEFAULTS["azimuth_deg"], metavar="DEG", help="panel azimuth (default 180, south)")
    p.add_argument("--irradiance-csv", metavar="PATH",
                   help="irradiance series CSV (time, poa_W_m2 or ghi_W_m2); implies --sun series")
    p.add_argument("--panel-area", type=positive, default=DEFAULTS["panel_area_cm2"], metavar="CM2", help="panel area (default 100 cm2)")
    p.add_argument("--panel-model", choices=("paper", "catalog"), default="paper",
                   help="the panel has no mass, as the selection paper and 'optim rank' (default), or the cell "
                        "catalog's mass, as 'optim design' weighs it by default: simulates that design")
    p.add_argument("--charge-efficiency", type=fraction, default=1.0, metavar="F", help="charge efficiency (default 1)")
    p.add_argument("--gantt", metavar="PNG", help=f"write a Gantt chart of the schedule; {OUTPUT_FILE_HELP}")
    add_weather(p, orientation=False)
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    import optim
    from optim.cli import tables as report

    start = optim.resolve_start(args.start, site=args.site)
    sim = optim.simulate_chain(
        drone=args.drone, cell=args.cell, distance_km=args.distance, payload_kg=args.payload,
        payload_model=args.payload_model, hops=args.hops, airborne=args.airborne, radio_range_km=args.radio_range_km,
        departure_energy=args.departure_energy, slots=args.slots, sun=args.sun, irradiance_w_m2=args.irradiance, site=args.site,
        start=start, clear_sky_model=args.clear_sky_model, tilt_deg=args.tilt, azimuth_deg=args.azimuth,
        irradiance_csv=args.irradiance_csv, panel_area_cm2=args.panel_area, charge_efficiency=args.charge_efficiency,
        panel_model=args.panel_model,
        gantt_png=args.gantt, **catalogs(args), weather=args.weather,
        start_window=args.start_window, start_step=args.start_step, quantile=args.quantile,
    )
    meta = dict(sim.meta)
    if start is not None and start != args.start:
        meta["start_rule"] = args.start.split(":")[0] + " at the site"
    report.warn("simulate", sim.warnings)
    name = f"drone {sim.summary['drone_id']} ({sim.summary['model']})"
    if args.format == "json":
        print(report.to_json({**sim.summary, "meta": meta, "schedule": report.records(sim.schedule)}))
        return 0
    import pandas as pd

    if args.format == "csv":  # one table: the schedule, each row carrying the summary and the assumptions
        summary = {("chain_" + k if k in sim.schedule.columns else k): v for k, v in sim.summary.items()}
        frame = sim.schedule.assign(**{k: v for k, v in summary.items()})
        report.emit(report.with_meta(frame, meta), "csv")
        return 0
    note = sim.summary.get("note", "")
    title = f"Simulated chain: {name}, cell {args.cell}" + (f". {note}" if note else "") + "\n" + report.assumptions(meta)
    report.emit(pd.DataFrame([sim.summary]).drop(columns=["start", "note"], errors="ignore"), "table", floatfmt="{:.4f}",
                title=title)
    print()
    sched = sim.schedule.assign(start_h=sim.schedule["start_s"] / 3600, end_h=sim.schedule["end_s"] / 3600,
                                from_km=sim.schedule["from_m"] / 1e3, to_km=sim.schedule["to_m"] / 1e3)
    cols = ["drone", "kind", "start_h", "end_h", "from_km", "to_km", "energy_start_J", "energy_end_J"]
    report.emit(sched[cols], "table", floatfmt="{:.3f}", title="Schedule")
    if args.radio_range_km is None:
        print(report.radio_note(meta, sim.summary["slot_spacing_km"], link_budget=False))
    uneven = _uneven_note(sim.summary)
    if uneven:
        print(uneven)
    return 0


def _uneven_note(summary):
    """A note when ``--slots range`` leaves a shorter last hop: the design's chain is ``--slots even`` [-]."""
    import textwrap

    from optim.cli import tables as report

    n, spacing, distance = summary["hops"], summary["slot_spacing_km"], summary["distance_km"]
    last = distance - (n - 1) * spacing
    if summary["slots"] != "range" or n < 2 or abs(last - spacing) <= 1e-6 * spacing:  # even: no note
        return ""
    return textwrap.fill(
        f"Note: slots every {spacing:.4g} km, the last hop {last:.4g} km (--slots range, Eq. 3's chain); optim design "
        f"--tjt simulated spaces its {n} hops evenly ({distance / n:.4g} km each): --slots even, the default, "
        "simulates that chain.", width=report.WIDTH, subsequent_indent="  ", break_on_hyphens=False)
