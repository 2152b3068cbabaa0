"""Energy model of the battery-weight paper: Eq. 7 against quadrature, Eq. 8-9 against CasADi AD."""

import itertools

import numpy as np
import pytest

from optim.model import energy as en
from optim.model import propulsion as pr
from optim.design.battery import casadi_available_energy

G = 9.8
ED = 150 * 3600.0


def _grid():
    rows = []
    for m, h, vv, a in itertools.product([2.0, 8.0, 15.0, 30.0], [50.0, 300.0, 600.0], [1.0, 4.0, 8.0],
                                         [0.5, 2.0, 5.0]):
        if h >= vv ** 2 / a:
            rows.append((m, h, vv, a))
    return np.array(rows).T


def _vertical_energy_quadrature(m, h, vv, a, nodes=64):
    """E_vF of a round trip by Gauss-Legendre quadrature of Eq. 3 of [1] over one stage (x 2).

    Accelerate from 0 to V_v at a (V_v / a), cruise at V_v (H / V_v - V_v / a), decelerate at
    -a (V_v / a); Eq. 3 (``vertical_flight_power``) is evaluated at the nodes. The integrands
    are analytic on each interval, so the rule converges geometrically.
    """
    x, w = np.polynomial.legendre.leggauss(nodes)
    m, h, vv, a = (np.asarray(v, dtype=float)[..., None] for v in np.broadcast_arrays(m, h, vv, a))
    ta, tc = vv / a, h / vv - vv / a
    s = 0.5 * (x + 1.0)
    accel = (pr.vertical_flight_power(a * ta * s, a, m) * 0.5 * w).sum(-1)
    cruise = (pr.vertical_flight_power(vv + 0.0 * s, 0.0, m) * 0.5 * w).sum(-1)
    decel = (pr.vertical_flight_power(vv - a * ta * s, -a, m) * 0.5 * w).sum(-1)
    return 2.0 * (ta[..., 0] * (accel + decel) + tc[..., 0] * cruise)


def test_closed_form_vertical_energy_equals_quadrature_of_eq3():
    m, h, vv, a = _grid()
    closed = en.vertical_energy(m, h, vv, a)
    quad = _vertical_energy_quadrature(m, h, vv, a)
    rel = np.abs(closed / quad - 1)
    assert rel.max() < 1e-9, rel.max()
    assert len(m) > 80


def test_vertical_energy_against_scipy_quad():
    from scipy.integrate import quad

    m, h, vv, a = 12.0, 250.0, 4.0, 2.0
    t = vv / a
    acc = quad(lambda s: float(pr.vertical_flight_power(a * s, a, m)), 0, t, epsabs=0, epsrel=1e-13)[0]
    dec = quad(lambda s: float(pr.vertical_flight_power(vv - a * s, -a, m)), 0, t, epsabs=0, epsrel=1e-13)[0]
    cruise = float(pr.vertical_flight_power(vv, 0.0, m)) * (h / vv - vv / a)
    expected = 2 * (acc + cruise + dec)
    assert float(en.vertical_energy(m, h, vv, a)) == pytest.approx(expected, rel=1e-11)
    assert float(en.vertical_energy(m, h, vv, a, profile="one-way")) == pytest.approx(expected / 2, rel=1e-11)


def test_horizontal_energy_two_evaluations_agree_and_approximation_is_larger():
    m = np.linspace(3.0, 30.0, 10)[:, None]
    v = np.array([10.0, 15.0, 25.0, 35.0])
    exact = en.horizontal_energy(m, 40e3, v)
    # E_hF of [1], Eq. 7 transcribed with varsigma_1 as printed after Eq. 7 (fine at these speeds),
    # P0, P1, v0 from Table I of Zeng et al. 2019 written out here
    rho, s, area, k = 1.225, 0.05, 0.503, 0.1
    p0 = 0.012 / 8 * rho * s * area * 300.0 ** 3 * 0.4 ** 3
    p1 = (1 + k) * np.sqrt((m * G) ** 3 / (2 * rho * area))
    v0 = np.sqrt(m * G / (2 * rho * area))
    varsigma1 = np.sqrt(np.sqrt(1 + v ** 4 / (4 * v0 ** 4)) - v ** 2 / (2 * v0 ** 2))
    printed = 2 * (p0 * (1 + 3 * v ** 2 / 120.0 ** 2) + p1 * varsigma1 + 0.6 * rho * s * area * v ** 3 / 2) * 40e3 / v
    np.testing.assert_allclose(exact, printed, rtol=1e-12)
    assert np.all(en.horizontal_energy_approx(m, 40e3, v) > exact)  # [1] after Eq. 10


