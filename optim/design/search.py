"""The joint design search: drone x cell x panel area x hop count, with the optimal battery mass.

For every discrete choice (catalog drone, solar cell, panel area, number of drones n) the battery
mass m_b is a one-dimensional continuous decision. E_A2G(m_b) is concave (linear for the
default alpha = 1 datasheet model, strictly concave for alpha = 3/2 and for Zeng's rotor model,
see :mod:`optim.model.node`), and every other constraint is monotone in m_b:

- ``TJT = D/V + (n-1) E_b(m_b) / P_panel <= max_tjt`` -> an upper bound on m_b;
- ``cost = n (drone + charging system + panel + battery_cost_per_Wh E_b) <= budget`` -> an
  upper bound on m_b (or no bound when the battery is free);
- ``m <= MTOW`` where known -> an upper bound;
- ``E_A2G(m_b) >= min_e_a2g`` (at least 0: the hop must be flyable) -> an interval, found from
  the roots of the concave E_A2G;
- the user's battery range (``resize = (lo, hi)`` as fractions of the stock battery) or the stock
  battery alone.

So the feasible set of m_b is an interval [a, b] and the optimum is exact: the maximiser of E_A2G
clipped to [a, b] (objective ``energy``), or a (objectives ``tjt`` and ``cost``, both increasing
in m_b; ties in cost are broken by TJT, then by E_A2G). All designs are evaluated as flat numpy
arrays; there is no Python loop over designs. The hop count is enumerated from the smallest n
whose hop can be flown up to a bound beyond which no n can be better (from the time limit, the
budget, ``max_hops``, or for ``tjt``/``cost`` from the best design found at smaller n).

Payload reading: the node's travel speed v (the D/v term of the TJT) follows
``Scenario.payload_model`` exactly as ``rank`` does (:func:`optim.design.node_energy.travel_speed`);
its energy per metre, hence E_A2G and the hop count, is the same under both readings.

Modules: :mod:`optim.design.scenario` (the question and its checks), :mod:`optim.design.node_energy`
(the node model), :mod:`optim.design.search_batch` (the rows, the hop-count range and their
expansion, for one scenario or for many at once), this module (the exact battery solve and the table),
:mod:`optim.design.simulated` (the simulated makespan of a design).

The ``binding`` column names what fixes the chosen battery mass: ``stock`` (no resizing),
``interior`` (dE_A2G/dm_b = 0), ``max-tjt``, ``budget``, ``mtow``, ``min-energy`` (the hop just
closes or E_A2G = min_e_a2g), ``battery-min``, ``battery-max`` (the user's range).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations


import numpy as np

from optim.design import progress as _progress
from optim.design import search_batch, search_panel
from optim.design.node_energy import Energy, SunTJT, argmax, bisect, bound_power, node_table
from optim.design.scenario import (DESIGN_COLUMNS, ENERGY_TOLERANCE, MAX_DESIGNS, OBJECTIVES, Scenario,
                                   SearchResult)
from optim.design.simulated import SLOTS as SIMULATED_SLOTS
from optim.design.simulated import (check_one_start, rank_simulated, simulate_design, simulated_lower_bound,
                                    simulated_makespan)
from optim.errors import InputError
from optim.model import chain, feasibility

__all__ = ["check_one_start", "DESIGN_COLUMNS", "ENERGY_TOLERANCE", "MAX_DESIGNS", "OBJECTIVES", "Scenario", "SearchResult", "evaluate",
           "explain_infeasible", "node_table", "panel_mass", "rank", "rank_order", "rank_simulated", "search",
           "SIMULATED_SLOTS", "simulate_design", "simulated_lower_bound", "simulated_makespan"]

# ------------------------------------------------------------------------------------------
# the search
# ------------------------------------------------------------------------------------------
def _panel_rates(cells, scenario):
    """Per-cell areal density [kg/m^2], price per area [USD/m^2] and the charging system's fixed part [USD].

    ``panel_model="paper"``: no mass, no per-area price, the flat ``charging_system_cost`` of [1].
    ``catalog``: the override, else the catalog's value (derived ones included), else the derivation
    rules of :mod:`optim.model.panel` (3 mm default thickness; 4 USD per rated W); the fixed part is
    ``charging_system_cost`` less the cells of the paper's 100 cm^2 panel of cell 25 at its derived
    price (:func:`optim.model.panel.paper_cell_price_per_area`, or the price override), whatever
    cells the catalog holds.
    """
    from optim.model import panel

    n_cells = len(cells)
    if scenario.panel_model == "paper":
        return np.zeros(n_cells), np.zeros(n_cells), scenario.charging_system_cost
    ppa = cells["power_per_area"].to_numpy(float)

    def column(name, fallback):
        values = cells[name].to_numpy(float) if name in cells else np.full(n_cells, np.nan)
        return np.where(np.isfinite(values), values, fallback)

    density = column("panel_areal_density", panel.areal_density_from_thickness(np.full(n_cells, np.nan)))
    price = column("panel_price_per_area", panel.price_per_area_from_power(ppa))
    if scenario.panel_areal_density is not None:
        density = np.full(n_cells, float(scenario.panel_areal_density))
    # the split of [1]'s charging system uses the derived price of cell 25 (or the override)
    price_25 = panel.paper_cell_price_per_area()
    if scenario.panel_price_per_area is not None:
        price = np.full(n_cells, float(scenario.panel_price_per_area))
        price_25 = float(scenario.panel_price_per_area)
    try:
        fixed = panel.charging_system_fixed_cost(price_25, scenario.charging_system_cost)
    except InputError as err:
        raise InputError(f"below the cells of the paper's 100 cm2 panel of cell 25 "
                         f"({price_25 * panel.PAPER_PANEL_AREA:.2f} USD at {price_25:g} USD/m2); allowed: at least "
                         "that, or {panel_model} paper", parameter="charging_system_cost",
                         value=f"{scenario.charging_system_cost:g}", refs=("panel_model",)) from err
    return density, price, fixed


def set_area(p, area, scenario):
    """Set the panel area of design rows and everything that follows from it (in place; returns p).

    Panel mass rho_A A joins the payload as extra mass (it shortens the hop through the node
    model, Eq. 8 of [1] for alpha = 1); the cells' price p_A A joins the drone's price; the
    charging power is the stored part of the cell's power per area times A (Eq. 4 of [1] at
    ``irradiance_ratio`` and ``charge_efficiency``, :func:`optim.model.chain.panel_power`).
    """
    area = np.asarray(area, dtype=float)
    p["panel_area"] = area
    p["charging_power"] = chain.panel_power(p["power_density"], area, scenario.irradiance_ratio,
                                           scenario.charge_efficiency)
    p["panel_mass"] = p["areal_density"] * area
    p["extra_mass"] = p["s_payload"] + p["panel_mass"]
    p["unit_price"] = p["price"] + p["panel_price"] * area  # drone and cells, without the fixed charging part
    p["node_cost"] = p["unit_price"] + p["charging_fixed"]
    return p


def panel_mass(cells, cell_id, area, scenario):
    """Mass of a panel of one catalog cell under the scenario's panel model, as the search weighs it.

    The areal density of :func:`_panel_rates` (zero under ``panel_model="paper"``) times the area;
    :func:`optim.simulate_chain` uses it to simulate the design the search evaluated.

    Parameters
    ----------
    cells : pandas.DataFrame
        Cell catalog (SI) [-].
    cell_id : int
        The cell [-].
    area : float
        Panel area [m^2].
    scenario : Scenario
        The question (its panel model and overrides) [-].

    Returns
    -------
    float
        Panel mass [kg].
    """
    one = cells[cells["cell_id"] == cell_id]
    density, _, _ = _panel_rates(one, scenario)
    return float(density[0] * area)


#: Scenario fields :func:`_panel_rates` reads (with the cells) [-].
PANEL_RATE_FIELDS = ("panel_model", "panel_areal_density", "panel_price_per_area", "charging_system_cost")


def _cell_rates(cells, scenario, cache=None):
    """(cell_id, power per area, areal density, price per area, fixed part) of the cells under the
    scenario's panel model, from ``cache`` (a dict kept by the caller for one cell catalog) when known."""
    key = tuple(getattr(scenario, name) for name in PANEL_RATE_FIELDS)
    if cache is not None and key in cache:
        return cache[key]
    density, price, fixed = _panel_rates(cells, scenario)
    rates = (cells["cell_id"].to_numpy(np.int64), cells["power_per_area"].to_numpy(float), density, price, fixed)
    if cache is not None:
        cache[key] = rates
    return rates


