"""optim report: a self-contained HTML file whose embedded data is the sweep's own (no browser)."""

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from optim.errors import InputError
from optim.report import GANTT_MAX_HOPS, render_html, report_data, thin_front, write_report

ROOT = Path(__file__).resolve().parents[2]


def _decode(block):
    out = {}
    for name, col in block.items():
        if name == "n":
            continue
        out[name] = col if isinstance(col, list) else [col["dict"][k] for k in col["codes"]]
    return pd.DataFrame(out)


def _embedded(path):
    text = path.read_text(encoding="utf-8")
    match = re.search(r"const DATA = (\{.*?\});\nconst TABLE_ROWS", text, re.S)
    assert match, "the data block is missing"
    return text, json.loads(match.group(1).replace("<\\/", "</"))


@pytest.fixture(scope="module")
def report(small_sweep):
    path = write_report(small_sweep)
    return path, *_embedded(path)


def test_written_beside_the_sweep_and_self_contained(report, small_sweep):
    path, text, _ = report
    assert path == small_sweep / "report.html"
    assert "<script src" not in text and "<link" not in text and "@import" not in text
    assert "plotly.js (basic - minified) v4.1.1" in text  # the library is inlined
    assert path.stat().st_size < 3e6  # small enough to e-mail
    assert not list(small_sweep.glob(".report.html.*"))  # no temporary left behind


@pytest.mark.parametrize("front", ["tjt-cost", "tjt-cost-energy"])
def test_embedded_fronts_equal_pareto_csv(report, small_sweep, front):
    _, _, data = report
    csv = pd.read_csv(small_sweep / "pareto.csv")
    csv = csv[csv["front"] == front].sort_values(["scenario_id", "tjt_h"], kind="stable").reset_index(drop=True)
    got = _decode(data["fronts"][front])
    assert data["fronts"][front]["n"] == len(csv) == len(got) > 0
    for col in ("scenario_id", "design_id", "drone", "hops", "tjt_h", "cost_usd", "e_a2g_J", "battery_mass_kg"):
        if csv[col].dtype.kind == "f":
            np.testing.assert_array_equal(got[col].astype(float).to_numpy(), csv[col].to_numpy())  # exact: same text
        else:
            assert got[col].tolist() == csv[col].tolist()


def test_scenarios_and_facts_come_from_the_sweep(report, small_sweep):
    _, _, data = report
    manifest = json.loads((small_sweep / "manifest.json").read_text())
    designs = pd.read_parquet(small_sweep / "designs.parquet")
    scen = _decode(data["scenarios"])
    assert scen["scenario_id"].tolist() == sorted(designs["scenario_id"].unique())
    counts = designs.groupby("scenario_id")["feasible"].agg(["size", "sum"])
    assert scen["n_designs"].tolist() == counts["size"].tolist()
    assert scen["n_feasible"].tolist() == counts["sum"].tolist()
    # the grid values come from the spec's product; designs.parquet carries them per row
    grid = designs.groupby("scenario_id")[["distance_km", "payload_kg", "max_tjt_h", "scenario_panel_area_cm2"]].first()
    for col in grid.columns:
        assert scen[col].astype(float).tolist() == grid[col].tolist()
    assert data["facts"]["sha256"] == manifest["sha256"]
    assert data["facts"]["catalogs"]["drones"]["version"] == manifest["catalogs"]["drones"]["version"]


def test_paper_table_8_designs_are_marked_where_the_scenario_matches(report, small_sweep):
    # small.toml has D = 100 km, payload 0 and the paper's cell 25: Table 8 of [1] applies there
    _, _, data = report
    marks = _decode(data["paper"])
    designs = pd.read_parquet(small_sweep / "designs.parquet")
    scen = designs.groupby("scenario_id")[["distance_km", "payload_kg"]].first()
    assert set(marks["scenario_id"]) == set(scen[(scen["distance_km"] == 100) & (scen["payload_kg"] == 0)].index)
    assert set(zip(marks["drone"], marks["hops"])) == {("Overmax OV-X-Bee Drone 2.4", 25), ("Hubsan X4 H107D", 20)}
    hubsan = marks[marks["drone"] == "Hubsan X4 H107D"].iloc[0]
    # [1] Table 8: 20 Hubsan X4 H107D at 150 USD + 100 USD charging system = 5000 USD (integer prices: exact)
    assert hubsan["cost_usd"] == hubsan["printed_cost_usd"] == 5000
    row = designs[designs["design_id"] == hubsan["design_id"]].iloc[0]
    assert row["tjt_h"] == hubsan["tjt_h"]


