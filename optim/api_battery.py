"""The public API of the battery paper [1]: the battery mass that maximises E_A2G, hover time or throughput.

Part of :mod:`optim.api` (re-exported there and as ``optim.optimise_battery``); keywords carry their
unit as the command line's JSON columns do. Only the standard library is imported at start-up.

References
----------
.. [1] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing Available
   Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
   (its DOI is not recorded in the seed text).
.. [2] Y. Zeng, J. Xu, R. Zhang, "Energy Minimization for Wireless Communication With Rotary-Wing UAV",
   IEEE Trans. Wireless Commun. 18(4), 2329-2345, 2019, :doi:`10.1109/TWC.2019.2902559`.
"""

from __future__ import annotations

import math
from numbers import Real

from optim.api_defaults import (  # noqa: F401 (the caps re-exported)
    DEFAULTS, GRAVITY, MAX_DISTANCE_KM, MAX_HEIGHT_M, MAX_MASS_KG, SPEED_RANGE_M_S)
from optim.api_keywords import keyword_errors
from optim.errors import InputError



# ---- battery optimum ([1]) -----------------------------------------------------------------

def _check_battery(heights, numbers, accel_m_s2, energy_density_wh_kg, dc_efficiency, climb_speed_m_s, objective,
                   method):
    for name, value in list(numbers.items()) + [("height_m", h) for h in heights]:
        if not math.isfinite(value):
            raise InputError(f"got {value}, allowed: a finite number", parameter=name)
        if value <= 0:
            raise InputError(f"got {value:g}, allowed: > 0", parameter=name)
    for name, value, cap, unit in ([(n, numbers[n], MAX_MASS_KG, "kg") for n in ("airframe_mass_kg", "max_battery_mass_kg")]
                                   + [("height_m", h, MAX_HEIGHT_M, "m") for h in heights]):
        if value > cap:
            raise InputError(f"got {value:g} {unit}, allowed: (0, {cap:g}] {unit}", parameter=name)
    if numbers["distance_km"] > MAX_DISTANCE_KM:
        raise InputError(f"got {numbers['distance_km']:g} km, allowed: (0, {MAX_DISTANCE_KM:g}] km",
                         parameter="distance_km")
    low, high = SPEED_RANGE_M_S
    for name in ("speed_m_s", "climb_speed_m_s"):
        if not low <= numbers[name] <= high:
            raise InputError(f"got {numbers[name]:g} m/s, allowed: [{low:g}, {high:g}] m/s", parameter=name)
    if accel_m_s2 >= GRAVITY:
        raise InputError(f"got {accel_m_s2:g} m/s^2, allowed: < g = {GRAVITY:g} m/s^2 "
                         "(the deceleration thrust m(g - a) would vanish)", parameter="accel_m_s2")
    if energy_density_wh_kg > 1000.0:
        raise InputError(f"got {energy_density_wh_kg:g} Wh/kg, allowed: (0, 1000] Wh/kg",
                         parameter="energy_density_wh_kg")
    if dc_efficiency > 1.0:
        raise InputError(f"got {dc_efficiency:g}, allowed: (0, 1]", parameter="dc_efficiency")
    shortest = climb_speed_m_s ** 2 / accel_m_s2
    for h in heights:
        if h < shortest:
            raise InputError(f"{h:g} m leaves no cruise phase in the climb profile; allowed: "
                             f">= climb_speed^2 / accel = {shortest:g} m", parameter="height_m")
    if objective != "energy" and method == "qp":
        raise InputError(f"solves the quadratic E_A2G model only; objective '{objective}' needs bisection, approx "
                         "or ipopt", parameter="method", value="qp")


