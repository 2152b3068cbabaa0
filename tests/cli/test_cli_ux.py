"""The command line as a careful user expects it, through the real ``optim`` entry point.

1. every table says what it assumed (and CSV/JSON carry the same facts as ``assumed_*`` columns);
2. what cannot be meant is refused (non-ISO dates, zone-less times, missing output folders,
   repeated options, mistyped options and drone names), likely unit slips are warned about;
3. what matters is shown (skipped drones summarised, feasible-only ranks, 120 columns, best design
   per drone, your own catalog next to the bundled one, CSV from every command).
"""

import csv
import io
import json
import math
from pathlib import Path

import pandas as pd
import pytest

FINLAND = ["--distance", "42", "--payload", "0.15"]
SITE = "66.5,25.7"

OWN_DRONES = (
    "drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,mass_kg,price_usd,source\n"
    "101,Lapland Relay L1,5000,14.8,38,54,1.2,900,own measurements\n"
)


def table_lines(out):
    """The table's column line and rows (without the header and the summary lines under it) [-]."""
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.lstrip().startswith("rank"))
    width = len(lines[start])
    return [line for line in lines[start:] if len(line) == width]


# ---- 1. say what was assumed ------------------------------------------------------------------

@pytest.mark.parametrize("argv", [
    ["rank", *FINLAND],
    ["design", *FINLAND, "--top", "3"],
    ["select", *FINLAND],
    ["simulate", "--drone", "24", "--cell", "25", "--distance", "42"],
])
def test_every_table_names_its_models(cli, argv):
    status, out, err = cli(*argv)
    assert status == 0, err
    head = " ".join(out.split("Assumed:", 1)[1].split("\n  "))  # the (wrapped) assumptions line
    for fact in ("sun: constant 1000 W/m2", "payload shortens the speed", "hops = ceil(D / hop) (Eq. 2",
                 "radio: none", "battery: stock", "panel: flat", "catalogs: drones bundled"):
        assert fact in head, (fact, head)


def test_the_header_follows_the_flags(cli):
    status, out, _ = cli("rank", *FINLAND, "--hops", "paper", "--payload-model", "time", "--radio", "default")
    assert status == 0
    head = " ".join(out.split("Assumed:", 1)[1].split("\n  "))
    assert "floor(D / s) + 1 (Table 3" in head and "payload shortens the flight time" in head
    assert "XBee-PRO 900HP (default) link budget, ground relays" in head


def test_unbounded_hops_get_a_note_pointing_to_radio(cli):
    """The default assumes two landed drones one flight range apart hear each other: said under the table."""
    _, out, _ = cli("rank", *FINLAND)
    assert "Note: hops are bounded by the flight range only" in out and "--radio default" in out
    _, bounded, _ = cli("rank", *FINLAND, "--radio", "default")
    assert "Note: hops are bounded" not in bounded


def test_radio_bound_hops_rederived(cli):
    """With the bundled radio every hop is at most its link-budget range: hops = ceil(D / min(range, radio))."""
    from optim.model import radio

    reach_km = radio.radio_range_for("default", "ground", 0.3, 100.0) / 1e3
    status, out, _ = cli("rank", *FINLAND, "--radio", "default", "--format", "json")
    rows = [r for r in json.loads(out) if r["status"] != "skipped"]
    assert rows and status == 0
    for r in rows:
        hop = min(r["flight_range_km"], reach_km)
        assert r["hops"] == math.ceil(42.0 / hop - 1e-9), r
        assert r["assumed_radio_bound"] == "link-budget"
        assert r["assumed_radio_range_km"] == pytest.approx(reach_km, rel=1e-9)


@pytest.mark.parametrize("argv", [["rank", *FINLAND], ["design", *FINLAND, "--top", "2"], ["select", *FINLAND],
                                  ["simulate", "--drone", "24", "--cell", "25", "--distance", "42"]])
