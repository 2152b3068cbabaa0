"""The public Python API: catalogs, ranking, selection, the design search and the battery optimum.

Every function takes full-name keyword arguments that carry their unit the way the command
line's JSON columns do (``distance_km=42``, ``max_tjt_h=48``, ``payload_kg=0.15``), uses the same
defaults as the command line (:data:`DEFAULTS`, read by both) and returns a
:class:`pandas.DataFrame` with the columns of the command line's JSON, or a dataclass where more
than one table comes back. Conversion to SI happens here, once; the model and design layers
below stay in SI. The simulator, sweeps and Pareto fronts live in :mod:`optim.api_run`, the studies
in :mod:`optim.api_study`.

Errors are :class:`optim.errors.InputError` whose ``parameter`` is the keyword at fault
(``payload_kg``), so a script can react to it and the command line can name its own flag.

This module imports only the standard library at start-up: the command line reads
:data:`DEFAULTS` while it builds its parser.

Examples
--------
>>> import optim
>>> table = optim.rank_drones(distance_km=100, cell=25, hops="paper")   # Table 3 of [1]
>>> table[["rank", "drone", "hops", "tjt_h"]].head(3)                    # doctest: +SKIP

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, IEEE Wireless Commun. Lett. (full entry in
   :mod:`optim.model.link`).
"""

from __future__ import annotations

import numbers

from optim.errors import InputError

from optim.api_defaults import DEFAULTS, DESIGN_COLUMNS, GRAVITY  # noqa: F401  (re-exported)
from optim.api_keywords import FIELD_KEYWORDS, keyword_errors, known_keywords
from optim.api_radio import check_radio, link_budget_only, one_radio_bound, radio_options
from optim.api_catalog import load_catalogs, load_cells, load_drones  # noqa: F401  (re-exported)
from optim.api_results import DesignResult  # noqa: F401  (re-exported)


# ---- catalogs (defined in optim.api_catalog) --------------------------------------------------

def _cell_row(cells, cell):
    from optim import catalog
    from optim.design.ranking import best_cell

    if cell is None:
        return best_cell(cells)
    return catalog.find_cell(cells, cell)


def _h(value):
    return None if value is None else float(value) * 3600.0


# ---- ranking and selection ([1]) -----------------------------------------------------------

