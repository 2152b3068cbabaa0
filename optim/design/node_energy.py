"""The node model of the design search: candidate airframes, E_A2G(m_b) and the real-sun TJT.

:func:`node_table` turns the drone catalog (and rotorcraft entries) into flat arrays;
:class:`Energy` evaluates E_A2G and its derivative for a flat set of designs (datasheet and rotor
models mixed, :mod:`optim.model.node` and :mod:`optim.model.energy`); :class:`SunTJT` is the
lead's schedule under a real sun.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing Available
   Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
   (its DOI is not recorded in the seed text).
"""

from __future__ import annotations

import numpy as np

from optim.model import chain, feasibility, node

def travel_speed(speed, drone_mass, payload, payload_model="speed"):
    """Speed of a datasheet node on its hops with a payload: the speed of the D / v term of Eq. (3).

    The node model of the design search reads a payload as ``rank`` does
    (:func:`optim.model.chain.payload_flight`, the one implementation):

    ``speed`` (default; reproduces Tables 6-7 of [1])
        The node flies at v_0 m_d / (m_d + m_p); its power is P(m) m_d / (m_d + m_p), so at the
        stock battery its flight time stays the datasheet t_f, and the energy per metre, hence
        E_A2G and the hop count, is that of the ``time`` reading.
    ``time``
        The node flies at the datasheet speed v_0 with power P(m): at the stock battery its
        flight time is t_f m_d / (m_d + m_p) (alpha = 1).

    Both readings give the same flight range v t_f (Eq. 7 of [1]), so only the D / v term of
    the TJT and the flight durations of a simulation differ.

    Parameters
    ----------
    speed : array_like
        Datasheet speed v_0 [m/s].
    drone_mass : array_like
        Datasheet take-off mass m_d (any value without payload) [kg].
    payload : float
        Payload per node m_p [kg].
    payload_model : {"speed", "time"}
        The reading [-].

    Returns
    -------
    numpy.ndarray
        Travel speed [m/s].
    """
    if not payload > 0:
        v, _ = chain.payload_flight(speed, 1.0, 1.0, payload_model)
        return v
    with np.errstate(invalid="ignore"):
        ratio = chain.payload_range_ratio(drone_mass, payload)
    v, _ = chain.payload_flight(speed, 1.0, ratio, payload_model)
    return v