def test_csv_and_json_carry_the_same_facts(cli, argv):
    _, as_csv, _ = cli(*argv, "--format", "csv")
    _, as_json, _ = cli(*argv, "--format", "json")
    first_csv = next(csv.DictReader(io.StringIO(as_csv)))
    doc = json.loads(as_json)
    facts = doc["meta"] if isinstance(doc, dict) and "meta" in doc else doc[0] if isinstance(doc, list) else None
    if isinstance(doc, list):
        facts = {k[len("assumed_"):]: v for k, v in doc[0].items() if k.startswith("assumed_")}
    assert first_csv["assumed_sun"] == facts["sun"] == "constant"
    assert first_csv["assumed_hops_rule"] == facts["hops_rule"] == "ceil"
    assert first_csv["assumed_payload_model"] == facts["payload_model"] == "speed"
    assert first_csv["assumed_radio_bound"] == facts["radio_bound"] == "none"
    assert not as_csv.startswith(("Assumed", "#")) and "Note:" not in as_csv + as_json  # no prose on stdout


# ---- 2. refuse what cannot be meant -------------------------------------------------------------

CLEAR = ["simulate", "--drone", "24", "--cell", "25", "--distance", "42", "--sun", "clear-sky", "--site", SITE]


@pytest.mark.parametrize("start, needle", [
    ("09/10/2025", "not an ISO-8601 date-time"),
    ("2025-09-21T06:00", "has no time zone"),
    ("2025-09-21", "has no time zone"),
    ("sunrise:21.09.2025", "sunrise:YYYY-MM-DD"),
    ("sunrise:2025-12-21", "polar night"),
])
def test_start_must_be_meant(cli, start, needle):
    argv = [*CLEAR[:-1], "69.65,18.96"] if "polar" in needle else CLEAR  # Tromso: no sunrise at midwinter
    status, out, err = cli(*argv, "--start", start)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("optim simulate: error: --start") and needle in err, err


def test_zoned_start_is_the_same_instant_in_any_zone(cli):
    _, a, _ = cli(*CLEAR, "--start", "2025-09-22T07:00+03:00", "--format", "json")
    _, b, _ = cli(*CLEAR, "--start", "2025-09-22T04:00Z", "--format", "json")
    assert json.loads(a)["makespan_h"] == json.loads(b)["makespan_h"]
    assert json.loads(a)["start"] == "2025-09-22T04:00:00+00:00"


@pytest.mark.parametrize("kind", ["sunrise", "dawn"])
def test_sun_event_agrees_with_pvlib_spa_rise_time(kind):
    """Second solver: pvlib's SPA sunrise (-0.8333 deg); civil dawn is the -6 deg crossing of the same SPA."""
    import pvlib

    from optim.solar_io import sun_event

    lat, lon = 66.5, 25.7
    ours = sun_event((lat, lon, 0.0), "2025-09-22", kind)
    if kind == "sunrise":
        day = pd.DatetimeIndex([pd.Timestamp("2025-09-22", tz="UTC")])
        spa = pvlib.solarposition.sun_rise_set_transit_spa(day, lat, lon)["sunrise"].iloc[0]
        assert abs((ours - spa).total_seconds()) < 90  # one-minute grid + SPA's own refraction/altitude handling
    else:
        at = pvlib.solarposition.get_solarposition(pd.DatetimeIndex([ours]), lat, lon)["elevation"].iloc[0]
        assert at == pytest.approx(-6.0, abs=0.05)  # 0.05 deg: about 20 s of the sun's climb here
        assert ours < sun_event((lat, lon, 0.0), "2025-09-22", "sunrise")


def test_start_sunrise_through_the_command_line(cli):
    from optim.solar_io import sun_event

    status, out, err = cli(*CLEAR, "--start", "sunrise:2025-09-22", "--format", "json")
    assert status == 0, err
    doc = json.loads(out)
    assert pd.Timestamp(doc["start"]) == sun_event((66.5, 25.7, 0.0), "2025-09-22", "sunrise")
    status, out, _ = cli(*CLEAR, "--start", "sunrise:2025-09-22")
    assert "(sunrise at the site)" in " ".join(out.split("\n  "))


def test_sunrise_needs_a_site(cli):
    status, _, err = cli("design", "--sun", "clear-sky", "--start", "sunrise")
    assert status == 2 and err.startswith("optim design: error: --start: 'sunrise' needs --site"), err