@keyword_errors
def rank_drones(*, distance_km=DEFAULTS["distance_km"], cell=None, payload_kg=DEFAULTS["payload_kg"], max_tjt_h=None,
                budget_usd=None, sort="tjt", hops="ceil", payload_model="speed",
                panel_area_cm2=DEFAULTS["panel_area_cm2"], charging_cost_usd=DEFAULTS["charging_cost_usd"],
                radio_range_km=None, radio=None, relay="ground", antenna_height_m=None, hover_height_m=None,
                link_model=None, relay_factor=None, fade_margin_db=None, required_snr_db=None,
                noise_figure_db=None, frequency_mhz=None, bandwidth_khz=None, drones=None, cells=None):
    """Rank every drone for one cell, chain length and payload by TJT (Eq. 3 of [1]) or cost (Eq. 11).

    Parameters
    ----------
    distance_km : float
        Chain length D [km].
    cell : int, optional
        Solar cell id; the most efficient cell (Step 1 of [1]) by default [-].
    payload_kg : float
        Payload per drone [kg].
    max_tjt_h : float, optional
        Time limit on the TJT [h].
    budget_usd : float, optional
        Limit on the chain cost [USD].
    sort : {"tjt", "cost"}
        Ranking key [-].
    hops : {"ceil", "paper"}
        Hop count: Eq. 2, or Table 3's floor(D/s)+1 [-].
    payload_model : {"speed", "time"}
        A payload shortens the speed (reproduces Table 6) or the flight time [-].
    panel_area_cm2 : float
        Panel area per drone [cm^2].
    charging_cost_usd : float
        Charging system per drone [USD].
    radio_range_km : float, optional
        A fixed radio range bounding the hop [km].
    radio : str, optional
        Radio module whose link budget bounds the hop (``"default"``: Digi XBee-PRO 900HP) [-].
    relay : {"ground", "hover"}
        Relays land to charge or hover [-].
    antenna_height_m, hover_height_m : float, optional
        Antenna height of a landed node (0.3) and height of a hovering relay (100) [m].
    link_model : {"free-space", "two-ray", "air-to-ground"}, optional
        Path-loss model instead of the placement's [-].
    relay_factor : float, optional
        Half-duplex relay factor of the throughput (0.5) [-].
    fade_margin_db, required_snr_db, noise_figure_db : float, optional
        Link-budget overrides [dB].
    frequency_mhz : float, optional
        Carrier frequency [MHz].
    bandwidth_khz : float, optional
        Noise bandwidth [kHz].
    drones, cells : str, Path or pandas.DataFrame, optional
        Catalogs (bundled by default) [-].

    Returns
    -------
    pandas.DataFrame
        The ranking with the columns of ``optim rank --format json``: feasible chains first, ranked
        1, 2, ...; infeasible and skipped drones have no rank (NA) and say why in ``reason``.
        ``attrs["cell"]`` holds the cell id, ``attrs["meta"]`` what was assumed,
        ``attrs["warnings"]`` likely unit slips and ``attrs["cell_W_per_100cm2"]`` the cell's power
        [W/100 cm^2].
    """
    from optim.design import ranking

    drones, cells = load_catalogs(drones, cells)
    row = _cell_row(cells, cell)
    overrides = {"fade_margin_db": fade_margin_db, "required_snr_db": required_snr_db,
                 "noise_figure_db": noise_figure_db, "frequency_mhz": frequency_mhz, "bandwidth_khz": bandwidth_khz}
    table = ranking.rank_drones(
        drones, row, distance_km * 1e3, payload_kg, max_tjt=_h(max_tjt_h), budget=budget_usd, sort=sort,
        hops=hops, payload_model=payload_model, panel_area=panel_area_cm2 * 1e-4,
        charging_system_cost=charging_cost_usd,
        **radio_options(radio, radio_range_km, relay, antenna_height_m, hover_height_m, link_model, relay_factor,
                         overrides),
    )
    table.loc[table["status"] != "ok", "rank"] = None  # ranks count the feasible chains only (listed first)
    table.attrs["cell"] = int(row["cell_id"])
    table.attrs["cell_W_per_100cm2"] = float(row["power_per_area"]) / 100.0
    from optim.api_meta import catalog_name, meta

    bound = radio_range_km
    if radio is not None and "radio_range_km" in table.columns and table["radio_range_km"].notna().any():
        bound = float(table["radio_range_km"].max())
    table.attrs["meta"] = meta(payload_model=payload_model, hops_rule=hops, radio=radio, radio_range_km=bound,
                               relay=relay, panel_area_cm2=panel_area_cm2, cell=int(row["cell_id"]),
                               drones=catalog_name(drones), cells=catalog_name(cells))
    from optim.api_meta import implausible

    table.attrs["warnings"] = implausible(distance_km=distance_km, payload_kg=payload_kg, masses_kg=drones["mass"],
                                          ranges_km=drones["flight_range"] / 1e3)
    return table


@keyword_errors
def select_drone(*, distance_km=DEFAULTS["distance_km"], payload_kg=DEFAULTS["payload_kg"],
                 max_tjt_h=DEFAULTS["select_max_tjt_h"], budget_usd=None, hops="ceil", payload_model="speed",
                 charging_cost_usd=DEFAULTS["charging_cost_usd"], drones=None, cells=None):
    """The 7-step selection method of [1] (end of Section 4), end to end.

    Parameters
    ----------
    distance_km : float
        Chain length D [km].
    payload_kg : float
        Payload per drone [kg].
    max_tjt_h : float
        Time limit (the paper's arbitrary 30 h by default) [h].
    budget_usd : float, optional
        Budget for the chain [USD].
    hops, payload_model : str
        Rules as in :func:`rank_drones` [-].
    charging_cost_usd : float
        Charging system per drone [USD].
    drones, cells : str, Path or pandas.DataFrame, optional
        Catalogs [-].

    Returns
    -------
    optim.design.ranking.Selection
        ``best_cell``, ``no_payload``, ``with_payload``, ``costs`` (DataFrames with the JSON
        columns), ``recommendation`` and ``messages`` [-].
    """
    from optim.design import ranking

    from optim.api_meta import catalog_name, meta

    drones, cells = load_catalogs(drones, cells)
    result = ranking.select(drones, cells, distance_km * 1e3, payload_kg, max_tjt=_h(max_tjt_h), budget=budget_usd,
                            hops=hops, payload_model=payload_model, charging_system_cost=charging_cost_usd)
    result.meta = meta(payload_model=payload_model, hops_rule=hops, drones=catalog_name(drones),
                       cells=catalog_name(cells))
    return result


