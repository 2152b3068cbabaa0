"""Solar charging: constant sun, clear sky vs pvlib, irradiance series, charge-end inversion."""

import warnings

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optim import solar_io
from optim.model import solar
from optim.errors import InputError

CELL25 = 0.25 / 15.21e-4  # W/m^2 at 1000 W/m^2 (seed note 1)


def pvlib_daily_energy(lat, lon, day, ppa, area, tz="UTC"):
    """Independent reference: pvlib clear-sky GHI on a 20-s grid, trapezoid over the local day of
    ``tz`` from its midnight to the next (zoneinfo's wall clock: 23 h or 25 h on a DST change)."""
    import pvlib

    start = pd.Timestamp(day, tz=tz)
    seconds = (pd.Timestamp(day, tz=tz) + pd.DateOffset(days=1) - start).total_seconds()
    times = pd.date_range(start.tz_convert("UTC"), periods=int(seconds // 20) + 1, freq="20s")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=pd.errors.Pandas4Warning)
        ghi = pvlib.location.Location(lat, lon, altitude=0.0).get_clearsky(times, model="ineichen")["ghi"].to_numpy()
    return np.trapezoid(ghi, dx=20.0) * ppa * area / 1000.0


@pytest.mark.parametrize("day", ["2025-06-21", "2025-12-21"])
def test_daily_energy_matches_pvlib_at_52_4_north(day):
    site = solar.Site(52.4, 13.05)
    ours = solar.daily_energy(site, day, CELL25, 0.01)
    reference = pvlib_daily_energy(52.4, 13.05, day, CELL25, 0.01)
    assert reference > 0
    assert abs(ours - reference) / reference < 0.02
    assert abs(ours - reference) / reference < 1e-3  # the 1-min grid is far better than 2 %


BERLIN = (52.52, 13.40)
#: The two daylight-saving days of Europe/Berlin in 2025 and their real lengths [h].
BERLIN_DST_DAYS = [("2025-03-30", 23.0), ("2025-10-26", 25.0)]


@pytest.mark.parametrize("day, hours", BERLIN_DST_DAYS + [("2025-06-21", 24.0)])
def test_berlin_calendar_days_match_pvlib_over_their_real_length(day, hours):
    """The hour a DST day gains or loses is at night in Berlin (02:00-03:00): the energy is the
    sun's over the day from local midnight to the next, whatever its length."""
    start, length = solar_io.local_day(day, "Europe/Berlin")
    assert length == hours * 3600.0 and start == pd.Timestamp(day, tz="Europe/Berlin")
    ours = solar.daily_energy(solar.Site(*BERLIN), day, CELL25, 0.01, timezone="Europe/Berlin")
    reference = pvlib_daily_energy(*BERLIN, day, CELL25, 0.01, tz="Europe/Berlin")
    assert reference > 0 and abs(ours - reference) / reference < 1e-3


@pytest.mark.parametrize("lat, day, tz", [
    (90.0, "2025-03-30", "Europe/Berlin"),             # 23 h; the sun 4 deg up all day at the pole
    (-90.0, "2025-10-26", "Europe/Berlin"),            # 25 h; 12 deg up all day at the pole
    (-90.0, "2025-09-28", "Antarctica/South_Pole"),    # the station keeps New Zealand time: 23 h
])
def test_dst_day_under_a_sun_that_never_sets_integrates_its_real_length(lat, day, tz):
    """Where the sun shines around local midnight the hour matters: 86,400 s gave 4.7 % too much on
    the 23-h day and 4.1 % too little on the 25-h day."""
    ours = solar.daily_energy(solar.Site(lat, 0.0), day, CELL25, 0.01, timezone=tz)
    reference = pvlib_daily_energy(lat, 0.0, day, CELL25, 0.01, tz=tz)
    assert reference > 0 and abs(ours - reference) / reference < 1e-3


def test_a_day_without_dst_change_is_the_24_hours_from_local_midnight():
    site = solar.Site(*BERLIN)
    ours = solar.daily_energy(site, "2025-06-21", CELL25, 0.01, timezone="Europe/Berlin")
    old = solar.PowerProfile(solar.ClearSkyIrradiance(site, "2025-06-20T22:00Z"), CELL25, 0.01).energy(0.0, 86400.0)
    assert ours == float(old)
    assert ours == pytest.approx(46232.014412960125, rel=1e-9)  # the value before the DST fix


def test_local_day_where_the_clock_changes_at_midnight():
    """Cuba moves its clocks at midnight: 2025-03-09 starts at 01:00 (00:00 is skipped), and on
    2025-11-02 midnight comes twice; the day starts at the first."""
    start, length = solar_io.local_day("2025-03-09", "America/Havana")
    assert start == pd.Timestamp("2025-03-09T01:00-04:00") and length == 23 * 3600.0
    start, length = solar_io.local_day("2025-11-02", "America/Havana")
    assert start == pd.Timestamp("2025-11-02T00:00-04:00") and length == 25 * 3600.0
    assert solar_io.local_day("2025-03-30T00:00+01:00", "Europe/Berlin")[1] == 86400.0  # a fixed offset
    assert solar_io.local_day("2025-03-30")[1] == 86400.0  # UTC
    with pytest.raises(InputError, match="timezone.*not a known time zone"):
        solar_io.local_day("2025-03-30", "Europe/Atlantis")
    with pytest.raises(InputError, match="date.*not an ISO-8601 date"):
        solar.daily_energy(solar.Site(*BERLIN), "30/03/2025", CELL25)


def test_june_day_beats_december_day():
    site = solar.Site(52.4, 13.05)
    june, december = solar.daily_energy(site, ["2025-06-21", "2025-12-21"], CELL25)
    assert june > 5 * december > 0


def test_constant_sun_is_eq4():
    profile = solar.constant_power_profile(CELL25, 0.01)
    energy = np.array([0.0, 1.0, 3600.0, 5e4])
    end = solar.charge_end_time(energy, 100.0, profile)
    np.testing.assert_allclose(end - 100.0, energy / (CELL25 * 0.01), rtol=1e-12)


def test_charge_pauses_at_night_and_continues_next_day():
    site = solar.Site(52.4, 13.05)
    start = pd.Timestamp("2025-06-21T00:00Z")
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(site, start), CELL25)
    day = solar.daily_energy(site, "2025-06-21", CELL25)
    end = float(solar.charge_end_time(1.5 * day, 0.0, profile))
    assert 86400.0 < end < 2 * 86400.0
    assert float(profile.power(end)) > 0  # it ends in daylight
    np.testing.assert_allclose(float(profile.energy(0.0, end)), 1.5 * day, rtol=1e-9)
    # a start at night ends at the same time as a start at midnight when no energy arrives between
    t_dark = 60.0
    assert float(profile.power(t_dark)) == 0.0
    np.testing.assert_allclose(float(solar.charge_end_time(1.5 * day, t_dark, profile)), end, rtol=1e-12)


def test_charge_end_time_is_vectorised_and_inverts_the_energy():
    profile = solar.PowerProfile(solar.ClearSkyIrradiance(solar.Site(40.0, -3.7), "2025-04-01T06:00Z"),
                                 np.array([50.0, 120.0, CELL25]))
    energy = np.array([1e3, 2e4, 1.5e5])
    start = np.array([0.0, 3600.0, 7200.0])
    end = solar.charge_end_time(energy, start, profile)
    assert end.shape == (3,)
    for k in range(3):
        single = solar.PowerProfile(profile.irradiance, profile.scale[k] * 1000.0, 1.0)
        np.testing.assert_allclose(float(single.energy(start[k], end[k])), energy[k], rtol=1e-9)
    assert np.all(end > start)


@settings(max_examples=30, deadline=None)
@given(energy=st.floats(0.0, 4e5), start_h=st.floats(0.0, 72.0), lat=st.floats(-60.0, 60.0))
def test_real_sun_charge_never_faster_than_constant_sun_at_peak(energy, start_h, lat):
    irr = _profile(lat)
    real = solar.PowerProfile(irr, CELL25)
    t0 = start_h * 3600.0
    end_real = float(solar.charge_end_time(energy, t0, real))
    # the clear-sky grid grows by the days a charge needs: its peak is taken over the days it now covers
    constant = solar.constant_power_profile(CELL25, irradiance=irr.peak)
    assert end_real >= float(solar.charge_end_time(energy, t0, constant)) - 1e-6


_PROFILES = {}


def _profile(lat):
    key = round(lat / 15.0) * 15.0
    if key not in _PROFILES:
        _PROFILES[key] = solar.ClearSkyIrradiance(solar.Site(key, 10.0), "2025-03-20T00:00Z")
    return _PROFILES[key]


@pytest.mark.parametrize("model", ["haurwitz", "simplified_solis"])
def test_data_free_models_are_close_to_ineichen(model):
    ineichen = solar.daily_energy(solar.Site(52.4, 13.05), "2025-06-21", CELL25)
    other = solar.daily_energy(solar.Site(52.4, 13.05, model=model), "2025-06-21", CELL25)
    assert 0.75 < other / ineichen < 1.3


def test_tilted_panel_gains_in_winter():
    flat = solar.daily_energy(solar.Site(52.4, 13.05), "2025-12-21", CELL25)
    tilted = solar.daily_energy(solar.Site(52.4, 13.05, tilt=60.0, azimuth=180.0), "2025-12-21", CELL25)
    assert tilted > 1.3 * flat


@pytest.mark.parametrize("text", ["91,10", "-90.5,0", "45,181", "45", "a,b", "45,10,1e6"])
def test_bad_sites_are_one_line_errors(text):
    with pytest.raises(InputError) as info:
        solar_io.parse_site(text)
    assert "\n" not in str(info.value)


def test_parse_time_assumes_utc_and_converts_offsets():
    assert solar_io.parse_time("2025-03-20T06:00") == pd.Timestamp("2025-03-20T06:00Z")
    assert solar_io.parse_time("2025-03-20T07:00+01:00") == pd.Timestamp("2025-03-20T06:00Z")
    with pytest.raises(InputError):
        solar_io.parse_time("2025-13-40")
    with pytest.raises(InputError):
        solar_io.parse_time("yesterday-ish")


def write_series(path, values, step_min=10, start="2025-06-21T00:00:00+00:00", column="poa_W_m2", times=None):
    t0 = pd.Timestamp(start)
    if times is None:
        times = [t0 + pd.Timedelta(minutes=step_min * k) for k in range(len(values))]
    lines = [f"time,{column}"] + [f"{t.isoformat()},{v}" for t, v in zip(times, values)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_series_profile_integrates_and_repeats(tmp_path):
    values = [0.0] * 36 + [500.0] * 72 + [0.0] * 36  # one day of 10-min steps
    profile = solar.PowerProfile(solar_io.read_irradiance_csv(write_series(tmp_path / "s.csv", values)), CELL25)
    day = float(profile.energy(0.0, 86400.0))
    np.testing.assert_allclose(day, CELL25 * 0.01 * 0.5 * (72 * 600.0), rtol=1e-12)
    end = float(solar.charge_end_time(2.5 * day, 0.0, profile))
    assert 2 * 86400.0 < end < 3 * 86400.0
    np.testing.assert_allclose(float(profile.energy(0.0, end)), 2.5 * day, rtol=1e-9)


@pytest.mark.parametrize("case, needle", [
    ("gap", "gap"), ("negative", "allowed: a finite irradiance >= 0"), ("nan", "finite"),
    ("duplicate", "duplicate"), ("unsorted", "unsorted"), ("badtime", "not an ISO-8601"),
])
def test_bad_series_name_file_row_and_column(tmp_path, case, needle):
    t0 = pd.Timestamp("2025-06-21T00:00Z")
    times = [t0 + pd.Timedelta(minutes=10 * k) for k in range(6)]
    values = [0, 10, 20, 30, 40, 50]
    if case == "gap":
        times[4] = times[4] + pd.Timedelta(minutes=10)
        times[5] = times[5] + pd.Timedelta(minutes=10)
    elif case == "negative":
        values[3] = -5
    elif case == "nan":
        values[3] = "nan"
    elif case == "duplicate":
        times[3] = times[2]
    elif case == "unsorted":
        times[2] = times[0] - pd.Timedelta(minutes=10)
    path = write_series(tmp_path / "bad.csv", values, times=times)
    if case == "badtime":
        path.write_text(path.read_text().replace(times[2].isoformat(), "noon"))
    with pytest.raises(InputError) as info:
        solar_io.read_irradiance_csv(path)
    message = str(info.value)
    assert "\n" not in message and needle in message and "bad.csv" in message and "row" in message


# ------------------------------------------------------------------------------------------
# the lead's journey by cumulative energy (optim.model.charging) against event by event
# ------------------------------------------------------------------------------------------
def _journey_one_by_one(irradiance, scale, energy, flight, n, start):
    """Independent path: each recharge by charge_end_time, one design and one hop at a time."""
    profile = solar.PowerProfile.__new__(solar.PowerProfile)
    profile.irradiance, profile.scale = irradiance, np.asarray(scale)
    t = start
    for k in range(1, int(n) + 1):
        t += flight
        if k < n:
            t = float(solar.charge_end_time(energy, t, profile))
    return t - start


@pytest.mark.parametrize("which", ["clear-sky", "series-hold", "series-linear", "constant"])
def test_lead_journey_time_matches_event_by_event(which):
    import pandas as pd

    from optim.model import charging

    rng = np.random.default_rng(7)
    if which == "clear-sky":
        irr = solar.ClearSkyIrradiance(solar.Site(55.3, -160.5), "2025-09-01T00:00")
    elif which == "constant":
        irr = solar.ConstantIrradiance(800.0)
    else:
        times = pd.date_range("2025-03-01", periods=24 * 5, freq="h", tz="UTC")
        hour = np.arange(times.size) % 24
        values = np.clip(900 * np.sin((hour - 6) / 12 * np.pi), 0, None) * rng.uniform(0.2, 1.0, times.size)
        irr = solar.SeriesIrradiance(times, values, hold=which == "series-hold")
    size = 120
    scale = rng.uniform(0.02, 0.08, size) * 1e-1
    energy = rng.uniform(1e4, 2e5, size)
    flight = rng.uniform(300, 4000, size)
    n = rng.integers(1, 10, size)
    start = rng.uniform(0, 3 * 86400, size)
    got = charging.lead_journey_time(irr, scale, energy, flight, n, start)
    ref = np.array([_journey_one_by_one(irr, *args) for args in zip(scale, energy, flight, n, start)])
    np.testing.assert_allclose(got, ref, rtol=1e-9)
    if which == "constant":  # Eq. 3 of [1]: n flights and n - 1 charges of E / P
        np.testing.assert_allclose(got, n * flight + (n - 1) * energy / (scale * 800.0), rtol=1e-12)


def test_lead_journey_time_per_hop_and_broadcast_over_starts():
    from optim.model import charging

    irr = solar.ClearSkyIrradiance(solar.Site(45.0, 10.0), "2025-06-01T00:00")
    hops = np.array([1200.0, 1200.0, 500.0])
    starts = np.arange(0.0, 86400.0, 3 * 3600.0)
    grid = charging.lead_journey_time(irr, 1e-3, 5e4, hops, 3, starts[:, None], per_hop=True)
    assert grid.shape == (starts.size, 1)
    ref = []
    for s in starts:
        profile = solar.PowerProfile.__new__(solar.PowerProfile)
        profile.irradiance, profile.scale = irr, np.asarray(1e-3)
        t = s
        for k, f in enumerate(hops):
            t += f
            if k < hops.size - 1:
                t = float(solar.charge_end_time(5e4, t, profile))
        ref.append(t - s)
    np.testing.assert_allclose(grid[:, 0], ref, rtol=1e-9)


def test_lead_journey_time_beyond_horizon_is_inf():
    from optim.model import charging

    irr = solar.ClearSkyIrradiance(solar.Site(45.0, 10.0), "2025-06-01T00:00")
    tjt = charging.lead_journey_time(irr, 1e-3, [1e4, 1e9], 600.0, 3, 0.0, horizon=5 * 86400.0)
    assert np.isfinite(tjt[0]) and np.isposinf(tjt[1])


def test_series_with_byte_order_mark_reads_as_without(tmp_path):
    """A CSV saved by a spreadsheet starts with a UTF-8 byte order mark: the header is still ``time``."""
    values = [0.0, 100.0, 200.0, 100.0]
    plain = solar_io.read_irradiance_csv(write_series(tmp_path / "plain.csv", values))
    path = write_series(tmp_path / "bom.csv", values)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    bom = solar_io.read_irradiance_csv(path)
    np.testing.assert_array_equal(bom.values, plain.values)
    assert bom.start == plain.start


def test_series_not_utf8_is_one_line_naming_the_file(tmp_path):
    path = write_series(tmp_path / "latin.csv", [0.0, 100.0, 200.0])
    path.write_bytes(path.read_bytes() + b"# mesur\xe9 \xe0 Qu\xe9bec\n")
    with pytest.raises(InputError) as info:
        solar_io.read_irradiance_csv(path)
    message = str(info.value)
    assert "\n" not in message and "latin.csv" in message and "UTF-8" in message


@pytest.mark.parametrize("stamp", ["06/21/2025 00:20", "21.06.2025 00:20", "June 21 2025 00:20"])
def test_series_time_not_iso_is_refused_not_guessed(tmp_path, stamp):
    """``06/07/2025`` is June or July: the series refuses it, as ``--start`` does, rather than guess."""
    path = write_series(tmp_path / "us.csv", [0.0, 10.0, 20.0, 30.0])
    lines = path.read_text().splitlines()
    lines[3] = f"{stamp},20.0"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as info:
        solar_io.read_irradiance_csv(path)
    message = str(info.value)
    assert "\n" not in message and "us.csv" in message and "row 4" in message and "ISO-8601" in message


@pytest.mark.parametrize("value", [2500.0, 8.5e5, 1e9])
def test_series_irradiance_beyond_the_sun_is_refused(tmp_path, value):
    """A value above 2000 W/m2 is no sunlight on Earth (1361 W/m2 above the atmosphere): a unit slip
    (mW/m2, W/m2 summed over a period) gave a journey of a few minutes without a word."""
    path = write_series(tmp_path / "units.csv", [0.0, 400.0, value, 400.0, 0.0])
    with pytest.raises(InputError) as info:
        solar_io.read_irradiance_csv(path)
    message = str(info.value)
    assert "\n" not in message and "units.csv: row 4, column poa_W_m2" in message and "2000" in message


def test_series_all_dark_names_the_file(tmp_path):
    path = write_series(tmp_path / "night.csv", [0.0] * 6)
    with pytest.raises(InputError) as info:
        solar_io.read_irradiance_csv(path)
    message = str(info.value)
    assert "\n" not in message and "night.csv" in message and "0" in message


@pytest.mark.parametrize("start", ["9999-06-21T00:00Z", "5999-06-21T00:00Z"])
def test_clear_sky_start_beyond_the_solar_position_algorithm_is_refused(start):
    """NREL SPA (Reda and Andreas 2004) holds for the years -2000 to 6000; a start in 9999 gave a TJT
    from an extrapolated sun without a word (the charge may run 400 days on from the start)."""
    with pytest.raises(InputError) as info:
        solar.ClearSkyIrradiance(solar.Site(45.0, 10.0), start)
    message = str(info.value)
    assert "\n" not in message and message.startswith("start: ") and "6000" in message
    solar.ClearSkyIrradiance(solar.Site(45.0, 10.0), "5998-06-21T00:00Z")  # still inside


@pytest.mark.parametrize("start", ["2020-06-21T12:00Z", "2025-06-20T12:00Z"])
def test_series_start_before_its_first_sample_continues_periodically(tmp_path, start):
    """A one-day series started whole days before its first sample is the same sun: the charge
    ended five years late (inverse clamped to the series' first cycle), a TJT of inf in simulate."""
    from optim.model import charging

    values = [0.0] * 36 + [500.0] * 72 + [0.0] * 36  # one day of 10-min steps from 2025-06-21 00:00 UTC
    path = write_series(tmp_path / "s.csv", values)
    same = solar_io.read_irradiance_csv(path, start="2025-06-21T12:00Z")
    early = solar_io.read_irradiance_csv(path, start=start)
    profile = solar.PowerProfile(early, CELL25)
    reference = solar.PowerProfile(same, CELL25)
    day = float(reference.energy(0.0, 86400.0))
    for energy in (0.1 * day, day, 2.5 * day):
        np.testing.assert_allclose(solar.charge_end_time(energy, 0.0, profile),
                                   solar.charge_end_time(energy, 0.0, reference), rtol=1e-9)
    args = (CELL25 * 0.01 / 1000.0, 0.5 * day, 1800.0, 4)
    np.testing.assert_allclose(charging.lead_journey_time(early, *args),
                               charging.lead_journey_time(same, *args), rtol=1e-9)


def test_series_of_part_of_a_day_is_not_repeated_as_if_it_were_days(tmp_path):
    """A daylight-only file (06:00 to 18:00) repeated every 13 h gave a journey with no nights: 28.9 h
    where the same sun with its nights takes 56.7 h. Past the end of a series that is not whole days
    the journey is refused, naming the file; within it, it is computed."""
    from optim.model import charging

    values = [0.0, 200.0, 400.0, 600.0, 800.0, 600.0, 400.0, 200.0, 0.0]  # 06:00 to 14:00, hourly
    path = write_series(tmp_path / "daylight.csv", values, step_min=60, start="2025-06-21T06:00:00+00:00")
    sun = solar_io.read_irradiance_csv(path)
    scale = CELL25 * 0.01 / 1000.0
    inside = charging.lead_journey_time(sun, scale, 0.1 * sun.period_energy * scale, 600.0, 2)
    assert np.isfinite(inside) and inside < 9 * 3600.0
    with pytest.raises(InputError) as info:
        charging.lead_journey_time(sun, scale, 0.6 * sun.period_energy * scale, 600.0, 3)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{path}: ") and "not whole days" in message
    with pytest.raises(InputError, match="not whole days"):
        solar.charge_end_time(1.5 * sun.period_energy * scale, 0.0, solar.PowerProfile(sun, CELL25))


@pytest.mark.parametrize("first", ["optim.model.solar_power", "optim.model.solar"])
def test_either_solar_module_imports_first_in_a_fresh_process(first):
    """solar re-exports solar_power's names; importing solar_power first was a circular ImportError."""
    import subprocess
    import sys
    from pathlib import Path

    code = (f"import {first}\nfrom optim.model.solar import PowerProfile, power_scale\n"
            "from optim.model import chain, solar_power\n"
            "assert PowerProfile is solar_power.PowerProfile\n"
            "assert float(power_scale(150.0, 0.01, 0.5)) == float(chain.panel_power(150.0, 0.01, 1.0, 0.5)) / 1000\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parents[2])
    assert done.returncode == 0, done.stderr
