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

The ``binding`` column names what fixes the chosen battery mass: ``stock`` (no resizing),
``interior`` (dE_A2G/dm_b = 0), ``max-tjt``, ``budget``, ``mtow``, ``min-energy`` (the hop just
closes or E_A2G = min_e_a2g), ``battery-min``, ``battery-max`` (the user's range).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from optim.model import chain
from optim.model import node
from optim.errors import InputError

OBJECTIVES = ("energy", "tjt", "cost")
#: Designs evaluated per n beyond which the search refuses (memory guard) [-].
MAX_DESIGNS = 50_000_000
#: Absolute tolerance on energies when checking that a hop closes [J].
ENERGY_TOLERANCE = 1e-9

#: Columns of the design table returned by :func:`evaluate` (units in the names).
DESIGN_COLUMNS = {
    "drone_id": "[-] catalog id (-1 for rotorcraft entries)",
    "drone": "[-] model",
    "model_kind": "[-] datasheet | rotor",
    "cell_id": "[-] solar cell id",
    "panel_area_cm2": "[cm2] panel area",
    "hops": "[-] number of drones n",
    "hop_length_km": "[km] D / n",
    "hop_limit": "[-] flight | radio: which bound sets the smallest hop count of this drone, cell and panel",
    "battery_mass_kg": "[kg] chosen battery mass",
    "battery_ratio": "[-] battery mass over the stock battery (NaN for rotor entries)",
    "battery_energy_Wh": "[Wh] E_b of the chosen battery",
    "total_mass_kg": "[kg] take-off mass (NaN where the datasheet mass is unknown and not needed)",
    "mass_margin_kg": "[kg] MTOW minus take-off mass (NaN where MTOW unknown)",
    "charge_time_h": "[h] t_c = E_b / P_panel",
    "tjt_h": "[h] total journey time D/V + (n-1) t_c",
    "cost_usd": "[USD] chain cost (NaN where the price is unknown)",
    "e_a2g_J": "[J] energy left for communication per node",
    "feasible": "[-] every constraint met",
    "binding": "[-] what fixes the battery mass (see the module docstring)",
    "status": "[-] ok | infeasible",
    "reason": "[-] the violated constraint ('' when feasible)",
}


@dataclass(frozen=True)
class Scenario:
    """One design question. SI units; see :func:`evaluate`.

    Attributes
    ----------
    distance : float
        Chain length D [m].
    payload : float
        Payload per node [kg].
    max_tjt : float or None
        Time limit [s].
    budget : float or None
        Cost limit [USD].
    min_e_a2g : float
        Least energy left for communication per node [J] (0: the hop must close).
    objective : str
        ``energy`` (maximise E_A2G), ``tjt`` or ``cost`` (minimise).
    resize : tuple of float or None
        Battery mass range as fractions (lo, hi) of the stock battery; None keeps the stock battery.
    max_hops : int or None
        Upper bound on n [-].
    panel_areas : tuple of float
        Panel areas to enumerate [m^2] (default the paper's 100 cm^2).
    panel_tiles : tuple of int or None
        Alternatively numbers of cells per panel [-] (area = tiles x cell area).
    exponent : float
        Mass exponent alpha of the datasheet model [-].
    profile : str
        ``chain-hop`` or ``round-trip``.
    height : float
        Climb height H [m].
    climb_speed : float
        Vertical speed V_v [m/s].
    acceleration : float
        Vertical acceleration of the rotor model [m/s^2].
    reserve : float
        Battery fraction kept in reserve [-].
    charging_system_cost : float
        Charging system per node [USD].
    battery_cost_per_Wh : float
        Battery cost [USD/Wh] (0: the battery comes with the drone).
    panel_areal_density : float
        Panel mass per area where the cell catalog gives none [kg/m^2] (0: no source gives one
        for the bundled cells, so the panel mass is not counted, as in the papers).
    panel_price_per_area : float
        Panel price per area where the cell catalog gives none [USD/m^2] (0, as above).
    energy_density : float
        Battery specific energy used to estimate an unknown stock battery mass and for rotor
        entries [J/kg] (150 Wh/kg, [2]).
    dc_efficiency : float
        DC-DC efficiency of rotor entries [-].
    rotor_speed : float
        Cruise speed of rotor entries [m/s] (25 m/s, [2]).
    irradiance_ratio : float
        Irradiance over the 1000 W/m^2 reference [-] (1: the paper's endless sunshine).
    hops_rule : str
        ``ceil`` or ``paper`` for the smallest hop count (see :mod:`optim.model.chain`).
    sun : str
        ``constant`` (the paper's endless sunshine at ``irradiance_ratio`` x 1000 W/m^2) or
        ``clear-sky`` (pvlib clear sky at ``site`` from ``start``; charging pauses at night).
    site : tuple or None
        (latitude [deg], longitude [deg], altitude [m]) for ``clear-sky``.
    start : str or None
        ISO-8601 time the first drone leaves the base station, for ``clear-sky``.
    charge_efficiency : float
        Fraction of the panel power stored in the battery [-].
    radio_range : float or None
        Longest hop the radio link closes [m] (None: flight range only, as in the papers).
    """

    distance: float = 100e3
    payload: float = 0.0
    max_tjt: float | None = None
    budget: float | None = None
    min_e_a2g: float = 0.0
    objective: str = "energy"
    resize: tuple | None = None
    max_hops: int | None = None
    panel_areas: tuple = (chain.PAPER_PANEL_AREA,)
    panel_tiles: tuple | None = None
    exponent: float = 1.0
    profile: str = "chain-hop"
    height: float = 0.0
    climb_speed: float = 4.0
    acceleration: float = 2.0
    reserve: float = 0.0
    charging_system_cost: float = chain.PAPER_CHARGING_SYSTEM_COST
    battery_cost_per_Wh: float = 0.0
    panel_areal_density: float = 0.0
    panel_price_per_area: float = 0.0
    energy_density: float = 150.0 * 3600.0
    dc_efficiency: float = 0.9
    rotor_speed: float = 25.0
    irradiance_ratio: float = 1.0
    hops_rule: str = "ceil"
    sun: str = "constant"
    site: tuple | None = None
    start: str | None = None
    charge_efficiency: float = 1.0
    radio_range: float | None = None

    def check(self):
        """Raise :class:`InputError` for values out of range; return self."""
        def pos(name, v, zero=False):
            if v is None or not np.isfinite(v) or (v < 0 if zero else v <= 0):
                raise InputError(f"{name}: got {v}; allowed: a finite number {'>=' if zero else '>'} 0")
        pos("--distance", self.distance)
        pos("--payload", self.payload, zero=True)
        if self.max_tjt is not None:
            pos("--max-tjt", self.max_tjt)
        if self.budget is not None:
            pos("--budget", self.budget)
        if not np.isfinite(self.min_e_a2g) or self.min_e_a2g < 0:
            raise InputError(f"--min-energy: got {self.min_e_a2g}; allowed: a finite number >= 0")
        if self.objective not in OBJECTIVES:
            raise InputError(f"--objective '{self.objective}': allowed: {'|'.join(OBJECTIVES)}")
        if self.resize is not None:
            lo, hi = self.resize
            if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo <= hi and hi > 0):
                raise InputError(f"--resize-battery {lo}:{hi}: allowed LO:HI with 0 <= LO <= HI, HI > 0")
        if self.max_hops is not None and int(self.max_hops) < 1:
            raise InputError(f"--max-hops {self.max_hops}: allowed: an integer >= 1")
        if self.exponent not in node.EXPONENTS:
            raise InputError(f"--exponent {self.exponent}: allowed: 1 or 1.5")
        node.profile_legs(self.profile)
        pos("--height", self.height, zero=True)
        pos("--climb-speed", self.climb_speed)
        if not 0 <= self.reserve < 1:
            raise InputError(f"--reserve {self.reserve}: allowed: 0 <= reserve < 1")
        for name, v in (("--charging-cost", self.charging_system_cost), ("--battery-cost", self.battery_cost_per_Wh),
                        ("panel areal density", self.panel_areal_density), ("panel price", self.panel_price_per_area)):
            pos(name, v, zero=True)
        areas = self.panel_tiles if self.panel_tiles is not None else self.panel_areas
        if len(areas) == 0 or any(not np.isfinite(a) or a <= 0 for a in areas):
            raise InputError("--panel-area/--panel-tiles: allowed: one or more values > 0")
        if self.hops_rule not in chain.HOP_RULES:
            raise InputError(f"--hops '{self.hops_rule}': allowed: ceil|paper")
        if self.sun not in ("constant", "clear-sky"):
            raise InputError(f"--sun '{self.sun}': allowed: constant|clear-sky")
        if self.sun == "clear-sky" and (self.site is None or self.start is None):
            raise InputError("--sun clear-sky: needs --site LAT,LON[,ALT] and --start ISO-DATETIME")
        if self.radio_range is not None:
            pos("--radio-range-km", self.radio_range)
        if not 0 < self.charge_efficiency <= 1:
            raise InputError(f"--charge-efficiency {self.charge_efficiency}: allowed: 0 < value <= 1")
        return self