# ---- the design search -----------------------------------------------------------------------

def _robust(sun, weather, start_window, start_step, quantile):
    """Check the real-sun keywords: the weather file is read once here for its one-line errors."""
    from optim.design import robust

    window = None
    if start_window is not None:
        window = robust.parse_window(start_window)
        robust.start_times(window, start_step)  # dates and step checked now, one line each
    if quantile is not None:
        from optim.weather import check_quantile

        quantile = check_quantile(quantile)
    if weather is not None:
        from optim import weather as weather_io

        weather = str(weather_io.resolve(weather)) if str(weather) not in weather_io.BUNDLED else str(weather)
    return weather, window, quantile


@keyword_errors
def design_scenario(*, distance_km=DEFAULTS["distance_km"], payload_kg=DEFAULTS["payload_kg"], max_tjt_h=None,
                    budget_usd=None, min_energy_kj=0.0, objective=DEFAULTS["design_objective"], resize_battery=None,
                    max_hops=None, panel_area_cm2=None, panel_tiles=None, exponent=1.0,
                    profile="chain-hop", height_m=0.0, reserve=0.0, charging_cost_usd=DEFAULTS["charging_cost_usd"],
                    battery_cost_usd_per_wh=0.0, sun="constant", site=None, start=None, charge_efficiency=1.0,
                    radio_range_km=None, radio=None, relay="ground", antenna_height_m=None,
                    hover_height_m=None, hops="ceil", payload_model="speed",
                    panel_model="catalog", panel_area_range_cm2=None, max_panel_area_cm2=None,
                    areal_density_kg_m2=None, panel_price_usd_per_m2=None, weather=None,
                    start_window=None, start_step="hourly", quantile=None, tilt_deg=0.0, azimuth_deg=180.0):
    """The SI :class:`optim.design.search.Scenario` of the keywords of :func:`run_design`.

    Parameters
    ----------
    distance_km : float
        Chain length D [km].
    payload_kg : float
        Payload per node [kg].
    max_tjt_h : float, optional
        Time limit on the TJT [h].
    budget_usd : float, optional
        Limit on the chain cost [USD].
    min_energy_kj : float
        Least energy left for communication per node [kJ].
    objective : {"tjt", "cost", "energy"}
        Minimise TJT (default, as the CLI) or cost, or maximise E_A2G [-].
    resize_battery : tuple of float, optional
        (LO, HI) battery mass range as fractions of the stock battery [-].
    max_hops : int, optional
        Upper bound on the number of drones [-].
    panel_area_cm2 : float or sequence of float, optional
        Panel areas to try, 100 cm^2 by default; not with ``panel_tiles`` or
        ``panel_area_range_cm2``, which replace them [cm^2].
    panel_tiles : sequence of int, optional
        Alternatively: numbers of cells per panel [-].
    exponent : {1.0, 1.5}
        Mass exponent of the datasheet power model (Eq. 8 of [1], or momentum theory) [-].
    profile : {"chain-hop", "round-trip"}
        Mission profile [-].
    height_m : float
        Climb height [m].
    reserve : float
        Battery reserve fraction [-].
    charging_cost_usd : float
        Charging system per node [USD].
    battery_cost_usd_per_wh : float
        Battery cost [USD/Wh].
    sun : {"constant", "clear-sky", "weather"}
        The paper's endless sunshine, the clear-sky sun of ``site``, or the ``weather`` file [-].
    site : str or tuple, optional
        Under weather the file's own site by default; ``"LAT,LON[,ALT]"`` or (lat, lon, alt):
        latitude [deg], longitude [deg] and optional altitude [m].
    start : str or datetime, optional
        Departure of the first drone, ISO-8601 (UTC if no zone; under weather, the file's zone) [-].
    weather : str or Path, optional
        Weather file (EPW, TMY3, PVGIS TMY, the toolkit's CSV) or ``"sand-point"``; implies
        ``sun="weather"`` [-].
    start_window : str or tuple, optional
        ``"FIRST:LAST"`` dates of the starts instead of ``start``: every design's TJT for every
        start, ranked on ``quantile`` (:mod:`optim.design.robust`); starts x designs beyond
        :data:`optim.design.robust.MAX_DESIGN_STARTS` (2e7) are refused [-].
    start_step : {"hourly", "daily"}
        Spacing of the window's starts [-].
    quantile : float, optional
        Quantile of the starts' TJT ranked on, in (0, 1]; 0.9 (P90) by default [-].
    tilt_deg, azimuth_deg : float
        Panel tilt from horizontal and azimuth (180 = south) under a real sun [deg].
    charge_efficiency : float
        Fraction of the panel power stored [-].
    radio_range_km : float, optional
        Longest hop the radio closes [km].
    radio : str, optional
        Bound the hop by this radio module's link budget (``"default"``) [-].
    relay : {"ground", "hover"}
        With ``radio``: relays landed or hovering at ``hover_height_m`` [-].
    antenna_height_m, hover_height_m : float, optional
        With ``radio``: antenna height of a landed node (0.3) and height of a hovering relay
        (100) [m].
    panel_model : {"catalog", "paper"}
        The panel has the cell catalog's mass and price per area (default), or none, as [1]'s
        Tables 3-9 assume (:class:`optim.design.search.Scenario`) [-].
    panel_area_range_cm2 : tuple of float, optional
        (LO, HI): the panel area is solved exactly in this range, replacing ``panel_area_cm2`` [cm^2].
    max_panel_area_cm2 : float, optional
        Largest panel a drone may carry [cm^2].
    areal_density_kg_m2 : float, optional
        Panel mass per area for every cell, overriding the catalog; not with ``panel_model="paper"``,
        whose panel has no mass [kg/m^2].
    panel_price_usd_per_m2 : float, optional
        Cell price per area for every cell, overriding the catalog; not with
        ``panel_model="paper"``, whose panel has no price [USD/m^2].

    Returns
    -------
    optim.design.search.Scenario
        The scenario in SI units [-].
    """
    from optim.design import robust, search

    one_radio_bound(radio, radio_range_km)
    radio_range = None if radio_range_km is None else radio_range_km * 1e3
    if radio:
        check_radio(antenna_height_m, hover_height_m)
        from optim.model import radio as radio_model

        radio_range = float(radio_model.radio_range_for(
            radio, relay, DEFAULTS["antenna_height_m"] if antenna_height_m is None else antenna_height_m,
            DEFAULTS["hover_height_m"] if hover_height_m is None else hover_height_m))
    else:
        link_budget_only(relay, antenna_height_m, hover_height_m)
    if weather is not None and sun == "constant":
        sun = "weather"  # a weather file implies the weather sun (as in simulate_chain)
    from optim.design.robust import check_sun

    site, start = check_sun(sun, site, start, weather, start_window)
    weather, start_window, quantile = _robust(sun, weather, start_window, start_step, quantile)
    robust.check_meant(sun, start_window, start_step, quantile, tilt_deg, azimuth_deg)
    areas = _panel_areas(panel_area_cm2, panel_tiles, panel_area_range_cm2, panel_model, areal_density_kg_m2,
                         panel_price_usd_per_m2)
    return search.Scenario(
        distance=distance_km * 1e3, payload=payload_kg, max_tjt=_h(max_tjt_h), budget=budget_usd,
        min_e_a2g=min_energy_kj * 1e3, objective=objective,
        resize=None if resize_battery is None else tuple(resize_battery),
        max_hops=max_hops, panel_areas=tuple(a * 1e-4 for a in areas),
        panel_tiles=None if panel_tiles is None else tuple(panel_tiles), exponent=exponent, profile=profile,
        height=height_m, reserve=reserve, charging_system_cost=charging_cost_usd,
        battery_cost_per_Wh=battery_cost_usd_per_wh, sun=sun, site=site, start=start,
        charge_efficiency=charge_efficiency, radio_range=radio_range, hops_rule=hops, payload_model=payload_model,
        panel_model=panel_model,
        panel_area_range=None if panel_area_range_cm2 is None else tuple(a * 1e-4 for a in panel_area_range_cm2),
        max_panel_area=None if max_panel_area_cm2 is None else max_panel_area_cm2 * 1e-4,
        panel_areal_density=areal_density_kg_m2, panel_price_per_area=panel_price_usd_per_m2,
        weather=weather, start_window=start_window, start_step=start_step, quantile=quantile, tilt=tilt_deg,
        azimuth=azimuth_deg,
    ).check()


