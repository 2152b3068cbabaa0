"""Robust ranking under a real sun (optim.design.robust): the TJT of every start of a window.

References: Eq. 3 of [1] (the constant-sun TJT, a lower bound of any real sun's TJT at the same
peak irradiance, since the charging power never exceeds its peak); :func:`numpy.quantile` over
the starts computed one by one (a second path: one single-start search per start).
"""

import math

import numpy as np
import pytest

from optim import catalog
from optim.design import robust, search
from optim.errors import InputError

WINDOW = ("2025-09-01", "2025-09-02")  # 48 hourly starts
BASE = dict(distance=40e3, payload=0.15, max_hops=12, objective="tjt")
KEYS = ["drone_id", "cell_id", "panel_area_cm2", "hops"]


@pytest.fixture(scope="module")
def catalogs():
    return catalog.load_drones(), catalog.load_cells()


@pytest.fixture(scope="module")
def windowed(catalogs):
    sc = search.Scenario(sun="weather", weather="sand-point", start_window=WINDOW, quantile=0.9, **BASE)
    return search.evaluate(*catalogs, sc)


def test_columns_and_note(windowed):
    d = windowed.designs
    for col in ("tjt_p50_h", "tjt_p90_h", "tjt_worst_h", "starts"):
        assert col in d.columns
    assert (d["starts"] == 48).all()
    np.testing.assert_array_equal(d["tjt_h"], d["tjt_p90_h"])  # ranked on the quantile
    ok = d[np.isfinite(d["tjt_worst_h"])]
    assert (ok["tjt_p50_h"] <= ok["tjt_p90_h"] + 1e-12).all() and (ok["tjt_p90_h"] <= ok["tjt_worst_h"] + 1e-12).all()
    assert robust.TYPICAL_NOTE in windowed.notes


def test_quantile_equals_numpy_quantile_of_the_starts_one_by_one(catalogs, windowed):
    """Second path: one single-start search per start instant, then numpy.quantile over them."""
    w = robust._read_cached("sand-point")
    starts = robust.start_times(WINDOW, "hourly", w.data.index.tz)
    assert len(starts) == 48
    one = []
    for s in starts:
        sc = search.Scenario(sun="weather", weather="sand-point", start=s.isoformat(), **BASE)
        one.append(search.evaluate(*catalogs, sc).designs.set_index(KEYS)["tjt_h"])
    table = np.vstack([o.loc[windowed.designs.set_index(KEYS).index].to_numpy() for o in one])
    finite = np.all(np.isfinite(table), axis=0)
    assert finite.sum() > 100
    table = table[:, finite]
    d = windowed.designs[finite]
    np.testing.assert_allclose(d["tjt_p90_h"], np.quantile(table, 0.9, axis=0), rtol=1e-12)
    np.testing.assert_allclose(d["tjt_p50_h"], np.quantile(table, 0.5, axis=0), rtol=1e-12)
    np.testing.assert_allclose(d["tjt_worst_h"], table.max(axis=0), rtol=1e-12)


@pytest.mark.parametrize("sun", ["weather", "clear-sky"])
@pytest.mark.parametrize("q", [0.05, 0.5, 0.9, 1.0])
def test_quantile_never_below_constant_sun_at_the_same_peak(catalogs, sun, q):
    """The charging power never exceeds its peak, so every start's TJT >= Eq. 3 at the peak."""
    kw = dict(weather="sand-point") if sun == "weather" else dict(site=(55.317, -160.517, 7.0))
    sc = search.Scenario(sun=sun, start_window=WINDOW, quantile=q, **kw, **BASE)
    real = search.evaluate(*catalogs, sc).designs
    peak = robust.real_sun(sc).irradiance
    if sun == "clear-sky":  # the grid the window's journeys use
        peak.curve(60 * 86400.0)[0](np.array([40 * 86400.0]))
    const = search.evaluate(*catalogs, search.Scenario(irradiance_ratio=peak.peak / 1000.0, **BASE)).designs
    both = real.merge(const, on=KEYS, suffixes=("_real", "_const"))
    assert len(both) == len(real) > 100
    label = f"tjt_{robust.quantile_label(q)}_h"
    assert (both[label] >= both["tjt_h_const"] * (1 - 1e-12)).all()
    assert (both[label] > both["tjt_h_const"]).mean() > 0.9  # nights make it strictly longer


