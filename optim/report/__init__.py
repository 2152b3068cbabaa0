"""One self-contained HTML report of a sweep's output folder (``optim report DIR``).

The report embeds the fronts of ``pareto.csv``, the scenarios of ``designs.parquet``, the
manifest's facts and, for the cost-front designs the simulator can build, their chain-building
schedule (:func:`optim.design.simulated.simulate_design`, the simulator of Fig. 2 of [1]). Plots
are drawn in the browser by plotly.js (its "basic" bundle, inlined: no network at view time;
SVG points, 1.2 MB against 4.8 MB for the full bundle). The numbers shown are the sweep's own:
the report computes no physics except the schedules, which it checks against the sweep's TJT
(Eq. 3 of [1]) before it shows them.
"""

from __future__ import annotations

import html
import json
import math
import numbers
from pathlib import Path

from optim.api_defaults import DEFAULTS
from optim.errors import InputError, OptimError

#: Folder of the template and the inlined plotly.js bundle (plotly.js-basic-dist-min 4.1.1, MIT).
ASSETS = Path(__file__).with_name("assets")
#: Most points drawn per chart and scenario; a larger front is thinned for display only [-].
MAX_POINTS = DEFAULTS["report_max_points"]
#: Longest chain whose schedule is embedded (n (n + 1) / 2 flights) [-].
GANTT_MAX_HOPS = 40
#: Most schedules embedded in one report (each costs a simulation and up to ~2 n^2 intervals) [-].
MAX_SCHEDULES = DEFAULTS["report_max_schedules"]
#: Columns of a front carried into the report (those pareto.csv has) [-].
FRONT_COLUMNS = ("design_id", "drone", "drone_id", "cell_id", "panel_area_cm2", "hops", "hop_length_km",
                 "battery_mass_kg", "battery_energy_Wh", "charge_time_h", "tjt_h", "cost_usd", "e_a2g_J",
                 "binding", "ties")
#: Axes (x, y) of each front's chart, by front name (:data:`optim.sweep.kernels` names the fronts) [-].
FRONT_AXES = {"tjt-cost": ("tjt_h", "cost_usd"), "tjt-cost-energy": ("tjt_h", "e_a2g_J")}
#: Grid columns that identify a scenario, as pareto.csv and designs.parquet name them [-].
GRID_COLUMNS = ("distance_km", "payload_kg", "max_tjt_h", "budget_usd", "min_energy_kJ",
                "scenario_panel_area_cm2")

#: Why a row of the chain kernel's designs.parquet (no ``reason`` column) is not feasible, by its status
#: (:data:`optim.sweep.CHAIN_COLUMNS`) [-].
CHAIN_REASONS = {"ok": "over the time limit, the budget or max_hops",
                 "infeasible": "payload over the drone's known lift limit",
                 "lift unverified": "lift unverified: no published lift limit for this payload",
                 "skipped": "skipped: the datasheet lacks a figure the chain model needs"}


def _read_manifest(out_dir):
    path = out_dir / "manifest.json"
    from optim.report.manifest import check_manifest

    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"{path}: not found; allowed: the output folder of 'optim sweep'") from None
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: cannot read the manifest ({exc})") from None
    check_manifest(path, manifest)
    return manifest


def sweep_files(out_dir):
    """Paths of a sweep's outputs, checked to exist.

    Parameters
    ----------
    out_dir : str or Path
        Output folder of ``optim sweep`` [-].

    Returns
    -------
    dict
        ``manifest`` (the parsed manifest.json), ``designs`` and ``pareto`` (paths) [-].

    Raises
    ------
    InputError
        A file missing, or a manifest that is not the one ``optim sweep`` wrote beside these files
        (:mod:`optim.report.manifest`) [-].
    """
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        what = "not a folder" if out_dir.exists() else "no such folder"
        raise InputError(f"{out_dir}: {what}; allowed: the output folder of 'optim sweep'", parameter="out_dir")
    manifest = _read_manifest(out_dir)
    files = {"manifest": manifest}
    for name, file in (("designs", "designs.parquet"), ("pareto", "pareto.csv")):
        path = out_dir / file
        if not path.is_file():
            raise InputError(f"{path}: not found (status of the sweep: {manifest.get('status', '?')})")
        files[name] = path
    from optim.report.manifest import check_counts

    check_counts(out_dir / "manifest.json", manifest, files["designs"], files["pareto"])
    return files


