"""Table 3 of the selection paper [S]: its "No. by flight time / battery / range / speed" columns.

The paper ranks the 39 drones by each parameter without saying how ties are ordered; the printed
ranks (``studies/data/selection_paper_published.csv``, quantities ``no_by_*``) are reproduced, all
156 of them, only by the tie rule ``partner``: ties by the partner parameter ascending (flight time
<-> battery capacity, flight range <-> speed), then in Table 1 order. Quick: no figures are drawn.
"""

import pandas as pd
import pytest

NAMES = ("no_by_flight_time", "no_by_battery", "no_by_range", "no_by_speed")


@pytest.fixture(scope="module")
def cell(cells):
    from optim.design.ranking import best_cell

    return best_cell(cells)


def _mismatches(t3):
    return {name: t3.loc[t3[name] != t3[f"{name}_printed"], "drone"].tolist() for name in NAMES}


def test_printed_ranks_are_transcribed_whole(published):
    # Each printed column ranks all 39 drones of Table 3 once: a permutation of 1..39.
    t3 = published[published["table"] == "3"]
    drones = set(t3.loc[t3["quantity"] == "tjt_h", "drone"])
    for name in NAMES:
        rows = t3[t3["quantity"] == name]
        assert set(rows["drone"]) == drones and len(rows) == 39, name
        assert sorted(rows["value"].astype(int)) == list(range(1, 40)), name


def test_partner_rule_reproduces_all_156_printed_ranks(selection_paper, drones, cell):
    assert selection_paper.TIES == "partner"
    t3 = selection_paper.table3(drones, cell)
    assert t3[[f"{n}_printed" for n in NAMES]].notna().all().all()
    assert _mismatches(t3) == {name: [] for name in NAMES}
    assert selection_paper.rank_matches(t3) == {name: 39 for name in NAMES}


@pytest.mark.parametrize("ties, expected", [
    ("catalog", {"no_by_flight_time": 39, "no_by_battery": 33, "no_by_range": 35, "no_by_speed": 28}),
    ("tjt", {"no_by_flight_time": 25, "no_by_battery": 35, "no_by_range": 35, "no_by_speed": 26}),
    ("alphabetical", {"no_by_flight_time": 16, "no_by_battery": 35, "no_by_range": 37, "no_by_speed": 27}),
    ("competition", {"no_by_flight_time": 19, "no_by_battery": 35, "no_by_range": 34, "no_by_speed": 24}),
    ("dense", {"no_by_flight_time": 1, "no_by_battery": 13, "no_by_range": 5, "no_by_speed": 2}),
])
def test_the_other_rules_each_miss_printed_ranks(selection_paper, drones, cell, ties, expected):
    t3 = selection_paper.table3(drones, cell, ties)
    assert selection_paper.rank_matches(t3) == expected


def test_mantis_q_by_speed_36_as_printed_not_33(selection_paper, drones, cell):
    # Four drones fly at 72 km/h (ranks 33-36). Printed: Mavic 2 Pro 33, Autel EVO 34, Phantom 4 Pro 35,
    # Mantis Q 36, i.e. by flight time 29, 30, 30, 33 min; TJT order would put the Mantis Q (TJT no. 1) first.
    rows = {}
    for ties in ("partner", "tjt"):
        t3 = selection_paper.table3(drones, cell, ties).set_index("drone")
        rows[ties] = t3.loc[t3["speed_kmh"] == 72, "no_by_speed"].sort_values().index.tolist()
    assert rows["partner"] == ["DJI Mavic 2 Pro", "Autel EVO", "DJI Phantom 4 Pro", "Yuneec Mantis Q"]
    assert rows["tjt"][0] == "Yuneec Mantis Q"


def test_each_key_of_the_partner_rule_is_needed_and_the_last_is_not_pinned(selection_paper, drones, cell):
    # Without the partner key the rule is `catalog`, which misses 21 entries (above). What the
    # partner key leaves tied are exactly two pairs of twins (same flight time, speed and so range),
    # each printed in drone-ID order, which is also their TJT and battery order: Table 3 cannot
    # tell which of these three orders the paper used for them.
    t3 = selection_paper.table3(drones, cell)
    ids = t3["drone"].map(drones.set_index("model")["drone_id"])
    frame = t3.assign(drone_id=ids)
    twins = frame[frame.duplicated(["flight_time_min", "speed_kmh"], keep=False)].sort_values("drone_id")
    assert twins["drone"].tolist() == ["uGo Sirocco", "Yuneec Breeze", "Autel EVO", "DJI Phantom 4 Pro"]
    for a, b in ((0, 1), (2, 3)):
        first, second = twins.iloc[a], twins.iloc[b]
        assert first["battery_Wh"] < second["battery_Wh"] and first["no_by_tjt"] < second["no_by_tjt"]
        for name in ("no_by_range", "no_by_speed"):
            assert first[f"{name}_printed"] < second[f"{name}_printed"]
    reversed_ids = selection_paper.parameter_ranks(frame.assign(drone_id=-ids), "partner")
    changed = reversed_ids[list(NAMES)] != frame[list(NAMES)]
    assert set(frame.loc[changed.any(axis=1), "drone"]) == set(twins["drone"])


def test_ranking_at_the_printed_precision_changes_no_rank(selection_paper, drones, cell):
    # Table 3 prints the four parameters to two decimals; at that precision no tie appears or vanishes.
    t3 = selection_paper.table3(drones, cell)
    frame = t3.assign(drone_id=t3["drone"].map(drones.set_index("model")["drone_id"]))
    for ties in selection_paper.TIE_RULES:
        exact = selection_paper.parameter_ranks(frame, ties)
        printed = selection_paper.parameter_ranks(frame, ties, decimals=2)
        pd.testing.assert_frame_equal(exact, printed)


def test_an_unknown_tie_rule_is_refused(selection_paper, drones, cell):
    with pytest.raises(ValueError, match="ties='random': unknown; allowed: partner, catalog, tjt"):
        selection_paper.table3(drones, cell, "random")
