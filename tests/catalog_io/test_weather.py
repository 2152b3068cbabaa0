"""Weather files (optim.weather) and the charging power they give (optim.model.panel).

The reference values are computed here directly with pvlib (or, with the temperature model off,
from the raw TMY3 text with no pvlib at all) on pvlib's bundled Sand Point TMY3 file.
"""

import csv
import math

import numpy as np
import pytest

from optim import weather
from optim.errors import InputError
from optim.model import panel

CELL25_POWER_PER_AREA = 0.25 / 15.21e-4  # [W/m^2]: 0.25 W on 39 x 39 mm (seed note 1, [1] Table 2)
AREA = 0.01  # the paper's 100 cm^2 [m^2]


@pytest.fixture(scope="module")
def sand_point():
    return weather.read_weather("sand-point")


@pytest.fixture(scope="module")
def sand_point_text():
    return weather.resolve("sand-point").read_text(encoding="utf-8")


def _model_day(w, day, **kw):
    frame, note = weather.match_window(w, f"2027-{day}", f"2027-{day}T23:59")
    out = panel.charging_power(frame, CELL25_POWER_PER_AREA, AREA, w.latitude, w.longitude, w.altitude, **kw)
    return float(out["power"].sum() * 3600.0), frame, note


def _pvlib_day(month, day, temperature=True):
    """Daily energy straight from pvlib: read_tmy3, Faiman, PVWatts; TMY3 hours end at their label."""
    import pandas as pd
    import pvlib

    data, _ = pvlib.iotools.read_tmy3(str(weather.resolve("sand-point")), map_variables=True)
    start = data.index - pd.Timedelta(hours=1)
    rows = data[(start.month == month) & (start.day == day)]
    assert len(rows) == 24
    temp = (pvlib.temperature.faiman(rows["ghi"], rows["temp_air"], rows["wind_speed"]) if temperature
            else 25.0)
    power = pvlib.pvsystem.pvwatts_dc(rows["ghi"], temp, CELL25_POWER_PER_AREA * AREA, -0.0047)
    return float(np.sum(power) * 3600.0)


def _raw_ghi_day(text, month, day):
    """Sum of GHI [W/m^2 h] of one day from the raw TMY3 rows (hour-ending labels 01:00 ... 24:00)."""
    rows = list(csv.reader(text.splitlines()[2:]))
    return sum(float(r[4]) for r in rows if r[0][:5] == f"{month:02d}/{day:02d}")


@pytest.mark.parametrize("day, month, dom", [("06-21", 6, 21), ("12-21", 12, 21)])
def test_daily_energy_equals_pvlib_directly(sand_point, day, month, dom):
    energy, frame, _ = _model_day(sand_point, day)
    assert len(frame) == 24
    assert energy == pytest.approx(_pvlib_day(month, dom), rel=1e-6)


@pytest.mark.parametrize("day, month, dom", [("06-21", 6, 21), ("12-21", 12, 21)])
def test_temperature_off_is_rated_power_times_ghi(sand_point, sand_point_text, day, month, dom):
    energy, _, _ = _model_day(sand_point, day, temperature_model="none")
    ghi_wh = _raw_ghi_day(sand_point_text, month, dom)  # [W h / m^2]
    assert energy == pytest.approx(CELL25_POWER_PER_AREA * AREA * ghi_wh / 1000.0 * 3600.0, rel=1e-9)
    assert _pvlib_day(month, dom, temperature=False) == pytest.approx(energy, rel=1e-9)


def test_temperature_and_night_change_the_power(sand_point):
    on, frame, _ = _model_day(sand_point, "06-21")
    off, _, _ = _model_day(sand_point, "06-21", temperature_model="none")
    assert on != pytest.approx(off, rel=1e-4)  # the temperature model acts
    out = panel.charging_power(frame, CELL25_POWER_PER_AREA, AREA, 55.317, -160.517)
    dark = frame["ghi"].to_numpy() == 0
    assert dark.any() and (out["power"].to_numpy()[dark] == 0).all()  # no charging at night
    assert (out["power"].to_numpy()[~dark] > 0).all()


