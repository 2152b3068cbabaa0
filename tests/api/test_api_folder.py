"""The API of a sweep's folder: ``query_sweep`` and ``write_report`` give what ``optim query`` and
``optim report`` print and write, check their keywords, and are checked against the folder's own files."""

import json
import math

import pandas as pd
import pytest

import optim
from optim.errors import InputError


def _json_rows(frame):
    """A frame's rows as the CLI's JSON reads back: NaN as None, numpy scalars as Python values [-]."""
    return [{k: None if isinstance(v, float) and math.isnan(v) else v for k, v in row.items()}
            for row in frame.to_dict(orient="records")]


PER_DRONE = ("SELECT drone, count(*) AS n, min(tjt_h) AS best_tjt_h FROM pareto WHERE front = 'tjt-cost' "
             "GROUP BY drone ORDER BY n DESC, drone")


def test_query_sweep_gives_the_rows_of_optim_query_and_of_the_csv_itself(cli, small_sweep):
    got = optim.query_sweep(small_sweep, PER_DRONE)
    status, out, err = cli("query", small_sweep, PER_DRONE, "--format", "json")
    assert status == 0 and err == ""
    assert _json_rows(got) == json.loads(out)
    # the same counts from pareto.csv read by pandas, not by DuckDB
    pareto = pd.read_csv(small_sweep / "pareto.csv")
    front = pareto[pareto["front"] == "tjt-cost"]
    expected = front.groupby("drone")["tjt_h"].agg(["count", "min"])
    assert list(got.columns) == ["drone", "n", "best_tjt_h"] and len(got) == len(expected) > 0
    for row in got.itertuples():
        assert row.n == expected.loc[row.drone, "count"] and row.best_tjt_h == expected.loc[row.drone, "min"]
    assert got.attrs["warnings"] == []


def test_query_sweep_warns_of_renamed_columns_as_the_cli_does(cli, small_sweep):
    got = optim.query_sweep(small_sweep, "SELECT 1 AS a, 2 AS a")
    status, out, err = cli("query", small_sweep, "SELECT 1 AS a, 2 AS a", "--format", "csv")
    assert list(got.columns) == ["a", "a_1"] and out.splitlines() == ["a,a_1", "1,2"]
    assert err == f"optim query: warning: {got.attrs['warnings'][0]}\n"


@pytest.mark.parametrize("folder, sql, parameter, message", [
    ("{missing}", "SELECT 1", "folder", "folder: {missing}: no such folder; allowed: the output folder of 'optim sweep'"),
    ("{file}", "SELECT 1", "folder", "folder: {file}: not a folder; allowed: the output folder of 'optim sweep'"),
    (5, "SELECT 1", "folder", "folder: got int; allowed: the output folder of 'optim sweep' (a path)"),
    ("{sweep}", None, "sql", "sql: got NoneType; allowed: one SQL statement as text"),
    ("{sweep}", "SELECT 1; SELECT 2", "sql", "sql: 2 statements; allowed: one SELECT or EXPLAIN (run the others one "
                                             "at a time)"),
    ("{sweep}", "DELETE FROM designs", "sql", "sql: DELETE statements are refused (read-only); allowed: SELECT, "
                                              "EXPLAIN"),
])
def test_query_sweep_names_the_keyword_at_fault(small_sweep, folder, sql, parameter, message):
    where = {"missing": small_sweep / "missing", "file": small_sweep / "pareto.csv", "sweep": small_sweep}
    folder = folder.format(**where) if isinstance(folder, str) else folder
    with pytest.raises(InputError) as info:
        optim.query_sweep(folder, sql)
    assert info.value.parameter == parameter and str(info.value) == message.format(**where)


def test_query_of_a_missing_folder_says_no_such_folder(cli, tmp_path):
    """Before: ``/missing: not a folder`` for a folder that does not exist (and for a file alike)."""
    status, out, err = cli("query", tmp_path / "missing", "SELECT 1")
    assert (status, out) == (2, "")
    assert err == (f"optim query: error: {tmp_path / 'missing'}: no such folder; allowed: the output folder of "
                   "'optim sweep'\n")
    (tmp_path / "file").write_text("x")
    status, _, err = cli("report", tmp_path / "file")
    assert status == 2 and err.startswith(f"optim report: error: {tmp_path / 'file'}: not a folder; allowed")


def test_write_report_writes_the_page_of_optim_report(cli, small_sweep, tmp_path):
    api = optim.write_report(small_sweep, tmp_path / "api.html", max_points=50, max_schedules=2)
    status, out, _ = cli("report", small_sweep, "--output", tmp_path / "cli.html", "--max-points", 50,
                         "--max-schedules", 2, "--format", "json")
    assert status == 0 and api == tmp_path / "api.html"
    row = json.loads(out)[0]
    assert row["report"] == str(tmp_path / "cli.html") and row["bytes"] == api.stat().st_size
    assert api.read_bytes() == (tmp_path / "cli.html").read_bytes()
    manifest = json.loads((small_sweep / "manifest.json").read_text())
    assert manifest["sha256"] in api.read_text(encoding="utf-8")  # the page of this sweep


@pytest.mark.parametrize("kwargs, parameter, message", [
    ({"max_points": 5}, "max_points", "max_points 5: allowed: an integer >= 10"),
    ({"max_points": 20.5}, "max_points", "max_points 20.5: allowed: an integer >= 10"),
    ({"max_points": True}, "max_points", "max_points True: allowed: an integer >= 10"),
    ({"max_points": "50"}, "max_points", "max_points '50': allowed: an integer >= 10"),
    ({"max_schedules": -1}, "max_schedules", "max_schedules -1: allowed: an integer >= 0"),
    ({"output": 3}, "output", "output: got int; allowed: a path to a .html file"),
])
def test_write_report_names_the_keyword_at_fault_and_writes_nothing(small_sweep, tmp_path, kwargs, parameter,
                                                                     message):
    """Before (optim.report.write_report): max_points 20.5 drew 20 points, "50" raised a raw TypeError."""
    with pytest.raises(InputError) as info:
        optim.write_report(small_sweep, **{"output": tmp_path / "r.html", **kwargs})
    assert info.value.parameter == parameter and str(info.value) == message
    assert list(tmp_path.iterdir()) == []


def test_write_report_of_a_missing_folder_names_folder(tmp_path):
    with pytest.raises(InputError) as info:
        optim.write_report(tmp_path / "nowhere")
    assert info.value.parameter == "folder" and "no such folder" in str(info.value)
    assert not (tmp_path / "nowhere").exists()


def test_the_report_defaults_are_the_command_lines(cli):
    status, out, _ = cli("report", "--help")
    assert status == 0
    assert f"(default {optim.DEFAULTS['report_max_points']})" in " ".join(out.split())
    assert f"(default {optim.DEFAULTS['report_max_schedules']}; 0: none)" in " ".join(out.split())
    import inspect

    from optim import report

    defaults = inspect.signature(optim.write_report).parameters
    assert defaults["max_points"].default == report.MAX_POINTS == 2000
    assert defaults["max_schedules"].default == report.MAX_SCHEDULES == 500
