"""The public Python API, second half: the simulator, sweeps and Pareto fronts (the studies: :mod:`optim.api_study`).

Same conventions as :mod:`optim.api` (unit-suffixed keywords, the command line's defaults and
JSON columns, :class:`optim.errors.InputError` naming the keyword); only the standard library
is imported at start-up.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long Range
   Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing Available
   Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett. (its DOI is not
   recorded in the seed text; full entry in :mod:`optim.model.link`).
"""

from __future__ import annotations

import math
import numbers
from pathlib import Path

from optim.api_defaults import DEFAULTS as _DEF
from optim.api_keywords import check_choice, check_objectives, check_path, keyword_errors
from optim.api_results import SimulationResult, SweepResult  # noqa: F401  (re-exported)
from optim.api_study import (  # noqa: F401  (re-exported)
    bundled_instead, installed_studies, run_study, studies_dir, study_names, study_targets,
)
from optim.errors import InputError


# ---- the simulator (Fig. 2 of [1]) ------------------------------------------------------------

#: The suns of :func:`simulate_chain` [-].
SUNS = ("constant", "clear-sky", "series", "weather")


def _real_sun(sun, site, start, weather, start_window, start_step, quantile, clear_sky_model, tilt_deg,
              azimuth_deg):
    """The sun and starts of a simulation under weather or over a start window (optim.design.robust)."""
    from types import SimpleNamespace

    from optim.api import _robust
    from optim.design.robust import check_sun
    from optim.design import robust

    if sun not in ("clear-sky", "weather"):
        raise InputError("only with {sun} clear-sky or weather", parameter="start_window", refs=("sun",))
    site, start = check_sun(sun, site, start, weather, start_window)
    weather, start_window, quantile = _robust(sun, weather, start_window, start_step, quantile)
    return robust.real_sun(SimpleNamespace(sun=sun, site=site, start=start, weather=weather,
                                           start_window=start_window, start_step=start_step, quantile=quantile,
                                           tilt=tilt_deg, azimuth=azimuth_deg, clear_sky_model=clear_sky_model))


from optim.api_simulate import _power_profile, drone_flight, payload_flight  # noqa: E402, F401  (re-exported)


