"""Read-only SQL over a sweep's output folder with DuckDB (``optim query DIR "SQL"``).

Three tables:

- ``designs``: designs.parquet, one row per evaluated design (columns of ``optim.sweep.SWEEP_COLUMNS``);
- ``pareto``: pareto.csv, one row per design on a front (column ``front`` names it);
- ``scenarios``: one row per scenario: its grid values, ``n_designs``, ``n_feasible`` and ``n_unpriced`` counts,
  ``statuses``, the most common ``reason`` of its infeasible designs and, from manifest.json,
  ``not_evaluated`` (the reason a scenario failed to run, NULL otherwise).

A query cannot write or change a file: only SELECT (and EXPLAIN) statements are run, on a
connection whose file access is confined to the two inputs and locked, so ``COPY ... TO``,
``ATTACH``, ``INSTALL``/``LOAD`` and ``EXPORT`` are refused.
"""

from __future__ import annotations

import re

from optim.errors import InputError

#: Statement types a query may contain [-].
ALLOWED_STATEMENTS = ("SELECT", "EXPLAIN")


def connect(out_dir):
    """A DuckDB connection with the tables ``designs``, ``pareto`` and ``scenarios``, file access locked.

    Parameters
    ----------
    out_dir : str or Path
        Output folder of ``optim sweep`` [-].

    Returns
    -------
    duckdb.DuckDBPyConnection
        In-memory connection; close it when done [-].
    """
    import duckdb
    import pandas as pd

    from optim.report import scenario_summary, sweep_files

    files = sweep_files(out_dir)
    designs, pareto = str(files["designs"].resolve()), str(files["pareto"].resolve())
    scenarios = scenario_summary(designs, files["manifest"])
    failed = {int(k): not_evaluated_reason(v)
              for k, v in (files["manifest"].get("scenarios_not_evaluated") or {}).items()}
    scenarios["not_evaluated"] = pd.Series([failed.get(int(s)) for s in scenarios["scenario_id"]], dtype="string")
    con = duckdb.connect(":memory:")
    try:
        con.execute(f"CREATE VIEW designs AS SELECT * FROM read_parquet({_literal(designs)})")
        # text '' where empty, as designs.parquet has it (numbers stay NULL)
        text = ", ".join(f'coalesce("{c}", \'\') AS "{c}"' for c in _text_columns(pareto))
        con.execute(f"CREATE VIEW pareto AS SELECT *{f' REPLACE ({text})' if text else ''} FROM "
                    f"read_csv({_literal(pareto)}, header = true, types = {pareto_types(pareto)})")
        con.register("_scenarios_frame", scenarios)
        con.execute("CREATE TABLE scenarios AS SELECT * FROM _scenarios_frame")
        con.unregister("_scenarios_frame")
        con.execute(f"SET allowed_paths = [{_literal(designs)}, {_literal(pareto)}]")
        con.execute("SET enable_external_access = false")
        con.execute("SET autoinstall_known_extensions = false")
        con.execute("SET autoload_known_extensions = false")
        con.execute("SET lock_configuration = true")
    except Exception:
        con.close()
        raise
    return con


#: DuckDB type of each type of :func:`optim.sweep.pareto_csv.column_types` [-].
_SQL_TYPES = {"int64": "BIGINT", "float64": "DOUBLE", "string": "VARCHAR", "bool": "BOOLEAN"}


def pareto_types(path):
    """DuckDB struct literal of the types of pareto.csv's columns, those of designs.parquet [-].

    pareto.csv is text: without them DuckDB guesses a type from the values, and a column empty in every
    row (``budget_usd`` of a sweep without a budget) would be VARCHAR, integral floats BIGINT. A column
    the sweep does not name is left to the guess.
    """
    import csv

    from optim.sweep.pareto_csv import column_types

    known = {name: _SQL_TYPES[kind] for name, kind in column_types().items()}
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            header = next(csv.reader(handle), [])
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read ({exc})") from None
    pairs = [f"{_literal(c)}: {_literal(known[c])}" for c in header if c in known]
    return "{" + ", ".join(pairs) + "}"