def _designs(nodes, cells, scenario, areas=None, cache=None):
    """Expand nodes x cells x panel areas (the hop count is added later); ``areas`` overrides the
    scenario's; ``cache``: see :func:`_cell_rates`; it also keeps the rows of each node table, panel
    setting and payload, which scenarios differing only in their other scenario columns share."""
    key = None
    if cache is not None:
        key = ("designs", id(nodes), repr((areas, scenario.panel_tiles, scenario.panel_areas)), scenario.payload,
               scenario.irradiance_ratio, *(getattr(scenario, name) for name in PANEL_RATE_FIELDS))
        if key in cache:
            rows = cache[key][1]
            return dict(rows, **search_batch.scenario_columns(scenario, len(rows["cell_id"])))
    n_nodes, n_cells = len(nodes["drone_id"]), len(cells)
    if areas is not None:
        area = np.broadcast_to(np.asarray(areas, dtype=float)[None, :], (n_cells, len(areas)))
    elif scenario.panel_tiles is not None:
        tiles = np.asarray(scenario.panel_tiles, dtype=float)
        area = cells["cell_area"].to_numpy(float)[:, None] * tiles[None, :]  # (cells, k)
    else:
        area = np.broadcast_to(np.asarray(scenario.panel_areas, dtype=float)[None, :],
                               (n_cells, len(scenario.panel_areas)))
    k = area.shape[1]
    ni, ci, ai = np.meshgrid(np.arange(n_nodes), np.arange(n_cells), np.arange(k), indexing="ij")
    ni, ci, ai = ni.ravel(), ci.ravel(), ai.ravel()
    p = {key: (np.asarray(v)[ni] if key != "rotor" else [v[i] for i in ni]) for key, v in nodes.items()}
    cell_id, power_density, density, price, fixed = _cell_rates(cells, scenario, cache)
    p["cell_id"] = cell_id[ci]
    p["power_density"] = power_density[ci]
    p["areal_density"] = density[ci]
    p["panel_price"] = price[ci]
    p["charging_fixed"] = np.full(len(ci), float(fixed))
    p.update(search_batch.scenario_columns(scenario, len(ci)))
    p = set_area(p, area[ci, ai], scenario)
    if key is not None:
        cache[key] = (nodes, dict(p))  # the node table kept alive: its id stays its own
    return p