def test_output_folder_must_exist(cli, tmp_path):
    target = tmp_path / "missing" / "g.png"
    status, out, err = cli("simulate", "--drone", "24", "--cell", "25", "--distance", "42", "--gantt", target)
    assert status == 2 and out == "" and err.startswith("optim simulate: error: --gantt")
    assert "does not exist" in err and not (tmp_path / "missing").exists()


@pytest.mark.parametrize("argv, line", [
    (["rank", "--drones", "a.csv", "--drones", "b.csv"], "optim rank: error: --drones given twice"),
    (["design", "--distance", "4", "--distance=5"], "optim design: error: --distance given twice"),
    (["rank", "--distnace", "42"], "optim rank: error: unrecognized arguments: --distnace 42 "
                                   "(--distnace: did you mean --distance?)"),
    (["simulate", "--drone", "Yuneec Mantis", "--cell", "25", "--distance", "5"],
     "optim simulate: error: --drone Yuneec Mantis: no such drone id or model in the catalog; closest: "
     "'Yuneec Mantis Q'"),
])
def test_options_must_be_meant(cli, argv, line):
    status, out, err = cli(*argv)
    assert status == 2 and out == "" and err.count("\n") == 1 and err.startswith(line), err


def test_likely_unit_slips_warn_and_still_answer(cli):
    status, out, err = cli("rank", "--distance", "0.5", "--payload", "150")
    assert status == 0 and "Assumed:" in out
    assert "optim rank: warning: payload 150 kg is above the own mass" in err
    assert "optim rank: warning: distance 0.5 km is below one hop" in err
    status, out, err = cli("simulate", "--drone", "24", "--cell", "25", "--distance", "42")
    assert status == 0 and err == ""


# ---- 3. show what matters -----------------------------------------------------------------------

def test_rank_summarises_skipped_drones_and_fits_120_columns(cli):
    status, out, _ = cli("rank", *FINLAND)
    assert status == 0
    assert all(len(line) <= 120 for line in out.splitlines()), max(map(len, out.splitlines()))
    skipped_line = [line for line in out.splitlines() if "drones skipped" in line]
    assert len(skipped_line) == 1 and "--all lists them" in skipped_line[0]
    _, as_json, _ = cli("rank", *FINLAND, "--format", "json")
    n_skipped = sum(r["status"] == "skipped" for r in json.loads(as_json))
    assert skipped_line[0].startswith(f"{n_skipped} drones skipped")
    assert "skipped" not in "\n".join(table_lines(out))
    _, everything, _ = cli("rank", *FINLAND, "--all")
    assert sum("no speed in the catalog" in line for line in table_lines(everything)) > 0
    _, wide, _ = cli("rank", *FINLAND, "--wide")
    assert "flight_time_min" in wide and "flight_time_min" not in out


def test_infeasible_drones_get_no_rank(cli):
    status, out, _ = cli("rank", *FINLAND, "--max-tjt", "24")
    rows = table_lines(out)[1:]
    ranked = [r for r in rows if r.split()[0].isdigit()]
    unranked = [r for r in rows if r.split()[0] == "-"]
    assert [int(r.split()[0]) for r in ranked] == list(range(1, len(ranked) + 1))
    assert unranked and all("TJT above --max-tjt" in r for r in unranked)
    _, as_json, _ = cli("rank", *FINLAND, "--max-tjt", "24", "--format", "json")
    rows = json.loads(as_json)
    feasible = [r for r in rows if r["feasible"]]
    assert len(ranked) == len(feasible) and [r["rank"] for r in feasible] == list(range(1, len(feasible) + 1))
    assert all(r["rank"] is None for r in rows if not r["feasible"])  # JSON says the same as the table


