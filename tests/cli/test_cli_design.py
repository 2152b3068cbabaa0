"""optim design: JSON fields, infeasibility report and bad input.

Calls that check the selection paper's numbers pin `--panel-model paper` (no panel mass, flat 100 USD
charging system); the design search counts the panel by default.
"""

import json
import re

import pytest


def test_design_json_fields(cli):
    status, out, err = cli("design", "--objective", "cost", "--format", "json", "--top", "3", "--panel-model", "paper")
    assert status == 0
    rows = json.loads(out)
    for key in ("drone", "cell_id", "panel_area_cm2", "hops", "battery_mass_kg", "tjt_h", "cost_usd", "e_a2g_J",
                "binding"):
        assert key in rows[0]
    assert rows[0]["drone"] == "Yuneec Mantis Q" and rows[0]["cost_usd"] == 1800


def test_design_resize_tjt_binding(cli):
    status, out, _ = cli("design", "--objective", "energy", "--max-tjt", "20", "--resize-battery", "0.5:2",
                         "--format", "json", "--top", "1")
    row = json.loads(out)[0]
    assert row["binding"] == "max-tjt" and row["tjt_h"] == pytest.approx(20.0, rel=1e-9)


def test_design_nothing_feasible_says_which_limit(cli):
    status, out, _ = cli("design", "--max-tjt", "5")
    assert status == 1
    assert "--max-tjt excludes everything: it would have to be at least 13.99 h" in out
    status, out, _ = cli("design", "--budget", "500", "--objective", "cost", "--panel-model", "paper")
    assert status == 1 and "--budget excludes everything: it would have to be at least 1800 USD" in out


