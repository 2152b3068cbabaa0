"""The datasheet chain model of the selection paper [1], Eqs. (1)-(11).

A relay chain of length D is built by n drones that leapfrog forward from a base station
(Fig. 2 of [1]); each lands after a flight of range s = v t_f and recharges from its solar panel
before it flies again. Every function here is pure, takes SI arrays and broadcasts, so a whole
drones x cells x distances x payloads grid is one call (see :func:`chain_grid`).

Two statements of [1] contradict its own tables; each is a named rule (seed notes 2 and 3):

``hops="ceil"`` (default)
    n = ceil(D / s), Eq. (2). Used by Tables 6-9 of [1].
``hops="paper"``
    n = floor(D / s) + 1: for drones whose range divides D exactly, Table 3 of [1] counts one
    charging cycle more than Eq. (2). Use it to reproduce Tables 3-5 to the printed digit.

``payload_model="speed"`` (default)
    With a payload the flight time is kept and the speed is reduced by m_d / (m_d + m_p), so
    the D / v term of Eq. (3) grows. This is the only reading that reproduces the TJT values
    printed in Tables 6 and 7 of [1], hence the default.
``payload_model="time"``
    The speed is kept and the flight time is reduced, as the text of Section 4 of [1] says
    (following Dorling et al.). The hop count n_p of Eq. (10) is the same under both readings;
    only the D / v term of Eq. (3) differs.

Both hop rules use a ceiling that is robust to floating-point noise: a quotient within
``1e-9`` (relative) of an integer counts as that integer, so that e.g. 23.33... km x 0.5 / 0.7
covers 100 km in exactly 6 hops.

One evaluation, one set of rules: :func:`chain_terms` composes the equations for a design and is
what ``rank``/``select`` (:func:`chain_grid`), the sweep kernel (:mod:`optim.design.fastchain`)
and the design search's checks call; the feasibility rules (unknown speed or mass, lift limit,
MTOW, max_tjt, budget, max_hops) and their reason strings live in :mod:`optim.model.feasibility`.

TJT (``tjt``, ``tjt_h`` everywhere): the lead's closed-form journey time, Eq. (3) under a
constant sun; under a real sun the lead's schedule of n flights and n - 1 recharges. A simulated
makespan (:mod:`optim.model.schedule`) is another quantity, named ``makespan``.

Radio bound: [1] sizes a hop by flight range alone. :func:`chain_grid` can bound it by a fixed
radio range (``max_hop_length``) or by the link budget of a radio module (``radio``, see
:func:`optim.model.link.radio_range_for`) for relays that land or hover; the hop is then
min(flight range, radio range), Eq. (3) keeps its form with that hop count, and the column
``hop_limit`` names the binding bound. Without a radio bound every result is as before.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError
from optim.model import feasibility

HOP_RULES = ("ceil", "paper")
PAYLOAD_MODELS = ("speed", "time")

#: Panel area the paper normalises every cell to (Table 2 of [1]) [m^2]: 100 cm^2.
PAPER_PANEL_AREA = 0.01
#: Charging-system cost the paper assumes (Section 4 of [1], Tables 8-9) [USD].
PAPER_CHARGING_SYSTEM_COST = 100.0
#: Largest price a chain is costed with: a charging system, a Wh of battery, a m2 of panel [USD, USD/Wh,
#: USD/m2]; a trillion dollars is more than any chain of small drones could cost, and a 1e308 price
#: overflowed the chain cost to inf.
MAX_PRICE_USD = 1e12
#: Relative distance to an integer below which D / s counts as that integer [-].
INTEGER_TOLERANCE = 1e-9


def _check_choice(name, value, allowed):
    if value not in allowed:
        raise InputError(f"allowed: {'|'.join(allowed)}", parameter=name, value=f"'{value}'")


def flight_range(speed, flight_time):
    """Range of one flight, s = v t_f ([1], Section 3 and the last column of Table 1).

    Parameters
    ----------
    speed : array_like
        Flight speed v [m/s].
    flight_time : array_like
        Flight time t_f [s].

    Returns
    -------
    numpy.ndarray
        Range s [m].
    """
    return np.asarray(speed, dtype=float) * np.asarray(flight_time, dtype=float)


def robust_ceil(quotient, tolerance=INTEGER_TOLERANCE):
    """Ceiling that treats values within ``tolerance`` (relative) of an integer as integers.

    Parameters
    ----------
    quotient : array_like
        Values to round up [-].
    tolerance : float
        Relative distance to the nearest integer below which that integer is taken [-].

    Returns
    -------
    numpy.ndarray
        ceil(quotient) with floating-point noise removed [-].
    """
    q = np.asarray(quotient, dtype=float)
    nearest = np.rint(q)
    near = np.abs(q - nearest) <= tolerance * np.maximum(1.0, np.abs(nearest))
    return np.where(near, nearest, np.ceil(q))


def hop_count(distance, hop_length, rule="ceil"):
    """Number of drones n needed to cover ``distance`` ([1] Eq. 2, or Table 3's rule).

    Parameters
    ----------
    distance : array_like
        Chain length D [m].
    hop_length : array_like
        Length of one hop, the flight range s = v t_f [m].
    rule : {"ceil", "paper"}
        ``"ceil"``: n = ceil(D / s) (Eq. 2). ``"paper"``: n = floor(D / s) + 1, the rule that
        reproduces Table 3 of [1] where s divides D exactly (seed note 2) [-].

    Returns
    -------
    numpy.ndarray
        Hop count n (float array; NaN where the hop length is NaN) [-].

    Notes
    -----
    .. math:: n = \\left\\lceil \\frac{D}{v t_f} \\right\\rceil \\qquad (2)
    """
    _check_choice("hops", rule, HOP_RULES)
    q = np.asarray(distance, dtype=float) / np.asarray(hop_length, dtype=float)
    if rule == "ceil":
        # at least one drone for any D > 0: robust_ceil alone rounds D/s <= 1e-9 down to 0
        n = robust_ceil(q)
        return np.where(q > 0, np.maximum(n, 1.0), n)
    # floor(q) + 1 with the same noise handling as robust_ceil
    nearest = np.rint(q)
    near = np.abs(q - nearest) <= INTEGER_TOLERANCE * np.maximum(1.0, np.abs(nearest))
    return np.where(near, nearest, np.floor(q)) + 1.0


def panel_power(power_per_area, panel_area=PAPER_PANEL_AREA, irradiance_ratio=1.0, charge_efficiency=1.0):
    """Charging power of a panel, P_c: the power its battery stores ([1] Eq. 4 with Table 2's normalisation).

    The one place the constant sun's stored power is computed: the design search, its sweeps
    and chain kernel, the real sun's power scale and the simulator all take it from here.

    Parameters
    ----------
    power_per_area : array_like
        Cell power per area at the 1000 W/m^2 reference (Table 2 of [1] gives it per 100 cm^2; the
        catalog loader converts) [W/m^2].
    panel_area : array_like
        Panel area; the paper's 100 cm^2 (0.01 m^2) by default [m^2].
    irradiance_ratio : array_like
        Irradiance relative to the reference; 1 is the paper's endless sunshine [-].
    charge_efficiency : array_like
        Fraction of the panel's power stored in the battery, in (0, 1]; 1 is the paper's [-].

    Returns
    -------
    numpy.ndarray
        Stored charging power [W].
    """
    return np.asarray(power_per_area, dtype=float) * panel_area * irradiance_ratio * charge_efficiency


def charge_time(battery_energy, charging_power):
    """Time for one full recharge, t_c = C_b U_b / P_c ([1] Eq. 4).

    Parameters
    ----------
    battery_energy : array_like
        Battery energy E_0 = C_b U_b [J].
    charging_power : array_like
        Panel power P_c [W].

    Returns
    -------
    numpy.ndarray
        Charge time t_c [s].

    Notes
    -----
    .. math:: t_c = \\frac{C_b U_b}{P_c} \\qquad (4)
    """
    return np.asarray(battery_energy, dtype=float) / np.asarray(charging_power, dtype=float)


def total_journey_time(distance, speed, hops, charge_time):
    """Total journey time of building the chain, TJT ([1] Eq. 3).

    Parameters
    ----------
    distance : array_like
        Chain length D [m].
    speed : array_like
        Flight speed v [m/s].
    hops : array_like
        Number of drones n [-].
    charge_time : array_like
        Charge time t_c of one battery [s].

    Returns
    -------
    numpy.ndarray
        TJT [s].

    Notes
    -----
    .. math:: TJT = \\frac{D}{v} + (n - 1) t_c \\qquad (3)
    """
    return (np.asarray(distance, dtype=float) / np.asarray(speed, dtype=float)
            + (np.asarray(hops, dtype=float) - 1.0) * np.asarray(charge_time, dtype=float))


def payload_range_ratio(drone_mass, payload_mass):
    """Flight range with payload over range without, s_1 / s_0 ([1] Eq. 8).

    Parameters
    ----------
    drone_mass : array_like
        Take-off mass of the drone without payload m_d [kg].
    payload_mass : array_like
        Payload m_p [kg].

    Returns
    -------
    numpy.ndarray
        s_1 / s_0 [-].

    Notes
    -----
    .. math:: \\frac{s_1}{s_0} = \\frac{m_d}{m_d + m_p} \\qquad (8)

    [1] applies Eq. (8) whatever the drone's lift limit; the chain model marks a design
    infeasible where a known lift limit is exceeded instead.
    """
    m_d = np.asarray(drone_mass, dtype=float)
    return m_d / (m_d + np.asarray(payload_mass, dtype=float))


def range_reduction(drone_mass, payload_mass):
    """Relative flight-range reduction R_d caused by a payload ([1] Eq. 9).

    Parameters
    ----------
    drone_mass : array_like
        Drone mass m_d [kg].
    payload_mass : array_like
        Payload m_p [kg].

    Returns
    -------
    numpy.ndarray
        R_d as a fraction (the paper prints it in percent) [-].

    Notes
    -----
    .. math:: R_d = 1 - \\frac{1}{1 + m_p / m_d} \\qquad (9)
    """
    return 1.0 - 1.0 / (1.0 + np.asarray(payload_mass, dtype=float) / np.asarray(drone_mass, dtype=float))


def payload_flight(speed, flight_time, ratio, model="speed"):
    """Speed and flight time with a payload under the chosen reading of [1] Section 4.

    Parameters
    ----------
    speed : array_like
        Speed without payload v_0 [m/s].
    flight_time : array_like
        Flight time without payload t_0 [s].
    ratio : array_like
        s_1 / s_0 from :func:`payload_range_ratio` [-].
    model : {"speed", "time"}
        Which factor the ratio shortens (see the module docstring) [-].

    Returns
    -------
    tuple of numpy.ndarray
        (speed v_1, flight time t_1) with v_1 t_1 = ratio v_0 t_0 ([1] Eq. 7) [m/s], [s].
    """
    _check_choice("payload_model", model, PAYLOAD_MODELS)
    v0 = np.asarray(speed, dtype=float)
    t0 = np.asarray(flight_time, dtype=float)
    r = np.asarray(ratio, dtype=float)
    if model == "speed":
        return v0 * r, t0 * np.ones_like(r)
    return v0 * np.ones_like(r), t0 * r


def chain_cost(hops, drone_price, charging_system_cost=PAPER_CHARGING_SYSTEM_COST):
    """Cost of the chain, c = n c_0 ([1] Eq. 11).

    Parameters
    ----------
    hops : array_like
        Number of drones n [-].
    drone_price : array_like
        Price of one drone without charging system, NaN where unknown [USD].
    charging_system_cost : array_like
        Cost of one charging system incl. its solar cells (100 USD in [1]) [USD].

    Returns
    -------
    numpy.ndarray
        Chain cost c, NaN where the price is unknown [USD].

    Notes
    -----
    .. math:: c = n c_0, \\quad c_0 = \\text{drone price} + \\text{charging system} \\qquad (11)
    """
    with np.errstate(over="ignore"):  # inf only for a hop count beyond any chain (D = 1e300 km)
        return np.asarray(hops, dtype=float) * (np.asarray(drone_price, dtype=float) + charging_system_cost)


def chain_terms(distance, speed, flight_time, drone_mass, payload, *, payload_model="speed", hops="ceil",
                hop_bound=None, drone_price=np.nan, charging_system_cost=PAPER_CHARGING_SYSTEM_COST,
                battery_energy=None, charging_power=None):
    """Eqs. (2)-(4) and (7)-(11) of [1] composed for one design: the one chain evaluation.

    ``rank``/``select`` (:func:`chain_grid`), the sweep kernel (:mod:`optim.design.fastchain`)
    and the checks of the design search all go through this function, so one question gets one
    hop count, TJT and cost whichever command asks it.

    Parameters
    ----------
    distance : array_like
        Chain length D [m].
    speed : array_like
        Datasheet speed without payload v_0 [m/s].
    flight_time : array_like
        Datasheet flight time without payload t_0 [s].
    drone_mass : array_like
        Take-off mass without payload m_d (NaN where unknown; unused without payload) [kg].
    payload : array_like
        Payload per drone m_p [kg].
    payload_model : {"speed", "time"}
        Reading of Section 4 of [1] (:func:`payload_flight`) [-].
    hops : {"ceil", "paper"}
        Hop-count rule (:func:`hop_count`) [-].
    hop_bound : float, optional
        Upper bound on the hop length, e.g. a radio range (None: flight range only) [m].
    drone_price : array_like
        Price of one drone, NaN where unknown [USD].
    charging_system_cost : float
        Charging system per drone [USD].
    battery_energy : array_like, optional
        Battery energy E_0 (with ``charging_power`` the charge time and TJT are computed) [J].
    charging_power : array_like, optional
        Panel power P_c [W].

    Returns
    -------
    dict
        ``range_ratio`` [-] (1 without payload), ``speed`` [m/s] and ``flight_time`` [s] with the
        payload, ``flight_range`` [m] (v t_f), ``hop_length`` [m] (bounded), ``hops`` [-],
        ``flight_s`` D / v [s], ``cost`` [USD]; with the battery energy and charging power also
        ``charging_power`` [W], ``charge_time`` [s] and ``tjt`` (Eq. 3) [s].
    """
    m_p = np.asarray(payload, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(m_p > 0, payload_range_ratio(drone_mass, m_p), 1.0)
        v, t_f = payload_flight(speed, flight_time, ratio, payload_model)
        free = flight_range(v, t_f)
        hop_length = free if hop_bound is None else np.minimum(free, hop_bound)
        n = hop_count(distance, hop_length, hops)
        out = {"range_ratio": ratio, "speed": v, "flight_time": t_f, "flight_range": free, "hop_length": hop_length,
               "hops": n, "flight_s": np.asarray(distance, dtype=float) / v,
               "cost": chain_cost(n, drone_price, charging_system_cost)}
        if battery_energy is not None and charging_power is not None:
            t_c = charge_time(battery_energy, charging_power)
            out.update(charging_power=np.asarray(charging_power, dtype=float), charge_time=t_c,
                       tjt=total_journey_time(distance, v, n, t_c))
    return out


#: Columns of :func:`chain_grid`, in order, with units.
CHAIN_COLUMNS = {
    "drone_id": "[-] catalog id",
    "model": "[-] vendor and model",
    "cell_id": "[-] cell id",
    "distance": "[m] chain length D",
    "payload": "[kg] payload m_p per drone",
    "range_ratio": "[-] s_1/s_0 (Eq. 8), 1 without payload",
    "speed": "[m/s] flight speed used in the D/v term",
    "flight_time": "[s] flight time of one hop",
    "hop_length": "[m] range of one flight (with payload)",
    "hops": "[-] number of drones n (Eq. 2 or 10)",
    "charging_power": "[W] panel power P_c",
    "charge_time": "[s] t_c (Eq. 4)",
    "tjt": "[s] total journey time (Eq. 3)",
    "cost_usd": "[USD] chain cost (Eq. 11), NaN where the price is unknown",
    "status": "[-] ok | skipped | infeasible",
    "reason": "[-] why a design is skipped or infeasible ('' when ok)",
    "hop_limit": "[-] flight | radio: the bound that sets the hop length",
}

#: Extra columns of :func:`chain_grid` when a radio bound is on (``max_hop_length`` or ``radio``).
RADIO_CHAIN_COLUMNS = {
    "flight_range": "[m] range of one flight (with payload), before the radio bound",
    "radio_range": "[m] largest hop the radio allows (fixed, or the link budget capped by the horizon)",
    "horizon_limited": "[-] True where the radio horizon, not the link budget, sets radio_range",
    "throughput_bps": "[bit/s] slowest hop's Shannon rate x relay factor (NaN without a radio budget)",
}
#: Extra columns of :func:`chain_grid` for hovering relays (``relay="hover"``).
HOVER_CHAIN_COLUMNS = {
    "hover_power": "[W] hover power proxy E_0/t_f (+ transmit power with a radio)",
    "hover_endurance": "[s] how long a fully charged relay hovers",
}


def chain_grid(drones, cells, distance, payload=0.0, *, hops="ceil", payload_model="speed",
               panel_area=PAPER_PANEL_AREA, charging_system_cost=PAPER_CHARGING_SYSTEM_COST,
               max_hop_length=None, radio=None, relay="ground", antenna_height=0.3, hover_height=100.0,
               relay_factor=0.5, link_model=None, earth_radius_factor=4.0 / 3.0):
    """Evaluate the chain model on the full grid drones x cells x distances x payloads.

    Parameters
    ----------
    drones : pandas.DataFrame
        Drone catalog from :func:`optim.catalog.load_drones` (SI columns) [-].
    cells : pandas.DataFrame
        Cell catalog from :func:`optim.catalog.load_cells` [-].
    distance : float or array_like
        Chain length(s) D [m].
    payload : float or array_like
        Payload mass(es) m_p per drone [kg].
    hops : {"ceil", "paper"}
        Hop-count rule, see :func:`hop_count` [-].
    payload_model : {"speed", "time"}
        Reading of Section 4 of [1], see :func:`payload_flight` [-].
    panel_area : float
        Panel area per drone; 100 cm^2 as in [1] by default [m^2].
    charging_system_cost : float
        Charging-system cost per drone [USD].
    max_hop_length : float, optional
        Fixed radio range, an upper bound on the hop length; None for none [m].
    radio : optim.model.link.RadioParameters or str, optional
        Radio (or module name, ``"default"``) whose link budget bounds the hop length
        (:func:`optim.model.link.radio_range_for`); None (default) for no link budget [-].
    relay : {"ground", "hover"}
        Relays land to charge (two-ray link between antennas ``antenna_height`` above the
        ground) or hover at ``hover_height`` (air-to-ground link; hover power and endurance
        reported) [-].
    antenna_height : float
        Antenna height of a landed node [m].
    hover_height : float
        Height of a hovering relay [m].
    relay_factor : float
        Half-duplex relay factor of the throughput, in (0, 1] [-].
    link_model : str, optional
        Path-loss model overriding the placement's (see :data:`optim.model.link.LINK_MODELS`) [-].
    earth_radius_factor : float
        k of the radio horizon, 4/3 by default [-].

    Returns
    -------
    pandas.DataFrame
        One row per (drone, cell, distance, payload), drone-major, with the columns of
        :data:`CHAIN_COLUMNS`; with a radio bound also :data:`RADIO_CHAIN_COLUMNS`, and for hovering
        relays :data:`HOVER_CHAIN_COLUMNS`. Drones without a speed are ``skipped`` (Table 1 has
        gaps); with a payload, drones without a mass are ``skipped`` (Eq. 8 needs it); a payload
        above a known lift limit or take-off mass limit is ``infeasible`` [-].

    Notes
    -----
    The hop length is min(flight range, radio range); ``hop_limit`` is ``radio`` where the
    radio range is strictly shorter, else ``flight``. Eq. (3) keeps its form with that hop
    count. The throughput uses the longest hop, min(hop length, D).
    """
    import pandas as pd

    distance = np.atleast_1d(np.asarray(distance, dtype=float))
    payload = np.atleast_1d(np.asarray(payload, dtype=float))
    if np.any(~np.isfinite(distance) | (distance <= 0)):
        raise InputError("allowed: a finite length > 0", parameter="distance")
    if np.any(~np.isfinite(payload) | (payload < 0)):
        raise InputError("allowed: a finite mass >= 0", parameter="payload")
    radio_on = max_hop_length is not None or radio is not None
    bound = np.inf
    if max_hop_length is not None:
        if not (np.isfinite(max_hop_length) and max_hop_length > 0):
            raise InputError(f"got {max_hop_length:g} m, allowed: a finite length > 0", parameter="max_hop_length")
        bound = float(max_hop_length)
    horizon_limited = np.zeros((), dtype=bool)
    if radio is not None or relay != "ground":
        from optim.model import radio as link

        model, ht, hr = link.relay_geometry(relay, antenna_height, hover_height)
        link.check_heights(antenna_height=antenna_height, hover_height=hover_height)
        model = link_model or model
    if radio is not None:
        radio = link.radio_module(radio)
        budget = link.link_range(radio, model, ht, hr, earth_radius_factor=earth_radius_factor)
        link.require_range(budget.distance, radio, model, relay, antenna_height, hover_height)
        horizon_limited = np.asarray(budget.horizon_limited & (budget.distance < bound))
        bound = min(bound, float(budget.distance))
    nd, nc, nD, nP = len(drones), len(cells), distance.size, payload.size
    shape = (nd, nc, nD, nP)

    def grid(values, axis):
        v = np.asarray(values)
        s = [1, 1, 1, 1]
        s[axis] = v.size
        return np.broadcast_to(v.reshape(s), shape)

    speed0 = grid(drones["speed"].to_numpy(float), 0)
    time0 = grid(drones["flight_time"].to_numpy(float), 0)
    mass = grid(drones["mass"].to_numpy(float), 0)
    energy = grid(drones["battery_energy"].to_numpy(float), 0)
    price = grid(drones["price_usd"].to_numpy(float), 0)
    lift = grid(drones["max_payload"].to_numpy(float), 0)
    mtow = grid(drones["max_takeoff_mass"].to_numpy(float), 0)
    ppa = grid(cells["power_per_area"].to_numpy(float), 1)
    D = grid(distance, 2)
    m_p = grid(payload, 3)

    t = chain_terms(D, speed0, time0, mass, m_p, payload_model=payload_model, hops=hops,
                    hop_bound=bound if radio_on else None, drone_price=price,
                    charging_system_cost=charging_system_cost, battery_energy=energy,
                    charging_power=panel_power(ppa, panel_area))
    ratio, speed, ftime, free_range = t["range_ratio"], t["speed"], t["flight_time"], t["flight_range"]
    hop_length, n, p_c, t_c, tjt, cost = (t[k] for k in ("hop_length", "hops", "charging_power", "charge_time",
                                                          "tjt", "cost"))
    limit = np.where(bound < free_range, "radio", "flight").astype(object)
    status, reason = feasibility.classify(feasibility.catalog_masks(speed0, mass, lift, mtow, m_p), shape)
    skipped = status == "skipped"
    throughput = np.full(shape, np.nan)
    if radio is not None:
        from optim.model.relay import chain_throughput

        throughput = chain_throughput(np.minimum(hop_length, D), n, radio, relay, antenna_height, hover_height,
                                      relay_factor, model=link_model)
    if relay != "ground":
        from optim.model.relay import datasheet_hover_power, hover_endurance

        p_hover = datasheet_hover_power(energy, ftime)
        t_hover = hover_endurance(energy, p_hover, None if radio is None else radio.transmit_power_dBm)
        if radio is not None:
            p_hover = energy / t_hover
    for arr in (n, t_c, tjt, cost, hop_length, speed, throughput):
        arr[skipped] = np.nan

    flat = lambda a: np.asarray(a).reshape(-1)  # noqa: E731
    frame = pd.DataFrame({
        "drone_id": flat(grid(drones["drone_id"].to_numpy(), 0)),
        "model": flat(grid(drones["model"].to_numpy(object), 0)),
        "cell_id": flat(grid(cells["cell_id"].to_numpy(), 1)),
        "distance": flat(D),
        "payload": flat(m_p),
        "range_ratio": flat(ratio),
        "speed": flat(speed),
        "flight_time": flat(ftime),
        "hop_length": flat(hop_length),
        "hops": flat(n),
        "charging_power": flat(p_c),
        "charge_time": flat(t_c),
        "tjt": flat(tjt),
        "cost_usd": flat(cost),
        "status": flat(status),
        "reason": flat(reason),
        "hop_limit": flat(np.broadcast_to(limit, shape)),
    })
    if radio_on:
        frame["flight_range"] = flat(np.where(skipped, np.nan, free_range))
        frame["radio_range"] = bound
        frame["horizon_limited"] = bool(horizon_limited)
        frame["throughput_bps"] = flat(throughput)
    if relay != "ground":
        frame["hover_power"] = flat(np.where(skipped, np.nan, p_hover))
        frame["hover_endurance"] = flat(np.where(skipped, np.nan, t_hover))
    frame["model"] = frame["model"].astype("str")
    return frame