def test_tilted_panel_equals_pvlib_transposition(sand_point):
    import pandas as pd
    import pvlib

    frame, _ = weather.match_window(sand_point, "2027-12-21", "2027-12-22")
    got = panel.plane_of_array(frame, sand_point.latitude, sand_point.longitude, sand_point.altitude,
                               tilt=40.0, azimuth=180.0)
    mid = frame.index + pd.Timedelta(minutes=30)
    sun = pvlib.solarposition.get_solarposition(mid, 55.317, -160.517, 7.0)
    want = pvlib.irradiance.get_total_irradiance(40.0, 180.0, sun["apparent_zenith"].to_numpy(),
                                                 sun["azimuth"].to_numpy(), frame["dni"].to_numpy(),
                                                 frame["ghi"].to_numpy(), frame["dhi"].to_numpy())["poa_global"]
    assert np.allclose(got.to_numpy(), np.asarray(want), rtol=1e-12, atol=1e-9)
    assert got.sum() > 0 and not np.allclose(got.to_numpy(), frame["ghi"].to_numpy())
    flat = panel.plane_of_array(frame, 55.317, -160.517)
    assert (flat.to_numpy() == frame["ghi"].to_numpy()).all()


def test_power_series_plugs_into_the_solar_power_profile(sand_point):
    from optim.model.solar import PowerProfile, SeriesIrradiance

    frame, _ = weather.match_window(sand_point, "2027-06-21", "2027-06-22")
    out = panel.charging_power(frame, CELL25_POWER_PER_AREA, AREA, 55.317, -160.517)
    profile = PowerProfile(SeriesIrradiance(out.index, out["effective_irradiance"]), CELL25_POWER_PER_AREA, AREA)
    # one whole period of the series: the trapezoid of a periodic series is the sum of its samples
    assert float(profile.energy(0.0, 86400.0)) == pytest.approx(out["power"].sum() * 3600.0, rel=1e-12)


def test_typical_year_matched_by_month_day_hour_and_said_so(sand_point):
    frame, note = weather.match_window(sand_point, "2031-03-05T10:00", "2031-03-05T13:00")
    assert frame.index[0].year == 2031 and len(frame) == 3
    same = sand_point.data.loc["2001-03-05 10:00":"2001-03-05 12:00"]
    assert (frame.to_numpy() == same.to_numpy()).all()
    assert "typical meteorological year" in note and "month, day and hour" in note
    leap, note = weather.match_window(sand_point, "2028-02-29", "2028-03-01")
    assert (leap.to_numpy() == sand_point.data.loc["2001-02-28"].to_numpy()).all()
    assert "29 February read as 28 February" in note


def test_tmy3_hours_are_moved_to_their_start(sand_point, sand_point_text):
    # first data line "01/01/1997,01:00" is the hour 00:00-01:00 of 1 January
    first = next(csv.reader(sand_point_text.splitlines()[2:3]))
    assert sand_point.data.index[0].hour == 0 and sand_point.data["ghi"].iloc[0] == float(first[4])
    assert len(sand_point.data) == 8760 and sand_point.typical and sand_point.format == "tmy3"


def test_epw_reads_like_the_same_tmy3(tmp_path, sand_point, sand_point_text):
    """An EPW written from the TMY3 rows: both readers give the same hourly frame."""
    rows = list(csv.reader(sand_point_text.splitlines()[2:]))
    lines = ["LOCATION,Sand Point,AK,USA,TMY3,703165,55.317,-160.517,-9.0,7.0"]
    lines += ["DESIGN CONDITIONS,0", "TYPICAL/EXTREME PERIODS,0", "GROUND TEMPERATURES,0",
              "HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0", "COMMENTS 1,test", "COMMENTS 2,test",
              "DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31"]
    for r in rows:
        month, dom, year = r[0].split("/")
        hour = int(r[1][:2])
        f = ["0"] * 35
        f[0:6] = [year, str(int(month)), str(int(dom)), str(hour), "60", "x"]
        f[6], f[13], f[14], f[15], f[20], f[21] = r[31], r[4], r[7], r[10], r[43], r[46]
        lines.append(",".join(f))
    path = tmp_path / "sand.epw"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    w = weather.read_weather(path)
    assert w.format == "epw" and w.latitude == pytest.approx(55.317)
    assert (w.data.index == sand_point.data.index).all()
    assert np.array_equal(w.data.to_numpy(), sand_point.data.to_numpy())


