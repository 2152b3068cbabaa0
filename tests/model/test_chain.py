"""The chain model of the selection paper (Eqs. 1-11) against its printed tables."""

import numpy as np
import pytest

from optim.model import chain
from optim.design.ranking import best_cell, rank_drones

D = 100e3


def _tjt_by_drone(drones, cells, payload=0.0, **kw):
    r = rank_drones(drones, best_cell(cells), D, payload, **kw)
    return r[r["status"] != "skipped"].set_index("drone")


def test_table3_all_39_tjt_to_the_printed_digit_with_paper_rule(drones, cells, published):
    rows = published[(published["table"] == "3") & (published["quantity"] == "tjt_h")]
    printed = rows.set_index("drone")["value"].astype(float)
    got = _tjt_by_drone(drones, cells, hops="paper")["tjt_h"]
    assert len(printed) == 39 and set(got.index) == set(printed.index)
    # Table 3 prints TJT to 0.01 h: the toolkit's value must round to the printed one.
    diff = (got[printed.index] - printed).abs()
    assert diff.max() <= 0.005 + 1e-9, diff.sort_values().tail()


def test_ceil_rule_differs_exactly_for_ranges_that_divide_100km(drones, cells):
    paper = _tjt_by_drone(drones, cells, hops="paper")
    ceil = _tjt_by_drone(drones, cells, hops="ceil")
    q = D / (paper["range_km"] * 1e3)
    divides = np.isclose(q, np.round(q), rtol=1e-9, atol=0)
    differ = ~np.isclose(paper["tjt_h"], ceil.loc[paper.index, "tjt_h"], rtol=1e-12, atol=0)
    assert set(paper.index[divides]) == {"Overmax OV-X-Bee Drone 2.4", "Parrot Mambo Mission", "JJRC X9",
                                         "Goclever Drone Predator FPV"}
    assert (divides == differ).all()
    # ... each by exactly one charging time
    delta = paper.loc[divides, "tjt_h"] - ceil.loc[paper.index[divides], "tjt_h"]
    assert np.allclose(delta, paper.loc[divides, "charge_time_h"], rtol=1e-12)


@pytest.mark.parametrize("table", ["4", "5"])
def test_tables_4_5(drones, cells, published, table):
    got = _tjt_by_drone(drones, cells, hops="paper")
    rows = published[published["table"] == table].pivot(index="drone", columns="quantity", values="value")
    mass = drones.set_index("model")["mass"]
    for drone, row in rows.iterrows():
        assert abs(got.loc[drone, "tjt_h"] - row["tjt_h"]) <= 0.005 + 1e-9
        assert abs(got.loc[drone, "battery_Wh"] - row["battery_Wh"]) <= 0.005 + 1e-9
        assert abs(got.loc[drone, "range_km"] - row["range_km"]) <= 0.005 + 1e-9
        # consistency check, not evidence: the catalog masses were filled from Tables 4-7 of [1]
        assert mass[drone] == pytest.approx(row["mass_kg"])


@pytest.mark.parametrize("table", ["6", "7"])
def test_tables_6_7_with_payload_speed_reading(drones, cells, published, table):
    got = _tjt_by_drone(drones, cells, 0.2, hops="ceil", payload_model="speed")
    time_model = _tjt_by_drone(drones, cells, 0.2, hops="ceil", payload_model="time")
    rows = published[published["table"] == table].pivot(index="drone", columns="quantity", values="value")
    for drone, row in rows.iterrows():
        # TJT printed to 0.01 h; range printed to 0.01 km
        assert abs(got.loc[drone, "tjt_h"] - row["tjt_h"]) <= 0.005 + 1e-9, drone
        assert abs(got.loc[drone, "range_km"] - row["range_km"]) <= 0.005 + 1e-9, drone
        # the 'time' reading (text of Section 4) has the same n_p but misses the printed TJT
        assert time_model.loc[drone, "hops"] == got.loc[drone, "hops"]
        assert abs(time_model.loc[drone, "tjt_h"] - row["tjt_h"]) > 0.2


def test_table6_known_mass_ranking_top3_and_table7_bottom3(drones, cells):
    got = _tjt_by_drone(drones, cells, 0.2).sort_values("tjt_h")
    assert got.index[:3].tolist() == ["Yuneec Mantis Q", "Hubsan H501A", "Overmax X-Bee Drone 8.0"]
    assert got.index[-3:].tolist()[::-1] == ["DJI Ryze Tello", "Syma X8 PRO", "Yuneec Breeze"]


