"""Discrete-event simulation of the chain protocol (Fig. 2 of the selection paper) vs Eq. 3."""

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optim import catalog, plots
from optim.model import chain
from optim.model import schedule as simulate
from optim.model import solar
from optim.errors import InputError


@pytest.fixture(scope="module")
def setup():
    drones = catalog.load_drones()
    drones = drones[drones["speed"].notna()].reset_index(drop=True)
    cell = catalog.find_cell(catalog.load_cells(), 25)
    return drones, float(chain.panel_power(cell["power_per_area"])), float(cell["power_per_area"])


@pytest.mark.parametrize("rule", ["ceil", "paper"])
def test_unlimited_airspace_reproduces_eq3_for_every_catalog_drone(setup, rule):
    drones, power, _ = setup
    assert len(drones) == 39
    for _, d in drones.iterrows():
        result = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], power, hops=rule,
                                         slots="range")  # Eq. 3's chain
        n = chain.hop_count(100e3, d["flight_range"], rule)
        eq3 = float(chain.total_journey_time(100e3, d["speed"], n, chain.charge_time(d["battery_energy"], power)))
        assert result.hops == int(n)
        assert abs(result.makespan - eq3) / 3600.0 < 1e-9, d["model"]
        assert abs(result.tjt - eq3) / 3600.0 < 1e-9
        assert result.flights == n * (n + 1) / 2
        assert (result.schedule["kind"] == "fly").sum() == result.flights


@pytest.mark.parametrize("rule", ["ceil", "paper"])
def test_one_airborne_is_never_faster_and_matches_the_regime_rule(setup, rule):
    drones, power, _ = setup
    excess = []
    for _, d in drones.iterrows():
        t_c = d["battery_energy"] / power
        one = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], power,
                                      hops=rule, airborne_limit=1, slots="range")
        bound = float(simulate.single_airborne_makespan(100e3, d["speed"], d["flight_time"], t_c, rule, "range"))
        diff = one.makespan - one.tjt
        excess.append(diff)
        assert diff >= -1e-9 * 3600
        assert one.makespan >= bound - 1e-6
        # Eq. 3 is exact iff the n - 1 follower flights of a step fit into one charge
        fits = t_c >= (one.hops - 1) * d["flight_time"]
        assert (abs(diff) < 1e-9 * 3600) == fits, d["model"]
        if fits:
            assert abs(bound - one.tjt) < 1e-9 * 3600
    assert max(excess) > 3600.0  # some drones do differ (by hours)


def test_single_airborne_closed_form_is_attained_on_known_cases(setup):
    drones, power, _ = setup
    # independent hand derivation for Overmax OV-X-Bee (id 3): n = 25, f = 8 min, t_c = 47.27 min
    d = catalog.find_drone(drones, 3)
    f, t_c = d["flight_time"], d["battery_energy"] / power
    lead = 0.0
    for k in range(1, 25):
        lead = max(lead + f + t_c, (k + k * (k + 1) / 2) * f)
    by_hand = lead + (100e3 - 24 * d["flight_range"]) / d["speed"]
    one = simulate.simulate_chain(100e3, d["speed"], f, d["battery_energy"], power, airborne_limit=1, slots="range")
    assert by_hand == pytest.approx(float(simulate.single_airborne_makespan(100e3, d["speed"], f, t_c,
                                                                            slots="range")), rel=1e-12)
    assert one.makespan == pytest.approx(by_hand, rel=1e-12)
    # the last lead steps are airspace-bound: every flight but the lead's last before it
    assert by_hand == pytest.approx((25 * 26 / 2 - 1) * f + (100e3 - 24 * d["flight_range"]) / d["speed"], rel=1e-12)


