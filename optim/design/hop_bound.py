"""The largest hop count worth evaluating from an incumbent, and its use before the incumbent is known.

A row (drone x cell x panel) without a limit on its hop count (no ``max_hops``, ``max_tjt`` or
``budget``) gets one from the best design of its scenario at every row's smallest n, the incumbent
(:func:`optim.design.search_batch._bound_unbounded`): TJT and cost grow at least linearly in n, so
no larger n can beat it. :func:`hop_bound` is that bound.

Under a real sun with a start window the incumbent is a quantile of real-sun journeys over all the
starts, and computing it (rows x starts journeys) is the search's first expensive step. A window
too long for :data:`optim.design.robust.MAX_DESIGN_STARTS` is refused before it by
:func:`refuse_before_probe`, from a lower bound of the incumbent (so of every row's hop bound, so of
the design count), which needs the sun but one virtual journey per start:

- TJT: the lead lands after its first flight f at s + f, gathers (n - 1) E of energy while landed
  (H the sun's cumulative energy per panel scale) and flies once more, so its TJT from start s is at
  least H^-1(H(s + f) + (n - 1) E) + f - s, increasing in (n - 1) E and f (the argument of
  :func:`optim.model.charging._beyond`). Taking their least over the rows (E at the lightest
  battery) bounds every row's TJT from every start, so (:func:`numpy.quantile` being monotone) every
  row's quantile; a row at n = 1 is its one flight D / v.
- Cost: n (node + battery cost per Wh x E) with E at the lightest battery.

A lower bound of the incumbent gives one of every row's hop bound only if the incumbent exists (a
scenario without a feasible design at its smallest n keeps those n alone): a few rows are solved at
their smallest n over all the starts (:data:`PROBE_ROWS`) and the refusal is made only when one of
them is feasible. A window accepted before is never refused: the count refused on is at most the
count the probe of every row gives.
"""

from __future__ import annotations

import numpy as np

from optim.design import progress, robust
from optim.design.node_energy import bound_power, sun_scale

#: Rows solved over all the starts to show that a scenario has a feasible design at its smallest n
#: (the cheapest by the constant-sun bound first) before a refusal from the lower bound [-].
PROBE_ROWS = 4
#: Relative margin that keeps a lower bound below the value it bounds through rounding [-].
MARGIN = 1e-9


def hop_bound(objective, incumbent, sub, power, e_lo, scenario):
    """Largest hop count at which a row can still beat (or tie) the incumbent of its scenario.

    Parameters
    ----------
    objective : {"tjt", "cost", "energy"}
        The scenario's objective [-].
    incumbent : numpy.ndarray
        Per row, its scenario's best TJT [s], cost [USD] or minus E_A2G [J] at the smallest n [-].
    sub : dict of numpy.ndarray
        The rows (``s_distance`` [m], ``travel_speed`` [m/s], ``node_cost`` [USD], ``s_max_tjt`` [s]) [-].
    power : numpy.ndarray
        Charging power the bound takes, at least the largest of the sun the TJT is under
        (:func:`optim.design.node_energy.bound_power`) [W].
    e_lo : numpy.ndarray
        Battery energy at the lightest battery of each row [J].
    scenario : optim.design.scenario.Scenario
        The question (``battery_cost_per_Wh`` [USD/Wh]) [-].

    Returns
    -------
    numpy.ndarray
        The bound, a float: inf or NaN where the incumbent gives none [-].
    """
    D, speed = sub["s_distance"], sub["travel_speed"]
    with np.errstate(divide="ignore", invalid="ignore"):
        if objective == "energy":
            return 1.0 + np.floor((sub["s_max_tjt"] - D / speed) * power / -incumbent * (1 + 1e-12))
        if objective == "tjt":
            return 1.0 + np.floor((incumbent - D / speed) * power / e_lo * (1 + 1e-12))
        return np.floor(incumbent / (sub["node_cost"] + scenario.battery_cost_per_Wh * e_lo / 3600.0) * (1 + 1e-12))