@keyword_errors
def simulate_chain(*, drone, cell, distance_km, payload_kg=0.0, payload_model="speed", hops="ceil",
                   airborne=_DEF["airborne"], radio_range_km=None, departure_energy="full", sun="constant",
                   irradiance_w_m2=_DEF["irradiance_w_m2"], site=None, start=None, clear_sky_model="ineichen",
                   tilt_deg=0.0, azimuth_deg=_DEF["azimuth_deg"], irradiance_csv=None,
                   panel_area_cm2=_DEF["panel_area_cm2"], charge_efficiency=1.0, gantt_png=None, drones=None,
                   cells=None, weather=None, start_window=None, start_step="hourly", quantile=None,
                   panel_model="paper", slots="even"):
    """Simulate building one chain by the protocol of Fig. 2 of [1]; real sun optional.

    Parameters
    ----------
    drone : int or str
        Drone id or model name [-].
    cell : int
        Solar cell id [-].
    distance_km : float
        Chain length [km].
    payload_kg : float
        Payload per drone [kg].
    payload_model : {"speed", "time"}
        Which the payload shortens [-].
    hops : {"ceil", "paper"}
        Hop-count rule [-].
    airborne : int
        Most drones airborne at once K >= 1 [-].
    radio_range_km : float, optional
        Radio range (default: the flight range) [km].
    departure_energy : {"full", "hop"}
        Energy a drone needs to leave [-].
    slots : {"even", "range"}
        Where the relays sit (:data:`optim.model.schedule.SLOT_RULES`): ``even`` (default, as
        :func:`run_design` with ``tjt="simulated"``), n hops of D / n, the design's chain;
        ``range``, a hop (flight or radio range) apart with the rest in the last hop, the chain
        Eq. 3 of [1] implies (with ``airborne`` >= n its makespan is Eq. 3) [-].
    sun : {"constant", "clear-sky", "series", "weather"}
        Constant sun, pvlib clear sky at ``site``, the ``irradiance_csv`` series, or the
        ``weather`` file [-].
    irradiance_w_m2 : float
        Constant-sun irradiance [W/m^2].
    site : str, optional
        ``"LAT,LON[,ALT]"`` for clear sky [deg], [deg], [m].
    start : str, optional
        First take-off, ISO-8601 (UTC if no offset) [-].
    clear_sky_model : {"ineichen", "haurwitz", "simplified_solis"}
        Clear-sky model [-].
    tilt_deg, azimuth_deg : float
        Panel tilt and azimuth [deg].
    irradiance_csv : str or Path, optional
        Irradiance series CSV; implies ``sun="series"`` [-].
    panel_area_cm2 : float
        Panel area [cm^2].
    charge_efficiency : float
        Fraction of the panel power stored [-].
    panel_model : {"paper", "catalog"}
        ``paper`` (default, as :func:`rank_drones` and Tables 3-9 of [1]): the panel has no
        mass; ``catalog``: it weighs what :func:`run_design` (whose default this is) weighs, so
        the simulation is that design's (:mod:`optim.api_simulate`) [-].
    weather : str or Path, optional
        Weather file or ``"sand-point"`` (implies ``sun="weather"``); the panel's power is
        pvlib's plane-of-array irradiance and cell temperature for each hour [-].
    start_window : str or tuple, optional
        ``"FIRST:LAST"`` instead of ``start``: the chain is simulated from the first start and
        the lead's TJT of every start is summarised (``tjt_p50_h``, ``tjt_pQ_h``,
        ``tjt_worst_h``, ``starts``) [-].
    start_step : {"hourly", "daily"}
        Spacing of the window's starts [-].
    quantile : float, optional
        Quantile of the starts' TJT, in (0, 1]; 0.9 by default [-].
    gantt_png : str or Path, optional
        Write a Gantt chart of the schedule there [-].
    drones, cells : str, Path or pandas.DataFrame, optional
        Catalogs [-].

    Returns
    -------
    SimulationResult
        Summary (the JSON keys of ``optim simulate``), schedule and the raw result [-].
    """
    from optim import catalog
    from optim.api import load_catalogs
    from optim.model import schedule
    from optim.model.clear_sky import CLEAR_SKY_MODELS

    check_choice("clear_sky_model", clear_sky_model, CLEAR_SKY_MODELS)  # else parse_site blames the site
    check_choice("slots", slots, schedule.SLOT_RULES)
    if gantt_png is not None:
        from optim.io import FIGURE_FORMATS, check_output_file

        suffix = Path(gantt_png).suffix.lstrip(".").lower()
        if suffix not in FIGURE_FORMATS:  # checked before the simulation, not by matplotlib after it
            what = f"'.{suffix}' is no figure format" if suffix else "no file suffix"
            raise InputError(f"{what}; allowed: a file name ending in "
                             f"{', '.join('.' + f for f in FIGURE_FORMATS)}", parameter="gantt_png",
                             value=str(gantt_png) or "''")
        check_output_file(gantt_png, "gantt_png")
    if not (math.isfinite(payload_kg) and payload_kg >= 0):
        raise InputError(f"got {payload_kg:g}, allowed: a finite number >= 0", parameter="payload_kg")
    drones, cells = load_catalogs(drones, cells)
    row = catalog.find_drone(drones, drone)
    from optim.api import _cell_row

    cell_row = _cell_row(cells, cell)
    row = row.copy()
    row["_key"] = drone
    speed, flight_time, panel_kg = drone_flight(row, cell_row, payload_kg, payload_model, panel_model,
                                                panel_area_cm2, cells)
    check_choice("sun", sun, SUNS)
    if irradiance_csv:
        sun = "series"
    if weather is not None and sun == "constant":
        sun = "weather"  # a weather file implies the weather sun, as a CSV implies the series
    from optim.design.robust import check_meant

    check_meant(sun, start_window, start_step, quantile, tilt_deg, azimuth_deg)
    real = None
    if sun == "weather" or start_window is not None:
        real = _real_sun(sun, site, start, weather, start_window, start_step, quantile, clear_sky_model,
                         tilt_deg, azimuth_deg)
    profile = _power_profile(cell_row, sun=sun, irradiance_w_m2=irradiance_w_m2, site=site, start=start,
                             clear_sky_model=clear_sky_model, tilt_deg=tilt_deg, azimuth_deg=azimuth_deg,
                             irradiance_csv=irradiance_csv, panel_area_cm2=panel_area_cm2,
                             charge_efficiency=charge_efficiency, real=real)
    result = schedule.simulate_chain(
        distance_km * 1e3, speed, flight_time, float(row["battery_energy"]), profile, hops=hops,
        airborne_limit=airborne, radio_range=None if radio_range_km is None else radio_range_km * 1e3,
        departure_energy=departure_energy, slots=slots)
    if gantt_png is not None:
        from optim.plots import gantt_chart

        gantt_chart(result, gantt_png, title=(
            f"{row['model']}, cell {cell}, D = {distance_km:g} km, K = {result.airborne_limit}: "
            f"makespan {result.makespan_h:.2f} h (TJT: {result.tjt_h:.2f} h)"))
    summary = {
        "drone_id": int(row["drone_id"]), "model": str(row["model"]), "cell_id": int(cell_row["cell_id"]),
        "distance_km": distance_km, "payload_kg": payload_kg, "panel_mass_kg": panel_kg, "hops": result.hops,
        "flights": result.flights, "airborne_limit": result.airborne_limit,
        "slots": result.slot_rule, "slot_spacing_km": result.slot_spacing / 1e3,
        "radio_range_km": result.radio_range / 1e3,
        "sun": sun, "start": None if result.start is None else result.start.isoformat(),
        "makespan_h": result.makespan_h, "tjt_h": result.tjt_h, "peak_sun_tjt_h": result.peak_sun_tjt_h,
        "difference_h": result.makespan_h - result.tjt_h,
    }
    if real is not None and real.quantile is not None:  # the lead's TJT for every start of the window
        import numpy as np

        from optim.design.robust import quantile_label, tjt_quantiles
        from optim.model.charging import lead_journey_time

        hop_time = np.diff(result.slots) / speed
        tjt = lead_journey_time(real.irradiance, profile.scale, float(row["battery_energy"]), hop_time,
                                hop_time.size, real.offsets, per_hop=True)
        p50, pq, worst = tjt_quantiles(tjt[:, None], real.quantile)
        summary.update({"tjt_p50_h": float(p50[0]) / 3600.0,
                        f"tjt_{quantile_label(real.quantile)}_h": float(pq[0]) / 3600.0,
                        "tjt_worst_h": float(worst[0]) / 3600.0, "starts": int(tjt.size)})
    if real is not None and real.note:
        summary["note"] = real.note
    from optim.api_meta import catalog_name, implausible, meta

    facts = meta(payload_model=payload_model, hops_rule=hops, sun=sun, irradiance_w_m2=irradiance_w_m2, site=site,
                 start=summary["start"], irradiance_csv=irradiance_csv, radio_range_km=radio_range_km,
                 panel_area_cm2=panel_area_cm2, charge_efficiency=charge_efficiency,
                 drones=catalog_name(drones), cells=catalog_name(cells), panel_model=panel_model,
                 weather=None if weather is None else str(weather),
                 start_window=None if start_window is None else str(start_window).split(":", 1),
                 start_step=start_step if start_window is not None else None, quantile=quantile,
                 tilt_deg=tilt_deg, azimuth_deg=azimuth_deg, slots=slots)
    if sun == "clear-sky":
        facts["clear_sky_model"] = clear_sky_model
    warnings = implausible(distance_km=distance_km, payload_kg=payload_kg, masses_kg=[row["mass"]],
                           ranges_km=[row["flight_range"] / 1e3], one=str(row["model"]))
    if result.tjt_h == float("inf"):
        from optim.model.charging import HORIZON

        warnings.append(f"tjt_h inf: one drone flying all {result.hops} hops with {result.hops - 1} recharges would "
                        f"not arrive within {HORIZON / 86400:.0f} days, the longest searched, under this sun "
                        f"(makespan_h is the chain's)")
    return SimulationResult(summary=summary, schedule=result.schedule, raw=result, drone=row.drop("_key"),
                            cell=cell_row, meta=facts, warnings=warnings)