@dataclass
class SearchResult:
    """Outcome of :func:`search`.

    Attributes
    ----------
    designs : pandas.DataFrame
        Every evaluated design (:data:`DESIGN_COLUMNS`).
    best : pandas.DataFrame
        The feasible designs ordered by the objective (best first).
    skipped : pandas.DataFrame
        Catalog drones left out, with the reason (columns drone_id, drone, reason).
    scenario : Scenario
        The question asked.
    """

    designs: object
    best: object
    skipped: object
    scenario: Scenario
    notes: list = field(default_factory=list)


# ------------------------------------------------------------------------------------------
# nodes: one row per candidate airframe
# ------------------------------------------------------------------------------------------
def node_table(drones, scenario, rotorcraft=None):
    """Per-candidate parameters of the node model, and the drones skipped with their reason.

    Parameters
    ----------
    drones : pandas.DataFrame
        Drone catalog (SI).
    scenario : Scenario
        The question (payload, height, resizing decide which data are needed).
    rotorcraft : dict, optional
        Entries of :func:`optim.model.propulsion.load_rotorcraft` to add as ``rotor`` nodes.

    Returns
    -------
    tuple
        (nodes: dict of numpy arrays, skipped: pandas.DataFrame)
    """
    import pandas as pd

    needs_mass = (scenario.payload > 0 or scenario.resize is not None or scenario.height > 0
                  or scenario.panel_areal_density > 0)
    skipped, keep = [], []
    for i, row in enumerate(drones.itertuples(index=False)):
        if not np.isfinite(row.speed):
            skipped.append((row.drone_id, row.model, "max speed not given: range unknown"))
        elif needs_mass and not np.isfinite(row.mass):
            skipped.append((row.drone_id, row.model, "mass unknown: needed with a payload, a climb, panel mass "
                                                     "or battery resizing"))
        else:
            keep.append(i)
    d = drones.iloc[keep]
    e0 = d["battery_energy"].to_numpy(float)
    stock_mass = np.where(np.isfinite(d["battery_mass"].to_numpy(float)), d["battery_mass"].to_numpy(float),
                          e0 / scenario.energy_density)
    mref = d["mass"].to_numpy(float)
    bad = np.isfinite(mref) & (stock_mass >= mref)
    for j in np.flatnonzero(bad):
        skipped.append((int(d["drone_id"].iloc[j]), d["model"].iloc[j],
                        "estimated stock battery not lighter than the drone: energy density too low"))
    ok = ~bad
    d, e0, stock_mass, mref = d[ok], e0[ok], stock_mass[ok], mref[ok]
    nodes = {
        "drone_id": d["drone_id"].to_numpy(np.int64),
        "drone": d["model"].to_numpy(object),
        "kind": np.zeros(len(d), dtype=np.int8),  # 0 datasheet, 1 rotor
        "speed": d["speed"].to_numpy(float),
        "stock_energy": e0,
        "stock_battery_mass": stock_mass,
        "reference_mass": np.where(np.isfinite(mref), mref, 1.0),  # unused when mass not needed
        "mass_known": np.isfinite(mref),
        "reference_power": e0 / d["flight_time"].to_numpy(float),
        "price": d["price_usd"].to_numpy(float),
        "mtow": d["max_takeoff_mass"].to_numpy(float),
        "max_payload": d["max_payload"].to_numpy(float),
        "battery_lo": stock_mass * (1.0 if scenario.resize is None else scenario.resize[0]),
        "battery_hi": stock_mass * (1.0 if scenario.resize is None else scenario.resize[1]),
        "rotor": [None] * len(d),
    }
    if rotorcraft:
        extra = list(rotorcraft.values())
        hi = np.array([r.max_battery_mass if np.isfinite(r.max_battery_mass) else 20.0 for r in extra])
        add = {
            "drone_id": np.full(len(extra), -1, dtype=np.int64),
            "drone": np.array([r.model for r in extra], dtype=object),
            "kind": np.ones(len(extra), dtype=np.int8),
            "speed": np.full(len(extra), scenario.rotor_speed),
            "stock_energy": np.full(len(extra), np.nan),
            "stock_battery_mass": np.full(len(extra), np.nan),
            "reference_mass": np.array([r.airframe_mass for r in extra]),
            "mass_known": np.ones(len(extra), dtype=bool),
            "reference_power": np.full(len(extra), np.nan),
            "price": np.full(len(extra), np.nan),
            "mtow": np.full(len(extra), np.nan),
            "max_payload": np.full(len(extra), np.nan),
            "battery_lo": np.zeros(len(extra)),
            "battery_hi": hi,
            "rotor": [r.rotor for r in extra],
        }
        nodes = {k: (np.concatenate([v, add[k]]) if k != "rotor" else v + add[k]) for k, v in nodes.items()}
    return nodes, pd.DataFrame(skipped, columns=["drone_id", "drone", "reason"])