def _least_tjt(p, rows, first, e_lo, scenario):
    """A lower bound of the real-sun TJT (the window's quantile) of every row ``rows`` at n = ``first`` [s]."""
    from optim.model import charging

    D = scenario.distance
    flight = D / first / p["travel_speed"][rows]
    single = first == 1
    least = float(np.min(flight[single])) if single.any() else np.inf  # one flight: the TJT is D / v
    multi = ~single
    if multi.any():
        sun = robust.real_sun(scenario)
        need = (first[multi] - 1) * e_lo[rows][multi] / sun_scale(p, scenario)[rows][multi]  # [J/m^2]
        need, f = float(np.min(need)), float(np.min(flight[multi]))
        horizon = charging.HORIZON if scenario.max_tjt is None else 2.0 * scenario.max_tjt
        cumulative, inverse = sun.irradiance.curve(float(sun.offsets.max()) + horizon)
        land = sun.offsets + f
        level = cumulative(land) + need
        tjt = np.maximum(inverse(level * (1 - MARGIN)), land) + f - sun.offsets
        least = min(least, float(robust.tjt_quantiles(tjt[:, None], sun.quantile)[1][0]))
    return least * (1 - MARGIN)


def _least_cost(p, rows, first, e_lo, scenario):
    """A lower bound of the chain cost of every row ``rows`` at n = ``first`` (unpriced rows left out) [USD]."""
    cost = first * (p["node_cost"][rows] + scenario.battery_cost_per_Wh * e_lo[rows] / 3600.0)
    cost = cost[np.isfinite(cost)]
    return float(np.min(cost)) * (1 - MARGIN) if cost.size else np.nan


def _some_feasible(p, rows, first, order, scenario, meter):
    """True if one of the :data:`PROBE_ROWS` rows first in ``order`` is feasible at its smallest n, with a
    finite TJT (objective ``tjt``) or cost (``cost``): the incumbent exists."""
    from optim.design import search
    from optim.design.search_batch import take

    for i in np.asarray(order)[:PROBE_ROWS]:  # one at a time: the first is feasible as a rule
        with progress.stage(meter, "hop bound"):
            _, probe = search._solve_rows(take(p, rows[[i]]), scenario, first[[i]], meter)
        if probe["feasible"][0] and np.isfinite(probe[scenario.objective][0]):
            return True
    return False


def refuse_before_probe(p, bounds_p, scenario, e_lo, n_min, n_max, starts, n_groups, errors, meter=None):
    """Refuse, before the incumbents are computed, the windows whose design count surely exceeds the limit.

    Parameters
    ----------
    p, bounds_p : dict of numpy.ndarray
        Rows and the rows the hop bounds take (:func:`optim.design.search_batch.scenario_rows`) [-].
    scenario : optim.design.scenario.Scenario
        The question, under a real sun with a start window, objective ``tjt`` or ``cost`` [-].
    e_lo : numpy.ndarray
        Battery energy at the lightest battery of each row [J].
    n_min, n_max : numpy.ndarray
        Smallest and largest hop count of every row (inf: cannot fly, or unbounded) [-].
    starts : int
        Starts of the window [-].
    n_groups : int
        Number of scenarios [-].
    errors : dict
        Group -> InputError, added to (:func:`optim.design.robust.check_design_starts`) [-].
    meter : optim.design.progress.Meter, optional
        Counts the journeys of the rows probed [-].
    """
    if scenario.objective not in ("tjt", "cost") or not starts:
        return
    g = p["group"]
    flies = np.isfinite(n_min)
    for group in range(n_groups):
        rows = np.flatnonzero((g == group) & flies)  # a row that cannot fly is never the incumbent
        if group in errors or not np.isinf(n_max[rows]).any():
            continue
        first = n_min[rows]
        least = (_least_tjt if scenario.objective == "tjt" else _least_cost)(p, rows, first, e_lo, scenario)
        if not np.isfinite(least):
            continue
        sub = {k: p[k][rows] for k in ("s_distance", "travel_speed", "node_cost", "s_max_tjt")}
        power = bound_power(bounds_p, scenario, least if scenario.objective == "tjt" else sub["s_max_tjt"], rows)
        bound = hop_bound(scenario.objective, least, sub, power, e_lo[rows], scenario)
        top = np.where(np.isinf(n_max[rows]), np.where(np.isnan(bound), first, bound), n_max[rows])
        at_least = float(np.sum(np.maximum(top, first) - first + 1))
        if not (np.isfinite(at_least) and at_least * starts > robust.MAX_DESIGN_STARTS):
            continue  # within the limit, or no bound from the lightest battery (the probe names that)
        with np.errstate(divide="ignore", invalid="ignore"):  # the constant-sun key: the likeliest incumbents first
            quick = (sub["s_distance"] / sub["travel_speed"] + (first - 1) * e_lo[rows] / power
                     if scenario.objective == "tjt" else first * sub["node_cost"])
        if _some_feasible(p, rows, first, np.argsort(quick, kind="stable"), scenario, meter):
            errors[group] = robust.check_design_starts(scenario, starts, at_least, at_least=True)
