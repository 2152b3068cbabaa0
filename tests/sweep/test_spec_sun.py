"""Sweep specs: a real sun that ``optim design`` refuses is refused at load, in one line naming the [model] key.

The sun (``sun``, ``site``, ``start``, ``weather``, ``start_window``, ``start_step``, ``quantile``,
``tilt_deg``, ``azimuth_deg``) is shared by every scenario of a spec, so each case below used to load
and then give one error row per scenario (or, for a quantile or start_step without a window, a
tilt, site or start under the constant sun, be ignored). Each spec is one of the shipped
``studies/specs/clear_sky.toml`` and ``weather.toml`` with one ``[model]`` key changed.
"""

import math
from pathlib import Path

import pytest

from optim import sweep

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "studies" / "specs"
CLEAR = (SPECS / "clear_sky.toml").read_text()
WEATHER = (SPECS / "weather.toml").read_text()
C_START = 'start = "2025-03-15T05:09:00+00:00"'
C_SITE = "site = [69.65, 18.96]"
W_START = 'start = "1990-06-01T12:00:00+00:00"'
#: A measured series (10 days of June 2025) near Sand Point; MEASURED_START is inside it.
MEASURED = 'weather = "measured.csv"\nsite = [55.3, -160.5]'
MEASURED_START = 'start = "2025-06-02T12:00:00+00:00"'


def _measured_csv(path, weather=True):
    """Hourly GHI (a clear-ish day shape) from 2025-06-01 for 10 days; with air temperature and wind or not."""
    lines = ["time,ghi_W_m2" + (",temp_air_C,wind_speed_m_s" if weather else "")]
    for hour in range(240):
        h = hour % 24
        ghi = max(0.0, 800.0 * math.sin(math.pi * (h - 6) / 12)) if 6 <= h <= 18 else 0.0
        lines.append(f"2025-06-{1 + hour // 24:02d}T{h:02d}:00:00,{ghi:.1f}" + (",15,2" if weather else ""))
    path.write_text("\n".join(lines) + "\n")


def _set(base, *pairs):
    """The spec ``base`` with each (old, new) text replaced: (text, edits) [-]."""
    return base, list(pairs)


def _add(base, line):
    """The spec ``base`` with one ``[model]`` line added after its start [-]."""
    start = C_START if base is CLEAR else W_START
    return _set(base, (start, f"{start}\n{line}"))


def _measured(start, weather=MEASURED):
    """weather.toml on the measured series, with this start (and any line after it) [-]."""
    return _set(WEATHER, ('weather = "sand-point"', weather), (W_START, start))