def test_design_per_drone_and_counts_independent_of_the_objective(cli):
    _, out, _ = cli("design", *FINLAND, "--per", "drone", "--format", "json")
    rows = json.loads(out)
    assert len({r["drone"] for r in rows}) == len(rows) > 1
    _, every, _ = cli("design", *FINLAND, "--format", "json")
    assert len({r["drone"] for r in json.loads(every)}) < len(json.loads(every))  # the default: one drone, 10 cells
    heads = {}
    for objective in ("tjt", "cost", "energy"):
        status, text, err = cli("design", *FINLAND, "--objective", objective, "--max-hops", "60")
        assert status == 0, err
        heads[objective] = " ".join(text.split("Assumed:")[0].split("\n  "))  # the (wrapped) title
    counts = {o: h.split("(")[1].split(" designs evaluated")[0] for o, h in heads.items()}
    assert len(set(counts.values())) == 1, heads
    assert "without a price left out: --objective cost" in heads["cost"]


def test_own_drones_next_to_the_bundled_ones(cli, tmp_path):
    own = tmp_path / "own.csv"
    own.write_text(OWN_DRONES)  # no '# catalog' / '# version' lines: optional for an added catalog
    status, out, err = cli("rank", *FINLAND, "--add-drones", own, "--format", "json")
    assert status == 0, err
    rows = json.loads(out)
    mine = [r for r in rows if r["drone"] == "Lapland Relay L1"]
    assert len(mine) == 1 and len(rows) == 55  # 54 bundled + 1
    # independent re-derivation of its flight range with the payload: s = v t_f (1 - p / (m + p)) ([1] Table 6)
    assert mine[0]["range_km"] == pytest.approx(54 * 38 / 60 * (1.2 / 1.35), rel=1e-9)
    assert mine[0]["assumed_drones_catalog"] == f"bundled + {own}"
    clash = tmp_path / "clash.csv"
    clash.write_text(OWN_DRONES.replace("101,Lapland", "24,Lapland"))
    status, _, err = cli("rank", "--add-drones", clash)
    assert status == 2 and "drone_id 24 ('Lapland Relay L1') is already in the catalog" in err


def test_catalog_show_path_validate(cli, tmp_path):
    status, out, _ = cli("catalog", "path")
    paths = out.split()
    assert status == 0 and [p.rsplit("/", 1)[-1] for p in paths] == ["drones.csv", "cells.csv"]
    _, shown, _ = cli("catalog", "show", "drones", "--format", "csv")
    assert shown == Path(paths[0]).read_text(encoding="utf-8-sig")  # the file itself, to copy
    own = tmp_path / "own.csv"
    own.write_text(OWN_DRONES)
    status, out, _ = cli("catalog", "validate", own, "--added")
    assert status == 0 and "1 new rows, 55 drones" in out
    status, _, err = cli("catalog", "validate", own)  # as a whole catalog it must say what it is
    assert status == 2 and "metadata line '# catalog: ...' missing" in err


def test_catalog_validate_of_a_file_not_utf8_is_one_line(cli, tmp_path):
    """Without --kind the kind was read from the file first: a UnicodeDecodeError traceback."""
    path = tmp_path / "latin1.csv"
    path.write_bytes("# catalog: drones\n# version: 1\ndrone_id,model\n1,Sécurité\n".encode("latin-1"))
    for argv in (("validate", path), ("validate", path, "--kind", "drones"), ("show", "drones", "--file", path)):
        status, _, err = cli("catalog", *argv)
        assert status == 2 and err.count("\n") == 1 and "not UTF-8" in err and str(path) in err, err


@pytest.mark.parametrize("kind, text", [
    ("drones", None), ("cells", None),
    # text the loader keeps as text (a model 'NA', a source 'n/a') was shown as null / '-'
    ("drones", "# catalog: drones\n# version: 1\ndrone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,"
               "speed_kmh,source\n1,NA,300,3.70,8,,n/a\n2,null,300,3.7,8,12.5,\"x, y\"\n"),
])
def test_catalog_show_json_and_table_round_trip(cli, tmp_path, kind, text):
    from optim import catalog

    path = catalog.catalog_dir() / f"{kind}.csv"
    if text is not None:
        path = tmp_path / "own.csv"
        path.write_text(text)
    status, out, err = cli("catalog", "show", kind, "--file", path, "--format", "json")
    assert status == 0, err
    rows = json.loads(out)
    meta = "".join(line + "\n" for line in path.read_text().splitlines() if line.startswith("#"))
    again = tmp_path / "again.csv"
    again.write_text(meta + pd.DataFrame(rows).to_csv(index=False))
    load = catalog.load_drones if kind == "drones" else catalog.load_cells
    want, got = load(path), load(again)
    pd.testing.assert_frame_equal(got.reset_index(drop=True), want.reset_index(drop=True), check_exact=True)
    status, table, _ = cli("catalog", "show", kind, "--file", path)
    first = "model" if kind == "drones" else "cell_id"
    for value in want[first].astype(str):
        assert value in table


