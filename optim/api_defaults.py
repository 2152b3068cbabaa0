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
}

GRAVITY = 9.8  # [m/s^2], as in the battery paper [2]

#: The columns ``run_design`` prints as a table (its JSON carries every column of ``best``).
DESIGN_COLUMNS = ["rank", "drone", "cell_id", "panel_area_cm2", "hops", "hop_limit", "battery_mass_kg", "tjt_h",
                  "cost_usd", "e_a2g_J", "mass_margin_kg", "binding"]