CONSTANT = ('sun = "clear-sky"\n', "")
# (id, (base spec, [(old, new)]), the [model] key named, a part of the message)
CASES = [
    ("clear-sky start past the solar position's years", _set(CLEAR, (C_START, 'start = "5999-01-01T00:00:00Z"')),
     "start", "allowed: a start before 5998-11-27"),
    ("clear-sky window past the solar position's years",
     _set(CLEAR, (C_START, 'start_window = "5999-01-01:5999-01-02"')), "start_window",
     "allowed: a start before 5998-11-27"),
    ("site altitude out of range", _set(CLEAR, (C_SITE, "site = [69.65, 18.96, 1e7]")), "site",
     "allowed: a number in [-500, 9000]"),
    ("quantile without a window", _add(CLEAR, "quantile = 0.5"), "quantile",
     "got 0.5; only with [model] start_window FIRST:LAST"),
    ("start_step without a window", _add(WEATHER, 'start_step = "daily"'), "start_step",
     "got daily; only with [model] start_window FIRST:LAST"),
    ("start and a window", _add(WEATHER, 'start_window = "1990-06-01:1990-06-02"'), "start",
     "and [model] start_window: give one of them"),
    ("weather under clear-sky", _add(CLEAR, 'weather = "sand-point"'), "weather", "only with [model] sun weather"),
    ("tilt under the constant sun", _set(CLEAR, CONSTANT, (C_SITE + "\n", ""), (C_START, "tilt_deg = 30")),
     "tilt_deg", "got 30; only with [model] sun clear-sky or weather: the constant sun is the panel's irradiance"),
    ("site under the constant sun", _set(CLEAR, CONSTANT, (C_START + "\n", "")), "site",
     "only with [model] sun clear-sky"),
    ("start under the constant sun", _set(CLEAR, CONSTANT, (C_SITE + "\n", "")), "start",
     "only with [model] sun clear-sky or weather"),
    ("weather tilt above 90 deg", _add(WEATHER, "tilt_deg = 120"), "tilt_deg",
     "got 120; allowed: [0, 90] deg from horizontal"),
    ("weather azimuth 360 deg", _add(WEATHER, "azimuth_deg = 360"), "azimuth_deg",
     "got 360; allowed: [0, 360) deg clockwise from north"),
    ("site far from the weather's station", _add(WEATHER, "site = [0, 0]"), "site",
     "allowed: a site within 200 km of the weather's"),
    ("start before a measured file", _measured('start = "2025-05-01T12:00:00+00:00"'), "start",
     "outside the dates of"),
    ("start far past a measured file", _measured('start = "5999-06-02T12:00:00+00:00"'), "start",
     "allowed: starts inside the file"),
    ("window outside a measured file", _measured('start_window = "2025-06-09:2025-06-12"'), "start_window",
     "allowed: starts inside the file"),
    ("measured file without a site", _measured(MEASURED_START, 'weather = "measured.csv"'), "site",
     "gives no latitude and longitude; give the site"),
    ("tilt with a GHI-only file", _measured(MEASURED_START + "\ntilt_deg = 30"), "tilt_deg",
     "the weather has no dni and dhi; allowed: tilt 0"),
    ("file without air temperature and wind", _measured(MEASURED_START, MEASURED.replace("measured", "ghi_only")),
     "weather", "no column temp_air_C, wind_speed_m_s"),
    ("unknown clear_sky_model", _add(CLEAR, 'clear_sky_model = "nope"'), "clear_sky_model", "unknown key"),
    # both were 'SPEC: [model] sun constant: weather and start_window need a real sun' (no line, a key not given)
    ("start_window under the constant sun", _set(CLEAR, CONSTANT, (C_SITE + "\n", ""),
                                                (C_START, 'start_window = "2026-06-01:2026-06-02"')),
     "start_window", "only with [model] sun clear-sky or weather"),
    ("weather under the constant sun", _set(CLEAR, CONSTANT, (C_SITE + "\n", ""), (C_START, 'weather = "sand-point"')),
     "weather", "only with [model] sun weather"),
    # a flat panel's azimuth turned nothing: the designs of azimuth 90 were those of 180, silently
    ("azimuth of a flat panel", _add(CLEAR, "azimuth_deg = 90"), "azimuth_deg",
     "got 90; only with [model] tilt_deg > 0 (a flat panel faces no direction)"),
    ("azimuth under the constant sun", _set(CLEAR, CONSTANT, (C_SITE + "\n", ""), (C_START, "azimuth_deg = 90")),
     "azimuth_deg", "got 90; only with [model] tilt_deg > 0"),
]


def _write(tmp_path, base, edits):
    text = base
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    _measured_csv(tmp_path / "measured.csv")
    _measured_csv(tmp_path / "ghi_only.csv", weather=False)
    path = tmp_path / "spec.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_a_real_sun_every_scenario_would_refuse_is_one_line_at_load(case, tmp_path, cli):
    _, (base, edits), key, needle = case
    path = _write(tmp_path, base, edits)
    status, out, err = cli("sweep", path, "--out", tmp_path / "out", "--quiet", "--no-report", "--no-figures")
    assert status == 2 and out == "" and err.count("\n") == 1, err
    lines = path.read_text().splitlines()
    line = next((i for i, t in enumerate(lines, 1) if t.startswith(f"{key} =")), 1)
    assert f"{path}:{line}: [model] {key}: " in err, err
    assert needle in err, err
    assert "--" not in err.split(f"[model] {key}: ", 1)[1]  # spec keys, no command-line flags
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("name", sorted(p.name for p in SPECS.glob("*.toml")))
def test_the_shipped_specs_load(name):
    spec = sweep.load_spec(SPECS / name)
    assert spec.n_scenarios > 0


def test_a_measured_file_with_a_site_and_a_start_inside_it_loads(tmp_path):
    path = _write(tmp_path, *_measured(MEASURED_START))
    spec = sweep.load_spec(path)
    assert spec.model["weather"] == str(tmp_path / "measured.csv") and spec.model["site"] == (55.3, -160.5, 0.0)


def test_the_sweep_reads_the_weather_file_once(monkeypatch):
    """load_spec reads the file and builds the sun for its checks; the scenarios of the same process reuse both."""
    from optim import weather as weather_io
    from optim.design import robust

    robust._WEATHER.clear()
    robust._IRRADIANCE.clear()
    reads = []
    read = weather_io.read_weather
    monkeypatch.setattr(weather_io, "read_weather", lambda *a, **k: reads.append(a) or read(*a, **k))
    spec = sweep.load_spec(SPECS / "weather.toml")
    rows = sweep.evaluate_scenario(spec, 0)
    assert (rows["status"] != "error").all()
    assert len(reads) == 1