@pytest.mark.parametrize("table, payload", [("8", 0.0), ("9", 0.2)])
def test_tables_8_9_hops_and_cost(drones, cells, published, table, payload):
    """The hop counts are evidence (Eqs. 2 and 10 of [1]); the costs are a consistency check: the
    catalog prices were filled from the c0 of Tables 8-9, so only n x c0 (Eq. 11) is tested."""
    got = _tjt_by_drone(drones, cells, payload, hops="ceil")
    rows = published[published["table"] == table].pivot(index="drone", columns="quantity", values="value")
    for drone, row in rows.iterrows():
        assert got.loc[drone, "hops"] == row["hops"]
        assert got.loc[drone, "cost_usd"] == pytest.approx(row["hops"] * row["c0_usd"])
        if drone == "Overmax OV-X-Bee Drone 2.4":  # the misprint: 25 x 150 = 3750, printed 3700
            assert row["cost_usd"] == 3700 and got.loc[drone, "cost_usd"] == 3750
        else:
            assert got.loc[drone, "cost_usd"] == row["cost_usd"]


def test_section4_payload_examples(drones, published):
    rows = published[published["table"] == "section4"].set_index("drone")["value"]
    mass = drones.set_index("model")["mass"]
    for drone, km in rows.items():
        reduced = 100 * (1 - chain.range_reduction(mass[drone], 0.2))
        assert round(float(reduced)) == km  # printed to 1 km


def test_robust_ceil_against_float_noise():
    # 23.33.. km x 0.5 / 0.7 covers 100 km in exactly 6 hops (Table 9)
    hop = 70 / 3.6 * 20 * 60 * 0.5 / 0.7
    assert chain.hop_count(100e3, hop) == 6
    assert chain.hop_count(100e3, hop, "paper") == 7
    assert chain.hop_count(100e3, 100e3 / 6 * (1 + 1e-12)) == 6
    assert chain.hop_count(100e3, 100e3 / 6 * (1 - 1e-12)) == 6
    assert chain.hop_count(100e3, 100e3 / 6 * (1 - 1e-6)) == 7
    assert chain.hop_count(100e3, 3e3 * 0.999) == 34


def test_bare_ceil_would_be_wrong_on_catalog_drones(drones):
    # Goclever: 40 km/h x 10 min covers 100 km in 15 hops, but 100 km / s = 15.000000000000002
    # in floating point; Overmax 2.4: 24.999999999999996 (seed note 2).
    s = drones.set_index("model")["flight_range"]
    q_goclever = 100e3 / s["Goclever Drone Predator FPV"]
    q_overmax = 100e3 / s["Overmax OV-X-Bee Drone 2.4"]
    assert np.ceil(q_goclever) == 16 and np.floor(q_overmax) + 1 == 25  # the naive answers
    assert chain.hop_count(100e3, s["Goclever Drone Predator FPV"]) == 15
    assert chain.hop_count(100e3, s["Overmax OV-X-Bee Drone 2.4"], "paper") == 26


