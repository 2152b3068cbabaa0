"""The simulated TJT of a design: the Fig. 2 protocol of the selection paper, discrete-event.

``tjt_h`` of a design is the closed-form journey time of the lead (Eq. 3 of [1] under a constant
sun, the lead's schedule of n flights and n - 1 recharges under a real sun). The makespan of the
simulated protocol (:func:`optim.model.schedule.simulate_chain`) is a different quantity and has
its own name, ``makespan_h``.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError
from optim.design.node_energy import travel_speed
from optim.model import chain, node

#: The slot convention of the design's simulated chain (:data:`optim.model.schedule.SLOT_RULES`): its n
#: hops of D / n, the default of ``optim simulate`` too, so both answer the same question [-].
SLOTS = "even"


def check_one_start(scenario):
    """Refuse a start window: the simulator schedules one departure (the scenario's ``start``).

    Parameters
    ----------
    scenario : Scenario
        The question [-].
    """
    if scenario.start_window is not None:
        raise InputError("only with {start} (one departure): the simulator schedules one journey, not the "
                         "starts of {start_window}", parameter="tjt", value="simulated", refs=("start", "start_window"))


def sun_profile(scenario):
    """The irradiance the simulator charges from, t = 0 at the departure [-].

    Under a real sun it is the search's own (:func:`optim.design.robust.real_sun`, built once and
    kept): the clear sky of the site with the panel's tilt, azimuth and clear-sky model, or the
    weather file's effective irradiance from ``start``; otherwise the constant sun.

    Parameters
    ----------
    scenario : Scenario
        The question (one start, :func:`check_one_start`) [-].

    Returns
    -------
    optim.model.solar.IrradianceProfile
        The profile [-].
    """
    from optim.design import robust
    from optim.model import solar

    if scenario.sun == "constant":
        return solar.ConstantIrradiance(solar.REFERENCE_IRRADIANCE * scenario.irradiance_ratio)
    check_one_start(scenario)
    return robust.real_sun(scenario).from_start(0)


def _power_profile(cells, cell_id, area, scenario, irradiance=None):
    from optim.model import solar

    cell = cells[cells["cell_id"] == cell_id].iloc[0]
    irradiance = sun_profile(scenario) if irradiance is None else irradiance
    return solar.PowerProfile(irradiance, cell["power_per_area"], area, scenario.charge_efficiency)


def simulated_makespan(row, drones, cells, scenario, airborne, irradiance=None):
    """Makespan of the Fig. 2 protocol for one design row, at most ``airborne`` drones in the air.

    The makespan of :func:`simulate_design` [s] (NaN for rotor entries).
    """
    result = simulate_design(row, drones, cells, scenario, airborne, irradiance)
    return np.nan if result is None else result.makespan


def simulate_design(row, drones, cells, scenario, airborne, irradiance=None):
    """The Fig. 2 protocol for one design row, at most ``airborne`` drones in the air.

    The design is simulated (:func:`optim.model.schedule.simulate_chain`) with its battery energy
    E_b, its travel speed v (:func:`optim.design.node_energy.travel_speed`, the scenario's
    ``payload_model``), its endurance E_b / P_v with P_v = P(m) v / v_0 (so a hop of D / n uses
    the node model's hop energy P(m) L / v_0 under either reading) and hops of D / n (slots
    :data:`SLOTS`, ``"even"``, the default of ``optim simulate``; the simulator's radio range set to
    the hop length, so its n is the design's whatever the design's hop limit).

    Parameters
    ----------
    row : namedtuple
        One row of a design table (:data:`DESIGN_COLUMNS`) [-].
    drones, cells : pandas.DataFrame
        Catalogs [-].
    scenario : Scenario
        The question (sun, distance, exponent) [-].
    airborne : int
        Most drones airborne at once K [-].
    irradiance : optim.model.solar.IrradianceProfile, optional
        The sun, t = 0 at the departure (:func:`sun_profile`, the default) [-].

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
    v, endurance = node_flight(d, row.total_mass_kg, e_b, scenario.payload, scenario.payload_model, scenario.exponent)
    profile = _power_profile(cells, row.cell_id, row.panel_area_cm2 * 1e-4, scenario, irradiance)
    return simulate.simulate_chain(scenario.distance, v, endurance, e_b, profile, airborne_limit=airborne,
                                   radio_range=scenario.distance / row.hops, slots=SLOTS)


