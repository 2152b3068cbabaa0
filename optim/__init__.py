"""optim: design relay chains of small solar-recharging drones.

The public API (for scripts and notebooks) is the names below: ``import optim`` and call
``optim.<name>``. Keywords carry their unit as the command line's JSON columns do
(``distance_km``, ``max_tjt_h``, ``payload_kg``), defaults are the command line's, and results
are DataFrames with the JSON columns (or a result object where more comes back)::

    import optim
    result = optim.run_design(distance_km=42, max_tjt_h=48, payload_kg=0.15)
    result.best[["drone", "cell_id", "hops", "tjt_h", "cost_usd"]]

Catalogs
    load_drones, load_cells (``add=`` your rows), load_catalogs, catalog_paths (where the bundled
    files are), catalog_table (a catalog as its file has it), validate_catalog
Selection paper [1]
    rank_drones (Table 3 ranking), select_drone (the 7-step method)
Battery paper [2]
    optimise_battery (the optimum battery mass, Eqs. 5-14)
Design search
    run_design -> DesignResult, hover_endurance
Simulator (Fig. 2 of [1])
    simulate_chain -> SimulationResult
Real sun
    resolve_start (``sunrise[:DATE]`` / ``dawn[:DATE]`` at a site as an ISO-8601 instant)
Sweeps and fronts
    run_sweep -> SweepResult (spec file or dict), pareto_front, best_per_scenario,
    query_sweep (read-only SQL over a sweep's folder), write_report (its report.html)
Studies
    run_study, study_names
Errors
    OptimError, InputError (``.parameter`` names the keyword at fault)

The package reads bottom-up, one layer importing only the layers below it:

- :mod:`optim.model`   pure physics in SI units: the chain model of [1], propulsion and energy of [2],
  links and radios, the sun, the chain-building schedule
- :mod:`optim.design`  design questions over the catalogs: ranking, selection, battery solvers, the
  joint search, Pareto fronts
- :mod:`optim.sweep`   chunked, resumable design-space sweeps
- :mod:`optim.report`, :mod:`optim.query`  a sweep folder's HTML page and read-only SQL over it
- :mod:`optim.api`     the public API above (unit-suffixed keywords, DataFrames; also ``optim.api_*``)
- :mod:`optim.cli`     the command line (the only place that speaks in flags and tables); it calls the API

Names are loaded on first use (PEP 562), so ``import optim`` and ``optim --help`` stay instant.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
.. [2] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
   (its DOI is not recorded in the seed text).
"""

from optim.errors import InputError, OptimError

__version__ = "0.1.0"

__all__ = (
    # catalogs
    "load_drones", "load_cells", "load_catalogs", "catalog_paths", "catalog_table", "validate_catalog",
    # selection paper [1]
    "rank_drones", "select_drone",
    # battery paper [2]
    "optimise_battery",
    # design search
    "run_design", "DesignResult", "hover_endurance",
    # simulator
    "simulate_chain", "SimulationResult",
    # real sun
    "resolve_start",
    # sweeps, fronts, a sweep's folder
    "run_sweep", "SweepResult", "pareto_front", "best_per_scenario", "query_sweep", "write_report",
    # studies
    "run_study", "study_names",
    # constants
    "DEFAULTS",
    # errors
    "OptimError", "InputError",
    "__version__",
)

#: Public name -> module that defines it, imported on first access.
_LAZY = {
    **dict.fromkeys(("load_drones", "load_cells", "load_catalogs", "catalog_paths", "catalog_table",
                     "validate_catalog"), "optim.api_catalog"),
    **dict.fromkeys(("rank_drones", "select_drone", "optimise_battery", "run_design", "hover_endurance"), "optim.api"),
    "resolve_start": "optim.api_sun",
    **dict.fromkeys(("query_sweep", "write_report"), "optim.api_folder"),
    "DEFAULTS": "optim.api_defaults",
    **dict.fromkeys(("DesignResult", "SimulationResult", "SweepResult"), "optim.api_results"),
    **dict.fromkeys(("simulate_chain", "run_sweep", "pareto_front", "best_per_scenario"), "optim.api_run"),
    **dict.fromkeys(("run_study", "study_names"), "optim.api_study"),
}


def __getattr__(name):
    """Load a public name on first use (PEP 562)."""
    if name not in _LAZY:
        raise AttributeError(f"module 'optim' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