def evaluate(drones, cells, scenario, rotorcraft=None, *, n_limit_for_unbounded=None, progress=None, keep=1,
             per="none"):
    """Evaluate every discrete design with its optimal battery mass.

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs (SI) [-].
    scenario : Scenario
        The design question [-].
    rotorcraft : dict, optional
        Rotor entries to include (e.g. ``{"reference-uav": optim.model.propulsion.reference_uav()}``) [-].
    progress : None, callable or optim.design.progress.Meter
        None (default): silent; a callable: called with an
        :class:`optim.design.progress.DesignProgress` after every block of real-sun journeys and
        once more at the end (``final=True``); a :class:`~optim.design.progress.Meter`: counted
        on it, closed by its owner. The result is the same either way [-].
    keep : int
        Designs the caller lists (``optim design --top``): without a limit on n every design that
        can beat or tie the ``keep``-th best is evaluated, not only those that can beat the best [-].
    per : {"none", "drone", "cell"}
        The caller lists the best design per drone or cell (``--per``) [-].

    Returns
    -------
    SearchResult
        All evaluated designs, the feasible ones ranked, the skipped drones [-].
    """
    import pandas as pd

    meter, owned = _progress.meter_for(progress)
    p, bounds_p, skipped = search_batch.scenario_rows(drones, cells, scenario, rotorcraft)
    if p is None:
        result = SearchResult(pd.DataFrame(columns=list(DESIGN_COLUMNS)), pd.DataFrame(columns=list(DESIGN_COLUMNS)),
                              skipped, scenario, ["no drone has the data this question needs"])
    else:
        q, sol, n, errors = search_batch.solve(p, bounds_p, scenario, meter=meter, keep=keep, per=per)
        if errors:
            raise errors[0]
        designs = _frame(q, sol, n, scenario)
        notes = [sol["robust"]["note"]] if sol["robust"].get("note") else []
        result = SearchResult(designs, rank(designs, scenario.objective), skipped, scenario, notes)
    if owned:
        meter.close()
    return result


