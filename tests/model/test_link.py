"""Air-to-ground link of the battery-weight paper (Eqs. 4-5)."""

import math

import numpy as np
import pytest

from optim.model import link


def test_path_loss_by_hand_suburban_theta0():
    # A0/(1 + a0 exp(-b0 (theta0 - a0))) + 20 lg H + 20 lg(4 pi f / c) + eta_NLOS, theta0 = 0 deg
    a0, b0 = 5.0188, 0.3511
    sig = (0.1 - 21.0) / (1 + a0 * math.exp(-b0 * (0.0 - a0)))
    fspl = 20 * math.log10(4 * math.pi * 2e9 / 299_792_458.0)
    for h in (100.0, 300.0, 500.0):
        expected = sig + 20 * math.log10(h) + fspl + 21.0
        assert float(link.air_to_ground_path_loss_dB(h)) == pytest.approx(expected, abs=1e-12)
    assert sig == pytest.approx(-0.6913, abs=1e-4)
    assert fspl == pytest.approx(38.4684, abs=1e-4)


def test_path_loss_limits_los_and_nlos():
    # theta -> 90 deg: sigmoid -> A0 (LoS excess 0.1 dB); theta very negative: -> 0 (NLoS 21 dB)
    fspl = 20 * np.log10(4 * np.pi * 2e9 / link.SPEED_OF_LIGHT) + 20 * np.log10(100.0)
    assert float(link.air_to_ground_path_loss_dB(100.0, 90.0)) == pytest.approx(fspl + 0.1, abs=1e-6)
    assert float(link.air_to_ground_path_loss_dB(100.0, -90.0)) == pytest.approx(fspl + 21.0, abs=1e-6)


def test_received_power_and_rate():
    p = link.LinkParameters()
    pr = link.received_power_dBm(np.array([100.0, 300.0]))
    np.testing.assert_allclose(pr, 40.0 - link.air_to_ground_path_loss_dB(np.array([100.0, 300.0])))
    assert float(pr[0]) == pytest.approx(-58.777, abs=1e-3)
    se = link.spectral_efficiency(100.0, p)
    assert float(se) == pytest.approx(math.log2(1 + 10 ** ((float(pr[0]) + 80.0) / 10)), rel=1e-13)
    r = link.achievable_rate(1e6, 3000.0, 100.0)
    assert float(r) == pytest.approx(1e6 / (10.0 + 3000.0) * float(se), rel=1e-13)
    r_paper = link.achievable_rate(1e6, 3000.0, 100.0, units="paper")
    assert float(r_paper) == pytest.approx(1e6 / (10_000.0 + 3000.0) * float(se), rel=1e-13)


def test_transmit_power_term_units():
    assert float(link.transmit_power_term(40.0, "si")) == pytest.approx(10.0)
    assert float(link.transmit_power_term(40.0, "paper")) == pytest.approx(10_000.0)
    assert float(link.transmit_power_term(30.0, "si")) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="units"):
        link.transmit_power_term(40.0, "mW")


def test_rate_broadcasts():
    r = link.achievable_rate(np.array([[1e6], [2e6]]), np.array([3000.0, 3200.0, 3400.0]), np.array([100.0, 300.0, 500.0]))
    assert r.shape == (2, 3)
    assert np.all(np.diff(r, axis=1) < 0)  # higher and heavier -> less throughput