# ------------------------------------------------------------------------------------------
# energy of a design as a function of battery mass
# ------------------------------------------------------------------------------------------
class _Energy:
    """E_A2G(m_b) and dE_A2G/dm_b for a flat set of designs (datasheet and rotor mixed)."""

    def __init__(self, p, scenario):
        self.p, self.s = p, scenario
        self.legs = node.profile_legs(scenario.profile)
        self.rotor_idx = np.flatnonzero(p["kind"] == 1)

    def battery_energy(self, mb):
        p, s = self.p, self.s
        datasheet = p["stock_energy"] * mb / p["stock_battery_mass"]
        rotor = s.energy_density * s.dc_efficiency * mb
        return np.where(p["kind"] == 0, datasheet, rotor)

    def __call__(self, mb):
        p, s = self.p, self.s
        with np.errstate(invalid="ignore", divide="ignore"):
            e, de = node.datasheet_available_energy(
                mb, stock_battery_mass=p["stock_battery_mass"], stock_energy=p["stock_energy"],
                reference_mass=p["reference_mass"], reference_power=p["reference_power"],
                extra_mass=p["extra_mass"], hop_length=p["hop_length"], speed=p["speed"], height=s.height,
                climb_speed=s.climb_speed, exponent=s.exponent, legs=self.legs, reserve=s.reserve)
        if self.rotor_idx.size:
            e, de = e.copy(), de.copy()
            for rotor_obj, idx in self._rotor_groups():
                er, der = _rotor_energy(mb[idx], p, idx, s, rotor_obj, self.legs)
                e[idx], de[idx] = er, der
        return e, de

    def _rotor_groups(self):
        groups = {}
        for i in self.rotor_idx:
            groups.setdefault(id(self.p["rotor"][i]), (self.p["rotor"][i], []))[1].append(i)
        return [(r, np.asarray(ix)) for r, ix in groups.values()]


def _rotor_energy(mb, p, idx, s, rotor, legs):
    """E_A2G of a rotor node over one hop (one way) or a round trip ([2] Eqs. 1, 6-8)."""
    from optim.model import energy

    m0 = p["reference_mass"][idx] + p["extra_mass"][idx]
    m = m0 + mb
    g = energy.GRAVITY
    eh, deh, _ = energy._horizontal_leg_terms(m, p["hop_length"][idx], p["speed"][idx], rotor, g)
    if s.height > 0:
        ev, dev, _ = energy._vertical_stage_terms(m, s.height, s.climb_speed, s.acceleration, rotor, g)
    else:
        ev = dev = 0.0
    rate = s.energy_density * s.dc_efficiency * (1.0 - s.reserve)
    return rate * mb - legs * (ev + eh), rate - legs * (dev + deh)


