"""Discrete-event simulation of building a relay chain by the protocol of Fig. 2 of [1].

Geometry
--------
A drone of range s = v t_f ([1] Table 1) builds a chain of length D with n drones (n from
:func:`optim.model.chain.hop_count`, Eq. 2 of [1] or Table 3's rule, on the hop a = min(s, R), R
the radio range, by default the range s). Where the relays sit is a named convention,
``slots`` (:data:`SLOT_RULES`), and the makespan answers a different question under each:

- ``"even"`` (the default, here and in ``optim design --tjt simulated``): slots p_k = k D / n,
  k = 0..n, n equal hops. This is the chain the design search designs (its ``hop_length_km``
  D / n, its E_A2G after a hop of D / n). A hop uses E_0 (D / n) / s, so under the ``"full"``
  departure rule each recharge of the lead is t_c (D / n) / s, not Eq. 3's t_c.
- ``"range"``: slots p_k = min(k a, D): the final chain has nodes at a, 2a, ..., (n-1) a and the
  lead at D. This is the chain Eq. 3 of [1] implies: every hop but the last uses the whole
  battery, so every charge of the lead takes the full t_c = E_0 / P_c (Eq. 4).

p_0 = 0 is the base station (BS). Both give the same n; they differ only where D is not a
multiple of a.

Protocol (Fig. 2 of [1])
------------------------
Drone 1, the lead, leaves the BS, flies to p_1, lands and charges; drone 2 follows to p_1; when the
lead is charged and drone 2 relays behind it, the lead flies on to p_2; drone 3 comes to p_1 and
drone 2 moves up to p_2; and so on: each drone j moves slot by slot, p_0 -> p_1 -> ... -> its final
slot (D for the lead, p_{n-j+1} for drone j >= 2), n (n + 1) / 2 flights in all. A hop of length h
uses the energy E_0 h / s (the flight time h / v as a share of t_f). A grounded drone may start its
next hop at time t only when

1. it has the energy for it: a full battery (``departure_energy="full"``, the paper's rule and
   the default) or at least the hop's energy (``"hop"``); with a real sun that is the energy
   its panel has collected since landing (:func:`optim.model.solar.charge_end_time`);
2. fewer than K drones are airborne (``airborne_limit``; [1] assumes K = 1, "only one drone in
   the air");
3. the chain stays connected: with the drone lifted, the grounded nodes and the BS have every
   gap between consecutive nodes <= R; and with every airborne drone counted at its target, the
   same holds after the move.

Policy: event-driven and greedy. At every landing or charge completion, eligible drones start in
order of priority - the frontmost first, then the lowest number - until none is eligible or K
are airborne. A drone that has finished charging but may not start waits.

Why Eq. 3 holds (``slots="range"``)
-----------------------------------
The lead makes n flights of total length D (time D / v) and, between them, n - 1 full recharges
(each t_c, since every hop but the last empties the battery). Its own sequence therefore takes
exactly TJT = D / v + (n - 1) t_c (Eq. 3 of [1]) and the chain is complete when the lead lands
at D (each follower's sequence is a shorter copy of the lead's, so it finishes earlier). The
makespan equals Eq. 3 exactly when the lead never waits. With K >= n it never does: all drones
that are to pass slot k move together, land together with empty batteries and are charged
together, so the drone that is to stay at p_k is always there when the others leave. Under any
constraint the makespan is >= Eq. 3 (the lead's own sequence is a lower bound).

Under ``slots="even"`` the same argument gives the lead's own sequence D / v + (n - 1) t_h with
t_h = t_c (D / n) / s the recharge of one hop's energy: the makespan with K >= n, a lower bound
of the makespan under any K, and at most Eq. 3 (equal to it when D / n = s). ``tjt`` (Eq. 3, full
recharges) is then no lower bound of the makespan: the two answer different questions.

With K = 1 the n (n + 1) / 2 flights share one airspace. Before the lead leaves p_k for the
(k + 1)-th time every slot p_1..p_k must hold a grounded follower, which took at least
c_k = k + k (k + 1) / 2 flights of duration f = a / v (the lead's k and the followers'
1 + ... + k; a = D / n under ``"even"``). With L_k the lead's k-th departure, L_1 = 0 and t_h
the lead's recharge (t_c under ``"range"``)

    L_{k+1} >= max(L_k + f + t_h, c_k f),    makespan >= L_n + f_last,

where f_last = (D - p_{n-1}) / v (:func:`single_airborne_makespan`). The bound equals the lead's
own sequence when t_h >= (n - 1) f: then all n entry flights are over before the lead is charged,
every later wave of flights fits into the lead's charging and the greedy schedule attains it
exactly. When many short hops meet a short charge (t_h < (n - 1) f) the airspace serialises the
flights and the K = 1 makespan exceeds it. The greedy policy attains the bound in most such cases;
it can exceed it because a flight is never interrupted: when the airspace is saturated, flights
start on a grid of f and a lead charged in the middle of a follower's flight waits for it to land
(up to f per lead step).

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np

from optim.model import chain
from optim.errors import InputError, SolverError
from optim.model.solar import PowerProfile, charge_end_time

DEPARTURE_RULES = ("full", "hop")
#: Where the relays sit (module docstring): n equal hops of D / n (the design search's chain, the
#: default) or slots a hop a = min(s, R) apart with the rest in the last hop (Eq. 3's chain) [-].
SLOT_RULES = ("even", "range")

#: Columns of :attr:`SimulationResult.schedule`, in order, with units.
SCHEDULE_COLUMNS = {
    "drone": "[-] drone number, 1 = the lead",
    "kind": "[-] fly | charge | wait (at rest with the energy it needs, or full on its final slot)",
    "start_s": "[s] start of the interval since the simulation start",
    "end_s": "[s] end of the interval",
    "from_m": "[m] position at the start (distance from the base station)",
    "to_m": "[m] position at the end (equal to from_m unless flying)",
    "energy_start_J": "[J] battery energy at the start",
    "energy_end_J": "[J] battery energy at the end",
}

#: Relative tolerance of the energy and radio-range comparisons [-].
TOLERANCE = 1e-9
#: Most drones a simulated chain may need: the event loop costs O(n^3) [-].
MAX_SIMULATED_DRONES = 1000


@dataclass(frozen=True)
class SimulationResult:
    """Outcome of :func:`simulate_chain`.

    Attributes
    ----------
    schedule : pandas.DataFrame
        One row per interval with the columns of :data:`SCHEDULE_COLUMNS`, sorted by drone
        and start time [-].
    makespan : float
        Time until the last drone lands on its final slot [s].
    tjt : float
        TJT of the chain, the same quantity as ``tjt_h`` of ``optim rank`` and ``optim design``:
        the lead's own schedule of n flights (on this chain's slots) and n - 1 full recharges
        under the power profile (:func:`lead_schedule_tjt`); under a constant sun it is Eq. 3 of
        [1], D / v + (n - 1) t_c. Under ``slots="range"`` (every hop but the last empties the
        battery) it is a lower bound on the makespan, equal to it when the lead never waits; under
        ``"even"`` the lead recharges only what a hop of D / n used, so the makespan can be
        shorter [s].
    peak_sun_tjt : float
        Eq. 3 of [1] with t_c = E_0 / P at the profile's peak power: the TJT under endless
        sunshine at the best irradiance of the profile (equal to ``tjt`` under a constant sun;
        under a real sun it is neither the TJT nor the makespan, only the paper's formula at noon) [s].
    hops : int
        Number of drones n [-].
    slot_spacing : float
        Distance between relay slots: D / n under ``slots="even"``, min(range, radio range)
        under ``"range"`` [m].
    slots : numpy.ndarray
        Slot positions p_0 = 0 .. p_n = D [m].
    airborne_limit : int
        Most drones airborne at once K [-].
    radio_range : float
        Radio range R [m].
    flights : int
        Number of flights, n (n + 1) / 2 [-].
    start : pandas.Timestamp or None
        Calendar instant of t = 0 (real sun), None under constant sun [-].
    slot_rule : {"even", "range"}
        Where the relays sit (:data:`SLOT_RULES`) [-].
    """

    schedule: object
    makespan: float
    tjt: float
    peak_sun_tjt: float
    hops: int
    slot_spacing: float
    slots: np.ndarray
    airborne_limit: int
    radio_range: float
    flights: int
    start: object = None
    slot_rule: str = "even"
    power_profile: object = field(default=None, repr=False, compare=False)

    @property
    def makespan_h(self):
        """Makespan [h]."""
        return self.makespan / 3600.0

    @property
    def tjt_h(self):
        """TJT, the lead's schedule [h]."""
        return self.tjt / 3600.0

    @property
    def peak_sun_tjt_h(self):
        """Eq. 3 of [1] at the profile's peak power [h]."""
        return self.peak_sun_tjt / 3600.0


def lead_schedule_tjt(hop_times, battery_energy, power_profile):
    """TJT as the lead's schedule: its n flights and, between them, n - 1 full recharges.

    The one definition of TJT under any sun (the design search's real-sun TJT is this schedule on
    its hops of D / n): each recharge gathers a full battery E_0 from the profile, starting when
    the lead lands, by :func:`optim.model.charging.lead_journey_time` (the search's function).

    Parameters
    ----------
    hop_times : array_like
        Duration of each of the lead's n flights [s].
    battery_energy : float
        Battery energy E_0 recharged after each of the first n - 1 flights [J].
    power_profile : PowerProfile
        Charging power over time [-].

    Returns
    -------
    float
        Time the lead lands at D (under a constant power P it is sum(hop_times) + (n - 1) E_0 / P,
        i.e. Eq. 3 of [1]) [s].
    """
    from optim.model.charging import lead_journey_time
    from optim.model.solar import ConstantIrradiance

    hop_times = np.asarray(hop_times, dtype=float)
    if isinstance(power_profile.irradiance, ConstantIrradiance):  # Eq. 3, whatever t_c: no horizon to search
        t_c = chain.charge_time(battery_energy, power_profile.peak_power)
        return float(hop_times.sum() + (hop_times.size - 1) * float(np.asarray(t_c).reshape(-1)[0]))
    tjt = lead_journey_time(power_profile.irradiance, power_profile.scale, battery_energy, hop_times,
                            hop_times.size, per_hop=True)
    return float(np.asarray(tjt).reshape(-1)[0])


def _slots(distance, spacing, n):
    k = np.arange(n + 1, dtype=float)
    slots = np.minimum(k * spacing, distance)
    slots[-1] = distance
    return slots


def check_slots(slots):
    """Refuse a slot convention that is not one of :data:`SLOT_RULES` [-]."""
    if slots not in SLOT_RULES:
        raise InputError(f"allowed: {'|'.join(SLOT_RULES)}", parameter="slots", value=slots)


def _check_design(distance, speed, flight_time, battery_energy):
    for name, value in (("distance", distance), ("speed", speed), ("flight_time", flight_time),
                        ("battery_energy", battery_energy)):
        if not (math.isfinite(value) and value > 0):
            raise InputError("allowed: a finite number > 0", parameter=name, value=f"{value:g}")


def simulate_chain(distance, speed, flight_time, battery_energy, power_profile, *, hops="ceil",
                   airborne_limit=None, radio_range=None, departure_energy="full", slots="even"):
    """Simulate building the chain by the protocol of Fig. 2 of [1] (module docstring).

    Parameters
    ----------
    distance : float
        Chain length D [m].
    speed, flight_time : float
        Flight speed v [m/s] and flight time t_f of a full battery [s].
    battery_energy : float
        Usable battery energy E_0 [J].
    power_profile : PowerProfile or float
        Charging power: a :class:`optim.model.solar.PowerProfile` with a scalar scale, or a constant
        power (the paper's endless sunshine) [W].
    hops : {"ceil", "paper"}
        Hop-count rule of :func:`optim.model.chain.hop_count` [-].
    airborne_limit : int, optional
        Most drones airborne at once K >= 1; None for no limit (K = n) [-].
    radio_range : float, optional
        Radio range R; the flight range s by default [m].
    departure_energy : {"full", "hop"}
        Energy a drone needs to start a hop: a full battery or the hop's own energy [-].
    slots : {"even", "range"}
        Where the relays sit: n hops of D / n (the design search's chain) or a hop
        min(range, radio range) apart, the last hop the rest (Eq. 3's chain) [-].

    Returns
    -------
    SimulationResult
        Schedule, makespan [s], Eq. 3 [s] and the chain's geometry [-].
    """
    import pandas as pd

    distance, speed, flight_time, battery_energy = map(float, (distance, speed, flight_time, battery_energy))
    _check_design(distance, speed, flight_time, battery_energy)
    if departure_energy not in DEPARTURE_RULES:
        raise InputError(f"departure_energy '{departure_energy}': allowed: {'|'.join(DEPARTURE_RULES)}")
    check_slots(slots)
    if not isinstance(power_profile, PowerProfile):
        from optim.model.solar import ConstantIrradiance

        power = float(power_profile)
        if not (math.isfinite(power) and power > 0):
            raise InputError(f"power_profile {power:g}: allowed: a finite power > 0 W or a PowerProfile")
        power_profile = PowerProfile(ConstantIrradiance(1000.0), power, 1.0)
    if np.size(power_profile.scale) != 1:
        raise InputError("power_profile: must describe one panel (a scalar scale)")
    flight_range = speed * flight_time
    radio = flight_range if radio_range is None else float(radio_range)
    if not (math.isfinite(radio) and radio > 0):
        raise InputError(f"got {radio:g}, allowed: a finite length > 0", parameter="radio_range")
    spacing = min(flight_range, radio)
    n = int(chain.hop_count(distance, spacing, hops))
    if n > MAX_SIMULATED_DRONES:  # blame the radio range where it, not the flight range, sets the hop
        blamed, value = ("radio_range", radio) if radio < flight_range else ("distance", distance)
        raise InputError(f"the chain needs {n if n < 1e6 else f'{n:.6g}'} drones (hops of {spacing:g} m over "
                         f"{distance:g} m); the simulator builds at most {MAX_SIMULATED_DRONES}", parameter=blamed,
                         value=f"{value:g}")
    if airborne_limit is None:
        limit = n
    else:
        if not (math.isfinite(airborne_limit) and airborne_limit >= 1 and int(airborne_limit) == airborne_limit):
            raise InputError("allowed: an integer >= 1", parameter="airborne_limit", value=airborne_limit)
        limit = int(airborne_limit)
    if slots == "even":  # n hops of D / n; else a hop of min(range, radio range), the rest in the last
        spacing = distance / n
    slot_rule, slots = slots, _slots(distance, spacing, n)
    hop_energy = battery_energy * np.diff(slots) / flight_range  # energy of hop k -> k+1
    hop_time = np.diff(slots) / speed
    final = np.array([n] + [n - j + 1 for j in range(2, n + 1)], dtype=np.int64)
    radio_tol = radio * (1.0 + TOLERANCE)
    e_tol = battery_energy * TOLERANCE
    profile = power_profile
    scale = float(np.asarray(profile.scale).reshape(-1)[0])

    slot = np.zeros(n, dtype=np.int64)
    energy = np.full(n, battery_energy)
    land_time = np.zeros(n)           # when the drone came to rest at its slot
    ready_time = np.zeros(n)          # when it has the energy for its next hop
    full_time = np.zeros(n)           # when its battery is (or was) full again
    airborne = np.zeros(n, dtype=bool)
    grounded_count = np.zeros(n + 1, dtype=np.int64)
    grounded_count[0] = n
    after_count = grounded_count.copy()   # grounded + airborne counted at their targets
    rows = []
    events = []                       # (time, order, kind 0 = landing | 1 = charged, drone)
    order = 0
    n_air = 0

    def energy_at(j, t):
        if t <= land_time[j]:
            return energy[j]
        gained = scale * float(profile.irradiance.cumulative(t) - profile.irradiance.cumulative(land_time[j]))
        return min(battery_energy, energy[j] + gained)

    def connected(count):
        """Every gap between consecutive occupied positions (and the BS) is <= R."""
        positions = np.concatenate(([0.0], slots[np.flatnonzero(count)]))
        return bool(np.all(np.diff(positions) <= radio_tol))

    def move_allowed(k):
        during = grounded_count.copy()
        during[k] -= 1
        if not connected(during):
            return False
        after = after_count.copy()
        after[k] -= 1
        after[k + 1] += 1
        return connected(after)

    def try_dispatch(t):
        nonlocal n_air, order
        started = True
        while started and n_air < limit:
            started = False
            candidates = [j for j in range(n) if not airborne[j] and slot[j] < final[j]
                          and ready_time[j] <= t]
            candidates.sort(key=lambda j: (-slot[j], j))
            for j in candidates:
                k = slot[j]
                if not move_allowed(k):
                    continue
                e_dep = energy_at(j, t)
                if t > land_time[j]:
                    charge_end = min(t, full_time[j])
                    if charge_end > land_time[j]:
                        rows.append((j + 1, "charge", land_time[j], charge_end, slots[k], slots[k],
                                     energy[j], energy_at(j, charge_end)))
                    if t > charge_end:
                        rows.append((j + 1, "wait", charge_end, t, slots[k], slots[k], e_dep, e_dep))
                e_arr = e_dep - hop_energy[k]
                if e_arr < -e_tol:
                    raise AssertionError("a drone started a hop without the energy for it")
                e_arr = max(e_arr, 0.0)
                t_arr = t + hop_time[k]
                rows.append((j + 1, "fly", t, t_arr, slots[k], slots[k + 1], e_dep, e_arr))
                airborne[j] = True
                n_air += 1
                grounded_count[k] -= 1
                after_count[k] -= 1
                after_count[k + 1] += 1
                energy[j] = e_arr
                order += 1
                heapq.heappush(events, (t_arr, order, 0, j))
                started = True
                break

    def need(j):
        if departure_energy == "full" or slot[j] >= final[j]:
            return battery_energy - energy[j]
        return max(hop_energy[slot[j]] - energy[j], 0.0)

    t = 0.0
    # each drone flies at most n hops and waits for at most one ready event per landing: the loop
    # handles at most 2 n^2 events; more means it does not advance
    steps, max_steps = 0, 2 * n * n + 16
    while True:
        steps += 1
        if steps > max_steps:
            raise SolverError(f"the chain simulation did not finish within {max_steps} events ({n} drones)")
        try_dispatch(t)
        if not events:
            break
        t = events[0][0]
        landed = []
        while events and events[0][0] <= t * (1.0 + 1e-15) + 1e-12:
            t_event, _, kind, j = heapq.heappop(events)
            t = max(t, t_event)
            if kind == 0:
                landed.append(j)
        for j in landed:
            airborne[j] = False
            n_air -= 1
            slot[j] += 1
            grounded_count[slot[j]] += 1
            land_time[j] = t
            deficit = battery_energy - energy[j]
            full_time[j] = float(charge_end_time(deficit, t, profile)) if deficit > 0 else t
            ready_time[j] = float(charge_end_time(need(j), t, profile)) if need(j) > 0 else t
            if slot[j] < final[j] and ready_time[j] > t:
                order += 1
                heapq.heappush(events, (ready_time[j], order, 1, j))

    if np.any(slot != final):
        # no drone may move without breaking a link and none is charging: the protocol is stuck
        raise SolverError(f"the chain simulation stopped with {int(np.sum(slot != final))} of {n} drones short of "
                          "their slots: no move keeps every link of the chain (radio range "
                          f"{radio:g} m, slots every {spacing:g} m)")
    makespan = float(land_time.max())
    for j in range(n):
        end = min(full_time[j], makespan)
        if end > land_time[j]:
            rows.append((j + 1, "charge", land_time[j], end, slots[final[j]], slots[final[j]],
                         energy[j], energy_at(j, end)))
        if makespan > max(end, land_time[j]):
            e_end = energy_at(j, makespan)
            rows.append((j + 1, "wait", max(end, land_time[j]), makespan, slots[final[j]], slots[final[j]],
                         e_end, e_end))
    schedule = pd.DataFrame(rows, columns=list(SCHEDULE_COLUMNS))
    schedule = schedule.sort_values(["drone", "start_s", "end_s"], kind="stable").reset_index(drop=True)
    peak = float(profile.peak_power)
    peak_tjt = float(chain.total_journey_time(distance, speed, n, chain.charge_time(battery_energy, peak)))
    tjt = lead_schedule_tjt(hop_time, battery_energy, profile)
    return SimulationResult(schedule=schedule, makespan=makespan, tjt=tjt, peak_sun_tjt=peak_tjt, hops=n,
                            slot_spacing=spacing, slots=slots, airborne_limit=limit, radio_range=radio,
                            flights=n * (n + 1) // 2, start=profile.start, slot_rule=slot_rule,
                            power_profile=profile)


def single_airborne_makespan(distance, speed, flight_time, charge_time, hops="ceil", slots="even"):
    """Closed-form makespan bound of the Fig. 2 protocol with one drone airborne (K = 1).

    Parameters
    ----------
    distance, speed, flight_time : array_like
        Chain length D [m], and the drones' flight speed v [m/s] and flight time t_f [s].
    charge_time : array_like
        Full recharge t_c under constant sun ([1] Eq. 4) [s].
    hops : {"ceil", "paper"}
        Hop-count rule [-].
    slots : {"even", "range"}
        Where the relays sit (:data:`SLOT_RULES`) [-].

    Returns
    -------
    numpy.ndarray
        L_n + f_last with L_1 = 0 and L_{k+1} = max(L_k + f + t_h, (k + k (k + 1) / 2) f): f = a / v
        the flight time of a hop a (D / n under ``"even"``, s = v t_f under ``"range"``), t_h =
        t_c a / s the lead's recharge of it and f_last the last hop's (module docstring) [s].
    """
    check_slots(slots)
    D = np.asarray(distance, dtype=float)
    v = np.asarray(speed, dtype=float)
    tf = np.asarray(flight_time, dtype=float)
    tc = np.asarray(charge_time, dtype=float)
    D, v, tf, tc = np.broadcast_arrays(D, v, tf, tc)
    s = v * tf
    n = chain.hop_count(D, s, hops)
    a = D / n if slots == "even" else s
    f = a / v
    t_h = tc * a / s
    last = (D - np.minimum((n - 1) * a, D)) / v
    lead = np.zeros(D.shape)
    for k in range(1, int(np.nanmax(n)) if n.size else 1):
        active = k < n
        c_k = k + k * (k + 1) / 2.0
        lead = np.where(active, np.maximum(lead + f + t_h, c_k * f), lead)
    return lead + last


def journey_time(distance, speed, flight_time, battery_energy, power_profile, *, hops="ceil",
                 radio_range=None, start=0.0, slots="even"):
    """Time to build the chain with no airspace limit, for arrays of designs (real or constant sun).

    The lead's own sequence (module docstring): n flights of total length D and, between them,
    recharges of the energy each hop used, each from the time the lead lands, under the power
    profile. Under constant sun and ``slots="range"`` this is Eq. 3 of [1]; under a real sun
    charging pauses at night. It equals the makespan of :func:`simulate_chain` with K = n and the
    same ``slots``.

    Parameters
    ----------
    distance : array_like
        Chain length D [m].
    speed, flight_time : array_like
        The designs' flight speed v [m/s] and flight time t_f [s].
    battery_energy : array_like
        Battery energy E_0 [J].
    power_profile : PowerProfile
        Charging power; its ``scale`` broadcasts with the design arrays [-].
    hops : {"ceil", "paper"}
        Hop-count rule [-].
    radio_range : array_like, optional
        Radio range R; the flight range by default [m].
    start : array_like
        Time the first drone leaves the base station, seconds since the profile start [s].
    slots : {"even", "range"}
        Where the relays sit (:data:`SLOT_RULES`) [-].

    Returns
    -------
    numpy.ndarray
        Total journey time TJT, NaN where a design input is NaN [s].
    """
    check_slots(slots)
    D, v, tf, e0, scale, t0 = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (distance, speed, flight_time, battery_energy,
                                               power_profile.scale, start)))
    s = v * tf
    spacing = s if radio_range is None else np.minimum(s, np.asarray(radio_range, dtype=float))
    n = chain.hop_count(D, spacing, hops)
    ok = np.isfinite(n) & np.isfinite(e0) & np.isfinite(scale) & np.isfinite(t0)
    n_safe = np.where(ok, n, 1.0)
    spacing = np.where(ok, spacing, 1.0)
    if slots == "even":
        spacing = np.where(ok, D / n_safe, 1.0)
    v_safe = np.where(ok, v, 1.0)
    s_safe = np.where(ok, s, 1.0)
    e_safe = np.where(ok, e0, 0.0)
    profile = PowerProfile.__new__(PowerProfile)
    profile.irradiance = power_profile.irradiance
    profile.scale = np.where(ok, scale, 1.0)
    t = np.where(ok, t0, 0.0).copy()
    for k in range(1, int(n_safe.max()) + 1 if n_safe.size else 1):
        active = k <= n_safe
        p_from = np.minimum((k - 1) * spacing, D)
        p_to = np.where(k == n_safe, D, np.minimum(k * spacing, D))
        hop = np.where(active, p_to - p_from, 0.0)
        t = t + hop / v_safe
        recharge = np.where(active & (k < n_safe), e_safe * hop / s_safe, 0.0)
        if np.any(recharge > 0):
            t = charge_end_time(recharge, t, profile)
    return np.where(ok, t - np.where(ok, t0, 0.0), np.nan)