def test_hop_count_matches_independent_integer_arithmetic():
    rng = np.random.default_rng(1)
    num = rng.integers(1, 500, 2000)
    den = rng.integers(1, 60, 2000)
    hop_length = 1000.0 * den / 7.0
    distance = 1000.0 * num / 7.0
    expected = -(-num // den)  # exact integer ceiling
    assert (chain.hop_count(distance, hop_length) == expected).all()
    assert (chain.hop_count(distance, hop_length, "paper") == num // den + 1).all()


def test_grid_broadcasts_over_all_axes(drones, cells):
    g = chain.chain_grid(drones, cells, [50e3, 100e3], [0.0, 0.1, 0.2])
    assert len(g) == 54 * 25 * 2 * 3
    one = g[(g["drone_id"] == 24) & (g["cell_id"] == 25) & (g["distance"] == 100e3) & (g["payload"] == 0.2)].iloc[0]
    # derived by hand from the datasheet of Table 1 of [1] (Mantis Q: 2800 mAh, 3.70 V, 33 min,
    # 72 km/h, 0.480 kg from Table 4) and cell 25 (0.25 W on 39 x 39 mm, seed note 1), speed reading:
    # r = 0.48 / 0.68, n = ceil(100 km / (20 m/s x r x 1980 s)) = 4 (Eq. 10),
    # TJT = D / (20 r) + 3 x 2.8 x 3.7 x 3600 J / (0.25 x 100 / 15.21 W)            (Eq. 3)
    r = 0.48 / 0.68
    p_c = 0.25 * 100.0 / 15.21
    expected = 100e3 / (20.0 * r) + 3 * 2.8 * 3.7 * 3600.0 / p_c
    assert one["hops"] == 4
    assert one["tjt"] == pytest.approx(expected, rel=1e-12)  # same arithmetic, different order: rounding only
    assert one["tjt"] / 3600 == pytest.approx(20.88, abs=0.005)  # Table 6 of [1] prints 20.88 h
    assert set(g["status"]) == {"ok", "skipped"}


def test_bad_rule_names_the_option():
    from optim.errors import InputError

    with pytest.raises(InputError) as err:
        chain.hop_count(1.0, 1.0, "round")
    assert str(err.value) == "hops 'round': allowed: ceil|paper"
    with pytest.raises(InputError) as err:
        chain.payload_flight(1.0, 1.0, 1.0, "mass")
    assert str(err.value) == "payload_model 'mass': allowed: speed|time"


def test_feasibility_table_precedence_and_codes():
    """One table: the first rule that applies gives status and reason; the kernels' int codes agree."""
    from optim.model import feasibility

    masks = feasibility.catalog_masks(speed=[10.0, np.nan, 10.0, 10.0, 10.0], mass=[1.0, 1.0, np.nan, 1.0, 1.0],
                                      max_payload=[np.nan, np.nan, np.nan, 0.1, 0.1],
                                      max_takeoff_mass=[np.nan, np.nan, np.nan, 1.1, np.nan], payload=0.2)
    masks.update(feasibility.limit_masks(tjt=[1.0, 1.0, 1.0, 1.0, 5.0], max_tjt=2.0))
    status, reason = feasibility.classify(masks)
    assert status.tolist() == ["ok", "skipped", "skipped", "infeasible", "infeasible"]
    assert reason.tolist() == ["", feasibility.REASONS["no_speed"], feasibility.REASONS["no_mass"],
                               feasibility.REASONS["over_lift"], feasibility.REASONS["over_lift"]]
    codes = feasibility.status_code(masks)
    assert [feasibility.STATUS_NAMES[c] for c in codes] == status.tolist()
    # no reason names a command-line flag
    assert not any("--" in r.reason for r in feasibility.RULES)


def test_lift_unverified_is_the_lowest_rule_and_codes_agree():
    """Above 0.2 kg without a lift limit: 'lift unverified' unless a harder rule applies first."""
    from optim.model import feasibility

    masks = feasibility.catalog_masks(speed=10.0, mass=1.0, max_payload=[np.nan, np.nan, 1.0, np.nan],
                                      max_takeoff_mass=[np.nan, np.nan, np.nan, 1.1], payload=[0.2, 0.5, 0.5, 0.5])
    masks.update(feasibility.limit_masks(tjt=[1.0, 5.0, 1.0, 1.0], max_tjt=2.0))
    status, reason = feasibility.classify(masks)
    assert status.tolist() == ["ok", "infeasible", "ok", "infeasible"]  # TJT first; a known lift limit decides
    assert reason.tolist()[1] == feasibility.REASONS["over_max_tjt"]
    masks.pop("over_max_tjt")
    status, reason = feasibility.classify(masks)
    assert status.tolist() == ["ok", "lift unverified", "ok", "infeasible"]
    assert reason[1] == feasibility.REASONS["lift_unverified"]
    assert [feasibility.STATUS_NAMES[c] for c in feasibility.status_code(masks)] == status.tolist()


def test_rank_marks_absurd_payloads_lift_unverified(drones, cells):
    """The issue's `optim rank --distance 42 --payload 150`: no drone of the catalog gives a lift limit,
    so every evaluated one is lift unverified; the paper's 0.2 kg keeps Tables 6-9 ok."""
    heavy = rank_drones(drones, best_cell(cells), 42e3, 150.0)
    evaluated = heavy[heavy["status"] != "skipped"]
    assert len(evaluated) > 0 and (evaluated["status"] == "lift unverified").all() and not evaluated["feasible"].any()
    paper = rank_drones(drones, best_cell(cells), D, 0.2)
    assert (paper.loc[paper["status"] != "skipped", "status"] == "ok").all()


def test_rank_limit_precedes_lift_unverified(drones, cells):
    """The feasibility table's order in rank: a limit the user set is reported before 'lift unverified'."""
    from optim.model import feasibility

    r = rank_drones(drones, best_cell(cells), 42e3, 150.0, max_tjt=100 * 3600.0)
    evaluated = r[r["status"] != "skipped"]
    over = evaluated["tjt_h"] > 100
    assert over.any() and (evaluated.loc[over, "reason"] == feasibility.REASONS["over_max_tjt"]).all()
    assert (evaluated.loc[~over, "status"] == "lift unverified").all()