class _SunTJT:
    """TJT under a real sun: the lead's schedule of n flights and n-1 full recharges.

    Eq. (3) of [1] is this schedule under a constant sun; here each recharge of E_b(m_b) ends
    when the panel has gathered that energy from the clear-sky profile (charging pauses at
    night), see :func:`optim.model.solar.charge_end_time`.
    """

    def __init__(self, p, n, scenario, em):
        from optim.model import solar

        lat, lon, *alt = scenario.site
        site = solar.Site(latitude=lat, longitude=lon, altitude=alt[0] if alt else 0.0)
        self.irradiance = solar.ClearSkyIrradiance(site, scenario.start)
        self.profile = solar.PowerProfile(self.irradiance, p["charging_power"] / p["panel_area"]
                                          / scenario.irradiance_ratio, p["panel_area"], scenario.charge_efficiency)
        self.p, self.n, self.em, self.D = p, np.asarray(n, dtype=float), em, scenario.distance

    def __call__(self, mb, rows=None):
        """Real-sun TJT [s] at battery masses ``mb`` (of the designs ``rows``, default all)."""
        from optim.model import solar

        rows = np.arange(len(self.n)) if rows is None else np.asarray(rows)
        out = np.full(len(self.n), np.nan)
        if rows.size == 0:
            return out
        n = self.n[rows]
        e_b = self.em.battery_energy(np.broadcast_to(mb, (len(self.n),)))[rows]
        profile = solar.PowerProfile.__new__(solar.PowerProfile)
        profile.irradiance, profile.scale = self.irradiance, self.profile.scale[rows]
        flight = self.D / n / self.p["speed"][rows]
        t = np.zeros(len(n))
        for k in range(1, int(n.max()) + 1):
            t = t + np.where(k <= n, flight, 0.0)
            charging = k < n
            if charging.any():
                t = solar.charge_end_time(np.where(charging, e_b, 0.0), t, profile)
        out[rows] = t
        return out


def _bisect(fun, lo, hi, iterations=80):
    """Vectorised bisection for the sign change of ``fun`` (positive at lo, negative at hi)."""
    lo, hi = lo.copy(), hi.copy()
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        positive = fun(mid) > 0
        lo = np.where(positive, mid, lo)
        hi = np.where(positive, hi, mid)
        if np.all(hi - lo <= 1e-13 * np.maximum(1.0, np.abs(hi))):
            break
    return 0.5 * (lo + hi)


# ------------------------------------------------------------------------------------------
# the search
# ------------------------------------------------------------------------------------------
def _designs(nodes, cells, scenario):
    """Expand nodes x cells x panel areas (the hop count is added later)."""
    n_nodes, n_cells = len(nodes["drone_id"]), len(cells)
    if scenario.panel_tiles is not None:
        tiles = np.asarray(scenario.panel_tiles, dtype=float)
        area = cells["cell_area"].to_numpy(float)[:, None] * tiles[None, :]  # (cells, k)
    else:
        area = np.broadcast_to(np.asarray(scenario.panel_areas, dtype=float)[None, :],
                               (n_cells, len(scenario.panel_areas)))
    k = area.shape[1]
    ni, ci, ai = np.meshgrid(np.arange(n_nodes), np.arange(n_cells), np.arange(k), indexing="ij")
    ni, ci, ai = ni.ravel(), ci.ravel(), ai.ravel()
    p = {key: (np.asarray(v)[ni] if key != "rotor" else [v[i] for i in ni]) for key, v in nodes.items()}
    cell_density = cells["areal_density"].to_numpy(float)
    cell_price = cells["price_per_area"].to_numpy(float)
    p["cell_id"] = cells["cell_id"].to_numpy(np.int64)[ci]
    p["panel_area"] = area[ci, ai]
    p["charging_power"] = chain.panel_power(cells["power_per_area"].to_numpy(float)[ci], p["panel_area"],
                                            scenario.irradiance_ratio)
    density = np.where(np.isfinite(cell_density), cell_density, scenario.panel_areal_density)[ci]
    price = np.where(np.isfinite(cell_price), cell_price, scenario.panel_price_per_area)[ci]
    p["extra_mass"] = scenario.payload + density * p["panel_area"]
    p["node_cost"] = p["price"] + scenario.charging_system_cost + price * p["panel_area"]
    return p


def _hop_range(p, scenario, energy_model):
    """Smallest and largest hop count worth evaluating per design row."""
    D = scenario.distance
    # longest flyable hop: datasheet model at the best battery of the range, with alpha = 1
    # closed form; otherwise found by bisection on the hop length.
    probe = dict(p)
    lo, hi = p["battery_lo"], p["battery_hi"]

    def margin(hop_length):
        q = dict(probe, hop_length=hop_length)
        em = _Energy(q, scenario)
        best = np.maximum(em(lo)[0], em(hi)[0])
        if scenario.exponent != 1.0 or em.rotor_idx.size:
            mid = _argmax(em, lo, hi)
            best = np.maximum(best, em(mid)[0])
        return best - scenario.min_e_a2g

    small = np.full(len(lo), 1e-3)
    big = np.full(len(lo), D)
    ok_small = margin(small) >= -ENERGY_TOLERANCE
    ok_big = margin(big) >= -ENERGY_TOLERANCE
    longest = np.where(ok_big, D, _bisect(margin, small, big, 100))
    n_min = np.where(ok_big, 1.0, chain.hop_count(D, longest, scenario.hops_rule))
    n_min = np.where(ok_small, n_min, np.inf)  # cannot close even a 1 m hop
    p["hop_limit"] = np.full(len(lo), "flight", dtype=object)
    if scenario.radio_range is not None:
        n_radio = chain.hop_count(D, scenario.radio_range, "ceil")
        radio_binds = np.isfinite(n_min) & (n_radio > n_min)
        p["hop_limit"][radio_binds] = "radio"
        n_min = np.where(np.isfinite(n_min), np.maximum(n_min, n_radio), n_min)
    # upper bound from the limits (battery at its lightest, which is the cheapest and fastest)
    e_lo = energy_model.battery_energy(lo)
    speed = p["speed"]
    n_max = np.full(len(lo), np.inf)
    if scenario.max_hops is not None:
        n_max = np.minimum(n_max, scenario.max_hops)
    if scenario.max_tjt is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            slack = scenario.max_tjt - D / speed
            n_t = np.where(e_lo > 0, 1.0 + np.floor(slack * p["charging_power"] / e_lo * (1 + 1e-12)), np.inf)
        n_max = np.minimum(n_max, np.where(slack < 0, 0.0, n_t))
    if scenario.budget is not None:
        c_lo = p["node_cost"] + scenario.battery_cost_per_Wh * e_lo / 3600.0
        with np.errstate(invalid="ignore"):
            n_max = np.minimum(n_max, np.where(np.isfinite(c_lo), np.floor(scenario.budget / c_lo * (1 + 1e-12)), 0.0))
    return n_min, n_max


