"""Checks that a sweep folder's manifest.json is the one ``optim sweep`` wrote beside its files.

The report and ``optim query`` show the manifest's facts (spec, catalog versions, counts, failed
scenarios) next to numbers they compute from designs.parquet and pareto.csv, and number the
scenarios from the manifest's grid. A manifest edited by hand, or copied beside another sweep's
files, would make those disagree without a word; :func:`check_manifest` and :func:`check_counts`
refuse it with one line naming the key instead.
"""

from __future__ import annotations

import hashlib
import json
import math

from optim.errors import InputError

#: What to do about a manifest that is not the sweep's own [-].
REMEDY = "allowed: the manifest.json 'optim sweep' wrote beside these files (run the sweep again)"

#: A manifest's status before the sweep is complete -> what it means [-].
UNFINISHED = {"interrupted": "the sweep was stopped before its last chunk",
              "running": "the sweep is still running, or was killed before its last chunk"}


def _fail(path, what):
    raise InputError(f"{path}: {what}; {REMEDY}")


def _numbers(values):
    """A grid axis as the sweep writes it: a non-empty list of numbers (null: no limit) [-]."""
    return isinstance(values, list) and bool(values) and all(
        x is None or (isinstance(x, (int, float)) and not isinstance(x, bool)) for x in values)


def spec_sha256(spec):
    """sha256 of a spec's canonical JSON, as :func:`optim.sweep.load_spec` computes it [-]."""
    return hashlib.sha256(json.dumps(spec, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def check_manifest(path, manifest):
    """Refuse a manifest whose structure or spec hash is not that of ``optim sweep``.

    Parameters
    ----------
    path : Path
        The manifest.json, for the message [-].
    manifest : object
        Its parsed JSON [-].

    Raises
    ------
    InputError
        One line naming the key that is wrong [-].
    """
    if not isinstance(manifest, dict):
        _fail(path, f"not a JSON object but {type(manifest).__name__}")
    spec = manifest.get("spec")
    if not isinstance(spec, dict):
        _fail(path, "spec: missing or not an object")
    if spec_sha256(spec) != manifest.get("sha256"):
        _fail(path, f"spec does not match its sha256 {str(manifest.get('sha256'))[:12]} (edited?)")
    grid = spec.get("grid")
    if not isinstance(grid, dict) or not all(_numbers(v) for v in grid.values()):
        _fail(path, "spec.grid: not an object of lists of numbers")
    catalogs = manifest.get("catalogs")
    if catalogs is not None:
        if not isinstance(catalogs, dict) or not all(isinstance(v, dict) for v in catalogs.values()):
            _fail(path, "catalogs: not an object of catalog entries")
        for kind, entry in catalogs.items():
            want = (spec.get("catalogs") or {}).get(kind)
            if isinstance(want, dict) and entry.get("version") != want.get("version"):
                _fail(path, f"catalogs.{kind}.version {entry.get('version')!r} is not the spec's "
                            f"{want.get('version')!r}")
    status = manifest.get("status")
    if status in UNFINISHED:  # was 'counts: missing or not an object; ... (run the sweep again)': nothing is wrong
        raise InputError(f"{path}: status '{status}': {UNFINISHED[status]}; allowed: a complete sweep (resume this one "
                         "to finish it: its chunks are kept)")
    counts = manifest.get("counts")
    if not isinstance(counts, dict):
        _fail(path, "counts: missing or not an object")
    n = math.prod(len(v) for v in grid.values())
    if counts.get("scenarios") != n:
        _fail(path, f"counts.scenarios {counts.get('scenarios')!r} is not the {n} of spec.grid")
    failed = manifest.get("scenarios_not_evaluated", {})
    if not isinstance(failed, dict) or not all(str(k).isdigit() and int(k) < n for k in failed):
        _fail(path, "scenarios_not_evaluated: not an object of scenario ids of spec.grid")
    if counts.get("scenarios_not_evaluated", len(failed)) != len(failed):
        _fail(path, f"counts.scenarios_not_evaluated {counts.get('scenarios_not_evaluated')!r} but "
                    f"scenarios_not_evaluated lists {len(failed)}")


def check_counts(path, manifest, designs, pareto):
    """Refuse a manifest whose counts are not those of designs.parquet and pareto.csv.

    Parameters
    ----------
    path : Path
        The manifest.json, for the message [-].
    manifest : dict
        Its parsed JSON, checked by :func:`check_manifest` [-].
    designs, pareto : Path
        designs.parquet and pareto.csv of the folder [-].

    Raises
    ------
    InputError
        One line naming the count and both numbers [-].
    """
    import duckdb

    counts = manifest["counts"]
    con = duckdb.connect(":memory:")
    try:
        status = dict(con.execute("SELECT CAST(status AS VARCHAR), count(*) FROM read_parquet(?) GROUP BY ALL",
                                  [str(designs)]).fetchall())
    except duckdb.Error as exc:
        raise InputError(f"{designs}: cannot read ({str(exc).splitlines()[0]})") from None
    finally:
        con.close()
    fronts = _front_rows(pareto)
    if counts.get("designs_rows") != sum(status.values()):
        _fail(path, f"counts.designs_rows {counts.get('designs_rows')!r} but designs.parquet has "
                    f"{sum(status.values())} rows")
    listed = counts.get("rows_by_status")
    if isinstance(listed, dict) and {k: v for k, v in listed.items() if v} != status:
        _fail(path, f"counts.rows_by_status {json.dumps(listed)} but designs.parquet has {json.dumps(status)}")
    listed = counts.get("pareto_rows")
    if not isinstance(listed, dict) or {k: v for k, v in listed.items() if v} != fronts:
        _fail(path, f"counts.pareto_rows {json.dumps(listed)} but pareto.csv has {json.dumps(fronts)}")


def _front_rows(pareto):
    """Rows of pareto.csv per front, the file checked to be whole (every row as wide as the header) [-]."""
    import csv

    fronts = {}
    try:
        with open(pareto, newline="", encoding="utf-8") as handle:
            rows = csv.reader(handle)
            header = next(rows, None)
            if not header or header[0] != "front":
                raise InputError(f"{pareto}:1: header does not start with 'front'; allowed: the pareto.csv of "
                                 "'optim sweep'")
            for lineno, row in enumerate(rows, start=2):
                if len(row) != len(header):
                    raise InputError(f"{pareto}:{lineno}: {len(row)} fields, the header has {len(header)} "
                                     "(cut short?); allowed: the pareto.csv of 'optim sweep'")
                fronts[row[0]] = fronts.get(row[0], 0) + 1
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError(f"{pareto}: cannot read ({exc})") from None
    return fronts
