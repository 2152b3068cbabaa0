"""``optim rank``: rank every drone for one cell, chain length and payload ([1] Table 3)."""

from __future__ import annotations

from optim.cli._common import add_catalogs, add_format, fraction, non_negative, positive


def register(sub):
    p = sub.add_parser(
        "rank", help="rank drones by TJT or cost for one cell, distance and payload",
        description="Rank every drone of the catalog by total journey time (TJT, Eq. 3 of the "
                    "selection paper) or chain cost (Eq. 11). Drones lacking data are listed as "
                    "skipped with the reason.",
    )
    p.add_argument("--distance", type=positive, default=100.0, metavar="KM", help="chain length (default 100 km)")
    p.add_argument("--cell", type=int, metavar="ID", help="solar cell id (default: the most efficient cell, Step 1)")
    p.add_argument("--payload", type=non_negative, default=0.0, metavar="KG", help="payload per drone (default 0)")
    p.add_argument("--max-tjt", type=positive, metavar="H", help="time limit on the TJT")
    p.add_argument("--budget", type=positive, metavar="USD", help="limit on the chain cost")
    p.add_argument("--sort", choices=("tjt", "cost"), default="tjt", help="ranking key (default tjt)")
    p.add_argument("--hops", choices=("ceil", "paper"), default="ceil",
                   help="hop count: ceil = Eq. 2 (default); paper = Table 3's floor(D/s)+1")
    p.add_argument("--payload-model", choices=("speed", "time"), default="speed",
                   help="payload shortens the speed (default; reproduces Table 6) or the flight time (the paper's text)")
    p.add_argument("--panel-area", type=positive, default=100.0, metavar="CM2", help="panel area per drone (default 100 cm2)")
    p.add_argument("--charging-cost", type=non_negative, default=100.0, metavar="USD",
                   help="charging system per drone (default 100 USD, as the paper)")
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
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


#: Options that only the link budget (``--radio``) uses, with the RadioParameters field they set.
_RADIO_OVERRIDES = (("fade_margin_db", "fade_margin_dB", 1.0), ("required_snr_db", "required_snr_dB", 1.0),
                    ("noise_figure_db", "noise_figure_dB", 1.0), ("frequency_mhz", "frequency", 1e6),
                    ("bandwidth_khz", "bandwidth", 1e3))


def radio_options(args):
    """Keyword arguments of :func:`optim.design.ranking.rank_drones` for the radio options [-]."""
    import dataclasses

    from optim.errors import InputError

    budget_only = [name for name, _, _ in _RADIO_OVERRIDES] + ["antenna_height", "link_model", "relay_factor"]
    if args.radio is None:
        given = [n for n in budget_only + (["hover_height"] if args.relay == "ground" else [])
                 if getattr(args, n) is not None]
        if given:
            raise InputError(f"--{given[0].replace('_', '-')} applies to the link budget: add --radio MODULE|default")
        return {"max_hop_length": None if args.radio_range_km is None else args.radio_range_km * 1e3,
                "relay": args.relay, "hover_height": args.hover_height or 100.0}
    from optim.model import radio as link

    radio = link.radio_module(args.radio)
    changes = {field: getattr(args, name) * scale for name, field, scale in _RADIO_OVERRIDES
               if getattr(args, name) is not None}
    if changes:
        radio = dataclasses.replace(radio, **changes)
    return {"max_hop_length": None if args.radio_range_km is None else args.radio_range_km * 1e3,
            "radio": radio, "relay": args.relay,
            "antenna_height": 0.3 if args.antenna_height is None else args.antenna_height,
            "hover_height": args.hover_height or 100.0, "link_model": args.link_model,
            "relay_factor": 0.5 if args.relay_factor is None else args.relay_factor}


def run(args):
    from optim import catalog
    from optim.cli import tables as report
    from optim.design.ranking import best_cell, rank_drones

    drones = catalog.drones(args.drones)
    cells = catalog.cells(args.cells)
    cell = best_cell(cells) if args.cell is None else catalog.find_cell(cells, args.cell)
    table = rank_drones(
        drones, cell, args.distance * 1e3, args.payload,
        max_tjt=None if args.max_tjt is None else args.max_tjt * 3600.0,
        budget=args.budget, sort=args.sort, hops=args.hops, payload_model=args.payload_model,
        panel_area=args.panel_area * 1e-4, charging_system_cost=args.charging_cost,
        **radio_options(args),
    )
    title = (f"Drones with cell {int(cell['cell_id'])} ({cell['power_per_area'] / 100:.4g} W/100 cm2), "
             f"D = {args.distance:g} km, payload {args.payload:g} kg, hops rule '{args.hops}'")
    if args.radio_range_km is not None:
        title += f", radio range {args.radio_range_km:g} km"
    if args.radio is not None:
        title += f", radio {args.radio} ({args.relay} relays)"
    if args.format == "table" and not (table["reason"].astype(str) != "").any():
        table = table.drop(columns="reason")  # nothing to explain: keep the table narrow
    report.emit(table, args.format, title=title)
    return 0
