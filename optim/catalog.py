"""Drone and solar-cell catalogs: bundled data, schema checks and conversion to SI.

A catalog is a CSV file whose first lines are metadata comments ``# key: value`` (at least
``catalog`` and ``version``; optional in a catalog added to the bundled one, :func:`add_rows`),
followed by a header row whose column names carry their unit
(``battery_capacity_mAh``, ``speed_kmh``, ...). :func:`load_drones` and :func:`load_cells`
check every cell against a schema (type, range, required or optional, unique ids), convert the
values once to SI units and return a :class:`pandas.DataFrame` with the fixed columns listed in
their docstrings. Any violation raises :class:`optim.errors.InputError` naming the file, the line
and the column.

The bundled catalogs transcribe Tables 1 and 2 of [1]; masses come from its Tables 4-7 and
prices from its Tables 8-9. Every row has a ``source`` column saying where each figure comes
from.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

from optim.errors import InputError, did_you_mean

# --- unit conversions (applied once, at load) -------------------------------------------
MAH_TO_COULOMB = 3.6  # 1 mAh = 3.6 C
WH_TO_J = 3600.0
MIN_TO_S = 60.0
KMH_TO_MS = 1.0 / 3.6
MM_TO_M = 1e-3
W_PER_100CM2_TO_W_PER_M2 = 100.0  # 100 cm^2 = 0.01 m^2


@dataclass(frozen=True)
class Column:
    """One column of a catalog schema."""

    name: str
    kind: str  # "int", "float" or "str"
    required: bool = True  # a value must be present in every row
    low: float | None = None  # exclusive lower bound unless low_inclusive
    low_inclusive: bool = False
    high: float | None = None
    description: str = ""

    def allowed(self):
        if self.kind == "str":
            return "text"
        parts = ["an integer" if self.kind == "int" else "a number"]
        if self.low is not None:
            parts.append(f"{'>=' if self.low_inclusive else '>'} {self.low:g}")
        if self.high is not None:
            parts.append(f"<= {self.high:g}")
        return " ".join(parts)


DRONE_SCHEMA = (
    Column("drone_id", "int", low=0, high=1e9, description="unique id (the paper's ID for bundled rows)"),
    Column("model", "str", description="vendor and model"),
    Column("battery_capacity_mAh", "float", low=0, high=1e6),
    Column("battery_voltage_V", "float", low=0, high=1000),
    Column("flight_time_min", "float", low=0, high=1e4, description="maximum flight time"),
    Column("speed_kmh", "float", required=False, low=0, high=1000, description="maximum flight speed"),
    Column("mass_kg", "float", required=False, low=0, high=1000, description="take-off mass without payload"),
    Column("price_usd", "float", required=False, low=0, low_inclusive=True, high=1e7,
           description="drone price without the charging system"),
    Column("max_takeoff_mass_kg", "float", required=False, low=0, high=1000),
    Column("max_payload_kg", "float", required=False, low=0, low_inclusive=True, high=1000,
           description="published lift limit"),
    Column("battery_mass_kg", "float", required=False, low=0, high=1000, description="stock battery mass"),
    Column("max_panel_area_cm2", "float", required=False, low=0, high=1e6,
           description="largest charging panel the airframe takes (a user's limit)"),
    Column("source", "str", description="where each figure of the row comes from"),
)

CELL_SCHEMA = (
    Column("cell_id", "int", low=0, high=1e9),
    Column("length_mm", "float", low=0, high=1e4),
    Column("width_mm", "float", low=0, high=1e4),
    Column("thickness_mm", "float", required=False, low=0, high=1e3),
    Column("power_per_100cm2_W", "float", low=0, high=100,
           description="power per 100 cm^2 at 1000 W/m^2 (Table 2 of [1], rounded)"),
    Column("rated_power_W", "float", required=False, low=0, high=1e4,
           description="exact rated power of one cell; takes precedence over the rounded density"),
    Column("areal_density_kg_m2", "float", required=False, low=0, high=100,
           description="panel mass per area (cell and encapsulation)"),
    Column("areal_density_source", "str", required=False,
           description="where the areal density comes from; 'derived: <rule>' where no figure is published"),
    Column("price_usd_per_cm2", "float", required=False, low=0, low_inclusive=True, high=1e4,
           description="panel price per area"),
    Column("price_source", "str", required=False,
           description="where the price comes from; 'derived: <rule>' where no figure is published"),
    Column("source", "str"),
)

OPTIONAL_DRONE_COLUMNS = tuple(c.name for c in DRONE_SCHEMA if not c.required)


def catalog_dir():
    """Folder of the bundled catalogs, in an installed wheel or in the source checkout.

    Returns
    -------
    pathlib.Path
        ``optim/catalogs`` inside an installed wheel, else ``catalogs/`` of the checkout [-].
    """
    packaged = resources.files("optim") / "catalogs"
    if packaged.is_dir():
        return Path(str(packaged))
    return Path(__file__).resolve().parent.parent / "catalogs"


#: Metadata of a catalog added to the bundled one (:func:`add_rows`) that omits its ``#`` lines.
ADDED_META_DEFAULTS = {"version": "user", "date": ""}


def _read_catalog(path, schema, kind, require_meta=True):
    """Parse and check one catalog file; returns (columns dict of lists, metadata, line numbers)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such {kind} catalog file; expected an existing UTF-8 CSV file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, expected a {kind} catalog CSV file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")  # a UTF-8 byte-order mark (Excel) is accepted
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start}); save the catalog as UTF-8 CSV") from None
    if "\x00" in text:
        raise InputError(f"{path}: contains NUL bytes; expected a UTF-8 CSV text file")

    lines = text.splitlines()
    meta = {}
    first = 0
    for first, line in enumerate(lines):
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            break
        key, sep, value = stripped.lstrip("#").partition(":")
        if sep:
            meta[key.strip()] = value.strip()
    else:
        first = len(lines)
    body = lines[first:]
    if not body or not any(l.strip() for l in body):
        raise InputError(f"{path}: empty {kind} catalog (no header row); expected columns: "
                         + ", ".join(c.name for c in schema if c.required))
    if not require_meta:
        meta = {"catalog": kind, **ADDED_META_DEFAULTS, **meta}
    for key in ("catalog", "version"):
        if key not in meta:
            raise InputError(f"{path}: metadata line '# {key}: ...' missing before the header "
                             f"(expected: a catalog carries '# catalog: {kind}' and '# version: ...')")
    if meta["catalog"] != kind:
        raise InputError(f"{path}: metadata says '# catalog: {meta['catalog']}', expected '{kind}'")

    reader = csv.reader(io.StringIO("\n".join(body)), strict=True)
    try:
        rows = list(reader)
    except csv.Error as exc:
        raise InputError(f"{path}: malformed CSV ({exc}); expected comma-separated fields, quotes closed") from None
    header = [h.strip() for h in rows[0]]
    header_line = first + 1
    known = {c.name: c for c in schema}
    if len(header) == 1 and any(d in header[0] for d in ";\t|"):
        raise InputError(f"{path}:{header_line}: header is one column '{header[0][:40]}'; "
                         "the delimiter must be a comma")
    seen = set()
    for name in header:
        if name in seen:
            raise InputError(f"{path}:{header_line}: column '{_shown(name)}' appears twice; allowed: each column once")
        seen.add(name)
        if name not in known:
            raise InputError(f"{path}:{header_line}: unknown column '{_shown(name)}'" + did_you_mean(name, known)
                             + "; allowed: " + ", ".join(known))
    missing = [c.name for c in schema if c.required and c.name not in header]
    if missing:
        raise InputError(f"{path}:{header_line}: missing required column(s) " + ", ".join(missing)
                         + "; required: " + ", ".join(c.name for c in schema if c.required))

    columns = {c.name: [] for c in schema}
    line_numbers = []
    data_rows = 0
    for offset, row in enumerate(rows[1:], start=1):
        lineno = header_line + offset
        if not any(cell.strip() for cell in row):
            continue
        if row[0].lstrip().startswith("#"):
            continue
        if len(row) != len(header):
            raise InputError(f"{path}:{lineno}: {len(row)} fields, the header has {len(header)}; expected "
                             f"{len(header)} fields (quote text that contains a comma)")
        data_rows += 1
        line_numbers.append(lineno)
        values = dict(zip(header, row))
        for col in schema:
            cell = values.get(col.name, "").strip()
            columns[col.name].append(_parse(path, lineno, col, cell))
    if data_rows == 0:
        raise InputError(f"{path}: the {kind} catalog has a header but no rows; expected at least one data row")
    return columns, meta, line_numbers


