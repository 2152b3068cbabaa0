"""Defaults shared by the public API and the command line (standard library only)."""

#: Defaults shared by the API and the command line, in the units of the keywords' suffixes.
DEFAULTS = {
    "distance_km": 100.0,            # chain length of every table of [1]
    "payload_kg": 0.0,
    "panel_area_cm2": 100.0,         # [1], Section 3
    "charging_cost_usd": 100.0,      # [1], Section 3
    "select_max_tjt_h": 30.0,        # [1], Section 3: the arbitrary time limit of the selection method
    "design_objective": "tjt",
    "top": 10,
    "antenna_height_m": 0.3,
    "hover_height_m": 100.0,
    "relay_factor": 0.5,
    "airborne": 1,
    "irradiance_w_m2": 1000.0,
    "azimuth_deg": 180.0,
    # the battery paper [2], Section IV (rotor of Zeng et al. 2019, Table I)
    "battery_height_m": (100.0, 300.0, 500.0),
    "airframe_mass_kg": 5.5,
    "battery_distance_km": 40.0,
    "speed_m_s": 25.0,
    "climb_speed_m_s": 4.0,
    "accel_m_s2": 2.0,
    "energy_density_wh_kg": 150.0,
    "dc_efficiency": 0.9,
    "max_battery_mass_kg": 20.0,
    # optim report / write_report: most points drawn per chart, most chain-building schedules embedded
    "report_max_points": 2000,
    "report_max_schedules": 500,
}

GRAVITY = 9.8  # [m/s^2], as in the battery paper [2]

#: The columns ``run_design`` prints as a table (its JSON carries every column of ``best``).
DESIGN_COLUMNS = ["rank", "drone", "cell_id", "panel_area_cm2", "hops", "hop_limit", "battery_mass_kg", "tjt_h",
                  "cost_usd", "e_a2g_J", "mass_margin_kg", "binding"]

# ---- caps of optim battery / optimise_battery (here, so that the CLI's help reads them without
# importing the API) ----------------------------------------------------------------------------
#: Largest airframe and battery mass [kg]: 10 t, heavier than any multirotor; beyond it the solve lost the
#: optimum (1e50 kg gave a 20 kg battery at its bound, 1e300 kg E_A2G = -inf, a 2.5e268 kg battery).
MAX_MASS_KG = 1e4
#: Largest flight height [m]: 10 km; the rotor model's sea-level air density does not hold above it.
MAX_HEIGHT_M = 1e4
#: Range of the horizontal and vertical speeds [m/s]: from 1 mm/s (slower, the leg times D / V and
#: H / V_v overflowed: 5e-324 m/s gave a NaN mass marked optimal by Eq. 14 and a cvxpy ValueError) to
#: the speed of sound at sea level, 343 m/s, far beyond the rotor model of the battery paper (1e150 m/s gave
#: E_A2G = -inf, IPOPT a NaN mass).
SPEED_RANGE_M_S = (1e-3, 343.0)
#: Longest leg D [km]: 20,000 km, half the Earth's circumference (1e300 km: IPOPT gave no mass).
MAX_DISTANCE_KM = 2e4