# ---- hovering relays -------------------------------------------------------------------------

def hover_endurance(designs, drones, exponent=1.0, rotorcraft=None, transmit_power_dBm=None):
    """How long a hovering relay stays up on the energy left on arrival, E_A2G / (P(0) + P_t) [h].

    The relay's tau of Eq. 5 of [2] (:func:`optim.model.relay.hover_endurance`, as ``rank --relay
    hover`` computes it). P(0) of a rotorcraft entry is its rotor's hover power at the design's
    mass (:func:`optim.model.relay.rotor_hover_power`); that of a datasheet drone is its
    calibrated power at the design's mass (the datasheet's E_0 / t_f at the datasheet mass, Eq. 8
    of [1] with the mass exponent). A hovering relay cannot recharge while airborne.

    Parameters
    ----------
    designs : pandas.DataFrame
        Rows of :attr:`DesignResult.best` [-].
    drones : pandas.DataFrame
        The drone catalog (SI) [-].
    exponent : float
        Mass exponent of the datasheet power model [-].
    rotorcraft : dict, optional
        The rotorcraft entries the designs were searched with
        (:func:`optim.rotorcraft_catalog.load_rotorcraft`); rotor rows without one are NaN [-].
    transmit_power_dBm : float, optional
        The radio's transmit power P_t, added to P(0) in watts; None for none [dBm].

    Returns
    -------
    list of float
        Endurance per design [h].
    """
    import numpy as np

    from optim.model import node, relay

    by_model = drones.set_index("model")
    rotors = {r.model: r for r in (rotorcraft or {}).values()}
    out = []
    for row in designs.itertuples(index=False):
        if row.model_kind == "rotor" and row.drone in rotors:
            power = relay.rotor_hover_power(row.total_mass_kg, rotors[row.drone].rotor)
        elif row.model_kind == "datasheet":
            d = by_model.loc[row.drone]
            ratio = 1.0 if not np.isfinite(row.total_mass_kg) else row.total_mass_kg / d["mass"]
            power = node.calibrated_power(ratio, d["battery_energy"] / d["flight_time"], exponent)
        else:
            out.append(np.nan)
            continue
        out.append(float(relay.hover_endurance(row.e_a2g_J, power, transmit_power_dBm) / 3600.0))
    return out