def _argmax(em, lo, hi):
    """Maximiser of the concave E_A2G on [lo, hi] (vectorised)."""
    de_lo = em(lo)[1]
    de_hi = em(hi)[1]
    inner = (de_lo > 0) & (de_hi < 0)
    x = np.where(de_lo <= 0, lo, hi)
    if inner.any():
        mid = _bisect(lambda m: np.where(inner, em(m)[1], -1.0), np.where(inner, lo, 0.0), np.where(inner, hi, 1.0))
        x = np.where(inner, mid, x)
    return x


def evaluate(drones, cells, scenario, rotorcraft=None, *, n_limit_for_unbounded=None):
    """Evaluate every discrete design with its optimal battery mass.

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs (SI).
    scenario : Scenario
        The design question.
    rotorcraft : dict, optional
        Rotor entries to include (e.g. ``{"reference-uav": optim.model.propulsion.reference_uav()}``).

    Returns
    -------
    SearchResult
        All evaluated designs, the feasible ones ranked, the skipped drones.
    """
    import pandas as pd

    scenario.check()
    if (scenario.objective == "energy" and scenario.max_tjt is None and scenario.budget is None
            and scenario.max_hops is None):
        raise InputError("--objective energy: unbounded in the number of drones (shorter hops always leave more "
                         "energy); give --max-tjt, --budget or --max-hops")
    nodes, skipped = node_table(drones, scenario, rotorcraft)
    notes = []
    if len(nodes["drone_id"]) == 0:
        return SearchResult(pd.DataFrame(columns=list(DESIGN_COLUMNS)), pd.DataFrame(columns=list(DESIGN_COLUMNS)),
                            skipped, scenario, ["no drone has the data this question needs"])
    p = _designs(nodes, cells, scenario)
    p["hop_length"] = np.full(len(p["drone_id"]), scenario.distance)
    em = _Energy(p, scenario)
    n_min, n_max = _hop_range(p, scenario, em)

    if np.isinf(n_max).any():
        # beyond the best design found at the smallest n, no larger n can be better: TJT and cost
        # grow at least linearly in n, and E_A2G <= E_b <= (max_tjt - D/V) P_panel / (n - 1)
        first = np.where(np.isfinite(n_min), n_min, 1.0)
        probe = _solve(p, scenario, first)
        e_lo = em.battery_energy(p["battery_lo"])
        key = {"tjt": probe["tjt"], "cost": probe["cost"], "energy": -probe["e_a2g"]}[scenario.objective]
        good = probe["feasible"] & np.isfinite(key)
        incumbent = key[good].min() if good.any() else np.nan
        with np.errstate(divide="ignore", invalid="ignore"):
            if scenario.objective == "energy":
                if scenario.max_tjt is None or not incumbent < 0:
                    raise InputError("--objective energy: unbounded in the number of drones with this battery "
                                     "range; give --max-hops")
                bound = 1.0 + np.floor((scenario.max_tjt - scenario.distance / p["speed"]) * p["charging_power"]
                                       / -incumbent * (1 + 1e-12))
            elif scenario.objective == "tjt":
                bound = 1.0 + np.floor((incumbent - scenario.distance / p["speed"]) * p["charging_power"] / e_lo
                                       * (1 + 1e-12))
            else:
                bound = np.floor(incumbent / (p["node_cost"] + scenario.battery_cost_per_Wh * e_lo / 3600.0)
                                 * (1 + 1e-12))
        if not good.any():
            bound = first  # nothing flies at its smallest n: more hops cannot help the objective's rows
        if np.isinf(bound[np.isinf(n_max)]).any():
            raise InputError(f"--objective {scenario.objective}: the number of drones is unbounded with a battery "
                             "range starting at 0; give --max-hops")
        bound = np.where(np.isnan(bound), first, bound)
        n_max = np.where(np.isinf(n_max), np.maximum(bound, first), n_max)  # every row keeps its smallest n
    n_max = np.where(np.isfinite(n_min), n_max, 0)
    n_min = np.where(np.isfinite(n_min), n_min, 1)
    counts = np.maximum(n_max - n_min + 1, 0).astype(np.int64)
    total = int(counts.sum())
    if total > MAX_DESIGNS:
        raise InputError(f"{total} designs to evaluate: more than {MAX_DESIGNS}; tighten --max-tjt, --budget or "
                         "--max-hops")
    row = np.repeat(np.arange(len(counts)), counts)
    offsets = np.concatenate([[0], np.cumsum(counts)[:-1]])
    n = n_min[row] + (np.arange(total) - offsets[row])
    q = {key: (np.asarray(v)[row] if key != "rotor" else [v[i] for i in row]) for key, v in p.items()}
    sol = _solve(q, scenario, n)
    designs = _frame(q, sol, n, scenario)
    best = rank(designs, scenario.objective)
    return SearchResult(designs, best, skipped, scenario, notes)


