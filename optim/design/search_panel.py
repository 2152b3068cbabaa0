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
polygon (all pairs of limit lines, one compiled loop over the designs in
:mod:`optim.design.panel_vertices`; no grid over the area) and keeps the best feasible one by the
search's lexicographic order (objective, then TJT, cost, E_A2G).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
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


def _half_planes(p, n, scenario, area_lo, area_hi, out=None):
    """Coefficients (a, b, c) of the limits a x + b y <= c, each (len(LIMITS), rows), and the objective terms.

    ``out``: three (len(LIMITS), rows) arrays to write a, b and c into (every entry is written) [-].
    """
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
        # E_A2G = (e_r - k) x - k rho y - k m0, and the TJT's numerator (n - 1) e x: each computed once
        e_slope, minus_k = e_r - k, -k
        e_const = minus_k * m0
        tjt_num = (n - 1.0) * e
    if out is None:
        out = tuple(np.empty((len(LIMITS), rows)) for _ in range(3))
    a, b, c = out
    a[...], b[...], c[...] = 0.0, 0.0, np.inf  # absent limits: no line

    def put(name, av, bv, cv):
        j = LIMITS.index(name)
        a[j], b[j], c[j] = av, bv, cv

    put("battery-min", -1.0, 0.0, -p["battery_lo"])
    put("battery-max", 1.0, 0.0, p["battery_hi"])
    put("area-min", 0.0, -1.0, -area_lo)
    put("area-max", 0.0, 1.0, area_hi)
    lift = np.where(np.isfinite(p["max_payload"]), p["max_payload"],
                    np.where(np.isfinite(p["mtow"]), np.inf, feasibility.ASSUMED_LIFT))
    put("lift", 0.0, np.where(np.isfinite(lift), rho, 0.0), lift - p["s_payload"])
    put("hop", -e_slope, k * rho, e_const - p["s_min_e_a2g"])
    finite_mtow = np.isfinite(p["mtow"])
    put("mtow", np.where(finite_mtow, 1.0, 0.0), np.where(finite_mtow, rho, 0.0),
        np.where(finite_mtow, p["mtow"] - m0, np.inf))
    if scenario.max_tjt is not None:
        slack = p["s_max_tjt"] - D / p["travel_speed"]
        put("max-tjt", tjt_num, -slack * power_per_area, 0.0)
    if scenario.budget is not None:
        c_kg = scenario.battery_cost_per_Wh * e / 3600.0
        known = np.isfinite(p["price"])
        room = p["s_budget"] - n * (p["price"] + p["charging_fixed"])
        put("budget", np.where(known, n * c_kg, 0.0), np.where(known, n * p["panel_price"], 0.0),
            np.where(known, room, np.inf))
    terms = {"e_slope": e_slope, "e_area": minus_k * rho, "e_const": e_const, "tjt_num": tjt_num,
             "tjt_den": power_per_area, "cost_x": n * scenario.battery_cost_per_Wh * e / 3600.0,
             "cost_y": n * p["panel_price"]}
    return a, b, c, terms


def panel_optimum(p, n, scenario, area_lo, area_hi, block=8_192):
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
        Rows whose coefficients are computed and solved at once [-].

    Returns
    -------
    tuple of numpy.ndarray
        The optimal vertex, (area, battery mass, binding); where no (m_b, A) meets every limit, area
        ``area_lo``, battery NaN and binding '' (the search then lists the design infeasible at its
        smallest panel, with its reason) [m^2], [kg], [-].

    Notes
    -----
    The vertices of every row are enumerated by the compiled loop of
    :func:`optim.design.panel_vertices.best_vertices` (all pairs of limit lines, every limit
    checked at every vertex within :data:`VERTEX_TOLERANCE`, relative).
    """
    from optim.design import panel_vertices

    n = np.asarray(n, dtype=float)
    rows = len(n)
    area_lo = np.broadcast_to(np.asarray(area_lo, dtype=float), (rows,))
    area_hi = np.broadcast_to(np.asarray(area_hi, dtype=float), (rows,))
    pick = np.empty(rows, dtype=np.int64)
    battery, area = np.empty(rows), np.empty(rows)
    planes = tuple(np.empty((len(LIMITS), min(block, rows))) for _ in range(3))  # reused by every block
    terms = np.empty((len(TERMS), min(block, rows)))
    for start in range(0, rows, block):  # blocks whose coefficients stay in the cache
        sl = slice(start, min(start + block, rows))
        size = sl.stop - start
        q = {k: (v[sl] if isinstance(v, np.ndarray) and v.shape[:1] == (rows,) else v) for k, v in p.items()}
        a, b, c, t = _half_planes(q, n[sl], scenario, area_lo[sl], area_hi[sl],
                                  out=tuple(plane[:, :size] for plane in planes))
        for j, k in enumerate(TERMS):
            terms[j, :size] = t[k]
        pick[sl], battery[sl], area[sl] = panel_vertices.best_vertices(a, b, c, terms[:, :size], PAIRS,
                                                                       scenario.objective, VERTEX_TOLERANCE,
                                                                       CHECK_ORDER)
    area = np.where(pick >= 0, area, area_lo)
    return area, battery, BINDING[pick]


def _pair_binding(first, second):
    """Which limit fixes the area at the vertex of two limit lines: a line of the area alone
    (area-min, area-max, lift); else the line that is not the battery's own bound; else both [-]."""
    area_only = {"area-min", "area-max", "lift"}
    if first in area_only:
        return first
    if second in area_only or first.startswith("battery"):
        return second
    return first if second.startswith("battery") else f"{first}+{second}"


def _limit_pairs():
    """(pairs, 2) indices into :data:`LIMITS` of the limit lines that can meet at a vertex: not
    two battery bounds and not two lines of the area alone (parallel) [-]."""
    area_only = {"area-min", "area-max", "lift"}
    out = [(i, j) for i in range(len(LIMITS)) for j in range(i + 1, len(LIMITS))
           if not (LIMITS[i].startswith("battery") and LIMITS[j].startswith("battery"))
           and not ({LIMITS[i], LIMITS[j]} <= area_only)]
    return np.array(out, dtype=np.int64)


#: Objective terms of :func:`_half_planes`, in the column order of the compiled loop [-].
TERMS = ("e_slope", "e_area", "e_const", "tjt_num", "tjt_den", "cost_x", "cost_y")
#: Limit pairs whose intersections are the candidate vertices, in enumeration order [-].
PAIRS = _limit_pairs()
#: The limits in the order they are checked at a vertex: those that cut most vertices of the
#: bundled catalogs' rows first (any order gives the same verdict) [-].
CHECK_ORDER = np.array([LIMITS.index(name) for name in ("lift", "battery-min", "max-tjt", "hop", "battery-max",
                                                        "area-max", "area-min", "mtow", "budget")])
#: ``panel_binding`` of the vertex of each pair of :data:`PAIRS` [-].
PAIR_BINDING = np.array([_pair_binding(LIMITS[i], LIMITS[j]) for i, j in PAIRS], dtype=object)
#: :data:`PAIR_BINDING` and last '' (no vertex): the binding of a pick, -1 included [-].
BINDING = np.array([*PAIR_BINDING, ""], dtype=object)
