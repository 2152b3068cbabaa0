"""``optim simulate`` on the command line: output, Gantt file, and one-line errors with status 2."""

import json
import subprocess
import sys

import pandas as pd
import pytest

BASE = ["simulate", "--drone", "Yuneec Mantis Q", "--cell", "25", "--distance", "100"]


def test_json_has_makespan_eq3_hops_and_schedule(cli, tmp_path):
    status, out, err = cli(*BASE, "--slots", "range", "--format", "json", "--gantt", tmp_path / "g.png")
    assert status == 0, err
    data = json.loads(out)
    assert data["hops"] == 3 and data["slots"] == "range"
    assert data["makespan_h"] == pytest.approx(data["tjt_h"], abs=1e-9)
    assert {"drone", "kind", "start_s", "end_s", "from_m", "to_m"} <= set(data["schedule"][0])
    assert (tmp_path / "g.png").read_bytes()[:4] == b"\x89PNG"


K1_CLEAR_SKY = ["simulate", "--drone", "3", "--cell", "25", "--distance", "40", "--airborne", "1", "--slots", "range",
                "--sun", "clear-sky", "--site", "69.65,18.96,10", "--start", "2025-03-15T05:09+00:00"]


def test_k1_clear_sky_table(cli, drones, cells):
    status, out, err = cli(*K1_CLEAR_SKY)
    assert status == 0, err
    assert "Schedule" in out and "makespan_h" in out
    status, out, err = cli(*K1_CLEAR_SKY, "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    n = data["hops"]
    assert data["airborne_limit"] == 1 and data["start"] == "2025-03-15T05:09:00+00:00"
    # Fig. 2 protocol of the selection paper: n (n + 1) / 2 flights, and with K = 1 never two at once
    flights = sorted((row["start_s"], row["end_s"]) for row in data["schedule"] if row["kind"] == "fly")
    assert data["flights"] == len(flights) == n * (n + 1) // 2
    assert all(b[0] >= a[1] for a, b in zip(flights, flights[1:]))
    # the lead's schedule (tjt_h) is a lower bound; the makespan is the last landing
    assert data["makespan_h"] >= data["tjt_h"]
    assert data["makespan_h"] * 3600 == pytest.approx(flights[-1][1], rel=1e-12)
    # the table reports what the API computes for the same drone, panel (100 cm^2) and sun
    from optim import catalog
    from optim.model import schedule, solar

    d = catalog.find_drone(drones, 3)
    ppa = float(catalog.find_cell(cells, 25)["power_per_area"])
    sun = solar.ClearSkyIrradiance(solar.Site(69.65, 18.96, 10.0), "2025-03-15T05:09+00:00")
    api = schedule.simulate_chain(40e3, d["speed"], d["flight_time"], d["battery_energy"],
                                  solar.PowerProfile(sun, ppa, 0.01), airborne_limit=1)
    assert data["makespan_h"] == pytest.approx(api.makespan_h, rel=1e-12)
    assert data["tjt_h"] == pytest.approx(api.tjt_h, rel=1e-12)


def test_series_sun(cli, tmp_path):
    t0 = pd.Timestamp("2025-06-21T00:00Z")
    rows = ["time,ghi_W_m2"] + [f"{(t0 + pd.Timedelta(hours=k)).isoformat()},{800 if 6 <= k < 18 else 0}"
                                for k in range(24)]
    (tmp_path / "sun.csv").write_text("\n".join(rows) + "\n")
    status, out, err = cli(*BASE, "--slots", "range", "--irradiance-csv", tmp_path / "sun.csv", "--format", "json")
    assert status == 0, err
    doc = json.loads(out)
    assert doc["makespan_h"] > doc["peak_sun_tjt_h"]  # nights: longer than Eq. 3 at the peak power
    assert doc["makespan_h"] >= doc["tjt_h"] * (1 - 1e-12)  # the lead's schedule is a lower bound


def bad_series(tmp_path, kind):
    t0 = pd.Timestamp("2025-06-21T00:00Z")
    hours = list(range(6))
    if kind == "gap":
        hours[4:] = [5, 6]
    values = [0, 100, 200, -3 if kind == "negative" else 300, 200, 100]
    rows = ["time,poa_W_m2"] + [f"{(t0 + pd.Timedelta(hours=h)).isoformat()},{v}" for h, v in zip(hours, values)]
    path = tmp_path / f"{kind}.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("extra, needle", [
    (["--sun", "clear-sky", "--site", "91,18.96", "--start", "2025-03-15T05:00"], "latitude"),
    (["--sun", "clear-sky", "--site=-90.01,0", "--start", "2025-03-15T05:00"], "latitude"),
    (["--sun", "clear-sky", "--site", "69.65,18.96", "--start", "2025-03-32T05:00"], "ISO-8601"),
    (["--sun", "clear-sky", "--site", "69.65,18.96", "--start", "next tuesday"], "ISO-8601"),
    (["--airborne", "0"], "--airborne"),
    (["--airborne", "-2"], "--airborne"),
    (["--cell", "99"], "no such cell"),
    (["--sun", "clear-sky"], "--site"),
])
def test_bad_input_one_line_exit_2_nothing_written(cli, tmp_path, extra, needle):
    gantt = tmp_path / "never.png"
    base = list(BASE)
    if "--cell" in extra:  # an option given twice is refused: replace BASE's value instead
        del base[base.index("--cell"):base.index("--cell") + 2]
    status, out, err = cli(*base, *extra, "--gantt", gantt)
    assert status == 2
    assert err.count("\n") == 1 and err.startswith("optim simulate: error:") and "Traceback" not in err
    if needle:
        assert needle in err
    assert not gantt.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kind, needle", [("gap", "gap"), ("negative", "poa_W_m2")])