def check_consistent(result, battery_energy, flight_range):
    """Every interval of a schedule obeys the physics and the protocol."""
    s = result.schedule
    assert list(s.columns) == list(simulate.SCHEDULE_COLUMNS)
    assert set(s["kind"]) <= {"fly", "charge", "wait"}
    tol = 1e-9 * battery_energy
    assert (s["end_s"] >= s["start_s"]).all()
    fly = s[s["kind"] == "fly"]
    need = battery_energy * (fly["to_m"] - fly["from_m"]) / flight_range
    assert (fly["energy_start_J"] >= need - tol).all()
    np.testing.assert_allclose(fly["energy_end_J"], fly["energy_start_J"] - need, atol=tol * 10)
    assert (fly["to_m"] >= fly["from_m"]).all()
    rest = s[s["kind"] != "fly"]
    assert (rest["from_m"] == rest["to_m"]).all()
    charge = s[s["kind"] == "charge"]
    assert (charge["energy_end_J"] >= charge["energy_start_J"] - tol).all()
    assert (s["energy_end_J"] <= battery_energy + tol).all() and (s["energy_start_J"] >= -tol).all()
    for _, g in s.groupby("drone"):
        g = g.sort_values(["start_s", "end_s"])
        assert (g["start_s"].to_numpy()[1:] >= g["end_s"].to_numpy()[:-1] - 1e-6).all()  # no overlap
        np.testing.assert_allclose(g["from_m"].to_numpy()[1:], g["to_m"].to_numpy()[:-1])  # continuous
        np.testing.assert_allclose(g["energy_start_J"].to_numpy()[1:], g["energy_end_J"].to_numpy()[:-1],
                                   atol=tol * 10)
    # never more than K airborne (sweep over take-off and landing instants)
    times = np.concatenate((fly["start_s"], fly["end_s"]))
    delta = np.concatenate((np.ones(len(fly)), -np.ones(len(fly))))
    order = np.lexsort((delta, times))  # landings before take-offs at the same instant
    assert np.cumsum(delta[order]).max() <= result.airborne_limit
    # the grounded chain is connected at every instant an interval starts or ends
    for t in np.unique(np.concatenate((s["start_s"], s["end_s"]))):
        grounded = s[(s["kind"] != "fly") & (s["start_s"] <= t) & (s["end_s"] >= t)]
        positions = np.sort(np.concatenate(([0.0], grounded["from_m"].unique())))
        assert np.all(np.diff(positions) <= result.radio_range * (1 + 1e-9))
    assert s["end_s"].max() == pytest.approx(result.makespan)
    final = s.sort_values("end_s").groupby("drone").tail(1).set_index("drone")["to_m"].sort_index()
    np.testing.assert_allclose(final.to_numpy(), np.concatenate(([result.slots[-1]], result.slots[-2:0:-1])))


@pytest.mark.parametrize("drone_id, limit, sun", [
    (3, 1, "constant"), (3, 2, "constant"), (13, None, "constant"), (24, 1, "clear"), (20, 3, "clear"),
])
def test_schedules_are_physically_consistent(setup, drone_id, limit, sun):
    drones, power, ppa = setup
    d = catalog.find_drone(drones, drone_id)
    if sun == "clear":
        profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(52.4, 13.05), "2025-06-21T03:00Z"), ppa)
    else:
        profile = power
    distance = 60e3 if drone_id == 20 else 100e3
    result = simulate.simulate_chain(distance, d["speed"], d["flight_time"], d["battery_energy"], profile,
                                     airborne_limit=limit)
    check_consistent(result, d["battery_energy"], d["flight_range"])


def test_departure_energy_hop_and_shorter_radio_range_are_consistent(setup):
    drones, power, ppa = setup
    d = catalog.find_drone(drones, 24)
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(60.0, 10.0), "2025-09-01T04:00Z"), ppa)
    result = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], profile,
                                     radio_range=25e3, departure_energy="hop", airborne_limit=2)
    assert result.slot_spacing == 25e3 and result.hops == 4
    check_consistent(result, d["battery_energy"], d["flight_range"])
    full = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], profile,
                                   radio_range=25e3, airborne_limit=2)
    assert result.makespan <= full.makespan


def test_journey_time_vectorised_equals_simulation_under_real_sun(setup):
    drones, power, ppa = setup
    sub = drones[drones["drone_id"].isin([3, 13, 24])]
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(69.65, 18.96), "2025-03-15T05:00Z"), ppa)
    tjt = simulate.journey_time(100e3, sub["speed"], sub["flight_time"], sub["battery_energy"], profile)
    for value, (_, d) in zip(tjt, sub.iterrows()):
        sim = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], profile)
        assert value == pytest.approx(sim.makespan, rel=1e-9)
    constant = simulate.journey_time(100e3, drones["speed"], drones["flight_time"], drones["battery_energy"],
                                     solar.constant_power_profile(ppa), slots="range")  # Eq. 3's chain
    n = chain.hop_count(100e3, drones["flight_range"])
    np.testing.assert_allclose(constant, chain.total_journey_time(100e3, drones["speed"], n,
                                                                  drones["battery_energy"] / power), rtol=1e-12)