def test_schedules_follow_the_protocol_of_fig_2(report, small_sweep):
    _, _, data = report
    csv = pd.read_csv(small_sweep / "pareto.csv")
    front = csv[csv["front"] == "tjt-cost"].set_index("design_id")
    assert data["gantt"], "no schedule embedded"
    for design_id, g in data["gantt"].items():
        n = int(front.loc[design_id, "hops"])
        assert n <= GANTT_MAX_HOPS
        kinds = pd.Series(g["kind"])
        # Fig. 2 of [1]: drone i flies i hops one after the other, n (n + 1) / 2 flights in all
        assert (kinds == "fly").sum() == g["flights"] == n * (n + 1) // 2
        assert sorted(set(g["drone"])) == list(range(1, n + 1))
        assert g["eq3_h"] == pytest.approx(front.loc[design_id, "tjt_h"], rel=1e-6)  # the sweep's Eq. 3
        assert max(g["end_h"]) == pytest.approx(g["makespan_h"], abs=1e-6)
    for design_id, reason in data["gantt_missing"].items():
        assert reason and design_id in front.index


def test_thinning_changes_the_display_only(small_sweep, tmp_path):
    data = report_data(small_sweep, max_points=10)
    full = report_data(small_sweep)
    assert data["fronts"] == full["fronts"]  # the table still has every row
    thinned = data["thinned"]["tjt-cost-energy"]
    assert thinned and full["thinned"]["tjt-cost-energy"] == {}
    energy = _decode(full["fronts"]["tjt-cost-energy"])
    for sid, keep in thinned.items():
        rows = energy[energy["scenario_id"] == int(sid)].reset_index(drop=True)
        assert len(keep) < len(rows) and len(set(keep)) == len(keep)
        kept = rows.iloc[keep]
        assert kept["tjt_h"].min() == rows["tjt_h"].min() and kept["tjt_h"].max() == rows["tjt_h"].max()
        assert kept["e_a2g_J"].max() == rows["e_a2g_J"].max()


def test_thin_front_keeps_extremes_and_budget():
    rng = np.random.default_rng(1)
    x = np.sort(rng.uniform(1, 1000, 50_000))
    y = 1e4 / x * rng.uniform(1, 1.1, x.size)
    keep = thin_front(x, y, 500)
    assert len(keep) <= 500 + 4 and np.all(np.diff(keep) > 0)
    assert {int(np.argmin(x)), int(np.argmax(x)), int(np.argmin(y)), int(np.argmax(y))} <= set(keep.tolist())
    assert len(thin_front(x[:100], y[:100], 500)) == 100


def test_cli_report_and_bad_folder(cli, small_sweep, tmp_path):
    out = tmp_path / "r.html"
    status, stdout, _ = cli("report", small_sweep, "--output", out)
    assert status == 0 and out.is_file() and "MB" in stdout
    status, _, err = cli("report", tmp_path / "nowhere")
    assert status == 2 and err.count("\n") == 1 and "nowhere" in err and "Traceback" not in err
    (tmp_path / "empty").mkdir()
    status, _, err = cli("report", tmp_path / "empty")
    assert status == 2 and "manifest.json: not found" in err
    assert not (tmp_path / "empty" / "report.html").exists()
    status, _, err = cli("report", small_sweep, "--max-points", "3")
    assert status == 2 and "--max-points" in err


def test_chain_kernel_sweep(chain_sweep):
    # the chain kernel's designs.parquet has no grid columns nor drone names: the report still works
    out = chain_sweep
    data = report_data(out)
    scen = _decode(data["scenarios"])
    assert scen["distance_km"].tolist() == [50, 100]
    csv = pd.read_csv(out / "pareto.csv")
    assert data["fronts"]["tjt-cost"]["n"] == len(csv) > 0 and data["fronts"]["tjt-cost-energy"]["n"] == 0
    assert data["gantt"] == {} and set(data["gantt_missing"]) == set(csv["design_id"])
    assert write_report(out, out.parent / "chain.html").is_file()


