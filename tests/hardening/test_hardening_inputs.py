"""Hardening (issue 7, part 1): one systematic table of malformed inputs through the CLI.

Every case runs the real command line in-process and must give exit status 2, exactly one
line on stderr, no traceback, a message that names the place (file:line, option or spec
key) and says what is allowed, nothing on stdout, and no output file or folder left behind.
"""

import re
from pathlib import Path

import pytest

from optim import catalog

DRONES_TEXT = catalog.catalog_dir().joinpath("drones.csv").read_text(encoding="utf-8")
CELLS_TEXT = catalog.catalog_dir().joinpath("cells.csv").read_text(encoding="utf-8")
HEAD = "# catalog: drones\n# version: 1\n"
CELL_HEAD = "# catalog: cells\n# version: 1\n"
COLS = "drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,mass_kg,price_usd,source\n"
ROW1 = "1,Alpha,3000,11.1,20,50,1.0,300,test\n"
ROW2 = "2,Beta,2000,7.4,15,40,0.5,200,test\n"
CELL_COLS = "cell_id,length_mm,width_mm,power_per_100cm2_W,source\n"
CELL_ROW = "1,100,50,1.5,test\n"
# the header is line 3 of a small drone catalog, the first data row line 4
GOOD_DRONES = HEAD + COLS + ROW1 + ROW2
GOOD_CELLS = CELL_HEAD + CELL_COLS + CELL_ROW
SPEC = '[grid]\ndistance_km = [50]\n\n[model]\nobjective = "tjt"\n\n[catalogs]\ndrone_ids = [3, 6]\ncell_ids = [25]\n'

#: How a message says what is allowed, unless the case names its own wording in IMPLIED.
ALLOWED = re.compile(r"allowed|expected|required|must|needs|choose from|give at least|use (another|--)|save the catalog as",
                     re.IGNORECASE)
#: Cases whose message states the rule by naming what the value is not (a number, finite, ...).
IMPLIED = {
    "rank-text-distance": r"'ten' is not a number",
    "rank-nan-distance": r"'nan' is not finite",
    "rank-inf-budget": r"'inf' is not finite",
    "rank-unknown-option": r"see 'optim rank --help'",
    "design-resize-text": r"is not LO:HI \(two numbers, e\.g\. 0\.5:2\)",
    "simulate-bad-start": r"not an ISO-8601 date-time",
    "simulate-unknown-drone": r"no such drone id or model in the catalog",
    "simulate-no-speed": r"speed_kmh unknown \(Table 1 gap\): flight range unknown",
    "simulate-missing-irradiance": r"cannot read \(No such file or directory\)",
    "spec-missing-file": r"no such spec file",
    "spec-catalog-missing": r"catalog file .* not found",
    "spec-repeated-value": r"a value is repeated",
    "spec-unknown-ids": r"ids \[999\] not in the catalog",
    "sweep-out-is-file": r"exists and is not a folder",
}


def drones_case(body):
    """A rank run on a drone catalog with ``body``; the place is the catalog file."""
    return {"d.csv": body}, ["rank", "--drones", "{tmp}/d.csv", "--distance", "10"], None


def cells_case(body):
    return {"c.csv": body}, ["rank", "--cells", "{tmp}/c.csv", "--distance", "10"], None


def spec_case(body, extra=None):
    files = {"s.toml": body}
    files.update(extra or {})
    return files, ["sweep", "{tmp}/s.toml", "--out", "{tmp}/out", "--quiet"], "out"


def spec_catalog_case(body):
    """A sweep whose spec points at a malformed drone catalog: the catalog's line is named."""
    spec = '[grid]\ndistance_km = [10]\n[model]\nobjective = "tjt"\n[catalogs]\ndrones = "d.csv"\n'
    return spec_case(spec, {"d.csv": body})


def cli_case(*argv, out=None):
    return {}, list(argv), out


