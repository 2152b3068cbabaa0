"""optim query: read-only SQL over a sweep's outputs, checked against pandas on the same files."""

import hashlib
import json

import pandas as pd
import pytest

from optim import sweep
from optim.errors import InputError
from optim.query import run_query

#: The README's three questions ("Reports and queries").
CHEAPEST_UNDER_48H = """
SELECT distance_km, payload_kg, drone, design_id, hops, tjt_h, cost_usd
FROM (SELECT *, row_number() OVER (PARTITION BY distance_km, payload_kg
                                   ORDER BY cost_usd, tjt_h, design_id) AS k
      FROM designs WHERE feasible AND tjt_h <= 48 AND cost_usd IS NOT NULL)
WHERE k = 1 ORDER BY distance_km, payload_kg"""
DRONES_ON_FRONTS = """
SELECT drone, count(DISTINCT scenario_id) AS scenarios, count(*) AS front_rows
FROM pareto WHERE front = 'tjt-cost' GROUP BY drone ORDER BY scenarios DESC, drone"""
NOTHING_FEASIBLE = """
SELECT scenario_id, distance_km, payload_kg, max_tjt_h, n_designs,
       coalesce(not_evaluated, reason, statuses) AS why
FROM scenarios WHERE n_feasible = 0 ORDER BY scenario_id"""


@pytest.fixture(scope="module")
def mixed_sweep(tmp_path_factory):
    """A sweep where a 1 h limit leaves two scenarios with no feasible design."""
    folder = tmp_path_factory.mktemp("mixed")
    spec = folder / "mixed.toml"
    spec.write_text('[grid]\ndistance_km = [50]\npayload_kg = [0, 0.2]\nmax_tjt_h = [300, 1]\n'
                    '[model]\nobjective = "tjt"\npanel_model = "paper"\n[catalogs]\ndrone_ids = [3, 6, 24]\ncell_ids = [25]\n')
    out = folder / "out"
    sweep.run_sweep(sweep.load_spec(spec), out, progress=False, figures=False)
    return out


def test_cheapest_design_per_distance_under_48_h(small_sweep):
    got = run_query(small_sweep, CHEAPEST_UNDER_48H)
    d = pd.read_parquet(small_sweep / "designs.parquet")
    d = d[d["feasible"] & (d["tjt_h"] <= 48) & d["cost_usd"].notna()]
    want = (d.sort_values(["cost_usd", "tjt_h", "design_id"]).groupby(["distance_km", "payload_kg"]).head(1)
            .sort_values(["distance_km", "payload_kg"]))
    assert len(got) == len(want) > 0
    assert got["design_id"].tolist() == want["design_id"].tolist()
    assert got["cost_usd"].tolist() == want["cost_usd"].tolist()
    assert (got["tjt_h"] <= 48).all()


def test_how_often_each_drone_is_on_a_front(small_sweep):
    got = run_query(small_sweep, DRONES_ON_FRONTS)
    p = pd.read_csv(small_sweep / "pareto.csv")
    p = p[p["front"] == "tjt-cost"]
    want = p.groupby("drone")["scenario_id"].nunique()
    assert dict(zip(got["drone"], got["scenarios"])) == want.to_dict()
    assert got["front_rows"].sum() == len(p)


def test_scenarios_where_nothing_is_feasible_and_why(mixed_sweep):
    """A 1 h limit leaves two scenarios with no feasible design; `why` is their designs' reason."""
    got = run_query(mixed_sweep, NOTHING_FEASIBLE)
    designs = pd.read_parquet(mixed_sweep / "designs.parquet")
    per = designs.groupby("scenario_id")["feasible"].any()
    assert got["scenario_id"].tolist() == sorted(per.index[~per]) and len(got) == 2
    assert (got["max_tjt_h"] == 1).all()
    for row in got.itertuples():
        rows = designs[designs["scenario_id"] == row.scenario_id]
        assert row.n_designs == len(rows)
        assert row.why == rows["reason"].value_counts().index[0]  # the most common reason
        assert "max_tjt" in row.why
    assert run_query(mixed_sweep, "SELECT count(*) AS n FROM scenarios WHERE n_feasible > 0")["n"][0] == 2


