"""What the public API returns: :class:`DesignResult`, :class:`SimulationResult`, :class:`SweepResult`.

Each is a dataclass of DataFrames, dicts and paths (the fields are documented per class). Its
``repr`` is a short summary for the interpreter and notebooks (what was asked, the best answer,
the counts, where each frame is) instead of every frame in full; the frames are the fields.
Only the standard library is imported here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path


def _num(value, digits=4):
    """A number as ``%.{digits}g``, ``-`` when missing or not finite [-]."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        return "-"
    return f"{value:.{digits}g}" if math.isfinite(value) else "-"


def _rows(frame):
    """Rows of a DataFrame, or None when the field is not a frame [-]."""
    return len(frame) if hasattr(frame, "columns") else None


def _fields(obj, names):
    """``.name (N rows)`` for the frame fields of ``obj`` [-]."""
    parts = []
    for name in names:
        n = _rows(getattr(obj, name))
        if n is not None:
            parts.append(f".{name} ({n} rows)")
    return ", ".join(parts)


# ---- the design search -----------------------------------------------------------------------

@dataclass(repr=False)
class DesignResult:
    """What :func:`optim.run_design` returns.

    Attributes
    ----------
    best : pandas.DataFrame
        The top designs in objective order, the columns of ``optim design --format json`` [-].
    feasible : pandas.DataFrame
        Every feasible design in objective order [-].
    designs : pandas.DataFrame
        Every design evaluated, feasible or not [-].
    skipped : pandas.DataFrame
        Drones skipped for missing data, with the reason [-].
    notes : list of str
        Remarks of the search [-].
    infeasible : list of str
        When nothing is feasible: why, one line per binding reason, naming the keywords
        (``max_tjt_h excludes everything: ...``) [-].
    simulated : int or None
        Designs simulated for ``tjt="simulated"`` [-].
    scenario : optim.design.search.Scenario
        The scenario in SI units [-].
    meta : dict
        What the designs assumed (:func:`optim.api_meta.meta`) [-].
    warnings : list of str
        Legal inputs that look like unit slips (:func:`optim.api_meta.implausible`) [-].
    """

    best: object
    feasible: object
    designs: object
    skipped: object
    notes: list = field(default_factory=list)
    infeasible: list = field(default_factory=list)
    simulated: int | None = None
    scenario: object = None
    meta: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)

    def __repr__(self):
        sc = self.scenario
        head = "DesignResult"
        if sc is not None:
            head += (f": D = {_num(sc.distance / 1e3)} km, payload {_num(sc.payload)} kg, "
                     f"objective {sc.objective}")
        lines = [head]
        n_designs, n_feasible, n_skipped = _rows(self.designs), _rows(self.feasible), _rows(self.skipped)
        if n_designs is not None:
            lines.append(f"  {n_designs} designs evaluated, {n_feasible} feasible"
                         + (f", {n_skipped} drones skipped for missing data" if n_skipped else ""))
        if _rows(self.best):
            row = self.best.iloc[0]
            lines.append(f"  best: {row.get('drone', '?')}, cell {row.get('cell_id', '?')}, "
                         f"{_num(row.get('panel_area_cm2'))} cm2, {row.get('hops', '?')} hops, battery "
                         f"{_num(row.get('battery_mass_kg'))} kg: tjt {_num(row.get('tjt_h'))} h, cost "
                         f"{_num(row.get('cost_usd'), 6)} USD, E_A2G {_num(row.get('e_a2g_J'))} J")
        else:
            lines.append("  no feasible design" + (f": {self.infeasible[0]}" if self.infeasible else ""))
            lines.extend(f"    {reason}" for reason in self.infeasible[1:3])
        lines.extend(f"  warning: {w}" for w in self.warnings)
        lines.append("  frames: " + _fields(self, ("best", "feasible", "designs", "skipped"))
                     + "; also .notes, .meta, .scenario")
        return "\n".join(lines)