def node_flight(drone, total_mass, battery_energy, payload, payload_model="speed", exponent=1.0):
    """Travel speed and endurance of a datasheet node of the design search, for the simulator.

    The speed is :func:`optim.design.node_energy.travel_speed` (the payload alone, the scenario's
    reading); the power is P(m) v / v_0 with P(m) the calibrated power at the node's whole mass
    (airframe, battery, payload and the panel where it has mass), so a hop of length L uses the
    node model's P(m) L / v_0 under either reading.

    Parameters
    ----------
    drone : pandas.Series
        Catalog row (SI) [-].
    total_mass : float
        Take-off mass of the node, NaN where unknown (then the datasheet mass) [kg].
    battery_energy : float
        Battery energy E_b [J].
    payload : float
        Payload per node [kg].
    payload_model : {"speed", "time"}
        The payload reading [-].
    exponent : float
        Mass exponent of the datasheet power model [-].

    Returns
    -------
    tuple of float
        ``(speed, endurance)`` [m/s], [s].
    """
    ratio = 1.0 if not np.isfinite(total_mass) else total_mass / drone["mass"]
    power = node.calibrated_power(ratio, drone["battery_energy"] / drone["flight_time"], exponent)
    v = float(travel_speed(drone["speed"], drone["mass"], payload, payload_model))
    return v, float(battery_energy / (power * v / drone["speed"]))


def simulated_lower_bound(designs, cells, scenario, irradiance=None):
    """A lower bound on the simulated makespan of each design [s].

    The lead drone alone flies D and, between its n flights, recharges at least the energy one
    hop uses, E_hop = (1 - r) E_b - E_A2G; under constant sun that takes E_hop / P_panel each,
    so the makespan is at least D / V + (n - 1) E_hop / P_panel. Under a real sun each recharge
    is integrated over the simulator's profile (``irradiance``, :func:`sun_profile` by default)
    from the time the lead lands.
    """
    from optim.model import solar

    n = designs["hops"].to_numpy(float)
    e_hop = (1.0 - scenario.reserve) * designs["battery_energy_Wh"].to_numpy(float) * 3600.0 \
        - designs["e_a2g_J"].to_numpy(float)
    e_hop = np.maximum(e_hop, 0.0)
    hop_time = designs["hop_length_km"].to_numpy(float) * 1e3 / designs["_speed"].to_numpy(float)
    ppa = cells.set_index("cell_id").loc[designs["cell_id"], "power_per_area"].to_numpy(float)
    area = designs["panel_area_cm2"].to_numpy(float) * 1e-4
    if scenario.sun == "constant":
        power = chain.panel_power(ppa, area, scenario.irradiance_ratio, scenario.charge_efficiency)
        return n * hop_time + (n - 1) * e_hop / power
    profile = solar.PowerProfile(sun_profile(scenario) if irradiance is None else irradiance, ppa, area,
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
        Feasible designs ranked by :func:`rank` [-].
    drones, cells : pandas.DataFrame
        Catalogs [-].
    scenario : Scenario
        The question; profile ``chain-hop`` only [-].
    airborne : int
        Most drones airborne at once K [-].
    top : int
        Designs to return [-].

    Returns
    -------
    tuple
        (designs, number of designs simulated) [-], [-]: the designs ranked, with a ``makespan_h``
        column [h].
    """
    if scenario.profile != "chain-hop":
        raise InputError("profile: the simulated TJT needs profile chain-hop (the simulator builds a one-way chain)")
    irradiance = sun_profile(scenario)  # one sun for the bound and every design simulated
    rows = best[best["model_kind"] == "datasheet"].copy()
    by_model = drones.set_index("model")
    rows["_speed"] = travel_speed(by_model["speed"].loc[rows["drone"]].to_numpy(float),
                                  by_model["mass"].loc[rows["drone"]].to_numpy(float), scenario.payload,
                                  scenario.payload_model)
    sims = []
    if scenario.objective == "tjt":
        bound = simulated_lower_bound(rows, cells, scenario, irradiance)
        order = np.argsort(bound, kind="stable")
        kth = np.inf
        for i in order:
            if bound[i] > kth * (1 + 1e-12):
                break
            row = rows.iloc[i]
            makespan = simulated_makespan(row, drones, cells, scenario, airborne, irradiance)
            sims.append((i, makespan))
            done = sorted(m for _, m in sims)
            if len(done) >= top:
                kth = done[top - 1]
        picked = sorted(sims, key=lambda t: (t[1], t[0]))[:top]
    else:
        picked = []
        for i in range(len(rows)):
            row = rows.iloc[i]
            makespan = simulated_makespan(row, drones, cells, scenario, airborne, irradiance)
            sims.append((i, makespan))
            if scenario.max_tjt is None or makespan <= scenario.max_tjt * (1 + 1e-12):
                picked.append((i, makespan))
            if len(picked) >= top:
                break
    out = rows.iloc[[i for i, _ in picked]].drop(columns="_speed").copy()
    out["makespan_h"] = [m / 3600.0 for _, m in picked]
    out["rank"] = np.arange(1, len(out) + 1)
    return out.reset_index(drop=True), len(sims)