def _digest(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("sql", [
    "COPY (SELECT 1) TO '{dir}/new.csv'",
    "COPY pareto TO '{dir}/pareto.csv' (USE_TMP_FILE false)",
    "COPY designs TO '{dir}/designs.parquet' (FORMAT parquet)",
    "ATTACH '{dir}/new.db' AS x",
    "INSTALL httpfs",
    "LOAD httpfs",
    "EXPORT DATABASE '{dir}/export'",
    "CREATE TABLE t AS SELECT 1",
    "SET enable_external_access = true",
    "SELECT 1; COPY (SELECT 1) TO '{dir}/new.csv'",
    "SELECT * FROM read_csv('/etc/hostname')",
    "SELECT * FROM read_text('{dir}/manifest.json')",
    "SELECT * FROM read_parquet('{dir}/chunks/*.parquet')",
])
def test_read_only(small_sweep, sql):
    before = _digest(small_sweep)
    with pytest.raises(InputError) as err:
        run_query(small_sweep, sql.format(dir=small_sweep))
    assert "\n" not in str(err.value) and str(err.value).startswith("sql: ") and err.value.parameter == "sql"
    assert _digest(small_sweep) == before


def test_cli_formats_and_bad_sql(cli, small_sweep):
    sql = "SELECT front, count(*) AS n FROM pareto GROUP BY front ORDER BY front"
    manifest = json.loads((small_sweep / "manifest.json").read_text())
    status, out, _ = cli("query", small_sweep, sql, "--format", "json")
    assert status == 0
    assert {r["front"]: r["n"] for r in json.loads(out)} == manifest["counts"]["pareto_rows"]
    status, out, _ = cli("query", small_sweep, sql, "--format", "csv")
    assert status == 0 and out.splitlines()[0] == "front,n"
    status, out, _ = cli("query", small_sweep, sql)
    assert status == 0 and "tjt-cost-energy" in out
    for bad in ("SELEC 1", "SELECT nope FROM pareto", "SELECT * FROM missing_table", ""):
        status, out, err = cli("query", small_sweep, bad)
        assert status == 2 and out == "" and err.count("\n") == 1 and err.startswith("optim query: error: SQL:")
    status, _, err = cli("query", small_sweep / "nowhere", "SELECT 1")
    assert status == 2 and "nowhere" in err


def test_pareto_columns_have_the_types_of_designs(small_sweep):
    """pareto.csv is text: its view must not guess a type from the values (a column empty in every row,
    budget_usd without a budget, was VARCHAR and `budget_usd < 5000` a binder error)."""
    types = {}
    for table in ("designs", "pareto"):
        got = run_query(small_sweep, f"DESCRIBE {table}")
        types[table] = dict(zip(got["column_name"], got["column_type"]))
    shared = set(types["designs"]) & set(types["pareto"])
    assert {"budget_usd", "mass_margin_kg", "cost_usd", "distance_km", "reason"} <= shared
    assert {c: types["pareto"][c] for c in shared} == {c: types["designs"][c] for c in shared}
    assert types["pareto"]["front"] == "VARCHAR" and types["pareto"]["ties"] == "BIGINT"
    got = run_query(small_sweep, "SELECT count(*) AS n FROM pareto WHERE budget_usd IS NULL OR budget_usd < 5000")
    assert got["n"][0] == len(pd.read_csv(small_sweep / "pareto.csv"))
    # text is '' where empty, as in designs (a number NULL): the same WHERE selects the same rows in both
    got = run_query(small_sweep, "SELECT count(*) FILTER (WHERE reason = '') AS empty, count(*) FILTER (WHERE "
                                 "tied_design_ids IS NULL) AS null_ids, count(*) FILTER (WHERE budget_usd IS NULL) AS "
                                 "null_budget, count(*) AS n FROM pareto")
    assert got["empty"][0] == got["null_budget"][0] == got["n"][0] > 0 and got["null_ids"][0] == 0


def test_chain_pareto_columns_have_the_types_of_the_chain_front(tmp_path):
    spec = tmp_path / "chain.toml"
    spec.write_text('[grid]\ndistance_km = [50]\npayload_kg = [0]\n[catalogs]\ndrone_ids = [3, 6, 24]\n'
                    'cell_ids = [25]\n[run]\nkernel = "chain"\n')
    out = tmp_path / "out"
    sweep.run_sweep(sweep.load_spec(spec), out, progress=False, figures=False)
    got = run_query(out, "DESCRIBE pareto")
    types = dict(zip(got["column_name"], got["column_type"]))
    assert types["cost_usd"] == types["max_tjt_h"] == types["budget_usd"] == types["distance_km"] == "DOUBLE"
    assert types["hops"] == types["drone_id"] == "BIGINT" and types["design_id"] == "VARCHAR"


def test_every_duckdb_type_prints_in_every_format(cli, small_sweep):
    """A list, struct, date, decimal or interval column made --format json a TypeError traceback."""
    sql = ("SELECT [1, 2] AS l, {'a': 1.5} AS s, DATE '2020-01-02' AS d, TIMESTAMP '2020-01-02 03:04:05' AS t, "
           "1.25::DECIMAL(5, 2) AS m, INTERVAL 90 MINUTE AS i, NULL::DATE AS nd, 'x'::BLOB AS b, "
           "['a', NULL] AS sl")
    for fmt in ("table", "csv", "json"):
        status, out, err = cli("query", small_sweep, sql, "--format", fmt)
        assert status == 0 and err == "" and out, (fmt, err)
    row = json.loads(cli("query", small_sweep, sql, "--format", "json")[1])[0]
    assert row["l"] == [1, 2] and row["s"] == {"a": 1.5} and row["m"] == 1.25 and row["nd"] is None
    assert row["d"].startswith("2020-01-02") and row["t"].startswith("2020-01-02T03:04:05")
    assert row["sl"] == ["a", None] and isinstance(row["i"], str) and isinstance(row["b"], str)


def test_columns_named_alike_are_renamed_with_a_warning(cli, small_sweep):
    """`SELECT 1 AS a, 2 AS a` printed columns a and a_1 without a word."""
    frame = run_query(small_sweep, "SELECT 1 AS a, 2 AS a, 3 AS b, 4 AS a")
    assert list(frame.columns) == ["a", "a_1", "b", "a_2"]
    assert frame.attrs["warnings"] == ["2 result columns named like an earlier one, renamed: a -> a_1, a -> a_2 "
                                       "(give each its own name with AS)"]
    for fmt in ("table", "csv", "json"):
        status, out, err = cli("query", small_sweep, "SELECT 1 AS a, 2 AS a", "--format", fmt)
        assert status == 0 and "a_1" in out
        assert err == "optim query: warning: 1 result column named like an earlier one, renamed: a -> a_1 " \
                      "(give each its own name with AS)\n"
    assert run_query(small_sweep, "SELECT 1 AS a, 2 AS b").attrs["warnings"] == []


def test_nested_values_print_as_json_in_csv_and_table(cli, small_sweep):
    """A list column printed as numpy text in CSV ([1 2 3], a nested one as [array([1, 2], dtype=int32) ...])."""
    import csv
    import io

    sql = ("SELECT [1, 2, 3] AS l, [[1, 2], [3]] AS ll, {'a': 1.5, 'b': 'x,y'} AS s, ['a', NULL] AS sl, "
           "[1.5, NULL] AS fl, NULL::INT[] AS nl, 'a,b' AS txt")
    want = {"l": [1, 2, 3], "ll": [[1, 2], [3]], "s": {"a": 1.5, "b": "x,y"}, "sl": ["a", None], "fl": [1.5, None]}
    status, out, err = cli("query", small_sweep, sql, "--format", "csv")
    assert status == 0 and err == ""
    row = next(csv.DictReader(io.StringIO(out)))
    assert {k: json.loads(row[k]) for k in want} == want
    assert row["nl"] == "" and row["txt"] == "a,b"
    status, out, _ = cli("query", small_sweep, sql)
    assert status == 0 and "[[1, 2], [3]]" in out and '{"a": 1.5, "b": "x,y"}' in out and "array(" not in out


@pytest.mark.parametrize("sql, named", [
    ("SELECT sum(drone) FROM designs", "type casts. (line 1, column 8)"),  # ended '... Candidate functions:'
    ("SELECT nope FROM pareto", 'Candidate bindings: "'),
    ("SELEC 1", 'syntax error at or near "SELEC" (line 1, column 1)'),  # ended 'LINE 1: SELEC 1', no place
    ("SELECT 1,\n  2 +\n  FROM designs", "(line 3, column 3)"),
    ("SELECT CAST('x' AS INT)", "Could not convert string 'x' to INT32 (line 1, column 8)"),
    ("SELECT strptime('x', '%Y')", 'format specifier "%Y"'),  # ended with the echo 'x ^'
])
def test_duckdb_errors_are_one_line_that_ends_a_sentence(cli, small_sweep, sql, named):
    status, out, err = cli("query", small_sweep, sql)
    assert status == 2 and out == "" and err.count("\n") == 1 and err.startswith("optim query: error: SQL: ")
    line = err.rstrip("\n")
    assert named in line, line
    assert not line.endswith(":") and "LINE 1:" not in line and "^" not in line, line


def test_a_null_prints_as_a_dash_in_every_column_of_the_table(cli, small_sweep):
    """A NULL printed as 'None' (text), '<NA>' (integer, boolean) and '-' (float) side by side; a text 'None' is
    kept, and CSV keeps an empty field."""
    sql = ("SELECT NULL::VARCHAR AS v, NULL::BIGINT AS i, NULL::BOOLEAN AS b, NULL::DOUBLE AS d, 'None' AS s "
           "UNION ALL SELECT 'x', 7, true, 1.5, 'y'")
    status, out, err = cli("query", small_sweep, sql)
    assert status == 0 and err == ""
    rows = [line.split() for line in out.splitlines()]
    assert rows[0] == ["v", "i", "b", "d", "s"] and sorted(rows[1:]) == [["-", "-", "-", "-", "None"],
                                                                        ["x", "7", "True", "1.5", "y"]]
    status, out, _ = cli("query", small_sweep, sql, "--format", "csv")
    assert sorted(out.splitlines()[1:]) == [",,,,None", "x,7,True,1.5,y"]