def _shown(cell, limit=40):
    """A cell as quoted in a message: at most ``limit`` characters."""
    return cell if len(cell) <= limit else cell[:limit] + "..."


def _parse(path, lineno, col, cell):
    where = f"{path}:{lineno}: column {col.name}"
    if cell == "" or cell == "-":
        if col.required:
            raise InputError(f"{where}: value missing; allowed: {col.allowed()}")
        return None if col.kind == "str" else math.nan
    if col.kind == "str":
        return cell
    try:
        value = float(cell)
    except ValueError:
        raise InputError(f"{where}: '{_shown(cell)}' is not a number; allowed: {col.allowed()}") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: '{_shown(cell)}' is not finite; allowed: {col.allowed()}")
    if col.kind == "int":
        if value != int(value):
            raise InputError(f"{where}: '{_shown(cell)}' is not an integer; allowed: {col.allowed()}")
        value = int(value)
    if col.low is not None and (value < col.low if col.low_inclusive else value <= col.low):
        raise InputError(f"{where}: {_shown(cell)} is out of range; allowed: {col.allowed()}")
    if col.high is not None and value > col.high:
        raise InputError(f"{where}: {_shown(cell)} is out of range; allowed: {col.allowed()}")
    return value


def _check_unique(path, columns, lines, key):
    seen = {}
    for value, lineno in zip(columns[key], lines):
        if value in seen:
            raise InputError(f"{path}:{lineno}: column {key}: duplicate id {value} (first on line {seen[value]}); "
                             "allowed: each id once")
        seen[value] = lineno