def test_quantile_label():
    assert [robust.quantile_label(q) for q in (0.9, 0.5, 1.0, 0.975)] == ["p90", "p50", "p100", "p97.5"]


def test_tjt_quantiles_with_endless_journeys():
    tjt = np.array([[1.0, 1.0], [2.0, np.inf], [3.0, np.inf]])
    p50, pq, worst = robust.tjt_quantiles(tjt, 0.9)
    assert p50.tolist() == [2.0, np.inf] and math.isclose(pq[0], np.quantile([1, 2, 3], 0.9))
    assert worst.tolist() == [3.0, np.inf] and np.isposinf(pq[1])


def test_window_parsing():
    starts = robust.start_times("2025-09-01:2025-09-30", "daily")
    assert len(starts) == 30 and starts[0].isoformat() == "2025-09-01T00:00:00+00:00"
    assert len(robust.start_times("2025-09-01T06:00:2025-09-01T12:00")) == 6
    with pytest.raises(InputError, match="^start_window: .*FIRST:LAST"):
        robust.start_times("2025-09-01")
    with pytest.raises(InputError, match="^start_window: .*must come after"):
        robust.start_times("2025-09-02T00:00:2025-09-01T00:00")


# ------------------------------------------------------------------------------------------
# bad input: one line, exit 2, nothing written
# ------------------------------------------------------------------------------------------
CSV_OK = ("time,ghi_W_m2,temp_air_C,wind_speed_m_s\n2026-06-01T00:00Z,0,10,2\n2026-06-01T01:00Z,100,11,2\n"
          "2026-06-01T02:00Z,300,12,3\n")


def _bad(tmp_path):
    def write(name, body):
        path = tmp_path / name
        path.write_text(body, encoding="utf-8")
        return path

    lines = CSV_OK.splitlines()
    return {
        "missing column": (write("m.csv", "time,temp_air_C\n2026-06-01T00:00Z,3\n2026-06-01T01:00Z,3\n"),
                           ["--start", "2026-06-01T00:00Z"], "missing column ghi_W_m2"),
        "gap": (write("g.csv", "\n".join(lines[:2] + lines[3:]) + "\n"), ["--start", "2026-06-01T00:00Z"],
                "g.csv:3: a gap"),
        "negative irradiance": (write("n.csv", CSV_OK.replace(",100,", ",-3,")), ["--start", "2026-06-01T00:00Z"],
                                "column ghi_W_m2: -3 is negative"),
        "window outside": (write("w.csv", CSV_OK), ["--start-window", "2026-06-01:2026-06-02"],
                           "--start-window: 2026-06-01 00:00:00+00:00 to 2026-06-02 23:00:00+00:00: outside the dates"),
        "unknown format": (write("u.csv", "hello,world\n1,2\n"), ["--start", "2026-06-01T00:00Z"],
                           "unknown weather format"),
        # the advice was "allowed: temperature model none", which no flag or keyword sets
        "no temperature": (write("t.csv", "time,ghi_W_m2\n2026-06-01T00:00Z,0\n2026-06-01T01:00Z,100\n"),
                           ["--start", "2026-06-01T00:00Z", "--site", "61,150"],
                           "t.csv: no column temp_air_C, wind_speed_m_s: the cell temperature (Faiman) needs them"),
        # Sand Point's Alaskan sky charged a panel at Cape Town without a word
        "site far from the weather": ("sand-point", ["--start", "2025-06-21T06:00Z", "--site", "-33.9,18.4"],
                                      "--site -33.9,18.4,0: 17632 km from the site of"),
        "quantile 0": ("sand-point", ["--start-window", "2025-09-01:2025-09-02", "--quantile", "0"],
                       "--quantile 0: allowed: a number in (0, 1]"),
        "quantile 1.5": ("sand-point", ["--start-window", "2025-09-01:2025-09-02", "--quantile", "1.5"],
                         "--quantile 1.5: allowed: a number in (0, 1]"),
        "quantile text": ("sand-point", ["--start-window", "2025-09-01:2025-09-02", "--quantile", "p90"],
                          "--quantile 'p90': not a number"),
    }