# ---- sweeps --------------------------------------------------------------------------------------

def _plain(value):
    """A numpy scalar as its Python number or bool, a 1-D numpy array as a list; anything else as it is.

    A spec built with numpy (``np.arange(20, 60, 20)``) is then the spec of the same Python list: the
    same TOML, so the same hash, and a resumed run is the same sweep. numpy is not imported here.
    """
    if type(value).__module__ != "numpy":
        return value
    kind = getattr(getattr(value, "dtype", None), "kind", None)
    if getattr(value, "ndim", None) == 0 and kind is not None and kind in "biuf":  # np.int64(20), np.array(0.5)
        return value.item()
    if type(value).__name__ == "ndarray" and value.ndim == 1:
        return value.tolist()
    return value


def _toml_value(value, where):
    value = _plain(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, where) for v in value) + "]"
    shape = f"{value.ndim}-D " if type(value).__name__ == "ndarray" else ""
    raise InputError(f"got {shape}{type(value).__name__}; allowed: a number, string, bool or list (numpy scalars and "
                     "1-D arrays too)", parameter=where)


#: (table, key) of a spec whose value is a file path [-].
_PATH_KEYS = {("catalogs", "drones"), ("catalogs", "cells"), ("model", "weather")}


def _bundled(key):
    """Names that stand for a bundled file under this key, not a path [-]."""
    if key != "weather":
        return ()
    from optim import weather

    return tuple(weather.BUNDLED)