# (id, (files, argv, output name), place regex)
CASES = [
    # ---- drone catalogs -----------------------------------------------------------------
    ("drones-missing-column", drones_case(HEAD + COLS.replace("flight_time_min,", "") + "1,A,3000,11.1,50,1,300,t\n"),
     r"d\.csv:3: missing required column\(s\) flight_time_min"),
    ("drones-extra-column", drones_case(HEAD + COLS.replace("source", "source,colour") + ROW1.strip() + ",red\n"),
     r"d\.csv:3: unknown column 'colour'"),
    ("drones-extra-field-in-row", drones_case(HEAD + COLS + ROW1.strip() + ",surplus\n"),
     r"d\.csv:4: 10 fields, the header has 9"),
    ("drones-short-row", drones_case(HEAD + COLS + "1,Alpha,3000\n"), r"d\.csv:4: 3 fields, the header has 9"),
    ("drones-wrong-unit-speed", drones_case(HEAD + COLS.replace("speed_kmh", "speed_ms") + ROW1),
     r"d\.csv:3: unknown column 'speed_ms' \(did you mean 'speed_kmh'\?\)"),
    ("drones-wrong-unit-capacity", drones_case(HEAD + COLS.replace("battery_capacity_mAh", "battery_capacity_Ah") + ROW1),
     r"d\.csv:3: unknown column 'battery_capacity_Ah'"),
    ("drones-unitless-header", drones_case(HEAD + COLS.replace("flight_time_min", "flight_time") + ROW1),
     r"d\.csv:3: unknown column 'flight_time'"),
    ("drones-text-in-number", drones_case(HEAD + COLS + ROW1.replace("3000", "3000mAh")),
     r"d\.csv:4: column battery_capacity_mAh: '3000mAh' is not a number"),
    ("drones-decimal-comma", drones_case(HEAD + COLS + ROW1.replace("11.1", '"11,1"')),
     r"d\.csv:4: column battery_voltage_V: '11,1' is not a number"),
    ("drones-nan", drones_case(HEAD + COLS + ROW1.replace(",20,", ",nan,")),
     r"d\.csv:4: column flight_time_min: 'nan' is not finite"),
    ("drones-inf", drones_case(HEAD + COLS + ROW1.replace(",50,", ",inf,")),
     r"d\.csv:4: column speed_kmh: 'inf' is not finite"),
    ("drones-negative", drones_case(HEAD + COLS + ROW2 + ROW1.replace(",1.0,", ",-1.0,")),
     r"d\.csv:5: column mass_kg: -1\.0 is out of range"),
    ("drones-zero-capacity", drones_case(HEAD + COLS + ROW1.replace("3000", "0")),
     r"d\.csv:4: column battery_capacity_mAh: 0 is out of range"),
    ("drones-huge-value", drones_case(HEAD + COLS + ROW1.replace("3000", "1e300")),
     r"d\.csv:4: column battery_capacity_mAh: 1e300 is out of range"),
    ("drones-huge-overflow", drones_case(HEAD + COLS + ROW1.replace("3000", "9" * 400)),
     r"d\.csv:4: column battery_capacity_mAh: '9{10}.*' is not finite"),
    ("drones-fractional-id", drones_case(HEAD + COLS + ROW1.replace("1,Alpha", "1.5,Alpha")),
     r"d\.csv:4: column drone_id: '1\.5' is not an integer"),
    ("drones-id-overflow", drones_case(HEAD + COLS + ROW1.replace("1,Alpha", "1" + "0" * 30 + ",Alpha")),
     r"d\.csv:4: column drone_id: 1e\+?30 is out of range|d\.csv:4: column drone_id: 10{30} is out of range"),
    ("cells-id-overflow", cells_case(CELL_HEAD + CELL_COLS + "99999999999999999999,100,50,1.5,test\n"),
     r"c\.csv:4: column cell_id: 9{20} is out of range"),
    ("drones-duplicate-id", drones_case(HEAD + COLS + ROW1 + ROW1.replace("Alpha", "Gamma")),
     r"d\.csv:5: column drone_id: duplicate id 1 \(first on line 4\)"),
    ("drones-duplicate-column", drones_case(HEAD + COLS.replace("source", "source,model") + ROW1.strip() + ",X\n"),
     r"d\.csv:3: column 'model' appears twice"),
    ("drones-missing-required-value", drones_case(HEAD + COLS + ROW1.replace("Alpha", "")),
     r"d\.csv:4: column model: value missing"),
    ("drones-empty-file", drones_case(""), r"d\.csv: empty drones catalog"),
    ("drones-only-metadata", drones_case(HEAD), r"d\.csv: empty drones catalog"),
    ("drones-header-no-rows", drones_case(HEAD + COLS), r"d\.csv: the drones catalog has a header but no rows"),
    ("drones-bom-no-metadata", drones_case("\ufeff" + COLS + ROW1), r"d\.csv: metadata line '# catalog: \.\.\.' missing"),
    ("drones-semicolon-delimiter", drones_case(HEAD + COLS.replace(",", ";") + ROW1.replace(",", ";")),
     r"d\.csv:3: header is one column .*delimiter must be a comma"),
    ("drones-tab-delimiter", drones_case(HEAD + COLS.replace(",", "\t") + ROW1.replace(",", "\t")),
     r"d\.csv:3: header is one column"),
    ("drones-wrong-kind", drones_case(GOOD_CELLS), r"d\.csv: metadata says '# catalog: cells', expected 'drones'"),
    ("drones-not-utf8", drones_case(HEAD + COLS + ROW1.replace("Alpha", "Caf\udce9")),
     r"d\.csv: not UTF-8 text \(byte \d+\)"),
    ("drones-nul-bytes", drones_case(HEAD + COLS + ROW1.replace("Alpha", "Al\x00pha")), r"d\.csv: contains NUL bytes"),
    ("drones-unclosed-quote", drones_case(HEAD + COLS + ROW1 + '3,"Gamma,1,2,3,4,5,6,7,t\n'),
     r"d\.csv: malformed CSV"),
    ("drones-missing-file", cli_case("rank", "--drones", "{tmp}/nope.csv"), r"nope\.csv: no such drones catalog file"),
    ("drones-is-folder", cli_case("rank", "--drones", "{tmp}"), r": is a folder, expected a drones catalog CSV file"),
    # ---- cell catalogs ------------------------------------------------------------------
    ("cells-negative-length", cells_case(CELL_HEAD + CELL_COLS + CELL_ROW.replace("100", "-100")),
     r"c\.csv:4: column length_mm: -100 is out of range"),
    ("cells-power-too-high", cells_case(CELL_HEAD + CELL_COLS + CELL_ROW.replace("1.5", "5000")),
     r"c\.csv:4: column power_per_100cm2_W: 5000 is out of range"),
    ("cells-wrong-unit", cells_case(CELL_HEAD + CELL_COLS.replace("length_mm", "length_cm") + CELL_ROW),
     r"c\.csv:3: unknown column 'length_cm' \(did you mean 'length_mm'\?\)"),
    ("cells-duplicate-id", cells_case(CELL_HEAD + CELL_COLS + CELL_ROW + CELL_ROW),
     r"c\.csv:5: column cell_id: duplicate id 1"),
    ("cells-drone-catalog", cells_case(GOOD_DRONES), r"c\.csv: metadata says '# catalog: drones', expected 'cells'"),
    # ---- catalogs reached through a sweep spec (the catalog's line is named) --------------
    ("spec-catalog-nan", spec_catalog_case(HEAD + COLS + ROW1.replace(",300,", ",NaN,")),
     r"d\.csv:4: column price_usd: 'NaN' is not finite"),
    ("spec-catalog-missing", spec_case('[grid]\ndistance_km = [10]\n[catalogs]\ndrones = "gone.csv"\n'),
     r"s\.toml:4: \[catalogs\] drones: catalog file .*gone\.csv not found"),
    # ---- sweep specs --------------------------------------------------------------------
    ("spec-unknown-table", spec_case(SPEC + "[extras]\nx = 1\n"), r"s\.toml:10: \[extras\]: unknown table"),
    ("spec-unknown-key", spec_case(SPEC.replace('objective = "tjt"', 'objective = "tjt"\ncolour = "red"')),
     r"s\.toml:6: \[model\] colour: unknown key"),
    ("spec-misspelt-axis", spec_case(SPEC.replace("[grid]\n", "[grid]\ndistance_m = [1000]\n")),
     r"s\.toml:2: \[grid\] distance_m: unknown key"),
    ("spec-string-number", spec_case(SPEC.replace("[50]", '["50"]')),
     r"s\.toml:2: \[grid\] distance_km: got '50' \(str\); allowed: a number"),
    ("spec-scalar-grid", spec_case(SPEC.replace("[50]", "50")),
     r"s\.toml:2: \[grid\] distance_km: got 50; allowed: a list of numbers"),
    ("spec-bool-number", spec_case(SPEC.replace("[50]", "[true]")),
     r"s\.toml:2: \[grid\] distance_km: got True \(bool\); allowed: a number"),
    ("spec-empty-grid", spec_case(SPEC.replace("[50]", "[]")), r"s\.toml:2: \[grid\] distance_km: empty grid"),
    ("spec-nan", spec_case(SPEC.replace("[50]", "[nan]")), r"s\.toml:2: \[grid\] distance_km: got nan; allowed: a finite"),
    ("spec-inf", spec_case(SPEC.replace("[50]", "[50, inf]")), r"s\.toml:2: \[grid\] distance_km: got inf"),
    ("spec-negative", spec_case(SPEC.replace("[50]", "[50, -5]")),
     r"s\.toml:2: \[grid\] distance_km: got -5; allowed: a number > 0"),
    ("spec-zero-panel", spec_case(SPEC.replace("[grid]\n", "[grid]\npanel_area_cm2 = [0]\n")),
     r"s\.toml:2: \[grid\] panel_area_cm2: got 0"),
    ("spec-repeated-value", spec_case(SPEC.replace("[50]", "[50, 50.0]")),
     r"s\.toml:2: \[grid\] distance_km: a value is repeated"),
    ("spec-absurd-size", spec_case(SPEC.replace("[50]", repr(list(range(1, 201)))).replace(
        "[grid]\n", "[grid]\npayload_kg = " + repr([i / 100 for i in range(60)]) + "\n")),
     r"s\.toml:1: \[grid\]: 12000 scenarios .*allowed: at most 10000"),
    ("spec-missing-distance", spec_case('[grid]\npayload_kg = [0]\n'), r"s\.toml:1: \[grid\] distance_km: missing"),
    ("spec-bad-objective", spec_case(SPEC.replace('"tjt"', '"speed"')),
     r"s\.toml:5: \[model\] objective: got 'speed'; allowed: energy \| tjt \| cost"),
    ("spec-resize-reversed", spec_case(SPEC.replace('objective = "tjt"', 'objective = "tjt"\nresize = [2.0, 0.5]')),
     r"s\.toml:6: \[model\] resize: LO 2 > HI 0\.5"),
    ("spec-bad-exponent", spec_case(SPEC.replace('objective = "tjt"', 'objective = "tjt"\nexponent = 2')),
     r"s\.toml:6: \[model\] exponent: got 2; allowed: 1 \| 1\.5"),
    ("spec-float-max-hops", spec_case(SPEC.replace('objective = "tjt"', 'objective = "tjt"\nmax_hops = 2.5')),
     r"s\.toml:6: \[model\] max_hops: got 2\.5; allowed: an integer"),
    ("spec-reserve-one", spec_case(SPEC.replace('objective = "tjt"', 'objective = "tjt"\nreserve = 1')),
     r"s\.toml:6: \[model\] reserve: got 1; allowed: 0 <= reserve < 1"),
    ("spec-chunk-zero", spec_case(SPEC + "[run]\nchunk_size = 0\n"), r"s\.toml:11: \[run\] chunk_size: got 0; allowed: >= 1"),
    ("spec-chunk-huge", spec_case(SPEC + "[run]\nchunk_size = 99999999\n"),
     r"s\.toml:11: \[run\] chunk_size: got 99999999; allowed: at most 10000"),
    ("spec-unknown-ids", spec_case(SPEC.replace("[3, 6]", "[3, 999]")),
     r"s\.toml:8: \[catalogs\] drone_ids: ids \[999\] not in the catalog"),
    ("spec-table-as-value", spec_case('grid = 5\n'), r"s\.toml:1: \[grid\]: must be a table"),
    ("spec-bad-toml", spec_case("[grid\ndistance_km = [50]\n"), r"s\.toml: not valid TOML: .*line 1"),
    ("spec-missing-file", cli_case("sweep", "{tmp}/none.toml", "--out", "{tmp}/out", out="out"),
     r"none\.toml: no such spec file"),
    ("sweep-out-is-file", ({"s.toml": SPEC, "taken": "x"}, ["sweep", "{tmp}/s.toml", "--out", "{tmp}/taken"], "taken"),
     r"taken: exists and is not a folder"),
    ("sweep-out-not-empty", ({"s.toml": SPEC, "busy/notes.txt": "x"}, ["sweep", "{tmp}/s.toml", "--out", "{tmp}/busy"],
                             "busy"), r"busy: not empty and holds no sweep"),
    # ---- command-line options -----------------------------------------------------------
    ("rank-negative-distance", cli_case("rank", "--distance", "-5"), r"--distance: .*-5 is out of range: allowed > 0"),
    ("rank-text-distance", cli_case("rank", "--distance", "ten"), r"--distance: .*'ten' is not a number"),
    ("rank-nan-distance", cli_case("rank", "--distance", "nan"), r"--distance: .*'nan' is not finite"),
    ("rank-inf-budget", cli_case("rank", "--budget", "inf"), r"--budget: .*'inf' is not finite"),
    ("rank-unknown-cell", cli_case("rank", "--cell", "999"), r"--cell 999: no such cell; allowed: 1-25"),
    ("rank-bad-hops", cli_case("rank", "--hops", "round"), r"--hops: invalid choice: 'round'"),
    ("rank-unknown-option", cli_case("rank", "--colour", "red"), r"unrecognized arguments: --colour red"),
    ("battery-accel-above-g", cli_case("battery", "--accel", "12"), r"--accel: got 12 m/s\^2, allowed: < g"),
    ("battery-efficiency-above-one", cli_case("battery", "--dc-efficiency", "1.5"), r"--dc-efficiency: .*1\.5"),
    ("battery-low-height", cli_case("battery", "--height", "1"), r"--height: 1 m leaves no cruise phase"),
    ("design-resize-reversed", cli_case("design", "--resize-battery", "2:1"), r"--resize-battery"),
    ("design-resize-text", cli_case("design", "--resize-battery", "half"), r"--resize-battery"),
    ("design-bad-site", cli_case("design", "--sun", "clear-sky", "--site", "north", "--start", "2026-06-21T04:00"),
     r"--site"),
    ("simulate-bad-start", cli_case("simulate", "--drone", "3", "--cell", "25", "--distance", "10", "--sun", "clear-sky",
                                    "--site", "52,21", "--start", "yesterday", "--gantt", "{tmp}/g.png", out="g.png"),
     r"--start"),
    ("simulate-unknown-drone", cli_case("simulate", "--drone", "9999", "--cell", "25", "--distance", "10",
                                        "--gantt", "{tmp}/g.png", out="g.png"), r"--drone 9999: no such drone"),
    ("simulate-no-speed", cli_case("simulate", "--drone", "1", "--cell", "25", "--distance", "10",
                                   "--gantt", "{tmp}/g.png", out="g.png"), r"--drone 1: .* has no speed"),
    ("simulate-missing-irradiance", cli_case("simulate", "--drone", "3", "--cell", "25", "--distance", "10",
                                             "--irradiance-csv", "{tmp}/sun.csv", "--gantt", "{tmp}/g.png", out="g.png"),
     r"sun\.csv"),
    ("simulate-zero-airborne", cli_case("simulate", "--drone", "3", "--cell", "25", "--distance", "10", "--airborne", "0",
                                        "--gantt", "{tmp}/g.png", out="g.png"), r"--airborne"),
    ("study-unknown", cli_case("study", "no-such-study", "--out", "{tmp}/study", out="study"),
     r"study 'no-such-study': unknown; allowed:"),
    ("sweep-no-out", ({"s.toml": SPEC}, ["sweep", "{tmp}/s.toml"], None), r"--out"),
]