def _area_range(scenario):
    """(lo, hi) of the continuous panel area, hi capped by ``max_panel_area`` [m^2]."""
    lo, hi = (float(v) for v in scenario.panel_area_range)
    if scenario.max_panel_area is not None:
        hi = min(hi, float(scenario.max_panel_area))
    return lo, hi


def _panel_cap(p, scenario):
    """Largest panel of each row: the drone catalog's ``max_panel_area_cm2`` and ``max_panel_area`` [m^2]."""
    cap = np.where(np.isfinite(p["max_panel_area"]), p["max_panel_area"], np.inf)
    return cap if scenario.max_panel_area is None else np.minimum(cap, scenario.max_panel_area)


def _solve_rows(p, scenario, n, meter=None):
    """The designs of rows ``p`` at hop counts ``n``: (rows at their panel area, solution).

    With a given panel area this is :func:`_solve` (its real-sun journeys counted on ``meter``,
    an :class:`optim.design.progress.Meter`); with ``panel_area_range`` (a constant sun) the
    exact joint optimum of area and battery comes first
    (:func:`optim.design.search_panel.panel_optimum`), then :func:`_solve` at that area computes
    every column and the reasons.
    """
    if scenario.panel_area_range is None:
        return p, _solve(p, scenario, n, meter)
    lo, hi = _area_range(scenario)
    area, _, panel_binding = search_panel.panel_optimum(p, n, scenario, lo, np.minimum(hi, _panel_cap(p, scenario)))
    q = set_area(dict(p), area, scenario)
    sol = _solve(q, scenario, n, meter)
    sol["panel_binding"] = np.where(sol["feasible"], panel_binding, feasibility.label(""))
    return q, sol


def _by_kind(kind, rotor, datasheet):
    """``rotor`` where ``kind`` is 1 (rotor entries), else ``datasheet``: ``datasheet`` itself
    without rotor rows [-]."""
    return datasheet if not (kind == 1).any() else np.where(kind == 1, rotor, datasheet)