def _toml_key(name):
    """A table or key name as TOML: bare when it can be, else quoted, so that a name like ``"distance km"`` is the
    spec's unknown key (with its closest name), not 'not valid TOML' about a file the user never wrote [-]."""
    import re

    name = str(name)
    return name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else _toml_value(name, "")


def spec_to_toml(spec):
    """The TOML text of a sweep spec given as a dict of tables (``{"grid": {...}, "model": {...}}``) [-]."""
    lines = []
    for table, content in spec.items():
        if not isinstance(content, dict):
            raise InputError("must be a dict (a TOML table)", parameter=f"spec[{table!r}]")
        lines.append(f"[{_toml_key(table)}]")
        for key, value in content.items():
            if (table, key) in _PATH_KEYS and isinstance(value, (str, Path)) and str(value) not in _bundled(key):
                value = str(Path(value).expanduser().resolve())  # relative to the working folder, not the TOML's
            lines.append(f"{_toml_key(key)} = {_toml_value(value, f'spec[{table!r}][{key!r}]')}")
        lines.append("")
    return "\n".join(lines)


def load_sweep_spec(spec):
    """A validated :class:`optim.sweep.Spec` from a TOML path, a dict of tables or a Spec [-]."""
    from optim import sweep

    if isinstance(spec, (str, Path)):
        bundled = bundled_instead(spec, studies_dir() / "specs")
        if bundled is not None:
            raise InputError(f"{spec}: no such spec file; a spec of that name is bundled: {bundled}")
        return sweep.load_spec(spec)
    if isinstance(spec, sweep.Spec):
        return spec
    if not isinstance(spec, dict):  # an int or a list reached the engine as AttributeError: 'int' object has no 'kernel'
        raise InputError(f"got {type(spec).__name__}; allowed: a TOML spec file (a path), its tables as a dict or an "
                         "optim.sweep.Spec", parameter="spec")
    import dataclasses
    import re
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.toml"
        path.write_text(spec_to_toml(spec), encoding="utf-8")
        try:
            loaded = sweep.load_spec(path)
        except InputError as exc:  # the file is ours, not the user's: name the dict's table and key only
            raise InputError(re.sub("^" + re.escape(str(path)) + r"(:\d+)?: ", "", str(exc)), parameter="spec") from None
    return dataclasses.replace(loaded, path=None)  # no file: the manifest's spec_file is null


@keyword_errors
def run_sweep(spec, out, *, resume=False, progress=False, engine="local", workers=None, scheduler=None,
              figures=True):
    """Sweep a grid of scenarios into per-scenario Pareto fronts (``optim sweep``).

    Parameters
    ----------
    spec : str, Path, dict or optim.sweep.Spec
        A TOML spec file, or its tables as a dict, e.g.
        ``{"grid": {"distance_km": [50, 100]}, "model": {"objective": "tjt"}}`` [-].
    out : str or Path
        Output folder: new, empty, or an earlier run with ``resume=True`` [-].
    resume : bool
        Keep the valid chunks of an interrupted run [-].
    progress : bool or callable
        False (default) is silent; True prints a line every few seconds on stderr; a callable
        receives an :class:`optim.sweep.Progress` snapshot after every chunk [-].
    engine : {"local", "dask"}
        Run chunks in this process or on a Dask cluster [-].
    workers : int, optional
        ``engine="dask"``: worker processes of a LocalCluster [-].
    scheduler : str, optional
        ``engine="dask"``: address of a running scheduler [-].
    figures : bool
        Draw the PNG front figures of a search sweep at the end (``optim sweep --no-figures``
        skips them); every other file is the same either way [-].

    Returns
    -------
    SweepResult
        The folder and manifest; ``.designs()`` and ``.pareto()`` read the tables [-].
    """
    from optim import sweep

    check_path("out", out, "an output folder (a path)")
    for name, value in (("resume", resume), ("figures", figures)):
        if type(value).__name__ not in ("bool", "bool_"):  # figures="no" drew the figures
            raise InputError(f"got {value!r}; allowed: True or False", parameter=name)
    if engine != "dask" and (workers is not None or scheduler is not None):
        raise InputError("allowed only with {engine} dask", parameter="workers", refs=("engine",))
    if workers is not None and (type(workers).__name__ == "bool" or not isinstance(workers, numbers.Integral)
                                or workers < 1):  # workers="2" was TypeError: '<' not supported
        raise InputError("allowed: an integer >= 1", parameter="workers", value=repr(workers))
    spec = load_sweep_spec(spec)
    sweep.check_out_dir(spec, out, resume)
    manifest = sweep.run_sweep(spec, out, resume=resume, progress=progress, engine=engine, workers=workers,
                               scheduler=scheduler, figures=figures)
    return SweepResult(out=Path(out), manifest=manifest)