def node_table(drones, scenario, rotorcraft=None):
    """Per-candidate parameters of the node model, and the drones skipped with their reason.

    Parameters
    ----------
    drones : pandas.DataFrame
        Drone catalog (SI) [-].
    scenario : Scenario
        The question (payload, height, resizing decide which data are needed) [-].
    rotorcraft : dict, optional
        Entries of :func:`optim.model.propulsion.load_rotorcraft` to add as ``rotor`` nodes [-].

    Returns
    -------
    tuple
        (nodes: dict of numpy arrays, skipped: pandas.DataFrame) [-].
    """
    import pandas as pd

    needs_mass = (scenario.payload > 0 or scenario.resize is not None or scenario.height > 0
                  or (scenario.panel_model == "catalog" and scenario.panel_areal_density != 0))
    no_speed = ~np.isfinite(drones["speed"].to_numpy(float))
    no_mass = ~no_speed & needs_mass & ~np.isfinite(drones["mass"].to_numpy(float))
    ids, models = drones["drone_id"].tolist(), drones["model"].tolist()
    skipped = [(ids[i], models[i], feasibility.REASONS["no_speed" if no_speed[i] else "no_mass"])
               for i in np.flatnonzero(no_speed | no_mass)]
    d = drones.iloc[np.flatnonzero(~(no_speed | no_mass))]
    e0 = d["battery_energy"].to_numpy(float)
    stock_mass = np.where(np.isfinite(d["battery_mass"].to_numpy(float)), d["battery_mass"].to_numpy(float),
                          e0 / scenario.energy_density)
    mref = d["mass"].to_numpy(float)
    bad = np.isfinite(mref) & (stock_mass >= mref)
    for j in np.flatnonzero(bad):
        skipped.append((int(d["drone_id"].iloc[j]), d["model"].iloc[j],
                        feasibility.REASONS["battery_estimate"]))
    ok = ~bad
    d, e0, stock_mass, mref = d[ok], e0[ok], stock_mass[ok], mref[ok]
    nodes = {
        "drone_id": d["drone_id"].to_numpy(np.int64),
        "drone": d["model"].to_numpy(object),
        "kind": np.zeros(len(d), dtype=np.int8),  # 0 datasheet, 1 rotor
        "speed": d["speed"].to_numpy(float),
        "travel_speed": travel_speed(d["speed"].to_numpy(float), mref, scenario.payload, scenario.payload_model),
        "stock_energy": e0,
        "stock_battery_mass": stock_mass,
        "reference_mass": np.where(np.isfinite(mref), mref, 1.0),  # unused when mass not needed
        "mass_known": np.isfinite(mref),
        "reference_power": e0 / d["flight_time"].to_numpy(float),
        "price": d["price_usd"].to_numpy(float),
        "mtow": d["max_takeoff_mass"].to_numpy(float),
        "max_payload": d["max_payload"].to_numpy(float),
        "max_panel_area": (d["max_panel_area"].to_numpy(float) if "max_panel_area" in d
                           else np.full(len(d), np.nan)),
        "battery_lo": stock_mass * (1.0 if scenario.resize is None else scenario.resize[0]),
        "battery_hi": stock_mass * (1.0 if scenario.resize is None else scenario.resize[1]),
        "rotor": [None] * len(d),
    }
    if rotorcraft:
        _check_rotor_climb(scenario)
        extra = list(rotorcraft.values())
        hi = np.array([r.max_battery_mass if np.isfinite(r.max_battery_mass) else 20.0 for r in extra])
        add = {
            "drone_id": np.full(len(extra), -1, dtype=np.int64),
            "drone": np.array([r.model for r in extra], dtype=object),
            "kind": np.ones(len(extra), dtype=np.int8),
            "speed": np.full(len(extra), scenario.rotor_speed),
            "travel_speed": np.full(len(extra), scenario.rotor_speed),
            "stock_energy": np.full(len(extra), np.nan),
            "stock_battery_mass": np.full(len(extra), np.nan),
            "reference_mass": np.array([r.airframe_mass for r in extra]),
            "mass_known": np.ones(len(extra), dtype=bool),
            "reference_power": np.full(len(extra), np.nan),
            "price": np.full(len(extra), np.nan),
            "mtow": np.full(len(extra), np.nan),
            "max_payload": np.full(len(extra), np.nan),
            "max_panel_area": np.full(len(extra), np.nan),
            "battery_lo": np.zeros(len(extra)),
            "battery_hi": hi,
            "rotor": [r.rotor for r in extra],
        }
        nodes = {k: (np.concatenate([v, add[k]]) if k != "rotor" else v + add[k]) for k, v in nodes.items()}
    return nodes, pd.DataFrame(skipped, columns=["drone_id", "drone", "reason"])


def _check_rotor_climb(scenario):
    """Refuse a climb the rotor model's E_vF ([2], Eq. 7) does not describe: 0 < a < g, and a height of
    0 (no climb) or at least V_v^2 / a (the accelerate / cruise / decelerate profile has a cruise
    phase), as ``optim battery`` refuses it (:class:`optim.design.battery.Mission`)."""
    from optim.errors import InputError
    from optim.model.propulsion import GRAVITY

    a, vv, h = scenario.acceleration, scenario.climb_speed, scenario.height
    if not 0 < a < GRAVITY:
        raise InputError(f"got {a:g} m/s^2, allowed: 0 < a < g = {GRAVITY:g} m/s^2 for the rotor entries",
                         parameter="acceleration")
    if 0 < h < vv ** 2 / a:
        raise InputError(f"got {h:g} m, allowed for the rotor entries: 0 (no climb) or >= climb_speed^2 / "
                         f"acceleration = {vv ** 2 / a:g} m (below it the climb profile has no cruise phase)",
                         parameter="height")


# ------------------------------------------------------------------------------------------
# energy of a design as a function of battery mass
# ------------------------------------------------------------------------------------------
#: Design columns the node model reads (with ``rotor``) [-].
ENERGY_COLUMNS = ("kind", "stock_energy", "stock_battery_mass", "reference_mass", "reference_power", "extra_mass",
                  "hop_length", "speed")