def _text_columns(path):
    """The VARCHAR columns of pareto.csv's header, as :func:`pareto_types` types them [-]."""
    import csv

    from optim.sweep.pareto_csv import column_types

    with open(path, newline="", encoding="utf-8") as handle:
        header = next(csv.reader(handle), [])
    return [c for c in header if column_types().get(c) == "string"]


def not_evaluated_reason(entry):
    """One line for an entry of the manifest's ``scenarios_not_evaluated`` ("status: reason") [-]."""
    if isinstance(entry, dict):
        return ": ".join(str(entry[k]) for k in ("status", "reason") if entry.get(k) is not None)
    return str(entry)


def _literal(text):
    return "'" + text.replace("'", "''") + "'"


#: DuckDB's echo of the statement and the caret under the place at fault [-].
_WHERE = re.compile(r"^LINE (\d+): (.*)\n( *)\^", re.M)


def _one_line(exc):
    """A DuckDB error as one line that ends where a sentence ends.

    The message's first paragraph is kept up to a line that introduces a list (``Candidate
    functions:``, then indented signatures) or one that is no sentence (an echo of the input, a
    caret); the echo of the statement and its caret become ``(line N, column C)``.
    """
    text = str(exc).replace("\r", "")
    where = _WHERE.search(text)
    kept = []
    for line in text.split("\n\n", 1)[0].splitlines():
        if kept and (line[:1].isspace() or line.rstrip().endswith(":") or " " not in line.strip()):
            break  # a list follows, or an echo of the input: the sentence before it is the message
        if line.strip():
            kept.append(line.strip())
    message = " ".join(kept).rstrip(":") or type(exc).__name__
    if where:
        column = len(where.group(3)) - len(f"LINE {where.group(1)}: ") + 1
        message += f" (line {where.group(1)}, column {max(column, 1)})"
    return message


def _renamed(names, columns):
    """The warning line for result columns pandas renamed apart (``a, a`` -> ``a, a_1``), or none [-]."""
    pairs = [f"{n} -> {c}" for n, c in zip(names, columns) if n != c]
    if not pairs:
        return []
    return [f"{len(pairs)} result column{'s' if len(pairs) > 1 else ''} named like an earlier one, renamed: "
            f"{', '.join(pairs)} (give each its own name with AS)"]


def run_query(out_dir, sql):
    """Run one read-only SQL statement over a sweep's outputs.

    Parameters
    ----------
    out_dir : str or Path
        Output folder of ``optim sweep`` [-].
    sql : str
        One SELECT (or EXPLAIN) statement; several are refused [-].

    Returns
    -------
    pandas.DataFrame
        The result; columns named alike are renamed apart (``a``, ``a_1``) and
        ``attrs["warnings"]`` says so in one line [-].
    """
    import duckdb

    con = connect(out_dir)
    try:
        try:
            statements = con.extract_statements(sql)
        except duckdb.Error as exc:
            raise InputError(_one_line(exc), parameter="sql") from None
        if not statements:
            raise InputError("empty query; allowed: a SELECT over designs, pareto, scenarios", parameter="sql")
        for st in statements:
            kind = st.type.name
            if kind not in ALLOWED_STATEMENTS:
                raise InputError(f"{kind} statements are refused (read-only); allowed: "
                                 + ", ".join(ALLOWED_STATEMENTS), parameter="sql")
        if len(statements) > 1:  # the last one's result alone would be shown, silently
            raise InputError(f"{len(statements)} statements; allowed: one SELECT or EXPLAIN (run the others "
                             "one at a time)", parameter="sql")
        try:
            result = con.execute(statements[0])
            names = [d[0] for d in result.description or ()]
            frame = result.df()
        except duckdb.Error as exc:
            raise InputError(_one_line(exc), parameter="sql") from None
        frame.attrs["warnings"] = _renamed(names, [str(c) for c in frame.columns])
        return frame
    finally:
        con.close()