@keyword_errors
def optimise_battery(*, height_m=DEFAULTS["battery_height_m"], airframe_mass_kg=DEFAULTS["airframe_mass_kg"],
                     distance_km=DEFAULTS["battery_distance_km"], speed_m_s=DEFAULTS["speed_m_s"],
                     climb_speed_m_s=DEFAULTS["climb_speed_m_s"], accel_m_s2=DEFAULTS["accel_m_s2"],
                     energy_density_wh_kg=DEFAULTS["energy_density_wh_kg"], dc_efficiency=DEFAULTS["dc_efficiency"],
                     max_battery_mass_kg=DEFAULTS["max_battery_mass_kg"], objective="energy", method="bisection",
                     units="si", profile="round-trip"):
    """The battery mass that maximises E_A2G, hover time or throughput ([1], Eqs. 5-14).

    Parameters
    ----------
    height_m : float or sequence of float
        Flight height(s) H [m].
    airframe_mass_kg : float
        Mass without battery m0 [kg].
    distance_km : float
        Horizontal distance D of one leg [km].
    speed_m_s : float
        Horizontal speed V [m/s].
    climb_speed_m_s : float
        Vertical speed V_v [m/s].
    accel_m_s2 : float
        Vertical acceleration a, 0 < a < g [m/s^2].
    energy_density_wh_kg : float
        Battery specific energy [Wh/kg].
    dc_efficiency : float
        DC-DC efficiency in (0, 1] [-].
    max_battery_mass_kg : float
        Upper bound of the battery mass [kg].
    objective : {"energy", "hover-time", "throughput"}
        What to maximise [-].
    method : {"bisection", "approx", "ipopt", "qp"}
        Solver: exact bisection + Newton, Eq. 14, CasADi/IPOPT, cvxpy QP of Eq. 13 [-].
    units : {"si", "paper"}
        Transmit-power term of Eq. 5: SI (10 W) or the paper's literal 10^(40/10) [-].
    profile : {"round-trip", "one-way"}
        Mission profile [-].

    Returns
    -------
    pandas.DataFrame
        One row per height with the columns of ``optim battery --format json``;
        ``attrs["warnings"]`` names the heights where the approximate mass of ``approx`` or ``qp``
        delivers E_A2G < 0 although the exact optimum is feasible (status
        ``"approximation-infeasible"``) [-].
    """
    heights = [float(h) for h in ([height_m] if isinstance(height_m, Real) else height_m)]
    if not heights:
        raise InputError("allowed: at least one height", parameter="height_m")
    numbers = {"airframe_mass_kg": airframe_mass_kg, "distance_km": distance_km, "speed_m_s": speed_m_s,
               "climb_speed_m_s": climb_speed_m_s, "accel_m_s2": accel_m_s2,
               "energy_density_wh_kg": energy_density_wh_kg, "dc_efficiency": dc_efficiency,
               "max_battery_mass_kg": max_battery_mass_kg}
    numbers = {k: float(v) for k, v in numbers.items()}
    _check_battery(heights, numbers, accel_m_s2, energy_density_wh_kg, dc_efficiency, climb_speed_m_s, objective,
                   method)

    import numpy as np
    import pandas as pd

    from optim.design import battery
    from optim.model import energy, link, propulsion

    h = np.asarray(heights, dtype=float)
    mission = battery.Mission(
        height=h, airframe_mass=airframe_mass_kg, distance=distance_km * 1e3, speed=speed_m_s,
        climb_speed=climb_speed_m_s, acceleration=accel_m_s2, energy_density=energy_density_wh_kg * energy.WH_PER_KG,
        efficiency=dc_efficiency, max_battery_mass=max_battery_mass_kg, profile=profile,
    )
    result = battery.optimise(mission, method=method, objective=objective, units=units)
    p_hover = propulsion.hover_power(airframe_mass_kg + result.battery_mass, mission.rotor)
    e = result.e_a2g
    frame = pd.DataFrame({
        "height_m": h,
        "battery_mass_kg": result.battery_mass,
        "e_a2g_J": e,
        "hover_time_s": e / p_hover,
        "throughput_bits_per_Hz": link.achievable_rate(e, p_hover, h, units=units),
        "objective": objective,
        "method": result.method,
        "units": units,
        "status": result.status.astype(str),
        "at_bound": result.at_bound.astype(str),
        "iterations": result.iterations,
    })
    failed = h[result.status == battery.APPROXIMATION_INFEASIBLE]
    frame.attrs["warnings"] = [
        f"method {method}: at H = {', '.join(f'{x:g}' for x in failed)} m the mass of "
        f"{'Eq. 14' if method == 'approx' else 'the Eq. 13 QP'} gives E_A2G < 0 while the exact optimum (method "
        "bisection) is feasible: the approximation does not hold for these inputs (status "
        f"{battery.APPROXIMATION_INFEASIBLE})"] if failed.size else []
    return frame