def test_bad_series_one_line_exit_2(cli, tmp_path, kind, needle):
    path = bad_series(tmp_path, kind)
    status, out, err = cli(*BASE, "--irradiance-csv", path, "--gantt", tmp_path / "g.png")
    assert status == 2 and err.count("\n") == 1 and needle in err and path.name in err and "row" in err
    assert not (tmp_path / "g.png").exists()


def test_unknown_drone_and_drone_without_speed(cli):
    status, _, err = cli("simulate", "--drone", "No Such Drone", "--cell", "25", "--distance", "100")
    assert status == 2 and "no such drone" in err
    status, _, err = cli("simulate", "--drone", "1", "--cell", "25", "--distance", "100")
    assert status == 2 and "no speed" in err


def test_payload_with_unknown_mass_is_explained(cli, drones):
    no_mass = drones[drones["mass"].isna() & drones["speed"].notna()].iloc[0]
    status, _, err = cli("simulate", "--drone", int(no_mass["drone_id"]), "--cell", "25", "--distance", "100",
                         "--payload", "0.2")
    assert status == 2 and "mass" in err and err.count("\n") == 1


def test_subprocess_exit_status_and_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "optim", *BASE, "--airborne", "0"], capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1


@pytest.mark.parametrize("name, message", [
    ("g.txt", "--gantt {p}: '.txt' is no figure format; allowed"),  # matplotlib's ValueError traceback, exit 1
    ("g", "--gantt {p}: no file suffix; allowed"),
    ("afile/g.png", "--gantt {p}: {d} is a file, not a folder"),  # said: the folder does not exist
])
def test_gantt_path_is_checked_before_the_simulation(cli, tmp_path, name, message):
    (tmp_path / "afile").write_text("x")
    path = tmp_path / name
    status, out, err = cli(*BASE, "--gantt", path)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("optim simulate: error: " + message.format(p=path, d=path.parent))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


@pytest.mark.parametrize("distance, payload", [(42, 0.15), (100, 0.15), (100, 0.0)])
def test_panel_model_catalog_simulates_the_design_of_optim_design(cli, distance, payload):
    """`optim design` weighs the panel by default; `optim simulate --panel-model catalog` simulates
    that same design (same hops, makespan = the design's closed-form TJT with no airborne limit on Eq. 3's
    chain, --slots range),
    and the default (`paper`, no panel mass, as rank) says so in its Assumed line."""
    drone = "Overmax OV-X-Bee Drone 2.4"
    status, out, err = cli("design", "--distance", str(distance), "--payload", str(payload), "--per", "drone",
                           "--top", "100", "--format", "json")
    assert status == 0, err
    top = next(r for r in json.loads(out) if r["drone"] == drone)
    sim = ["simulate", "--drone", drone, "--cell", str(int(top["cell_id"])), "--distance", str(distance),
           "--payload", str(payload), "--airborne", "1000", "--format", "json"]
    status, out, err = cli(*sim, "--panel-model", "catalog", "--slots", "range")
    assert status == 0, err
    data = json.loads(out)
    assert data["hops"] == top["hops"]
    assert data["makespan_h"] == pytest.approx(top["tjt_h"], rel=1e-9)
    assert data["panel_mass_kg"] == pytest.approx(top["panel_mass_kg"], rel=1e-12)
    assert data["meta"]["panel_model"] == "catalog"
    status, out, err = cli(*sim)
    paper = json.loads(out)
    assert paper["meta"]["panel_model"] == "paper" and paper["panel_mass_kg"] == 0.0
    status, out, err = cli(*sim[:-2])
    assert "no panel mass" in out and "--panel-model catalog" in out