def thin_front(x, y, max_points=MAX_POINTS):
    """Indices of at most about ``max_points`` points that keep the shape of a front, for display.

    The plane of (log x, log y) is cut into a square grid; the first point of each occupied cell
    is kept, and so are the extremes of each axis. Below ``max_points`` every index is returned.

    Parameters
    ----------
    x, y : array_like
        Coordinates of the front's points, > 0 where finite [any unit].
    max_points : int
        Display budget [-].

    Returns
    -------
    numpy.ndarray
        Sorted indices into ``x`` [-].
    """
    import numpy as np

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = len(x)
    if n <= max_points:
        return np.arange(n)
    keep = {int(np.nanargmin(x)), int(np.nanargmax(x)), int(np.nanargmin(y)), int(np.nanargmax(y))}
    bins = max(1, int(math.sqrt(max_points / 2)))
    cells = []
    for v in (x, y):
        lv = np.log(np.where(v > 0, v, np.nan))
        lo, hi = np.nanmin(lv), np.nanmax(lv)
        span = hi - lo if hi > lo else 1.0
        cells.append(np.nan_to_num(np.floor((lv - lo) / span * (bins - 1e-9)), nan=-1).astype(np.int64))
    code = cells[0] * (bins + 1) + cells[1]
    _, first = np.unique(code, return_index=True)
    return np.array(sorted(keep | {int(i) for i in first}))


def _columnar(frame):
    """A frame as {column: list}, text columns dictionary-encoded ({"dict": [...], "codes": [...]})."""
    import numpy as np

    out = {}
    for name in frame.columns:
        col = frame[name]
        if col.dtype.kind in "biuf":
            values = col.to_numpy(dtype=float)
            out[name] = [None if not math.isfinite(v) else (int(v) if v.is_integer() and abs(v) < 2**53 else float(v))
                         for v in values.tolist()]
        else:
            text = col.astype("string").fillna("")
            uniques, codes = np.unique(text.to_numpy(dtype=object).astype(str), return_inverse=True)
            out[name] = {"dict": uniques.tolist(), "codes": codes.tolist()}
    return out


def _columns_of(con, path):
    return [r[0] for r in con.execute("DESCRIBE SELECT * FROM read_parquet(?)", [str(path)]).fetchall()]


def scenario_summary(designs_path, manifest):
    """One row per scenario of the spec: grid values, design counts, why nothing is feasible.

    Parameters
    ----------
    designs_path : str or Path
        designs.parquet of the sweep [-].
    manifest : dict
        Its parsed manifest.json; ``spec.grid`` gives the scenarios, numbered as the product of
        the axes in the order of :data:`optim.sweep.AXES` (the last varies fastest) [-].

    Returns
    -------
    pandas.DataFrame
        ``scenario_id``, :data:`GRID_COLUMNS`, ``n_designs``, ``n_feasible``, ``n_unpriced`` (feasible
        designs without a price, on no front), ``statuses``, ``reason`` [-].
    """
    import itertools

    import duckdb
    import pandas as pd

    from optim.sweep import AXES

    grid = (manifest.get("spec") or {}).get("grid") or {}
    axes = [a for a in AXES if a in grid]
    values = pd.DataFrame(list(itertools.product(*(grid[a] for a in axes))), columns=axes, dtype=float)
    values = values.rename(columns={"panel_area_cm2": "scenario_panel_area_cm2"})
    values.insert(0, "scenario_id", range(len(values)))
    con = duckdb.connect(":memory:")
    try:
        cols = _columns_of(con, designs_path)
        real = "design_id <> ''" if "design_id" in cols else "true"
        if "reason" in cols:
            reason = "mode(reason) FILTER (WHERE NOT feasible AND reason <> '')"
        elif "status" in cols:  # the chain kernel: why an unfeasible row is so, from its status
            q = {k: "'" + v.replace("'", "''") + "'" for k, v in CHAIN_REASONS.items()}
            cases = " ".join(f"WHEN '{k}' THEN {v}" for k, v in q.items())
            reason = (f"coalesce(mode(CASE CAST(status AS VARCHAR) {cases} ELSE CAST(status AS VARCHAR) END) FILTER "
                      f"(WHERE NOT feasible AND status <> 'skipped'), {q['skipped']})")
        else:
            reason = "NULL"
        unpriced = "feasible AND cost_usd IS NULL" if "cost_usd" in cols else "false"
        counts = con.execute(
            f"SELECT scenario_id, count(*) FILTER (WHERE {real}) AS n_designs, "
            "count(*) FILTER (WHERE feasible) AS n_feasible, "
            f"count(*) FILTER (WHERE {unpriced}) AS n_unpriced, "
            "string_agg(DISTINCT status, ' | ' ORDER BY status) AS statuses, "
            f"{reason} AS reason FROM read_parquet(?) GROUP BY scenario_id ORDER BY scenario_id",
            [str(designs_path)]).df()
    finally:
        con.close()
    frame = values.merge(counts, on="scenario_id", how="left")
    for c in ("n_designs", "n_feasible", "n_unpriced"):
        frame[c] = frame[c].fillna(0).astype("int64")
    for c in GRID_COLUMNS:
        if c not in frame.columns:
            frame[c] = float("nan")
    return frame[["scenario_id", *GRID_COLUMNS, "n_designs", "n_feasible", "n_unpriced", "statuses", "reason"]]