def _panel_areas(panel_area_cm2, panel_tiles, panel_area_range_cm2, panel_model, areal_density_kg_m2,
                 panel_price_usd_per_m2):
    """The panel areas to try [cm^2] (100 by default); refuses a keyword another one makes void, which the
    search would silently ignore: areas beside tiles or a range, a panel mass or price beside the paper's
    massless, free panel [-]."""
    import numbers

    if panel_area_cm2 is not None:
        for name, other in (("panel_tiles", panel_tiles), ("panel_area_range_cm2", panel_area_range_cm2)):
            if other is not None:
                raise InputError("replaces {panel_area_cm2}: give one of them", parameter=name,
                                 refs=("panel_area_cm2",))
    if panel_model == "paper":
        for name, value in (("areal_density_kg_m2", areal_density_kg_m2),
                            ("panel_price_usd_per_m2", panel_price_usd_per_m2)):
            if value is not None:
                raise InputError("applies to the catalog panel; {panel_model} paper's panel has no mass and no "
                                 "price; allowed: with {panel_model} catalog", parameter=name, value=value,
                                 refs=("panel_model",))
    if panel_area_cm2 is None:
        return (DEFAULTS["panel_area_cm2"],)
    return (panel_area_cm2,) if isinstance(panel_area_cm2, numbers.Real) else tuple(panel_area_cm2)