def _solve(p, scenario, n, meter=None):
    """Optimal battery mass of every design (flat arrays); returns a dict of arrays.

    The limits become bounds on m_b by the algebraic inverses of the chain equations of [1]
    (:mod:`optim.model.chain`), with E_b = e m_b (e the battery's energy per kg):

    - Eq. (3), TJT = D / v + (n - 1) e m_b / P_c <= max_tjt  <=>  m_b <= (max_tjt - D / v) P_c / ((n - 1) e);
    - Eq. (11), n (c_unit + c_charging + k e m_b) <= budget  <=>  m_b <= (budget / n - c_unit - c_charging) / (k e),
      k the battery cost per J;
    - the MTOW: m_ref + m_x + m_b - m_b0 <= MTOW.

    The TJT and cost of the chosen battery are then computed forward by
    :func:`optim.model.chain.charge_time`, :func:`optim.model.chain.total_journey_time` and
    :func:`optim.model.chain.chain_cost`, and the reasons come from :mod:`optim.model.feasibility`.
    Under a real sun the journeys are counted on ``meter`` (:class:`optim.design.progress.Meter`).
    """
    p = dict(p)
    D = p["s_distance"]
    n = np.asarray(n, dtype=float)
    p["hop_length"] = D / n
    em = Energy(p, scenario)
    lo0, hi0 = np.asarray(p["battery_lo"], dtype=float), np.asarray(p["battery_hi"], dtype=float)
    e_per_kg = em.battery_energy(np.ones_like(lo0))  # E_b is linear in m_b
    upper = hi0.copy()
    # what binds, as codes into BINDINGS (one string array at the end)
    upper_name = np.full(len(n), _BIND["battery-max" if scenario.resize is not None else "stock"])
    upper_name[p["kind"] == 1] = _BIND["battery-max"]

    bounds = {}  # every limit's own upper bound, so each violated rule is known (not only the binding one)

    def tighten(bound, name):
        nonlocal upper
        bounds[name] = bound
        better = bound < upper
        upper = np.where(better, bound, upper)
        upper_name[better] = _BIND[name]

    with np.errstate(divide="ignore", invalid="ignore"):
        if scenario.max_tjt is not None:
            slack = p["s_max_tjt"] - D / p["travel_speed"]
            power = bound_power(p, scenario, p["s_max_tjt"])  # safe under a real sun too
            m_t = np.where(n > 1, slack * power / ((n - 1) * e_per_kg), np.where(slack >= 0, np.inf, -np.inf))
            tighten(m_t * (1 + 1e-12), "max-tjt")
        if scenario.budget is not None:
            c_kg = scenario.battery_cost_per_Wh * e_per_kg / 3600.0
            room = p["s_budget"] / n - p["node_cost"]
            m_c = np.where(c_kg > 0, room / c_kg, np.where(room >= -1e-9, np.inf, -np.inf))
            m_c = np.where(np.isnan(room), -np.inf, m_c)  # unknown price: budget cannot be met
            tighten(m_c * (1 + 1e-12), "budget")
        loaded = p["reference_mass"] + p["extra_mass"]
        base_mass = _by_kind(p["kind"], loaded, loaded - p["stock_battery_mass"])
        m_w = np.where(np.isfinite(p["mtow"]), p["mtow"] - base_mass, np.inf)
        tighten(m_w, "mtow")
    lower = lo0
    lower_name = np.full(len(n), _BIND["battery-min" if scenario.resize is not None else "stock"])
    lower_name[p["kind"] == 1] = _BIND["battery-min"]
    # for the stock battery, lower == upper; keep within float noise
    with np.errstate(invalid="ignore"):  # upper = -inf (a limit no battery meets): not ok
        box_ok = lower <= upper + 1e-12 * np.maximum(1.0, np.abs(upper))
    hi = np.where(box_ok, np.minimum(np.maximum(upper, lower), hi0), lower)
    lo = lower

    # concave E_A2G on [lo, hi]: maximiser, then the interval where E_A2G >= min_e_a2g
    x_star = argmax(em, lo, hi)
    e_star = em(x_star)[0]
    target = p["s_min_e_a2g"]
    tol = ENERGY_TOLERANCE * np.maximum(1.0, np.abs(em.battery_energy(np.maximum(hi, 1e-12))))
    energy_ok = e_star >= target - tol
    e_lo = em(lo)[0]
    # the smallest battery closes the hop within its own energy's tolerance, not hi's: a huge battery range
    # (hi 1e12 x stock) must not pass a hop that falls short by kJ
    tol_lo = ENERGY_TOLERANCE * np.maximum(1.0, np.abs(em.battery_energy(np.maximum(lo, 1e-12))))
    a = np.where(e_lo >= target - np.minimum(tol, tol_lo), lo, np.nan)
    need_root = energy_ok & np.isnan(a)
    if need_root.any():  # the other rows halve [0, 1] in the same steps whatever their values: -1, not computed
        rows = np.flatnonzero(need_root)
        sub, sub_target = em.subset(rows), target[rows]

        def short(m):  # positive below the target
            out = np.full(len(m), -1.0)
            out[rows] = -(sub(m[rows])[0] - sub_target)
            return out
        root = bisect(short, np.where(need_root, lo, 0.0), np.where(need_root, x_star, 1.0), groups=p.get("group"))
        a = np.where(need_root, root, a)
    span = 1e-12 * np.maximum(1.0, hi)
    if scenario.objective == "energy":
        mb = x_star
        at_hi = x_star >= hi - span
        at_lo = x_star <= lo + span
        binding = np.where(at_hi & ~at_lo, upper_name, np.where(at_lo & ~at_hi, lower_name, _BIND["interior"]))
        binding = np.where(at_hi & at_lo, np.where(upper < hi0, upper_name, lower_name), binding)
    else:
        mb = np.where(np.isnan(a), lo, a)
        binding = np.where(~np.isnan(a) & (a > lo + span), _BIND["min-energy"], lower_name)
    if scenario.resize is None:
        binding = np.where(p["kind"] == 0, _BIND["stock"], binding)
    real_sun_late = np.zeros(len(n), dtype=bool)
    if scenario.sun != "constant":
        sun = SunTJT(p, n, scenario, em, meter)
        if scenario.max_tjt is not None:
            # the real-sun TJT grows with the battery energy: lower the battery to meet the limit
            late = sun(mb) > scenario.max_tjt
            if scenario.objective == "energy":
                mb, can = sun.lower_to_limit(mb, np.where(np.isnan(a), lo, a), late, scenario.max_tjt)
                binding = np.where(can, _BIND["max-tjt"], binding)
                late = late & ~can
            real_sun_late = late
    e, _ = em(mb)
    e_b = em.battery_energy(mb)
    t_c = chain.charge_time(e_b, p["charging_power"])
    tjt = chain.total_journey_time(D, p["travel_speed"], n, t_c)  # Eq. 3 of [1], the one implementation
    robust = {}
    if scenario.sun != "constant":
        tjt, stats = sun.summary(mb)
        t_c = np.full(len(n), np.nan)  # no single charge time under a real sun
        if stats is not None:  # a start window: the quantile ranks, median and worst reported
            p50, pq, worst = stats
            robust = {"quantile": sun.sun.quantile, "p50": p50, "pq": pq, "worst": worst,
                      "starts": len(sun.sun.offsets)}
        robust["note"] = sun.sun.note
    cost = chain.chain_cost(n, p["unit_price"] + scenario.battery_cost_per_Wh * e_b / 3600.0,
                            p["charging_fixed"])  # Eq. 11 of [1], the cells' price in the unit price

    unknown_price = ~np.isfinite(p["price"]) & (scenario.budget is not None)

    def violated(name):
        if name not in bounds:
            return np.zeros(len(n), dtype=bool)
        with np.errstate(invalid="ignore"):
            return ~(lower <= bounds[name] + 1e-12 * np.maximum(1.0, np.abs(bounds[name])))

    # the load is payload plus panel; a relative 1e-12 keeps a panel sized exactly at the lift
    # limit (search_panel) on the feasible side
    load = p["extra_mass"] / (1 + 1e-12)
    masks = {
        "over_lift": feasibility.over_lift(load, p["max_payload"]),
        "lift_unverified": feasibility.lift_unverified(load, p["max_payload"], p["mtow"])
        & (p["kind"] == 0),  # rotor entries: Zeng's model gives the power at the loaded mass
        "over_mtow": violated("mtow"),
        "over_panel_area": p["panel_area"] > _panel_cap(p, scenario) * (1 + 1e-12),
        "price_unknown": unknown_price,
        "over_budget": violated("budget") & ~unknown_price,
        "over_max_tjt": violated("max-tjt") | real_sun_late,
        "no_arrival": np.isposinf(tjt),  # a real sun's schedule that does not end within the horizon
        **feasibility.limit_masks(hops=n, max_hops=scenario.max_hops),
        "below_min_energy": ~energy_ok & (target > 0),
        "hop_unflyable": ~energy_ok & (target <= 0),
    }
    rule = feasibility.rule_codes(masks, (len(n),))
    status, reason = feasibility.code_labels(rule)
    feasible = _CODE_FEASIBLE[rule]  # reason == "", by the rule's code
    mass = p["reference_mass"] + p["extra_mass"] + mb
    mass = _by_kind(p["kind"], mass, mass - p["stock_battery_mass"])
    mass = np.where(p["mass_known"], mass, np.nan)
    return {"battery_mass": mb, "e_a2g": e, "battery_energy": e_b, "charge_time": t_c, "tjt": tjt, "cost": cost,
            "feasible": feasible, "binding": BINDINGS[np.where(feasible, binding, _BIND[""])], "reason": reason, "mass": mass,
            "status": status, "rule": rule, "robust": robust}