def _paper_marks(designs_path, scenarios):
    """Rows of designs.parquet that are the paper's Table 8/9 designs, in the scenarios they match."""
    import duckdb
    import pandas as pd

    from optim.sweep import PAPER_CELL_ID, PAPER_DESIGNS, PAPER_DISTANCE_KM, PAPER_PANEL_AREA_CM2

    wanted = []
    for table, payload, drone, hops, printed in PAPER_DESIGNS:
        hit = scenarios[(abs(scenarios["distance_km"] - PAPER_DISTANCE_KM) < 1e-9)
                        & (abs(scenarios["payload_kg"] - payload) < 1e-12)]
        for sid in hit["scenario_id"]:
            wanted.append((int(sid), table, drone, hops, printed))
    if not wanted:
        return pd.DataFrame()
    keys = pd.DataFrame(wanted, columns=["scenario_id", "paper_table", "drone", "hops", "printed_cost_usd"])
    con = duckdb.connect(":memory:")
    try:
        if not {"drone", "panel_area_cm2", "e_a2g_J"} <= set(_columns_of(con, designs_path)):
            return pd.DataFrame()  # the chain kernel's designs.parquet names no drone
        con.register("keys", keys)
        return con.execute(
            "SELECT k.scenario_id, k.paper_table, k.printed_cost_usd, d.design_id, d.drone, d.hops, d.tjt_h, "
            "d.cost_usd, d.e_a2g_J FROM read_parquet(?) d JOIN keys k ON d.scenario_id = k.scenario_id "
            "AND d.drone = k.drone AND d.hops = k.hops "
            f"WHERE d.feasible AND d.cell_id = {PAPER_CELL_ID} AND d.panel_area_cm2 = {PAPER_PANEL_AREA_CM2} "
            "ORDER BY k.scenario_id, d.tjt_h", [str(designs_path)]).df()
    finally:
        con.close()


