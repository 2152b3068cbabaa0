"""Why nothing is feasible: which limit excludes every design, and how far it would have to move.

The search's own answer when :func:`optim.design.search.evaluate` finds no feasible design: each
limit (``max_tjt``, ``budget``, ``min_e_a2g``) is relaxed in turn and the best design without it
tells how far the limit would have to move; when no single limit explains it, the rule every
design fails is named. Messages name parameters; the command line shows them as flags.
"""

from __future__ import annotations

from dataclasses import replace

from optim.errors import InputError


def compact(value, decimals):
    """``value`` in prose: ``decimals`` decimals, or ``%.4g`` from 1e9 on (1e300 km: no 300-digit TJT) [-]."""
    return f"{value:.{decimals}f}" if abs(value) < 1e9 else f"{value:.4g}"


def explain_infeasible(drones, cells, scenario, rotorcraft=None, *, progress=None):
    """When nothing is feasible: which limit excludes everything and how far it must move.

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs [-].
    scenario : Scenario
        The infeasible question [-].
    rotorcraft : dict, optional
        Rotor entries [-].
    progress : None, callable or optim.design.progress.Meter
        As :func:`optim.design.search.evaluate`'s: the searches' real-sun journeys are counted as
        the ``explaining`` stage [-].

    Returns
    -------
    list of str
        One sentence per limit that, removed alone, makes some design feasible, with the value it
        would have to take [-].
    """
    from functools import partial

    from optim.design.progress import meter_for, stage
    from optim.design.search import evaluate

    meter, owned = meter_for(progress)
    with stage(meter, "explaining"):
        out = _explain(drones, cells, scenario, rotorcraft, partial(evaluate, progress=meter))
    if owned:
        meter.close()
    return out


def _explain(drones, cells, scenario, rotorcraft, evaluate):
    """The sentences of :func:`explain_infeasible`, each search by ``evaluate`` [-]."""
    out = []
    relaxations = []
    if scenario.max_tjt is not None:
        relaxations.append(("max_tjt", replace(scenario, max_tjt=None, objective="tjt",
                                                 max_hops=scenario.max_hops)))
    if scenario.budget is not None:
        relaxations.append(("budget", replace(scenario, budget=None, objective="cost")))
    if scenario.min_e_a2g > 0:
        relaxations.append(("min_e_a2g", replace(scenario, min_e_a2g=0.0, objective="energy")))
    for name, relaxed in relaxations:
        fewest = False  # the energy objective without a bound on the drones: only their fewest count
        try:
            res = evaluate(drones, cells, relaxed, rotorcraft)
        except InputError:
            if name != "min_e_a2g":
                continue
            fewest = True
            try:
                res = evaluate(drones, cells, replace(relaxed, objective="tjt"), rotorcraft)
            except InputError:
                continue
            res.best = res.best.sort_values("e_a2g_J", ascending=False, kind="mergesort")
        if len(res.best) == 0:
            continue
        top = res.best.iloc[0]
        if fewest:
            out.append(f"min_e_a2g excludes everything at the fewest drones each design needs: the most any leaves is "
                       f"{top['e_a2g_J'] / 1e3:.3f} kJ ({top['drone']}, {int(top['hops'])} drones); shorter hops "
                       "leave more: give max_hops, max_tjt or budget to search more drones")
            continue
        if name == "max_tjt":
            out.append(f"max_tjt excludes everything: it would have to be at least {compact(top['tjt_h'], 2)} h "
                       f"({top['drone']}, {int(top['hops'])} drones)")
        elif name == "budget":
            out.append(f"budget excludes everything: it would have to be at least {compact(top['cost_usd'], 0)} USD "
                       f"({top['drone']}, {int(top['hops'])} drones)")
        else:
            out.append(f"min_e_a2g excludes everything: the most any design leaves is {top['e_a2g_J'] / 1e3:.3f} kJ "
                       f"({top['drone']})")
    if not out:
        reasons = evaluate(drones, cells, scenario, rotorcraft).designs["reason"]
        reasons = reasons[reasons != ""].value_counts()
        if len(reasons) == 1:
            out.append(f"every design fails the same rule: {reasons.index[0]}")
            if reasons.index[0].startswith("lift unverified") and scenario.panel_model == "catalog":
                out.append("the panel's own mass counts here (panel_model catalog); panel_model paper leaves it out, "
                           "as [1] does, and a drone catalog with max_payload_kg or max_takeoff_mass_kg sets the "
                           "real lift limit")
        else:
            out.append("no single limit explains it: no design is feasible even with one limit removed")
    return out