#: The ``binding`` labels of :func:`_solve` ('' where infeasible) [-].
BINDINGS = np.array(["", "stock", "interior", "battery-min", "battery-max", "max-tjt", "budget", "mtow", "min-energy"],
                    dtype=object)
#: Label -> its code into :data:`BINDINGS` [-].
_BIND = {name: np.int8(code) for code, name in enumerate(BINDINGS)}
#: Whether each rule code of :func:`optim.model.feasibility.rule_codes` leaves a design feasible (no reason) [-].
_CODE_FEASIBLE = np.array([reason == "" for reason in feasibility.CODE_REASON])


def design_columns(p, sol, n):
    """The columns of :data:`DESIGN_COLUMNS` of solved design rows, as numpy arrays (strings as objects).

    Parameters
    ----------
    p : dict of numpy.ndarray
        Design rows (with the per-row scenario columns of :mod:`optim.design.search_batch`) [-].
    sol : dict
        Their solution by :func:`_solve_rows` [-].
    n : numpy.ndarray
        Hop counts [-].

    Returns
    -------
    dict of numpy.ndarray
        Column name -> values, in the units of :data:`DESIGN_COLUMNS` [-].
    """
    stock = p["stock_battery_mass"]
    return {
        "drone_id": p["drone_id"],
        "drone": np.asarray(p["drone"], dtype=object),
        "model_kind": _by_kind(p["kind"], "rotor", feasibility.labels(len(n), "datasheet")),
        "cell_id": p["cell_id"],
        "panel_area_cm2": p["panel_area"] * 1e4,
        "panel_mass_kg": p["panel_mass"],
        "panel_binding": (np.asarray(sol["panel_binding"], dtype=object) if "panel_binding" in sol
                          else feasibility.labels(len(n), "fixed")),
        "hops": n.astype(np.int64),
        "hop_length_km": p["s_distance"] / n / 1e3,
        "hop_limit": np.asarray(p["hop_limit"], dtype=object),
        "battery_mass_kg": sol["battery_mass"],
        "battery_ratio": sol["battery_mass"] / stock,
        "battery_energy_Wh": sol["battery_energy"] / 3600.0,
        "total_mass_kg": sol["mass"],
        "mass_margin_kg": p["mtow"] - sol["mass"],
        "charge_time_h": sol["charge_time"] / 3600.0,
        "tjt_h": sol["tjt"] / 3600.0,
        "cost_usd": sol["cost"],
        "e_a2g_J": sol["e_a2g"],
        "feasible": sol["feasible"],
        "binding": sol["binding"],
        "status": sol["status"],
        "reason": sol["reason"],
    }