def test_simulate_by_default_simulates_the_design_of_design_tjt_simulated(cli):
    """`design --tjt simulated` spaces its n hops evenly and `optim simulate` does too by default
    (--slots even): the same choices give the same makespan (it was 3.9 h against 6.9 h for the
    Mantis Q at 42 km: the simulator put its relays a flight range apart, Eq. 3's chain). --slots
    range is Eq. 3's chain; its short last hop gets a note pointing back to --slots even."""
    drone, common = "Overmax OV-X-Bee Drone 2.4", ["--distance", "42", "--payload", "0.15", "--airborne", "1000"]
    status, out, err = cli("design", *common, "--tjt", "simulated", "--per", "drone", "--top", "10", "--format", "json")
    assert status == 0, err
    top = next(r for r in json.loads(out) if r["drone"] == drone)
    assert top["assumed_slots"] == "even"
    sim = ["simulate", "--drone", drone, "--cell", str(int(top["cell_id"])), *common, "--panel-model", "catalog"]
    status, out, err = cli(*sim, "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    n = int(top["hops"])
    assert data["hops"] == n and data["slots"] == data["meta"]["slots"] == "even"
    assert data["slot_spacing_km"] == pytest.approx(42 / n, rel=1e-12)
    assert data["makespan_h"] == pytest.approx(top["makespan_h"], rel=1e-12)
    status, out, err = cli(*sim)
    assert "slots: even" in " ".join(out.split()) and "Note: slots every" not in out
    status, out, err = cli(*sim, "--slots", "range")
    assert status == 0, err
    note = " ".join(out[out.index("Note: slots every"):].split())
    assert f"spaces its {n} hops evenly" in note and "--slots even, the default, simulates that chain" in note
    status, out, err = cli(*sim, "--slots", "range", "--format", "json")
    ranged = json.loads(out)
    # Eq. 3's chain with no airspace limit: every recharge a full one, the makespan is the closed-form TJT
    assert ranged["makespan_h"] == pytest.approx(top["tjt_h"], rel=1e-9)
    assert ranged["makespan_h"] > top["makespan_h"]


def test_every_option_a_note_suggests_is_an_option_of_simulate(cli):
    """The radio note under the tables names only flags that ``optim simulate`` accepts (the radio note
    suggested ``--radio default``, which simulate lacks: argparse read it as ``--radio-range-km default``)."""
    import re

    status, out, err = cli(*BASE)
    assert status == 0, err
    note = out[out.index("Note: hops are bounded"):]
    note = note[:note.index("\nNote:", 1)] if "\nNote:" in note else note  # the radio note, not the next
    own = re.sub(r"'optim [a-z]+ [^']*'", "", " ".join(note.split()))  # a quoted other command keeps its flags
    flags = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", own))
    assert "--radio-range-km" in flags
    status, help_text, _ = cli("simulate", "--help")
    for flag in flags:
        assert re.search(rf"(?<![\w-]){flag}(?![\w-])", help_text), flag


@pytest.mark.parametrize("argv, flag", [
    (["--drone", "24", "--panel-area", "1e9"], "--panel-area 1e+09:"),   # a 360 t panel, no payload
    (["--drone", "3", "--panel-area", "1000"], "--panel-area 1000:"),    # 0.36 kg of panel on drone 3
    (["--drone", "10"], "--panel-model catalog:"),                        # no mass: the panel cannot be counted
    (["--drone", "24", "--panel-area", "1e9", "--payload", "5"], "--payload 5:"),  # the payload alone is over too
])
def test_a_panel_too_heavy_names_the_panel_not_the_payload(cli, argv, flag):
    """Under --panel-model catalog a load that the payload alone would pass was refused as '--payload 0'."""
    status, out, err = cli("simulate", "--cell", "25", "--distance", "10", "--panel-model", "catalog", *argv)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(f"optim simulate: error: {flag}"), err


def test_an_empty_gantt_path_is_refused_not_ignored(cli):
    """``--gantt ''`` ran and wrote no chart, silently."""
    status, out, err = cli(*BASE, "--gantt", "")
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("optim simulate: error: --gantt '': no file suffix")
