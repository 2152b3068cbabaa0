"""``optim rank``: rank every drone for one cell, chain length and payload ([1] Table 3)."""

from __future__ import annotations

from optim.commands._common import add_catalogs, add_format, non_negative, positive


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
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    from optim import catalog, report
    from optim.ranking import best_cell, rank_drones

    drones = catalog.drones(args.drones)
    cells = catalog.cells(args.cells)
    cell = best_cell(cells) if args.cell is None else catalog.find_cell(cells, args.cell)
    table = rank_drones(
        drones, cell, args.distance * 1e3, args.payload,
        max_tjt=None if args.max_tjt is None else args.max_tjt * 3600.0,
        budget=args.budget, sort=args.sort, hops=args.hops, payload_model=args.payload_model,
        panel_area=args.panel_area * 1e-4, charging_system_cost=args.charging_cost,
    )
    title = (f"Drones with cell {int(cell['cell_id'])} ({cell['power_per_area'] / 100:.4g} W/100 cm2), "
             f"D = {args.distance:g} km, payload {args.payload:g} kg, hops rule '{args.hops}'")
    report.emit(table, args.format, title=title)
    return 0
