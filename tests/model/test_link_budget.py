"""Hop links: Friis, two-ray, radio horizon, air-to-ground geometry and the link budget."""

import math

import numpy as np
import pytest

from optim.model import link
from optim.model import radio as radiolink
from optim.errors import InputError

C = 299_792_458.0


def test_friis_textbook_values():
    # 20 lg(4 pi d f / c): 100.05 dB at 1 km and 2.4 GHz, +20 dB per decade
    assert float(link.free_space_path_loss_dB(1e3, 2.4e9)) == pytest.approx(100.0520, abs=1e-4)
    d = np.array([10.0, 1e3, 1e5])
    expected = [20 * math.log10(4 * math.pi * x * 915e6 / C) for x in d]
    np.testing.assert_allclose(link.free_space_path_loss_dB(d, 915e6), expected, rtol=0, atol=1e-12)
    assert float(link.free_space_path_loss_dB(1e4, 2.4e9) - link.free_space_path_loss_dB(1e3, 2.4e9)) == pytest.approx(20.0)


def test_two_ray_crossover_and_far_law():
    ht, hr, f = 1.5, 0.3, 915e6
    lam = C / f
    d_c = float(radiolink.two_ray_crossover_distance(ht, hr, f))
    assert d_c == pytest.approx(4 * math.pi * ht * hr / lam, rel=1e-15)
    # continuous at d_c, free space below, 40 lg d - 20 lg(h_t h_r) beyond
    below = float(radiolink.two_ray_path_loss_dB(0.5 * d_c, ht, hr, f))
    assert below == pytest.approx(float(link.free_space_path_loss_dB(0.5 * d_c, f)), abs=1e-12)
    for d in (d_c, 10 * d_c, 1e3, 5e3):
        assert float(radiolink.two_ray_path_loss_dB(d, ht, hr, f)) == pytest.approx(
            40 * math.log10(d) - 20 * math.log10(ht * hr), abs=1e-12)
    assert float(link.free_space_path_loss_dB(d_c, f)) == pytest.approx(
        40 * math.log10(d_c) - 20 * math.log10(ht * hr), abs=1e-9)


def test_two_ray_far_law_matches_exact_field_sum():
    ht, hr, f = 0.3, 0.3, 915e6
    d_c = float(radiolink.two_ray_crossover_distance(ht, hr, f))
    scaled = []
    for k in (10.0, 100.0, 1000.0):
        d = k * d_c
        exact = float(radiolink.two_ray_exact_path_loss_dB(d, ht, hr, f))
        approx = float(radiolink.two_ray_path_loss_dB(d, ht, hr, f))
        # |1 - e^{-j k Delta}|^2 = 4 sin^2(d_c / 2d) -> (d_c / d)^2: the d^-4 law is the far limit
        assert 0 < exact - approx < 0.5 / k ** 2
        scaled.append((exact - approx) * k ** 2)
    assert scaled[1] == pytest.approx(scaled[2], rel=1e-4)  # the error decays as (d_c / d)^2
    # well inside d_c the exact sum oscillates around free space (the direct ray dominates on average):
    # with equal heights h, d_1 = d, d_2 = sqrt(d^2 + 4 h^2), phase phi = 2 pi (d_2 - d_1) / lambda and
    # rho = d_1 / d_2 < 1, PL - FSPL(d) = -20 lg|1 - rho e^{-j phi}| swings between -20 lg(1 + rho)
    # (in phase) and -20 lg(1 - rho) (near-nulls), and its mean over phi is 0 by Jensen's formula
    # because rho < 1: the direct ray is the stronger one.
    h, lam, per_period = 30.0, C / f, 1000
    phi = 2 * math.pi * (50 + (np.arange(10 * per_period) + 0.5) / per_period)  # 10 periods, midpoints
    delta = phi * lam / (2 * math.pi)
    d = (4 * h * h - delta ** 2) / (2 * delta)  # solves sqrt(d^2 + 4 h^2) - d = delta: 82 m to 102 m
    assert d.max() < 0.01 * float(radiolink.two_ray_crossover_distance(h, h, f))
    excess = radiolink.two_ray_exact_path_loss_dB(d, h, h, f) - link.free_space_path_loss_dB(d, f)
    in_phase = -20 * np.log10(1 + d / np.hypot(d, 2 * h))
    assert np.all(excess >= in_phase - 1e-9) and (excess - in_phase).min() < 1e-3
    assert excess.min() < -5.0 and excess.max() > 10.0
    # Jensen gives 0; midpoint sampling adds 20 lg(1 + rho^N) / N (N = 1000, rho <= 0.87: < 1e-50 dB)
    # and rho drifting over the ten periods about 1e-5 dB, so 1e-3 dB is a margin, not a fit
    assert abs(float(np.mean(excess))) < 1e-3