def _solve(p, scenario, n):
    """Optimal battery mass of every design (flat arrays); returns a dict of arrays."""
    p = dict(p)
    D = scenario.distance
    n = np.asarray(n, dtype=float)
    p["hop_length"] = D / n
    em = _Energy(p, scenario)
    lo0, hi0 = p["battery_lo"].astype(float), p["battery_hi"].astype(float)
    e_per_kg = em.battery_energy(np.ones_like(lo0))  # E_b is linear in m_b
    upper = hi0.copy()
    upper_name = np.full(len(n), "battery-max" if scenario.resize is not None else "stock", dtype=object)
    upper_name[p["kind"] == 1] = "battery-max"

    def tighten(bound, name):
        nonlocal upper
        better = bound < upper
        upper = np.where(better, bound, upper)
        upper_name[better] = name

    with np.errstate(divide="ignore", invalid="ignore"):
        if scenario.max_tjt is not None:
            slack = scenario.max_tjt - D / p["speed"]
            m_t = np.where(n > 1, slack * p["charging_power"] / ((n - 1) * e_per_kg), np.where(slack >= 0, np.inf, -np.inf))
            tighten(m_t * (1 + 1e-12), "max-tjt")
        if scenario.budget is not None:
            c_kg = scenario.battery_cost_per_Wh * e_per_kg / 3600.0
            room = scenario.budget / n - p["node_cost"]
            m_c = np.where(c_kg > 0, room / c_kg, np.where(room >= -1e-9, np.inf, -np.inf))
            m_c = np.where(np.isnan(room), -np.inf, m_c)  # unknown price: budget cannot be met
            tighten(m_c * (1 + 1e-12), "budget")
        base_mass = np.where(p["kind"] == 1, p["reference_mass"] + p["extra_mass"],
                             p["reference_mass"] + p["extra_mass"] - p["stock_battery_mass"])
        m_w = np.where(np.isfinite(p["mtow"]), p["mtow"] - base_mass, np.inf)
        tighten(m_w, "mtow")
    lower = lo0
    lower_name = np.full(len(n), "battery-min" if scenario.resize is not None else "stock", dtype=object)
    lower_name[p["kind"] == 1] = "battery-min"
    # for the stock battery, lower == upper; keep within float noise
    box_ok = lower <= upper + 1e-12 * np.maximum(1.0, np.abs(upper))
    hi = np.where(box_ok, np.minimum(np.maximum(upper, lower), hi0), lower)
    lo = lower

    # concave E_A2G on [lo, hi]: maximiser, then the interval where E_A2G >= min_e_a2g
    x_star = _argmax(em, lo, hi)
    e_star = em(x_star)[0]
    target = scenario.min_e_a2g
    tol = ENERGY_TOLERANCE * np.maximum(1.0, np.abs(em.battery_energy(np.maximum(hi, 1e-12))))
    energy_ok = e_star >= target - tol
    e_lo = em(lo)[0]
    a = np.where(e_lo >= target - tol, lo, np.nan)
    need_root = energy_ok & np.isnan(a)
    if need_root.any():
        f = lambda m: em(m)[0] - target  # noqa: E731
        root = _bisect(lambda m: -f(m), np.where(need_root, lo, 0.0), np.where(need_root, x_star, 1.0))
        a = np.where(need_root, root, a)
    span = 1e-12 * np.maximum(1.0, hi)
    if scenario.objective == "energy":
        mb = x_star
        at_hi = x_star >= hi - span
        at_lo = x_star <= lo + span
        binding = np.where(at_hi & ~at_lo, upper_name, np.where(at_lo & ~at_hi, lower_name, "interior"))
        binding = np.where(at_hi & at_lo, np.where(upper < hi0, upper_name, lower_name), binding)
    else:
        mb = np.where(np.isnan(a), lo, a)
        binding = np.where(~np.isnan(a) & (a > lo + span), "min-energy", lower_name)
    if scenario.resize is None:
        binding = np.where(p["kind"] == 0, "stock", binding)
    real_sun_late = np.zeros(len(n), dtype=bool)
    if scenario.sun == "clear-sky":
        sun = _SunTJT(p, n, scenario, em)
        if scenario.max_tjt is not None:
            # the real-sun TJT grows with the battery energy: lower the battery to meet the limit
            late = sun(mb) > scenario.max_tjt
            if scenario.objective == "energy":
                floor_mb = np.where(np.isnan(a), lo, a)
                can = late & (sun(floor_mb, np.flatnonzero(late)) <= scenario.max_tjt)
                if can.any():
                    rows = np.flatnonzero(can)
                    fixed = _bisect(lambda m: np.where(can, scenario.max_tjt - sun(m, rows), -1.0),
                                    np.where(can, floor_mb, 0.0), np.where(can, mb, 1.0), 60)
                    mb = np.where(can, fixed, mb)
                    binding = np.where(can, "max-tjt", binding)
                late = late & ~can
            real_sun_late = late
    e, _ = em(mb)
    e_b = em.battery_energy(mb)
    t_c = e_b / p["charging_power"]
    tjt = chain.total_journey_time(D, p["speed"], n, t_c)
    if scenario.sun == "clear-sky":
        tjt = sun(mb)
        t_c = np.full(len(n), np.nan)  # no single charge time under a real sun
    cost = n * (p["node_cost"] + scenario.battery_cost_per_Wh * e_b / 3600.0)

    reason = np.full(len(n), "", dtype=object)
    over_lift = np.isfinite(p["max_payload"]) & (scenario.payload > p["max_payload"])
    checks = [
        (over_lift, "payload above the lift limit"),
        (~box_ok & (upper_name == "mtow"), "take-off mass above MTOW"),
        (~box_ok & (upper_name == "budget"), "cost above --budget"),
        (~box_ok & (upper_name == "max-tjt"), "TJT above --max-tjt"),
        (real_sun_late, "TJT under the real sun above --max-tjt"),
        (~energy_ok & (target > 0), "E_A2G below --min-energy"),
        (~energy_ok & (target <= 0), "hop too long: the battery cannot fly it"),
    ]
    unknown_price = ~np.isfinite(p["price"]) & (scenario.budget is not None)
    checks.insert(2, (unknown_price & ~box_ok, "price unknown: --budget cannot be checked"))
    for mask, text in checks:
        reason = np.where((reason == "") & mask, text, reason)
    feasible = reason == ""
    mass = np.where(p["kind"] == 1, p["reference_mass"] + p["extra_mass"] + mb,
                    p["reference_mass"] + p["extra_mass"] + mb - p["stock_battery_mass"])
    mass = np.where(p["mass_known"], mass, np.nan)
    return {"battery_mass": mb, "e_a2g": e, "battery_energy": e_b, "charge_time": t_c, "tjt": tjt, "cost": cost,
            "feasible": feasible, "binding": np.where(feasible, binding, ""), "reason": reason, "mass": mass}