@pytest.mark.parametrize("argv", [["rank"], ["select"], ["design", "--top", "2"], ["battery"],
                                  ["simulate", "--drone", "24", "--cell", "25", "--distance", "42"]])
def test_every_command_speaks_csv(cli, argv):
    status, out, err = cli(*argv, "--format", "csv")
    assert status == 0, err
    assert len(pd.read_csv(io.StringIO(out))) > 0


def test_simulate_csv_carries_the_schedule(cli):
    base = ["simulate", "--drone", "24", "--cell", "25", "--distance", "42"]
    _, out, _ = cli(*base, "--format", "csv")
    _, doc, _ = cli(*base, "--format", "json")
    frame, doc = pd.read_csv(io.StringIO(out)), json.loads(doc)
    assert len(frame) == len(doc["schedule"]) and set(frame["kind"]) == {r["kind"] for r in doc["schedule"]}
    assert frame["makespan_h"].to_numpy() == pytest.approx(doc["makespan_h"], rel=1e-9)  # CSV: 10 digits


def test_own_cells_next_to_the_bundled_ones(cli, tmp_path):
    own = tmp_path / "cells.csv"
    own.write_text("cell_id,length_mm,width_mm,power_per_100cm2_W,rated_power_W,source\n"
                   "26,125,125,2.0,3.3,own datasheet\n")
    status, out, err = cli("rank", "--distance", "42", "--cell", "26", "--add-cells", own)
    assert status == 0, err
    # Table 2 convention: power per 100 cm2 = rated power / cell area; 3.3 W / 156.25 cm2 = 2.112 W/100 cm2
    assert out.startswith("Drones with cell 26 (2.112 W/100 cm2)")
    assert f"cells bundled + {own}" in " ".join(out.split("\n  "))
    clash = tmp_path / "clash.csv"
    clash.write_text(own.read_text().replace("\n26,", "\n25,"))
    status, _, err = cli("rank", "--add-cells", clash)
    assert status == 2 and "cell_id 25 is already in the catalog" in err


def test_dawn_comes_before_sunrise_through_the_command_line(cli):
    starts = {}
    for word in ("dawn", "sunrise"):
        status, out, err = cli(*CLEAR, "--start", f"{word}:2025-09-22", "--format", "json")
        assert status == 0, err
        starts[word] = pd.Timestamp(json.loads(out)["start"])
    # near the equinox the sun climbs at about 15 deg/h x cos(66.5 deg) = 6 deg/h through the horizon, so
    # civil dawn (-6 deg) precedes sunrise (-0.83 deg) by about 5.17 / 5.98 h = 52 min; the climb slows a
    # little below the horizon, hence the bounds
    minutes = (starts["sunrise"] - starts["dawn"]).total_seconds() / 60
    assert 40 < minutes < 65, minutes


def test_study_and_report_offer_every_format(cli, tmp_path, small_sweep):
    """`optim study` and `optim report` print their result as csv and json too (one table, no prose)."""
    import json

    status, out, err = cli("study", "battery-paper", "--small", "--out", tmp_path / "bp", "--format", "json")
    assert status == 0, err
    rows = json.loads(out)
    assert [r["study"] for r in rows] == ["battery-paper"] and rows[0]["folder"] == str(tmp_path / "bp")
    assert (tmp_path / "bp").is_dir() and rows[0]["seconds"] > 0
    status, out, err = cli("report", small_sweep, "--output", tmp_path / "r.html", "--format", "csv")
    assert status == 0, err
    head, line = out.splitlines()
    assert head == "report,bytes,seconds" and line.split(",")[:2] == [str(tmp_path / "r.html"),
                                                                       str((tmp_path / "r.html").stat().st_size)]


