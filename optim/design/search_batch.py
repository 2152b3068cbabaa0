"""The design search of many scenarios at once: one flat set of design rows for a whole chunk.

:func:`optim.design.search.evaluate` answers one :class:`~optim.design.scenario.Scenario`. A sweep
asks many that differ only in the grid's values (:data:`SCENARIO_FIELDS` and the panel area);
:func:`evaluate_chunk` stacks the discrete choices (drone x cell x panel x n) of all of them into
one set of rows and solves the battery optimum (and, with ``panel_area_range``, the exact panel
area of :mod:`optim.design.search_panel`) once, with the same functions: every row carries its
scenario's values as columns ``s_distance``, ``s_payload``, ``s_max_tjt``, ``s_budget`` and
``s_min_e_a2g``, and its scenario number as ``group``.

The single-scenario search is this module with one group, so the two give the same designs. The
only couplings between rows of one scenario are kept per group: the bisections of
:func:`optim.design.node_energy.bisect` stop per group (so a row takes the same steps as when its
scenario is solved alone), the incumbent that bounds the hop count of an unbounded row is the best
design of its own scenario, and a scenario's errors (unbounded, too many designs) drop that
scenario's rows and are reported for it alone.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import numpy as np

from optim.design import progress, robust, search_panel
from optim.design.hop_bound import hop_bound, refuse_before_probe
from optim.design.node_energy import Energy, argmax, bisect, bound_power, node_table
from optim.design.scenario import ENERGY_TOLERANCE, MAX_DESIGNS
from optim.errors import InputError
from optim.model import chain, feasibility

#: Scenario fields that may differ between the scenarios of one chunk, stored per row as ``s_<field>`` [-].
SCENARIO_FIELDS = ("distance", "payload", "max_tjt", "budget", "min_e_a2g")


def scenario_columns(scenario, rows, group=0):
    """Per-row columns of one scenario: ``s_<field>`` of :data:`SCENARIO_FIELDS` (NaN for None) and ``group``.

    Parameters
    ----------
    scenario : optim.design.scenario.Scenario
        The question [-].
    rows : int
        Number of design rows [-].
    group : int
        Scenario number within the batch [-].

    Returns
    -------
    dict of numpy.ndarray
        SI values as in :class:`~optim.design.scenario.Scenario` [m, kg, s, USD, J], ``group`` [-].
    """
    out = {f"s_{name}": np.full(rows, np.nan if getattr(scenario, name) is None else float(getattr(scenario, name)))
           for name in SCENARIO_FIELDS}
    out["group"] = np.full(rows, group, dtype=np.int64)
    return out


def take(p, index):
    """Rows ``index`` of a design table ``p`` (dict of arrays; ``rotor`` is a list) [-]."""
    out = {}
    for key, value in p.items():
        if key == "rotor":
            out[key] = ([value[i] for i in index] if any(r is not None for r in value)
                        else [None] * len(np.arange(len(value))[index]))
        else:
            out[key] = np.asarray(value)[index]
    return out


def repeat(p, counts):
    """Every row of a design table ``p`` repeated ``counts`` times in place (``take`` of
    ``np.repeat(np.arange(rows), counts)``, without the index) [-]."""
    out = {}
    for key, value in p.items():
        if key == "rotor":
            out[key] = ([r for r, c in zip(value, counts.tolist()) for _ in range(c)]
                        if any(r is not None for r in value) else [None] * int(np.sum(counts)))
        else:
            out[key] = np.repeat(np.asarray(value), counts)
    return out


def concat(tables):
    """Rows of several design tables, one after the other [-]."""
    keys = tables[0].keys()
    return {key: ([r for t in tables for r in t[key]] if key == "rotor" else np.concatenate([t[key] for t in tables]))
            for key in keys}


def scenario_rows(drones, cells, scenario, rotorcraft=None, group=0, nodes=None, cache=None):
    """The discrete design rows of one scenario before the hop count is chosen.

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs (SI) [-].
    scenario : optim.design.scenario.Scenario
        The question [-].
    rotorcraft : dict, optional
        Rotor entries to include [-].
    group : int
        Scenario number within the batch [-].
    nodes : tuple, optional
        (nodes, skipped) of :func:`optim.design.node_energy.node_table` for this scenario, when
        known (scenarios of a chunk with the same payload share it) [-].
    cache : dict, optional
        The cells' rates by panel model, kept across the scenarios of one cell catalog
        (:func:`optim.design.search._cell_rates`) [-].

    Returns
    -------
    tuple
        (p, bounds_p, skipped): the rows (dict of arrays), the rows the hop-count bounds are
        computed on (the largest panel's power under ``panel_area_range``) and the drones left
        out (pandas.DataFrame); p and bounds_p are None when no drone has the data [-].

    Raises
    ------
    InputError
        The scenario's own checks, an energy objective without a bound on n, an unsupported
        continuous panel, a charging-system cost below its cells.
    """
    from optim.design import search

    scenario.check()
    if (scenario.objective == "energy" and scenario.max_tjt is None and scenario.budget is None
            and scenario.max_hops is None):
        raise InputError("unbounded in the number of drones (shorter hops always leave more energy); give "
                         "{max_tjt}, {budget} or {max_hops}", parameter="objective", value="energy",
                         refs=("max_tjt", "budget", "max_hops"))
    nodes, skipped = node_table(drones, scenario, rotorcraft) if nodes is None else nodes
    if len(nodes["drone_id"]) == 0:
        return None, None, skipped
    search_panel.check_supported(scenario, rotorcraft)
    if scenario.panel_area_range is None:
        p = search._designs(nodes, cells, scenario, cache=cache)
        bounds_p = p
    else:
        # one row per drone x cell at the smallest panel (lightest: the longest hop, the cheapest
        # node); the hop-count bounds take the largest panel's power (the fastest recharge)
        area_lo, area_hi = search._area_range(scenario)
        p = search._designs(nodes, cells, scenario, areas=(area_lo,), cache=cache)
        bounds_p = dict(p, charging_power=chain.panel_power(p["power_density"], max(area_hi, area_lo),
                                                             scenario.irradiance_ratio, scenario.charge_efficiency))
    p["group"][:] = group
    p["hop_length"] = p["s_distance"].copy()
    return p, bounds_p, skipped


#: Columns that decide the longest flyable hop of a row (with its scenario's distance): rows of
#: scenarios that agree in all of them (e.g. differing only in max_tjt or budget) share its bisection.
FLIGHT_COLUMNS = ("s_distance", "s_min_e_a2g", "extra_mass", "battery_lo", "battery_hi", "drone_id", "cell_id")


def _flight_sources(p):
    """For every row, the row of the first scenario asking the same flight question, or None if all differ [-]."""
    g = p["group"]
    counts = np.bincount(g)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    first_of = {}
    source_group = np.arange(len(counts))
    for group in np.flatnonzero(counts):
        rows = slice(starts[group], starts[group] + counts[group])
        key = tuple(np.asarray(p[name][rows]).tobytes() for name in FLIGHT_COLUMNS)
        source_group[group] = first_of.setdefault(key, group)
    if (source_group == np.arange(len(counts))).all():
        return None
    return starts[source_group[g]] + (np.arange(len(g)) - starts[g])


def _flight_hops(p, scenario):
    """Smallest hop count of every row (flight range, then the radio range) and what sets it."""
    D = p["s_distance"]
    # longest flyable hop: datasheet model at the best battery of the range, with alpha = 1
    # closed form; otherwise found by bisection on the hop length.
    probe = dict(p)
    lo, hi = p["battery_lo"], p["battery_hi"]

    def margin(hop_length):
        q = dict(probe, hop_length=hop_length)
        em = Energy(q, scenario)
        best = np.maximum(em(lo)[0], em(hi)[0])
        if scenario.exponent != 1.0 or em.rotor_idx.size:
            mid = argmax(em, lo, hi)
            best = np.maximum(best, em(mid)[0])
        return best - p["s_min_e_a2g"]

    # the longest flyable hop s (bisection to ~1e-13 relative on [1 mm, 2 D]), then Eq. (2) of [1]
    # (or the paper rule) through chain.hop_count, whose tolerant ceiling absorbs the bisection's
    # residual: the same n as rank for the same node. s >= 2 D gives n = 1 under both rules.
    small = np.full(len(lo), 1e-3)
    big = 2.0 * D
    ok_small = margin(small) >= -ENERGY_TOLERANCE
    ok_big = margin(big) >= -ENERGY_TOLERANCE
    longest = np.where(ok_big, big, bisect(margin, small, big, 100, groups=p["group"]))
    n_min = chain.hop_count(D, longest, scenario.hops_rule)
    n_min = np.where(ok_small, n_min, np.inf)  # cannot close even a 1 m hop
    p["hop_limit"] = feasibility.labels(len(lo), "flight")
    if scenario.radio_range is not None:
        n_radio = chain.hop_count(D, scenario.radio_range, scenario.hops_rule)
        radio_binds = np.isfinite(n_min) & (n_radio > n_min)
        p["hop_limit"][radio_binds] = "radio"
        n_min = np.where(np.isfinite(n_min), np.maximum(n_min, n_radio), n_min)
    return n_min, p["hop_limit"]


def _hop_range(p, scenario, energy_model):
    """Smallest and largest hop count worth evaluating per design row."""
    D = p["s_distance"]
    lo = p["battery_lo"]
    sources = _flight_sources(p)
    if sources is None:
        n_min, p["hop_limit"] = _flight_hops(p, scenario)
    else:  # the bisection on the hop length once per distinct flight question, exactly as alone
        solved = np.unique(sources)
        n_solved, limit_solved = _flight_hops(take(p, solved), scenario)
        at = np.searchsorted(solved, sources)
        n_min, p["hop_limit"] = n_solved[at], limit_solved[at]
    # upper bound from the limits (battery at its lightest, which is the cheapest and fastest)
    e_lo = energy_model.battery_energy(lo)
    speed = p["travel_speed"]
    n_max = np.full(len(lo), np.inf)
    if scenario.max_hops is not None:
        n_max = np.minimum(n_max, scenario.max_hops)
    if scenario.max_tjt is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            slack = p["s_max_tjt"] - D / speed
            power = bound_power(p, scenario, p["s_max_tjt"])  # the real sun's peak, if above
            n_t = np.where(e_lo > 0, 1.0 + np.floor(slack * power / e_lo * (1 + 1e-12)), np.inf)
        n_max = np.minimum(n_max, np.where(slack < 0, 0.0, n_t))
    if scenario.budget is not None:
        c_lo = p["node_cost"] + scenario.battery_cost_per_Wh * e_lo / 3600.0
        with np.errstate(invalid="ignore"):
            n_max = np.minimum(n_max, np.where(np.isfinite(c_lo), np.floor(p["s_budget"] / c_lo * (1 + 1e-12)), 0.0))
    return n_min, n_max


def _bound_unbounded(p, bounds_p, scenario, em, n_min, n_max, n_groups, errors, meter=None, keep=1, per="none"):
    """Finite n_max for rows without one: no larger n beats the best design of the row's scenario.

    TJT and cost grow at least linearly in n, and E_A2G <= E_b <= (max_tjt - D/V) P_panel / (n - 1),
    so the incumbent at every row's smallest n bounds n. Rows of a scenario that stays unbounded get
    its error in ``errors`` (group -> InputError). Returns the new n_max. Under a real sun the
    incumbents' journeys (rows x starts) are counted on ``meter`` as the ``hop bound`` stage.

    A list of the ``keep`` best designs (``per`` none) needs every design that beats or ties the
    ``keep``-th best, so its incumbent is the ``keep``-th best design at the smallest n (any ``keep``
    designs bound the ``keep``-th best from above; with fewer feasible rows, the worst of them); a
    list of the best design per drone or cell, each row's drone's or cell's best (:func:`_kept_incumbent`).
    A sweep keeps the default: the best design of its scenario.
    """
    from optim.design import search

    g = p["group"]
    unbounded = np.isinf(n_max)
    open_groups = np.bincount(g, weights=unbounded, minlength=n_groups) > 0
    if not open_groups.any():
        return n_max
    sel = np.flatnonzero(open_groups[g])
    sub = take(p, sel)
    gs = g[sel]
    first = np.where(np.isfinite(n_min), n_min, 1.0)[sel]
    with progress.stage(meter, "hop bound"):
        _, probe = search._solve_rows(sub, scenario, first, meter)
    e_lo = em.battery_energy(p["battery_lo"])[sel]
    key = {"tjt": probe["tjt"], "cost": probe["cost"], "energy": -probe["e_a2g"]}[scenario.objective]
    good = probe["feasible"] & np.isfinite(key)
    any_good = np.bincount(gs, weights=good, minlength=n_groups) > 0
    incumbent = np.full(n_groups, np.inf)
    np.minimum.at(incumbent, gs[good], key[good])
    incumbent = np.where(any_good, incumbent, np.nan)
    if scenario.objective == "energy":
        with np.errstate(invalid="ignore"):
            stuck = np.full(n_groups, True) if scenario.max_tjt is None else ~(incumbent < 0)
        for group in np.flatnonzero(open_groups & stuck):
            errors.setdefault(int(group), InputError(
                "unbounded in the number of drones with this battery range; give {max_hops}",
                parameter="objective", value="energy", refs=("max_hops",)))
    kept = _kept_incumbent(key, good, gs, incumbent, keep, None if per == "none" else sub[f"{per}_id"])
    within = kept if scenario.objective == "tjt" else sub["s_max_tjt"]  # the journeys the bound is about
    power = bound_power(bounds_p, scenario, within, sel)
    bound = hop_bound(scenario.objective, kept, sub, power, e_lo, scenario)
    bound = np.where(any_good[gs], bound, first)  # nothing flies at its smallest n: more hops cannot help
    still = np.bincount(gs, weights=np.isinf(bound) & unbounded[sel], minlength=n_groups) > 0
    for group in np.flatnonzero(still):
        errors.setdefault(int(group), InputError(
            f"objective {scenario.objective}: the number of drones is unbounded with a battery range starting at 0; "
            "give max_hops"))
    bound = np.where(np.isnan(bound), first, bound)
    n_max = n_max.copy()
    n_max[sel] = np.where(unbounded[sel], np.maximum(bound, first), n_max[sel])  # every row keeps its smallest n
    return n_max


def _kept_incumbent(key, good, gs, incumbent, keep, ids):
    """Per row, the value a design must beat or tie to be listed (:func:`_bound_unbounded`).

    Parameters
    ----------
    key : numpy.ndarray
        The objective of every row at its smallest n, smaller is better [s], [USD] or [-J].
    good : numpy.ndarray of bool
        Rows feasible there, with a finite ``key`` [-].
    gs : numpy.ndarray of int
        Scenario (group) of every row [-].
    incumbent : numpy.ndarray
        Best ``key`` of every group (NaN where none is good) [s], [USD] or [-J].
    keep : int
        Designs listed per scenario [-].
    ids : numpy.ndarray, optional
        Drone or cell id of every row, where one design per drone or cell is listed [-].

    Returns
    -------
    numpy.ndarray
        Per row: the ``keep``-th best of its group (the worst good one where fewer are good); with
        ``ids``, the better of its drone's (cell's) best and the ``keep``-th best of the drones'
        (cells') bests [s], [USD] or [-J].
    """
    if ids is None:
        return _kth(key, good, gs, incumbent, keep)[gs]
    # one design per drone (cell): the best of each, and of those the `keep` best are listed
    pairs, first, combo = np.unique(np.stack([gs, np.asarray(ids, dtype=float)]), axis=1, return_index=True,
                                    return_inverse=True)
    combo = combo.ravel()
    best = np.full(pairs.shape[1], np.inf)
    np.minimum.at(best, combo[good], key[good])
    listed = _kth(best, np.isfinite(best), gs[first], incumbent, keep)  # the keep-th best of the bests
    own = best[combo]
    return np.where(np.isfinite(own), np.minimum(own, listed[gs]), listed[gs])


def _kth(key, good, gs, incumbent, keep):
    """Per group, the ``keep``-th smallest ``key`` of its good rows (the largest where fewer are good;
    ``incumbent``, the smallest, where ``keep`` is 1) [s], [USD] or [-J]."""
    if keep <= 1:
        return incumbent
    kth = incumbent.copy()
    for group in np.unique(gs[good]):
        values = np.sort(key[good & (gs == group)])
        kth[group] = values[min(keep, values.size) - 1]
    return kth


def _too_many(total, scenario):
    """The error of a scenario with more than :data:`MAX_DESIGNS` designs, naming what bounds their count.

    The hop counts are bounded by max_tjt, budget and max_hops and, without them, by the best design
    at the smallest n; with a panel range either bound takes the panel power at the top of the range,
    so a wide range (1:1e8 cm2) is what makes the count explode, not max_hops.
    """
    shown = f"{int(total)}" if total < 2.0 ** 63 else f"{total:.3g}"
    head = f"{shown} designs to evaluate, more than {MAX_DESIGNS}"
    limits = ("max_tjt", "budget", "max_hops")
    if scenario.panel_area_range is not None:
        return InputError(head + ": the number of drones is bounded through the panel power at the top of the "
                          "range; lower its top or {max_panel_area}, or tighten {max_tjt}, {budget} or {max_hops}",
                          parameter="panel_area_range", value=tuple(scenario.panel_area_range),
                          refs=("max_panel_area",) + limits)
    given = [name for name in limits if getattr(scenario, name) is not None]
    return InputError(head + "; tighten {max_tjt}, {budget} or {max_hops}",
                      parameter=given[0] if len(given) == 1 else None, refs=limits)


def _refuse_long_window(g, n_min, n_max, scenario, n_groups, errors):
    """The starts of the scenario's window; groups whose designs x starts surely exceed the limit get
    :func:`optim.design.robust.check_design_starts` in ``errors`` (group -> InputError).

    Before any journey is computed the count is bounded below: a row with a finite largest hop count
    has exactly that many designs, any other row that flies at least one (its smallest n). Rows without
    a largest hop count are then bounded below by :func:`optim.design.hop_bound.refuse_before_probe`
    and get theirs from the real-sun TJT of their smallest n (:func:`_bound_unbounded`, rows x starts
    journeys, within the limit), after which :func:`solve` checks the exact count.

    Parameters
    ----------
    g : numpy.ndarray of int
        Group of every row [-].
    n_min, n_max : numpy.ndarray
        Smallest and largest hop count of every row (inf: unbounded or cannot fly) [-].
    scenario : optim.design.scenario.Scenario
        The question [-].
    n_groups : int
        Number of groups [-].
    errors : dict
        Group -> InputError, added to [-].

    Returns
    -------
    int
        The starts of the window (:func:`optim.design.robust.start_count`), 0 without one [-].
    """
    if scenario.sun == "constant" or scenario.start_window is None:
        return 0
    starts = robust.start_count(scenario)
    flies = np.isfinite(n_min)
    known = np.where(flies & np.isfinite(n_max), np.maximum(n_max - n_min + 1, 1), flies)
    at_least = np.bincount(g, weights=known, minlength=n_groups)
    open_groups = np.bincount(g, weights=flies & np.isinf(n_max), minlength=n_groups) > 0
    for group in np.flatnonzero(at_least * starts > robust.MAX_DESIGN_STARTS):
        errors.setdefault(int(group), robust.check_design_starts(scenario, starts, at_least[group],
                                                                 at_least=bool(open_groups[group])))
    return starts


def solve(p, bounds_p, scenario, n_groups=1, meter=None, keep=1, per="none"):
    """Every hop count worth evaluating of every row, each with its optimal battery (and panel).

    Parameters
    ----------
    p, bounds_p : dict of numpy.ndarray
        Rows of :func:`scenario_rows` (of one scenario, or of several joined by :func:`concat`) [-].
    scenario : optim.design.scenario.Scenario
        The question; its :data:`SCENARIO_FIELDS` are read from the rows, the rest must be shared
        by all of them [-].
    n_groups : int
        Number of scenarios (groups) [-].
    meter : optim.design.progress.Meter, optional
        Counts the real-sun journeys (:mod:`optim.design.progress`) [-].
    keep : int
        Designs the caller lists per scenario, for the bound of rows without a limit on n
        (:func:`_bound_unbounded`); a sweep keeps 1 [-].
    per : {"none", "drone", "cell"}
        One design per drone or cell is listed [-].

    Returns
    -------
    tuple
        (q, sol, n, errors): the design rows, the solution of
        :func:`optim.design.search._solve_rows`, the hop counts [-] and group -> InputError of the
        scenarios that have no answer (their rows are left out); (None, None, None, errors) when a
        start window refuses every scenario (:func:`_refuse_long_window`) [-].
    """
    from optim.design import search

    g = p["group"]
    em = Energy(p, scenario)
    n_min, n_max = _hop_range(bounds_p, scenario, em)
    p["hop_limit"] = bounds_p["hop_limit"]
    errors = {}
    starts = _refuse_long_window(g, n_min, n_max, scenario, n_groups, errors)
    if starts:  # unbounded rows: a lower bound of their hop bounds, before the rows x starts journeys
        refuse_before_probe(p, bounds_p, scenario, em.battery_energy(p["battery_lo"]), n_min, n_max, starts,
                            n_groups, errors, meter)
    if errors:  # refused before any journey: no probe of their rows
        n_max = np.where(np.isin(g, list(errors)), 0.0, n_max)
    n_max = _bound_unbounded(p, bounds_p, scenario, em, n_min, n_max, n_groups, errors, meter, keep, per)
    # the smallest n of every row is always evaluated, so a design over a limit is listed infeasible
    # with its reason (limits are constraints, optim.model.feasibility), never silently absent
    n_max = np.where(np.isfinite(n_min), np.maximum(n_max, n_min), 0)
    n_min = np.where(np.isfinite(n_min), n_min, 1)
    counts = np.maximum(n_max - n_min + 1, 0)  # float: a hop count near 1e300 must not wrap in int64
    totals = np.bincount(g, weights=counts, minlength=n_groups)
    for group in np.flatnonzero(totals > MAX_DESIGNS):
        errors.setdefault(int(group), _too_many(totals[group], scenario))
    for group in np.flatnonzero(totals * starts > robust.MAX_DESIGN_STARTS) if starts else ():
        errors.setdefault(int(group), robust.check_design_starts(scenario, starts, totals[group]))
    if starts and len(errors) == n_groups:  # a start window refused: no sun is built for no designs
        return None, None, None, errors
    if errors:
        counts = np.where(np.isin(g, list(errors)), 0, counts)
    counts = counts.astype(np.int64)
    total = int(counts.sum())
    row = np.repeat(np.arange(len(counts)), counts)
    offsets = np.concatenate([[0], np.cumsum(counts)[:-1]])
    n = n_min[row] + (np.arange(total) - offsets[row])
    q, sol = search._solve_rows(repeat(p, counts), scenario, n, meter)
    return q, sol, n, errors


def evaluate_chunk(drones, cells, scenarios):
    """The designs of several scenarios that differ only in :data:`SCENARIO_FIELDS` and the panel area.

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs (SI) [-].
    scenarios : list of optim.design.scenario.Scenario
        The questions (constant sun; the same model otherwise) [-].

    Returns
    -------
    tuple
        (q, sol, n, outcome): the design rows of all scenarios in scenario order (``q["group"]``
        the position in ``scenarios``), their solution and hop counts as :func:`solve`, and per
        scenario None (its designs are rows) or the :class:`optim.errors.OptimError` that stands
        for it, or the string ``"no drone has the data this question needs"`` [-].
    """
    from optim.errors import OptimError

    if any(s.sun != "constant" for s in scenarios):
        raise ValueError("evaluate_chunk: constant sun only")
    outcome = [None] * len(scenarios)
    parts, bound_parts, model = [], [], None
    tables = {}  # payload -> node table: the only field of a chunk's scenarios node_table reads
    rates = {}  # the cells' rates by panel model (search._cell_rates)
    for group, scenario in enumerate(scenarios):
        try:
            if scenario.payload not in tables:
                tables[scenario.payload] = node_table(drones, scenario)
            p, bounds_p, _ = scenario_rows(drones, cells, scenario, group=group, nodes=tables[scenario.payload],
                                            cache=rates)
        except OptimError as exc:
            outcome[group] = exc
            continue
        if p is None:
            outcome[group] = "no drone has the data this question needs"
            continue
        parts.append(p)
        bound_parts.append(bounds_p)
        model = scenario if model is None else model
    if not parts:
        return None, None, None, outcome
    p = concat(parts)
    bounds_p = p if all(b is q for b, q in zip(bound_parts, parts)) else dict(concat(bound_parts), group=p["group"])
    q, sol, n, errors = solve(p, bounds_p, model, len(scenarios))
    for group, exc in errors.items():
        outcome[group] = exc
    return q, sol, n, outcome