def _materialise(tmp_path, files, argv):
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        # surrogate escapes stand for raw bytes (a non-UTF-8 file)
        p.write_bytes(text.encode("utf-8", "surrogateescape"))
    return [a.replace("{tmp}", str(tmp_path)) for a in argv]


def _snapshot(path):
    if not path.exists():
        return None
    if path.is_file():
        return path.read_bytes()
    return sorted((str(p.relative_to(path)), p.read_bytes() if p.is_file() else None) for p in path.rglob("*"))


def test_table_is_large_enough():
    assert len(CASES) >= 40
    assert len({c[0] for c in CASES}) == len(CASES)
    assert set(IMPLIED) <= {c[0] for c in CASES}


@pytest.mark.parametrize("case_id,setup,place", CASES, ids=[c[0] for c in CASES])
def test_bad_input(case_id, setup, place, tmp_path, cli):
    files, argv, out_name = setup
    argv = _materialise(tmp_path, files, argv)
    out_path = tmp_path / out_name if out_name else None
    before = _snapshot(out_path) if out_path else None
    catalog._cached.cache_clear()
    status, out, err = cli(*argv)
    assert status == 2, (status, out, err)
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    message = lines[0]
    # every usage error, an unknown option included, is reported by the sub-command
    assert message.startswith(f"optim {argv[0]}: error: "), message
    assert re.search(place, message), f"place {place!r} not in {message!r}"
    rule = re.compile(IMPLIED[case_id]) if case_id in IMPLIED else ALLOWED
    assert rule.search(message), f"{rule.pattern!r} (what is allowed) not in {message!r}"
    assert out == ""
    if out_path is not None:
        assert _snapshot(out_path) == before, f"{out_path} changed"
    # nothing else appeared beside the inputs either (no stray temporary or output file)
    made = {str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file()}
    assert made == set(files), made