# ---- Pareto fronts and the best design per scenario ----------------------------------------------

#: Objective name -> (column, sense) of the design tables.
OBJECTIVES = {"tjt": ("tjt_h", "min"), "cost": ("cost_usd", "min"), "energy": ("e_a2g_J", "max")}


def _check_by(frame, by):
    """Raise :class:`InputError` unless every column of ``by`` (a name or a list) is in ``frame`` [-]."""
    names = [] if by is None else [by] if isinstance(by, str) else list(by)
    missing = [c for c in names if c not in frame.columns]
    if missing:
        raise InputError(f"column {missing[0]!r} not in the frame; allowed: {', '.join(map(str, frame.columns))}",
                         parameter="by")


def pareto_front(frame, objectives=None, *, by=None, keep_duplicates=True):
    """Rows of any DataFrame on the Pareto front of the given objectives.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per design [-].
    objectives : dict of str to {"min", "max"}, optional
        Column -> sense; ``{"tjt_h": "min", "cost_usd": "min"}`` by default [-].
    by : str or list of str, optional
        Columns naming a scenario: one front per group [-].
    keep_duplicates : bool
        Keep every row of a non-dominated objective vector [-].

    Returns
    -------
    pandas.DataFrame
        The non-dominated rows, sorted by the objectives [-].
    """
    import pandas as pd

    from optim.design import pareto

    objectives = check_objectives(frame, objectives or {"tjt_h": "min", "cost_usd": "min"})
    _check_by(frame, by)
    if by is None:
        return pareto.pareto_front(frame, objectives, keep_duplicates=keep_duplicates)
    parts = [pareto.pareto_front(group, objectives, keep_duplicates=keep_duplicates)
             for _, group in frame.groupby(by, sort=True, dropna=False)]
    return pd.concat(parts, ignore_index=True) if parts else frame.head(0)


def best_per_scenario(frame, by, objective="tjt"):
    """The best feasible row per scenario of a design table.

    Parameters
    ----------
    frame : pandas.DataFrame
        Designs, e.g. the concatenated ``best`` tables of several :func:`optim.run_design`
        calls or :meth:`SweepResult.designs` [-].
    by : str or list of str
        Columns naming a scenario (e.g. ``"distance_km"``) [-].
    objective : {"tjt", "cost", "energy"} or str
        Objective name (ties broken as :func:`run_design` breaks them), or a column to minimise [-].

    Returns
    -------
    pandas.DataFrame
        One row per scenario, in scenario order; rows with ``feasible == False`` or a missing
        objective value are never chosen; it is run_design's top design for that scenario [-].
    """
    _check_by(frame, by)
    column, sense = OBJECTIVES.get(objective, (objective, "min"))
    if column not in frame.columns:
        raise InputError(f"column {column!r} not in the frame", parameter="objective", value=objective)
    keep = frame[column].notna()
    if "feasible" in frame.columns:
        keep &= frame["feasible"].astype(bool)
    rows = frame[keep]
    if objective in OBJECTIVES:  # the search's order, ties included (optim.design.search.rank_order)
        from optim.design.search import rank_order

        rows = rows.iloc[rank_order(rows, objective)]
    else:
        rows = rows.sort_values(column, ascending=(sense == "min"), kind="stable")
    return rows.groupby(by, sort=True).head(1).sort_values(by, kind="stable").reset_index(drop=True)