def test_radio_horizon_for_two_landed_antennas():
    geo = float(radiolink.radio_horizon(0.3, 0.3, 1.0))
    std = float(radiolink.radio_horizon(0.3, 0.3))
    assert geo == pytest.approx(2 * math.sqrt(2 * 6371e3 * 0.3), rel=1e-7)
    assert std == pytest.approx(2 * math.sqrt(2 * 6371e3 * 4 / 3 * 0.3), rel=1e-7)
    assert round(geo / 1e3, 1) == 3.9 and round(std / 1e3, 1) == 4.5
    # the rule of thumb 4.12 (sqrt h1 + sqrt h2) km
    assert float(radiolink.radio_horizon(100.0, 0.3)) / 1e3 == pytest.approx(4.12 * (10 + math.sqrt(0.3)), rel=1e-3)


def test_air_to_ground_geometry_reuses_eq4():
    h, r = 100.0, 1000.0
    theta = math.degrees(math.atan2(h - 0.3, r))
    expected = float(link.air_to_ground_path_loss_dB(math.hypot(r, h - 0.3), theta, 915e6))
    assert float(radiolink.air_to_ground_link_path_loss_dB(r, h, 0.3, 915e6)) == pytest.approx(expected, abs=1e-12)
    # straight below: LoS, 0.1 dB over free space
    assert float(radiolink.air_to_ground_link_path_loss_dB(0.0, h, 0.3, 915e6)) == pytest.approx(
        float(link.free_space_path_loss_dB(h - 0.3, 915e6)) + 0.1, abs=1e-3)


def test_default_radio_is_the_xbee_pro_900hp_datasheet():
    r = radiolink.radio_module("default")
    assert r == radiolink.RADIO_MODULES["xbee-pro-900hp"]
    assert (r.transmit_power_dBm, r.frequency, r.data_rate, r.sensitivity_dBm) == (24.0, 915e6, 200e3, -101.0)
    assert 902e6 <= r.frequency <= 928e6
    assert radiolink.RADIO_MODULES["xbee-pro-900hp-10k"].sensitivity_dBm == -110.0
    # 2^(R/B) - 1 = 1 -> 0 dB; noise = sensitivity - 0 dB; PL_max = 24 + 2 x 2.15 + 101 - 10
    assert radiolink.required_snr_dB(r) == pytest.approx(0.0, abs=1e-12)
    assert radiolink.noise_power_dBm(r) == pytest.approx(-101.0)
    assert radiolink.max_path_loss_dB(r) == pytest.approx(119.3)
    thermal = radiolink.RadioParameters(noise_figure_dB=6.0)
    assert radiolink.noise_power_dBm(thermal) == pytest.approx(-174 + 10 * math.log10(200e3) + 6.0)
    assert float(radiolink.shannon_required_snr_dB(3 * 200e3, 200e3)) == pytest.approx(10 * math.log10(7.0))


@pytest.mark.parametrize("model,ht", [("two-ray", 0.3), ("two-ray", 2.0), ("free-space", 0.3),
                                      ("air-to-ground", 100.0), ("air-to-ground", 30.0)])
def test_largest_distance_meets_required_snr_plus_margin(model, ht):
    for radio in (radiolink.radio_module(), radiolink.RadioParameters(noise_figure_dB=8.0, fade_margin_dB=3.0),
                  radiolink.radio_module("xbee-pro-900hp-10k")):
        lr = radiolink.link_range(radio, model, ht, 0.3)
        target = radiolink.required_snr_dB(radio) + radio.fade_margin_dB
        assert lr.required_snr_dB == pytest.approx(target)
        snr_budget = float(radiolink.received_snr_dB(lr.budget_distance, radio, model, ht, 0.3))
        assert snr_budget == pytest.approx(target, abs=1e-9)
        if bool(lr.horizon_limited):
            assert float(lr.distance) == pytest.approx(float(radiolink.radio_horizon(ht, 0.3)))
            assert float(lr.snr_dB) > target
        else:
            assert float(lr.distance) == float(lr.budget_distance)
            assert float(lr.snr_dB) == pytest.approx(target, abs=1e-9)


