"""``optim select``: the 7-step selection method of the selection paper, end to end."""

from __future__ import annotations

from optim.api_defaults import DEFAULTS
from optim.cli._common import PRICE_CAP, add_catalogs, add_format, catalogs, non_negative, positive


def register(sub):
    p = sub.add_parser(
        "select", help="the paper's 7-step method: best cell, TJT, time limit, payload, cost, recommendation",
        description="Run the 7-step selection method of the selection paper (Section 4) and print "
                    "each step's outcome.",
    )
    p.add_argument("--distance", type=positive, default=DEFAULTS["distance_km"], metavar="KM", help="chain length (default 100 km)")
    p.add_argument("--payload", type=non_negative, default=DEFAULTS["payload_kg"], metavar="KG", help="payload per drone (default 0)")
    p.add_argument("--max-tjt", type=positive, default=DEFAULTS["select_max_tjt_h"], metavar="H",
                   help="time limit (default 30 h, the paper's arbitrary limit)")
    p.add_argument("--budget", type=positive, metavar="USD", help="budget for the chain")
    p.add_argument("--hops", choices=("ceil", "paper"), default="ceil", help="hop-count rule (default ceil)")
    p.add_argument("--payload-model", choices=("speed", "time"), default="speed", help="payload reading (default speed)")
    p.add_argument("--charging-cost", type=non_negative, default=DEFAULTS["charging_cost_usd"], metavar="USD",
                   help=f"charging system per drone (default {DEFAULTS['charging_cost_usd']:g} USD, as the paper; {PRICE_CAP})")
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


def run(args):
    import optim
    from optim.cli import tables as report

    result = optim.select_drone(
        distance_km=args.distance, payload_kg=args.payload, max_tjt_h=args.max_tjt, budget_usd=args.budget,
        hops=args.hops, payload_model=args.payload_model, charging_cost_usd=args.charging_cost,
        **catalogs(args),
    )
    meta = result.meta
    if args.format == "csv":  # one table: the ranking with payload (step 4) with steps 5-7 as columns
        frame = result.with_payload.copy()
        frame["within_limit"] = frame["drone"].isin(result.within_limit_with_payload)
        costed = dict(zip(result.costs["drone"], result.costs["cost_rank"])) if len(result.costs) else {}
        frame["cost_rank"] = frame["drone"].map(costed).astype("Int64")
        chosen = (result.recommendation or {}).get("drone")
        frame["recommended"] = frame["drone"] == chosen
        report.emit(report.with_meta(frame, meta), "csv")
        return 0
    if args.format == "json":
        doc = {
            "meta": meta,
            "inputs": result.inputs,
            "steps": [
                {"step": 1, "best_cell": result.best_cell},
                {"step": 2, "ranking": report.records(result.no_payload)},
                {"step": 3, "within_limit": result.within_limit_no_payload},
                {"step": 4, "ranking": report.records(result.with_payload)},
                {"step": 5, "within_limit": result.within_limit_with_payload},
                {"step": 6, "costs": report.records(result.costs)},
                {"step": 7, "recommendation": result.recommendation},
            ],
            "messages": result.messages,
        }
        print(report.to_json(doc))
        return 0
    print(report.assumptions(meta))
    for line in result.messages:
        print(line)
    if len(result.costs):
        print()
        report.emit(result.costs[["cost_rank", "drone", "hops", "tjt_h", "cost_usd", "within_budget"]],
                    "table", title="Step 6 cost ranking:")
    return 0