def _check_unique_names(path, columns, lines):
    """Model names are keys too (``--drone NAME``, the replacement rule of :func:`add_rows`): each once, any case."""
    seen = {}
    for value, lineno in zip(columns["model"], lines):
        name = str(value).strip().lower()
        if name in seen:
            raise InputError(f"{path}:{lineno}: column model: duplicate model '{_shown(value)}' (first on line "
                             f"{seen[name]}); allowed: each model name once (any case)")
        seen[name] = lineno


def _check_sources(path, columns, lines, pairs):
    """A provenance column must not describe a value that is absent, and a derived value names its rule."""
    for value_col, source_col in pairs:
        for value, source, lineno in zip(columns[value_col], columns[source_col], lines):
            if source and not math.isfinite(value):
                raise InputError(f"{path}:{lineno}: column {source_col}: '{_shown(source)}' describes a missing "
                                 f"{value_col}; allowed: a source only next to a value")
            if source and source.lower().startswith("derived") and not re.match(r"derived\s*:\s*\S", source, re.I):
                raise InputError(f"{path}:{lineno}: column {source_col}: '{_shown(source)}' names no rule; allowed: "
                                 "'derived: <the rule that gives the value>' or the value's source")


#: Largest factor between the power per area of ``rated_power_W`` and the printed ``power_per_100cm2_W`` of a
#: cell [-]: rounding to one significant digit moves a figure by at most 1.5 x (0.149 -> 0.1), a unit slip by 100
#: (a size in cm) or 1000 (a rating in mW); a rated 250 (mW) on a 52 x 19 mm cell printed 1.64 W/100 cm2 was
#: taken as 2530 W/100 cm2, past the column's own cap.
RATED_POWER_FACTOR = 2.0


def _check_rated(path, cols, lines, area):
    """``rated_power_W`` (which takes precedence) must agree with ``power_per_100cm2_W`` and keep its cap [-]."""
    cap = next(c.high for c in CELL_SCHEMA if c.name == "power_per_100cm2_W")
    for rated, printed, a, lineno in zip(cols["rated_power_W"], cols["power_per_100cm2_W"], area, lines):
        if not math.isfinite(rated):
            continue
        per_100 = rated / a / W_PER_100CM2_TO_W_PER_M2
        if per_100 > cap or not 1.0 / RATED_POWER_FACTOR <= per_100 / printed <= RATED_POWER_FACTOR:
            raise InputError(f"{path}:{lineno}: column rated_power_W: {rated:g} W over {a * 1e4:.4g} cm2 is "
                             f"{per_100:.4g} W per 100 cm2, power_per_100cm2_W says {printed:g}; allowed: a "
                             f"rating within a factor {RATED_POWER_FACTOR:g} of it (both in W, the cell's size in mm)")


