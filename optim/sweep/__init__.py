"""Chunked, resumable design-space sweeps and their Pareto fronts.

A sweep is described by a TOML spec (read with :mod:`tomllib`; data only, nothing in it is
executed)::

    [grid]                      # scenario axes: the scenarios are their Cartesian product
    distance_km = [50, 100]     # chain length D (> 0), required
    payload_kg = [0, 0.2]       # payload per node (>= 0); default [0]
    max_tjt_h = [200]           # time limit (> 0); omit for no limit
    budget_usd = [5000]         # cost limit (> 0); omit for no limit
    min_energy_kJ = [0]         # least E_A2G per node (>= 0); default [0]
    panel_area_cm2 = [100]      # panel area (> 0); default [100]

    [model]                     # options shared by every scenario (all optional)
    objective = "tjt"           # energy | tjt | cost
    resize = [0.5, 2.0]         # battery range LO, HI as fractions of the stock battery; omit: stock
    exponent = 1                # 1 | 1.5
    profile = "chain-hop"       # chain-hop | round-trip
    height_m = 0                # climb height (>= 0)
    max_hops = 60               # bound on the number of drones (integer >= 1)
    battery_cost_per_Wh = 0     # (>= 0)
    charging_cost_usd = 100     # charging system per node (>= 0)
    hops = "ceil"               # ceil | paper
    reserve = 0                 # battery fraction kept in reserve, 0 <= reserve < 1
    irradiance_ratio = 1        # (> 0)
    sun = "constant"            # constant | clear-sky (pvlib clear sky at site from start)
    site = [48.1, 11.6]         # [lat, lon] or [lat, lon, alt] [deg, deg, m]; needed by clear-sky
    start = "2026-06-21T06:00:00+00:00"  # ISO-8601 departure time; needed by clear-sky
    charge_efficiency = 1       # fraction of the panel power stored, 0 < value <= 1
    radio_range_km = 5          # longest hop the radio closes (> 0); omit: flight range only

    [catalogs]                  # all optional
    drones = "bundled"          # or a CSV path relative to the spec file
    cells = "bundled"
    drone_ids = [1, 2, 3]       # subsets of the catalogs
    cell_ids = [25]

    [run]
    chunk_size = 8              # scenarios per chunk (integer >= 1)
    kernel = "search"           # search | chain (see below)

Kernels. ``search`` (default) evaluates each scenario with :func:`optim.design.search.evaluate` (battery
optimum, every hop count; the model options above). ``chain`` is the closed-form chain model of
the selection paper, vectorised in :mod:`optim.design.fastchain`: stock batteries, one design per
(scenario, drone, cell) with the smallest hop count, model options ``hops``,
``charging_cost_usd``, ``irradiance_ratio``, ``max_hops`` and ``radio_range_km`` only, no
``min_energy_kJ`` axis, up to :data:`MAX_CHAIN_SCENARIOS` scenarios. Its ``designs.parquet``
holds :data:`CHAIN_COLUMNS`, its ``pareto.csv`` the ``tjt-cost`` front (:data:`CHAIN_FRONT_COLUMNS`)
and it draws no figures.

The scenarios are ordered as the product of the axes in the order above (the last axis varies
fastest) and numbered ``scenario_id = 0, 1, ...``; at most :data:`MAX_SCENARIOS` of them. Work
is split into chunks of ``chunk_size`` consecutive scenarios. :func:`run_chunk` is a pure
function of (spec, chunk index), so chunks map to tasks: :func:`run_sweep` runs them in process
(``engine="local"``) or on a Dask cluster (``engine="dask"``), and fronts combine as a reduction
(:func:`merge`, the front of the union of fronts), so every engine writes the same bytes.

Output folder of :func:`run_sweep`:

- ``manifest.json``: the spec, its hash, catalogs, version, status, timings, counts, chunks
  (written first, so an interrupted sweep can be resumed);
- ``chunks/chunk-NNNNN.parquet`` and ``chunks/front-NNNNN.parquet``: each chunk's designs and
  local fronts;
- ``designs.parquet``: every design of every scenario (:data:`SWEEP_COLUMNS`), chunks in order;
- ``pareto.csv``: per scenario the non-dominated feasible designs of two fronts (column
  ``front``): ``tjt-cost`` (min tjt_h, min cost_usd) and ``tjt-cost-energy`` (min tjt_h,
  min cost_usd, max e_a2g_J). Designs whose cost is unknown are left out of both;
- ``fronts_cost_tjt.png`` and ``fronts_energy_tjt.png``: one panel per scenario.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

from optim.errors import InputError

#: Largest number of scenarios a spec may define [-].
MAX_SCENARIOS = 10_000
#: Largest number of scenarios of a spec with ``kernel = "chain"`` [-].
MAX_CHAIN_SCENARIOS = 1_000_000
#: Sweep kernels (``[run] kernel``).
KERNELS = ("search", "chain")
#: Model keys the chain kernel uses (the others belong to the search model).
CHAIN_MODEL_KEYS = ("hops", "charging_cost_usd", "irradiance_ratio", "max_hops", "radio_range_km")
#: Sun models of ``[model] sun``.
SUNS = ("constant", "clear-sky")
#: Largest chunk size [-].
MAX_CHUNK_SIZE = 10_000
#: Most scenario panels drawn in the sweep's figures (the first ones by scenario_id) [-].
MAX_PANELS = 24
#: Most background design points drawn per panel [-].
MAX_CLOUD_POINTS = 5000
#: Float format of pareto.csv [-].
FLOAT_FORMAT = "%.10g"
#: Fronts written to pareto.csv: name -> objectives.
FRONTS = {
    "tjt-cost": {"tjt_h": "min", "cost_usd": "min"},
    "tjt-cost-energy": {"tjt_h": "min", "cost_usd": "min", "e_a2g_J": "max"},
}
MANIFEST_FORMAT = "optim-sweep/1"

# axis -> (Scenario field, factor to SI, default values, zero allowed)
AXES = {
    "distance_km": ("distance", 1e3, None, False),
    "payload_kg": ("payload", 1.0, (0.0,), True),
    "max_tjt_h": ("max_tjt", 3600.0, (None,), False),
    "budget_usd": ("budget", 1.0, (None,), False),
    "min_energy_kJ": ("min_e_a2g", 1e3, (0.0,), True),
    "panel_area_cm2": ("panel_areas", 1e-4, (100.0,), False),
}
MODEL_KEYS = ("objective", "resize", "exponent", "profile", "height_m", "max_hops", "battery_cost_per_Wh",
              "charging_cost_usd", "hops", "reserve", "irradiance_ratio", "sun", "site", "start",
              "charge_efficiency", "radio_range_km")
CATALOG_KEYS = ("drones", "cells", "drone_ids", "cell_ids")
RUN_KEYS = ("chunk_size", "kernel")
TABLES = {"grid": tuple(AXES), "model": MODEL_KEYS, "catalogs": CATALOG_KEYS, "run": RUN_KEYS}

#: Columns of designs.parquet: the scenario, then :data:`optim.design.search.DESIGN_COLUMNS`.
SWEEP_COLUMNS = {
    "scenario_id": "[-] position in the product of the grids",
    "design_id": "[-] stable id: s<scenario>-d<drone>-c<cell>-a<panel cm2>-n<hops> ('' for a failed scenario)",
    "distance_km": "[km] chain length D",
    "payload_kg": "[kg] payload per node",
    "max_tjt_h": "[h] time limit (NaN: none)",
    "budget_usd": "[USD] cost limit (NaN: none)",
    "min_energy_kJ": "[kJ] least E_A2G per node",
    "scenario_panel_area_cm2": "[cm2] panel area of the scenario",
}
#: Status values of a row standing for a whole scenario without designs.
SCENARIO_STATUSES = {"error": "the question is rejected (e.g. unbounded)", "failed": "the solver raised",
                     "empty": "no drone has the data the question needs"}


# ------------------------------------------------------------------------------------------
# the spec
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Spec:
    """A validated sweep spec.

    Attributes
    ----------
    path : pathlib.Path
        The spec file [-].
    grid : dict
        Axis name -> tuple of values in the spec's units (None: no limit) [-].
    model : dict
        Options of :class:`optim.design.search.Scenario` shared by every scenario (SI) [-].
    drones_path, cells_path : str or None
        Catalog files (None: bundled) [-].
    drone_ids, cell_ids : tuple of int or None
        Catalog subsets [-].
    chunk_size : int
        Scenarios per chunk [-].
    kernel : str
        ``search`` or ``chain`` (see the module docstring) [-].
    canonical : dict
        The normalised spec content the hash is computed over [-].
    sha256 : str
        SHA-256 of the canonical content (JSON, sorted keys) [-].
    """

    path: Path
    grid: dict
    model: dict
    drones_path: str | None
    cells_path: str | None
    drone_ids: tuple | None
    cell_ids: tuple | None
    chunk_size: int
    canonical: dict
    sha256: str
    kernel: str = "search"

    @property
    def shape(self):
        """Sizes of the grid axes, in scenario order [-]."""
        return tuple(len(v) for v in self.grid.values())

    @property
    def n_scenarios(self):
        """Number of scenarios [-]."""
        return math.prod(len(v) for v in self.grid.values())

    @property
    def n_chunks(self):
        """Number of chunks [-]."""
        return -(-self.n_scenarios // self.chunk_size)

    def scenario_values(self):
        """The grid points in scenario order: list of dicts axis -> value (spec units) [-]."""
        axes = list(self.grid)
        return [dict(zip(axes, combo)) for combo in itertools.product(*(self.grid[a] for a in axes))]

    def scenario(self, values):
        """The :class:`optim.design.search.Scenario` of one grid point.

        Parameters
        ----------
        values : dict
            Axis -> value in spec units, as from :meth:`scenario_values` [-].

        Returns
        -------
        optim.design.search.Scenario
            The question, SI units [-].
        """
        from optim.design.search import Scenario

        kw = dict(self.model)
        for axis, value in values.items():
            name, factor = AXES[axis][0], AXES[axis][1]
            si = None if value is None else value * factor
            kw[name] = (si,) if name == "panel_areas" else si
        return Scenario(**kw)

    def chunk_range(self, index):
        """(first, stop) scenario ids of chunk ``index`` [-]."""
        first = index * self.chunk_size
        return first, min(first + self.chunk_size, self.n_scenarios)


def _line_of(text, table, key):
    """1-based line of ``key =`` inside ``[table]`` (or of the table header when key is None)."""
    current = None
    header = re.compile(r"^\s*\[\s*([A-Za-z0-9_.\-\"']+)\s*\]")
    for number, line in enumerate(text.splitlines(), 1):
        m = header.match(line)
        if m:
            current = m.group(1).strip("\"'")
            if key is None and current == table:
                return number
            continue
        if key is not None and current == table and re.match(rf"^\s*[\"']?{re.escape(key)}[\"']?\s*=", line):
            return number
    return 1


class _Checker:
    def __init__(self, path, text):
        self.path, self.text = path, text

    def fail(self, table, key, message):
        line = _line_of(self.text, table, key)
        where = f"[{table}]" if key is None else f"[{table}] {key}"
        raise InputError(f"{self.path}:{line}: {where}: {message}")

    @staticmethod
    def is_number(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    def number(self, table, key, v, *, zero=False, low=None, integer=False):
        if integer:
            if not isinstance(v, int) or isinstance(v, bool):
                self.fail(table, key, f"got {v!r}; allowed: an integer")
        elif not self.is_number(v):
            self.fail(table, key, f"got {v!r} ({type(v).__name__}); allowed: a number")
        if not math.isfinite(v):
            self.fail(table, key, f"got {v!r}; allowed: a finite number")
        if low is not None:
            if v < low:
                self.fail(table, key, f"got {v!r}; allowed: >= {low}")
        elif (v < 0) if zero else (v <= 0):
            self.fail(table, key, f"got {v!r}; allowed: a number {'>=' if zero else '>'} 0")
        return float(v) if not integer else int(v)

    def choice(self, table, key, v, allowed):
        if not isinstance(v, str) or v not in allowed:
            self.fail(table, key, f"got {v!r}; allowed: {' | '.join(allowed)}")
        return v

    def id_list(self, table, key, v):
        if not isinstance(v, list) or not v:
            self.fail(table, key, f"got {v!r}; allowed: a non-empty list of integers")
        for item in v:
            self.number(table, key, item, integer=True, low=0)
        if len(set(v)) != len(v):
            self.fail(table, key, "a value is repeated")
        return tuple(int(i) for i in v)


def load_spec(path):
    """Read and validate a sweep spec (see the module docstring for the format).

    Parameters
    ----------
    path : str or Path
        TOML spec file [-].

    Returns
    -------
    Spec
        The validated spec [-].

    Raises
    ------
    InputError
        One line naming the file, the line and the key: unreadable file, bad TOML, unknown
        table or key, wrong type, empty grid, out-of-range value, LO > HI, too many scenarios,
        a missing catalog file, catalog ids not in the catalog.
    """
    from optim import catalog
    from optim.model import chain
    from optim.model import node
    from optim.design import search

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such spec file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the spec ({exc})") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from None
    ck = _Checker(path, text)

    for table, content in raw.items():
        if table not in TABLES:
            line = _line_of(text, table, None)
            raise InputError(f"{path}:{line}: [{table}]: unknown table; allowed: {', '.join(TABLES)}")
        if not isinstance(content, dict):
            ck.fail(table, None, "must be a table [" + table + "]")
        for key in content:
            if key not in TABLES[table]:
                ck.fail(table, key, f"unknown key; allowed: {', '.join(TABLES[table])}")
    if "grid" not in raw or "distance_km" not in raw["grid"]:
        raise InputError(f"{path}:1: [grid] distance_km: missing; a sweep needs at least one chain length")

    grid = {}
    for axis, (_, _, default, zero) in AXES.items():
        if axis not in raw["grid"]:
            grid[axis] = default
            continue
        values = raw["grid"][axis]
        if not isinstance(values, list):
            ck.fail("grid", axis, f"got {values!r}; allowed: a list of numbers, e.g. {axis} = [1, 2]")
        if not values:
            ck.fail("grid", axis, "empty grid; give at least one value (omit the key for its default)")
        checked = tuple(ck.number("grid", axis, v, zero=zero) for v in values)
        if len(set(checked)) != len(checked):
            ck.fail("grid", axis, "a value is repeated")
        grid[axis] = checked
    kernel = "search"
    if "kernel" in raw.get("run", {}):
        kernel = ck.choice("run", "kernel", raw["run"]["kernel"], KERNELS)
    limit = MAX_CHAIN_SCENARIOS if kernel == "chain" else MAX_SCENARIOS
    count = math.prod(len(v) for v in grid.values())
    if count > limit:
        line = _line_of(text, "grid", None)
        raise InputError(f"{path}:{line}: [grid]: {count} scenarios (product of the grid sizes); allowed: at most "
                         f"{limit} with kernel {kernel}")
    if kernel == "chain":
        for key in raw.get("model", {}):
            if key not in CHAIN_MODEL_KEYS:
                ck.fail("model", key, f"not used by kernel chain; allowed: {', '.join(CHAIN_MODEL_KEYS)}")
        if grid["min_energy_kJ"] != (0.0,):
            ck.fail("grid", "min_energy_kJ", "not used by kernel chain (the stock battery model has no E_A2G)")

    m = raw.get("model", {})
    model = {}
    if "objective" in m:
        model["objective"] = ck.choice("model", "objective", m["objective"], search.OBJECTIVES)
    if "resize" in m:
        r = m["resize"]
        if not isinstance(r, list) or len(r) != 2:
            ck.fail("model", "resize", f"got {r!r}; allowed: [LO, HI], fractions of the stock battery")
        lo = ck.number("model", "resize", r[0], zero=True)
        hi = ck.number("model", "resize", r[1])
        if lo > hi:
            ck.fail("model", "resize", f"LO {lo:g} > HI {hi:g}; allowed: [LO, HI] with 0 <= LO <= HI")
        model["resize"] = (lo, hi)
    if "exponent" in m:
        e = ck.number("model", "exponent", m["exponent"])
        if e not in node.EXPONENTS:
            ck.fail("model", "exponent", f"got {e:g}; allowed: 1 | 1.5")
        model["exponent"] = e
    if "profile" in m:
        model["profile"] = ck.choice("model", "profile", m["profile"], tuple(node.PROFILES))
    if "height_m" in m:
        model["height"] = ck.number("model", "height_m", m["height_m"], zero=True)
    if "max_hops" in m:
        model["max_hops"] = ck.number("model", "max_hops", m["max_hops"], integer=True, low=1)
    if "battery_cost_per_Wh" in m:
        model["battery_cost_per_Wh"] = ck.number("model", "battery_cost_per_Wh", m["battery_cost_per_Wh"], zero=True)
    if "charging_cost_usd" in m:
        model["charging_system_cost"] = ck.number("model", "charging_cost_usd", m["charging_cost_usd"], zero=True)
    if "hops" in m:
        model["hops_rule"] = ck.choice("model", "hops", m["hops"], chain.HOP_RULES)
    if "reserve" in m:
        res = ck.number("model", "reserve", m["reserve"], zero=True)
        if res >= 1:
            ck.fail("model", "reserve", f"got {res:g}; allowed: 0 <= reserve < 1")
        model["reserve"] = res
    if "irradiance_ratio" in m:
        model["irradiance_ratio"] = ck.number("model", "irradiance_ratio", m["irradiance_ratio"])
    if "sun" in m:
        model["sun"] = ck.choice("model", "sun", m["sun"], SUNS)
    if "site" in m:
        site = m["site"]
        if not isinstance(site, list) or len(site) not in (2, 3) or not all(ck.is_number(v) for v in site):
            ck.fail("model", "site", f"got {site!r}; allowed: [lat, lon] or [lat, lon, alt] (deg, deg, m)")
        lat, lon = (ck.number("model", "site", v, low=-1e308) for v in site[:2])
        if not (-90 <= lat <= 90 and -180 <= lon <= 180):
            ck.fail("model", "site", f"got {site!r}; allowed: -90 <= lat <= 90, -180 <= lon <= 180")
        alt = ck.number("model", "site", site[2], low=-1e308) if len(site) == 3 else 0.0
        model["site"] = (lat, lon, alt)
    if "start" in m:
        import datetime

        start = m["start"]
        if isinstance(start, datetime.datetime):
            start = start.isoformat()
        if not isinstance(start, str):
            ck.fail("model", "start", f"got {start!r}; allowed: an ISO-8601 time, e.g. \"2026-06-21T06:00:00+00:00\"")
        try:
            datetime.datetime.fromisoformat(start)
        except ValueError:
            ck.fail("model", "start", f"got {start!r}; allowed: an ISO-8601 time, e.g. \"2026-06-21T06:00:00+00:00\"")
        model["start"] = start
    if "charge_efficiency" in m:
        eff = ck.number("model", "charge_efficiency", m["charge_efficiency"])
        if eff > 1:
            ck.fail("model", "charge_efficiency", f"got {eff:g}; allowed: 0 < value <= 1")
        model["charge_efficiency"] = eff
    if "radio_range_km" in m:
        model["radio_range"] = ck.number("model", "radio_range_km", m["radio_range_km"]) * 1e3
    if model.get("sun") == "clear-sky" and ("site" not in model or "start" not in model):
        ck.fail("model", "sun", "clear-sky needs site = [lat, lon] and start = \"ISO-8601\"")

    c = raw.get("catalogs", {})
    paths = {}
    for kind in ("drones", "cells"):
        value = c.get(kind, "bundled")
        if not isinstance(value, str) or not value:
            ck.fail("catalogs", kind, f"got {value!r}; allowed: \"bundled\" or a CSV path relative to the spec")
        if value == "bundled":
            paths[kind] = None
            continue
        p = Path(value)
        p = p if p.is_absolute() else (path.parent / p)
        if not p.is_file():
            ck.fail("catalogs", kind, f"catalog file {p} not found")
        paths[kind] = str(p.resolve())
    ids = {k: (ck.id_list("catalogs", k, c[k]) if k in c else None) for k in ("drone_ids", "cell_ids")}
    drones_frame = catalog.drones(paths["drones"])
    cells_frame = catalog.cells(paths["cells"])
    for key, frame, column in (("drone_ids", drones_frame, "drone_id"), ("cell_ids", cells_frame, "cell_id")):
        if ids[key] is not None:
            missing = sorted(set(ids[key]) - set(frame[column].tolist()))
            if missing:
                ck.fail("catalogs", key, f"ids {missing} not in the catalog")

    run = raw.get("run", {})
    chunk_size = 8
    if "chunk_size" in run:
        chunk_size = ck.number("run", "chunk_size", run["chunk_size"], integer=True, low=1)
        if chunk_size > MAX_CHUNK_SIZE:
            ck.fail("run", "chunk_size", f"got {chunk_size}; allowed: at most {MAX_CHUNK_SIZE}")

    canonical = {
        "format": MANIFEST_FORMAT,
        "grid": {a: list(v) for a, v in grid.items()},
        "model": {k: (list(v) if isinstance(v, tuple) else v) for k, v in sorted(model.items())},
        "catalogs": {
            "drones": {"sha256": _file_sha256(drones_frame.attrs["catalog"]["path"]),
                       "version": drones_frame.attrs["catalog"]["version"], "bundled": paths["drones"] is None},
            "cells": {"sha256": _file_sha256(cells_frame.attrs["catalog"]["path"]),
                      "version": cells_frame.attrs["catalog"]["version"], "bundled": paths["cells"] is None},
            "drone_ids": None if ids["drone_ids"] is None else list(ids["drone_ids"]),
            "cell_ids": None if ids["cell_ids"] is None else list(ids["cell_ids"]),
        },
        "run": {"chunk_size": chunk_size, **({"kernel": kernel} if kernel != "search" else {})},
    }
    digest = hashlib.sha256(json.dumps(canonical, sort_keys=True, separators=(",", ":")).encode()).hexdigest()
    spec = Spec(path=path, grid=grid, model=model, drones_path=paths["drones"], cells_path=paths["cells"],
                drone_ids=ids["drone_ids"], cell_ids=ids["cell_ids"], chunk_size=chunk_size,
                canonical=canonical, sha256=digest, kernel=kernel)
    for values in [dict(zip(grid, (v[0] for v in grid.values())))]:
        try:
            spec.scenario(values).check()
        except InputError as exc:
            raise InputError(f"{path}: {exc}") from None
    return spec


def _file_sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _catalogs(spec):
    from optim import catalog

    d = catalog.drones(spec.drones_path)
    c = catalog.cells(spec.cells_path)
    if spec.drone_ids is not None:
        d = d[d["drone_id"].isin(spec.drone_ids)].reset_index(drop=True)
    if spec.cell_ids is not None:
        c = c[c["cell_id"].isin(spec.cell_ids)].reset_index(drop=True)
    return d, c


# ------------------------------------------------------------------------------------------
# one chunk
# ------------------------------------------------------------------------------------------
def _schema():
    import pyarrow as pa

    from optim.design.search import DESIGN_COLUMNS

    types = {"scenario_id": pa.int64(), "design_id": pa.string(), "distance_km": pa.float64(),
             "payload_kg": pa.float64(), "max_tjt_h": pa.float64(), "budget_usd": pa.float64(),
             "min_energy_kJ": pa.float64(), "scenario_panel_area_cm2": pa.float64()}
    ints = {"drone_id", "cell_id", "hops"}
    strings = {"drone", "model_kind", "binding", "status", "reason"}
    for name in DESIGN_COLUMNS:
        types[name] = (pa.int64() if name in ints else pa.string() if name in strings
                       else pa.bool_() if name == "feasible" else pa.float64())
    return pa.schema(list(types.items()))


def _columns():
    from optim.design.search import DESIGN_COLUMNS

    return list(SWEEP_COLUMNS) + list(DESIGN_COLUMNS)


def _typed(frame):
    """Fix the dtypes of a sweep table (nullable integers for failed-scenario rows)."""
    import pandas as pd

    frame = frame.reindex(columns=_columns())
    out = {}
    for field in _schema():
        s = frame[field.name]
        kind = str(field.type)
        if kind == "int64":
            out[field.name] = pd.array(s, dtype="Int64") if field.name not in ("scenario_id",) else s.astype("int64")
        elif kind == "string":
            out[field.name] = s.astype(object).where(s.notna(), "").astype("str")
        elif kind == "bool":
            out[field.name] = s.fillna(False).astype(bool)
        else:
            out[field.name] = pd.to_numeric(s, errors="coerce").astype("float64")
    return pd.DataFrame(out)


def _scenario_columns(scenario_id, values):
    return {
        "scenario_id": scenario_id,
        "distance_km": values["distance_km"],
        "payload_kg": values["payload_kg"],
        "max_tjt_h": math.nan if values["max_tjt_h"] is None else values["max_tjt_h"],
        "budget_usd": math.nan if values["budget_usd"] is None else values["budget_usd"],
        "min_energy_kJ": values["min_energy_kJ"],
        "scenario_panel_area_cm2": values["panel_area_cm2"],
    }


def evaluate_scenario(spec, scenario_id, drones=None, cells=None):
    """Every design of one scenario, with the scenario columns and design ids.

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    scenario_id : int
        Position in the product of the grids [-].
    drones, cells : pandas.DataFrame, optional
        The (subset) catalogs; loaded from the spec when omitted [-].

    Returns
    -------
    pandas.DataFrame
        :data:`SWEEP_COLUMNS` + :data:`optim.design.search.DESIGN_COLUMNS`. A scenario that cannot be
        evaluated is one row with ``status`` error | failed | empty and the message in
        ``reason`` [-].
    """
    import pandas as pd

    from optim.design import search

    if drones is None or cells is None:
        drones, cells = _catalogs(spec)
    values = spec.scenario_values()[scenario_id]
    head = _scenario_columns(scenario_id, values)
    try:
        result = search.evaluate(drones, cells, spec.scenario(values))
        frame = result.designs
        status, message = "empty", "; ".join(result.notes) or "no designs"
    except InputError as exc:
        frame, status, message = None, "error", str(exc)
    except Exception as exc:  # noqa: BLE001 - any solver failure is recorded and the sweep goes on
        frame, status, message = None, "failed", f"{type(exc).__name__}: {exc}"
    if frame is None or len(frame) == 0:
        row = dict(head, design_id="", status=status, reason=message, feasible=False)
        return _typed(pd.DataFrame([row]))
    frame = frame.reset_index(drop=True)
    for name, value in reversed(list(head.items())):
        frame.insert(0, name, value)
    frame.insert(1, "design_id", [
        f"s{scenario_id:05d}-d{d}-c{c}-a{a:g}-n{n}"
        for d, c, a, n in zip(frame["drone_id"], frame["cell_id"], frame["panel_area_cm2"].round(6), frame["hops"])])
    return _typed(frame)


def scenario_fronts(designs):
    """Per-scenario fronts of a sweep table (feasible designs with a known cost only).

    Parameters
    ----------
    designs : pandas.DataFrame
        Rows of :func:`evaluate_scenario` for one or more scenarios [-].

    Returns
    -------
    pandas.DataFrame
        ``front`` (a key of :data:`FRONTS`) followed by the design columns, sorted by front,
        scenario_id, then the objectives and design_id [-].
    """
    import pandas as pd

    from optim.design.pareto import pareto_front

    ok = designs[designs["feasible"] & designs["cost_usd"].notna()]
    parts = []
    for name, objectives in FRONTS.items():
        for _, group in ok.groupby("scenario_id", sort=True):
            f = pareto_front(group, objectives).copy()
            f.insert(0, "front", name)
            parts.append(f)
    if not parts:
        return _sort_front(pd.DataFrame(columns=["front"] + _columns()).pipe(_front_typed))
    return _sort_front(_front_typed(pd.concat(parts, ignore_index=True)))


def _front_typed(frame):
    import pandas as pd

    typed = _typed(frame.drop(columns=["front"]))
    typed.insert(0, "front", pd.array(frame["front"].astype(object), dtype="str"))
    return typed


def _sort_front(frame):
    frame = frame.assign(_neg_e=-frame["e_a2g_J"])
    frame = frame.sort_values(["front", "scenario_id", "tjt_h", "cost_usd", "_neg_e", "design_id"], kind="mergesort")
    return frame.drop(columns="_neg_e").reset_index(drop=True)


def run_chunk(spec, chunk_index):
    """Evaluate one chunk of scenarios (a pure function of its arguments).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    chunk_index : int
        Chunk number, 0 <= chunk_index < spec.n_chunks [-].

    Returns
    -------
    tuple
        (designs of the chunk's scenarios in scenario order, their local fronts): two
        pandas.DataFrame for the search kernel; a pyarrow.Table (:data:`CHAIN_COLUMNS`) and a
        pandas.DataFrame (:data:`CHAIN_FRONT_COLUMNS`) for the chain kernel [-].
    """
    import pandas as pd

    if spec.kernel == "chain":
        return run_chain_chunk(spec, chunk_index)
    drones, cells = _catalogs(spec)
    first, stop = spec.chunk_range(chunk_index)
    designs = pd.concat([evaluate_scenario(spec, s, drones, cells) for s in range(first, stop)], ignore_index=True)
    designs = _typed(designs)
    return designs, scenario_fronts(designs)


# ------------------------------------------------------------------------------------------
# the chain kernel
# ------------------------------------------------------------------------------------------
#: Columns of designs.parquet with ``kernel = "chain"``: one row per (scenario, drone, cell).
CHAIN_COLUMNS = {
    "scenario_id": "[-] position in the product of the grids",
    "drone_id": "[-] catalog id",
    "cell_id": "[-] solar cell id",
    "hops": "[-] number of drones n (null where skipped)",
    "tjt_h": "[h] total journey time D/v + (n-1) t_c (NaN where skipped)",
    "cost_usd": "[USD] chain cost n (price + charging system) (NaN where the price is unknown)",
    "feasible": "[-] status ok, within the time limit, the budget and max_hops",
    "status": "[-] ok | infeasible (payload over a known limit) | skipped (datasheet gap)",
}
#: Columns of pareto.csv with ``kernel = "chain"`` (front ``tjt-cost`` only).
CHAIN_FRONT_COLUMNS = {
    "front": "[-] tjt-cost",
    "scenario_id": "[-] position in the product of the grids",
    "design_id": "[-] s<scenario>-d<drone>-c<cell>-a<panel cm2>-n<hops>",
    "distance_km": "[km] chain length D",
    "payload_kg": "[kg] payload per node",
    "max_tjt_h": "[h] time limit (NaN: none)",
    "budget_usd": "[USD] cost limit (NaN: none)",
    "panel_area_cm2": "[cm2] panel area",
    "drone_id": "[-] catalog id",
    "drone": "[-] model",
    "cell_id": "[-] solar cell id",
    "hops": "[-] number of drones n",
    "tjt_h": "[h] total journey time",
    "cost_usd": "[USD] chain cost",
}


def _chain_schema():
    import pyarrow as pa

    return pa.schema([("scenario_id", pa.int64()), ("drone_id", pa.int32()), ("cell_id", pa.int32()),
                      ("hops", pa.int32()), ("tjt_h", pa.float64()), ("cost_usd", pa.float64()),
                      ("feasible", pa.bool_()), ("status", pa.dictionary(pa.int8(), pa.string()))])


def _chain_front_schema():
    import pyarrow as pa

    types = {"front": pa.string(), "scenario_id": pa.int64(), "design_id": pa.string(), "drone_id": pa.int64(),
             "drone": pa.string(), "cell_id": pa.int64(), "hops": pa.int64()}
    return pa.schema([(k, types.get(k, pa.float64())) for k in CHAIN_FRONT_COLUMNS])


def chain_scenarios(spec, first, stop):
    """The scenarios ``first`` to ``stop - 1`` of a spec as :class:`optim.design.fastchain.Scenarios` (SI).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    first, stop : int
        Scenario id range [-].

    Returns
    -------
    tuple
        (optim.design.fastchain.Scenarios, dict axis -> numpy.ndarray of the spec values, NaN for
        no limit) [-].
    """
    import numpy as np

    from optim.design import fastchain

    index = np.unravel_index(np.arange(first, stop), spec.shape)
    values = {}
    for axis, idx in zip(spec.grid, index):
        column = np.array([np.nan if v is None else v for v in spec.grid[axis]], dtype=float)
        values[axis] = column[idx]
    si = {a: values[a] * AXES[a][1] for a in values}
    sc = fastchain.Scenarios(distance=si["distance_km"], payload=si["payload_kg"],
                             max_tjt=np.where(np.isnan(si["max_tjt_h"]), np.inf, si["max_tjt_h"]),
                             budget=np.where(np.isnan(si["budget_usd"]), np.inf, si["budget_usd"]),
                             panel_area=si["panel_area_cm2"])
    return sc, values


def chain_options(spec):
    """:class:`optim.design.fastchain.Options` of a spec's model [-]."""
    from optim.design import fastchain

    keys = {"hops_rule", "charging_system_cost", "irradiance_ratio", "max_hops", "radio_range"}
    return fastchain.Options(**{k: v for k, v in spec.model.items() if k in keys})


def run_chain_chunk(spec, chunk_index):
    """One chunk of a ``kernel = "chain"`` sweep: every design and the local fronts.

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    chunk_index : int
        Chunk number [-].

    Returns
    -------
    tuple
        (pyarrow.Table of :data:`CHAIN_COLUMNS`, pandas.DataFrame of
        :data:`CHAIN_FRONT_COLUMNS` sorted as :func:`merge_chain`) [-].
    """
    import numpy as np
    import pyarrow as pa

    from optim.design import fastchain

    drones, cells = _catalogs(spec)
    cat = fastchain.Catalog.from_frames(drones, cells)
    first, stop = spec.chunk_range(chunk_index)
    sc, values = chain_scenarios(spec, first, stop)
    res = fastchain.evaluate(cat, sc, chain_options(spec))
    nd, nc = cat.drone_id.size, cat.cell_id.size
    shape = res["tjt"].shape
    hops = res["hops"]
    hop_ints = np.where(np.isnan(hops), 0, hops).astype(np.int32)
    status_codes = np.broadcast_to(res["status"][:, :, None], shape).reshape(-1)
    columns = [
        pa.array(np.repeat(np.arange(first, stop, dtype=np.int64), nd * nc)),
        pa.array(np.tile(np.repeat(cat.drone_id.astype(np.int32), nc), len(sc))),
        pa.array(np.tile(cat.cell_id.astype(np.int32), len(sc) * nd)),
        pa.array(np.broadcast_to(hop_ints[:, :, None], shape).reshape(-1),
                 mask=np.broadcast_to(np.isnan(hops)[:, :, None], shape).reshape(-1)),
        pa.array(res["tjt"].reshape(-1) / 3600.0),
        pa.array(np.broadcast_to(res["cost"][:, :, None], shape).reshape(-1)),
        pa.array(res["feasible"].reshape(-1)),
        pa.DictionaryArray.from_arrays(pa.array(status_codes), pa.array(list(fastchain.STATUS_NAMES))),
    ]
    designs = pa.Table.from_arrays(columns, schema=_chain_schema())
    s, d, c = fastchain.front_designs(res)
    return designs, _chain_front_frame(spec, cat, values, first, s, d, c, res["tjt"][s, d, c] / 3600.0,
                                       res["cost"][s, d], hops[s, d])


def _chain_front_frame(spec, cat, values, first, s, d, c, tjt_h, cost, hops):
    import pandas as pd

    area = values["panel_area_cm2"][s]
    sid = s + first
    frame = pd.DataFrame({
        "front": pd.array(["tjt-cost"] * len(s), dtype="str"),
        "scenario_id": sid.astype("int64"),
        "design_id": pd.array([f"s{i:05d}-d{a}-c{b}-a{round(x, 6):g}-n{int(n)}" for i, a, b, x, n in
                               zip(sid, cat.drone_id[d], cat.cell_id[c], area, hops)], dtype="str"),
        "distance_km": values["distance_km"][s], "payload_kg": values["payload_kg"][s],
        "max_tjt_h": values["max_tjt_h"][s], "budget_usd": values["budget_usd"][s], "panel_area_cm2": area,
        "drone_id": cat.drone_id[d].astype("int64"), "drone": pd.array(cat.drone[d].astype(str), dtype="str"),
        "cell_id": cat.cell_id[c].astype("int64"), "hops": hops.astype("int64"), "tjt_h": tjt_h, "cost_usd": cost,
    })
    return _sort_chain_front(frame)


def _sort_chain_front(frame):
    return frame.sort_values(["scenario_id", "tjt_h", "cost_usd", "design_id"], kind="mergesort").reset_index(drop=True)


def merge_chain(fronts):
    """Reduce chain-kernel fronts: per scenario the (tjt, cost) front of the union of the rows.

    Parameters
    ----------
    fronts : list of pandas.DataFrame
        Fronts of :func:`run_chain_chunk` or earlier merges [-].

    Returns
    -------
    pandas.DataFrame
        :data:`CHAIN_FRONT_COLUMNS`, sorted by scenario_id, tjt_h, cost_usd, design_id; every
        non-dominated row kept (ties included), each design once [-].
    """
    import numpy as np
    import pandas as pd

    union = pd.concat(fronts, ignore_index=True).drop_duplicates("design_id")
    union = _sort_chain_front(union)
    if len(union) == 0:
        return union
    sid = union["scenario_id"].to_numpy()
    t = union["tjt_h"].to_numpy()
    c = union["cost_usd"].to_numpy()
    before = union.groupby("scenario_id", sort=False)["cost_usd"].cummin().groupby(union["scenario_id"]).shift(
        1, fill_value=np.inf).to_numpy()
    same = np.zeros(len(union), dtype=bool)
    same[1:] = (sid[1:] == sid[:-1]) & (t[1:] == t[:-1]) & (c[1:] == c[:-1])
    keep = (c < before) & ~same
    lead = np.maximum.accumulate(np.where(same, 0, np.arange(len(union))))
    return union[keep[lead]].reset_index(drop=True)


def merge(fronts):
    """Reduce chunk fronts into the sweep's fronts with :func:`optim.design.pareto.merge_fronts`.

    Parameters
    ----------
    fronts : list of pandas.DataFrame
        Outputs of :func:`run_chunk` (second item) [-].

    Returns
    -------
    pandas.DataFrame
        Per front and scenario the non-dominated rows, sorted as :func:`scenario_fronts` [-].
    """
    import pandas as pd

    from optim.design.pareto import merge_fronts

    union = pd.concat(fronts, ignore_index=True)
    parts = [union.iloc[:0]]
    for (name, _), group in union.groupby(["front", "scenario_id"], sort=True):
        parts.append(merge_fronts([group], FRONTS[name], key="design_id"))
    return _sort_front(_front_typed(pd.concat(parts, ignore_index=True)))


# ------------------------------------------------------------------------------------------
# files
# ------------------------------------------------------------------------------------------
def _chunk_paths(out_dir, index):
    folder = Path(out_dir) / "chunks"
    return folder / f"chunk-{index:05d}.parquet", folder / f"front-{index:05d}.parquet"


def _write_parquet(path, frame, spec, index):
    import pyarrow as pa
    import pyarrow.parquet as pq

    from optim.io import atomic_path

    if isinstance(frame, pa.Table):
        table = frame
    elif spec.kernel == "chain":
        table = pa.Table.from_pandas(frame, schema=_chain_front_schema(), preserve_index=False)
    else:
        schema = _schema()
        if "front" in frame.columns:
            schema = pa.schema([pa.field("front", pa.string())] + list(schema))
        table = pa.Table.from_pandas(frame, schema=schema, preserve_index=False)
    meta = {b"optim_sweep_sha256": spec.sha256.encode(), b"optim_chunk": str(index).encode(),
            b"optim_rows": str(table.num_rows).encode()}
    table = table.replace_schema_metadata(meta)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def _chunk_rows(path, spec, index):
    """Rows of a chunk file when it is complete and of this sweep (footer only), else None."""
    import pyarrow.parquet as pq

    try:
        meta = pq.ParquetFile(path).metadata
    except Exception:  # noqa: BLE001 - a missing, truncated or foreign file is recomputed
        return None
    kv = meta.metadata or {}
    if (kv.get(b"optim_sweep_sha256") != spec.sha256.encode() or kv.get(b"optim_chunk") != str(index).encode()
            or kv.get(b"optim_rows") != str(meta.num_rows).encode()):
        return None
    return meta.num_rows


def chunk_task(spec, out_dir, index):
    """Compute one chunk and write its two files (the unit of work of every engine).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    out_dir : str or Path
        Output folder of the sweep (shared by every worker) [-].
    index : int
        Chunk number [-].

    Returns
    -------
    tuple
        (index, rows of the designs file, the chunk's local front as a pandas.DataFrame) [-].
    """
    designs, front = run_chunk(spec, index)
    designs_path, front_path = _chunk_paths(out_dir, index)
    _write_parquet(front_path, front, spec, index)
    _write_parquet(designs_path, designs, spec, index)
    return index, (designs.num_rows if hasattr(designs, "num_rows") else len(designs)), front


def merge_any(spec, fronts):
    """:func:`merge_chain` or :func:`merge` of fronts, by the spec's kernel [-]."""
    return merge_chain(fronts) if spec.kernel == "chain" else merge(fronts)


def _merge_pair(spec, *fronts):
    return merge_any(spec, list(fronts))


def _read_chunk(path, spec, index):
    """A chunk file's table when it is complete and of this sweep, else None."""
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(path)
    except Exception:  # noqa: BLE001 - a missing, truncated or foreign file is recomputed
        return None
    meta = table.schema.metadata or {}
    if (meta.get(b"optim_sweep_sha256") != spec.sha256.encode() or meta.get(b"optim_chunk") != str(index).encode()
            or meta.get(b"optim_rows") != str(table.num_rows).encode()):
        return None
    return table.to_pandas(types_mapper=_types_mapper)


def _types_mapper(arrow_type):
    import pandas as pd
    import pyarrow as pa

    if arrow_type == pa.int64():
        return pd.Int64Dtype()
    return None


def _read_manifest(out_dir):
    path = Path(out_dir) / "manifest.json"
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (OSError, ValueError):
        return {"sha256": None}


def check_out_dir(spec, out_dir, resume=False):
    """Refuse an output folder that cannot take this sweep.

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    out_dir : str or Path
        Output folder [-].
    resume : bool
        Continue an interrupted (or re-check a complete) run of the same sweep [-].

    Raises
    ------
    InputError
        The folder is a file, is not empty and holds no sweep, holds a different sweep, or holds
        this sweep and ``resume`` is False.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: exists and is not a folder")
    if not out.exists() or not any(out.iterdir()):
        return
    manifest = _read_manifest(out)
    if manifest is None:
        raise InputError(f"{out}: not empty and holds no sweep (no manifest.json); use another --out")
    if manifest.get("sha256") != spec.sha256:
        raise InputError(f"{out}: holds a different sweep (spec sha256 {str(manifest.get('sha256'))[:12]}, this spec "
                         f"{spec.sha256[:12]}); use another --out or empty it")
    if not resume:
        state = "a complete run" if manifest.get("status") == "complete" else "an interrupted run"
        raise InputError(f"{out}: already holds {state} of this sweep; use --resume or another --out")


class _Progress:
    """Progress over chunks: a line per chunk on a terminal, one final line otherwise."""

    def __init__(self, total, enabled, stream=None):
        self.total, self.stream = total, stream or sys.stderr
        self.enabled = enabled
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.perf_counter()

    def step(self, done, designs, reused):
        if self.tty:
            width = 30
            filled = int(width * done / max(self.total, 1))
            self.stream.write(f"\rsweep [{'#' * filled}{'.' * (width - filled)}] {done}/{self.total} chunks, "
                              f"{designs} designs ({reused} kept), {time.perf_counter() - self.start:.1f} s")
            self.stream.flush()

    def close(self, designs, reused):
        if self.tty:
            self.stream.write("\n")
        if self.enabled:
            self.stream.write(f"sweep: {self.total} chunks ({reused} kept from an earlier run), {designs} designs, "
                              f"{time.perf_counter() - self.start:.1f} s\n")
            self.stream.flush()


#: Sweep engines of :func:`run_sweep`.
ENGINES = ("local", "dask")


def _dask_client(workers, scheduler, stack):
    """A dask.distributed Client: a quiet LocalCluster of ``workers`` processes, or ``scheduler``."""
    import logging
    import os

    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        return stack.enter_context(Client(scheduler, timeout="30s"))
    cluster = stack.enter_context(LocalCluster(
        n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=":0",
        silence_logs=logging.ERROR))
    return stack.enter_context(Client(cluster))


def _run_chunks_dask(spec, out, todo, workers, scheduler, on_done):
    """Chunks as tasks on a Dask cluster; their fronts reduced pairwise on the cluster.

    Returns the merged front of the computed chunks (None when ``todo`` is empty).
    """
    import contextlib

    if not todo:
        return None
    with contextlib.ExitStack() as stack:
        from dask.distributed import as_completed

        client = _dask_client(workers, scheduler, stack)
        futures = [client.submit(chunk_task, spec, str(out), index, key=f"optim-chunk-{spec.sha256[:12]}-{index}",
                                 pure=False) for index in todo]
        for future in as_completed(futures):
            index, rows, _ = future.result()
            on_done(index, rows)
        level = [client.submit(_front_of, future, pure=False) for future in futures]
        while len(level) > 1:  # a deterministic pairwise tree in chunk order
            level = [client.submit(_merge_pair, spec, *level[k:k + 2], pure=False) if k + 1 < len(level)
                     else level[k] for k in range(0, len(level), 2)]
        return level[0].result() if level else None


def _front_of(result):
    return result[2]


def run_sweep(spec, out_dir, resume=False, progress=True, figures=True, engine="local", workers=None,
              scheduler=None):
    """Run (or resume) a sweep into a folder.

    Parameters
    ----------
    spec : Spec
        The validated sweep (:func:`load_spec`) [-].
    out_dir : str or Path
        Output folder; created if needed [-].
    resume : bool
        Keep the valid chunks of an earlier run of the same sweep and compute the rest [-].
    progress : bool
        Report progress on stderr [-].
    figures : bool
        Draw the PNG figures (search kernel only) [-].
    engine : {"local", "dask"}
        Run the chunks in this process, or as tasks on a Dask cluster (every worker writes its
        chunk files into ``out_dir``, so a real cluster needs it on a shared file system).
        Outputs are byte-identical whatever the engine, worker count or completion order [-].
    workers : int, optional
        Worker processes of the LocalCluster the dask engine starts (default: the CPU count) [-].
    scheduler : str, optional
        Address of a running Dask scheduler (e.g. ``tcp://host:8786``) to use instead [-].

    Returns
    -------
    dict
        The manifest written to ``manifest.json`` [-].

    Raises
    ------
    InputError
        See :func:`check_out_dir`.
    """
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    import optim
    from optim.io import atomic_path, write_text

    t0 = time.perf_counter()
    out = Path(out_dir)
    check_out_dir(spec, out, resume)
    drones, cells = _catalogs(spec)
    manifest = {
        "format": MANIFEST_FORMAT,
        "status": "running",
        "sha256": spec.sha256,
        "spec_file": str(spec.path),
        "spec": spec.canonical,
        "optim_version": optim.__version__,
        "catalogs": {"drones": dict(drones.attrs.get("catalog", {})), "cells": dict(cells.attrs.get("catalog", {}))},
        "engine": engine,
    }
    write_text(out / "manifest.json", json.dumps(manifest, indent=2) + "\n")

    for stale in out.rglob(".*.tmp"):  # left by a run killed while writing (atomic writes never rename them)
        stale.unlink(missing_ok=True)
    meter = _Progress(spec.n_chunks, progress)
    rows_of, kept_of, fronts = {}, {}, {}
    t_chunks = time.perf_counter()
    todo = []
    for index in range(spec.n_chunks):
        designs_path, front_path = _chunk_paths(out, index)
        rows = front = None
        if resume and _chunk_rows(front_path, spec, index) is not None:
            rows = _chunk_rows(designs_path, spec, index)
            front = _read_chunk(front_path, spec, index) if rows is not None else None
        if front is None:
            todo.append(index)
        else:
            rows_of[index], kept_of[index] = rows, True
            if engine == "dask":
                fronts[index] = front
            del front
    kept = len(kept_of)
    state = {"done": kept, "designs": sum(rows_of.values())}

    def done(index, rows):
        rows_of[index], kept_of[index] = rows, False
        state["done"] += 1
        state["designs"] += rows
        meter.step(state["done"], state["designs"], kept)

    if engine == "dask":
        computed = _run_chunks_dask(spec, out, todo, workers, scheduler, done)
        parts = [fronts[i] for i in sorted(fronts)] + ([computed] if computed is not None else [])
    else:
        for index in todo:  # the fronts stay in their chunk files: memory is bounded by one chunk
            _, rows, _ = chunk_task(spec, out, index)
            done(index, rows)
        parts = None
    t_chunks = time.perf_counter() - t_chunks
    n_designs = sum(rows_of.values())
    chunks = []
    for index in range(spec.n_chunks):
        designs_path, front_path = _chunk_paths(out, index)
        first, stop = spec.chunk_range(index)
        chunks.append({"index": index, "file": f"chunks/{designs_path.name}", "front_file": f"chunks/{front_path.name}",
                       "scenarios": [first, stop - 1], "rows": rows_of[index], "kept": kept_of[index]})

    front_names = tuple(FRONTS) if spec.kernel == "search" else ("tjt-cost",)
    writer_schema = (_chain_schema() if spec.kernel == "chain" else _schema()).with_metadata({b"optim_sweep_sha256": spec.sha256.encode()})
    status_counts = {}
    with atomic_path(out / "designs.parquet") as tmp:
        with pq.ParquetWriter(tmp, writer_schema) as writer:
            for item in chunks:
                table = pq.read_table(out / item["file"]).replace_schema_metadata(writer_schema.metadata)
                writer.write_table(table)
                for value, count in zip(*_value_counts(table.column("status"))):
                    status_counts[value] = status_counts.get(value, 0) + count
    if parts is None:
        pareto_rows = _stream_fronts(spec, out, front_names)
    else:
        front = merge_any(spec, parts)
        with atomic_path(out / "pareto.csv") as tmp:
            front.to_csv(tmp, index=False, float_format=FLOAT_FORMAT, lineterminator="\n")
        pareto_rows = {name: int((front["front"] == name).sum()) for name in front_names}
        del front, parts
    figure_files = []
    if figures and spec.kernel == "search":
        front = pd.read_csv(out / "pareto.csv")
        designs_all = pd.read_parquet(out / "designs.parquet", columns=[
            "scenario_id", "feasible", "tjt_h", "cost_usd", "e_a2g_J", "drone", "hops", "cell_id", "panel_area_cm2"])
        figure_files = plot_fronts(spec, front, designs_all, out)
    failed = {}
    values = spec.scenario_values() if spec.kernel == "search" else []
    for item in (chunks if spec.kernel == "search" else []):
        table = pq.read_table(out / item["file"], columns=["scenario_id", "status", "reason"])
        frame = table.to_pandas()
        bad = frame[frame["status"].isin(list(SCENARIO_STATUSES))]
        for sid, status, reason in zip(bad["scenario_id"], bad["status"], bad["reason"]):
            failed[int(sid)] = {"status": status, "reason": reason, "values": values[int(sid)]}
    total = time.perf_counter() - t0
    manifest.update({
        "status": "complete",
        "counts": {
            "scenarios": spec.n_scenarios,
            "chunks": spec.n_chunks,
            "chunks_kept": kept,
            "designs_rows": n_designs,
            "rows_by_status": dict(sorted(status_counts.items())),
            "pareto_rows": pareto_rows,
            "scenarios_not_evaluated": len(failed),
        },
        "scenarios_not_evaluated": {str(k): v for k, v in sorted(failed.items())},
        "fronts": {name: {"objectives": objectives,
                          "rule": "per scenario, feasible designs with a known cost only (unknown-price drones are "
                                  "excluded from the cost fronts)"} for name, objectives in FRONTS.items()
                   if spec.kernel == "search" or name == "tjt-cost"},
        "timings_s": {"chunks": round(t_chunks, 3), "total": round(total, 3),
                      "designs_per_s": round(n_designs / t_chunks, 1) if t_chunks > 0 and kept == 0 else None},
        "files": ["designs.parquet", "pareto.csv", *figure_files],
        "chunks": chunks,
    })
    write_text(out / "manifest.json", json.dumps(manifest, indent=2) + "\n")
    meter.close(n_designs, kept)
    return manifest


def _stream_fronts(spec, out, front_names):
    """Write ``pareto.csv`` from the chunk front files, one chunk in memory at a time.

    Chunks split the scenarios cleanly, so the front of a scenario is its chunk's front; the
    file is ordered by front, then scenario, exactly as :func:`merge` sorts the union, and is
    byte-identical to writing the merged front at once.

    Returns
    -------
    dict
        Rows per front name [-].
    """
    from optim.io import atomic_path

    counts = {name: 0 for name in front_names}
    header = True
    with atomic_path(out / "pareto.csv") as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as handle:
            for name in front_names:
                for index in range(spec.n_chunks):
                    chunk = _read_chunk(_chunk_paths(out, index)[1], spec, index)
                    merged = merge_any(spec, [chunk])
                    part = merged[merged["front"] == name]
                    if header or len(part):
                        part.to_csv(handle, index=False, header=header, float_format=FLOAT_FORMAT,
                                    lineterminator="\n")
                        header = False
                    counts[name] += len(part)
    return counts


def _value_counts(column):
    import pyarrow.compute as pc

    counts = pc.value_counts(column)
    return counts.field("values").to_pylist(), counts.field("counts").to_pylist()


# ------------------------------------------------------------------------------------------
# the paper's designs and the figures
# ------------------------------------------------------------------------------------------
#: Designs of Tables 8 and 9 of the selection paper (D = 100 km, cell 25, 100 cm^2 panel):
#: (table, payload [kg], drone, hops, printed cost [USD]).
PAPER_DESIGNS = (
    ("8", 0.0, "Yuneec Mantis Q", 3, 1800.0),
    ("8", 0.0, "Overmax OV-X-Bee Drone 2.4", 25, 3700.0),
    ("8", 0.0, "Hubsan X4 H107D", 20, 5000.0),
    ("9", 0.2, "Yuneec Mantis Q", 4, 2400.0),
    ("9", 0.2, "Hubsan H501A", 6, 2400.0),
    ("9", 0.2, "Overmax X-Bee Drone 8.0", 9, 2700.0),
)
PAPER_DISTANCE_KM = 100.0
PAPER_CELL_ID = 25
PAPER_PANEL_AREA_CM2 = 100.0


def paper_designs(payload_kg, model=None, drones=None, cells=None):
    """The paper's Table 8/9 designs at one payload, with TJT and cost computed by the toolkit.

    Parameters
    ----------
    payload_kg : float
        0 (Table 8) or 0.2 (Table 9) [kg].
    model : dict, optional
        Options of :class:`optim.design.search.Scenario` (as ``Spec.model``) [-].
    drones, cells : pandas.DataFrame, optional
        Catalogs (bundled by default) [-].

    Returns
    -------
    pandas.DataFrame
        Columns ``table`` [-], ``drone`` [-], ``hops`` [-], ``cost_usd_printed`` [USD],
        ``cost_usd`` [USD], ``tjt_h`` [h] (NaN where the toolkit finds the design infeasible) [-].
    """
    import pandas as pd

    from optim import catalog
    from optim.design import search

    rows = [r for r in PAPER_DESIGNS if abs(r[1] - payload_kg) < 1e-12]
    if not rows:
        return pd.DataFrame(columns=["table", "drone", "hops", "cost_usd_printed", "cost_usd", "tjt_h"])
    drones = catalog.drones() if drones is None else drones
    cells = catalog.cells() if cells is None else cells
    model = {k: v for k, v in (model or {}).items() if k not in ("max_hops", "max_tjt", "budget", "objective")}
    out = []
    for table, payload, name, hops, printed in rows:
        d = drones[drones["model"] == name]
        c = cells[cells["cell_id"] == PAPER_CELL_ID]
        tjt = cost = math.nan
        if len(d) and len(c):
            scenario = search.Scenario(distance=PAPER_DISTANCE_KM * 1e3, payload=payload, objective="tjt",
                                       max_hops=hops, panel_areas=(PAPER_PANEL_AREA_CM2 * 1e-4,), **model)
            try:
                res = search.evaluate(d, c, scenario).designs
                hit = res[(res["hops"] == hops) & res["feasible"]]
                if len(hit):
                    tjt, cost = float(hit["tjt_h"].iloc[0]), float(hit["cost_usd"].iloc[0])
            except Exception:  # noqa: BLE001 - a mark that cannot be computed stays NaN; the sweep is done
                pass
        out.append({"table": table, "drone": name, "hops": hops, "cost_usd_printed": printed,
                    "cost_usd": cost, "tjt_h": tjt})
    return pd.DataFrame(out)


def _paper_marks(spec, values):
    """Payload of the paper's table the scenario matches, or None."""
    if abs(values["distance_km"] - PAPER_DISTANCE_KM) > 1e-9 or values["panel_area_cm2"] != PAPER_PANEL_AREA_CM2:
        return None
    if spec.cell_ids is not None and PAPER_CELL_ID not in spec.cell_ids:
        return None
    for payload in (0.0, 0.2):
        if abs(values["payload_kg"] - payload) < 1e-12:
            return payload
    return None


def _title(values):
    parts = [f"D {values['distance_km']:g} km", f"payload {values['payload_kg']:g} kg"]
    if values["max_tjt_h"] is not None:
        parts.append(f"TJT <= {values['max_tjt_h']:g} h")
    if values["budget_usd"] is not None:
        parts.append(f"<= {values['budget_usd']:g} USD")
    if values["min_energy_kJ"]:
        parts.append(f"E >= {values['min_energy_kJ']:g} kJ")
    if values["panel_area_cm2"] != 100.0:
        parts.append(f"{values['panel_area_cm2']:g} cm2")
    return ", ".join(parts)


def plot_fronts(spec, front, designs, out_dir):
    """Draw the per-scenario fronts (cost vs TJT, E_A2G vs TJT).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    front : pandas.DataFrame
        The sweep's fronts (pareto.csv content) [-].
    designs : pandas.DataFrame
        Feasible and infeasible designs (columns scenario_id, feasible, tjt_h, cost_usd,
        e_a2g_J) [-].
    out_dir : Path
        Output folder [-].

    Returns
    -------
    list of str
        Files written, relative to ``out_dir`` [-].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from optim.io import save_figure

    values = spec.scenario_values()
    ids = list(range(min(len(values), MAX_PANELS)))
    cols = min(4, len(ids))
    rows = -(-len(ids) // cols)
    ok = designs[designs["feasible"].astype(bool)]
    drones, cells = _catalogs(spec)
    marks = {p: paper_designs(p, spec.model, drones) for p in (0.0, 0.2)}
    files = []
    for name, ycol, ylabel in (("fronts_cost_tjt.png", "cost_usd", "chain cost [USD]"),
                               ("fronts_energy_tjt.png", "e_a2g_J", "E_A2G per node [kJ]")):
        fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
        kind = "tjt-cost" if ycol == "cost_usd" else "tjt-cost-energy"
        scale = 1e-3 if ycol == "e_a2g_J" else 1.0
        for ax, sid in zip(axes.flat, ids):
            mine = ok[ok["scenario_id"] == sid]
            f = front[(front["front"] == kind) & (front["scenario_id"] == sid)].sort_values("tjt_h")
            if len(mine) > MAX_CLOUD_POINTS:  # a deterministic thinning of the background cloud
                mine = mine.iloc[::-(-len(mine) // MAX_CLOUD_POINTS)]
            if len(mine):
                ax.scatter(mine["tjt_h"], mine[ycol] * scale, s=4, color="0.8", label="feasible designs",
                           rasterized=True)
            if len(f):
                style = dict(color="C0", marker="o", ms=4, lw=1.5, label=f"front ({kind})")
                if ycol == "cost_usd":
                    ax.step(f["tjt_h"], f[ycol], where="post", **style)
                else:
                    ax.plot(f["tjt_h"], f[ycol] * scale, ls="none", **style)
            paper = _paper_marks(spec, values[sid])
            if paper is not None and ycol == "cost_usd":
                m = marks[paper].dropna(subset=["tjt_h"])
                ax.scatter(m["tjt_h"], m["cost_usd_printed"], marker="*", s=120, color="C3", zorder=5,
                           label=f"paper Table {'8' if paper == 0 else '9'}")
                for r in m.itertuples():
                    ax.annotate(f"{r.drone} n={r.hops}", (r.tjt_h, r.cost_usd_printed), fontsize=6,
                                xytext=(4, 4), textcoords="offset points")
            if len(mine) == 0:
                ax.text(0.5, 0.5, "no feasible design", ha="center", va="center", transform=ax.transAxes)
            elif ycol == "cost_usd":
                ax.set_xscale("log")
                ax.set_yscale("log")
            else:
                ax.set_xscale("log")
            ax.set_title(_title(values[sid]), fontsize=8)
            ax.set_xlabel("TJT [h]", fontsize=8)
            ax.set_ylabel(ylabel, fontsize=8)
            ax.tick_params(labelsize=7)
            _plain_log_ticks(ax)
            ax.grid(True, which="both", alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6, loc="best")
        for ax in list(axes.flat)[len(ids):]:
            ax.set_visible(False)
        shown = "" if len(ids) == len(values) else f" (first {len(ids)} of {len(values)} scenarios)"
        fig.suptitle(f"{'Cost' if ycol == 'cost_usd' else 'E_A2G'} versus TJT per scenario{shown}", fontsize=10)
        fig.tight_layout()
        save_figure(Path(out_dir) / name, fig, dpi=110)
        plt.close(fig)
        files.append(name)
    return files


def _plain_log_ticks(ax):
    """Plain-number major tick labels and no minor labels on log axes."""
    from matplotlib.ticker import FuncFormatter, NullFormatter

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
        if scale == "log":
            axis.set_major_formatter(fmt)
            axis.set_minor_formatter(NullFormatter())