# ---- the simulator (Fig. 2 of [1]) ------------------------------------------------------------

@dataclass(repr=False)
class SimulationResult:
    """What :func:`optim.simulate_chain` returns.

    Attributes
    ----------
    summary : dict
        The scalar results, keys as in ``optim simulate --format json`` (``makespan_h`` [h],
        ``tjt_h`` [h], ``peak_sun_tjt_h`` [h], ``slot_spacing_km`` [km], ...) [-].
    schedule : pandas.DataFrame
        One row per flight and charge (``start_s``, ``end_s`` [s], ``from_m``, ``to_m`` [m], ...) [-].
    raw : optim.model.schedule.SimulationResult
        The simulator's own result in SI units [-].
    drone, cell : pandas.Series
        The catalog rows simulated [-].
    meta : dict
        What the simulation assumed (:func:`optim.api_meta.meta`) [-].
    warnings : list of str
        Legal inputs that look like unit slips (:func:`optim.api_meta.implausible`) [-].
    """

    summary: dict
    schedule: object
    raw: object
    drone: object = None
    cell: object = None
    meta: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)

    def __repr__(self):
        s = self.summary or {}
        lines = [f"SimulationResult: {s.get('model', '?')}, cell {s.get('cell_id', '?')}, "
                 f"D = {_num(s.get('distance_km'))} km, payload {_num(s.get('payload_kg'))} kg, sun {s.get('sun', '?')}"]
        lines.append(f"  {s.get('hops', '?')} hops, {s.get('flights', '?')} flights, at most "
                     f"{s.get('airborne_limit', '?')} airborne: makespan {_num(s.get('makespan_h'))} h, "
                     f"tjt {_num(s.get('tjt_h'))} h")
        lines.extend(f"  warning: {w}" for w in self.warnings)
        lines.append("  frames: " + (_fields(self, ("schedule",)) or "-") + "; also .summary, .raw, .meta")
        return "\n".join(lines)


# ---- sweeps --------------------------------------------------------------------------------------

@dataclass(repr=False)
class SweepResult:
    """What :func:`optim.run_sweep` returns: the output folder and its manifest.

    Attributes
    ----------
    out : pathlib.Path
        The output folder [-].
    manifest : dict
        The content of ``manifest.json`` (counts, hashes, catalogs) [-].
    """

    out: Path
    manifest: dict

    def designs(self):
        """Every design of every scenario (``designs.parquet``) [-]."""
        import pandas as pd

        return pd.read_parquet(self.out / "designs.parquet")

    def pareto(self):
        """The per-scenario Pareto fronts (``pareto.csv``), with the dtypes of :meth:`designs` [-]."""
        from optim.sweep.pareto_csv import read_pareto

        return read_pareto(self.out / "pareto.csv")

    def __repr__(self):
        m = self.manifest or {}
        counts = m.get("counts", {})
        lines = [f"SweepResult: {self.out} ({m.get('status', '?')}, engine {m.get('engine', '?')})"]
        if counts:
            by_status = ", ".join(f"{k} {v}" for k, v in counts.get("rows_by_status", {}).items())
            lines.append(f"  {counts.get('scenarios', '?')} scenarios in {counts.get('chunks', '?')} chunks "
                         f"({counts.get('chunks_kept', 0)} kept), {counts.get('designs_rows', '?')} design rows"
                         + (f" ({by_status})" if by_status else ""))
            fronts = ", ".join(f"{k} {v} rows" for k, v in counts.get("pareto_rows", {}).items())
            lines.append(f"  pareto.csv: {fronts or 'no rows'}; {counts.get('scenarios_not_evaluated', 0)} "
                         "scenarios not evaluated")
        seconds = m.get("timings_s", {}).get("total")
        if seconds is not None:
            lines.append(f"  {_num(seconds, 3)} s")
        lines.append("  .designs() reads designs.parquet, .pareto() reads pareto.csv, .manifest is manifest.json")
        return "\n".join(lines)