def test_sweep_closing_counts_as_json(cli, tmp_path, root):
    """`optim sweep --format json`: the closing counts as one row, the same figures as the manifest."""
    import json

    out = tmp_path / "s"
    status, text, err = cli("sweep", root / "studies" / "specs" / "small.toml", "--out", out, "--format", "json",
                            "--no-report", "--quiet")
    assert status == 0, err
    (row,) = json.loads(text)
    counts = json.loads((out / "manifest.json").read_text())["counts"]
    assert (row["scenarios"], row["designs_rows"]) == (counts["scenarios"], counts["designs_rows"])
    assert row["pareto_rows_tjt-cost"] == counts["pareto_rows"]["tjt-cost"] and row["report"] is None


def test_sweep_no_figures_skips_only_the_pngs(cli, tmp_path, root):
    """`optim sweep --no-figures` (and run_sweep(figures=False)): no PNG, the same other files."""
    import json

    import optim

    spec = root / "studies" / "specs" / "small.toml"
    status, _, err = cli("sweep", spec, "--out", tmp_path / "with", "--no-report", "--quiet")
    assert status == 0, err
    status, _, err = cli("sweep", spec, "--out", tmp_path / "without", "--no-report", "--quiet", "--no-figures")
    assert status == 0, err
    result = optim.run_sweep(spec, tmp_path / "api", figures=False)
    drawn = sorted(p.name for p in (tmp_path / "with").glob("*.png"))
    assert drawn and sorted(json.loads((tmp_path / "with" / "manifest.json").read_text())["files"][2:]) == drawn
    for folder in (tmp_path / "without", result.out):
        assert not list(folder.glob("*.png"))
        assert json.loads((folder / "manifest.json").read_text())["files"] == ["designs.parquet", "pareto.csv"]
        for name in ("pareto.csv", "designs.parquet"):
            assert (folder / name).read_bytes() == (tmp_path / "with" / name).read_bytes()


def test_catalog_path_and_validate_offer_every_format(cli, root):
    import json

    status, out, err = cli("catalog", "path", "--format", "json")
    assert status == 0, err
    assert {r["kind"]: r["path"] for r in json.loads(out)} == {
        k: str(__import__("optim.catalog").catalog.catalog_dir() / f"{k}.csv") for k in ("drones", "cells")}
    status, out, err = cli("catalog", "validate", root / "catalogs" / "cells.csv", "--format", "csv")
    assert status == 0, err
    head, line = out.splitlines()
    assert head == "file,kind,valid,rows,version" and ",cells,True,25," in line


@pytest.mark.parametrize("command", ["rank", "select", "battery", "design", "simulate", "sweep", "study", "report",
                                     "query"])
def test_help_names_only_options_of_its_command(command):
    """Every --option a command's help text mentions is one of that command's options."""
    import re

    from optim.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    own = {s for a in sub._actions for s in a.option_strings}
    texts = [sub.description or "", sub.epilog or ""] + [a.help or "" for a in sub._actions]
    texts += [g.description or "" for g in sub._action_groups]
    mentioned = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9]*(?:-[a-z0-9]+)*", " ".join(texts)))
    assert mentioned <= own, sorted(mentioned - own)


@pytest.mark.parametrize("argv", [["--distance", "1e9", "--radio-range-km", "1e-8"]])
def test_a_hop_count_beyond_an_exact_integer_is_missing_not_wrapped(cli, argv):
    """1e300 km (or a 1e300 MHz radio) needed more drones than int64 holds: rank printed -9223372036854775808
    hops, a RuntimeWarning and 300-digit columns. Both are refused now; the longest chain over a 1e-8 km hop
    still needs 1e20 drones, beyond 2^53."""
    status, out, err = cli("rank", *argv, "--format", "csv")
    assert status == 0 and err == ""
    frame = pd.read_csv(io.StringIO(out))
    assert frame["hops"].isna().all()
    status, out, err = cli("rank", *argv)
    assert status == 0 and err == ""
    assert max(map(len, out.splitlines())) <= 240, max(out.splitlines(), key=len)