CASES = ["missing column", "gap", "negative irradiance", "window outside", "unknown format", "no temperature",
         "site far from the weather", "quantile 0",
         "quantile 1.5", "quantile text"]


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("command", ["design", "simulate"])
def test_bad_weather_input_one_line_exit_2_nothing_written(tmp_path, cli, case, command):
    path, extra, message = _bad(tmp_path)[case]
    before = sorted(p.name for p in tmp_path.iterdir())
    out_png = tmp_path / "gantt.png"
    argv = {"design": ["design", "--distance", "20", "--sun", "weather"],
            "simulate": ["simulate", "--drone", "24", "--cell", "25", "--distance", "20", "--sun", "weather",
                         "--gantt", out_png]}[command]
    status, out, err = cli(*argv, "--weather", path, *extra)
    assert status == 2 and out == "", (out, err)
    assert err.count("\n") == 1 and message in err, err
    assert err.startswith(f"optim {command}: error: ")
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no half-written file


def test_cli_design_robust_table(cli):
    status, out, err = cli("design", "--distance", "40", "--payload", "0.15", "--max-hops", "12", "--sun", "weather",
                           "--weather", "sand-point", "--start-window", "2025-09-01:2025-09-02", "--start-step",
                           "daily", "--quantile", "0.8", "--top", "3")
    assert status == 0, err
    lines = out.splitlines()
    at = next(i for i, line in enumerate(lines) if line.lstrip().startswith("rank "))
    header, columns = " ".join(line.strip() for line in lines[:at]), lines[at]
    assert "TMY: dates matched by month, day, hour" in header and "P80 over 2 starts" in header
    assert "weather file sand-point" in header and "ranked by the P80 TJT" in header
    for col in ("tjt_h", "tjt_p50_h", "tjt_p80_h", "tjt_worst_h", "starts"):
        assert col in columns.split()


def test_api_keywords_reach_the_scenario():
    import optim

    res = optim.run_design(distance_km=40, payload_kg=0.15, max_hops=12, sun="weather", weather="sand-point",
                           start_window="2025-09-01:2025-09-01", start_step="hourly", quantile=0.5, tilt_deg=30.0,
                           azimuth_deg=180.0, top=3)
    sc = res.scenario
    assert (sc.weather, sc.start_window, sc.quantile, sc.tilt, sc.azimuth) == (
        "sand-point", ("2025-09-01", "2025-09-01"), 0.5, 30.0, 180.0)
    assert (res.best["starts"] == 24).all() and "tjt_p50_h" in res.best.columns


# ------------------------------------------------------------------------------------------
# sweep specs: [model] weather, start_window, start_step, quantile, tilt_deg, azimuth_deg
# ------------------------------------------------------------------------------------------
SPEC = """[grid]
distance_km = [40]
[model]
objective = "tjt"
max_hops = 12
sun = "weather"
weather = "sand-point"
start_window = "2025-09-01:2025-09-02"
start_step = "daily"
quantile = {quantile}
tilt_deg = 20
"""