class Energy:
    """E_A2G(m_b) and dE_A2G/dm_b for a flat set of designs (datasheet and rotor mixed).

    The last evaluation is kept: the exact battery solve asks for the same masses several times
    (the range's ends, the maximiser, the pick; all one mass with a stock battery), and each is
    computed once. The design rows ``p`` must not change while the instance is used.
    """

    def __init__(self, p, scenario):
        self.p, self.s = p, scenario
        self.legs = node.profile_legs(scenario.profile)
        self.rotor_idx = np.flatnonzero(p["kind"] == 1)
        self._last = None  # (masses, (E_A2G, dE_A2G/dm_b)) of the last call

    def battery_energy(self, mb):
        """E_b(m_b) [J] of every design at battery masses ``mb`` [kg]: E_0 m_b / m_b0 (datasheet) or
        rho_e eta_DC m_b (rotor, Eq. 1 of [2])."""
        p, s = self.p, self.s
        datasheet = p["stock_energy"] * mb / p["stock_battery_mass"]
        if not self.rotor_idx.size:
            return datasheet
        rotor = s.energy_density * s.dc_efficiency * mb
        return np.where(p["kind"] == 0, datasheet, rotor)

    def subset(self, index):
        """The model of the designs ``index`` alone: row by row the same values [-]."""
        p = {key: np.asarray(self.p[key])[index] for key in ENERGY_COLUMNS}
        p["rotor"] = [self.p["rotor"][i] for i in index] if self.rotor_idx.size else [None] * len(p["kind"])
        return Energy(p, self.s)

    def __call__(self, mb):
        last = self._last
        if last is not None and _same(last[0], mb):
            return last[1]
        result = self._evaluate(mb)
        self._last = (np.array(mb, dtype=float), result)
        return result

    def _evaluate(self, mb):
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


def _same(kept, mb):
    """Whether ``mb`` holds the values of the kept masses (a NaN mass never matches: computed again) [-]."""
    mb = np.asarray(mb)
    if mb.shape != kept.shape:
        return False
    if mb.size > 64:  # a few sample rows first: a bisection's new midpoints differ at once
        step = mb.size // 16
        if not np.array_equal(kept.ravel()[::step], mb.ravel()[::step]):
            return False
    return np.array_equal(kept, mb)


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


def sun_scale(p, scenario):
    """Power scale of every row under a real sun: stored charging power / plane-of-array irradiance [m^2].

    Parameters
    ----------
    p : dict of numpy.ndarray
        Design rows with ``power_density`` [W/m^2] and ``panel_area`` [m^2] [-].
    scenario : optim.design.scenario.Scenario
        With ``charge_efficiency`` [-].

    Returns
    -------
    numpy.ndarray
        The scale :func:`optim.model.charging.lead_journey_time` takes [m^2].
    """
    from optim.model import solar

    return solar.power_scale(p["power_density"], p["panel_area"], scenario.charge_efficiency)


def bound_power(p, scenario, within, rows=slice(None)):
    """Charging power [W] that no recharge of a journey of at most ``within`` exceeds.

    The hop-count, battery and TJT bounds taken before the real-sun journeys (a TJT of at least
    D / v + (n - 1) E / P) are safe only with P at least the largest power of the sun they bound.
    Under the constant sun that is the stored power ``charging_power`` itself
    (:func:`optim.model.chain.panel_power`, charge efficiency included). Under a real sun (whose
    ``irradiance_ratio`` is 1: :class:`optim.design.scenario.Scenario` refuses another) the rating's
    1000 W/m^2 does not bound a tilted clear sky at altitude (1440 W/m^2 in the Atacama) or a cold
    weather hour: the panel's power before storage at 1000 W/m^2, ppa A, is scaled by the charge
    efficiency times the peak of the search's own sun (:func:`optim.design.robust.real_sun`) on
    [0, latest start + ``within``] over 1000 W/m^2, where that is above 1 (as the search has always
    bounded a real sun: the stored power would be tighter, and would move the battery bounds, hence
    the real-sun designs, by float noise).

    Parameters
    ----------
    p : dict of numpy.ndarray
        Design rows with ``charging_power`` [W]; under a real sun ``power_density`` [W/m^2] and
        ``panel_area`` [m^2] (a real sun takes no panel area range, so these are the bounds' rows) [-].
    scenario : optim.design.scenario.Scenario
        The question (sun, charge efficiency) [-].
    within : float or numpy.ndarray
        Longest journey the bound speaks about (a ``max_tjt``, an incumbent's TJT); the largest
        finite value is taken, the search's horizon where none is finite [s].
    rows : slice or numpy.ndarray
        The rows of ``p`` wanted (all by default) [-].

    Returns
    -------
    numpy.ndarray
        The power a bound may take [W].
    """
    if scenario.sun == "constant":
        return p["charging_power"][rows]
    from optim.design import robust
    from optim.model import charging, solar

    within = np.asarray(within, dtype=float)
    within = within[np.isfinite(within)]
    span = min(float(within.max()), charging.HORIZON) if within.size else charging.HORIZON
    sun = robust.real_sun(scenario)
    peak = sun.irradiance.peak_until(float(np.max(sun.offsets)) + span * (1 + 1e-9) + 1.0)
    panel = chain.panel_power(p["power_density"][rows], p["panel_area"][rows])
    return panel * max(1.0, scenario.charge_efficiency * peak / solar.REFERENCE_IRRADIANCE)