@pytest.mark.parametrize("argv, needle", [
    (["design", "--resize-battery", "2:1"], "0 <= LO <= HI"),
    (["design", "--resize-battery", "a:b"], "is not LO:HI"),
    (["design", "--objective", "energy"], "unbounded in the number of drones"),
    (["design", "--distance", "0"], "out of range"),
    (["design", "--payload", "-1"], "out of range"),
    (["design", "--cells", "/nonexistent.csv"], "no such cells catalog file"),
    (["design", "--reserve", "1.5"], "--reserve 1.5: allowed"),
])
def test_design_bad_input(cli, argv, needle):
    status, out, err = cli(*argv)
    assert status == 2 and out == "" and needle in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_design_radio_bound_and_hovering_relays(cli):
    from optim.model import radio as link

    status, out, _ = cli("design", "--radio", "default", "--format", "json", "--top", "1")
    ground = json.loads(out)[0]
    reach = float(link.radio_range_for("default", "ground", 0.3))
    assert ground["hop_limit"] == "radio" and ground["hops"] == int(-(-100e3 // reach))
    status, out, _ = cli("design", "--radio", "default", "--relay", "hover", "--format", "json", "--top", "1")
    hover = json.loads(out)[0]
    assert hover["hops"] < ground["hops"] and hover["tjt_h"] < ground["tjt_h"]
    assert 0 < hover["hover_endurance_h"] < 1.0  # minutes, on the energy left on arrival
    status, out, err = cli("design", "--radio", "default", "--radio-range-km", "5")
    assert status == 2 and "give one of them" in err


def test_design_payload_reading_matches_rank(cli):
    """design and rank read a payload the same way (default speed): Mantis Q, 0.2 kg, 100 km."""
    for model, hours in (("speed", 20.88), ("time", 20.30)):
        status, out, _ = cli("design", "--payload", "0.2", "--payload-model", model, "--format", "json", "--top", "1", "--panel-model", "paper")
        design = json.loads(out)[0]
        status, out, _ = cli("rank", "--payload", "0.2", "--payload-model", model, "--format", "json")
        rank = json.loads(out)[0]
        assert design["drone"] == rank["drone"] == "Yuneec Mantis Q" and design["hops"] == rank["hops"] == 4
        assert design["tjt_h"] == pytest.approx(rank["tjt_h"], rel=1e-12) and round(rank["tjt_h"], 2) == hours
        assert design["cost_usd"] == rank["cost_usd"]


def test_design_errors_name_the_flags(cli):
    status, out, err = cli("design", "--objective", "energy")
    assert status == 2 and err.strip() == (
        "optim design: error: --objective energy: unbounded in the number of drones (shorter hops always leave "
        "more energy); give --max-tjt, --budget or --max-hops")


def test_design_tjt_simulated_ranks_by_the_simulator(cli):
    status, out, _ = cli("design", "--tjt", "simulated", "--top", "3", "--format", "json", "--panel-model", "paper")
    rows = json.loads(out)
    assert status == 0 and [r["rank"] for r in rows] == [1, 2, 3]
    sims = [r["makespan_h"] for r in rows]
    assert sims == sorted(sims) and rows[0]["drone"] == "Yuneec Mantis Q"
    # 3 hops of D / 3 = 33.3 km at 20 m/s; each recharge refills what the hop used, E_0 (D / 3) / s with
    # s = 20 m/s x 1980 s, at P_c = 0.25 W x 100 / 15.21 (cell 25, seed note 1); with t_c >= (n - 1) f the
    # one-airborne schedule never delays the lead (optim.model.schedule), so the makespan is
    # D / v + 2 E_0 (D / 3) / (s P_c), computed here independently of the simulator
    e0 = 2.8 * 3.7 * 3600.0
    expected = 100e3 / 20.0 + 2 * e0 * (100e3 / 3) / (20.0 * 1980.0) / (0.25 * 100.0 / 15.21)
    assert rows[0]["makespan_h"] * 3600.0 == pytest.approx(expected, rel=1e-12)  # event times: rounding only


@pytest.mark.parametrize("flags, line", [
    # said "azimuth 360: allowed: 0-360 deg" (360 refused, under its own range) without the flag
    (["--tilt", "30", "--azimuth", "360"], "optim design: error: --azimuth 360: allowed: [0, 360) deg clockwise"),
    (["--tilt", "120"], "optim design: error: --tilt 120: allowed: [0, 90] deg from horizontal"),
])
def test_weather_panel_orientation_out_of_range_names_the_flag(cli, flags, line):
    status, out, err = cli("design", "--sun", "weather", "--weather", "sand-point", "--start", "2025-06-21T06:00Z",
                           *flags)
    assert status == 2 and out == "" and err.count("\n") == 1 and err.startswith(line), err


SIM = ["simulate", "--drone", "24", "--cell", "25", "--distance", "50"]
CLEAR_START = ["--sun", "clear-sky", "--site", "45,10", "--start", "2025-06-21T06:00Z"]


@pytest.mark.parametrize("argv, line", [
    # each was accepted and did nothing: the table answered a question the user did not ask
    (["design", "--tilt", "30"], "optim design: error: --tilt 30: only with --sun clear-sky or weather"),
    (SIM + ["--tilt", "30"], "optim simulate: error: --tilt 30: only with --sun clear-sky or weather"),
    (SIM + ["--sun", "series", "--irradiance-csv", "s.csv", "--tilt", "30"],
     "optim simulate: error: --tilt 30: only with --sun clear-sky or weather"),
    (["design", *CLEAR_START, "--quantile", "0.5"], "optim design: error: --quantile 0.5: only with --start-window"),
    (SIM + [*CLEAR_START, "--quantile", "0.5"], "optim simulate: error: --quantile 0.5: only with --start-window"),
    (["design", *CLEAR_START, "--start-step", "daily"],
     "optim design: error: --start-step daily: only with --start-window"),
    # the areas beside a range or tiles, a panel mass or price beside the paper's massless free panel,
    # the link budget's options without a radio: each answered as if it had not been given
    (["design", "--panel-area-range", "50:200", "--panel-area", "300"],
     "optim design: error: --panel-area-range 50:200: replaces --panel-area: give one of them"),
    (["design", "--panel-tiles", "4", "--panel-area", "300"],
     "optim design: error: --panel-tiles: replaces --panel-area: give one of them"),
    (["design", "--panel-model", "paper", "--areal-density", "3"],
     "optim design: error: --areal-density 3.0: applies to the catalog panel"),
    (["design", "--panel-model", "paper", "--panel-price", "0"],
     "optim design: error: --panel-price 0.0: applies to the catalog panel"),
    (["design", "--relay", "hover"], "optim design: error: --relay hover: applies to the link budget: add --radio"),
    (["design", "--hover-height", "50"], "optim design: error: --hover-height 50.0: applies to the link budget"),
    (["design", "--antenna-height", "1"], "optim design: error: --antenna-height 1.0: applies to the link budget"),
])
def test_a_real_sun_option_that_would_do_nothing_is_refused(cli, tmp_path, argv, line):
    (tmp_path / "s.csv").write_text("time,ghi_W_m2\n2025-06-21T00:00Z,0\n2025-06-21T12:00Z,800\n")
    argv = [str(tmp_path / a) if a == "s.csv" else a for a in argv]
    status, out, err = cli(*argv)
    assert status == 2 and out == "" and err.count("\n") == 1 and err.startswith(line), err


def test_the_options_refused_alone_still_count_where_they_apply(cli):
    """--antenna-height and --hover-height change the radio's reach, --panel-area the areas tried: each is
    read where it applies (the refusals above are not a blanket one)."""
    from optim.model import radio as link

    def best(*argv):
        status, out, _ = cli("design", *argv, "--format", "json", "--top", "1")
        assert status == 0
        return json.loads(out)[0]

    for argv, relay, antenna, hover in (
            (["--antenna-height", "2"], "ground", 2.0, 100.0), (["--relay", "hover", "--hover-height", "50"], "hover", 0.3, 50.0)):
        row = best("--radio", "default", *argv)
        reach = float(link.radio_range_for("default", relay, antenna, hover))
        assert row["hops"] == int(-(-100e3 // reach)), argv
    assert best("--panel-area", "300")["panel_area_cm2"] == 300


def test_a_year_of_hourly_starts_is_refused_in_one_line(cli, journeys):
    """The command of the report (a year of hourly starts, every design): still running after 5 min at
    9.4 GB; then refused once the hops of every drone were bounded (its smallest n over the 8760 starts,
    225 x 8760 journeys); now refused from a lower bound of the count, after the journeys of a few rows."""
    from optim.design import hop_bound

    status, out, err = cli("design", "--sun", "clear-sky", "--site", "45,10", "--start-window", "2025-01-01:2025-12-31")
    assert 0 < journeys[0] <= hop_bound.PROBE_ROWS * 8760
    *progress, err = err.splitlines(keepends=True)  # a progress line only on a busy machine (over 3 s)
    assert all(line.startswith("design: ") and "(hop bound)" in line for line in progress), progress
    assert status == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith("optim design: error: --start-window 2025-01-01:2025-12-31: 8760 hourly starts x at least "), err
    assert err.endswith("design-starts, more than the limit 2e+07; give --start-step daily or a shorter window\n"), err
    assert "Traceback" not in err


# ---- progress on stderr for a long real-sun search ---------------------------------------------------
DAY_WINDOW = ["design", "--sun", "clear-sky", "--site", "45,10", "--start-window", "2025-09-01:2025-09-01",
              "--distance", "40", "--max-hops", "12"]


def test_a_long_search_writes_progress_lines_on_stderr_and_stdout_is_unchanged(cli, monkeypatch):
    """Made "long" by a zero interval: a line per block of journeys and a summary, on stderr only; the
    same search at the default interval (3 s, the catalogs and the sun already loaded) writes none."""
    from optim.cli import design
    from optim.design import robust

    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 24 * 200)
    monkeypatch.setattr(design, "PROGRESS_EVERY_S", 0.0)
    status, out, err = cli(*DAY_WINDOW)
    monkeypatch.setattr(design, "PROGRESS_EVERY_S", 3.0)
    status_quick, quick_out, quick_err = cli(*DAY_WINDOW)
    assert status == status_quick == 0 and quick_err == "" and out == quick_out
    lines = err.splitlines()
    assert len(lines) >= 4 and all(line.startswith("design: ") for line in lines)
    assert re.fullmatch(r"design: [\d,]+/[\d,]+ design-starts \(journeys\), [\d,]+ design-starts/s, \d+ s left",
                        lines[0]), lines[0]
    assert re.fullmatch(r"design: [\d,]+ design-starts in [\d.]+ s, [\d,]+ design-starts/s", lines[-1]), lines[-1]
    total = lines[-1].split()[1]
    assert lines[-2].startswith(f"design: {total}/{total} design-starts")
    monkeypatch.setattr(design, "PROGRESS_EVERY_S", 0.0)
    status, json_out, json_err = cli(*DAY_WINDOW, "--format", "json")
    assert json.loads(json_out) and json_err.startswith("design: ")  # the JSON on stdout stays clean


def test_quiet_turns_the_progress_lines_off_and_leaves_stdout_as_it_was(cli, monkeypatch):
    """The search that writes progress lines at a zero interval writes none with --quiet; stdout is the same
    in table and JSON; the API's default (progress=None) is as silent as --quiet."""
    import optim
    from optim.cli import design
    from optim.design import robust

    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 24 * 200)
    monkeypatch.setattr(design, "PROGRESS_EVERY_S", 0.0)
    for fmt in ("table", "json"):
        status, out, err = cli(*DAY_WINDOW, "--format", fmt)
        status_quiet, quiet_out, quiet_err = cli(*DAY_WINDOW, "--format", fmt, "--quiet")
        assert status == status_quiet == 0 and out == quiet_out
        assert err.startswith("design: ") and quiet_err == ""
    seen = []
    optim.run_design(sun="clear-sky", site="45,10", start_window="2025-09-01:2025-09-01", distance_km=40, max_hops=12,
                     progress=seen.append)
    assert seen and seen[-1].final  # the API reports when asked ...
    import inspect

    assert inspect.signature(optim.run_design).parameters["progress"].default is None  # ... and is silent by default


def test_no_progress_for_a_constant_sun_or_a_single_start(cli, monkeypatch):
    from optim.cli import design

    monkeypatch.setattr(design, "PROGRESS_EVERY_S", 3.0)
    assert cli("design", "--distance", "40", "--max-hops", "12")[2] == ""
    assert cli("design", "--sun", "clear-sky", "--site", "45,10", "--start", "2025-06-21T06:00Z", "--distance", "40",
               "--max-hops", "12")[2] == ""


def test_progress_lines_are_quiet_for_short_work():
    """optim.progress.Lines with quiet_if_short: the summary only after a progress line."""
    import io

    from optim.design.progress import DesignProgress
    from optim.progress import Lines

    stream = io.StringIO()
    short = Lines(stream, every_s=60.0, quiet_if_short=True)
    short(DesignProgress(10, 20, 0.1))
    short(DesignProgress(20, 20, 0.2, final=True))
    assert stream.getvalue() == ""
    long = Lines(stream, every_s=0.0, quiet_if_short=True)
    long(DesignProgress(10, 20, 1.0))
    long(DesignProgress(20, 20, 2.0, final=True))
    assert stream.getvalue() == ("design: 10/20 design-starts (journeys), 10 design-starts/s, 1 s left\n"
                                 "design: 20 design-starts in 2.0 s, 10 design-starts/s\n")
