"""Ranking drones for one cell, chain length and payload, and the 7-step method of [1].

:func:`rank_drones` is what ``optim rank`` prints; :func:`select` runs the selection method of
Section 4 of [1] step by step and returns every step's outcome.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from optim.model import chain, feasibility
from optim.design.explain import compact
from optim.design.scenario import check_longest
from optim.errors import InputError, check_positive

#: Columns of :func:`rank_drones` (units in the names; see the README).
RANK_COLUMNS = (
    "rank", "drone_id", "drone", "hops", "range_km", "speed_kmh", "flight_time_min",
    "battery_Wh", "charge_time_h", "tjt_h", "cost_usd", "feasible", "status", "reason", "hop_limit",
)
#: Columns added by :func:`rank_drones` when a radio bound is on.
RADIO_RANK_COLUMNS = ("flight_range_km", "radio_range_km", "horizon_limited", "throughput_bps")
#: Columns added by :func:`rank_drones` for hovering relays.
HOVER_RANK_COLUMNS = ("hover_power_W", "hover_endurance_h")


def best_cell(cells):
    """Step 1 of [1]: the cell with the highest power per area (lowest id on a tie).

    Parameters
    ----------
    cells : pandas.DataFrame
        Cell catalog (SI) [-].

    Returns
    -------
    pandas.Series
        The chosen row [-].
    """
    order = np.lexsort((cells["cell_id"].to_numpy(), -cells["power_per_area"].to_numpy()))
    return cells.iloc[order[0]]


def rank_drones(drones, cell, distance, payload=0.0, *, max_tjt=None, budget=None, sort="tjt",
                hops="ceil", payload_model="speed", panel_area=chain.PAPER_PANEL_AREA,
                charging_system_cost=chain.PAPER_CHARGING_SYSTEM_COST, max_hop_length=None, radio=None,
                relay="ground", antenna_height=0.3, hover_height=100.0, relay_factor=0.5, link_model=None):
    """Rank every drone of a catalog for one cell, chain length and payload.

    Parameters
    ----------
    drones : pandas.DataFrame
        Drone catalog (SI), from :func:`optim.catalog.load_drones` [-].
    cell : pandas.Series
        One row of the cell catalog [-].
    distance : float
        Chain length D: finite, > 0 and at most :data:`optim.design.scenario.MAX_DISTANCE` (1e9 km, as
        the design search) [m].
    payload : float
        Payload per drone [kg].
    max_tjt : float, optional
        Time limit on the TJT, a constraint as everywhere (:mod:`optim.model.feasibility`): drones
        over it stay listed, ``infeasible`` with the reason [s].
    budget : float, optional
        Limit on the chain cost, a constraint like ``max_tjt`` [USD].
    sort : {"tjt", "cost"}
        Ranking key; feasible drones first, drones with an unknown key last [-].
    hops, payload_model : str
        Named rules of :mod:`optim.model.chain` [-].
    panel_area : float
        Panel area [m^2].
    charging_system_cost : float
        Charging system per drone [USD].
    max_hop_length : float, optional
        Fixed radio range bounding the hop length [m].
    radio : optim.model.link.RadioParameters or str, optional
        Radio whose link budget bounds the hop length; None (default) for none [-].
    relay, antenna_height, hover_height, relay_factor, link_model
        As in :func:`optim.model.chain.chain_grid`: relay placement ``"ground"``/``"hover"`` [-],
        antenna height of landed nodes [m], height of hovering relays [m], half-duplex relay factor
        [-] and path-loss model [-].

    Returns
    -------
    pandas.DataFrame
        Columns :data:`RANK_COLUMNS` (``hop_limit`` is ``flight`` when no radio bound is on), then
        :data:`RADIO_RANK_COLUMNS` with a radio bound and :data:`HOVER_RANK_COLUMNS` for hovering
        relays; ``rank`` is 1.. for evaluated drones and missing (``<NA>``) for skipped ones, which
        are listed last with their reason [-].
    """
    import pandas as pd

    if sort not in ("tjt", "cost"):
        raise InputError("allowed: tjt|cost", parameter="sort", value=f"'{sort}'")
    if np.isfinite(distance):  # NaN and inf are chain_grid's to name
        check_longest(distance)
    for name, limit in (("max_tjt", max_tjt), ("budget", budget)):
        if limit is not None:
            check_positive(name, limit)
    check_positive("panel_area", panel_area)
    check_positive("charging_system_cost", charging_system_cost, allow_zero=True, high=chain.MAX_PRICE_USD)
    grid = chain.chain_grid(drones, cell.to_frame().T.astype({"cell_id": int, "power_per_area": float}),
                            distance, payload, hops=hops, payload_model=payload_model,
                            panel_area=panel_area, charging_system_cost=charging_system_cost,
                            max_hop_length=max_hop_length, radio=radio, relay=relay,
                            antenna_height=antenna_height, hover_height=hover_height,
                            relay_factor=relay_factor, link_model=link_model)
    out = pd.DataFrame({
        "drone_id": grid["drone_id"].to_numpy(),
        "drone": grid["model"].to_numpy(),
        "hops": grid["hops"].to_numpy(),
        "range_km": grid["hop_length"].to_numpy() / 1e3,
        "speed_kmh": grid["speed"].to_numpy() * 3.6,
        "flight_time_min": grid["flight_time"].to_numpy() / 60.0,
        "battery_Wh": drones["battery_energy_Wh"].to_numpy(),
        "charge_time_h": grid["charge_time"].to_numpy() / 3600.0,
        "tjt_h": grid["tjt"].to_numpy() / 3600.0,
        "cost_usd": grid["cost_usd"].to_numpy(),
        "status": grid["status"].to_numpy(object),
        "reason": grid["reason"].to_numpy(object),
        "hop_limit": grid["hop_limit"].to_numpy(object),
    })
    extra = []
    if "radio_range" in grid:
        out["flight_range_km"] = grid["flight_range"].to_numpy() / 1e3
        out["radio_range_km"] = grid["radio_range"].to_numpy() / 1e3
        out["horizon_limited"] = grid["horizon_limited"].to_numpy()
        out["throughput_bps"] = grid["throughput_bps"].to_numpy()
        extra += list(RADIO_RANK_COLUMNS)
    if "hover_endurance" in grid:
        out["hover_power_W"] = grid["hover_power"].to_numpy()
        out["hover_endurance_h"] = grid["hover_endurance"].to_numpy() / 3600.0
        extra += list(HOVER_RANK_COLUMNS)
    evaluated = (out["status"] != "skipped").to_numpy()
    limits = feasibility.limit_masks(grid["tjt"].to_numpy(), out["cost_usd"].to_numpy(), out["hops"].to_numpy(),
                                     max_tjt=max_tjt, budget=budget)
    # the catalog rules of chain_grid precede every limit in feasibility.RULES (limits decide only where
    # ok), except the lowest rule, lift unverified, which any limit precedes
    status, reasons = feasibility.classify(limits, (len(out),))
    first = (out["status"] != "ok").to_numpy() & ~((out["status"] == "lift unverified").to_numpy() & (status != "ok"))
    status = np.where(first, out["status"].to_numpy(object), status)
    reasons = np.where(first, out["reason"].to_numpy(object), reasons)
    out["status"] = status
    feasible = status == "ok"
    out["feasible"] = feasible
    out["reason"] = reasons

    key = out["tjt_h"] if sort == "tjt" else out["cost_usd"]
    secondary = out["tjt_h"] if sort == "cost" else out["cost_usd"]
    order = np.lexsort((
        out["drone_id"].to_numpy(),
        np.nan_to_num(secondary.to_numpy(), nan=np.inf),
        np.nan_to_num(key.to_numpy(), nan=np.inf),
        ~out["feasible"].to_numpy(),
        ~evaluated,
    ))
    out = out.iloc[order].reset_index(drop=True)
    ranks = np.where(out["status"] != "skipped", np.arange(1, len(out) + 1), -1)
    out.insert(0, "rank", pd.array(np.where(ranks > 0, ranks, 0), dtype="Int64"))
    out.loc[ranks < 0, "rank"] = pd.NA
    # a count beyond 2**53 is no exact integer (and wraps in int64: D = 1e300 km printed -9.2e18 drones): missing
    hops = out["hops"].to_numpy(dtype=float)
    countable = np.isfinite(hops) & (hops <= 2.0 ** 53)
    out["hops"] = pd.array(np.where(countable, hops, 0).astype(np.int64), dtype="Int64")
    out.loc[(out["status"] == "skipped").to_numpy() | ~countable, "hops"] = pd.NA
    out.loc[~countable, "cost_usd"] = np.nan  # n x price of an uncountable n is no cost (it overflowed to inf)
    return out[list(RANK_COLUMNS) + extra]


@dataclass
class Selection:
    """Outcome of the 7-step method of [1] (Section 4), one field per step.

    Attributes
    ----------
    inputs : dict
        distance_km, payload_kg, max_tjt_h, budget_usd, hops, payload_model, charging_cost_usd and the
        catalog versions [-].
    best_cell : dict
        Step 1: cell_id and power_per_100cm2_W [W].
    no_payload : pandas.DataFrame
        Step 2: the ranking without payload (:data:`RANK_COLUMNS`) [-].
    within_limit_no_payload : list of str
        Step 3: drones whose TJT without payload is within the limit [-].
    with_payload : pandas.DataFrame
        Step 4: the ranking with the payload [-].
    within_limit_with_payload : list of str
        Step 5: drones whose TJT with payload is within the limit [-].
    costs : pandas.DataFrame
        Step 6: cost ranking of the drones of step 5 (drones with unknown price listed apart) [-].
    recommendation : dict or None
        Step 7: the cheapest drone within the budget (ties: shorter TJT), or None [-].
    messages : list of str
        What each step concluded, in words [-].
    """

    inputs: dict
    best_cell: dict
    no_payload: object
    within_limit_no_payload: list
    with_payload: object
    within_limit_with_payload: list
    costs: object
    recommendation: dict | None
    messages: list = field(default_factory=list)


def select(drones, cells, distance, payload=0.0, *, max_tjt=30 * 3600.0, budget=None, hops="ceil",
           payload_model="speed", charging_system_cost=chain.PAPER_CHARGING_SYSTEM_COST):
    """Run the 7-step selection method of [1] (end of Section 4).

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs (SI) [-].
    distance : float
        Chain length D [m].
    payload : float
        Payload per drone [kg].
    max_tjt : float
        Time limit on the TJT; the paper's arbitrary 30 h by default (Section 3) [s].
    budget : float, optional
        Budget for the chain [USD].
    hops, payload_model : str
        Named rules of :mod:`optim.model.chain` [-].
    charging_system_cost : float
        Charging system per drone [USD].

    Returns
    -------
    Selection
        Every step's outcome [-].
    """
    if budget is not None:
        check_positive("budget", budget)
    msgs = []
    cell = best_cell(cells)
    msgs.append(f"Step 1: the most efficient cell is {int(cell['cell_id'])} "
                f"({cell['power_per_area'] / 100:.4g} W per 100 cm2).")
    kw = dict(hops=hops, payload_model=payload_model, charging_system_cost=charging_system_cost)
    r0 = rank_drones(drones, cell, distance, 0.0, max_tjt=max_tjt, **kw)
    ok0 = r0[r0["status"] != "skipped"]
    msgs.append(f"Step 2: TJT over {distance / 1e3:g} km computed for {len(ok0)} drones "
                f"({len(r0) - len(ok0)} skipped: no speed); best {ok0.iloc[0]['drone']} "
                f"{compact(ok0.iloc[0]['tjt_h'], 2)} h." if len(ok0) else "Step 2: no drone has the data needed.")
    within0 = r0.loc[r0["feasible"], "drone"].tolist()
    if within0:
        msgs.append(f"Step 3: {len(within0)} drone(s) within {max_tjt / 3600:g} h: " + ", ".join(within0) + ".")
    else:
        msgs.append(f"Step 3: no drone builds the chain within {max_tjt / 3600:g} h: choose other drones or cells.")
    r1 = rank_drones(drones, cell, distance, payload, max_tjt=max_tjt, **kw)
    ok1 = r1[r1["status"] != "skipped"]
    if payload > 0:
        msgs.append(f"Step 4: TJT with {payload:g} kg payload computed for {len(ok1)} drones "
                    f"({len(r1) - len(ok1)} skipped: speed or mass unknown).")
    else:
        msgs.append("Step 4: no payload: same as step 2.")
    within1 = r1.loc[r1["feasible"], "drone"].tolist()
    if within1:
        msgs.append(f"Step 5: {len(within1)} drone(s) within {max_tjt / 3600:g} h with the payload: "
                    + ", ".join(within1) + ".")
    else:
        msgs.append(f"Step 5: no drone meets {max_tjt / 3600:g} h with {payload:g} kg: "
                    "reduce the payload or change the set of drones or cells.")
    costs = r1[r1["feasible"]].copy()
    costs = rank_costs(costs, budget)
    priced = costs[costs["cost_usd"].notna()]
    unpriced = costs[costs["cost_usd"].isna()]["drone"].tolist()
    msgs.append(f"Step 6: cost of the chain for {len(priced)} drone(s) with a known price"
                + (f"; price unknown for {', '.join(unpriced)}." if unpriced else "."))
    rec = None
    affordable = priced[priced["within_budget"]]
    if len(affordable):
        top = affordable.iloc[0]
        rec = {"drone_id": int(top["drone_id"]), "drone": top["drone"], "hops": int(top["hops"]),
               "tjt_h": float(top["tjt_h"]), "cost_usd": float(top["cost_usd"])}
        msgs.append(f"Step 7: recommended {top['drone']}: {int(top['hops'])} drones, "
                    f"TJT {compact(top['tjt_h'], 2)} h, cost {compact(top['cost_usd'], 0)} USD.")
    else:
        msgs.append("Step 7: no drone satisfies both the time limit and the budget.")
    inputs = {"distance_km": distance / 1e3, "payload_kg": payload, "max_tjt_h": max_tjt / 3600,
              "budget_usd": budget, "hops": hops, "payload_model": payload_model,
              "charging_cost_usd": charging_system_cost,
              "drones_catalog": drones.attrs.get("catalog", {}), "cells_catalog": cells.attrs.get("catalog", {})}
    return Selection(inputs, {"cell_id": int(cell["cell_id"]), "power_per_100cm2_W": float(cell["power_per_area"] / 100)},
                     r0, within0, r1, within1, costs, rec, msgs)


def rank_costs(frame, budget=None):
    """Order drones by chain cost (ties: shorter TJT) and flag those within the budget.

    Parameters
    ----------
    frame : pandas.DataFrame
        Rows of :func:`rank_drones` [-].
    budget : float, optional
        Budget [USD].

    Returns
    -------
    pandas.DataFrame
        The rows re-ranked (``cost_rank``) with a boolean ``within_budget`` column [-].
    """
    order = np.lexsort((frame["drone_id"].to_numpy(), frame["tjt_h"].to_numpy(),
                        np.nan_to_num(frame["cost_usd"].to_numpy(dtype=float), nan=np.inf)))
    out = frame.iloc[order].reset_index(drop=True)
    out.insert(0, "cost_rank", np.arange(1, len(out) + 1))
    cost = out["cost_usd"].to_numpy(dtype=float)
    out["within_budget"] = np.isfinite(cost) & (cost <= (np.inf if budget is None else budget))
    return out