def load_drones(path=None, require_meta=True):
    """Load and check a drone catalog, converting it to SI units.

    Parameters
    ----------
    path : str or Path, optional
        CSV file; the bundled ``catalogs/drones.csv`` (Table 1 of [1]) by default [-].
    require_meta : bool
        Whether the ``# catalog:`` and ``# version:`` lines are required; a catalog added to the
        bundled one may omit them (defaults ``catalog: drones``, ``version: user``) [-].

    Returns
    -------
    pandas.DataFrame
        One row per drone, in file order; ``frame.attrs["catalog"]`` holds the file's metadata
        (name, version, date, path). Columns:

        ``drone_id`` [-], ``model`` [-], ``battery_capacity_mAh`` [mAh],
        ``battery_voltage`` [V], ``battery_energy`` [J] (E_0 = C_b U_b, [1] Eq. 4),
        ``battery_energy_Wh`` [Wh], ``flight_time`` [s], ``speed`` [m/s] (NaN where unknown),
        ``flight_range`` [m] (s = v t_f, [1] Table 1; NaN where the speed is unknown),
        ``mass`` [kg], ``price_usd`` [USD], ``max_takeoff_mass`` [kg], ``max_payload`` [kg], ``max_panel_area`` [m^2],
        ``battery_mass`` [kg] (NaN where unknown), ``source`` [-].
    """
    import numpy as np
    import pandas as pd

    path = Path(path) if path is not None else catalog_dir() / "drones.csv"
    cols, meta, lines = _read_catalog(path, DRONE_SCHEMA, "drones", require_meta)
    _check_unique(path, cols, lines, "drone_id")
    _check_unique_names(path, cols, lines)
    f = lambda name: np.asarray(cols[name], dtype=float)  # noqa: E731
    capacity = f("battery_capacity_mAh")
    voltage = f("battery_voltage_V")
    energy = capacity * MAH_TO_COULOMB * voltage
    speed = f("speed_kmh") * KMH_TO_MS
    flight_time = f("flight_time_min") * MIN_TO_S
    frame = pd.DataFrame({
        "drone_id": np.asarray(cols["drone_id"], dtype=np.int64),
        "model": pd.array(cols["model"], dtype="str"),
        "battery_capacity_mAh": capacity,
        "battery_voltage": voltage,
        "battery_energy": energy,
        "battery_energy_Wh": energy / WH_TO_J,
        "flight_time": flight_time,
        "speed": speed,
        "flight_range": speed * flight_time,
        "mass": f("mass_kg"),
        "price_usd": f("price_usd"),
        "max_takeoff_mass": f("max_takeoff_mass_kg"),
        "max_payload": f("max_payload_kg"),
        "battery_mass": f("battery_mass_kg"),
        "max_panel_area": f("max_panel_area_cm2") * 1e-4,
        "source": pd.array(cols["source"], dtype="str"),
    })
    frame.attrs["catalog"] = {"name": "drones", "version": meta["version"],
                              "date": meta.get("date", ""), "path": str(path)}
    return frame