_SUNS = {}


@settings(max_examples=30, deadline=None)
@given(index=st.integers(0, 38), lat=st.sampled_from([-45.0, 0.0, 30.0, 52.4, 65.0]),
       hour=st.integers(0, 23), distance_km=st.floats(5.0, 120.0))
def test_real_sun_tjt_never_below_constant_sun_at_the_same_peak(setup, index, lat, hour, distance_km):
    drones, _, ppa = setup
    d = drones.iloc[index]
    if lat not in _SUNS:
        _SUNS[lat] = solar.ClearSkyIrradiance(solar.Site(lat, 10.0), "2025-03-20T00:00Z")
    sun = _SUNS[lat]
    real = solar.PowerProfile(sun, ppa)
    start = hour * 3600.0
    tjt_real = float(simulate.journey_time(distance_km * 1e3, d["speed"], d["flight_time"], d["battery_energy"],
                                           real, start=start))
    constant = solar.constant_power_profile(ppa, irradiance=sun.peak)
    tjt_constant = float(simulate.journey_time(distance_km * 1e3, d["speed"], d["flight_time"],
                                               d["battery_energy"], constant))
    assert tjt_real >= tjt_constant * (1 - 1e-12)


def test_bad_inputs_raise_input_errors(setup):
    drones, power, _ = setup
    d = catalog.find_drone(drones, 24)
    with pytest.raises(InputError):
        simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], power, airborne_limit=0)
    with pytest.raises(InputError):
        simulate.simulate_chain(-1.0, d["speed"], d["flight_time"], d["battery_energy"], power)
    with pytest.raises(InputError):
        simulate.simulate_chain(100e3, np.nan, d["flight_time"], d["battery_energy"], power)


