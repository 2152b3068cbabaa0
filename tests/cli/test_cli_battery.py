"""``optim battery`` command line."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from optim.design import battery as b


def test_default_json_matches_library(cli):
    status, out, err = cli("battery", "--format", "json")
    assert status == 0 and err == ""
    rows = json.loads(out)
    assert [r["height_m"] for r in rows] == [100.0, 300.0, 500.0]
    for key in ("height_m", "battery_mass_kg", "e_a2g_J", "hover_time_s", "throughput_bits_per_Hz", "method",
                "status", "at_bound"):
        assert key in rows[0]
    ref = b.bisection(b.Mission(height=np.array([100.0, 300.0, 500.0])))
    np.testing.assert_allclose([r["battery_mass_kg"] for r in rows], ref.battery_mass, rtol=1e-12)
    np.testing.assert_allclose([r["e_a2g_J"] for r in rows], ref.e_a2g, rtol=1e-12)
    assert all(r["method"] == "bisection" and r["status"] == "optimal" and r["at_bound"] == "" for r in rows)


def test_methods_objectives_and_formats(cli):
    status, out, _ = cli("battery", "--height", "300", "--method", "ipopt", "--objective", "throughput",
                         "--units", "paper", "--format", "json")
    assert status == 0
    # second solver: scipy's bounded Brent search on R = tau log2(1 + SNR) of [1], Eq. 5 (tau with
    # the paper's literal units) built from Eq. 7 and P(0); neither IPOPT nor Algorithm 1
    from scipy.optimize import minimize_scalar

    from optim.model import energy, link, propulsion

    def rate(m):
        return float(link.achievable_rate(energy.available_energy(m, 300.0), propulsion.hover_power(5.5 + m), 300.0,
                                          units="paper"))

    brent = minimize_scalar(lambda m: -rate(m), bounds=(0.0, 20.0), method="bounded", options={"xatol": 1e-9}).x
    assert json.loads(out)[0]["battery_mass_kg"] == pytest.approx(brent, abs=1e-6)
    assert brent == pytest.approx(15.1221, abs=1e-4)  # the value it gives, rounded to 0.1 g
    status, out, _ = cli("battery", "--height", "300", "--method", "qp", "--format", "csv")
    assert status == 0 and out.splitlines()[0].startswith("height_m,battery_mass_kg")
    status, out, _ = cli("battery", "--speed", "30", "--format", "json")
    assert all(r["at_bound"] == "upper" and r["battery_mass_kg"] == 20.0 for r in json.loads(out))
    status, out, _ = cli("battery", "--speed", "15", "--method", "approx", "--format", "json")
    assert all(r["status"] == "infeasible" and r["e_a2g_J"] < 0 for r in json.loads(out))
    status, out, _ = cli("battery", "--objective", "hover-time")
    assert status == 0 and "hover-time" in out


def test_approx_near_zero_airframe_mass_says_the_approximation_fails(cli):
    status, out, err = cli("battery", "--method", "approx", "--airframe-mass", "1e-9", "--format", "json")
    assert status == 0
    rows = json.loads(out)
    assert all(r["status"] == "approximation-infeasible" and r["e_a2g_J"] < 0 for r in rows)
    assert err.count("\n") == 1 and err.startswith("optim battery: warning: --method approx: at H = 100, 300, 500 m")
    assert "(--method bisection) is feasible" in err
    status, out, _ = cli("battery", "--method", "bisection", "--airframe-mass", "1e-9", "--format", "json")
    assert all(r["status"] == "optimal" and r["e_a2g_J"] > 0 for r in json.loads(out))
    status, out, err = cli("battery", "--method", "approx", "--format", "json")  # the paper's case: no warning
    assert err == "" and all(r["status"] == "optimal" for r in json.loads(out))


BAD = [
    (["--airframe-mass", "0"], "--airframe-mass"),
    (["--airframe-mass", "-1"], "--airframe-mass"),
    (["--max-battery-mass", "0"], "--max-battery-mass"),
    (["--height", "100", "-5"], "--height"),
    (["--distance", "0"], "--distance"),
    (["--speed", "-25"], "--speed"),
    (["--climb-speed", "0"], "--climb-speed"),
    (["--accel", "0"], "--accel"),
    (["--accel", "9.8"], "--accel"),
    (["--accel", "12"], "--accel"),
    (["--height", "5"], "no cruise phase"),
    (["--energy-density", "0"], "--energy-density"),
    (["--energy-density", "1500"], "--energy-density"),
    (["--dc-efficiency", "1.5"], "--dc-efficiency"),
    (["--dc-efficiency", "0"], "--dc-efficiency"),
    (["--speed", "nan"], "--speed"),
    (["--method", "qp", "--objective", "throughput"], "--method qp"),
    (["--speed", "fast"], "--speed"),
    (["--objective", "range"], "--objective"),
]


@pytest.mark.parametrize("argv,needle", BAD)
def test_bad_input_one_line_exit_2(cli, argv, needle):
    status, out, err = cli("battery", *argv)
    assert status == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err
    assert "Traceback" not in err


def test_bad_input_subprocess():
    proc = subprocess.run([sys.executable, "-m", "optim", "battery", "--accel", "10"], capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "m(g - a) would vanish" in proc.stderr


@pytest.mark.parametrize("argv, line", [
    # a 2.5e268 kg battery, status not-converged, exit 0
    (["--max-battery-mass", "1e300"], "optim battery: error: --max-battery-mass: got 1e+300 kg, allowed: (0, 10000] kg"),
    # E_A2G = -inf marked infeasible, exit 0
    (["--airframe-mass", "1e300"], "optim battery: error: --airframe-mass: got 1e+300 kg, allowed: (0, 10000] kg"),
    (["--airframe-mass", "1e50"], "optim battery: error: --airframe-mass: got 1e+50 kg, allowed: (0, 10000] kg"),
    (["--height", "100", "1e300"], "optim battery: error: --height: got 1e+300 m, allowed: (0, 10000] m"),
])
def test_absurd_masses_and_heights_are_refused_with_their_range(cli, argv, line):
    status, out, err = cli("battery", *argv)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(line), err


def test_the_battery_help_states_the_mass_and_height_caps():
    from optim.api_battery import MAX_HEIGHT_M, MAX_MASS_KG
    from optim.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command").choices["battery"]
    helps = {a.option_strings[-1]: a.help for a in sub._actions if a.option_strings}
    for flag in ("--airframe-mass", "--max-battery-mass"):
        assert f"at most {MAX_MASS_KG:g}" in helps[flag], helps[flag]
    assert f"at most {MAX_HEIGHT_M:g}" in helps["--height"]


@pytest.mark.parametrize("argv, line", [
    # approx: a blank (NaN) mass with status "optimal"; qp: "ValueError: Parameter value must be nonnegative."
    (["--speed", "5e-324"], "optim battery: error: --speed: got 4.94066e-324 m/s, allowed: [0.001, 343] m/s"),
    (["--climb-speed", "5e-324"], "optim battery: error: --climb-speed: got 4.94066e-324 m/s, allowed: [0.001, 343] m/s"),
    # bisection: E_A2G = -inf; ipopt: Invalid_Number_Detected and a NaN mass
    (["--speed", "1e150"], "optim battery: error: --speed: got 1e+150 m/s, allowed: [0.001, 343] m/s"),
    (["--climb-speed", "1e4"], "optim battery: error: --climb-speed: got 10000 m/s, allowed: [0.001, 343] m/s"),
    # ipopt: Maximum_Iterations_Exceeded and a NaN mass
    (["--distance", "1e300"], "optim battery: error: --distance: got 1e+300 km, allowed: (0, 20000] km"),
])
def test_absurd_speeds_and_distances_are_refused_with_their_range(cli, argv, line):
    status, out, err = cli("battery", *argv)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(line), err


@pytest.mark.parametrize("method", ["bisection", "approx", "ipopt", "qp"])
@pytest.mark.parametrize("argv", [
    ["--speed", "0.001", "--climb-speed", "0.001", "--height", "10000"],
    ["--speed", "343", "--climb-speed", "300", "--accel", "9.7", "--height", "10000", "--distance", "20000"],
    ["--speed", "0.001", "--distance", "20000", "--airframe-mass", "1e4", "--max-battery-mass", "1e4"],
])
def test_the_speed_and_distance_caps_give_finite_answers_in_every_method(cli, method, argv):
    status, out, err = cli("battery", "--method", method, "--format", "json", *argv)
    assert status == 0, err
    rows = json.loads(out)
    assert all(math.isfinite(r["battery_mass_kg"]) and math.isfinite(r["e_a2g_J"]) for r in rows), rows
    assert all(r["status"] == ("optimal" if r["e_a2g_J"] >= 0 else "infeasible") for r in rows), rows