def load_cells(path=None, require_meta=True):
    """Load and check a solar-cell catalog, converting it to SI units.

    Parameters
    ----------
    path : str or Path, optional
        CSV file; the bundled ``catalogs/cells.csv`` (Table 2 of [1]) by default [-].
    require_meta : bool
        As in :func:`load_drones` (defaults ``catalog: cells``, ``version: user``) [-].

    Returns
    -------
    pandas.DataFrame
        One row per cell with columns ``cell_id`` [-], ``length`` [m], ``width`` [m],
        ``cell_area`` [m^2], ``cell_area_cm2`` [cm2], ``power_per_area`` [W/m^2] (at the
        1000 W/m^2 reference), ``power_per_100cm2_W`` [W] (the printed figure),
        ``rated_power`` [W] (NaN where unknown), ``areal_density`` [kg/m^2] and
        ``price_per_area`` [USD/m^2] (published or user figures only: NaN where the catalog
        gives none or marks its value derived), ``panel_areal_density`` [kg/m^2] and
        ``panel_price_per_area`` [USD/m^2] (every value of the catalog, derived ones included),
        ``areal_density_source`` [-], ``price_source`` [-] (empty where not given),
        ``areal_density_derived`` [-], ``price_derived`` [-] (True where the source starts with
        ``derived``), ``source`` [-].

    Notes
    -----
    Where ``rated_power_W`` is given, the power per area is ``rated_power / (length width)``:
    Table 2 of [1] rounds cell 25 to 1.64 W/100 cm^2, but its Table 3 is reproduced only with
    0.25 W / 15.21 cm^2 = 1.6437 W/100 cm^2 (seed note 1).

    Table 2 of [1] gives no panel mass or price. The bundled catalog derives both by the rules of
    :mod:`optim.model.panel` and says so in ``areal_density_source`` and ``price_source``. The
    papers count no panel mass, so ``areal_density`` and ``price_per_area`` keep only figures
    that are not derived (a user catalog's own values): the design search reads those two.
    A source column without its value is an error (file, line and column named).
    """
    import numpy as np
    import pandas as pd

    path = Path(path) if path is not None else catalog_dir() / "cells.csv"
    cols, meta, lines = _read_catalog(path, CELL_SCHEMA, "cells", require_meta)
    _check_unique(path, cols, lines, "cell_id")
    f = lambda name: np.asarray(cols[name], dtype=float)  # noqa: E731
    length = f("length_mm") * MM_TO_M
    width = f("width_mm") * MM_TO_M
    area = length * width
    rated = f("rated_power_W")
    _check_rated(path, cols, lines, area)
    printed = f("power_per_100cm2_W") * W_PER_100CM2_TO_W_PER_M2
    power_per_area = np.where(np.isfinite(rated), rated / area, printed)
    density = f("areal_density_kg_m2")
    price = f("price_usd_per_cm2") * 1e4  # USD/cm^2 -> USD/m^2
    _check_sources(path, cols, lines, (("areal_density_kg_m2", "areal_density_source"),
                                       ("price_usd_per_cm2", "price_source")))
    density_source = [s or "" for s in cols["areal_density_source"]]
    price_source = [s or "" for s in cols["price_source"]]
    density_derived = np.array([s.lower().startswith("derived") for s in density_source], dtype=bool)
    price_derived = np.array([s.lower().startswith("derived") for s in price_source], dtype=bool)
    frame = pd.DataFrame({
        "cell_id": np.asarray(cols["cell_id"], dtype=np.int64),
        "length": length,
        "width": width,
        "cell_area": area,
        "cell_area_cm2": area * 1e4,
        "power_per_area": power_per_area,
        "power_per_100cm2_W": f("power_per_100cm2_W"),
        "rated_power": rated,
        "areal_density": np.where(density_derived, np.nan, density),
        "price_per_area": np.where(price_derived, np.nan, price),
        "panel_areal_density": density,
        "panel_price_per_area": price,
        "areal_density_source": pd.array(density_source, dtype="str"),
        "price_source": pd.array(price_source, dtype="str"),
        "areal_density_derived": density_derived,
        "price_derived": price_derived,
        "source": pd.array(cols["source"], dtype="str"),
    })
    frame.attrs["catalog"] = {"name": "cells", "version": meta["version"],
                              "date": meta.get("date", ""), "path": str(path)}
    return frame


@lru_cache(maxsize=8)
def _cached(kind, path, digest):
    return load_drones(path) if kind == "drones" else load_cells(path)


def _cached_copy(kind, path):
    """The cached catalog of ``path``, keyed on the file's content so that an edited file is reloaded."""
    import hashlib

    target = Path(path) if path is not None else catalog_dir() / f"{kind}.csv"
    try:
        digest = hashlib.sha256(target.read_bytes()).hexdigest()
    except OSError:  # missing, a folder, unreadable: the loader raises the InputError
        return load_drones(path) if kind == "drones" else load_cells(path)
    return _cached(kind, None if path is None else str(path), digest).copy()


def drones(path=None):
    """Cached :func:`load_drones` (returns a copy; a changed file is read again)."""
    return _cached_copy("drones", path)