def test_chain_kernel_report_leaves_out_the_energy_chart_and_says_why(chain_sweep, report):
    """The chain kernel computes no E_A2G: its page drew an empty 'E_A2G [J] vs TJT: 0 designs' chart."""
    data = report_data(chain_sweep)
    assert list(data["absent"]) == ["tjt-cost-energy"]
    why = data["absent"]["tjt-cost-energy"]
    assert "\n" not in why and "chain kernel" in why and "e_a2g_J" in why
    assert report[2]["absent"] == {}  # the search kernel writes both fronts: both charts
    page = render_html(data)
    assert "absent[name]" in page and 'getElementById("absent-note")' in page


def test_data_text_cannot_open_markup(hostile_sweep, hostile_name, tmp_path):
    """Catalog text (a user's drone names) reaches the page as data only: every '<' of the embedded JSON is
    \\u003c (a name with '<!--<script>' switched the script element into a state the page never left), the
    names come back whole, and every place the page puts data text into markup or a plotly label escapes it."""
    path = write_report(hostile_sweep, tmp_path / "r.html")
    text, data = _embedded(path)
    script = text[text.index("const DATA = "):text.index("const TABLE_ROWS")]
    assert "<" not in script
    names = set(_decode(data["fronts"]["tjt-cost"])["drone"])
    assert names and all(n.endswith(hostile_name) for n in names)
    assert "<!--" not in text.split("<body>", 1)[1].split("const DATA")[0]
    template = text[text.index("const TABLE_ROWS"):]
    for field in ("r.drone", "p.drone", "r.design_id"):  # each interpolation of a text field is escaped
        assert not re.search(r"\$\{" + re.escape(field) + r"\}", template), field
    assert "<b>${esc(fmt(r.drone))}</b>" in template and "<b>${esc(fmt(p.drone))}</b>" in template


def test_schedule_budget(small_sweep):
    data = report_data(small_sweep, max_schedules=2)
    assert len(data["gantt"]) == 2
    capped = [r for r in data["gantt_missing"].values() if "at most 2 schedules" in r]
    assert capped and len(data["gantt"]) + len(data["gantt_missing"]) == data["fronts"]["tjt-cost"]["n"]
    assert report_data(small_sweep, max_schedules=0)["gantt"] == {}


def _tampered(small_sweep, tmp_path, edit):
    import shutil

    out = tmp_path / "tampered"
    shutil.copytree(small_sweep, out, ignore=shutil.ignore_patterns("report.html"))
    manifest = json.loads((out / "manifest.json").read_text())
    edit(manifest)
    (out / "manifest.json").write_text(json.dumps(manifest))
    return out


@pytest.mark.parametrize("edit, named", [
    (lambda m: m["spec"]["grid"].__setitem__("distance_km", "abc"), "sha256"),  # was a ValueError traceback
    (lambda m: m["spec"].pop("grid"), "sha256"),  # was a report of 1 scenario for 4
    (lambda m: m.__setitem__("spec", None), "spec"),
    (lambda m: m.__setitem__("catalogs", [1, 2]), "catalogs"),  # was an AttributeError traceback
    (lambda m: m["catalogs"]["drones"].__setitem__("version", "9.9"), "catalogs.drones.version"),
    (lambda m: m.__setitem__("counts", "x"), "counts"),
    (lambda m: m["counts"].__setitem__("designs_rows", 3), "counts.designs_rows"),
    (lambda m: m["counts"]["rows_by_status"].__setitem__("ok", 1), "counts.rows_by_status"),
    (lambda m: m["counts"]["pareto_rows"].__setitem__("tjt-cost", 1), "counts.pareto_rows"),
    (lambda m: m["counts"].__setitem__("scenarios", 5), "counts.scenarios"),
    (lambda m: m.__setitem__("scenarios_not_evaluated", [1]), "scenarios_not_evaluated"),
    (lambda m: m["scenarios_not_evaluated"].__setitem__("2", {"status": "error"}), "counts.scenarios_not_evaluated"),
])
def test_tampered_manifest_is_one_line_and_no_report(cli, small_sweep, tmp_path, edit, named):
    """The page shows the manifest's facts beside the files' numbers: a manifest that is not the sweep's
    own (edited, or beside another sweep's files) is refused by name, never drawn from nor a traceback."""
    out = _tampered(small_sweep, tmp_path, edit)
    for command in (("report", out), ("query", out, "SELECT 1")):
        status, stdout, err = cli(*command)
        assert status == 2 and err.count("\n") == 1 and "Traceback" not in err, err
        assert "manifest.json" in err and named in err, err
    assert not (out / "report.html").exists()


