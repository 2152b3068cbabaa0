"""``optim battery``: the battery mass that maximises E_A2G, hover time or throughput.

Reproduces the optimisation of Yan, Yang, Chen, Fahmy, "Optimum Battery Weight for
Maximizing Available Energy in UAV-Enabled Wireless Communications" (IEEE Wireless Commun.
Lett.) for the rotor of Zeng et al. 2019, Table I. Only the standard library is imported at
start-up; numpy and the solvers are imported inside :func:`run`.
"""

from __future__ import annotations

import math

GRAVITY = 9.8  # m/s^2, as in the battery paper

HELP = "optimum battery mass for E_A2G, hover time or throughput (battery-weight paper)"


def register(subparsers):
    from optim.cli._common import add_format

    p = subparsers.add_parser(
        "battery", help=HELP, description=HELP + ". Masses in kg, heights in m, distance in km.",
    )
    p.add_argument("--airframe-mass", metavar="KG", type=float, default=5.5,
                   help="mass without battery m0 (default 5.5)")
    p.add_argument("--height", metavar="M", type=float, nargs="+", default=[100.0, 300.0, 500.0],
                   help="flight height(s) H (default 100 300 500)")
    p.add_argument("--distance", metavar="KM", type=float, default=40.0,
                   help="horizontal distance D of one leg (default 40)")
    p.add_argument("--speed", metavar="M/S", type=float, default=25.0, help="horizontal speed V (default 25)")
    p.add_argument("--climb-speed", metavar="M/S", type=float, default=4.0,
                   help="vertical speed V_v (default 4)")
    p.add_argument("--accel", metavar="M/S2", type=float, default=2.0,
                   help="vertical acceleration a, 0 < a < g (default 2)")
    p.add_argument("--energy-density", metavar="WH/KG", type=float, default=150.0,
                   help="battery specific energy (default 150)")
    p.add_argument("--dc-efficiency", metavar="FRACTION", type=float, default=0.9,
                   help="DC-DC efficiency in (0, 1] (default 0.9)")
    p.add_argument("--max-battery-mass", metavar="KG", type=float, default=20.0,
                   help="upper bound of the battery mass (default 20)")
    p.add_argument("--objective", choices=("energy", "hover-time", "throughput"), default="energy",
                   help="what to maximise (default energy)")
    p.add_argument("--method", choices=("bisection", "approx", "ipopt", "qp"), default="bisection",
                   help="solver: exact bisection + Newton, Eq. 14, CasADi/IPOPT, cvxpy QP of Eq. 13 "
                        "(default bisection)")
    p.add_argument("--units", choices=("si", "paper"), default="si",
                   help="transmit-power term of Eq. 5: consistent SI (10 W) or the paper's literal "
                        "10^(40/10) (default si)")
    p.add_argument("--profile", choices=("round-trip", "one-way"), default="round-trip",
                   help="mission profile (default round-trip, as in the paper)")
    add_format(p)
    p.set_defaults(run=run)
    return p


def _validate(args):
    from optim.errors import InputError

    def finite(option, value):
        if not math.isfinite(value):
            raise InputError(f"{option}: got {value}, allowed: a finite number")

    checks = [("--airframe-mass", args.airframe_mass), ("--distance", args.distance), ("--speed", args.speed),
              ("--climb-speed", args.climb_speed), ("--accel", args.accel),
              ("--energy-density", args.energy_density), ("--dc-efficiency", args.dc_efficiency),
              ("--max-battery-mass", args.max_battery_mass)]
    checks += [("--height", h) for h in args.height]
    for option, value in checks:
        finite(option, value)
        if value <= 0:
            raise InputError(f"{option}: got {value:g}, allowed: > 0")
    if args.accel >= GRAVITY:
        raise InputError(f"--accel: got {args.accel:g} m/s^2, allowed: < g = {GRAVITY:g} m/s^2 "
                         "(the deceleration thrust m(g - a) would vanish)")
    if args.energy_density > 1000.0:
        raise InputError(f"--energy-density: got {args.energy_density:g} Wh/kg, allowed: (0, 1000] Wh/kg")
    if args.dc_efficiency > 1.0:
        raise InputError(f"--dc-efficiency: got {args.dc_efficiency:g}, allowed: (0, 1]")
    shortest = args.climb_speed ** 2 / args.accel
    for h in args.height:
        if h < shortest:
            raise InputError(f"--height: {h:g} m leaves no cruise phase in the climb profile; allowed: "
                             f">= climb_speed^2 / accel = {shortest:g} m")
    if args.objective != "energy" and args.method == "qp":
        raise InputError(f"--method qp: solves the quadratic E_A2G model only; --objective {args.objective} "
                         "needs bisection, approx or ipopt")


def run(args):
    _validate(args)

    import numpy as np
    import pandas as pd

    from optim.design import battery
    from optim.model import energy
    from optim.model import link
    from optim.model import propulsion
    from optim.cli.tables import emit

    heights = np.asarray(args.height, dtype=float)
    mission = battery.Mission(
        height=heights,
        airframe_mass=args.airframe_mass,
        distance=args.distance * 1e3,
        speed=args.speed,
        climb_speed=args.climb_speed,
        acceleration=args.accel,
        energy_density=args.energy_density * energy.WH_PER_KG,
        efficiency=args.dc_efficiency,
        max_battery_mass=args.max_battery_mass,
        profile=args.profile,
    )
    result = battery.optimise(mission, method=args.method, objective=args.objective, units=args.units)
    mass = result.battery_mass
    total = args.airframe_mass + mass
    p_hover = propulsion.hover_power(total, mission.rotor)
    e = result.e_a2g
    frame = pd.DataFrame({
        "height_m": heights,
        "battery_mass_kg": mass,
        "e_a2g_J": e,
        "hover_time_s": e / p_hover,
        "throughput_bits_per_Hz": link.achievable_rate(e, p_hover, heights, units=args.units),
        "objective": args.objective,
        "method": result.method,
        "units": args.units,
        "status": result.status.astype(str),
        "at_bound": result.at_bound.astype(str),
        "iterations": result.iterations,
    })
    emit(frame, args.format, floatfmt="{:.4g}")
    return 0