def _tmy3_with(tmp_path, text, line, column, value, name="tmy3.csv"):
    lines = text.splitlines()
    fields = lines[line - 1].split(",")
    fields[column] = value
    lines[line - 1] = ",".join(fields)
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _csv(tmp_path, body, name="w.csv"):
    path = tmp_path / name
    path.write_text(body, encoding="utf-8")
    return path


CSV_OK = ("time,ghi_W_m2,temp_air_C,wind_speed_m_s\n2026-06-01T00:00Z,0,10,2\n2026-06-01T01:00Z,100,11,2\n"
          "2026-06-01T02:00Z,300,12,3\n")


def _bad_inputs(tmp_path, text):
    lines = text.splitlines()
    no_ghi = tmp_path / "noghi.csv"
    no_ghi.write_text("\n".join([lines[0], lines[1].replace("GHI (W/m^2)", "GHX")] + lines[2:]) + "\n")
    gap = tmp_path / "gap.csv"
    gap.write_text("\n".join(lines[:100] + lines[101:]) + "\n")
    return {
        "missing column (TMY3)": (no_ghi, "missing column GHI (W/m^2)"),
        "missing column (CSV)": (_csv(tmp_path, "time,temp_air_C\n2026-01-01T00:00Z,3\n", "m.csv"),
                                 "missing column ghi_W_m2"),
        "gap (missing hour)": (gap, "gap.csv:101: a gap"),
        "gap (empty value)": (_csv(tmp_path, CSV_OK.replace(",100,", ",,"), "e.csv"),
                              "e.csv:3: column ghi_W_m2: empty value"),
        "negative irradiance": (_tmy3_with(tmp_path, text, 2000, 4, "-5"),
                                "tmy3.csv:2000: column GHI (W/m^2): -5 is negative"),
        "missing-value code": (_tmy3_with(tmp_path, text, 500, 31, "-9900", "code.csv"),
                               "code.csv:500: column Dry-bulb (C): -9900 is the format's missing-value code"),
        "text in a number column": (_tmy3_with(tmp_path, text, 700, 46, "calm", "text.csv"),
                                    "text.csv:700: column Wspd (m/s): empty, not a number"),
        "unknown format": (_csv(tmp_path, "hello,world\n1,2\n", "u.csv"), "unknown weather format"),
        "no such file": (tmp_path / "none.epw", "none.epw: no such file"),
    }


@pytest.mark.parametrize("case", ["missing column (TMY3)", "missing column (CSV)", "gap (missing hour)",
                                  "gap (empty value)", "negative irradiance", "missing-value code",
                                  "text in a number column", "unknown format", "no such file"])
def test_bad_weather_file_one_line(tmp_path, sand_point_text, case):
    path, message = _bad_inputs(tmp_path, sand_point_text)[case]
    with pytest.raises(InputError) as err:
        weather.read_weather(path)
    text = str(err.value)
    assert "\n" not in text and str(path.name) in text
    assert message in text, text


def test_window_outside_a_measured_series(tmp_path):
    w = weather.read_weather(_csv(tmp_path, CSV_OK))
    assert not w.typical and w.format == "csv"
    frame, note = weather.match_window(w, "2026-06-01T01:00Z", "2026-06-01T03:00Z")
    assert frame["ghi"].tolist() == [100.0, 300.0] and note == ""
    with pytest.raises(InputError, match=r"^window .* outside the dates of .*w\.csv") as err:
        weather.match_window(w, "2026-06-01T01:00Z", "2026-06-01T04:00Z")
    assert "\n" not in str(err.value)
    with pytest.raises(InputError, match="the end must be after the start"):
        weather.match_window(w, "2026-06-01T02:00Z", "2026-06-01T01:00Z")


@pytest.mark.parametrize("q", [0, -0.1, 1.5, math.nan, "p90"])
def test_quantile_outside_0_1(q):
    with pytest.raises(InputError, match=r"^quantile .*allowed: a number in \(0, 1\]$"):
        weather.check_quantile(q)