def _frame(p, sol, n, scenario):
    import pandas as pd

    stock = p["stock_battery_mass"]
    return pd.DataFrame({
        "drone_id": p["drone_id"],
        "drone": pd.array(np.asarray(p["drone"], dtype=object), dtype="str"),
        "model_kind": np.where(p["kind"] == 1, "rotor", "datasheet"),
        "cell_id": p["cell_id"],
        "panel_area_cm2": p["panel_area"] * 1e4,
        "hops": n.astype(np.int64),
        "hop_length_km": scenario.distance / n / 1e3,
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
        "status": np.where(sol["feasible"], "ok", "infeasible"),
        "reason": sol["reason"],
    })


def rank(designs, objective):
    """Feasible designs ordered by the objective (ties: TJT, cost, -E_A2G, drone id, cell, area, n).

    Parameters
    ----------
    designs : pandas.DataFrame
        Output of :func:`evaluate` (:data:`DESIGN_COLUMNS`).
    objective : {"energy", "tjt", "cost"}
        Ranking objective.

    Returns
    -------
    pandas.DataFrame
        The feasible rows, best first, with a ``rank`` column.
    """
    ok = designs[designs["feasible"]]
    keys = {
        "energy": [-ok["e_a2g_J"], ok["tjt_h"], ok["cost_usd"].fillna(np.inf)],
        "tjt": [ok["tjt_h"], ok["cost_usd"].fillna(np.inf), -ok["e_a2g_J"]],
        "cost": [ok["cost_usd"].fillna(np.inf), ok["tjt_h"], -ok["e_a2g_J"]],
    }[objective]
    if objective == "cost":
        ok = ok[ok["cost_usd"].notna()]
        keys = [k.loc[ok.index] for k in keys]
    tie = [ok["drone_id"], ok["cell_id"], ok["panel_area_cm2"], ok["hops"]]
    order = np.lexsort([np.asarray(k, dtype=float) for k in (tie[::-1] + keys[::-1])])
    out = ok.iloc[order].reset_index(drop=True)
    out.insert(0, "rank", np.arange(1, len(out) + 1))
    return out


def search(drones, cells, scenario, rotorcraft=None):
    """Alias of :func:`evaluate` (the designs, the ranked feasible ones and the skipped drones)."""
    return evaluate(drones, cells, scenario, rotorcraft)


def explain_infeasible(drones, cells, scenario, rotorcraft=None):
    """When nothing is feasible: which limit excludes everything and how far it must move.

    Parameters
    ----------
    drones, cells : pandas.DataFrame
        Catalogs.
    scenario : Scenario
        The infeasible question.
    rotorcraft : dict, optional
        Rotor entries.

    Returns
    -------
    list of str
        One sentence per limit that, removed alone, makes some design feasible, with the value it
        would have to take.
    """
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
        try:
            res = evaluate(drones, cells, relaxed, rotorcraft)
        except InputError:
            continue
        if len(res.best) == 0:
            continue
        top = res.best.iloc[0]
        if name == "max_tjt":
            out.append(f"--max-tjt excludes everything: it would have to be at least {top['tjt_h']:.2f} h "
                       f"({top['drone']}, {int(top['hops'])} drones)")
        elif name == "budget":
            out.append(f"--budget excludes everything: it would have to be at least {top['cost_usd']:.0f} USD "
                       f"({top['drone']}, {int(top['hops'])} drones)")
        else:
            out.append(f"--min-energy excludes everything: the most any design leaves is {top['e_a2g_J'] / 1e3:.3f} kJ "
                       f"({top['drone']})")
    if not out:
        out.append("no single limit explains it: no design is feasible even with one limit removed")
    return out


# ------------------------------------------------------------------------------------------
# the simulated TJT (discrete-event simulation of the Fig. 2 protocol)
# ------------------------------------------------------------------------------------------
def _power_profile(cells, cell_id, area, scenario):
    from optim.model import solar

    cell = cells[cells["cell_id"] == cell_id].iloc[0]
    if scenario.sun == "clear-sky":
        lat, lon, alt = scenario.site
        irradiance = solar.ClearSkyIrradiance(solar.Site(lat, lon, alt), scenario.start)
    else:
        irradiance = solar.ConstantIrradiance(1000.0 * scenario.irradiance_ratio)
    return solar.PowerProfile(irradiance, cell["power_per_area"], area, scenario.charge_efficiency)


def simulated_makespan(row, drones, cells, scenario, airborne):
    """Makespan of the Fig. 2 protocol for one design row, at most ``airborne`` drones in the air.

    The makespan of :func:`simulate_design` [s] (NaN for rotor entries).
    """
    result = simulate_design(row, drones, cells, scenario, airborne)
    return np.nan if result is None else result.makespan