def test_feasible_designs_without_a_price_are_counted_and_said(report, small_sweep):
    """The fronts keep only priced designs (manifest 'fronts' rule): the page says how many feasible designs
    of unpriced drones each scenario leaves out, as the PNG figures do, instead of 'N feasible' alone."""
    _, text, data = report
    designs = pd.read_parquet(small_sweep / "designs.parquet")
    unpriced = (designs["feasible"] & designs["cost_usd"].isna()).groupby(designs["scenario_id"]).sum()
    scen = _decode(data["scenarios"])
    assert scen["n_unpriced"].tolist() == unpriced.tolist() and unpriced.sum() > 0
    assert "without a price" in text and "DATA.facts.fronts" in text


def test_chain_scenario_with_nothing_feasible_says_why(tmp_path):
    """The chain kernel writes no reason column: a scenario whose designs all miss the limits said
    'why: ok | skipped' (its statuses), as if nothing were wrong."""
    from optim import sweep

    spec = tmp_path / "chain.toml"
    spec.write_text('[grid]\ndistance_km = [100]\npayload_kg = [0.2]\nmax_tjt_h = [24, 1000]\nbudget_usd = [2000]\n'
                    '[model]\nhops = "ceil"\ncharging_cost_usd = 100\n[run]\nkernel = "chain"\n')
    out = tmp_path / "out"
    sweep.run_sweep(sweep.load_spec(spec), out, progress=False, figures=False)
    designs = pd.read_parquet(out / "designs.parquet")
    assert not designs["feasible"].any() and (designs["status"] == "ok").any()
    scen = _decode(report_data(out)["scenarios"])
    assert (scen["n_feasible"] == 0).all()
    for reason in scen["reason"]:
        assert "time limit" in reason and "budget" in reason and "ok" not in reason.split()


@pytest.mark.parametrize("damage, named", [
    (lambda out: (out / "designs.parquet").write_bytes(b"garbage"), "designs.parquet: cannot read"),
    (lambda out: (out / "designs.parquet").unlink(), "designs.parquet: not found"),
    (lambda out: (out / "pareto.csv").unlink(), "pareto.csv: not found"),
    (lambda out: (out / "pareto.csv").write_text(""), "pareto.csv:1: header"),
    # cut short mid-row: was a Binder Error naming neither file
    (lambda out: (out / "pareto.csv").write_text((out / "pareto.csv").read_text()[:5000]), "(cut short?)"),
    # cut short at a row's end: the front is shorter than the manifest says
    (lambda out: (out / "pareto.csv").write_text("".join((out / "pareto.csv").read_text().splitlines(True)[:4])),
     "counts.pareto_rows"),
])
def test_damaged_folder_is_one_line_and_no_report(cli, small_sweep, tmp_path, damage, named):
    out = _tampered(small_sweep, tmp_path, lambda m: None)
    damage(out)
    for command in (("report", out), ("query", out, "SELECT 1")):
        status, _, err = cli(*command)
        assert status == 2 and err.count("\n") == 1 and named in err, err
    assert not (out / "report.html").exists()



