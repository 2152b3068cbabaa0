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
    assert len(skipped) == 15 and all(
        r["rank"] is None and r["reason"] == "speed_kmh unknown (Table 1 gap): flight range unknown" for r in skipped)
    unpriced = [r for r in rows if r["status"] == "ok" and r["cost_usd"] is None]
    assert len(unpriced) == 39 - 5


def test_rank_with_limits_marks_infeasible_with_reason(cli):
    status, out, _ = cli("rank", "--format", "json", "--max-tjt", "30", "--budget", "4000")
    rows = [r for r in json.loads(out) if r["status"] != "skipped"]
    feasible = [r["drone"] for r in rows if r["feasible"]]
    assert feasible == ["Yuneec Mantis Q", "Overmax OV-X-Bee Drone 2.4"]  # 1800 and 3750 USD, < 30 h
    hubsan = next(r for r in rows if r["drone"] == "Hubsan X4 H107D")
    assert not hubsan["feasible"] and hubsan["reason"] == "cost above budget" and hubsan["cost_usd"] > 4000
    mambo = next(r for r in rows if r["drone"] == "Parrot Mambo Mission")
    assert mambo["status"] == "infeasible" and mambo["reason"] == "TJT above max_tjt"
    assert round(mambo["tjt_h"], 2) == 31.56
    fimi = next(r for r in rows if r["drone"] == "XIAOMI FIMI A3")
    assert fimi["reason"] == "TJT above max_tjt" and fimi["tjt_h"] > 30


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
    assert not rows["light lifter"]["feasible"]
    assert rows["light lifter"]["reason"] == "payload above max_payload_kg (the lift limit; Eq. 8 would still give a range)"
    # the paper applies Eq. 8 regardless: the range is still reported
    assert rows["light lifter"]["range_km"] == pytest.approx(12 * 0.5 / 0.7)
    assert rows["no mass"]["status"] == "skipped" and rows["no mass"]["reason"].startswith("mass_kg unknown: ")


def test_select_paper_flow(cli):
    status, out, _ = cli("select", "--format", "json")
    doc = json.loads(out)
    steps = {s["step"]: s for s in doc["steps"]}
    assert steps[1]["best_cell"]["cell_id"] == 25
    assert steps[3]["within_limit"] == ["Yuneec Mantis Q", "Hubsan X4 H107D", "Overmax OV-X-Bee Drone 2.4"]  # Table 4
    assert [c["drone"] for c in steps[6]["costs"]] == ["Yuneec Mantis Q", "Overmax OV-X-Bee Drone 2.4", "Hubsan X4 H107D"]
    # consistency check: 3 drones x the Table 8 price the catalog was filled from
    assert steps[7]["recommendation"]["drone"] == "Yuneec Mantis Q" and steps[7]["recommendation"]["cost_usd"] == 1800
    status, out, _ = cli("select", "--payload", "0.2", "--max-tjt", "68", "--format", "json")
    steps = {s["step"]: s for s in json.loads(out)["steps"]}
    # Table 9: 2400, 2400, 2700 USD; the tie is broken by the shorter TJT. The costs are a consistency
    # check (the catalog prices come from Tables 8-9); the hop counts and the order are the evidence.
    assert [(c["drone"], c["cost_usd"]) for c in steps[6]["costs"]] == [
        ("Yuneec Mantis Q", 2400), ("Hubsan H501A", 2400), ("Overmax X-Bee Drone 8.0", 2700)]
    assert steps[7]["recommendation"]["drone"] == "Yuneec Mantis Q"


def test_select_json_records_the_charging_cost_it_used(cli):
    """Its "inputs" listed every option but --charging-cost: a JSON of a 0 USD charging system read as the paper's."""
    status, out, _ = cli("select", "--charging-cost", "0", "--format", "json")
    doc = json.loads(out)
    assert status == 0 and doc["inputs"]["charging_cost_usd"] == 0
    # Table 8's chains without their ~100 USD charging systems: 3 Mantis Q 1800 - 300, 25 OV-X-Bee 2.4 3750 - 2500
    costs = {c["drone"]: c["cost_usd"] for c in doc["steps"][5]["costs"]}
    assert costs["Yuneec Mantis Q"] == 1800 - 3 * 100 and costs["Overmax OV-X-Bee Drone 2.4"] == 3750 - 25 * 100
    assert doc["steps"][6]["recommendation"]["drone"] == "Overmax OV-X-Bee Drone 2.4"


def test_select_table_output(cli):
    status, out, _ = cli("select", "--budget", "1000")
    assert status == 0 and "Step 7: no drone satisfies both the time limit and the budget." in out


@pytest.mark.parametrize("argv, message", [
    (["rank", "--cell", "99"], "optim rank: error: --cell 99: no such cell; allowed: 1-25"),
    (["rank", "--distance", "0"], "optim rank: error: argument --distance: 0 is out of range: allowed > 0 "
                                  "(see 'optim rank --help')"),
    (["rank", "--distance", "-5"], "optim rank: error: argument --distance: -5 is out of range: allowed > 0 "
                                   "(see 'optim rank --help')"),
    (["rank", "--payload", "-0.1"], "optim rank: error: argument --payload: -0.1 is out of range: allowed >= 0 "
                                    "(see 'optim rank --help')"),
    (["rank", "--distance", "abc"], "optim rank: error: argument --distance: 'abc' is not a number "
                                    "(see 'optim rank --help')"),
    (["rank", "--hops", "round"], "optim rank: error: argument --hops: invalid choice: 'round' "
                                  "(choose from 'ceil', 'paper') (see 'optim rank --help')"),
    (["rank", "--drones", "/nonexistent/d.csv"], "optim rank: error: /nonexistent/d.csv: no such drones catalog "
                                                 "file; expected an existing UTF-8 CSV file"),
    (["select", "--max-tjt", "0"], "optim select: error: argument --max-tjt: 0 is out of range: allowed > 0 "
                                   "(see 'optim select --help')"),
])
def test_bad_cli_input_one_line_exit_2(cli, argv, message):
    status, out, err = cli(*argv)
    assert status == 2 and out == ""
    assert err.strip() == message  # the whole line: one line, names the option, says what is allowed


def test_bad_catalog_through_cli_writes_nothing(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# catalog: drones\n# version: 1\ndrone_id,model,battery_capacity_mAh,battery_voltage_V,"
                   "flight_time_min,source\n1,a,NaN,3.7,10,x\n", encoding="utf-8")
    before = set(tmp_path.iterdir())
    status, out, err = cli("rank", "--drones", bad)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert "bad.csv:4: column battery_capacity_mAh: 'NaN' is not finite" in err
    assert set(tmp_path.iterdir()) == before
