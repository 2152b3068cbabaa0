"""``optim simulate``: discrete-event simulation of building one chain (Fig. 2 of [1]), real sun optional."""

from __future__ import annotations

from optim.cli._common import add_catalogs, add_format, fraction, non_negative, positive, positive_int


def register(sub):
    p = sub.add_parser(
        "simulate", help="simulate building one chain: schedule, makespan vs Eq. 3, Gantt chart",
        description="Simulate the chain-building protocol of Fig. 2 of the selection paper for one "
                    "drone and cell: drones leapfrog from the base station, land and recharge from "
                    "their panels; at most K are airborne. Under constant sun with K large the "
                    "makespan equals Eq. 3; clear sky (pvlib) or a measured irradiance series "
                    "adds nights.",
    )
    p.add_argument("--drone", required=True, metavar="ID|NAME", help="drone id or model name")
    p.add_argument("--cell", type=int, required=True, metavar="ID", help="solar cell id")
    p.add_argument("--distance", type=positive, required=True, metavar="KM", help="chain length")
    p.add_argument("--payload", type=non_negative, default=0.0, metavar="KG", help="payload per drone (default 0)")
    p.add_argument("--payload-model", choices=("speed", "time"), default="speed",
                   help="a payload shortens the speed (default) or the flight time")
    p.add_argument("--hops", choices=("ceil", "paper"), default="ceil", help="hop-count rule (default ceil, Eq. 2)")
    p.add_argument("--airborne", type=int, default=1, metavar="K",
                   help="most drones airborne at once (default 1, as in the paper; K >= the hop count removes the limit)")
    p.add_argument("--radio-range-km", type=positive, metavar="R", help="radio range (default: the flight range)")
    p.add_argument("--departure-energy", choices=("full", "hop"), default="full",
                   help="a drone leaves with a full battery (default) or the hop's energy")
    p.add_argument("--sun", choices=("constant", "clear-sky", "series"), default="constant",
                   help="constant sun (default), pvlib clear sky at --site, or --irradiance CSV")
    p.add_argument("--irradiance-W-m2", dest="irradiance", type=positive, default=1000.0, metavar="G",
                   help="constant-sun irradiance (default 1000 W/m2)")
    p.add_argument("--site", metavar="LAT,LON[,ALT]", help="site for clear sky (degrees, metres)")
    p.add_argument("--start", metavar="ISO-DATETIME", help="first take-off (ISO-8601; UTC if no offset)")
    p.add_argument("--clear-sky-model", choices=("ineichen", "haurwitz", "simplified_solis"),
                   default="ineichen", help="clear-sky model (default ineichen)")
    p.add_argument("--tilt", type=non_negative, default=0.0, metavar="DEG", help="panel tilt (default 0, flat)")
    p.add_argument("--azimuth", type=non_negative, default=180.0, metavar="DEG", help="panel azimuth (default 180, south)")
    p.add_argument("--irradiance-csv", metavar="PATH",
                   help="irradiance series CSV (time, poa_W_m2 or ghi_W_m2); implies --sun series")
    p.add_argument("--panel-area", type=positive, default=100.0, metavar="CM2", help="panel area (default 100 cm2)")
    p.add_argument("--charge-efficiency", type=fraction, default=1.0, metavar="F", help="charge efficiency (default 1)")
    p.add_argument("--gantt", metavar="PNG", help="write a Gantt chart of the schedule")
    add_catalogs(p)
    add_format(p)
    p.set_defaults(run=run)


def _profile(args, cell):
    from optim.model import solar
    from optim.errors import InputError

    sun = "series" if args.irradiance_csv else args.sun
    area = args.panel_area * 1e-4
    if sun == "constant":
        if args.site or args.start:
            raise InputError("--site/--start need --sun clear-sky")
        irradiance = solar.ConstantIrradiance(args.irradiance)
    elif sun == "clear-sky":
        if not args.site or not args.start:
            raise InputError("--sun clear-sky needs --site LAT,LON[,ALT] and --start ISO-DATETIME")
        site = solar.parse_site(args.site, model=args.clear_sky_model, tilt=args.tilt, azimuth=args.azimuth)
        irradiance = solar.ClearSkyIrradiance(site, solar.parse_time(args.start))
    else:
        if not args.irradiance_csv:
            raise InputError("--sun series needs --irradiance-csv PATH")
        start = solar.parse_time(args.start) if args.start else None
        irradiance = solar.read_irradiance_csv(args.irradiance_csv, start=start)
    return solar.PowerProfile(irradiance, float(cell["power_per_area"]), area, args.charge_efficiency)


