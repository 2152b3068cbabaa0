"""The sweep spec: TOML validation, the scenario grid and the catalogs of a sweep.

See :mod:`optim.sweep` for the format. Every message names the spec file, the line and the spec
key (``[grid] max_tjt_h``, ``[model] resize``), never a command-line flag.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

from optim.errors import InputError, did_you_mean
from optim.sweep import spec_sun

#: Largest number of scenarios a spec may define [-].
MAX_SCENARIOS = 10_000
#: Largest number of scenarios of a spec with ``kernel = "chain"`` [-].
MAX_CHAIN_SCENARIOS = 1_000_000
#: Sweep kernels (``[run] kernel``).
KERNELS = ("search", "chain")
#: Model keys the chain kernel uses (the others belong to the search model).
CHAIN_MODEL_KEYS = ("hops", "payload_model", "charging_cost_usd", "irradiance_ratio", "charge_efficiency", "max_hops",
                    "radio_range_km")
#: Sun models of ``[model] sun``.
SUNS = ("constant", "clear-sky", "weather")
#: Largest chunk size [-].
MAX_CHUNK_SIZE = 10_000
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
              "charging_cost_usd", "hops", "payload_model", "reserve", "irradiance_ratio", "sun", "site", "start",
              "charge_efficiency", "radio_range_km", "panel_model", "panel_area_range_cm2", "max_panel_area_cm2",
              "areal_density_kg_m2", "panel_price_usd_per_m2", "weather", "start_window", "start_step", "quantile",
              "tilt_deg", "azimuth_deg")
CATALOG_KEYS = ("drones", "cells", "drone_ids", "cell_ids")
RUN_KEYS = ("chunk_size", "kernel")
TABLES = {"grid": tuple(AXES), "model": MODEL_KEYS, "catalogs": CATALOG_KEYS, "run": RUN_KEYS}

#: :class:`optim.design.search.Scenario` field -> the spec key that sets it.
FIELD_KEYS = {
    **{field: f"[grid] {axis}" for axis, (field, *_rest) in AXES.items()},
    "panel_tiles": "[grid] panel_area_cm2",
    "objective": "[model] objective", "resize": "[model] resize", "exponent": "[model] exponent",
    "profile": "[model] profile", "height": "[model] height_m", "max_hops": "[model] max_hops",
    "battery_cost_per_Wh": "[model] battery_cost_per_Wh", "charging_system_cost": "[model] charging_cost_usd",
    "hops_rule": "[model] hops", "payload_model": "[model] payload_model", "reserve": "[model] reserve", "irradiance_ratio": "[model] irradiance_ratio",
    "sun": "[model] sun", "site": "[model] site", "start": "[model] start",
    "charge_efficiency": "[model] charge_efficiency", "radio_range": "[model] radio_range_km",
    "panel_model": "[model] panel_model", "panel_area_range": "[model] panel_area_range_cm2",
    "max_panel_area": "[model] max_panel_area_cm2", "panel_areal_density": "[model] areal_density_kg_m2",
    "panel_price_per_area": "[model] panel_price_usd_per_m2",
    "weather": "[model] weather", "start_window": "[model] start_window", "start_step": "[model] start_step",
    "quantile": "[model] quantile", "tilt": "[model] tilt_deg", "azimuth": "[model] azimuth_deg",
}
# the names Scenario.check has used for its fields in messages -> the field
_MESSAGE_NAMES = {
    "--distance": "distance", "--payload": "payload", "--max-tjt": "max_tjt", "--budget": "budget",
    "--min-energy": "min_e_a2g", "--objective": "objective", "--resize-battery": "resize",
    "--max-hops": "max_hops", "--exponent": "exponent", "--height": "height", "--reserve": "reserve",
    "--charging-cost": "charging_system_cost", "--battery-cost": "battery_cost_per_Wh",
    "--panel-area/--panel-tiles": "panel_areas", "--panel-area": "panel_areas", "--hops": "hops_rule",
    "--sun": "sun", "--radio-range-km": "radio_range", "--charge-efficiency": "charge_efficiency",
    "--site": "site", "--start": "start",
}
_LEADING_NAME = re.compile(r"^(--[a-z][a-z0-9/\-]*|[a-z_][a-z0-9_]*)(?=[ :])")
_FLAG = re.compile(r"--[a-z][a-z0-9\-]*")


def spec_message(exc):
    """The message of a scenario's :class:`optim.errors.InputError` in the spec's words.

    The question a sweep poses is a :class:`optim.design.search.Scenario`; its check names a
    field (or, in older wording, a flag). That name becomes the spec key that set it
    (:data:`FIELD_KEYS`), e.g. ``max_tjt: got -1 ...`` -> ``[grid] max_tjt_h: got -1 ...``.

    Parameters
    ----------
    exc : optim.errors.InputError
        The error [-].

    Returns
    -------
    str
        One line naming spec keys, no flags [-].
    """
    if getattr(exc, "refs", ()):
        return exc.render(FIELD_KEYS.get(exc.parameter, exc.parameter), lambda ref: FIELD_KEYS.get(ref, ref))
    text = str(exc)
    m = _LEADING_NAME.match(text)
    name = _MESSAGE_NAMES.get(m.group(1), m.group(1)) if m else None
    if name in FIELD_KEYS:
        text = FIELD_KEYS[name] + text[m.end():]
    elif getattr(exc, "parameter", None) in FIELD_KEYS:
        text = f"{FIELD_KEYS[exc.parameter]}: {text}"

    def keyword(match):
        name = _MESSAGE_NAMES.get(match.group(0))
        return FIELD_KEYS[name] if name in FIELD_KEYS else match.group(0)

    return _FLAG.sub(keyword, text)


@dataclass(frozen=True)
class Spec:
    """A validated sweep spec.

    Attributes
    ----------
    path : pathlib.Path or None
        The spec file (None: tables given as a dict to :func:`optim.run_sweep`) [-].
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

    path: Path | None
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

    def once(self, table, key, values):
        seen = set()
        for v in values:
            if v in seen:
                self.fail(table, key, f"a value is repeated ({v:g}); allowed: each value once")
            seen.add(v)

    def id_list(self, table, key, v):
        if not isinstance(v, list) or not v:
            self.fail(table, key, f"got {v!r}; allowed: a non-empty list of integers")
        for item in v:
            self.number(table, key, item, integer=True, low=0)
        self.once(table, key, v)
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
        a missing catalog file, catalog ids not in the catalog, and a sun ``optim design`` would
        refuse for every scenario (:func:`optim.sweep.spec_sun.check_setup`).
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
            raise InputError(f"{path}:{line}: [{table}]: unknown table{did_you_mean(table, TABLES)}; "
                             f"allowed: {', '.join(TABLES)}")
        if not isinstance(content, dict):
            ck.fail(table, None, "must be a table [" + table + "]")
        for key in content:
            if key not in TABLES[table]:
                home = [t for t, keys in TABLES.items() if key in keys]
                hint = f" here (it belongs in [{home[0]}])" if home else did_you_mean(key, TABLES[table])
                ck.fail(table, key, f"unknown key{hint}; allowed: {', '.join(TABLES[table])}")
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
        ck.once("grid", axis, checked)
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
    if "payload_model" in m:
        model["payload_model"] = ck.choice("model", "payload_model", m["payload_model"], chain.PAYLOAD_MODELS)
    if "panel_model" in m:
        model["panel_model"] = ck.choice("model", "panel_model", m["panel_model"], ("catalog", "paper"))
    if "panel_area_range_cm2" in m:
        r = m["panel_area_range_cm2"]
        if not isinstance(r, list) or len(r) != 2:
            ck.fail("model", "panel_area_range_cm2", f"got {r!r}; allowed: [LO, HI] in cm2")
        lo, hi = (ck.number("model", "panel_area_range_cm2", v) for v in r)
        if lo > hi:
            ck.fail("model", "panel_area_range_cm2", f"LO {lo:g} > HI {hi:g}; allowed: [LO, HI] with 0 < LO <= HI")
        model["panel_area_range"] = (lo * 1e-4, hi * 1e-4)
    if "max_panel_area_cm2" in m:
        model["max_panel_area"] = ck.number("model", "max_panel_area_cm2", m["max_panel_area_cm2"]) * 1e-4
    if "areal_density_kg_m2" in m:
        model["panel_areal_density"] = ck.number("model", "areal_density_kg_m2", m["areal_density_kg_m2"], zero=True)
    if "panel_price_usd_per_m2" in m:
        model["panel_price_per_area"] = ck.number("model", "panel_price_usd_per_m2", m["panel_price_usd_per_m2"],
                                                  zero=True)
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
    spec_sun.model_keys(ck, m, model, path)
    timed = "start" in model or "start_window" in model
    if model.get("sun") == "clear-sky" and ("site" not in model or not timed):
        ck.fail("model", "sun", "clear-sky needs site = [lat, lon] and start = \"ISO-8601\" (or start_window)")
    if model.get("sun") == "weather" and ("weather" not in model or not timed):
        ck.fail("model", "sun", "weather needs weather = \"FILE\" (or \"sand-point\") and start or start_window")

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

    objective = model.get("objective", search.Scenario.objective)
    if (kernel == "search" and objective == "energy" and grid["max_tjt_h"] == (None,) and grid["budget_usd"] == (None,)
            and "max_hops" not in model):  # every scenario would be refused: say it once, before anything runs
        ck.fail("model", "objective" if "objective" in m else None,
                f"energy{'' if 'objective' in m else ' (the default objective)'} maximises E_A2G under a limit, and "
                "this spec gives none; allowed: add [grid] max_tjt_h or budget_usd, or [model] max_hops, or set "
                "[model] objective = \"tjt\" or \"cost\"")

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
    # the first scenario checked, and the sun every scenario shares, once, as optim design checks it
    spec_sun.check_setup(ck, spec.scenario(dict(zip(grid, (v[0] for v in grid.values())))))
    return spec


def _file_sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def catalogs(spec):
    """The spec's drone and cell catalogs, cut to its id subsets: two pandas.DataFrame [-]."""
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