def test_sweep_spec_real_sun_keys(tmp_path):
    from optim.sweep.spec import load_spec

    path = tmp_path / "w.toml"
    path.write_text(SPEC.format(quantile=0.75), encoding="utf-8")
    spec = load_spec(path)
    sc = spec.scenario(next(iter(spec.scenario_values())))
    assert (sc.sun, sc.weather, sc.start_window, sc.start_step, sc.quantile, sc.tilt) == (
        "weather", "sand-point", ("2025-09-01", "2025-09-02"), "daily", 0.75, 20.0)
    res = search.evaluate(catalog.load_drones(), catalog.load_cells(), sc)
    assert (res.designs["starts"] == 2).all()
    np.testing.assert_array_equal(res.designs["tjt_h"], res.designs["tjt_p75_h"])


@pytest.mark.parametrize("quantile, message", [("0", "[model] quantile: got 0; allowed: a number in (0, 1]"),
                                               ("1.5", "[model] quantile: got 1.5; allowed: a number in (0, 1]")])
def test_sweep_spec_bad_quantile_one_line(tmp_path, cli, quantile, message):
    path = tmp_path / "w.toml"
    path.write_text(SPEC.format(quantile=quantile), encoding="utf-8")
    status, out, err = cli("sweep", path, "--out", tmp_path / "out")
    assert status == 2 and out == "" and err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "out").exists()


def test_window_across_a_dst_change_with_two_offsets():
    """Night of the spring change in Norway: FIRST at +01:00, LAST at +02:00, both as the clock shows."""
    starts = robust.start_times("2025-03-30T00:00+01:00:2025-03-30T04:00+02:00")
    assert len(starts) == 3  # 23:00, 00:00, 01:00 UTC: the clock skips 02:00
    import pandas as pd

    assert starts[0] == pd.Timestamp("2025-03-29T23:00Z") and starts[-1] == pd.Timestamp("2025-03-30T01:00Z")
    assert (starts[1:] - starts[:-1]).total_seconds().tolist() == [3600.0, 3600.0]


def test_a_site_near_the_weather_station_is_taken():
    """Within :data:`robust.MAX_SITE_DISTANCE_KM` of the file's station a site refines the sun's geometry."""
    from optim import weather as weather_io

    w = weather_io.read_weather("sand-point")
    near = robust.weather_irradiance(w, (w.latitude + 0.5, w.longitude), tilt=30.0)
    assert near.period_energy > 0
    with pytest.raises(InputError, match=r"^site -33\.9,18\.4: 1\d{4} km from the site of .*703165TY"):
        robust.weather_irradiance(w, (-33.9, 18.4))


# ------------------------------------------------------------------------------------------
# long windows: blocks of designs, and the limit on starts x designs
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("sun, extra", [
    ("weather", dict(weather="sand-point")),
    ("clear-sky", dict(site=(45.0, 10.0))),
    # the energy objective lowers late batteries to meet max_tjt: the TJT of subsets of designs
    ("clear-sky", dict(site=(45.0, 10.0), objective="energy", max_tjt=100 * 3600.0, resize=(0.5, 2.0))),
])
def test_designs_in_blocks_equal_one_evaluation_of_all(catalogs, monkeypatch, sun, extra):
    """Blocks of 7 designs x 48 starts give the table of one block of every design (the unblocked path)."""
    sc = search.Scenario(sun=sun, start_window=WINDOW, quantile=0.9, **{**BASE, **extra})
    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 10**12)
    whole = search.evaluate(*catalogs, sc).designs
    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 7 * 48 + 5)
    blocked = search.evaluate(*catalogs, sc).designs
    assert len(whole) > 300 and np.isfinite(whole["tjt_p90_h"]).sum() > 100
    if "max_tjt" in extra:
        assert (whole["binding"] == "max-tjt").sum() > 100
    import pandas as pd

    pd.testing.assert_frame_equal(blocked, whole, check_exact=True)


