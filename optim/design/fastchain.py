"""A vectorised, chunked sweep of the closed-form chain model (:mod:`optim.model.chain`).

A design is one (scenario, drone, cell): the scenario fixes the chain length D, the payload
m_p, the panel area A, a time limit and a budget. The chain model gives for every design

.. math:: n = \\lceil D / s \\rceil,\\quad TJT = D / v + (n - 1) E_b / P_c,\\quad c = n c_0

(Eqs. 2, 3, 4, 11 of the selection paper, through :func:`optim.model.chain.hop_count`,
:func:`optim.model.chain.panel_power`, :func:`optim.model.chain.payload_flight`,
:func:`optim.model.chain.chain_cost`). The hop count, speed and cost depend on (scenario, drone) only;
the charge time on (scenario, drone, cell). So one block of designs is a (scenarios, drones,
cells) array filled as TJT = a + b / P_c with a = D / v and b = (n - 1) E_b per (scenario,
drone): two in-place numpy passes (multiply by 1 / P_c, add) over a preallocated buffer, equal to
:func:`optim.model.chain.total_journey_time` to rounding (a few ulp). Feasibility is one comparison
pass against a per-(scenario, drone) threshold. Since b >= 0, a drone's fastest design is its
cell of largest P_c, so the per-drone fastest time needs no pass over the designs, and the
(tjt, cost) front of a scenario is exact from one candidate per drone: every design of a drone
has the same cost, so only its fastest feasible cells can be non-dominated.

No pandas in the kernel; the caller chooses the block size, which bounds the memory.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from optim.model import chain, feasibility

#: Status codes of a (scenario, drone): index into :data:`STATUS_NAMES` [-].
STATUS_NAMES = feasibility.STATUS_NAMES
#: Designs per block of :func:`sweep_front` (bounds its memory: ~17 bytes per design) [-].
BLOCK_DESIGNS = 1 << 18


@dataclass(frozen=True)
class Options:
    """Model options shared by every scenario.

    Attributes
    ----------
    hops_rule : str
        ``ceil`` or ``paper`` (:func:`optim.model.chain.hop_count`) [-].
    charging_system_cost : float
        Charging system per node [USD].
    irradiance_ratio : float
        Irradiance over the 1000 W/m^2 reference [-].
    charge_efficiency : float
        Fraction of the panel power stored, in (0, 1] [-].
    max_hops : int or None
        Upper bound on n (None: none) [-].
    radio_range : float or None
        Longest hop the radio closes (None: flight range only) [m].
    payload_model : str
        ``speed`` (default) or ``time``: the reading of Section 4 of the selection paper
        (:func:`optim.model.chain.payload_flight`) [-].
    """

    hops_rule: str = "ceil"
    charging_system_cost: float = chain.PAPER_CHARGING_SYSTEM_COST
    irradiance_ratio: float = 1.0
    charge_efficiency: float = 1.0
    max_hops: int | None = None
    radio_range: float | None = None
    payload_model: str = "speed"


@dataclass(frozen=True)
class Catalog:
    """Catalog columns as float arrays.

    Attributes
    ----------
    drone_id, cell_id : numpy.ndarray
        Catalog ids [-].
    drone : numpy.ndarray
        Drone models (object) [-].
    speed, flight_time, mass, energy, price, lift, mtow : numpy.ndarray
        Per drone, NaN where unknown: v_0 [m/s], t_0 [s], m_d [kg], E_b [J], price [USD],
        max payload [kg], max take-off mass [kg].
    power_per_area : numpy.ndarray
        Per cell, at the reference irradiance [W/m^2].
    """

    drone_id: np.ndarray
    drone: np.ndarray
    speed: np.ndarray
    flight_time: np.ndarray
    mass: np.ndarray
    energy: np.ndarray
    price: np.ndarray
    lift: np.ndarray
    mtow: np.ndarray
    cell_id: np.ndarray
    power_per_area: np.ndarray

    @classmethod
    def from_frames(cls, drones, cells):
        """Build from the catalogs of :mod:`optim.catalog` (SI columns) [-]."""
        f = lambda frame, col: frame[col].to_numpy(dtype=float)  # noqa: E731
        return cls(drone_id=drones["drone_id"].to_numpy(dtype=np.int64), drone=drones["model"].to_numpy(dtype=object),
                   speed=f(drones, "speed"), flight_time=f(drones, "flight_time"), mass=f(drones, "mass"),
                   energy=f(drones, "battery_energy"), price=f(drones, "price_usd"), lift=f(drones, "max_payload"),
                   mtow=f(drones, "max_takeoff_mass"), cell_id=cells["cell_id"].to_numpy(dtype=np.int64),
                   power_per_area=f(cells, "power_per_area"))

    @property
    def designs_per_scenario(self):
        """Drones x cells [-]."""
        return self.drone_id.size * self.cell_id.size


@dataclass(frozen=True)
class Scenarios:
    """A block of scenarios, one value per scenario in each array (SI).

    Attributes
    ----------
    distance : numpy.ndarray
        Chain length D [m].
    payload : numpy.ndarray
        Payload per node [kg].
    max_tjt : numpy.ndarray
        Time limit (inf: none) [s].
    budget : numpy.ndarray
        Cost limit (inf: none) [USD].
    panel_area : numpy.ndarray
        Panel area [m^2].
    """

    distance: np.ndarray
    payload: np.ndarray
    max_tjt: np.ndarray
    budget: np.ndarray
    panel_area: np.ndarray

    def __len__(self):
        return self.distance.size

    def block(self, first, stop):
        """Scenarios ``first`` to ``stop - 1`` [-]."""
        return Scenarios(*(getattr(self, k)[first:stop] for k in ("distance", "payload", "max_tjt", "budget",
                                                                  "panel_area")))


def drone_terms(cat, sc, opts):
    """The (scenario, drone) terms of the chain model.

    Parameters
    ----------
    cat : Catalog
        Drones and cells [-].
    sc : Scenarios
        The block of scenarios [-].
    opts : Options
        Model options [-].

    Returns
    -------
    dict
        Arrays of shape (scenarios, drones): ``flight_s`` D / v [s], ``hops`` n [-] (NaN where
        skipped), ``charge_term`` (n - 1) E_b [J], ``cost`` [USD],
        ``status`` (int8 code of :data:`STATUS_NAMES`), ``ok`` (status ok and within budget
        and hop limit) [-].
    """
    D = sc.distance[:, None]
    m_p = sc.payload[:, None]
    t = chain.chain_terms(D, cat.speed, cat.flight_time, cat.mass, m_p, payload_model=opts.payload_model,
                          hops=opts.hops_rule, hop_bound=opts.radio_range, drone_price=cat.price,
                          charging_system_cost=opts.charging_system_cost)
    n, cost, flight_s = t["hops"], t["cost"], t["flight_s"]
    # the rules of the one table (optim.model.feasibility); max_tjt is the per-cell threshold of evaluate
    status = feasibility.status_code(feasibility.catalog_masks(cat.speed, cat.mass, cat.lift, cat.mtow, m_p),
                                     n.shape)
    bad = status == 2
    for a in (n, cost, flight_s):
        a[bad] = np.nan
    budget = sc.budget[:, None]
    with np.errstate(invalid="ignore"):
        limits = feasibility.limit_masks(None, cost, n, budget=budget, max_hops=opts.max_hops)
    limits["price_unknown"] &= np.isfinite(budget)  # budget inf: no budget given
    ok = (status == 0) & ~np.logical_or.reduce([np.broadcast_to(m, n.shape) for m in limits.values()])
    return {"flight_s": flight_s, "hops": n, "charge_term": (n - 1.0) * cat.energy, "cost": cost, "status": status,
            "ok": ok}


def charging_power(cat, sc, opts):
    """Stored panel power P_c of every (scenario, cell), :func:`optim.model.chain.panel_power` [W]."""
    return chain.panel_power(cat.power_per_area[None, :], sc.panel_area[:, None], opts.irradiance_ratio,
                             opts.charge_efficiency)


def evaluate(cat, sc, opts, tjt=None, feasible=None):
    """Every design of a block of scenarios: TJT, feasibility and the per-drone fastest time.

    Parameters
    ----------
    cat : Catalog
        Drones and cells [-].
    sc : Scenarios
        The block of scenarios [-].
    opts : Options
        Model options [-].
    tjt : numpy.ndarray, optional
        Preallocated float64 buffer of at least scenarios x drones x cells elements [-].
    feasible : numpy.ndarray, optional
        Preallocated bool buffer of the same size [-].

    Returns
    -------
    dict
        ``tjt`` (scenarios, drones, cells) [s] (NaN where skipped); ``feasible`` (same shape)
        [-]; ``tmin`` (scenarios, drones) the fastest feasible TJT of the drone (inf: none), equal
        bit for bit to its design at the cell of largest panel power [s]; and the entries of
        :func:`drone_terms` [-].
    """
    terms = drone_terms(cat, sc, opts)
    with np.errstate(divide="ignore"):
        inv_p = 1.0 / charging_power(cat, sc, opts)
    shape = (len(sc), cat.drone_id.size, cat.cell_id.size)
    size = shape[0] * shape[1] * shape[2]
    tjt = (np.empty(size) if tjt is None else tjt[:size]).reshape(shape)
    feasible = (np.empty(size, dtype=bool) if feasible is None else feasible[:size]).reshape(shape)
    with np.errstate(invalid="ignore"):
        np.multiply(terms["charge_term"][:, :, None], inv_p[:, None, :], out=tjt)  # (n - 1) t_c, t_c = E_b / P_c
        np.add(tjt, terms["flight_s"][:, :, None], out=tjt)                      # D / v + (n - 1) t_c (Eq. 3)
    threshold = np.where(terms["ok"], sc.max_tjt[:, None], -np.inf)
    np.less_equal(tjt, threshold[:, :, None], out=feasible)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a block whose cells all lack a power
        fastest_inv = np.nanmin(np.where(np.isfinite(inv_p), inv_p, np.nan), axis=1)
        fastest = terms["charge_term"] * fastest_inv[:, None] + terms["flight_s"]  # the same operations as tjt
    tmin = np.where(fastest <= threshold, fastest, np.inf)
    return {"tjt": tjt, "feasible": feasible, "tmin": tmin, **terms}


def candidate_front(tmin, cost):
    """Non-dominated (min tmin, min cost) mask of each row of candidates, duplicates kept.

    Parameters
    ----------
    tmin : numpy.ndarray
        (scenarios, drones) fastest feasible TJT (inf: not a candidate) [s].
    cost : numpy.ndarray
        (scenarios, drones) chain cost (NaN: unknown, not a candidate) [USD].

    Returns
    -------
    numpy.ndarray
        Boolean mask of the same shape [-].
    """
    valid = np.isfinite(tmin) & np.isfinite(cost)
    t = np.where(valid, tmin, np.inf)
    c = np.where(valid, cost, np.inf)
    order = np.lexsort((c, t), axis=-1)
    ts = np.take_along_axis(t, order, axis=1)
    cs = np.take_along_axis(c, order, axis=1)
    before = np.empty_like(cs)
    before[:, 0] = np.inf
    np.minimum.accumulate(cs[:, :-1], axis=1, out=before[:, 1:])
    dup = np.zeros(cs.shape, dtype=bool)
    dup[:, 1:] = (ts[:, 1:] == ts[:, :-1]) & (cs[:, 1:] == cs[:, :-1])
    leader_ok = (cs < before) & ~dup & np.isfinite(ts)
    cols = np.arange(cs.shape[1])
    run_start = np.maximum.accumulate(np.where(dup, 0, cols[None, :]), axis=1)
    sorted_mask = np.take_along_axis(leader_ok, run_start, axis=1)
    mask = np.empty_like(sorted_mask)
    np.put_along_axis(mask, order, sorted_mask, axis=1)
    return mask


def front_designs(res):
    """Indices of the (tjt, cost) front designs of an evaluated block.

    Parameters
    ----------
    res : dict
        Output of :func:`evaluate` [-].

    Returns
    -------
    tuple of numpy.ndarray
        (scenario, drone, cell) indices into the block, in C order: per scenario every feasible
        design with a known cost that no other such design dominates [-].
    """
    mask = candidate_front(res["tmin"], res["cost"])
    s, d = np.nonzero(mask)
    rows = res["tjt"][s, d, :]
    hit = (rows == res["tmin"][s, d][:, None]) & res["feasible"][s, d, :]
    k, c = np.nonzero(hit)
    return s[k], d[k], c


def sweep_front(cat, sc, opts, block_designs=BLOCK_DESIGNS):
    """Evaluate every design of the scenarios block by block and keep the fronts.

    Parameters
    ----------
    cat : Catalog
        Drones and cells [-].
    sc : Scenarios
        All scenarios [-].
    opts : Options
        Model options [-].
    block_designs : int
        Designs per block (rounded down to whole scenarios, at least one) [-].

    Returns
    -------
    dict
        ``designs`` and ``feasible`` counts [-]; ``scenario``, ``drone``, ``cell`` indices of
        the front designs (scenario indices into ``sc``), ``tjt`` [s] and ``cost`` [USD] [-].
    """
    per = cat.designs_per_scenario
    step = max(1, block_designs // max(per, 1))
    tjt_buf = np.empty(step * per)
    feas_buf = np.empty(step * per, dtype=bool)
    parts, n_feasible = [], 0
    for first in range(0, len(sc), step):
        res = evaluate(cat, sc.block(first, min(first + step, len(sc))), opts, tjt_buf, feas_buf)
        n_feasible += int(np.count_nonzero(res["feasible"]))
        s, d, c = front_designs(res)
        parts.append((s + first, d, c, res["tjt"][s, d, c], res["cost"][s, d]))
    cat_ = [np.concatenate([p[i] for p in parts]) if parts else np.empty(0) for i in range(5)]
    return {"designs": len(sc) * per, "feasible": n_feasible, "scenario": cat_[0], "drone": cat_[1],
            "cell": cat_[2], "tjt": cat_[3], "cost": cat_[4]}