def _casadi_grid():
    m_b, h, vv, a = [], [], [], []
    for mb_, (m0_, h_, vv_, a_) in itertools.product([0.0, 5.0, 20.0], zip(*_grid())):
        if m0_ <= 15:
            m_b.append(mb_); h.append(h_); vv.append(vv_); a.append(a_)
    m0 = np.tile([2.0, 5.5, 10.0], len(h) // 3 + 1)[: len(h)]
    d = np.tile([10e3, 40e3, 60e3, 25e3], len(h) // 4 + 1)[: len(h)]
    v = np.tile([10.0, 25.0, 30.0, 17.0, 4.0], len(h) // 5 + 1)[: len(h)]
    return np.array(m_b), np.array(h), m0, d, v, np.array(vv), np.array(a)


def _ad(mb, h, m0, d, v, vv, a, profile="round-trip"):
    import casadi as ca

    x = ca.SX.sym("mb")
    e = casadi_available_energy(x, h, m0, d, v, vv, a, ED, 0.9, profile=profile)
    f = ca.Function("f", [x], [e, ca.jacobian(e, x), ca.hessian(e, x)[0]])
    return [float(val) for val in f(mb)]


@pytest.mark.parametrize("profile", ["round-trip", "one-way"])
def test_derivatives_match_casadi_automatic_differentiation(profile):
    args = _casadi_grid()
    ours = en.available_energy_with_derivatives(*args[:2], airframe_mass=args[2], distance=args[3], speed=args[4],
                                                climb_speed=args[5], acceleration=args[6], energy_density=ED,
                                                efficiency=0.9, profile=profile)
    ad = np.array([_ad(*row, profile=profile) for row in zip(*args)]).T
    assert len(args[0]) > 150
    np.testing.assert_allclose(ours[0], ad[0], rtol=1e-11)  # same E_A2G expression
    rel1 = np.abs(ours[1] - ad[1]) / np.abs(ad[1])
    rel2 = np.abs(ours[2] - ad[2]) / np.abs(ad[2])
    assert rel1.max() < 1e-8, rel1.max()
    assert rel2.max() < 1e-8, rel2.max()


def _printed_eq8_vertical(m, h, vv, a, sign):
    """dE_vF/dm_b of [1], Eq. 8 transcribed term by term; ``sign`` is that of (V_v g / 2a)(zeta1 + zeta2).

    As printed the sign is -1. Table I of Zeng et al. 2019: rho A = 1.225 x 0.503, k = 0.1.
    """
    rho_a, k = 1.225 * 0.503, 0.1
    z = np.sqrt(vv ** 2 + 2 * m * G / rho_a)
    z1, z2 = np.sqrt(vv ** 2 + 2 * m * (a + G) / rho_a), np.sqrt(vv ** 2 + 2 * m * (G - a) / rho_a)
    x1, x2 = np.sqrt(2 * m * (a + G) / rho_a), np.sqrt(2 * m * (G - a) / rho_a)
    return (G * (h / vv - vv / a) * (z + m * G / (rho_a * z))
            + vv / 2 * (z1 - z2) + sign * vv * G / (2 * a) * (z1 + z2)
            + (h / vv + vv / a) * 3 * k * np.sqrt(m * G ** 3) / np.sqrt(2 * rho_a)
            + m * vv / (2 * a * rho_a) * ((a + G) ** 2 / z1 + (G - a) ** 2 / z2) + G * h
            + 2 * m / (a * rho_a) * ((a + G) ** 2 * np.log((vv + z1) / x1) + (G - a) ** 2 * np.log((vv + z2) / x2))
            + m ** 2 / (a * rho_a ** 2) * ((a + G) ** 3 / ((vv + z1) * z1) - (a + G) ** 3 / x1 ** 2
                                           + (G - a) ** 3 / ((vv + z2) * z2) - (G - a) ** 3 / x2 ** 2))


def test_printed_eq8_sign_is_wrong():
    # Eq. 8 as printed has -(Vv g / 2a)(zeta1 + zeta2); automatic differentiation of Eq. 7 needs +.
    import casadi as ca

    mb, h, m0, d, v, vv, a = 10.0, 300.0, 5.5, 40e3, 25.0, 4.0, 2.0
    m = m0 + mb
    x = ca.SX.sym("m")
    ad_vertical = float(ca.Function("d", [x], [ca.jacobian(en.vertical_energy(x, h, vv, a), x)])(m))
    assert _printed_eq8_vertical(m, h, vv, a, +1) == pytest.approx(ad_vertical, rel=1e-12)
    printed = _printed_eq8_vertical(m, h, vv, a, -1)
    z1, z2 = np.sqrt(vv ** 2 + 2 * m * (a + G) / (1.225 * 0.503)), np.sqrt(vv ** 2 + 2 * m * (G - a) / (1.225 * 0.503))
    assert ad_vertical - printed == pytest.approx(vv * G / a * (z1 + z2), rel=1e-9)  # ~880 J/kg here
    assert ad_vertical - printed > 800.0
    # and the toolkit's dE_A2G/dm_b is the corrected one (AD of the whole E_A2G)
    correct = float(en.available_energy_derivative(mb, h, m0, d, v, vv, a))
    assert correct == pytest.approx(_ad(mb, h, m0, d, v, vv, a)[1], rel=1e-10)


def test_taylor_coefficients_match_ad_of_eq11():
    import casadi as ca

    r = pr.Rotor()
    for m0, h, vv in [(5.5, 300.0, 4.0), (2.0, 50.0, 1.0), (10.0, 600.0, 8.0)]:
        x = ca.SX.sym("mb")
        m = m0 + x
        p2 = pr.blade_profile_power(r) + 0.1 * ca.sqrt((m * G) ** 3 / (2 * 1.225 * 0.503))
        e11 = (2 * p2 + m * G * vv + m * G * ca.sqrt(vv ** 2 + 2 * m * G / (1.225 * 0.503))) * h / vv
        f = ca.Function("f", [x], [e11, ca.jacobian(e11, x), ca.hessian(e11, x)[0]])
        ad = [float(val) for val in f(0.0)]
        h0, h1, h2 = en.vertical_energy_taylor(m0, h, vv)
        assert float(en.vertical_energy_approx(m0, h, vv)) == pytest.approx(ad[0], rel=1e-13)
        assert [float(h0), float(h1), float(h2)] == pytest.approx(ad, rel=1e-11)
        printed = float(en.vertical_energy_taylor(m0, h, vv, printed_second_derivative=True)[2])
        assert abs(printed - ad[2]) / ad[2] > 0.05  # the printed + sign is wrong


def test_quadratic_model_is_eq10_plus_eq12():
    mb = np.linspace(0, 20, 41)
    for h in (100.0, 300.0, 500.0):
        h0, h1, h2 = en.vertical_energy_taylor(5.5, h, 4.0)
        expected = (en.battery_energy(mb) - (h0 + h1 * mb + 0.5 * h2 * mb ** 2)
                    - en.horizontal_energy_approx(5.5 + mb, 40e3, 25.0))
        np.testing.assert_allclose(en.available_energy_quadratic(mb, h), expected, rtol=1e-12)
        one_way = (en.battery_energy(mb) - 0.5 * (h0 + h1 * mb + 0.5 * h2 * mb ** 2)
                   - en.horizontal_energy_approx(5.5 + mb, 40e3, 25.0, profile="one-way"))
        np.testing.assert_allclose(en.available_energy_quadratic(mb, h, profile="one-way"), one_way, rtol=1e-12)


def test_eq14_is_the_maximiser_of_eq13():
    mb = np.linspace(0, 20, 200001)
    for h in (100.0, 300.0, 500.0):
        grid = mb[np.argmax(en.available_energy_quadratic(mb, h))]
        assert float(en.approximate_optimum_battery_mass(h)) == pytest.approx(grid, abs=1e-4)


def test_second_derivative_negative_for_paper_parameters():
    # [1] after Eq. 9: d2E/dmb2 < 0 for mb in [0, 20] kg with 150 Wh/kg and Zeng's Table I
    mb = np.linspace(0, 20, 2001)[:, None]
    h = np.array([100.0, 300.0, 500.0])
    d2 = en.available_energy_second_derivative(mb, h)
    assert np.all(d2 < 0)
    assert d2.max() < -1.5e4  # J/kg^2: clearly concave, not marginally


def test_one_way_profile_halves_propulsion():
    mb = np.array([0.0, 7.0, 15.0])
    rt = en.available_energy(mb, 300.0)
    ow = en.available_energy(mb, 300.0, profile="one-way")
    eb = en.battery_energy(mb)
    np.testing.assert_allclose(eb - ow, 0.5 * (eb - rt), rtol=1e-13)
    with pytest.raises(ValueError, match="profile"):
        en.profile_legs("there-and-back")


def test_battery_energy_and_hover_time():
    assert float(en.battery_energy(1.0)) == pytest.approx(150 * 3600 * 0.9)
    mb = np.array([5.0, 12.0])
    np.testing.assert_allclose(en.hover_time(mb, 300.0), en.available_energy(mb, 300.0) / pr.hover_power(5.5 + mb))


def test_broadcasting_over_every_parameter():
    shape = (2, 3, 1, 1)
    e = en.available_energy(np.array([5.0, 10.0])[:, None, None, None], np.array([100.0, 300.0, 500.0])[:, None, None],
                            airframe_mass=np.array([2.0, 5.5])[:, None], distance=np.array([20e3, 40e3]),
                            speed=25.0, climb_speed=np.array([3.0, 4.0])[:, None], acceleration=2.0,
                            energy_density=ED, efficiency=0.9)
    assert e.shape == (2, 3, 2, 2) and np.all(np.isfinite(e))
    assert shape[:2] == e.shape[:2]


# one implementation, two backends: every model function of [1] and [2] takes CasADi symbols
_BACKEND_CASES = [
    (pr.level_flight_power, (12.0, 9.0)),
    (pr.hover_power, (9.0,)),
    (pr.vertical_flight_power, (3.0, 1.5, 9.0)),
    (pr.induced_velocity_factor, (20.0, 9.0)),
    (lambda v, m: pr.forward_induced_power_derivatives(v, m)[1], (20.0, 9.0)),
    (lambda m: pr.hover_power_derivatives(m)[1], (9.0,)),
    (en.available_energy, (10.0, 300.0, 5.5, 40e3, 25.0, 4.0, 2.0)),
    (lambda *x: en.available_energy_with_derivatives(*x)[2], (10.0, 300.0, 5.5, 40e3, 25.0, 4.0, 2.0)),
    (en.available_energy_quadratic, (10.0, 300.0, 5.5, 40e3, 25.0, 4.0)),
    (lambda *x: en.vertical_energy_taylor(*x)[2], (5.5, 300.0, 4.0)),
    (en.approximate_optimum_battery_mass, (300.0, 5.5, 40e3, 25.0, 4.0)),
    (en.hover_time, (10.0, 300.0, 5.5, 40e3, 25.0, 4.0, 2.0)),
]


@pytest.mark.parametrize("kind", ["SX", "MX"])
@pytest.mark.parametrize("case", range(len(_BACKEND_CASES)))
def test_model_functions_build_casadi_expressions_equal_to_numpy(kind, case):
    import casadi as ca

    fun, values = _BACKEND_CASES[case]
    symbols = [getattr(ca, kind).sym(f"x{i}") for i in range(len(values))]
    expression = fun(*symbols)  # no numpy function touches a symbol: warnings are errors here
    assert type(expression).__name__ == kind
    symbolic = float(ca.Function("f", symbols, [expression])(*values))
    assert symbolic == pytest.approx(float(fun(*values)), rel=1e-13)
    assert float(fun(*[ca.DM(v) for v in values])) == pytest.approx(symbolic, rel=1e-13)


def test_backend_switch_runs_every_operation_on_every_mix():
    import casadi as ca

    from optim.model import _xp

    x = ca.SX.sym("x")
    for name in ("sqrt", "log", "exp", "fabs"):
        fun = getattr(_xp, name)
        assert isinstance(fun(x), ca.SX)
        assert float(ca.Function("f", [x], [fun(x)])(2.0)) == pytest.approx(float(fun(np.array(2.0))), rel=1e-15)
    for name in ("fmax", "fmin"):
        fun = getattr(_xp, name)
        for a, b in ((x, 1.0), (1.0, x), (x, x)):
            assert isinstance(fun(a, b), ca.SX)
        np.testing.assert_array_equal(fun(np.array([1.0, 3.0]), 2.0), getattr(np, name)([1.0, 3.0], 2.0))
    chosen = _xp.where(x > 1, x, 2 * x)
    assert float(ca.Function("f", [x], [chosen])(0.5)) == 1.0 and float(ca.Function("f", [x], [chosen])(3.0)) == 3.0
    np.testing.assert_array_equal(_xp.where(np.array([True, False]), 1.0, 2.0), [1.0, 2.0])
    assert _xp.asarray(x) is x and _xp.asarray([1, 2]).dtype == float
    assert _xp.is_symbolic(1.0, [np.ones(2), x]) and not _xp.is_symbolic(1.0, np.ones(2), [3])


def test_fig3b_eq14_optimum_rises_with_climb_speed_towards_its_limit():
    """[1] on Fig. 3(b) (Eq. 14): "m_b* increases with V_v first and then approaches an upper limit".
    A statement, no printed number: asserted as strict increase over V_v = 0.5..20 m/s at H = 100,
    300, 500 m, and the limit written out: V_v -> inf leaves h'(0) -> 2gH (zeta_3 / V_v -> 1), h''(0) -> 0, so
    m_b* -> (rho_e eta - 2gH - 2 Phi m0) / (2 Phi), Phi = (1 + k) g^2 D / (rho A V^2)."""
    vv = np.array([0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0])
    phi = 1.1 * G ** 2 * 40e3 / (1.225 * 0.503 * 25.0 ** 2)
    for h in (100.0, 300.0, 500.0):
        m = en.approximate_optimum_battery_mass(h, climb_speed=vv)
        assert np.all(np.diff(m) > 0) and np.all(np.diff(np.diff(m) / np.diff(vv)) < 0)  # rises, ever slower
        limit = (150.0 * 3600 * 0.9 - 2 * G * h - 2 * phi * 5.5) / (2 * phi)
        assert np.all(m < limit)
        assert float(en.approximate_optimum_battery_mass(h, climb_speed=1e10)) == pytest.approx(limit, rel=1e-9)  # O(1/V_v)


def test_fig3c_eq14_optimum_rises_with_horizontal_speed():
    """[1] on Fig. 3(c) (Eq. 14, H = 300 m, D = 40 km): "m_b* increases with V_h" -- a statement,
    asserted as strict increase over V_h = 10..30 m/s (its printed values at 15 and 30 m/s are
    tested in tests/design/test_battery.py)."""
    m = en.approximate_optimum_battery_mass(300.0, speed=np.linspace(10.0, 30.0, 41))
    assert np.all(np.diff(m) > 0)