def test_block_stats_equal_the_quantiles_of_the_whole_matrix(catalogs, monkeypatch):
    """One design per block (fewer design-starts than starts) against lead_journey_time on the whole
    (starts x designs) matrix and tjt_quantiles over it."""
    from optim.design import node_energy
    from optim.model import charging

    seen = {}
    summary = node_energy.SunTJT.summary

    def keep(self, mb):
        seen["sun"], seen["mb"] = self, mb
        return summary(self, mb)
    monkeypatch.setattr(node_energy.SunTJT, "summary", keep)
    sc = search.Scenario(sun="clear-sky", site=(45.0, 10.0), start_window=WINDOW, **BASE)
    search.evaluate(*catalogs, sc)
    sun, mb = seen["sun"], seen["mb"]
    matrix = charging.lead_journey_time(sun.sun.irradiance, sun.scale, sun.em.battery_energy(mb),
                                        sun.D / sun.n / sun.p["travel_speed"], sun.n, sun.sun.offsets[:, None])
    assert matrix.shape == (48, len(sun.n)) and len(sun.n) > 300
    monkeypatch.setattr(robust, "BLOCK_DESIGN_STARTS", 1)
    sun._last = None
    ranked, stats = sun.stats(mb)
    expected = robust.tjt_quantiles(matrix, 0.9)
    for got, want in zip(stats, expected):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(ranked, expected[1])
    rows = np.array([5, 0, 17])
    np.testing.assert_array_equal(sun(mb, rows)[rows], expected[1][rows])


LONG = dict(sun="clear-sky", site=(45.0, 10.0), start_window=("2025-01-01", "2025-12-31"), **{**BASE, "max_hops": 30})


def test_a_year_of_hourly_starts_is_refused_before_any_journey(catalogs, monkeypatch):
    """8760 starts x the 3579 designs of max_hops 30 (known from the hop range) exceed the limit:
    refused without computing a journey, naming start_window, the counts, the limit and start_step daily."""
    import time

    from optim.model import charging

    def no_journeys(*args, **kwargs):
        raise AssertionError("a journey was computed before the refusal")
    monkeypatch.setattr(charging, "lead_journey_time", no_journeys)
    began = time.perf_counter()
    with pytest.raises(InputError) as info:
        search.evaluate(*catalogs, search.Scenario(**LONG))
    assert time.perf_counter() - began < 5.0
    exc = info.value
    assert exc.parameter == "start_window" and exc.value == "2025-01-01:2025-12-31"
    assert str(exc) == ("start_window 2025-01-01:2025-12-31: 8760 hourly starts x 3579 designs = 3.14e+07 "
                        "design-starts, more than the limit 2e+07; give start_step daily or a shorter window")
    assert robust.MAX_DESIGN_STARTS == 20_000_000


def test_the_limit_counts_unbounded_designs_after_their_hop_bound(catalogs, monkeypatch):
    """Without max_hops the count is known once the smallest n of every row has bounded its hops: the
    message gives the exact count, the same as the table an accepted window lists."""
    kw = {**LONG, "start_window": WINDOW}
    del kw["max_hops"]  # unbounded rows: their hops bounded by the TJT of their smallest n
    accepted = search.evaluate(*catalogs, search.Scenario(**kw)).designs
    monkeypatch.setattr(robust, "MAX_DESIGN_STARTS", 48 * len(accepted) - 1)
    with pytest.raises(InputError, match=rf"^start_window 2025-09-01:2025-09-02: 48 hourly starts x "
                                         rf"{len(accepted)} designs = "):
        search.evaluate(*catalogs, search.Scenario(**kw))
    monkeypatch.setattr(robust, "MAX_DESIGN_STARTS", 48 * len(accepted))
    assert len(search.evaluate(*catalogs, search.Scenario(**kw)).designs) == len(accepted)


