"""Hop length = min(flight range, radio range) in the chain model and in optim rank."""

import json

import numpy as np
import pytest

from optim.model import chain
from optim.model import radio as link
from optim.design.ranking import best_cell, rank_drones


def _exact_ceil(distance_km, hop_km):
    # integer ceiling on metres rounded to a micrometre, independent of robust_ceil
    num, den = round(distance_km * 1e9), round(hop_km * 1e9)
    return -(-num // den)


def test_rank_radio_range_5km_gives_eq2_and_eq3(cli, drones):
    status, out, err = cli("rank", "--distance", 100, "--cell", 25, "--radio-range-km", 5, "--format", "json")
    assert status == 0 and err == ""
    rows = json.loads(out)
    assert len(rows) == 54
    catalog = drones.set_index("drone_id")
    n_radio = 0
    for r in rows:
        if r["status"] == "skipped":
            assert r["hops"] is None and r["tjt_h"] is None
            continue
        flight_km = float(catalog.loc[r["drone_id"], "flight_range"]) / 1e3
        assert r["flight_range_km"] == pytest.approx(flight_km, rel=1e-12)
        hop_km = min(flight_km, 5.0)
        n = _exact_ceil(100.0, hop_km)
        assert r["hops"] == n, r["drone"]
        assert r["range_km"] == pytest.approx(hop_km, rel=1e-12)
        v_kmh = float(catalog.loc[r["drone_id"], "speed"]) * 3.6
        assert r["tjt_h"] == pytest.approx(100.0 / v_kmh + (n - 1) * r["charge_time_h"], rel=1e-12)
        assert r["hop_limit"] == ("radio" if flight_km > 5.0 else "flight"), r["drone"]
        assert r["radio_range_km"] == 5.0 and r["throughput_bps"] is None
        n_radio += r["hop_limit"] == "radio"
    assert n_radio >= 20
    mantis = next(r for r in rows if r["drone"] == "Yuneec Mantis Q")
    assert mantis["hops"] == 20 and mantis["hop_limit"] == "radio"
    mambo = next(r for r in rows if r["drone"] == "Parrot Mambo Mission")  # range exactly 5 km
    assert mambo["hops"] == 20 and mambo["hop_limit"] == "flight"


def test_radio_off_leaves_the_ranking_unchanged(cli, drones, cells):
    cell = best_cell(cells)
    base = rank_drones(drones, cell, 100e3)
    assert list(base.columns) == list(__import__("optim.design.ranking").design.ranking.RANK_COLUMNS)
    assert set(base["hop_limit"]) == {"flight"}
    far = rank_drones(drones, cell, 100e3, max_hop_length=1e9)
    cols = [c for c in base.columns if c != "hop_limit"]
    assert base[cols].equals(far[cols])
    status, out, _ = cli("rank", "--format", "json", "--hops", "paper")
    rows = json.loads(out)
    assert rows[0]["drone"] == "Yuneec Mantis Q" and round(rows[0]["tjt_h"], 2) == 13.99
    assert {r["hop_limit"] for r in rows} == {"flight"} and "throughput_bps" not in rows[0]
    g = chain.chain_grid(drones, cells, 100e3)
    assert list(g.columns) == list(chain.CHAIN_COLUMNS)


def test_link_budget_bound_in_chain_grid(drones, cells):
    cell25 = cells[cells["cell_id"] == 25]
    d_ground = float(link.radio_range_for("default"))
    g = chain.chain_grid(drones, cell25, 100e3, radio="default")
    ok = g[g["status"] == "ok"]
    assert np.all(ok["hop_length"] == np.minimum(ok["flight_range"], d_ground))
    assert set(ok["hop_limit"]) == {"radio"}  # 288 m is shorter than every flight range
    assert np.all(ok["hops"] == np.ceil(100e3 / d_ground))
    # throughput: radio-bound hops sit at SNR = required + margin = 10 dB, half duplex
    r = link.radio_module()
    expected = 0.5 * r.bandwidth * np.log2(1 + 10 ** (10.0 / 10))
    np.testing.assert_allclose(ok["throughput_bps"], expected, rtol=1e-9)
    assert not ok["horizon_limited"].any()
    # free space with landed antennas: the 4/3-earth horizon binds
    fs = chain.chain_grid(drones, cell25, 100e3, radio="default", link_model="free-space")
    assert fs["horizon_limited"].all()
    assert fs["radio_range"].iloc[0] == pytest.approx(float(link.radio_horizon(0.3, 0.3)))


def test_throughput_uses_the_longest_hop_and_the_relay_factor(drones, cells):
    cell25 = cells[cells["cell_id"] == 25]
    short = chain.chain_grid(drones, cell25, 0.2e3, radio="default", relay_factor=1.0)
    ok = short[short["status"] == "ok"]
    assert np.all(ok["hops"] == 1)  # 200 m < 288 m: one direct link, no relay factor
    direct = float(link.shannon_rate(200.0, None, "two-ray", 0.3, 0.3))
    np.testing.assert_allclose(ok["throughput_bps"], direct, rtol=1e-12)
    quarter = chain.chain_grid(drones, cell25, 100e3, radio="default", relay_factor=0.25)
    half = chain.chain_grid(drones, cell25, 100e3, radio="default")
    np.testing.assert_allclose(quarter["throughput_bps"], 0.5 * half["throughput_bps"], rtol=1e-12)


def test_hovering_relays_longer_hops_and_endurance(drones, cells):
    cell = best_cell(cells)
    ground = rank_drones(drones, cell, 100e3, radio="default").set_index("drone")
    hover = rank_drones(drones, cell, 100e3, radio="default", relay="hover", hover_height=100.0).set_index("drone")
    d_hover = float(link.radio_range_for("default", "hover", 0.3, 100.0))
    assert hover["radio_range_km"].iloc[0] == pytest.approx(d_hover / 1e3)
    ground = ground.loc[hover.index]
    ok = hover["status"] == "ok"
    assert (hover.loc[ok, "hops"] < ground.loc[ok, "hops"]).all()
    # endurance E0 / (E0/t_f + P_t): a little under the published flight time
    row = drones.set_index("model").loc["Yuneec Mantis Q"]
    p = row["battery_energy"] / row["flight_time"] + 10 ** ((24.0 - 30.0) / 10)
    assert hover.loc["Yuneec Mantis Q", "hover_endurance_h"] == pytest.approx(row["battery_energy"] / p / 3600, rel=1e-9)
    assert hover.loc["Yuneec Mantis Q", "hover_power_W"] == pytest.approx(p, rel=1e-9)
    assert (hover.loc[ok, "hover_endurance_h"] < hover.loc[ok, "flight_time_min"] / 60).all()


def test_hover_endurance_and_rotor_power():
    from optim.model import propulsion
    from optim.model import relay

    assert float(relay.hover_endurance(3600.0, 10.0)) == 360.0
    assert float(relay.hover_endurance(3600.0, 10.0 - 10 ** -0.6, 24.0)) == pytest.approx(360.0, rel=1e-12)
    assert float(relay.rotor_hover_power(5.5)) == pytest.approx(float(propulsion.hover_power(5.5)))
    assert float(relay.datasheet_hover_power(7200.0, 600.0)) == 12.0


@pytest.mark.parametrize("argv,needle", [
    (("--radio-range-km", "0"), "--radio-range-km: 0 is out of range"),
    (("--radio-range-km", "-3"), "--radio-range-km"),
    (("--radio", "default", "--antenna-height", "-0.1"), "--antenna-height: -0.1 is out of range"),
    (("--radio", "default", "--frequency-mhz", "-915"), "--frequency-mhz"),
    (("--radio", "default", "--bandwidth-khz", "-200"), "--bandwidth-khz"),
    (("--radio", "default", "--required-snr-db", "200"), "not even at zero distance"),
    (("--radio", "default", "--antenna-height", "0"), "closes at no hop distance"),
    (("--radio", "default", "--antenna-height", "0"), "error: --antenna-height 0: radio range 0 m"),
    (("--radio", "default", "--relay", "hover", "--hover-height", "1e5"), "error: --hover-height 100000: radio range 0 m"),
    (("--radio", "nrf24"), "radio 'nrf24': unknown"),
    (("--antenna-height", "1"), "add --radio"),
    (("--radio", "default", "--relay-factor", "2"), "--relay-factor"),
    # an OverflowError traceback (10^(PL/20) of a 1e308 dB budget)
    (("--radio", "default", "--required-snr-db", "-1e308"),
     "error: --required-snr-db: got -1e+308 dB, allowed: a finite number >= -300 and <= 300 dB"),
    # 'radio required_snr_dB: got nan': the model's field, not the flag
    (("--radio", "default", "--required-snr-db", "nan"), "error: --required-snr-db: got nan dB, allowed"),
    # a 300-digit path loss in a 'radio link: ...' message naming no flag
    (("--radio", "default", "--fade-margin-db", "1e308"), "error: --fade-margin-db: got 1e+308 dB, allowed"),
    (("--radio", "default", "--noise-figure-db", "1e308"), "error: --noise-figure-db: got 1e+308 dB, allowed"),
    # 'radio frequency [Hz]: got inf' / 'radio bandwidth [Hz]: got inf'
    (("--radio", "default", "--frequency-mhz", "1e308"), "error: --frequency-mhz: got 1e+308 MHz, allowed: "
                                                         "a finite number >= 3e-06 and <= 3e+06 MHz"),
    (("--radio", "default", "--bandwidth-khz", "1e308"), "error: --bandwidth-khz: got 1e+308 kHz, allowed"),
    # a free-space range overflow (RuntimeWarning), then a made-up hop
    (("--radio", "default", "--frequency-mhz", "1e-300"), "error: --frequency-mhz: got 1e-300 MHz, allowed"),
    # 'radio link: ... leaves nan dB of path loss; ... the required SNR inf dB'
    (("--radio", "default", "--bandwidth-khz", "1e-300"),
     "error: --bandwidth-khz: got 1e-300 kHz: the Shannon SNR 2^(R/B) - 1 of the 200000 bit/s data rate overflows; "
     "allowed: >= 0.2 kHz"),
    # RuntimeWarnings (overflow in the radio horizon) on stderr
    (("--radio", "default", "--antenna-height", "1e308"), "error: --antenna-height: got 1e+308 m, allowed: "
                                                          "a finite number >= 0 and <= 100000 m"),
    (("--radio", "default", "--relay", "hover", "--hover-height", "1e308"), "error: --hover-height: got 1e+308 m"),
    # 'got inf' (the range in metres overflowed) for a value the user gave as 1e308
    (("--radio-range-km", "1e308"), "error: --radio-range-km: got 1e+308 km, allowed: a finite length > 0 and "
                                    "<= 1e+09 km"),
])
def test_bad_radio_input_one_line_exit_2(cli, argv, needle):
    status, out, err = cli("rank", *argv)
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err


@pytest.mark.parametrize("model", ["free-space", "two-ray", "air-to-ground"])
@pytest.mark.parametrize("argv", [("--frequency-mhz", "3e-6"), ("--frequency-mhz", "3e6"), ("--bandwidth-khz", "0.2"),
                                  ("--required-snr-db", "-300"), ("--antenna-height", "1e5")])
def test_radio_limits_themselves_are_taken_quietly(cli, argv, model):
    """The ends of the ranges above give a ranking and nothing on stderr (no RuntimeWarning)."""
    status, out, err = cli("rank", "--radio", "default", "--link-model", model, *argv, "--format", "csv")
    assert status == 0 and err == "" and out.count("\n") == 55


@pytest.mark.parametrize("argv,needle", [
    (("--antenna-height", "0"), "error: --antenna-height 0: radio range 0 m"),
    (("--relay", "hover", "--hover-height", "1e5"), "error: --hover-height 100000: radio range 0 m"),
])
def test_design_names_the_height_that_leaves_no_radio_range(cli, argv, needle):
    """design blamed '--radio-range-km: got 0', an option not given, for a link that closes at no distance."""
    status, out, err = cli("design", "--radio", "default", *argv)
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert needle in err and "--radio-range-km" not in err


def test_chain_grid_rejects_bad_radio_arguments(drones, cells):
    from optim.errors import InputError

    with pytest.raises(InputError, match="^max_hop_length: got 0 m, allowed: a finite length > 0$"):
        chain.chain_grid(drones, cells, 100e3, max_hop_length=0.0)
    with pytest.raises(InputError, match="relay 'tree'"):
        chain.chain_grid(drones, cells, 100e3, radio="default", relay="tree")
    with pytest.raises(InputError, match="^antenna_height: got -1 m"):
        chain.chain_grid(drones, cells, 100e3, radio="default", antenna_height=-1.0)
    with pytest.raises(InputError, match="^hover_height: got -5 m"):
        chain.chain_grid(drones, cells, 100e3, radio="default", relay="hover", hover_height=-5.0)