class SunTJT:
    """TJT under a real sun: the lead's schedule of n flights and n-1 full recharges.

    Eq. (3) of [1] is this schedule under a constant sun; here each recharge of E_b(m_b) ends
    when the panel has gathered that energy from the clear-sky or weather profile (charging
    pauses at night), by :func:`optim.model.charging.lead_journey_time`, vectorised over designs
    and starts. The flights are the design's equal hops of D / n at its travel speed:
    ``optim simulate`` on the same chain (slots D / n, ``radio_range`` = D / n) gives the same TJT.
    With several starts (a start window) the TJT of a design is the scenario's quantile over the
    starts (:mod:`optim.design.robust`); :meth:`summary` also gives the median, quantile and worst.
    The (starts x designs) journeys are evaluated in blocks of whole designs, every start of a
    design in one block (:data:`optim.design.robust.BLOCK_DESIGN_STARTS`), so each design's
    quantiles are those of all its starts and the memory does not grow with the window.
    With a ``max_tjt`` the journeys are searched up to twice that limit: a longer one is ``inf``
    (it is over the limit either way). A ``meter`` (:class:`optim.design.progress.Meter`) is told
    the design-starts of every evaluation and of every block as it ends.
    """

    def __init__(self, p, n, scenario, em, meter=None):
        from optim.design import robust

        self.sun = robust.real_sun(scenario)
        self.scale = sun_scale(p, scenario)
        self.p, self.n, self.em, self.D = p, np.asarray(n, dtype=float), em, scenario.distance
        self.horizon = 2.0 * scenario.max_tjt if scenario.max_tjt is not None else None
        self.meter = meter

    @property
    def starts(self):
        """Starts of the sun: the window's, or 1 [-]."""
        return len(self.sun.offsets)

    def stats(self, mb, rows=None):
        """(TJT ranked on, (median, quantile, worst) or None) [s] of the designs ``rows`` (default
        all) at battery masses ``mb`` [kg]: the one start's TJT, or the quantiles over the starts.

        The designs are taken :data:`optim.design.robust.BLOCK_DESIGN_STARTS` // starts at a time
        (at least one), each block with all its starts; the result equals one evaluation of all.
        """
        from optim.design import robust
        from optim.model import charging

        everyone = rows is None
        mb = np.array(np.broadcast_to(mb, (len(self.n),)), dtype=float)
        last = getattr(self, "_last", None)
        if everyone and last is not None and np.array_equal(last[0], mb, equal_nan=True):
            return last[1]  # the limit check and the summary ask for the same batteries
        rows = np.arange(len(self.n)) if everyone else np.asarray(rows)
        n = self.n[rows]
        e_b = self.em.battery_energy(mb)[rows]
        flight = self.D / n / self.p["travel_speed"][rows]
        scale = self.scale[rows]
        horizon = charging.HORIZON if self.horizon is None else self.horizon
        starts = self.sun.offsets[:, None]
        width = max(1, robust.BLOCK_DESIGN_STARTS // len(starts))
        meter = self.meter
        if meter is not None:
            meter.plan(len(rows) * len(starts))
        parts = []
        for at in range(0, max(len(rows), 1), width):
            cut = slice(at, at + width)
            tjt = charging.lead_journey_time(self.sun.irradiance, scale[cut], e_b[cut], flight[cut], n[cut], starts,
                                             horizon=horizon)
            parts.append((tjt[0],) if self.sun.quantile is None else robust.tjt_quantiles(tjt, self.sun.quantile))
            if meter is not None:
                meter.step(len(n[cut]) * len(starts))
        columns = [np.concatenate(c) for c in zip(*parts)]
        out = (columns[0], None) if self.sun.quantile is None else (columns[1], tuple(columns))
        if everyone:
            self._last = (mb, out)
        return out

    def __call__(self, mb, rows=None):
        """Real-sun TJT [s] at battery masses ``mb`` [kg] (of the designs ``rows``, default all): the
        one start's, or the quantile over the window's starts; NaN outside ``rows``."""
        out = np.full(len(self.n), np.nan)
        everyone = rows is None
        rows = np.arange(len(self.n)) if everyone else np.asarray(rows)
        if rows.size == 0:
            return out
        out[rows] = self.stats(mb, None if everyone else rows)[0]
        return out

    def lower_to_limit(self, mb, floor_mb, late, limit):
        """Lower the batteries of the ``late`` designs (TJT over ``limit`` [s] at ``mb`` [kg]) that
        meet it at their smallest battery ``floor_mb`` [kg] to the largest that does, by
        :func:`bisect` (60 halvings at most; counted as the ``max-tjt battery`` stage).

        Returns
        -------
        tuple
            (battery masses, the designs lowered) [kg], [-].
        """
        from optim.design.progress import stage

        with stage(self.meter, "max-tjt battery"):
            can = late & (self(floor_mb, np.flatnonzero(late)) <= limit)
            if can.any():
                rows = np.flatnonzero(can)
                lo, hi = np.where(can, floor_mb, 0.0), np.where(can, mb, 1.0)
                with stage(self.meter, "max-tjt battery", bisect_steps(lo, hi, 60) * rows.size * self.starts):
                    mb = np.where(can, bisect(lambda m: np.where(can, limit - self(m, rows), -1.0), lo, hi, 60), mb)
        return mb, can

    def summary(self, mb):
        """(TJT ranked on, (median, quantile, worst) or None) [s] of every design at ``mb`` [kg], from
        one evaluation of all starts."""
        return self.stats(mb)


def bisect(fun, lo, hi, iterations=80, groups=None):
    """Vectorised bisection for the sign change of ``fun`` (positive at lo, negative at hi).

    Parameters
    ----------
    fun : callable
        Elementwise function of the midpoints [-].
    lo, hi : numpy.ndarray
        Brackets [-].
    iterations : int
        Most halvings [-].
    groups : numpy.ndarray of int, optional
        Group of every row (the scenario of a chunk, :mod:`optim.design.search_batch`), one group by
        default: a group stops halving once all its rows have converged, so each group's rows take
        exactly the steps they take when bisected alone [-].

    Returns
    -------
    numpy.ndarray
        Midpoints of the final brackets [-].
    """
    lo, hi = lo.copy(), hi.copy()
    live = None  # rows still halving (None: all)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        positive = fun(mid) > 0
        if live is None:
            lo = np.where(positive, mid, lo)
            hi = np.where(positive, hi, mid)
        else:
            lo = np.where(positive & live, mid, lo)
            hi = np.where(positive | ~live, hi, mid)
        converged = hi - lo <= 1e-13 * np.maximum(1.0, np.abs(hi))
        if groups is None:
            if np.all(converged):
                break
            continue
        open_groups = np.bincount(groups, weights=~converged) > 0
        if not open_groups.any():
            break
        live = open_groups[groups]
    return 0.5 * (lo + hi)


def bisect_steps(lo, hi, iterations=80):
    """Halvings :func:`bisect` (one group) takes until every bracket [lo, hi] converges, as
    estimated from the brackets: exact for brackets within [-1, 1] (the tolerance is then
    absolute); above, the test is read at the initial upper ends ``hi``, so a bracket whose upper
    end comes down may take up to log2(max(1, hi)) more halvings, never fewer [-].

    Parameters
    ----------
    lo, hi : numpy.ndarray
        Brackets [-].
    iterations : int
        Most halvings [-].

    Returns
    -------
    int
        Estimated halvings, 1 to ``iterations`` [-].
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = (hi - lo) / (1e-13 * np.maximum(1.0, np.abs(hi)))
        need = np.ceil(np.log2(ratio[ratio > 1]))
    return int(min(iterations, max(1, need.max() if need.size else 1)))


def argmax(em, lo, hi):
    """Maximiser of the concave E_A2G on [lo, hi] (vectorised)."""
    de_lo = em(lo)[1]
    de_hi = em(hi)[1]
    inner = (de_lo > 0) & (de_hi < 0)
    x = np.where(de_lo <= 0, lo, hi)
    if inner.any():  # the other rows halve [0, 1] in the same steps whatever their values: -1, not computed
        rows = np.flatnonzero(inner)
        sub = em.subset(rows)

        def slope(m):
            out = np.full(len(m), -1.0)
            out[rows] = sub(m[rows])[1]
            return out
        mid = bisect(slope, np.where(inner, lo, 0.0), np.where(inner, hi, 1.0), groups=em.p.get("group"))
        x = np.where(inner, mid, x)
    return x