def test_front_rows_that_stand_for_tied_designs_are_counted_as_such(tmp_path, root):
    """pareto.csv collapses exact ties (column ties): the cost-vs-tjt charts were titled '129 designs of the
    tjt-cost front' for rows that stand for 463 designs, and the table did not show which rows stand for several."""
    from optim import sweep

    text = (root / "studies" / "specs" / "cost_vs_tjt.toml").read_text()
    text = re.sub(r"distance_km = \[.*\]", "distance_km = [100]", text)
    text = re.sub(r"payload_kg = \[.*\]", "payload_kg = [0]", text)
    text = re.sub(r"max_tjt_h = \[.*\]", "max_tjt_h = [24, 500]", text)
    spec = tmp_path / "ties.toml"
    spec.write_text(text)
    out = tmp_path / "out"
    sweep.run_sweep(sweep.load_spec(spec), out, progress=False, figures=False)
    csv = pd.read_csv(out / "pareto.csv")
    cost = csv[csv["front"] == "tjt-cost"].sort_values(["scenario_id", "tjt_h"], kind="stable")
    assert cost["ties"].max() > 1  # the case
    data = report_data(out)
    got = _decode(data["fronts"]["tjt-cost"])
    assert got["ties"].tolist() == cost["ties"].tolist()
    page = write_report(out).read_text(encoding="utf-8")
    assert "tied designs" in page and "r.ties" in page


@pytest.mark.parametrize("name", ["designs.parquet", "pareto.csv", "manifest.json", "chunks/chunk-00000.parquet"])
def test_output_onto_a_file_of_the_sweep_is_refused(cli, small_sweep, tmp_path, name):
    """--output DIR/pareto.csv replaced the sweep's own front with the HTML page."""
    out = _tampered(small_sweep, tmp_path, lambda m: None)
    before = (out / name).read_bytes()
    status, _, err = cli("report", out, "--output", out / name)
    assert status == 2 and err.count("\n") == 1 and "--output" in err and name.split("/")[-1] in err, err
    assert (out / name).read_bytes() == before


def test_an_unfinished_sweep_says_so_not_that_its_manifest_is_wrong(cli, small_sweep, tmp_path, monkeypatch):
    """A sweep stopped by Ctrl-C (or still running) was 'manifest.json: counts: missing or not an object;
    allowed: the manifest.json optim sweep wrote ... (run the sweep again)': as if the file were damaged, and
    advice that threw its chunks away. Now the line says the sweep is unfinished and to resume it."""
    import optim
    from optim import sweep

    original = sweep.engines.run_chunk

    def dying(spec, index):
        if index == 2:
            raise KeyboardInterrupt
        return original(spec, index)

    monkeypatch.setattr(sweep.engines, "run_chunk", dying)
    stopped = tmp_path / "stopped"
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(sweep.load_spec(ROOT / "studies" / "specs" / "small.toml"), stopped, progress=False,
                        figures=False)
    running = _tampered(small_sweep, tmp_path, lambda m: m.__setitem__("status", "running"))
    for out, status in ((stopped, "interrupted"), (running, "running")):
        needle = f"{out / 'manifest.json'}: status '{status}': the sweep "
        for command in (("report", out), ("query", out, "SELECT 1")):
            code, stdout, err = cli(*command)
            assert code == 2 and err.count("\n") == 1 and needle in err and "resume this one" in err, err
        for call in (lambda: optim.write_report(out), lambda: optim.query_sweep(out, "SELECT 1")):
            with pytest.raises(InputError, match="allowed: a complete sweep"):
                call()
        assert not (out / "report.html").exists()


def test_output_onto_a_file_that_is_no_report_is_refused_and_an_earlier_report_replaced(cli, small_sweep, tmp_path):
    """--output notes.txt (or someone's own page) replaced that file with the report, though the line for a
    refused destination says 'allowed: a new .html file or an earlier report'."""
    import optim

    for name, text in (("notes.txt", "my notes\n"), ("mine.html", "<!DOCTYPE html>\n<html><title>mine</title>\n")):
        (tmp_path / name).write_text(text)
        status, _, err = cli("report", small_sweep, "--output", tmp_path / name)
        assert status == 2 and err.count("\n") == 1 and f"{tmp_path / name}: is a file that is no optim report" in err
        with pytest.raises(InputError, match="is a file that is no optim report; allowed: a new .html file or an "
                                             "earlier report"):
            optim.write_report(small_sweep, tmp_path / name)
        assert (tmp_path / name).read_text() == text
    earlier = tmp_path / "earlier.html"
    earlier.write_text(render_html(report_data(small_sweep, max_points=20, max_schedules=0)))
    assert optim.write_report(small_sweep, earlier, max_points=10, max_schedules=0) == earlier
    assert earlier.read_text(encoding="utf-8") == render_html(report_data(small_sweep, max_points=10, max_schedules=0))
