"""The panel area as a continuous decision, solved exactly together with the battery mass.

For one discrete choice (datasheet drone, cell, hop count n, so hop length L = D / n) the two
continuous decisions are the battery mass x = m_b and the panel area y = A. Under the calibrated
node model with alpha = 1 (:mod:`optim.model.node`) and the paper's constant sun, every quantity
of the design is affine in (x, y) or a ratio of affine terms:

- E_A2G = e_r x - k (M_0 + rho_A y + x), with e = E_0 / m_b0 the battery's energy per kg,
  e_r = (1 - reserve) e, k = legs (P_ref tau / m_ref + g H), tau = L / V (+ H / V_v) and
  M_0 = m_ref - m_b0 + payload: the panel mass rho_A y is payload, so a larger panel shortens
  the hop (for alpha = 1 this is Eq. 8 of [1]);
- TJT = D / v + (n - 1) e x / (P_A y) (Eq. 3 of [1], P_A the charging power per area);
- cost = n (price + c_fixed + p_A y + c_Wh e x) (Eq. 11 of [1] with the panel of
  :mod:`optim.model.panel`);

and every limit is a half-plane a x + b y <= c: the battery range, the area range, the lift
limit (payload + rho_A y <= max_payload, or the 0.2 kg rule of :mod:`optim.model.feasibility`
where the catalog knows no limit), the MTOW (M_0 + rho_A y + x <= MTOW), the hop closing with
E_A2G >= min_e_a2g, ``max_tjt`` ((n - 1) e x <= (max_tjt - D / v) P_A y) and the budget.

Monotonicity in the area. At a fixed battery, E_A2G falls with the area (more mass), the TJT
falls (more charging power) and the cost rises (more cells). With the battery at the least mass
that closes the hop, x(y) = max(lo, (k M_0 + k rho_A y + min_e) / (e_r - k)), the TJT still
falls with the area (x(y) / y is decreasing since x(0) > 0) and the cost still rises. Hence the
largest panel that still makes n hops (the area where x(y) reaches the battery's upper bound:
the hop boundary) bounds the interval from above, and within the interval each objective is
monotone: ``tjt`` wants the largest area the limits allow, ``cost`` the smallest, and
``energy`` (with the battery free to grow with the area under ``max_tjt``) is affine along the
binding limit. The feasible set is a convex polygon and all three objectives are linear or
linear-fractional on it, so an optimum sits at a vertex: at an end of the area interval or
where two limits bind together. :func:`panel_optimum` enumerates the vertices of every design's
polygon (all pairs of limit lines, vectorised over designs; no grid over the area) and keeps the
best feasible one by the search's lexicographic order (objective, then TJT, cost, E_A2G).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772.
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError
from optim.model import feasibility, node

#: Names of the limit lines, in the order of :func:`_half_planes` [-].
LIMITS = ("battery-min", "battery-max", "area-min", "area-max", "lift", "hop", "mtow", "max-tjt", "budget")
#: Relative tolerance of a vertex on a limit line [-].
VERTEX_TOLERANCE = 1e-9


def check_supported(scenario, rotorcraft=None):
    """Refuse a continuous panel area where the node model is not affine in (m_b, A).

    Parameters
    ----------
    scenario : optim.design.scenario.Scenario
        The question [-].
    rotorcraft : dict, optional
        Rotor entries of the search [-].
    """
    if scenario.panel_area_range is None:
        return
    why = []
    if scenario.exponent != 1.0:
        why.append("exponent 1")
    if scenario.sun != "constant":
        why.append("sun constant")
    if rotorcraft:
        why.append("no rotor entries")
    if scenario.panel_tiles is not None:
        why.append("no panel_tiles")
    if why:
        raise InputError(f"the exact panel solve needs {', '.join(why)}; allowed: those, or discrete "
                         "{panel_areas}", parameter="panel_area_range", refs=("panel_areas",))


def _half_planes(p, n, scenario, area_lo, area_hi):
    """Coefficients (a, b, c) of the limits a x + b y <= c, each (rows, len(LIMITS)), and the objective terms."""
    rows = len(n)
    n = np.asarray(n, dtype=float)
    D = p["s_distance"]
    with np.errstate(divide="ignore", invalid="ignore"):
        e = p["stock_energy"] / p["stock_battery_mass"]
        e_r = (1.0 - scenario.reserve) * e
        legs = node.profile_legs(scenario.profile)
        tau = D / n / p["speed"] + (scenario.height / scenario.climb_speed if scenario.height > 0 else 0.0)
        k = legs * (p["reference_power"] * tau / p["reference_mass"] + node.GRAVITY * scenario.height)
        m0 = p["reference_mass"] - p["stock_battery_mass"] + p["s_payload"]
        rho = p["areal_density"]
        power_per_area = p["charging_power"] / p["panel_area"]
    a = np.zeros((rows, len(LIMITS)))
    b = np.zeros_like(a)
    c = np.full_like(a, np.inf)

    def put(name, av, bv, cv):
        j = LIMITS.index(name)
        a[:, j], b[:, j], c[:, j] = av, bv, cv

    put("battery-min", -1.0, 0.0, -p["battery_lo"])
    put("battery-max", 1.0, 0.0, p["battery_hi"])
    put("area-min", 0.0, -1.0, -area_lo)
    put("area-max", 0.0, 1.0, area_hi)
    lift = np.where(np.isfinite(p["max_payload"]), p["max_payload"],
                    np.where(np.isfinite(p["mtow"]), np.inf, feasibility.ASSUMED_LIFT))
    put("lift", 0.0, np.where(np.isfinite(lift), rho, 0.0), lift - p["s_payload"])
    put("hop", -(e_r - k), k * rho, -k * m0 - p["s_min_e_a2g"])
    finite_mtow = np.isfinite(p["mtow"])
    put("mtow", np.where(finite_mtow, 1.0, 0.0), np.where(finite_mtow, rho, 0.0),
        np.where(finite_mtow, p["mtow"] - m0, np.inf))
    if scenario.max_tjt is not None:
        slack = p["s_max_tjt"] - D / p["travel_speed"]
        put("max-tjt", (n - 1.0) * e, -slack * power_per_area, 0.0)
    if scenario.budget is not None:
        c_kg = scenario.battery_cost_per_Wh * e / 3600.0
        known = np.isfinite(p["price"])
        room = p["s_budget"] - n * (p["price"] + p["charging_fixed"])
        put("budget", np.where(known, n * c_kg, 0.0), np.where(known, n * p["panel_price"], 0.0),
            np.where(known, room, np.inf))
    terms = {"e_slope": e_r - k, "e_area": -k * rho, "e_const": -k * m0, "tjt_num": (n - 1.0) * e,
             "tjt_den": power_per_area, "cost_x": n * scenario.battery_cost_per_Wh * e / 3600.0,
             "cost_y": n * p["panel_price"]}
    return a, b, c, terms


def panel_optimum(p, n, scenario, area_lo, area_hi, block=2_000):
    """Exact optimal panel area of every design row (with the battery mass solved jointly).

    Parameters
    ----------
    p : dict of numpy.ndarray
        Design rows of :func:`optim.design.search._designs` (any area set) [-].
    n : array_like
        Hop count of each row [-].
    scenario : optim.design.scenario.Scenario
        The question (objective and limits) [-].
    area_lo, area_hi : array_like
        Area range of each row [m^2].
    block : int
        Rows solved at once (the vertex arrays are rows x 36; small enough to stay in the cache) [-].

    Returns
    -------
    tuple of numpy.ndarray
        (area [m^2], battery mass [kg], binding [-]): the optimal vertex; where no (m_b, A) meets
        every limit, area ``area_lo``, battery NaN and binding '' (the search then lists the
        design infeasible at its smallest panel, with its reason).
    """
    n = np.asarray(n, dtype=float)
    rows = len(n)
    area_lo = np.broadcast_to(np.asarray(area_lo, dtype=float), (rows,))
    area_hi = np.broadcast_to(np.asarray(area_hi, dtype=float), (rows,))
    if rows > block:
        parts = []
        for start in range(0, rows, block):
            sl = slice(start, start + block)
            q = {k: (v[sl] if isinstance(v, np.ndarray) and v.shape[:1] == (rows,) else v) for k, v in p.items()}
            parts.append(panel_optimum(q, n[sl], scenario, area_lo[sl], area_hi[sl], block))
        return tuple(np.concatenate([part[i] for part in parts]) for i in range(3))
    a, b, c, t = _half_planes(p, n, scenario, area_lo, area_hi)
    # limits that bind no row of this block (no such limit, as max-tjt without a time limit) drop out
    active = [j for j in range(len(LIMITS)) if np.isfinite(c[:, j]).any()]
    a, b, c = a[:, active], b[:, active], c[:, active]
    names = np.array([LIMITS[j] for j in active], dtype=object)
    pairs = [(i, j) for i in range(len(active)) for j in range(i + 1, len(active))
             if not (names[i].startswith("battery") and names[j].startswith("battery"))
             and not ({names[i], names[j]} <= {"area-min", "area-max", "lift"})]  # parallel lines
    ii = np.array([i for i, _ in pairs])
    jj = np.array([j for _, j in pairs])
    ai, bi, ci, aj, bj, cj = a[:, ii], b[:, ii], c[:, ii], a[:, jj], b[:, jj], c[:, jj]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        det = ai * bj - aj * bi
        scale = np.abs(ai * bj) + np.abs(aj * bi)
        ok = np.isfinite(ci) & np.isfinite(cj) & (np.abs(det) > 1e-14 * scale)
        x = np.where(ok, (ci * bj - cj * bi) / det, np.nan)
        y = np.where(ok, (ai * cj - aj * ci) / det, np.nan)
        # every limit at every vertex (rows, vertices), one limit at a time; a vertex no row of
        # the block can use is dropped (the order of the others, hence the pick, is kept)
        feasible = ok & (y > 0)
        c_abs = np.where(np.isfinite(c), np.abs(c), 0.0)
        for j in range(a.shape[1]):
            live = feasible.any(axis=0)
            if not live.all():
                live[np.argmax(live)] = True  # at least one vertex, all infeasible if none is live
                x, y, feasible, ii, jj = x[:, live], y[:, live], feasible[:, live], ii[live], jj[live]
            ax, by = a[:, j, None] * x, b[:, j, None] * y
            feasible &= c[:, j, None] - (ax + by) >= -(VERTEX_TOLERANCE * (np.abs(ax) + np.abs(by) + c_abs[:, j, None]))
        energy = t["e_slope"][:, None] * x + t["e_area"][:, None] * y + t["e_const"][:, None]
        tjt = t["tjt_num"][:, None] * x / (t["tjt_den"][:, None] * y)
        cost = t["cost_x"][:, None] * x + t["cost_y"][:, None] * y
    keys = {"energy": (-energy, tjt, cost), "tjt": (tjt, cost, -energy), "cost": (cost, tjt, -energy)}
    mask = feasible.copy()
    for key in keys[scenario.objective]:
        key = np.where(np.isfinite(key), key, np.inf)
        best = np.min(np.where(mask, key, np.inf), axis=1, keepdims=True)
        mask &= key <= best + 1e-12 * np.maximum(1.0, np.abs(best))
    found = mask.any(axis=1)
    pick = np.argmax(mask, axis=1)
    r = np.arange(rows)
    area = np.where(found, y[r, pick], area_lo)
    battery = np.where(found, x[r, pick], np.nan)
    # which limit fixes the area: a line of the area alone (area-min, area-max, lift); else the
    # active line that is not the battery's own bound; else the two limits that meet there
    area_only = {"area-min", "area-max", "lift"}
    pair_binding = np.array([f if f in area_only else s if s in area_only else s if f.startswith("battery")
                             else f if s.startswith("battery") else f"{f}+{s}" for f, s in zip(names[ii], names[jj])],
                            dtype=object)
    binding = np.where(found, pair_binding[pick], "").astype(object)
    return area, battery, binding