def _schedules(front, manifest, max_schedules=MAX_SCHEDULES):
    """Chain-building schedules of the cost-front designs: ({design_id: schedule}, {design_id: reason}).

    Each design is simulated by :func:`optim.design.simulated.simulate_design` (one drone airborne at a
    time, as in [1]) and kept only where the simulator's chain is the sweep's: same hop count and
    Eq. 3 of [1] equal to the row's TJT (relative 1e-6).
    """
    import numpy as np

    from optim import catalog
    from optim.design import search

    model = dict((manifest.get("spec") or {}).get("model") or {})
    paths = manifest.get("catalogs") or {}
    try:
        drones = catalog.drones((paths.get("drones") or {}).get("path"))
        cells = catalog.cells((paths.get("cells") or {}).get("path"))
    except (InputError, OSError) as exc:
        return {}, {d: f"catalogs unavailable ({exc})" for d in front["design_id"]}
    done, why = {}, {}
    for row in front.itertuples(index=False):
        if len(done) >= max_schedules:
            why[row.design_id] = f"not simulated: the report embeds at most {max_schedules} schedules (max_schedules)"
            continue
        if row.hops > GANTT_MAX_HOPS:
            why[row.design_id] = f"{row.hops} hops: schedules are embedded up to {GANTT_MAX_HOPS} hops"
            continue
        try:
            scenario = search.Scenario(distance=row.distance_km * 1e3, payload=row.payload_kg,
                                       panel_areas=(row.panel_area_cm2 * 1e-4,), **model)
            result = search.simulate_design(row, drones, cells, scenario, airborne=1)
        except OptimError as exc:  # an input the simulator refuses, or a chain it cannot complete
            why[row.design_id] = f"not simulated ({exc})"
            continue
        if result is None:
            why[row.design_id] = f"model kind '{row.model_kind}': the simulator models datasheet drones only"
            continue
        if result.hops != row.hops or not math.isclose(result.tjt_h, row.tjt_h, rel_tol=1e-6):
            why[row.design_id] = (f"the simulator's chain ({result.hops} hops, TJT: {result.tjt_h:.4g} h) "
                                  f"is not this design's ({row.hops} hops, {row.tjt_h:.4g} h)")
            continue
        s = result.schedule
        done[row.design_id] = {
            "makespan_h": result.makespan_h, "eq3_h": result.tjt_h, "flights": result.flights,
            "drone": s["drone"].astype(int).tolist(), "kind": s["kind"].astype(str).tolist(),
            "start_h": np.round(s["start_s"].to_numpy() / 3600.0, 6).tolist(),
            "end_h": np.round(s["end_s"].to_numpy() / 3600.0, 6).tolist()}
    return done, why


def report_data(out_dir, *, max_points=MAX_POINTS, max_schedules=MAX_SCHEDULES, files=None):
    """Everything the report page shows, as one JSON-ready dict.

    Parameters
    ----------
    out_dir : str or Path
        Output folder of ``optim sweep`` [-].
    max_points : int
        Most points drawn per chart and scenario [-].
    max_schedules : int
        Most chain-building schedules embedded (cost-front designs in scenario order) [-].
    files : dict, optional
        :func:`sweep_files` of ``out_dir``, when read already [-].

    Returns
    -------
    dict
        ``facts``, ``scenarios``, ``fronts``, ``thinned``, ``absent`` (front name -> the one line saying why
        the sweep has no such front and the page no chart of it), ``paper``, ``gantt``, ``gantt_missing`` [-].
    """
    import pandas as pd

    files = sweep_files(out_dir) if files is None else files
    manifest = files["manifest"]
    pareto = pd.read_csv(files["pareto"], keep_default_na=True)
    scenarios = scenario_summary(files["designs"], manifest)
    fronts, thinned, absent = {}, {}, {}
    written = manifest.get("fronts") or {}
    for name, axes in FRONT_AXES.items():
        lacking = [a for a in axes if a not in pareto.columns]
        if (written and name not in written) or lacking:
            kernel = ((manifest.get("spec") or {}).get("run") or {}).get("kernel", "search")
            absent[name] = (f"no chart of the {name} front ({axes[1]} vs {axes[0]}): the {kernel} kernel writes "
                            "no such front"
                            + (f" (its pareto.csv has no {', '.join(lacking)} column)" if lacking else ""))
        f = pareto[pareto["front"] == name].sort_values(["scenario_id", "tjt_h"], kind="stable")
        cols = ["scenario_id"] + [c for c in FRONT_COLUMNS if c in f.columns]
        fronts[name] = {"n": len(f), **_columnar(f[cols].reset_index(drop=True))}
        thinned[name] = {}
        if not lacking:
            offsets = f.reset_index(drop=True).groupby("scenario_id").indices
            for sid, idx in offsets.items():
                if len(idx) > max_points:
                    keep = thin_front(f[axes[0]].to_numpy()[idx], f[axes[1]].to_numpy()[idx], max_points)
                    thinned[name][str(int(sid))] = keep.tolist()
    cost_front = pareto[pareto["front"] == "tjt-cost"]
    needed = {"battery_energy_Wh", "payload_kg", "model_kind", "total_mass_kg", "panel_area_cm2"}
    if needed <= set(cost_front.columns):
        gantt, missing = _schedules(cost_front.sort_values(["scenario_id", "tjt_h"], kind="stable"), manifest,
                                    max_schedules)
    else:
        gantt, missing = {}, {d: "pareto.csv of this kernel has no battery energy: no schedule"
                              for d in cost_front["design_id"]}
    paper = _paper_marks(files["designs"], scenarios)
    facts = {k: manifest.get(k) for k in ("format", "status", "sha256", "spec_file", "optim_version", "engine",
                                          "counts", "scenarios_not_evaluated", "fronts", "timings_s", "files")}
    facts["catalogs"] = manifest.get("catalogs")
    facts["spec"] = manifest.get("spec")
    facts["out_dir"] = str(Path(out_dir))
    return {"facts": facts, "scenarios": _columnar(scenarios), "fronts": fronts, "thinned": thinned,
            "absent": absent, "paper": _columnar(paper) if len(paper) else {}, "gantt": gantt, "gantt_missing": missing,
            "grid_columns": list(GRID_COLUMNS), "max_points": max_points}


