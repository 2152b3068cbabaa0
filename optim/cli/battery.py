"""``optim battery``: the battery mass that maximises E_A2G, hover time or throughput.

Reproduces the optimisation of Yan, Yang, Chen, Fahmy, "Optimum Battery Weight for
Maximizing Available Energy in UAV-Enabled Wireless Communications" (IEEE Wireless Commun.
Lett.) for the rotor of Zeng et al. 2019, Table I, through :func:`optim.optimise_battery`
(which checks the inputs). Only the standard library is imported at start-up.
"""

from __future__ import annotations

from optim.api_defaults import MAX_DISTANCE_KM, MAX_HEIGHT_M, MAX_MASS_KG, SPEED_RANGE_M_S
from optim.api_defaults import DEFAULTS

HELP = "optimum battery mass for E_A2G, hover time or throughput (battery-weight paper)"


def register(subparsers):
    from optim.cli._common import add_format

    p = subparsers.add_parser(
        "battery", help=HELP, description=HELP + ". Masses in kg, heights in m, distance in km.",
    )
    p.add_argument("--airframe-mass", metavar="KG", type=float, default=DEFAULTS["airframe_mass_kg"],
                   help=f"mass without battery m0 (default 5.5; at most {MAX_MASS_KG:g})")
    p.add_argument("--height", metavar="M", type=float, nargs="+", default=list(DEFAULTS["battery_height_m"]),
                   help=f"flight height(s) H (default 100 300 500; at most {MAX_HEIGHT_M:g})")
    p.add_argument("--distance", metavar="KM", type=float, default=DEFAULTS["battery_distance_km"],
                   help=f"horizontal distance D of one leg (default 40; at most {MAX_DISTANCE_KM:g})")
    p.add_argument("--speed", metavar="M/S", type=float, default=DEFAULTS["speed_m_s"], help="horizontal speed V (default 25; from {:g} to {:g})".format(*SPEED_RANGE_M_S))
    p.add_argument("--climb-speed", metavar="M/S", type=float, default=DEFAULTS["climb_speed_m_s"],
                   help="vertical speed V_v (default 4; from {:g} to {:g})".format(*SPEED_RANGE_M_S))
    p.add_argument("--accel", metavar="M/S2", type=float, default=DEFAULTS["accel_m_s2"],
                   help="vertical acceleration a, 0 < a < g (default 2)")
    p.add_argument("--energy-density", metavar="WH/KG", type=float, default=DEFAULTS["energy_density_wh_kg"],
                   help="battery specific energy (default 150)")
    p.add_argument("--dc-efficiency", metavar="FRACTION", type=float, default=DEFAULTS["dc_efficiency"],
                   help="DC-DC efficiency in (0, 1] (default 0.9)")
    p.add_argument("--max-battery-mass", metavar="KG", type=float, default=DEFAULTS["max_battery_mass_kg"],
                   help=f"upper bound of the battery mass (default 20; at most {MAX_MASS_KG:g})")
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


def run(args):
    import optim
    from optim.cli.tables import emit, warn

    frame = optim.optimise_battery(
        height_m=args.height, airframe_mass_kg=args.airframe_mass, distance_km=args.distance, speed_m_s=args.speed,
        climb_speed_m_s=args.climb_speed, accel_m_s2=args.accel, energy_density_wh_kg=args.energy_density,
        dc_efficiency=args.dc_efficiency, max_battery_mass_kg=args.max_battery_mass, objective=args.objective,
        method=args.method, units=args.units, profile=args.profile,
    )
    warn("battery", [line.replace("method ", "--method ") for line in frame.attrs["warnings"]])
    emit(frame, args.format, floatfmt="{:.4g}")
    return 0