def test_bom_catalog_loads_identically(tmp_path):
    """A UTF-8 byte-order mark (Excel's "CSV UTF-8") is accepted on purpose: same frame as without."""
    plain = tmp_path / "plain.csv"
    bom = tmp_path / "bom.csv"
    plain.write_text(DRONES_TEXT, encoding="utf-8")
    bom.write_bytes(b"\xef\xbb\xbf" + DRONES_TEXT.encode("utf-8"))
    a, b = catalog.load_drones(plain), catalog.load_drones(bom)
    assert a.drop(columns=[]).equals(b)
    assert a.attrs["catalog"]["version"] == b.attrs["catalog"]["version"]
    plain_c, bom_c = tmp_path / "pc.csv", tmp_path / "bc.csv"
    plain_c.write_text(CELLS_TEXT, encoding="utf-8")
    bom_c.write_bytes(b"\xef\xbb\xbf" + CELLS_TEXT.encode("utf-8"))
    assert catalog.load_cells(plain_c).equals(catalog.load_cells(bom_c))


def test_bom_catalog_same_ranking(tmp_path, cli):
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + DRONES_TEXT.encode("utf-8"))
    s1, o1, _ = cli("rank", "--format", "csv")
    s2, o2, _ = cli("rank", "--format", "csv", "--drones", bom)
    # the same ranking; only the metadata column naming the drone catalog differs (bundled vs the file)
    assert s1 == s2 == 0 and o1
    assert o1.replace(",bundled,bundled,", f",{bom},bundled,") == o2