def render_html(data):
    """The report page for :func:`report_data`'s dict, scripts inlined [-]."""
    template = (ASSETS / "template.html").read_text(encoding="utf-8")
    plotly = (ASSETS / "plotly-basic.min.js").read_text(encoding="utf-8")
    # every "<" of the data as \u003c (the same JSON): no text of it (a drone named "</script>" or
    # "<!--<script>") can end or re-open the script element it sits in
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")
    title = f"optim sweep report: {data['facts'].get('spec_file') or data['facts']['out_dir']}"
    page = template.replace("{{TITLE}}", html.escape(title))
    head, tail = page.split("/*{{PLOTLY}}*/", 1)
    tail_a, tail_b = tail.split("/*{{DATA}}*/", 1)
    return head + plotly + tail_a + payload + tail_b


def _check_destination(out_dir, path, manifest):
    """Refuse to write the page over one of the sweep's own files (its data, manifest, figures, chunks)."""
    if not path.exists():
        return
    target = path.resolve()
    own = {(out_dir / n).resolve() for n in ("manifest.json", "designs.parquet", "pareto.csv")}
    own |= {(out_dir / str(n)).resolve() for n in (manifest.get("files") or [])}
    chunks = (out_dir / "chunks").resolve()
    what = ("a folder" if target.is_dir() else "a file of the sweep" if target in own or chunks in target.parents
            else None if _is_report(target) else "a file that is no optim report")  # a user's notes.txt was replaced
    if what is not None:
        raise InputError(f"{path}: is {what}; allowed: a new .html file or an earlier report (default DIR/report.html)",
                         parameter="output")


def _is_report(path):
    """Whether the file begins as :func:`render_html`'s pages do (so it may be written over) [-]."""
    head = (ASSETS / "template.html").read_text(encoding="utf-8").split("{{TITLE}}", 1)[0] + "optim sweep report: "
    try:
        with open(path, "rb") as f:
            return f.read(len(head.encode()) + 1).startswith(head.encode())
    except OSError:
        return False


def write_report(out_dir, path=None, *, max_points=MAX_POINTS, max_schedules=MAX_SCHEDULES):
    """Write a sweep's report, one self-contained HTML file.

    Parameters
    ----------
    out_dir : str or Path
        Output folder of ``optim sweep`` [-].
    path : str or Path, optional
        Destination (default ``out_dir/report.html``); its folder must exist
        (:func:`optim.io.check_output_file`) [-].
    max_points : int
        Most points drawn per chart and scenario; the table keeps every row [-].
    max_schedules : int
        Most chain-building schedules embedded [-].

    Returns
    -------
    pathlib.Path
        The file written (atomically) [-].
    """
    from optim import io

    for name, value, low in (("max_points", max_points, 10), ("max_schedules", max_schedules, 0)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low:
            raise InputError(f"allowed: an integer >= {low}", parameter=name,
                             value=value if isinstance(value, numbers.Real) else repr(value))
    if path is not None:
        io.check_output_file(path, "output")
    path = Path(out_dir) / "report.html" if path is None else Path(path)
    files = sweep_files(out_dir)
    _check_destination(Path(out_dir), path, files["manifest"])  # before the page's work
    data = report_data(out_dir, max_points=int(max_points), max_schedules=int(max_schedules), files=files)
    io.write_text(path, render_html(data))
    return path
