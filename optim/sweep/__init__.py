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
    payload_model = "speed"     # speed | time: what a payload shortens (see optim.model.chain)
    reserve = 0                 # battery fraction kept in reserve, 0 <= reserve < 1
    irradiance_ratio = 1        # (> 0) the constant sun's; 1 with a real sun
    sun = "constant"            # constant | clear-sky (pvlib clear sky at site from start)
    site = [48.1, 11.6]         # [lat, lon] or [lat, lon, alt] [deg, deg, m]; needed by clear-sky
    start = "2026-06-21T06:00:00+00:00"  # ISO-8601 departure time; needed by clear-sky (or start_window)
    # sun = "weather" with weather = "sand-point" or a file (EPW, TMY3, PVGIS TMY, CSV; relative to the spec)
    start_window = "2025-09-01:2025-09-30"  # instead of start: every start's TJT, ranked on quantile;
                                # a scenario with starts x designs > 2e7 is an error row
    start_step = "hourly"       # hourly | daily starts in start_window
    quantile = 0.9              # quantile of the starts' TJT, in (0, 1] (P90 by default)
    tilt_deg = 0                # panel tilt under a real sun (0: flat); azimuth_deg = 180 (south)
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

Checked at load. :func:`load_spec` refuses a bad spec in one line naming the file, the line and the
key (``spec.toml:14: [model] start: ...``) before anything runs. The sun every scenario shares
(``sun``, ``site``, ``start``, ``weather``, ``start_window``, ``start_step``, ``quantile``,
``tilt_deg``, ``azimuth_deg``) is checked by the rules of ``optim design``
(:mod:`~optim.sweep.spec_sun`): ``site``, ``start``, ``tilt_deg``, ``quantile`` or ``start_step``
where they would do nothing (a constant sun, no start window), ``start`` and ``start_window``
together, a site altitude outside [-500, 9000] m, a clear-sky start past the solar position's
years (5998-11-27), a start or window outside a measured weather file, a site more than 200 km
from the weather file's station (or none where the file gives none), a tilt or azimuth the
weather's plane of array does not take ([0, 90] deg, [0, 360) deg; a tilt needs direct and
diffuse irradiance), a weather file without the air temperature and wind speed. For these the
weather file is read, and the sun built, once at load; an in-process sweep reuses both. What
holds only for some grid points (a charge that does not finish, a journey past a series' end)
stays a scenario's ``error`` row.

Kernels. ``search`` (default) evaluates each scenario with :func:`optim.design.search.evaluate` (battery
optimum, every hop count; the model options above). ``chain`` is the closed-form chain model of
the selection paper, vectorised in :mod:`optim.design.fastchain`: stock batteries, one design per
(scenario, drone, cell) with the smallest hop count, model options ``hops``,
``charging_cost_usd``, ``irradiance_ratio``, ``charge_efficiency``, ``max_hops`` and ``radio_range_km`` only, no
``min_energy_kJ`` axis, up to :data:`MAX_CHAIN_SCENARIOS` scenarios. Its ``designs.parquet``
holds :data:`CHAIN_COLUMNS`, its ``pareto.csv`` the ``tjt-cost`` front (:data:`CHAIN_FRONT_COLUMNS`)
and it draws no figures.

The scenarios are ordered as the product of the axes in the order above (the last axis varies
fastest) and numbered ``scenario_id = 0, 1, ...``; at most :data:`MAX_SCENARIOS` of them. Work
is split into chunks of ``chunk_size`` consecutive scenarios. :func:`run_chunk` is a pure
function of (spec, chunk index), so chunks map to tasks: :func:`run_sweep` runs them in process
(``engine="local"``) or on a Dask cluster (``engine="dask"``), and fronts combine as a reduction
(:func:`merge`, the front of the union of fronts), so every engine writes the same bytes.

Modules: :mod:`~optim.sweep.spec` (the TOML spec and its scenarios), :mod:`~optim.sweep.spec_sun`
(its real-sun keys), :mod:`~optim.sweep.kernels`
(one :class:`~optim.sweep.kernels.Kernel` per ``[run] kernel``), :mod:`~optim.sweep.store` (the
files), :mod:`~optim.sweep.engines` (local and dask), :mod:`~optim.sweep.progress` (what
``progress=`` receives) and :mod:`~optim.sweep.plots`.

Only the toolkit's own errors (:class:`optim.errors.OptimError`) make a scenario a row with status
``error`` or ``failed`` and its message in ``reason`` (naming spec keys); any other exception
stops the sweep.

Output folder of :func:`run_sweep`:

- ``manifest.json``: the spec, its hash, catalogs, version, status, timings, counts, chunks
  (written first, so an interrupted sweep can be resumed);
- ``chunks/chunk-NNNNN.parquet`` and ``chunks/front-NNNNN.parquet``: each chunk's designs and
  local fronts;
- ``designs.parquet``: every design of every scenario (:data:`SWEEP_COLUMNS`), the chunk files' row
  groups in order, copied (no chunk is encoded twice);
- ``pareto.csv``: per scenario the non-dominated feasible designs of two fronts (column
  ``front``): ``tjt-cost`` (min tjt_h, min cost_usd) and ``tjt-cost-energy`` (min tjt_h,
  min cost_usd, max e_a2g_J). Designs whose cost is unknown are left out of both. Designs of a
  scenario with exactly the same objective values (e.g. one per cell when no recharge is needed,
  n = 1) are one row: ``ties`` counts them and ``tied_design_ids`` names the others (all stay in
  designs.parquet). Rows are sorted by front, scenario_id, the objectives, then drone_id,
  cell_id, panel area and hops as numbers;
- ``fronts_cost_tjt.png`` and ``fronts_energy_tjt.png`` (paged, ``-p2.png`` ..., beyond
  :data:`optim.sweep.plots.PANELS_PER_PAGE` scenarios): one panel per scenario on shared axes;
  ``fronts_cost_distance.png``: the fronts' cost against distance (:mod:`optim.sweep.plots`).
"""

from __future__ import annotations

from optim.design.paper import PAPER_CELL_ID, PAPER_DESIGNS, PAPER_DISTANCE_KM, PAPER_PANEL_AREA_CM2, paper_designs
from optim.sweep.engines import ENGINES, chunk_task, run_sweep
from optim.sweep.kernels import (CHAIN_COLUMNS, CHAIN_FRONT_COLUMNS, FRONTS, KERNEL_TYPES, SCENARIO_STATUSES,
                                 SWEEP_COLUMNS, ChainKernel, Kernel, SearchKernel, chain_options, chain_scenarios,
                                 evaluate_scenario, kernel_of, merge, merge_chain, run_chain_chunk, run_chunk,
                                 run_search_chunk, scenario_fronts)
from optim.sweep.progress import Lines, Progress
from optim.sweep.spec import (AXES, CHAIN_MODEL_KEYS, FIELD_KEYS, KERNELS, MANIFEST_FORMAT, MAX_CHAIN_SCENARIOS,
                              MAX_CHUNK_SIZE, MAX_SCENARIOS, MODEL_KEYS, SUNS, TABLES, Spec, load_spec,
                              spec_message)
from optim.sweep.pareto_csv import FLOAT_FORMAT, TIE_COLUMNS, collapse_ties
from optim.sweep.store import REMEDIES, OutDirError, SweepLock, check_out_dir
from optim.sweep.stop import Interrupted

__all__ = [
    "AXES", "CHAIN_COLUMNS", "CHAIN_FRONT_COLUMNS", "CHAIN_MODEL_KEYS", "ENGINES", "FIELD_KEYS", "FLOAT_FORMAT",
    "FRONTS", "KERNELS", "KERNEL_TYPES", "MANIFEST_FORMAT", "MAX_CHAIN_SCENARIOS", "MAX_CHUNK_SIZE", "MAX_SCENARIOS",
    "MODEL_KEYS", "PAPER_CELL_ID", "PAPER_DESIGNS", "PAPER_DISTANCE_KM", "PAPER_PANEL_AREA_CM2", "REMEDIES",
    "SCENARIO_STATUSES", "SUNS", "SWEEP_COLUMNS", "TABLES", "TIE_COLUMNS", "ChainKernel", "Interrupted", "Kernel",
    "Lines", "OutDirError", "Progress", "SearchKernel", "Spec", "SweepLock", "chain_options", "chain_scenarios",
    "check_out_dir", "chunk_task", "collapse_ties", "evaluate_scenario", "kernel_of", "load_spec", "merge",
    "merge_chain", "paper_designs", "run_chain_chunk", "run_chunk", "run_search_chunk", "run_sweep",
    "scenario_fronts", "spec_message",
]