def run(args):
    import math

    from optim import catalog
    from optim.model import chain
    from optim.cli import tables as report
    from optim.errors import InputError
    from optim.model.schedule import gantt_chart, simulate_chain

    if args.airborne is not None and args.airborne < 1:
        raise InputError(f"--airborne {args.airborne}: allowed: an integer >= 1")
    drones = catalog.drones(args.drones)
    cells = catalog.cells(args.cells)
    drone = catalog.find_drone(drones, args.drone)
    cell = catalog.find_cell(cells, args.cell)
    name = f"drone {int(drone['drone_id'])} ({drone['model']})"
    speed, flight_time = float(drone["speed"]), float(drone["flight_time"])
    if not math.isfinite(speed):
        raise InputError(f"--drone {args.drone}: {name} has no speed in the catalog: range unknown")
    if args.payload > 0:
        mass = float(drone["mass"])
        if not math.isfinite(mass):
            raise InputError(f"--payload {args.payload:g}: {name} has no mass in the catalog; "
                             "Eq. 8 needs it to reduce the range")
        for limit, what in ((float(drone["max_payload"]), "lift limit"),):
            if math.isfinite(limit) and args.payload > limit:
                raise InputError(f"--payload {args.payload:g}: above the {what} of {name} ({limit:g} kg): it cannot fly")
        mtow = float(drone["max_takeoff_mass"])
        if math.isfinite(mtow) and mass + args.payload > mtow:
            raise InputError(f"--payload {args.payload:g}: {name} would exceed its take-off mass limit ({mtow:g} kg)")
        ratio = chain.payload_range_ratio(mass, args.payload)
        v, tf = chain.payload_flight(speed, flight_time, ratio, args.payload_model)
        speed, flight_time = float(v), float(tf)
    profile = _profile(args, cell)
    radio = None if args.radio_range_km is None else args.radio_range_km * 1e3
    result = simulate_chain(args.distance * 1e3, speed, flight_time, float(drone["battery_energy"]), profile,
                            hops=args.hops, airborne_limit=args.airborne, radio_range=radio,
                            departure_energy=args.departure_energy)
    if args.gantt:
        gantt_chart(result, args.gantt, title=(
            f"{drone['model']}, cell {args.cell}, D = {args.distance:g} km, K = {result.airborne_limit}: "
            f"makespan {result.makespan_h:.2f} h (TJT: {result.tjt_h:.2f} h)"))
    summary = {
        "drone_id": int(drone["drone_id"]), "model": str(drone["model"]), "cell_id": int(cell["cell_id"]),
        "distance_km": args.distance, "payload_kg": args.payload, "hops": result.hops,
        "flights": result.flights, "airborne_limit": result.airborne_limit,
        "slot_spacing_km": result.slot_spacing / 1e3, "radio_range_km": result.radio_range / 1e3,
        "sun": "series" if args.irradiance_csv else args.sun,
        "start": None if result.start is None else result.start.isoformat(),
        "makespan_h": result.makespan_h, "tjt_h": result.tjt_h, "peak_sun_tjt_h": result.peak_sun_tjt_h,
        "difference_h": result.makespan_h - result.tjt_h,
    }
    if args.format == "json":
        print(report.to_json({**summary, "schedule": report.records(result.schedule)}))
    else:
        import pandas as pd

        report.emit(pd.DataFrame([summary]).drop(columns=["start"]), "csv" if args.format == "csv" else "table",
                    floatfmt="{:.4f}", title=f"Simulated chain: {name}, cell {args.cell}")
        if args.format == "table":
            print()
            sched = result.schedule.assign(start_h=result.schedule["start_s"] / 3600,
                                           end_h=result.schedule["end_s"] / 3600,
                                           from_km=result.schedule["from_m"] / 1e3,
                                           to_km=result.schedule["to_m"] / 1e3)
            cols = ["drone", "kind", "start_h", "end_h", "from_km", "to_km", "energy_start_J", "energy_end_J"]
            report.emit(sched[cols], "table", floatfmt="{:.3f}", title="Schedule")
    return 0