def _options_with_defaults():
    import argparse

    from optim.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    stack, found = list(sub.choices.items()), []
    while stack:
        name, parser = stack.pop()
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                stack += [(f"{name} {n}", p) for n, p in action.choices.items()]
            elif (action.option_strings and action.help not in (None, argparse.SUPPRESS) and action.nargs != 0
                  and action.default is not None and not isinstance(action.default, bool)):
                found.append((name, action.option_strings[-1], action.help))
    return found


def test_every_option_with_a_default_says_it_in_its_help():
    """--charging-cost, --reserve, --battery-cost, --profile, --exponent, --antenna-height and --hover-height
    of design (and select's --charging-cost) did not say their default."""
    silent = [f"{cmd} {flag}" for cmd, flag, text in _options_with_defaults() if "default" not in text.lower()]
    assert silent == []


@pytest.mark.parametrize("argv, fragment", [
    # argparse took -1e300 for an option: "--fade-margin-db: expected one argument" (=-1e300 worked)
    (["rank", "--radio", "default", "--fade-margin-db", "-1e300"], "--fade-margin-db: -1e300 is out of range"),
    (["design", "--height", "-2.5E-4"], "--height: -2.5E-4 is out of range"),
    (["battery", "--height", "100", "-1e3"], "--height"),
])
def test_a_negative_number_in_exponent_form_is_a_value(cli, argv, fragment):
    status, out, err = cli(*argv)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert fragment in err and "expected one argument" not in err, err


def test_a_negative_exponent_value_parses_in_every_command():
    import argparse

    from optim.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    stack = list(sub.choices.values())
    while stack:
        parser = stack.pop()
        for text in ("-1e3", "-2.5E-4", "-1.e+3", "-.5e2"):
            assert parser._negative_number_matcher.match(text), (parser.prog, text)
        assert not parser._negative_number_matcher.match("-e3")
        stack += [p for a in parser._actions if isinstance(a, argparse._SubParsersAction) for p in a.choices.values()]
    ns = build_parser().parse_args(["rank", "--radio", "default", "--required-snr-db", "-1e1"])
    assert ns.required_snr_db == -10.0


def test_numbers_in_the_select_steps_are_compact(cli, tmp_path):
    """--distance 1e300 printed a 300-digit TJT in step 2 ('best Yuneec Mantis Q 17305616161616...'); that chain
    is refused now, and a 1e-9 W cell gives TJTs of 1e10 h over 100 km."""
    weak = tmp_path / "weak.csv"
    weak.write_text("# catalog: cells\n# version: 1\ncell_id,length_mm,width_mm,power_per_100cm2_W,source\n"
                    "1,100,100,1e-9,a very weak cell\n", encoding="utf-8")
    status, out, err = cli("select", "--cells", weak)
    assert status == 0 and err == ""
    step2 = next(line for line in out.splitlines() if line.startswith("Step 2:"))
    assert len(step2) < 200 and "e+" in step2, step2
    status, out, _ = cli("select")
    assert "Step 7: recommended Yuneec Mantis Q: 3 drones, TJT 13.99 h, cost 1800 USD." in out


def test_the_limit_a_design_would_need_is_compact(cli):
    status, out, _ = cli("design", "--distance", "1e9", "--budget", "1")
    assert status == 1 and "at least 1.533e+10 USD" in out, out


@pytest.mark.parametrize("site", ["-33.9,18.4", "-33.45,-70.66,570", "-90,0"])
def test_a_southern_site_is_a_value_not_an_option(cli, site):
    """``--site -33.9,18.4`` (Cape Town) failed with 'expected one argument': argparse took every
    southern site for an option and only ``--site=-33.9,18.4`` worked."""
    argv = ["simulate", "--drone", "Yuneec Mantis Q", "--cell", "25", "--distance", "50", "--sun", "clear-sky",
            "--start", "2025-12-21T06:00Z", "--format", "json"]
    spaced = cli(*argv, "--site", site)
    joined = cli(*argv, f"--site={site}")
    assert spaced[0] == 0 and "expected one argument" not in spaced[2], spaced[2]
    assert json.loads(spaced[1]) == json.loads(joined[1])