def test_default_ranges_and_horizon_flag():
    ground = radiolink.link_range(None, "two-ray", 0.3, 0.3)
    # 40 lg d = 119.3 + 20 lg 0.09 -> d = 288 m, far below the 4.5 km horizon
    assert float(ground.distance) == pytest.approx(0.3 * 10 ** (119.3 / 40), rel=1e-12)
    assert round(float(ground.distance)) == 288 and round(float(ground.horizon) / 1e3, 1) == 4.5
    assert float(ground.distance) < 0.1 * float(ground.horizon) and not bool(ground.horizon_limited)
    free = radiolink.link_range(None, "free-space", 0.3, 0.3)
    assert bool(free.horizon_limited) and float(free.distance) == pytest.approx(float(radiolink.radio_horizon(0.3, 0.3)))
    # Friis inverted: d = lambda / (4 pi) 10^(119.3 / 20) = 24 km, beyond the horizon
    assert float(free.budget_distance) == pytest.approx(C / 915e6 / (4 * math.pi) * 10 ** (119.3 / 20), rel=1e-12)
    assert float(free.budget_distance) > 2e4
    uncapped = radiolink.largest_hop_distance(None, "free-space", 0.3, 0.3, horizon=False)
    assert float(uncapped) == pytest.approx(float(free.budget_distance))
    assert float(radiolink.radio_range_for("default", "hover", 0.3, 100.0)) > 5 * float(radiolink.radio_range_for())


def test_vectorised_over_heights():
    h = np.array([0.3, 1.0, 3.0])
    d = radiolink.largest_hop_distance(None, "two-ray", h, h)
    for hi, di in zip(h, d):
        assert di == pytest.approx(float(radiolink.largest_hop_distance(None, "two-ray", hi, hi)))
    hv = radiolink.radio_range_for("default", "hover", 0.3, np.array([30.0, 60.0, 120.0]))
    assert hv.shape == (3,) and np.all(np.diff(hv) > 0)


def test_bad_input_raises_one_line_errors():
    with pytest.raises(InputError, match="frequency"):
        radiolink.RadioParameters(frequency=-915e6)
    with pytest.raises(InputError, match="bandwidth"):
        radiolink.RadioParameters(bandwidth=-1.0)
    with pytest.raises(InputError, match="bandwidth"):
        radiolink.RadioParameters(bandwidth=0.0)
    with pytest.raises(InputError, match="tx_height: got -0.1 m"):
        radiolink.largest_hop_distance(None, "two-ray", -0.1, 0.3)
    with pytest.raises(InputError, match="not even at zero distance"):
        radiolink.largest_hop_distance(radiolink.RadioParameters(required_snr_dB=200.0))
    with pytest.raises(InputError, match="not even at zero distance"):
        radiolink.largest_hop_distance(radiolink.RadioParameters(data_rate=1e12))  # 2^(R/B) - 1 overflows
    with pytest.raises(InputError, match="link model 'okumura'"):
        radiolink.largest_hop_distance(None, "okumura")
    with pytest.raises(InputError, match="radio 'nrf24'"):
        radiolink.radio_module("nrf24")


def test_propagation_names_are_the_radio_names():
    # the propagation laws live once, in optim.model.propagation; optim.model.radio re-exports them
    from optim.model import propagation

    for name in ("wavelength", "two_ray_crossover_distance", "two_ray_path_loss_dB", "two_ray_exact_path_loss_dB",
                 "radio_horizon", "air_to_ground_link_path_loss_dB", "path_loss_dB", "check_heights",
                 "LINK_MODELS", "EARTH_RADIUS", "STANDARD_EARTH_FACTOR"):
        assert getattr(radiolink, name) is getattr(propagation, name), name
    assert radiolink.free_space_path_loss_dB is link.free_space_path_loss_dB