def _keywords_in(line):
    """A line of the search's explanation with the limits it names spelt as keywords (``max_tjt`` ->
    ``max_tjt_h``) [-]."""
    import re

    return re.sub(r"\b(max_tjt|budget|min_e_a2g)\b", lambda m: FIELD_KEYWORDS[m.group(1)][0], line)


@keyword_errors
def run_design(*, top=DEFAULTS["top"], tjt="closed-form", airborne=DEFAULTS["airborne"], rotorcraft=False,
               drones=None, cells=None, per="none", progress=None, **scenario):
    """The best designs for one scenario: drone x cell x panel x hops with the optimal battery mass.

    Parameters
    ----------
    top : int
        Designs kept in :attr:`DesignResult.best` [-].
    tjt : {"closed-form", "simulated"}
        Rank by Eq. 3 of [1], or also simulate the top designs by the Fig. 2 protocol, each on its
        own chain of n hops of D / n (``slots="even"``, the default of :func:`simulate_chain`;
        ``meta["slots"]``) [-].
    airborne : int
        Drones airborne at once for ``tjt="simulated"`` [-].
    rotorcraft : bool
        Also consider the rotorcraft entries (the battery paper's reference UAV) [-].
    drones, cells : str, Path or pandas.DataFrame, optional
        Catalogs [-].
    per : {"none", "drone", "cell"}
        Keep in ``best`` only the best design of each drone (or cell), so that the top designs
        are not one drone with ten cells; ``rank`` keeps the place among all feasible designs [-].
    progress : None, bool or callable
        None or False (default) is silent; True prints a line every few seconds on stderr; a
        callable receives an :class:`optim.design.progress.DesignProgress` snapshot (design-starts
        done and planned, their rate, the time left) after every block of real-sun journeys and a
        final one; the designs are the same either way [-].
    **scenario
        Keywords of :func:`design_scenario`: ``distance_km`` [km], ``payload_kg`` [kg],
        ``max_tjt_h`` [h], ``budget_usd`` [USD], ``min_energy_kj`` [kJ], ``objective`` (``"tjt"`` by
        default, or ``"cost"``, ``"energy"``), ``hops`` (``"ceil"`` or ``"paper"``),
        ``payload_model`` (``"speed"``, the default, or ``"time"``), ``resize_battery`` (LO, HI)
        [-], ``max_hops``, ``panel_area_cm2`` [cm^2], ``panel_tiles``, ``exponent``, ``profile``,
        ``height_m`` [m], ``reserve`` [-], ``charging_cost_usd`` [USD], ``battery_cost_usd_per_wh``
        [USD/Wh], ``sun``, ``site``, ``start``, ``weather``, ``start_window``, ``start_step``,
        ``quantile`` [-], ``tilt_deg``, ``azimuth_deg`` [deg], ``charge_efficiency`` [-],
        ``radio_range_km`` [km], ``radio``, ``relay``, ``antenna_height_m`` [m], ``hover_height_m``
        [m].

    Returns
    -------
    DesignResult
        ``best`` is empty when nothing is feasible; ``infeasible`` then says why [-].
    """
    from optim.design import search
    from optim.design.progress import meter_for

    import inspect

    known_keywords("run_design", scenario, inspect.signature(design_scenario).parameters)
    meter, _ = meter_for(progress)
    import numbers

    if isinstance(top, bool) or not isinstance(top, numbers.Integral) or top < 1:
        raise InputError("allowed: an integer >= 1", parameter="top", value=top)
    if tjt not in ("closed-form", "simulated"):
        raise InputError(f"'{tjt}': allowed: closed-form, simulated", parameter="tjt")
    if per not in ("none", "drone", "cell"):
        raise InputError(f"'{per}': allowed: none, drone, cell", parameter="per")
    sc = design_scenario(**scenario)
    if tjt == "simulated":  # before the search, which may take minutes
        search.check_one_start(sc)
    drones, cells = load_catalogs(drones, cells)
    rotor = None
    if rotorcraft:
        from optim.rotorcraft_catalog import load_rotorcraft

        rotor = load_rotorcraft()
    result = search.evaluate(drones, cells, sc, rotor, progress=meter, keep=top, per=per)
    from optim.api_meta import catalog_name, meta

    out = DesignResult(best=result.best.head(0).copy(), feasible=result.best, designs=result.designs,
                       skipped=result.skipped, notes=list(result.notes), scenario=sc, meta=meta(
                           payload_model=sc.payload_model, hops_rule=sc.hops_rule, sun=sc.sun,
                           site=sc.site, start=sc.start, radio=scenario.get("radio"),
                           radio_range_km=None if sc.radio_range is None else sc.radio_range / 1e3,
                           relay=scenario.get("relay", "ground"), resize_battery=sc.resize, exponent=sc.exponent,
                           panel_area_cm2=[a * 1e4 for a in sc.panel_areas], panel_tiles=sc.panel_tiles,
                           charge_efficiency=sc.charge_efficiency, objective=sc.objective,
                           drones=catalog_name(drones), cells=catalog_name(cells), panel_model=sc.panel_model,
                           panel_area_range_cm2=None if sc.panel_area_range is None else
                           [a * 1e4 for a in sc.panel_area_range],
                           weather=None if sc.weather is None else str(sc.weather),
                           start_window=None if sc.start_window is None else list(sc.start_window),
                           start_step=sc.start_step if sc.start_window is not None else None,
                           quantile=sc.quantile, tilt_deg=sc.tilt, azimuth_deg=sc.azimuth))
    from optim.api_meta import implausible

    out.warnings = implausible(distance_km=sc.distance / 1e3, payload_kg=sc.payload, masses_kg=drones["mass"],
                               ranges_km=drones["flight_range"] / 1e3)
    if len(result.best) == 0:
        why = search.explain_infeasible(drones, cells, sc, rotor, progress=meter)
        out.infeasible = [_keywords_in(line) for line in why]
    if meter is not None:
        meter.close()
    if len(result.best) == 0:
        return out
    candidates = result.best if per == "none" else result.best.drop_duplicates(
        "drone" if per == "drone" else "cell_id")
    if tjt == "simulated":
        out.best, out.simulated = search.rank_simulated(candidates, drones, cells, sc, airborne, top)
        out.meta["slots"] = search.SIMULATED_SLOTS  # the question makespan_h answers, as simulate_chain's slots
    else:
        out.best = candidates.head(top).copy()
    if scenario.get("radio") and scenario.get("relay", "ground") == "hover" and len(out.best):
        from optim.model.radio import radio_module

        out.best["hover_endurance_h"] = hover_endurance(out.best, drones, sc.exponent, rotor,
                                                        radio_module(scenario["radio"]).transmit_power_dBm)
    return out


from optim.api_battery import optimise_battery  # noqa: E402, F401  (re-exported; light imports)
from optim.api_run import (  # noqa: E402, F401  (the second half of the API, re-exported; light imports)
    SimulationResult, SweepResult, best_per_scenario, hover_endurance, pareto_front, run_study, run_sweep,
    simulate_chain, study_names,
)