def cells(path=None):
    """Cached :func:`load_cells` (returns a copy; a changed file is read again)."""
    return _cached_copy("cells", path)


def find_cell(cells_frame, cell_id):
    """Row of ``cell_id`` in a cell catalog, or an :class:`InputError` listing the ids.

    ``cell_id`` is an integer (a whole float such as 25.0, or its digits as text, count too); a
    fraction, a bool or other text is refused: ``int()`` read 25.5 as cell 25, True as cell 1, and
    raised a raw ValueError for ``"abc"``.
    """
    import numbers

    ids = cells_frame["cell_id"].tolist()
    allowed = f"{min(ids)}-{max(ids)}" if ids == list(range(min(ids), max(ids) + 1)) else ", ".join(map(str, ids))
    text = cell_id.strip() if isinstance(cell_id, str) else None
    if text is not None and text.isdigit():
        cell_id = int(text)
    whole = (isinstance(cell_id, numbers.Integral) or (isinstance(cell_id, numbers.Real) and float(cell_id).is_integer()))
    if isinstance(cell_id, bool) or not whole:
        raise InputError(f"not a cell id; allowed: an integer, one of {allowed}", parameter="cell", value=repr(cell_id))
    match = cells_frame[cells_frame["cell_id"] == int(cell_id)]
    if match.empty:
        raise InputError(f"no such cell; allowed: {allowed}", parameter="cell", value=cell_id)
    return match.iloc[0]


def find_drone(drones_frame, key):
    """Row of a drone given its id or (case-insensitive) model name."""
    text = str(key).strip()
    if text.isdigit():
        match = drones_frame[drones_frame["drone_id"] == int(text)]
    else:
        match = drones_frame[drones_frame["model"].str.lower() == text.lower()]
    if match.empty:
        import difflib

        names = drones_frame["model"].astype(str).tolist()
        lower = {n.lower(): n for n in names}
        close = [lower[m] for m in difflib.get_close_matches(text.lower(), list(lower), n=3, cutoff=0.5)]
        close += [n for n in names if text and text.lower() in n.lower() and n not in close][:3 - len(close)]
        hint = ("; closest: " + ", ".join(f"'{n}'" for n in close)) if close else ""
        raise InputError(f"no such drone id or model in the catalog{hint}", parameter="drone", value=key)
    return match.iloc[0]


def add_rows(base, path, kind):
    """The bundled (or given) catalog ``base`` with the rows of the catalog file ``path`` added.

    The merge rule: every row of ``path`` is appended. A drone whose model name (any case) is
    already in ``base`` replaces that row, keeping its own id; any other id already in ``base``
    is refused, as is a cell id already in ``base`` (a cell has no name to tell a replacement
    from a clash). ``path`` may omit its metadata lines (:data:`ADDED_META_DEFAULTS`).

    Parameters
    ----------
    base : pandas.DataFrame
        A loaded catalog (:func:`load_drones` or :func:`load_cells`) [-].
    path : str or Path
        The catalog file to add [-].
    kind : {"drones", "cells"}
        Which catalog [-].

    Returns
    -------
    pandas.DataFrame
        The merged catalog; ``attrs["catalog"]["path"]`` reads ``<base path> + <path>`` [-].
    """
    import pandas as pd

    added = (load_drones if kind == "drones" else load_cells)(path, require_meta=False)
    key = "drone_id" if kind == "drones" else "cell_id"
    keep = base
    if kind == "drones":
        replaced = base["model"].str.lower().isin(set(added["model"].str.lower()))
        keep = base[~replaced]
    clash = added[added[key].isin(set(keep[key]))]
    if len(clash):
        used = sorted(int(v) for v in base[key])
        first = clash.iloc[0]
        what = f" ('{first['model']}')" if kind == "drones" else ""
        rule = " or the model name of a bundled drone to replace it" if kind == "drones" else ""
        raise InputError(f"{path}: {key} {int(first[key])}{what} is already in the catalog; give another id "
                         f"(ids in use {used[0]}-{used[-1]}){rule}")
    merged = pd.concat([keep, added], ignore_index=True)
    merged.attrs["catalog"] = dict(base.attrs.get("catalog", {}))
    merged.attrs["catalog"]["path"] = f"{merged.attrs['catalog'].get('path', 'bundled')} + {path}"
    return merged
