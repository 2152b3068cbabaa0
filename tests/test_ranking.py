"""optim rank and optim select: outputs, limits, skipped drones and bad input."""

import json

import pytest


def test_rank_json_fields_and_table3_winner(cli):
    status, out, err = cli("rank", "--format", "json", "--hops", "paper")
    assert status == 0 and err == ""
    rows = json.loads(out)
    assert len(rows) == 54
    for key in ("rank", "drone_id", "drone", "hops", "range_km", "tjt_h", "cost_usd", "feasible", "reason"):
        assert key in rows[0]
    assert rows[0]["drone"] == "Yuneec Mantis Q" and round(rows[0]["tjt_h"], 2) == 13.99 and rows[0]["rank"] == 1
    skipped = [r for r in rows if r["status"] == "skipped"]
    assert len(skipped) == 15 and all(r["rank"] is None and "speed" in r["reason"] for r in skipped)
    unpriced = [r for r in rows if r["status"] == "ok" and r["cost_usd"] is None]
    assert len(unpriced) == 39 - 5


def test_rank_with_limits_marks_infeasible_with_reason(cli):
    status, out, _ = cli("rank", "--format", "json", "--max-tjt", "30", "--budget", "4000")
    rows = [r for r in json.loads(out) if r["status"] != "skipped"]
    feasible = [r["drone"] for r in rows if r["feasible"]]
    assert feasible == ["Yuneec Mantis Q", "Overmax OV-X-Bee Drone 2.4"]  # 1800 and 3750 USD, < 30 h
    hubsan = next(r for r in rows if r["drone"] == "Hubsan X4 H107D")
    assert not hubsan["feasible"] and "above --budget 4000 USD" in hubsan["reason"]
    mambo = next(r for r in rows if r["drone"] == "Parrot Mambo Mission")
    assert "TJT 31.56 h above --max-tjt 30 h" in mambo["reason"]
    fimi = next(r for r in rows if r["drone"] == "XIAOMI FIMI A3")
    assert "above --max-tjt" in fimi["reason"]


def test_rank_sort_cost_and_csv(cli):
    status, out, _ = cli("rank", "--sort", "cost", "--format", "csv")
    lines = out.strip().splitlines()
    assert lines[0].startswith("rank,drone_id,drone")
    assert [l.split(",")[2] for l in lines[1:4]] == ["Yuneec Mantis Q", "Hubsan H501A", "Overmax X-Bee Drone 8.0"]


def test_payload_without_mass_is_skipped_and_lift_limit_is_infeasible(cli, tmp_path):
    cat = tmp_path / "d.csv"
    cat.write_text("# catalog: drones\n# version: test\n"
                   "drone_id,model,battery_capacity_mAh,battery_voltage_V,flight_time_min,speed_kmh,mass_kg,max_payload_kg,source\n"
                   "1,light lifter,2000,7.4,20,36,0.5,0.1,test\n2,strong,2000,7.4,20,36,0.5,1.0,test\n"
                   "3,no mass,2000,7.4,20,36,,,test\n", encoding="utf-8")
    status, out, _ = cli("rank", "--drones", cat, "--payload", "0.2", "--format", "json")
    rows = {r["drone"]: r for r in json.loads(out)}
    assert rows["strong"]["feasible"] and rows["strong"]["rank"] == 1
    assert not rows["light lifter"]["feasible"] and "lift limit" in rows["light lifter"]["reason"]
    # the paper applies Eq. 8 regardless: the range is still reported
    assert rows["light lifter"]["range_km"] == pytest.approx(12 * 0.5 / 0.7)
    assert rows["no mass"]["status"] == "skipped" and "mass unknown" in rows["no mass"]["reason"]


def test_select_paper_flow(cli):
    status, out, _ = cli("select", "--format", "json")
    doc = json.loads(out)
    steps = {s["step"]: s for s in doc["steps"]}
    assert steps[1]["best_cell"]["cell_id"] == 25
    assert steps[3]["within_limit"] == ["Yuneec Mantis Q", "Hubsan X4 H107D", "Overmax OV-X-Bee Drone 2.4"]  # Table 4
    assert [c["drone"] for c in steps[6]["costs"]] == ["Yuneec Mantis Q", "Overmax OV-X-Bee Drone 2.4", "Hubsan X4 H107D"]
    assert steps[7]["recommendation"]["drone"] == "Yuneec Mantis Q" and steps[7]["recommendation"]["cost_usd"] == 1800
    status, out, _ = cli("select", "--payload", "0.2", "--max-tjt", "68", "--format", "json")
    steps = {s["step"]: s for s in json.loads(out)["steps"]}
    # Table 9: 2400, 2400, 2700 USD; the tie is broken by the shorter TJT
    assert [(c["drone"], c["cost_usd"]) for c in steps[6]["costs"]] == [
        ("Yuneec Mantis Q", 2400), ("Hubsan H501A", 2400), ("Overmax X-Bee Drone 8.0", 2700)]
    assert steps[7]["recommendation"]["drone"] == "Yuneec Mantis Q"


def test_select_table_output(cli):
    status, out, _ = cli("select", "--budget", "1000")
    assert status == 0 and "Step 7: no drone satisfies both the time limit and the budget." in out


@pytest.mark.parametrize("argv, needle", [
    (["rank", "--cell", "99"], "--cell 99: no such cell; allowed: 1-25"),
    (["rank", "--distance", "0"], "--distance: argument --distance: 0 is out of range"),
    (["rank", "--distance", "-5"], "out of range"),
    (["rank", "--payload", "-0.1"], "--payload"),
    (["rank", "--distance", "abc"], "'abc' is not a number"),
    (["rank", "--hops", "round"], "invalid choice: 'round'"),
    (["rank", "--drones", "/nonexistent/d.csv"], "/nonexistent/d.csv: no such drones catalog file"),
    (["select", "--max-tjt", "0"], "--max-tjt"),
])
def test_bad_cli_input_one_line_exit_2(cli, argv, needle):
    status, out, err = cli(*argv)
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert needle.split(": argument")[0].split(":")[0] in err or needle in err, err


def test_bad_catalog_through_cli_writes_nothing(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# catalog: drones\n# version: 1\ndrone_id,model,battery_capacity_mAh,battery_voltage_V,"
                   "flight_time_min,source\n1,a,NaN,3.7,10,x\n", encoding="utf-8")
    before = set(tmp_path.iterdir())
    status, out, err = cli("rank", "--drones", bad)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert "bad.csv:4: column battery_capacity_mAh: 'NaN' is not finite" in err
    assert set(tmp_path.iterdir()) == before