@pytest.mark.parametrize("q", [0.5, 0.9, 1])
def test_quantile_inside(q):
    assert weather.check_quantile(q) == q


def test_csv_without_temperature_needs_the_model_off(tmp_path):
    w = weather.read_weather(_csv(tmp_path, "time,ghi_W_m2\n2026-06-01T00:00Z,0\n2026-06-01T01:00Z,500\n"))
    out = panel.charging_power(w.data, CELL25_POWER_PER_AREA, AREA, 50.0, 10.0, temperature_model="none")
    assert out["power"].tolist() == pytest.approx([0.0, CELL25_POWER_PER_AREA * AREA * 0.5], rel=1e-12)
    with pytest.raises(InputError, match="temp_air"):
        panel.charging_power(w.data, CELL25_POWER_PER_AREA, AREA, 50.0, 10.0)


def test_pvgis_tmy_csv_reads_like_the_same_rows(tmp_path, sand_point):
    """A PVGIS TMY CSV written from the Sand Point rows (clock times written as UTC)."""
    d = sand_point.data
    lines = ["Latitude (decimal degrees):\t55.317", "Longitude (decimal degrees):\t-160.517",
             "Elevation (m):\t7.0", "Irradiance Time Offset (h):\t0.0", "month,year"]
    lines += [f"{m},2005" for m in range(1, 13)]
    lines.append("time(UTC),T2m,RH,G(h),Gb(n),Gd(h),IR(h),WS10m,WD10m,SP")
    for t, r in zip(d.index, d.itertuples()):
        lines.append(f"2005{t:%m%d:%H%M},{r.temp_air},80,{r.ghi},{r.dni},{r.dhi},300,{r.wind_speed},"
                     f"{r.wind_direction},101000")
    lines += ["T2m: 2-m air temperature (degree Celsius)", "G(h): Global irradiance on the horizontal plane (W/m2)"]
    path = tmp_path / "pvgis_tmy.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    w = weather.read_weather(path)
    assert w.format == "pvgis" and w.typical
    assert (w.latitude, w.longitude, w.altitude) == (55.317, -160.517, 7.0)
    assert str(w.data.index.tz) == "UTC" and w.data.index[0].year == weather.TYPICAL_YEAR
    assert (w.data.index.tz_localize(None) == d.index.tz_localize(None)).all()
    assert np.array_equal(w.data.to_numpy(), d.to_numpy())


def test_csv_time_not_iso_is_refused_not_guessed(tmp_path):
    """``06/01/2026 01:00`` (1 June or 6 January?) is refused with its line, as ``--start`` is."""
    path = _csv(tmp_path, CSV_OK.replace("2026-06-01T01:00Z", "06/01/2026 01:00"), "us.csv")
    with pytest.raises(InputError) as err:
        weather.read_weather(path)
    text = str(err.value)
    assert "\n" not in text and "us.csv:3: column time" in text and "ISO-8601" in text, text


def test_csv_irradiance_beyond_the_sun_is_refused(tmp_path):
    """GHI 30000 W/m2 (a unit slip) is no sunlight on Earth: refused with its line, not charged from."""
    path = _csv(tmp_path, CSV_OK.replace(",300,", ",30000,"), "units.csv")
    with pytest.raises(InputError) as err:
        weather.read_weather(path)
    text = str(err.value)
    assert "\n" not in text and "units.csv:4: column ghi_W_m2: 30000" in text and "2000" in text, text


def test_a_truncated_typical_year_says_so(tmp_path, sand_point_text):
    """A TMY3 cut after 100 hours was refused as 'line 102: a gap: 2002-01-05 03:00 follows 2001-01-05
    02:00' (pvlib moves the last row to the next year): the file is short, not gapped."""
    path = tmp_path / "short.csv"
    path.write_text("\n".join(sand_point_text.splitlines()[:102]) + "\n", encoding="utf-8")
    with pytest.raises(InputError) as err:
        weather.read_weather(path)
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"{path}: 100 hourly rows") and "8760" in text, text
