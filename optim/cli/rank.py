"""``optim rank``: rank every drone for one cell, chain length and payload ([1] Table 3).

Parses the flags, calls :func:`optim.rank_drones` and prints.
"""

from __future__ import annotations

from optim.api_defaults import DEFAULTS
from optim.cli._common import PRICE_CAP, add_catalogs, add_format, catalogs, fraction, non_negative, positive
from optim.cli.tables import WIDTH

#: Columns of the default table (--wide shows all); radio columns are added when a radio bounds the hop.
NARROW = ("rank", "drone_id", "drone", "hops", "range_km", "speed_kmh", "battery_Wh", "charge_time_h", "tjt_h",
          "cost_usd")


def register(sub):
    p = sub.add_parser(
        "rank", help="rank drones by TJT or cost for one cell, distance and payload",
        description="Rank every drone of the catalog by total journey time (TJT, Eq. 3 of the "
                    "selection paper) or chain cost (Eq. 11). Drones lacking data are listed as "
                    "skipped with the reason.",
    )
    p.add_argument("--distance", type=positive, default=DEFAULTS["distance_km"], metavar="KM", help="chain length (default 100 km)")
    p.add_argument("--cell", type=int, metavar="ID", help="solar cell id (default: the most efficient cell, Step 1)")
    p.add_argument("--payload", type=non_negative, default=DEFAULTS["payload_kg"], metavar="KG", help="payload per drone (default 0)")
    p.add_argument("--max-tjt", type=positive, metavar="H", help="time limit on the TJT")
    p.add_argument("--budget", type=positive, metavar="USD", help="limit on the chain cost")
    p.add_argument("--sort", choices=("tjt", "cost"), default="tjt", help="ranking key (default tjt)")
    p.add_argument("--hops", choices=("ceil", "paper"), default="ceil",
                   help="hop count: ceil = Eq. 2 (default); paper = Table 3's floor(D/s)+1")
    p.add_argument("--payload-model", choices=("speed", "time"), default="speed",
                   help="payload shortens the speed (default; reproduces Table 6) or the flight time (the paper's text)")
    p.add_argument("--panel-area", type=positive, default=DEFAULTS["panel_area_cm2"], metavar="CM2", help="panel area per drone (default 100 cm2)")
    p.add_argument("--charging-cost", type=non_negative, default=DEFAULTS["charging_cost_usd"], metavar="USD",
                   help=f"charging system per drone (default {DEFAULTS['charging_cost_usd']:g} USD, as the paper; {PRICE_CAP})")
    radio = p.add_argument_group(
        "radio links", "Bound the hop length by the radio (off by default): hop = min(flight range, radio range).")
    radio.add_argument("--radio-range-km", type=positive, metavar="R", help="a fixed radio range R > 0")
    radio.add_argument("--radio", metavar="MODULE|default",
                       help="link budget of a radio module (default: Digi XBee-PRO 900HP, 200 kbps; "
                            "also xbee-pro-900hp-10k); adds throughput_bps")
    radio.add_argument("--relay", choices=("ground", "hover"), default="ground",
                       help="relays land to charge (default; two-ray link) or hover (air-to-ground link, "
                            "hover endurance reported)")
    radio.add_argument("--antenna-height", type=non_negative, metavar="M",
                       help="antenna height of a landed node (default 0.3 m)")
    radio.add_argument("--hover-height", type=positive, metavar="M", help="height of a hovering relay (default 100 m)")
    radio.add_argument("--link-model", choices=("free-space", "two-ray", "air-to-ground"),
                       help="path-loss model instead of the placement's (two-ray landed, air-to-ground hovering)")
    radio.add_argument("--relay-factor", type=fraction, metavar="F",
                       help="half-duplex relay factor of the throughput (default 0.5)")
    radio.add_argument("--fade-margin-db", type=non_negative, metavar="DB", help="fade margin (default 10 dB)")
    radio.add_argument("--required-snr-db", type=float, metavar="DB",
                       help="required SNR (default: Shannon 2^(R/B) - 1)")
    radio.add_argument("--noise-figure-db", type=non_negative, metavar="DB",
                       help="use thermal noise -174 dBm/Hz + 10 lg B + NF instead of the datasheet sensitivity")
    radio.add_argument("--frequency-mhz", type=positive, metavar="MHZ", help="carrier frequency (default 915 MHz)")
    radio.add_argument("--bandwidth-khz", type=positive, metavar="KHZ", help="noise bandwidth (default 200 kHz)")
    shown = p.add_argument_group("what the table shows")
    shown.add_argument("--all", action="store_true",
                       help="list the skipped drones (no speed or mass in the catalog) one per row")
    shown.add_argument("--wide", action="store_true",
                       help=f"every column (default: the columns that fit {WIDTH} characters)")
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    import optim
    from optim.cli import tables as report

    table = optim.rank_drones(
        distance_km=args.distance, cell=args.cell, payload_kg=args.payload, max_tjt_h=args.max_tjt,
        budget_usd=args.budget, sort=args.sort, hops=args.hops, payload_model=args.payload_model,
        panel_area_cm2=args.panel_area, charging_cost_usd=args.charging_cost, radio_range_km=args.radio_range_km,
        radio=args.radio, relay=args.relay, antenna_height_m=args.antenna_height, hover_height_m=args.hover_height,
        link_model=args.link_model, relay_factor=args.relay_factor, fade_margin_db=args.fade_margin_db,
        required_snr_db=args.required_snr_db, noise_figure_db=args.noise_figure_db,
        frequency_mhz=args.frequency_mhz, bandwidth_khz=args.bandwidth_khz, **catalogs(args),
    )
    meta = table.attrs["meta"]
    report.warn("rank", table.attrs.get("warnings", ()))
    if args.format != "table":
        report.emit(report.with_meta(table, meta), args.format)
        return 0
    title = (f"Drones with cell {table.attrs['cell']} ({table.attrs['cell_W_per_100cm2']:.4g} W/100 cm2), "
             f"D = {args.distance:g} km, payload {args.payload:g} kg, ranked by {args.sort}")
    title += "\n" + report.assumptions(meta)
    skipped = table[table["status"] == "skipped"]
    shown = table if args.all else table[table["status"] != "skipped"]
    shown = shown.copy()
    infeasible = (shown["status"] != "ok") & (shown["status"] != "skipped")
    ok_rows = (shown["status"] == "ok").to_numpy()
    shown["rank"] = [int(n) if ok else "-" for ok, n in zip(ok_rows, ok_rows.cumsum())]  # feasible chains only
    if not args.wide:
        columns = [c for c in NARROW if c in shown.columns]
        if args.radio is not None:  # the radio columns replace the flight's details
            columns = [c for c in columns if c not in ("speed_kmh", "battery_Wh", "charge_time_h")]
            columns += [c for c in ("hop_limit", "radio_range_km", "throughput_bps", "hover_endurance_h")
                        if c in shown.columns]
        if infeasible.any() or args.all:
            why = [_short(r) if st == "skipped" else (r if st != "ok" else "")
                   for st, r in zip(shown["status"], shown["reason"].astype(str))]
            shown["why"] = [w.replace("max_tjt", "--max-tjt").replace("budget", "--budget") for w in why]
            columns = [c for c in columns if c not in ("charge_time_h", "hop_limit")] + ["why"]
        shown["hops"] = shown["hops"].astype(object).where(shown["hops"].notna(), "-")
        shown = shown[columns]
    elif not (shown["reason"].astype(str) != "").any():
        shown = shown.drop(columns="reason")  # nothing to explain: keep the table narrow
    report.emit(shown, "table", title=title)
    if len(skipped) and not args.all:
        print(_skipped_line(skipped))
    ok = table[table["status"] == "ok"]
    if len(ok):
        note = report.radio_note(meta, float((args.distance / ok["hops"].astype(float)).max()))
        if note:
            print(note)
    return 0


def _short(reason):
    """A skip reason in a few words [-]."""
    if reason.startswith("speed"):
        return "no speed in the catalog (Table 1 gap)"
    if reason.startswith("mass"):
        return "no mass (needed with a payload)"
    return reason.split(":")[0]


def _skipped_line(skipped):
    """One line summarising the drones skipped for missing catalog data [-]."""
    from collections import Counter

    counts = Counter(_short(str(r)) for r in skipped["reason"])
    parts = ", ".join(f"{n} {what}" for what, n in counts.most_common())
    return f"{len(skipped)} drones skipped: {parts}; --all lists them."