def test_the_refusal_of_daily_starts_asks_for_a_shorter_window():
    daily = search.Scenario(**{**LONG, "start_step": "daily"})
    exc = robust.check_design_starts(daily, 365, robust.MAX_DESIGN_STARTS / 365 + 1, at_least=True)
    assert str(exc).startswith("start_window 2025-01-01:2025-12-31: 365 daily starts x at least ")
    assert str(exc).endswith("; give a shorter window") and "start_step" not in str(exc)
    assert robust.check_design_starts(daily, 365, robust.MAX_DESIGN_STARTS / 365) is None
    assert robust.start_count(daily) == 365 and robust.start_count(search.Scenario(**LONG)) == 8760


# ---- the refusal before the hop bound: a lower bound of the design count ---------------------------------
def _lower_bound_refusal(catalogs, sc):
    """The refusal the lower bound alone gives (a zero limit), from the rows of the search [-]."""
    from optim.design import hop_bound, search_batch
    from optim.design.node_energy import Energy

    p, bounds_p, _ = search_batch.scenario_rows(*catalogs, sc)
    em = Energy(p, sc)
    n_min, n_max = search_batch._hop_range(bounds_p, sc, em)
    errors, limit = {}, robust.MAX_DESIGN_STARTS
    robust.MAX_DESIGN_STARTS = 0
    try:
        hop_bound.refuse_before_probe(p, bounds_p, sc, em.battery_energy(p["battery_lo"]), n_min, n_max,
                                      robust.start_count(sc), 1, errors)
    finally:
        robust.MAX_DESIGN_STARTS = limit
    return errors[0]


UNBOUNDED = [dict(sun="clear-sky", site=(45.0, 10.0), distance=40e3, payload=0.15, objective="tjt"),
             dict(sun="clear-sky", site=(-33.9, 18.4), distance=60e3, objective="tjt", tilt=30.0, azimuth=0.0),
             dict(sun="clear-sky", site=(45.0, 10.0), distance=100e3, objective="cost"),
             dict(sun="weather", weather="sand-point", distance=40e3, payload=0.15, objective="tjt")]


def test_the_lower_bound_never_exceeds_the_count_the_hop_bound_gives_and_refuses_at_it(catalogs, monkeypatch, journeys):
    """Second path: the designs of the accepted search (its hops bounded by the rows x starts journeys). The
    bound is at most their count (so no accepted window is refused) and within 10 % of it; at the limit
    starts x bound - 1 the search is refused from the bound, with the journeys of at most PROBE_ROWS rows;
    at starts x bound it goes on to the journeys of every row."""
    _check_lower_bound(catalogs, monkeypatch, journeys, UNBOUNDED[-1])


@pytest.mark.parametrize("kw", UNBOUNDED[:-1], ids=["clear-sky", "tilted-south", "cost"])
def test_the_lower_bound_never_exceeds_the_count_under_clear_sky_and_for_cost(catalogs, monkeypatch, journeys, kw):
    """As for the weather file, under clear sky (flat, tilted in the southern hemisphere) and for cost."""
    _check_lower_bound(catalogs, monkeypatch, journeys, kw)


def _check_lower_bound(catalogs, monkeypatch, done, kw):
    from optim.design import hop_bound

    sc = search.Scenario(start_window=WINDOW, **kw)
    exact = len(search.evaluate(*catalogs, sc).designs)
    exc = _lower_bound_refusal(catalogs, sc)
    assert exc.parameter == "start_window" and "48 hourly starts x at least " in str(exc)
    bound = int(str(exc).split("at least ")[1].split(" designs")[0])
    assert 0.9 * exact <= bound <= exact
    done[0] = 0
    monkeypatch.setattr(robust, "MAX_DESIGN_STARTS", 48 * bound - 1)
    with pytest.raises(InputError, match=rf"^start_window 2025-09-01:2025-09-02: 48 hourly starts x at least {bound} "
                                         "designs = "):
        search.evaluate(*catalogs, sc)
    assert done[0] <= hop_bound.PROBE_ROWS * 48  # none when the known count already exceeds the limit (cost)
    done[0] = 0
    monkeypatch.setattr(robust, "MAX_DESIGN_STARTS", 48 * bound)
    if bound == exact:
        assert len(search.evaluate(*catalogs, sc).designs) == exact
    else:
        with pytest.raises(InputError, match=rf"^start_window 2025-09-01:2025-09-02: 48 hourly starts x {exact} designs"):
            search.evaluate(*catalogs, sc)
    assert done[0] > 200 * 48  # the smallest n of every row over every start


