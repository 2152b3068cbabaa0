"""The public API of a sweep's output folder: query it with SQL, write its HTML report.

``optim query DIR SQL`` and ``optim report DIR`` call these (and ``optim sweep`` writes its
report with :func:`write_report`). Same conventions as :mod:`optim.api`: the command line's
defaults (:data:`optim.DEFAULTS`), :class:`optim.errors.InputError` naming the keyword at fault
(``folder``, ``sql``, ``output``, ``max_points``); only the standard library is imported at
start-up.
"""

from __future__ import annotations

from optim.api_defaults import DEFAULTS
from optim.api_keywords import check_path, keyword_errors
from optim.errors import InputError

#: What the ``folder`` keyword takes [-].
_FOLDER = "the output folder of 'optim sweep' (a path)"


@keyword_errors
def query_sweep(folder, sql):
    """Run one read-only SQL statement (DuckDB dialect) over a sweep's output folder (``optim query``).

    Three tables: ``designs`` (designs.parquet, one row per evaluated design), ``pareto``
    (pareto.csv, one row per design on a front, ``front`` names it) and ``scenarios`` (one row
    per scenario: its grid values, ``n_designs``, ``n_feasible``, ``n_unpriced``, ``statuses``,
    the most common ``reason`` of its infeasible designs, ``not_evaluated``). Nothing can be
    written: only one SELECT or EXPLAIN statement runs, file access locked.

    Parameters
    ----------
    folder : str or Path
        Output folder of :func:`optim.run_sweep` (``optim sweep --out``) [-].
    sql : str
        The query: one statement (several, separated by ``;``, are refused) [-].

    Returns
    -------
    pandas.DataFrame
        The result, columns as the query names them; columns named alike are renamed apart
        (``a``, ``a_1``) and ``attrs["warnings"]`` says so in one line (else it is empty) [-].

    Examples
    --------
    >>> optim.query_sweep("out", "SELECT drone, count(*) AS n FROM pareto GROUP BY drone")  # doctest: +SKIP
    """
    from optim.query import run_query

    check_path("folder", folder, _FOLDER)
    if not isinstance(sql, str):
        raise InputError(f"got {type(sql).__name__}; allowed: one SQL statement as text", parameter="sql")
    return run_query(folder, sql)


@keyword_errors
def write_report(folder, output=None, *, max_points=DEFAULTS["report_max_points"],
                 max_schedules=DEFAULTS["report_max_schedules"]):
    """Write a sweep's report, one self-contained HTML file (``optim report``).

    The cost-vs-TJT and E_A2G-vs-TJT fronts of each scenario, a sortable table of the front, the
    chain-building schedules of its cost-front designs and the manifest's facts; scripts are
    inlined, so it opens from a file with no network.

    Parameters
    ----------
    folder : str or Path
        Output folder of :func:`optim.run_sweep` (``optim sweep --out``) [-].
    output : str or Path, optional
        The file to write (default ``folder/report.html``); its folder must exist: a missing one
        is refused, never made [-].
    max_points : int
        Most points drawn per chart (>= 10); a larger front is thinned for display only, the
        table keeps every row [-].
    max_schedules : int
        Most chain-building schedules embedded (>= 0), cost-front designs in scenario order [-].

    Returns
    -------
    pathlib.Path
        The file written (atomically: never half a page) [-].
    """
    from optim import report

    check_path("folder", folder, _FOLDER)
    if output is not None:
        check_path("output", output, "a path to a .html file")
    return report.write_report(folder, output, max_points=max_points, max_schedules=max_schedules)