def test_good_inputs_of_the_table_pass(tmp_path, cli):
    """The base inputs the cases corrupt are themselves valid: each case fails for its defect."""
    (tmp_path / "d.csv").write_text(GOOD_DRONES, encoding="utf-8")
    (tmp_path / "c.csv").write_text(GOOD_CELLS, encoding="utf-8")
    (tmp_path / "s.toml").write_text(SPEC, encoding="utf-8")
    assert cli("rank", "--drones", tmp_path / "d.csv", "--distance", "10")[0] == 0
    assert cli("rank", "--cells", tmp_path / "c.csv", "--distance", "10")[0] == 0
    from optim import sweep

    assert sweep.load_spec(tmp_path / "s.toml").n_scenarios == 1


def test_edited_catalog_is_read_again(tmp_path):
    """The per-process catalog cache is keyed on the file's content: an edited file is never stale."""
    path = tmp_path / "d.csv"
    path.write_text(GOOD_DRONES, encoding="utf-8")
    assert catalog.drones(path)["battery_capacity_mAh"].tolist() == [3000.0, 2000.0]
    path.write_text(GOOD_DRONES.replace("3000", "9000"), encoding="utf-8")
    assert catalog.drones(path)["battery_capacity_mAh"].tolist() == [9000.0, 2000.0]
    path.write_text(GOOD_DRONES.replace("3000", "-1"), encoding="utf-8")
    with pytest.raises(catalog.InputError, match=r"d\.csv:4: column battery_capacity_mAh: -1 is out of range"):
        catalog.drones(path)
    path.unlink()
    with pytest.raises(catalog.InputError, match="no such drones catalog file"):
        catalog.drones(path)