def simulate_design(row, drones, cells, scenario, airborne):
    """The Fig. 2 protocol for one design row, at most ``airborne`` drones in the air.

    The design is simulated (:func:`optim.model.schedule.simulate_chain`) with its battery energy
    E_b, its endurance E_b / P(m) at the datasheet speed (so a hop of D / n uses the node model's
    hop energy) and hops of D / n (the simulator's radio range set to the hop length).

    Parameters
    ----------
    row : namedtuple
        One row of a design table (:data:`DESIGN_COLUMNS`).
    drones, cells : pandas.DataFrame
        Catalogs.
    scenario : Scenario
        The question (sun, distance, exponent).
    airborne : int
        Most drones airborne at once K [-].

    Returns
    -------
    optim.model.schedule.SimulationResult or None
        Schedule and makespan [s]; None for rotor entries, which the simulator does not model [-].
    """
    from optim.model import schedule as simulate

    if row.model_kind != "datasheet":
        return None
    d = drones.set_index("model").loc[row.drone]
    e_b = row.battery_energy_Wh * 3600.0
    ratio = 1.0 if not np.isfinite(row.total_mass_kg) else row.total_mass_kg / d["mass"]
    power = node.calibrated_power(ratio, d["battery_energy"] / d["flight_time"], scenario.exponent)
    profile = _power_profile(cells, row.cell_id, row.panel_area_cm2 * 1e-4, scenario)
    return simulate.simulate_chain(scenario.distance, d["speed"], e_b / power, e_b, profile,
                                   airborne_limit=airborne, radio_range=scenario.distance / row.hops)


def simulated_lower_bound(designs, cells, scenario):
    """A lower bound on the simulated makespan of each design [s].

    The lead drone alone flies D and, between its n flights, recharges at least the energy one
    hop uses, E_hop = (1 - r) E_b - E_A2G; under constant sun that takes E_hop / P_panel each,
    so the makespan is at least D / V + (n - 1) E_hop / P_panel. Under a real sun each recharge
    is integrated over the clear-sky profile from the time the lead lands.
    """
    from optim.model import solar

    n = designs["hops"].to_numpy(float)
    e_hop = (1.0 - scenario.reserve) * designs["battery_energy_Wh"].to_numpy(float) * 3600.0 \
        - designs["e_a2g_J"].to_numpy(float)
    e_hop = np.maximum(e_hop, 0.0)
    hop_time = designs["hop_length_km"].to_numpy(float) * 1e3 / designs["_speed"].to_numpy(float)
    ppa = cells.set_index("cell_id").loc[designs["cell_id"], "power_per_area"].to_numpy(float)
    area = designs["panel_area_cm2"].to_numpy(float) * 1e-4
    if scenario.sun != "clear-sky":
        power = ppa * area * scenario.charge_efficiency * scenario.irradiance_ratio
        return n * hop_time + (n - 1) * e_hop / power
    lat, lon, alt = scenario.site
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(lat, lon, alt), scenario.start), ppa, area,
                                 scenario.charge_efficiency)
    t = np.zeros(len(n))
    for k in range(1, int(n.max()) + 1 if len(n) else 1):
        t = t + np.where(k <= n, hop_time, 0.0)
        charging = k < n
        if charging.any():
            t = solar.charge_end_time(np.where(charging, e_hop, 0.0), t, profile)
    return t


def rank_simulated(best, drones, cells, scenario, airborne, top):
    """The best designs by the simulated makespan of the Fig. 2 protocol.

    Objective ``tjt``: exact top-``top`` by simulated makespan among the feasible designs, found
    by branch and bound on :func:`simulated_lower_bound` (designs are simulated in the order of
    their bound, until the bound of the next one exceeds the ``top``-th best makespan). Other
    objectives: the designs in objective order whose simulated makespan meets ``max_tjt``
    (the battery stays the one chosen under the closed-form limit).

    Parameters
    ----------
    best : pandas.DataFrame
        Feasible designs ranked by :func:`rank`.
    drones, cells : pandas.DataFrame
        Catalogs.
    scenario : Scenario
        The question; profile ``chain-hop`` only.
    airborne : int
        Most drones airborne at once K [-].
    top : int
        Designs to return [-].

    Returns
    -------
    tuple
        (designs with a ``tjt_simulated_h`` column [h], ranked; number of designs simulated [-]).
    """
    if scenario.profile != "chain-hop":
        raise InputError("--tjt simulated: only with --profile chain-hop (the simulator builds a one-way chain)")
    rows = best[best["model_kind"] == "datasheet"].copy()
    speed = drones.set_index("model")["speed"]
    rows["_speed"] = speed.loc[rows["drone"]].to_numpy(float)
    sims = []
    if scenario.objective == "tjt":
        bound = simulated_lower_bound(rows, cells, scenario)
        order = np.argsort(bound, kind="stable")
        kth = np.inf
        for i in order:
            if bound[i] > kth * (1 + 1e-12):
                break
            row = rows.iloc[i]
            makespan = simulated_makespan(row, drones, cells, scenario, airborne)
            sims.append((i, makespan))
            done = sorted(m for _, m in sims)
            if len(done) >= top:
                kth = done[top - 1]
        picked = sorted(sims, key=lambda t: (t[1], t[0]))[:top]
    else:
        picked = []
        for i in range(len(rows)):
            row = rows.iloc[i]
            makespan = simulated_makespan(row, drones, cells, scenario, airborne)
            sims.append((i, makespan))
            if scenario.max_tjt is None or makespan <= scenario.max_tjt * (1 + 1e-12):
                picked.append((i, makespan))
            if len(picked) >= top:
                break
    out = rows.iloc[[i for i, _ in picked]].drop(columns="_speed").copy()
    out["tjt_simulated_h"] = [m / 3600.0 for _, m in picked]
    out["rank"] = np.arange(1, len(out) + 1)
    return out.reset_index(drop=True), len(sims)