def _frame(p, sol, n, scenario):
    import pandas as pd

    columns = design_columns(p, sol, n)
    columns["drone"] = pd.array(columns["drone"], dtype="str")
    columns["model_kind"] = np.where(p["kind"] == 1, "rotor", "datasheet")
    frame = pd.DataFrame(columns)
    robust = sol["robust"]
    if "quantile" in robust:  # robust ranking over a start window (optim.design.robust)
        from optim.design.robust import quantile_label

        at = frame.columns.get_loc("tjt_h") + 1
        columns = {"tjt_p50_h": robust["p50"] / 3600.0, f"tjt_{quantile_label(robust['quantile'])}_h":
                   robust["pq"] / 3600.0, "tjt_worst_h": robust["worst"] / 3600.0,
                   "starts": np.full(len(frame), robust["starts"], dtype=np.int64)}
        for k, (name, values) in enumerate(columns.items()):
            if name not in frame.columns:
                frame.insert(at + k, name, values)
    return frame


#: Tie-breaking columns of :func:`rank_order`, after the objective's keys [-].
TIE_COLUMNS = ("drone_id", "cell_id", "panel_area_cm2", "hops")


def rank_order(frame, objective):
    """Positions of the rows of ``frame`` in objective order (ties: TJT, cost, -E_A2G, drone id, cell, area, n).

    The one ordering of designs: :func:`rank` and :func:`optim.best_per_scenario` use it, so a
    sweep's best design per scenario is the search's top design. Columns the frame lacks are left
    out of the keys; a missing cost sorts last.

    Parameters
    ----------
    frame : pandas.DataFrame
        Designs with any of ``tjt_h``, ``cost_usd``, ``e_a2g_J`` and :data:`TIE_COLUMNS` [-].
    objective : {"energy", "tjt", "cost"}
        Ranking objective [-].

    Returns
    -------
    numpy.ndarray
        Row positions, best first [-].
    """
    keys = {"energy": ["-e_a2g_J", "tjt_h", "cost_usd"], "tjt": ["tjt_h", "cost_usd", "-e_a2g_J"],
            "cost": ["cost_usd", "tjt_h", "-e_a2g_J"]}[objective] + list(TIE_COLUMNS)
    arrays = []
    for key in keys:
        column = key.lstrip("-")
        if column not in frame.columns:
            continue
        values = np.asarray(frame[column], dtype=float)
        if column == "cost_usd":
            values = np.where(np.isnan(values), np.inf, values)
        arrays.append(-values if key.startswith("-") else values)
    if not arrays:
        return np.arange(len(frame))
    return np.lexsort(arrays[::-1])


def rank(designs, objective):
    """Feasible designs ordered by the objective (ties: TJT, cost, -E_A2G, drone id, cell, area, n).

    Parameters
    ----------
    designs : pandas.DataFrame
        Output of :func:`evaluate` (:data:`DESIGN_COLUMNS`) [-].
    objective : {"energy", "tjt", "cost"}
        Ranking objective [-].

    Returns
    -------
    pandas.DataFrame
        The feasible rows, best first, with a ``rank`` column [-].
    """
    ok = designs[designs["feasible"]]
    if objective == "cost":
        ok = ok[ok["cost_usd"].notna()]
    out = ok.iloc[rank_order(ok, objective)].reset_index(drop=True)
    out.insert(0, "rank", np.arange(1, len(out) + 1))
    return out


def search(drones, cells, scenario, rotorcraft=None):
    """Alias of :func:`evaluate` (the designs, the ranked feasible ones and the skipped drones)."""
    return evaluate(drones, cells, scenario, rotorcraft)


from optim.design.explain import explain_infeasible  # noqa: E402, F401  (re-exported)
