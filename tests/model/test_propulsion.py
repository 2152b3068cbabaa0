"""Zeng's rotary-wing model and the vertical-flight power of the battery-weight paper."""

import math

import numpy as np
import pytest

from optim import rotorcraft_catalog as rc
from optim.model import propulsion as pr
from optim.errors import InputError

G = 9.8


def test_reference_uav_matches_zeng_table1():
    uav = rc.reference_uav()
    r = uav.rotor
    assert uav.airframe_mass == 5.5
    assert uav.max_battery_mass == 20.0
    # Table I of Zeng et al. 2019
    assert (r.air_density, r.rotor_radius, r.disc_area, r.blade_angular_velocity, r.tip_speed) == (
        1.225, 0.4, 0.503, 300.0, 120.0)
    assert (r.solidity, r.fuselage_drag_ratio, r.induced_power_correction, r.profile_drag_coefficient) == (
        0.05, 0.6, 0.1, 0.012)
    assert r == pr.Rotor()
    assert "Zeng" in uav.source and "Table I" in uav.source
    assert "IV" in uav.airframe_mass_source


def test_zeng_derived_values_for_w_20N():
    # Zeng et al. 2019 print P0 = 79.86 W, Pi = 88.63 W, v0 = 4.03 m/s for W = 20 N
    mass = 20.0 / G
    assert pr.blade_profile_power() == pytest.approx(79.86, abs=0.005)
    assert float(pr.induced_power_hover(mass)) == pytest.approx(88.63, abs=0.005)
    assert float(pr.induced_velocity_hover(mass)) == pytest.approx(4.03, abs=0.005)


def test_level_flight_power_against_naive_formula_and_hover():
    r = pr.Rotor()
    m = np.array([2.0, 10.0, 25.5])
    v = np.array([[0.0], [5.0], [25.0], [40.0]])
    p = pr.level_flight_power(v, m)
    assert p.shape == (4, 3)
    # transcription of Eq. 2 as printed (fine at these speeds)
    p0 = r.profile_drag_coefficient / 8 * r.air_density * r.solidity * r.disc_area * 300.0 ** 3 * 0.4 ** 3
    v0 = np.sqrt(m * G / (2 * r.air_density * r.disc_area))
    p1 = (1 + r.induced_power_correction) * np.sqrt((m * G) ** 3 / (2 * r.air_density * r.disc_area))
    naive = (p0 * (1 + 3 * v ** 2 / 120.0 ** 2) + p1 * np.sqrt(np.sqrt(1 + v ** 4 / (4 * v0 ** 4)) - v ** 2 / (2 * v0 ** 2))
             + 0.5 * 0.6 * 1.225 * 0.05 * 0.503 * v ** 3)
    np.testing.assert_allclose(p, naive, rtol=1e-9)
    np.testing.assert_allclose(p[0], pr.hover_power(m), rtol=1e-14)


def test_vertical_power_in_hover_equals_hover_power():
    # a = 0, V_v = 0: P2 + (mg/2) sqrt(2mg/(rho A)) = P0 + (1 + k) sqrt((mg)^3 / (2 rho A))
    m = np.linspace(2.0, 30.0, 7)
    np.testing.assert_allclose(pr.vertical_flight_power(0.0, 0.0, m), pr.hover_power(m), rtol=1e-13)


def test_vertical_power_increases_with_climb_speed_and_acceleration():
    p = pr.vertical_flight_power(np.array([0.0, 2.0, 4.0]), np.array([[-2.0], [0.0], [2.0]]), 10.0)
    assert np.all(np.diff(p, axis=1) > 0) and np.all(np.diff(p, axis=0) > 0)


def test_hover_power_derivatives_by_finite_difference():
    m = np.array([3.0, 12.0, 24.0])
    d1, d2 = pr.hover_power_derivatives(m)
    h = 1e-4
    np.testing.assert_allclose(d1, (pr.hover_power(m + h) - pr.hover_power(m - h)) / (2 * h), rtol=1e-7)
    np.testing.assert_allclose(d2, (pr.hover_power(m + h) - 2 * pr.hover_power(m) + pr.hover_power(m - h)) / h ** 2,
                               rtol=1e-4)


def test_load_rotorcraft_errors(tmp_path):
    bad = tmp_path / "r.toml"
    bad.write_text('catalog = "rotorcraft"\nversion = "1"\n[x]\nairframe_mass_kg = 1.0\nsource = "s"\n')
    with pytest.raises(InputError, match=r"\[x\] missing key\(s\) air_density_kg_m3"):
        rc.load_rotorcraft(bad)
    text = (__import__("optim.catalog").catalog.catalog_dir() / "rotorcraft.toml").read_text()
    bad.write_text(text.replace("rotor_radius_m = 0.4", "rotor_radius_m = -0.4"))
    with pytest.raises(InputError, match="rotor_radius_m: -0.4 is out of range"):
        rc.load_rotorcraft(bad)
    bad.write_text("catalog = [")
    with pytest.raises(InputError, match="not valid TOML"):
        rc.load_rotorcraft(bad)
    bad.write_text('version = "1"\n')
    with pytest.raises(InputError, match="'catalog' missing"):
        rc.load_rotorcraft(bad)
    with pytest.raises(InputError, match="no such rotorcraft catalog"):
        rc.load_rotorcraft(tmp_path / "none.toml")


def test_catalog_metadata():
    import tomllib

    from optim.catalog import catalog_dir

    data = tomllib.loads((catalog_dir() / "rotorcraft.toml").read_text())
    assert data["catalog"] == "rotorcraft" and data["version"] and data["date"]
    assert math.isclose(data["reference-uav"]["tip_speed_m_s"],
                        data["reference-uav"]["blade_angular_velocity_rad_s"] * data["reference-uav"]["rotor_radius_m"])
