"""The feasibility rules of a chain design: one table, one reason string per rule.

Every path that evaluates a chain (``rank``/``select`` through :func:`optim.model.chain.chain_grid`,
the design search :mod:`optim.design.search`, the sweep kernel :mod:`optim.design.fastchain`)
decides ``ok`` / ``infeasible`` / ``skipped`` from the masks of :func:`catalog_masks` and
:func:`limit_masks` and reports the first rule of :data:`RULES` that applies.

Semantics (the same everywhere):

- ``skipped``: the catalog lacks a number the model needs (no result is computed);
- ``infeasible``: the design is computed and listed, but violates a physical limit of the drone or
  a limit the user set (``max_tjt``, ``budget``, ``max_hops``, ``min_e_a2g``). Limits are
  constraints: a design over ``max_tjt`` is kept and marked infeasible, never silently dropped.
- ``lift unverified``: the lowest-precedence rule. The drone's catalog row has no lift limit
  (neither ``max_payload_kg`` nor ``max_takeoff_mass_kg``) and the load it must carry (payload, and
  in the design search the panel) is above :data:`ASSUMED_LIFT`, the 0.2 kg lifting capacity [1]
  requires of every drone of its survey (Section 2, criteria of Table 1). Eq. (8) of [1] would still give a range for
  any load (150 kg on a 0.25 kg drone), so such a design is computed and listed but never counted
  feasible; a catalog's ``max_payload_kg`` or ``max_takeoff_mass_kg`` turns the question into a
  hard limit (``over_lift``, ``over_mtow``).

Reasons name catalog columns (``speed_kmh``, ``mass_kg``, ``max_payload_kg``,
``max_takeoff_mass_kg``, ``price_usd``) and parameters (``max_tjt``, ``budget``, ``max_hops``,
``min_e_a2g``, ``energy_density``), never command-line flags.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Rule:
    """One feasibility rule.

    Attributes
    ----------
    name : str
        Key of the rule's mask [-].
    status : str
        ``skipped`` or ``infeasible`` [-].
    reason : str
        The one reason string every path reports [-].
    """

    name: str
    status: str
    reason: str


#: Every rule, highest precedence first: a design reports the first rule whose mask is set.
RULES = (
    Rule("no_speed", "skipped", "speed_kmh unknown (Table 1 gap): flight range unknown"),
    Rule("no_mass", "skipped", "mass_kg unknown: the take-off mass is needed with a payload (Eq. 8 of the "
                               "selection paper), a climb, a panel mass or a resized battery"),
    Rule("battery_estimate", "skipped", "estimated stock battery not lighter than the drone: energy_density too low"),
    Rule("over_lift", "infeasible", "payload above max_payload_kg (the lift limit; Eq. 8 would still give a range)"),
    Rule("over_mtow", "infeasible", "take-off mass above max_takeoff_mass_kg"),
    Rule("over_panel_area", "infeasible", "panel above max_panel_area_cm2 of the drone catalog or the max_panel_area "
                                          "option"),
    Rule("over_max_tjt", "infeasible", "TJT above max_tjt"),
    Rule("no_arrival", "infeasible", "the journey does not end within 400 days, the longest searched: its recharges "
                                     "under this sun take longer"),
    Rule("price_unknown", "infeasible", "price_usd unknown: budget cannot be checked"),
    Rule("over_budget", "infeasible", "cost above budget"),
    Rule("over_max_hops", "infeasible", "hops above max_hops"),
    Rule("below_min_energy", "infeasible", "E_A2G below min_e_a2g"),
    Rule("hop_unflyable", "infeasible", "hop too long: the battery cannot fly it"),
    Rule("lift_unverified", "lift unverified",
         "lift unverified: load (payload, and the panel where its mass counts) above 0.2 kg, the lifting capacity [1] "
         "asks of every surveyed drone, and the catalog gives neither max_payload_kg nor max_takeoff_mass_kg"),
)
#: Reason string of each rule, by name.
REASONS = {r.name: r.reason for r in RULES}
#: ``status`` and ``reason`` of each code of :func:`rule_codes` (the last: no rule applies) [-].
CODE_STATUS = tuple(rule.status for rule in RULES) + ("ok",)
CODE_REASON = tuple(rule.reason for rule in RULES) + ("",)
#: Status codes used by array kernels: index into this tuple [-].
STATUS_NAMES = ("ok", "infeasible", "skipped", "lift unverified")
#: Load a drone without a published lift limit is taken to carry: the lifting capacity of at least
#: 0.2 kg that the selection method of [1] (Section 5, step 1) asks of every candidate [kg].
ASSUMED_LIFT = 0.2


def catalog_masks(speed, mass, max_payload, max_takeoff_mass, payload):
    """Masks of the rules that depend on the catalog and the payload only.

    Parameters
    ----------
    speed : array_like
        Datasheet speed, NaN where unknown [m/s].
    mass : array_like
        Take-off mass without payload, NaN where unknown [kg].
    max_payload : array_like
        Lift limit, NaN where unknown [kg].
    max_takeoff_mass : array_like
        MTOW, NaN where unknown [kg].
    payload : array_like
        Load carried beyond the datasheet mass: the payload, plus the panel where it is counted [kg].

    Returns
    -------
    dict
        ``no_speed``, ``no_mass``, ``over_lift``, ``over_mtow``, ``lift_unverified`` boolean
        arrays, broadcast together [-].
    """
    v, m, lift, mtow, m_p = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                                  (speed, mass, max_payload, max_takeoff_mass, payload)))
    loaded = m_p > 0
    return {
        "no_speed": ~np.isfinite(v),
        "no_mass": loaded & ~np.isfinite(m),
        "over_lift": over_lift(m_p, lift),
        "over_mtow": np.isfinite(mtow) & np.isfinite(m) & (m + m_p > mtow),
        "lift_unverified": lift_unverified(m_p, lift, mtow),
    }


def over_lift(load, max_payload):
    """Mask of the ``over lift`` rule: a positive ``load`` (payload and counted panel) [kg] above the
    published lift limit ``max_payload`` (NaN where unknown) [kg]; broadcast together [-]."""
    load = np.asarray(load, dtype=float)
    lift = np.asarray(max_payload, dtype=float)
    return (load > 0) & np.isfinite(lift) & (load > lift)


def lift_unverified(load, max_payload, max_takeoff_mass):
    """Mask of the ``lift unverified`` rule: no lift limit known and a load above :data:`ASSUMED_LIFT`.

    Parameters
    ----------
    load : array_like
        Load beyond the datasheet mass (payload and counted panel) [kg].
    max_payload : array_like
        Lift limit, NaN where unknown [kg].
    max_takeoff_mass : array_like
        MTOW, NaN where unknown [kg].

    Returns
    -------
    numpy.ndarray
        True where neither limit is known and ``load > 0.2 kg`` (relative tolerance 1e-9, so the
        paper's own 0.2 kg payload stays verified) [-].
    """
    load = np.asarray(load, dtype=float)
    known = np.isfinite(np.asarray(max_payload, dtype=float)) | np.isfinite(np.asarray(max_takeoff_mass, dtype=float))
    return ~known & (load > ASSUMED_LIFT * (1.0 + 1e-9))


def limit_masks(tjt=None, cost=None, hops=None, *, max_tjt=None, budget=None, max_hops=None):
    """Masks of the user's limits on an evaluated design.

    Parameters
    ----------
    tjt : array_like, optional
        TJT of each design [s].
    cost : array_like, optional
        Chain cost, NaN where the price is unknown [USD].
    hops : array_like, optional
        Number of drones n [-].
    max_tjt : float, optional
        Limit on the TJT (None: none) [s].
    budget : float, optional
        Limit on the cost (None: none) [USD].
    max_hops : int, optional
        Limit on n (None: none) [-].

    Returns
    -------
    dict
        ``over_max_tjt``, ``price_unknown``, ``over_budget``, ``over_max_hops`` for the limits given [-].
    """
    out = {}
    if max_tjt is not None:
        out["over_max_tjt"] = np.asarray(tjt, dtype=float) > max_tjt
    if budget is not None:
        c = np.asarray(cost, dtype=float)
        out["price_unknown"] = ~np.isfinite(c)
        out["over_budget"] = np.isfinite(c) & (c > budget)
    if max_hops is not None:
        out["over_max_hops"] = np.asarray(hops, dtype=float) > max_hops
    return out


def label(text):
    """A 0-d object array of ``text``, for ``np.where`` over object arrays of labels [-].

    ``np.where(mask, labels, "")`` and ``np.full(n, "x", dtype=object)`` make a new ``str`` per
    element; a 0-d object array (and :func:`labels`) shares the one object.

    Parameters
    ----------
    text : str
        The label [-].
    """
    out = np.empty((), dtype=object)
    out[()] = text
    return out


def labels(size, text):
    """An object array of ``size`` times the one ``str`` ``text`` [-].

    Parameters
    ----------
    size : int
        Length [-].
    text : str
        The label [-].
    """
    out = np.empty(size, dtype=object)
    out.fill(text)
    return out


def rule_codes(masks, shape=None):
    """The first rule of :data:`RULES` that applies to every design, as its index (``len(RULES)``: none).

    Parameters
    ----------
    masks : dict
        Rule name -> boolean array (any subset of :data:`RULES`) [-].
    shape : tuple, optional
        Output shape; by default the masks' broadcast shape [-].

    Returns
    -------
    numpy.ndarray of int16
        Index into :data:`CODE_STATUS` and :data:`CODE_REASON` [-].
    """
    if shape is None:
        shape = np.broadcast_shapes(*(np.shape(m) for m in masks.values())) if masks else ()
    code = np.full(shape, len(RULES), dtype=np.int16)
    for k in reversed(range(len(RULES))):
        mask = masks.get(RULES[k].name)
        if mask is not None:
            code = np.where(np.broadcast_to(mask, shape), np.int16(k), code)
    return code


def classify(masks, shape=None):
    """Status and reason of every design from rule masks: the first rule of :data:`RULES` that applies.

    Parameters
    ----------
    masks, shape
        As :func:`rule_codes` (rule name -> boolean array; the output shape) [-].

    Returns
    -------
    tuple of numpy.ndarray
        (status: object array of ``ok``/``infeasible``/``skipped``, reason: object array, '' where
        ok); :func:`rule_codes` gives the rule as an index [-].
    """
    return code_labels(rule_codes(masks, shape))


def code_labels(code):
    """(status, reason) object arrays of the rule codes of :func:`rule_codes` [-].

    Parameters
    ----------
    code : numpy.ndarray of int
        Rule codes [-].
    """
    status = np.asarray(np.array(CODE_STATUS, dtype=object)[code], dtype=object)
    reason = np.asarray(np.array(CODE_REASON, dtype=object)[code], dtype=object)
    return status, reason


def status_code(masks, shape=None):
    """Status as an int8 code (index into :data:`STATUS_NAMES`), without strings, for array kernels.

    Parameters
    ----------
    masks : dict
        Rule name -> boolean array [-].
    shape : tuple, optional
        Output shape [-].

    Returns
    -------
    numpy.ndarray
        int8 codes: 0 ok, 1 infeasible, 2 skipped, 3 lift unverified; the first rule that applies
        decides, as in :func:`classify` [-].
    """
    if shape is None:
        shape = np.broadcast_shapes(*(np.shape(m) for m in masks.values())) if masks else ()
    code = np.zeros(shape, dtype=np.int8)
    for rule in reversed(RULES):
        mask = masks.get(rule.name)
        if mask is not None:
            code = np.where(np.broadcast_to(mask, shape), np.int8(STATUS_NAMES.index(rule.status)), code)
    return code.astype(np.int8)