def test_gantt_chart_is_written(tmp_path, setup):
    drones, power, ppa = setup
    d = catalog.find_drone(drones, 24)
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(69.65, 18.96), "2025-03-15T05:00Z"), ppa)
    result = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], profile)
    path = plots.gantt_chart(result, tmp_path / "g.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert list(tmp_path.iterdir()) == [path]
    assert isinstance(result.schedule, pd.DataFrame)


def test_constant_sun_tjt_is_eq3_however_weak_the_sun(setup):
    """A constant sun too weak to recharge within the real-sun search horizon (400 days) still has
    Eq. 3 as its TJT, as ``rank`` and ``design`` report; it was ``inf`` (tjt_h null)."""
    drones, power, _ = setup
    d = catalog.find_drone(drones, 24)
    weak = power * 1e-6  # t_c = 6.3e6 h, far beyond 400 days
    result = simulate.simulate_chain(100e3, d["speed"], d["flight_time"], d["battery_energy"], weak,
                                     airborne_limit=None, slots="range")
    n = chain.hop_count(100e3, d["flight_range"], "ceil")
    eq3 = float(chain.total_journey_time(100e3, d["speed"], n, chain.charge_time(d["battery_energy"], weak)))
    assert np.isfinite(result.tjt)
    assert result.tjt == pytest.approx(eq3, rel=1e-12)
    assert result.makespan == pytest.approx(eq3, rel=1e-12)


def test_too_many_drones_is_one_short_line_naming_what_sets_the_hop(setup):
    """1e300 km printed the drone count as a 300-digit integer; a radio range of 1 m blamed the distance."""
    drones, power, _ = setup
    d = catalog.find_drone(drones, 24)
    args = (d["speed"], d["flight_time"], d["battery_energy"], power)
    with pytest.raises(InputError) as huge:
        simulate.simulate_chain(1e303, *args)
    assert huge.value.parameter == "distance"
    assert "2.52525e+298 drones" in str(huge.value) and len(str(huge.value)) < 200
    with pytest.raises(InputError) as exact:
        simulate.simulate_chain(1e9, *args)
    assert "needs 25253 drones" in str(exact.value)  # ceil(1e9 / 39600) in full below a million
    with pytest.raises(InputError) as radio:
        simulate.simulate_chain(100e3, *args, radio_range=1.0)
    assert radio.value.parameter == "radio_range" and "100000 drones" in str(radio.value)


def test_three_hop_makespans_derived_by_hand_under_both_slot_conventions():
    """D = 3 km, v = 10 m/s, t_f = 120 s (s = 1.2 km, n = ceil(3 / 1.2) = 3), E_0 = 1200 J,
    P = 20/3 W (t_c = E_0 / P = 180 s), departure with a full battery.

    ``slots="even"``: hops of 1 km, f = 100 s, each uses 1000 J, recharged in t_h = 150 s.
    K = 1: lead 0->p1 [0, 100], ready 250; drone 2 BS->p1 [100, 200]; drone 3 BS->p1 [200, 300]
    (it takes the free airspace at 200, before the lead is charged); the lead waits for it and flies
    p1->p2 [300, 400], ready 550; drone 2 p1->p2 [400, 500] (ready at 350, airspace free at 400);
    the lead p2->D [550, 650]: makespan 650 s. K = 3: the lead never waits,
    3 f + 2 t_h = 600 s.

    ``slots="range"``: hops 1.2, 1.2, 0.6 km (f = 120 s, last 60 s), the first two empty the
    battery (t_c = 180 s). K = 1: lead [0, 120], ready 300; drone 2 [120, 240]; drone 3 [240, 360];
    lead p1->p2 [360, 480], ready 660; drone 2 p1->p2 [480, 600]; lead p2->D [660, 720]: 720 s.
    K = 3: Eq. 3, D / v + 2 t_c = 660 s.

    Eq. 3 (``tjt``, the lead's full recharges) is 660 s under both: only ``range`` has it as a
    lower bound of the makespan."""
    args = (3000.0, 10.0, 120.0, 1200.0, 20.0 / 3.0)
    expected = {("even", 1): 650.0, ("even", 3): 600.0, ("range", 1): 720.0, ("range", 3): 660.0}
    for (slots, k), makespan in expected.items():
        result = simulate.simulate_chain(*args, airborne_limit=k, slots=slots)
        assert result.hops == 3 and result.slot_rule == slots
        assert result.makespan == pytest.approx(makespan, rel=1e-12), (slots, k)
        assert result.tjt == pytest.approx(660.0, rel=1e-12)
        check_consistent(result, 1200.0, 1200.0)
    even = simulate.simulate_chain(*args, airborne_limit=1)  # the default is the design's even chain
    np.testing.assert_allclose(even.slots, [0.0, 1000.0, 2000.0, 3000.0])
    lead = even.schedule[(even.schedule["drone"] == 1) & (even.schedule["kind"] == "fly")]
    np.testing.assert_allclose(lead[["start_s", "end_s"]].to_numpy(), [[0, 100], [300, 400], [550, 650]])
    # the K = 1 bound L_{k+1} >= max(L_k + f + t_h, c_k f): even 100 + max(250, 200) -> 250, max(500, 500)
    # -> 500, + 100 = 600 (the greedy schedule loses 50 s to drone 3's uninterrupted flight); range 720 >= 660
    assert float(simulate.single_airborne_makespan(3000.0, 10.0, 120.0, 180.0)) == pytest.approx(600.0)
    assert float(simulate.single_airborne_makespan(3000.0, 10.0, 120.0, 180.0, slots="range")) == pytest.approx(660.0)
    power = solar.PowerProfile(solar.ConstantIrradiance(1000.0), 20.0 / 3.0, 1.0)  # as simulate_chain takes a float
    for slots in simulate.SLOT_RULES:  # the vectorised lead journey is the K = n makespan
        journey = simulate.journey_time(3000.0, 10.0, 120.0, 1200.0, power, slots=slots)
        assert float(journey) == pytest.approx(expected[(slots, 3)], rel=1e-12)
    with pytest.raises(InputError) as err:
        simulate.simulate_chain(*args, slots="uneven")
    assert err.value.parameter == "slots"
