"""The simulator's drone and panel: speed, flight time and panel mass of :func:`optim.simulate_chain`.

Split from :mod:`optim.api_run`. ``panel_model="paper"`` (the default of ``simulate_chain``)
counts the panel as [1] and ``rank`` do: no mass; ``"catalog"`` weighs it as the design search
does (:func:`optim.design.search.panel_mass`) and flies the node model of the search
(:func:`optim.design.simulated.node_flight`), so the simulation is the design of ``run_design``.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

from optim.errors import InputError

#: Panel models of :func:`optim.simulate_chain` [-].
PANEL_MODELS = ("paper", "catalog")


def _power_profile(cell, *, sun, irradiance_w_m2, site, start, clear_sky_model, tilt_deg, azimuth_deg,
                   irradiance_csv, panel_area_cm2, charge_efficiency, real=None):
    from optim import solar_io
    from optim.model import solar

    area = panel_area_cm2 * 1e-4
    if real is not None:  # weather or a start window: the simulation starts at the first start
        return solar.PowerProfile(real.from_start(0), float(cell["power_per_area"]), area, charge_efficiency)
    if sun == "constant":
        if site is not None or start is not None:
            raise InputError("only with {sun} clear-sky" + ("" if site is not None else ", series or weather"),
                             parameter="site" if site is not None else "start", refs=("sun",))
        irradiance = solar.ConstantIrradiance(irradiance_w_m2)
    elif sun == "clear-sky":
        if site is None or start is None:
            raise InputError("{sun} clear-sky needs {site} LAT,LON[,ALT] and {start} ISO-DATETIME",
                             parameter="site" if site is None else "start", refs=("sun", "site", "start"))
        where = solar_io.parse_site(site, model=clear_sky_model, tilt=tilt_deg, azimuth=azimuth_deg)
        irradiance = solar.ClearSkyIrradiance(where, solar_io.parse_time(start))
    else:
        if not irradiance_csv:
            raise InputError("needs {irradiance_csv} PATH", parameter="sun", value="series",
                             refs=("irradiance_csv",))
        irradiance = solar_io.read_irradiance_csv(irradiance_csv, start=solar_io.parse_time(start) if start else None)
    return solar.PowerProfile(irradiance, float(cell["power_per_area"]), area, charge_efficiency)


def payload_flight(drone, payload_kg, payload_model="speed", panel_kg=0.0, panel_area_cm2=None):
    """Speed [m/s] and flight time [s] of a catalog drone carrying a payload (Eqs. 8-9 of [1]).

    Checks that the drone can carry it: a known mass, within the lift limit and the take-off
    mass limit of the catalog, the panel's mass ``panel_kg`` counted in the load (as the design
    search counts it under ``panel_model="catalog"``). With a panel mass the node is the design
    search's (:func:`optim.design.simulated.node_flight`): the payload sets the speed, the whole
    mass the power. A load the payload alone would pass is refused naming the panel (its area,
    or the panel model where the drone has no mass), not the payload.

    Parameters
    ----------
    drone : pandas.Series
        One row of the drone catalog (SI) [-].
    payload_kg : float
        Payload [kg].
    payload_model : {"speed", "time"}
        Which of speed or flight time the payload shortens [-].
    panel_kg : float
        Mass of the panel, 0 where it is not counted [kg].
    panel_area_cm2 : float, optional
        Area of that panel, named in the message when the panel makes the load too heavy [cm^2].

    Returns
    -------
    tuple of float
        ``(speed, flight_time)`` [m/s], [s].
    """
    from optim.model import chain, feasibility

    name = f"drone {int(drone['drone_id'])} ({drone['model']})"
    speed, flight_time, mass = float(drone["speed"]), float(drone["flight_time"]), float(drone["mass"])
    limit, mtow = float(drone["max_payload"]), float(drone["max_takeoff_mass"])
    load = payload_kg + panel_kg
    masks = feasibility.catalog_masks(speed, mass, limit, mtow, load)
    alone = feasibility.catalog_masks(speed, mass, limit, mtow, payload_kg)  # is the payload itself to blame?
    figures = {"over_lift": f"{limit:g} kg", "over_mtow": f"{mtow:g} kg, drone {mass:g} kg",
               "lift_unverified": f"no lift limit in the catalog; allowed: <= {feasibility.ASSUMED_LIFT:g} kg, or a "
                                  "catalog that gives max_payload_kg or max_takeoff_mass_kg"}
    for rule in ("no_speed", "no_mass", "over_lift", "over_mtow", "lift_unverified"):  # the table's order, words
        if masks[rule]:
            reason = feasibility.REASONS[rule] + (f" ({figures[rule]})" if rule in figures else "")
            if rule == "no_speed":
                raise InputError(f"{name} has no speed in the catalog: {reason}", parameter="drone",
                                 value=drone.get("_key", drone["drone_id"]))
            panel = f" with its {panel_kg:g} kg panel (panel_model catalog)" if panel_kg > 0 else ""
            if panel and not alone[rule]:  # the payload alone passes: the panel's mass is the load to cut
                blamed = ("panel_model", "catalog") if rule == "no_mass" or panel_area_cm2 is None else (
                    "panel_area_cm2", f"{panel_area_cm2:g}")
                raise InputError(f"{name}{panel}: {reason}", parameter=blamed[0], value=blamed[1])
            raise InputError(f"{name}{panel}: {reason}", parameter="payload_kg", value=f"{payload_kg:g}")
    if panel_kg > 0:
        from optim.design.simulated import node_flight

        return node_flight(drone, mass + load, float(drone["battery_energy"]), payload_kg, payload_model)
    if payload_kg <= 0:
        return speed, flight_time
    v, tf = chain.payload_flight(speed, flight_time, chain.payload_range_ratio(mass, payload_kg), payload_model)
    return float(v), float(tf)


def drone_flight(drone, cell, payload_kg, payload_model, panel_model, panel_area_cm2, cells):
    """Speed, flight time and panel mass of the simulated drone under a panel model.

    Parameters
    ----------
    drone : pandas.Series
        Catalog row of the drone (SI) [-].
    cell : pandas.Series
        Catalog row of the cell [-].
    payload_kg : float
        Payload [kg].
    payload_model : {"speed", "time"}
        The payload reading [-].
    panel_model : {"paper", "catalog"}
        No panel mass (as [1]), or the cell catalog's, as the design search weighs it [-].
    panel_area_cm2 : float
        Panel area [cm^2].
    cells : pandas.DataFrame
        The cell catalog [-].

    Returns
    -------
    tuple of float
        ``(speed, flight_time, panel_mass)`` [m/s], [s], [kg].
    """
    from optim.api_keywords import check_choice
    from optim.design.search import Scenario, panel_mass

    check_choice("panel_model", panel_model, PANEL_MODELS)
    mass = panel_mass(cells, int(cell["cell_id"]), panel_area_cm2 * 1e-4, Scenario(panel_model=panel_model))
    speed, flight_time = payload_flight(drone, payload_kg, payload_model, panel_kg=mass, panel_area_cm2=panel_area_cm2)
    return speed, flight_time, mass