#: The command of the report: ``optim design --sun clear-sky --site 45,10 --start-window 2025-01-01:2025-12-31``.
YEAR = dict(sun="clear-sky", site=(45.0, 10.0), start_window=("2025-01-01", "2025-12-31"), distance=100e3, objective="tjt")


def test_a_year_without_a_hop_limit_is_refused_before_the_rows_journeys(catalogs, journeys):
    """The report's command (a year of hourly starts, every design, no hop limit) computed 225 rows x 8760
    starts of journeys before its refusal; now at most PROBE_ROWS x 8760."""
    from optim.design import hop_bound

    with pytest.raises(InputError) as info:
        search.evaluate(*catalogs, search.Scenario(**YEAR))
    assert 0 < journeys[0] <= hop_bound.PROBE_ROWS * 8760
    exc = info.value
    assert exc.parameter == "start_window" and str(exc).startswith(
        "start_window 2025-01-01:2025-12-31: 8760 hourly starts x at least ")
    assert str(exc).endswith("design-starts, more than the limit 2e+07; give start_step daily or a shorter window")


def test_the_year_refused_from_the_bound_is_refused_by_the_hop_bound_too(catalogs, monkeypatch):
    """Second path for the year: without the bound the search computes every row's journeys and refuses
    with the exact count, at least the bound and within 10 % of it."""
    from optim.design import search_batch

    sc = search.Scenario(**YEAR)
    with pytest.raises(InputError) as quick:
        search.evaluate(*catalogs, sc)
    bound = int(str(quick.value).split("at least ")[1].split(" designs")[0])
    monkeypatch.setattr(search_batch, "refuse_before_probe", lambda *args, **kwargs: None)
    with pytest.raises(InputError) as full:
        search.evaluate(*catalogs, sc)
    exact = int(str(full.value).split("starts x ")[1].split(" designs")[0])
    assert 0.9 * exact <= bound <= exact and bound * 8760 > robust.MAX_DESIGN_STARTS


def test_a_flat_panels_azimuth_is_refused_as_it_changes_nothing():
    """The azimuth turns a tilted panel only: flat, the clear sky's plane-of-array irradiance is the horizontal
    one whatever the azimuth, so azimuth_deg=90 gave azimuth 180's answer without a word (the design search,
    optim design --azimuth, a sweep's [model] azimuth_deg, under a clear sky and under the constant sun)."""
    import optim
    from optim.model import solar

    start = "2026-06-21T06:00:00+00:00"
    flat = [solar.ClearSkyIrradiance(solar.Site(40.0, -3.7, 0.0, tilt=0.0, azimuth=a), start) for a in (90.0, 180.0)]
    t = np.linspace(0.0, 86400.0, 97)
    np.testing.assert_array_equal(flat[0].cumulative(t), flat[1].cumulative(t))  # the premise
    for sun in ("clear-sky", "constant"):
        where = {"site": "40,-3.7", "start": start} if sun == "clear-sky" else {}
        with pytest.raises(InputError, match=r"^azimuth_deg 90: only with tilt_deg > 0 \(a flat panel faces no"):
            optim.run_design(distance_km=42, sun=sun, azimuth_deg=90, **where)
    robust.check_meant("clear-sky", None, "hourly", None, 30.0, 90.0)  # tilted: the azimuth is meant
    robust.check_meant("constant", None, "hourly", None, 0.0, 180.0)  # the default, flat
