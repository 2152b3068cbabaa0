"""Optimum battery mass: bisection vs IPOPT, Eq. 14 vs QP, GP vs exact roots, the paper's values."""

import numpy as np
import pytest

from optim.design import battery as b
from optim.model import energy as en
from optim.errors import InputError


@pytest.fixture(scope="module")
def random_missions():
    rng = np.random.default_rng(20261212)
    n = 1200
    return b.Mission(height=rng.uniform(50.0, 600.0, n), distance=rng.uniform(10e3, 60e3, n),
                     speed=rng.uniform(10.0, 30.0, n), airframe_mass=rng.uniform(2.0, 10.0, n))


@pytest.fixture(scope="module")
def bisection_random(random_missions):
    return b.bisection(random_missions)


def test_bisection_agrees_with_ipopt_on_random_sets(random_missions, bisection_random):
    ref = b.ipopt(random_missions)
    assert np.all(ref.status != "") and not np.any(np.isnan(ref.battery_mass))
    dm = np.abs(bisection_random.battery_mass - ref.battery_mass)
    assert dm.max() <= 1e-6, dm.max()
    upper = np.count_nonzero(bisection_random.at_bound == "upper")
    lower = np.count_nonzero(bisection_random.at_bound == "lower")
    assert upper >= 50 and lower >= 50, (upper, lower)  # both kinds of bound are exercised
    assert np.array_equal(bisection_random.at_bound, ref.at_bound)


def test_bisection_optimum_is_stationary_or_at_the_right_bound(random_missions, bisection_random):
    kw = random_missions.energy_kwargs()
    g = en.available_energy_derivative(bisection_random.battery_mass, **kw)
    interior = bisection_random.at_bound == ""
    d2 = en.available_energy_second_derivative(bisection_random.battery_mass, **kw)
    assert np.all(np.abs(g[interior] / d2[interior]) < 1e-9)  # Newton distance to the root [kg]
    assert np.all(g[bisection_random.at_bound == "upper"] >= 0)
    assert np.all(g[bisection_random.at_bound == "lower"] <= 0)
    assert np.all(bisection_random.status[bisection_random.e_a2g < 0] == "infeasible")
    assert np.all(bisection_random.status[bisection_random.e_a2g >= 0] == "optimal")


def test_plain_algorithm1_matches_polished(random_missions, bisection_random):
    plain = b.bisection(random_missions, polish=False, tolerance=1e-9)
    assert np.abs(plain.battery_mass - bisection_random.battery_mass).max() <= 1e-9
    assert plain.iterations.max() == int(np.ceil(np.log2(20.0 / 1e-9)))  # O(log2(m_max / eps))


def test_solver_model_is_the_energy_module_on_chunks(random_missions):
    # the solvers' flat-array view (with ``take`` of a chunk) binds each mission's own parameters
    mb = np.linspace(0.0, 20.0, random_missions.size)
    model = b._ExactModel(b._flat(random_missions), random_missions.rotor, random_missions.profile, 9.8)
    idx = np.arange(3, random_missions.size, 7)
    ref = en.available_energy_with_derivatives(mb, **random_missions.energy_kwargs())
    for x, y in zip(model.take(idx)(mb[idx]), ref):
        np.testing.assert_allclose(x, y[idx], rtol=1e-9, atol=1e-6)
    assert model(mb, want_e=False, want_d2=False)[0] is None


def test_approx_agrees_with_qp(random_missions):
    sub = b.Mission(**{k: getattr(random_missions, k)[:1000] for k in b._NUMERIC})
    a = b.approx(sub)
    q = b.qp(sub)
    assert b._QpProblem().is_dpp()
    assert np.abs(a.battery_mass - q.battery_mass).max() <= 1e-6
    assert np.count_nonzero(a.at_bound == "upper") > 0 and np.count_nonzero(a.at_bound == "lower") > 0
    np.testing.assert_allclose(a.objective_value, q.objective_value, rtol=1e-9, atol=1e-3)


@pytest.mark.parametrize("objective,units", [("hover-time", "si"), ("throughput", "si"), ("throughput", "paper")])
def test_ratio_objectives_agree_with_ipopt(random_missions, objective, units):
    sub = b.Mission(**{k: getattr(random_missions, k)[:300] for k in b._NUMERIC})
    ours = b.bisection(sub, objective=objective, units=units)
    ref = b.ipopt(sub, objective=objective, units=units)
    feasible = ours.e_a2g > 0
    assert feasible.sum() > 100
    assert np.abs(ours.battery_mass - ref.battery_mass)[feasible].max() <= 1e-6
    # the value is the objective at the mass, and neighbouring masses are not better
    from optim.model import link
    from optim.model import propulsion

    def objective_at(m):
        e = en.available_energy(m, **sub.energy_kwargs())
        ph = propulsion.hover_power(sub.airframe_mass + m)
        return e / ph if objective == "hover-time" else link.achievable_rate(e, ph, sub.height, units=units)

    best = objective_at(ours.battery_mass)
    np.testing.assert_allclose(ours.objective_value, best, rtol=1e-9)
    for dm in (-1e-3, 1e-3):
        assert np.all(objective_at(np.clip(ours.battery_mass + dm, 0, 20))[feasible] <= best[feasible])


def test_paper_values_exact_model():
    ms = b.Mission(height=np.array([100.0, 300.0, 500.0]))
    energy = b.bisection(ms)
    hover = b.bisection(ms, objective="hover-time")
    thr_paper = b.bisection(ms, objective="throughput", units="paper")
    thr_si = b.bisection(ms, objective="throughput", units="si")
    eq14 = b.approx(ms)
    # no printed value in [1]: the maximiser of Eq. 7 by a second solver that uses neither the
    # analytic derivatives nor Algorithm 1 (scipy's bounded Brent search on E_A2G alone; its
    # xatol is 1e-9 kg), and the values it gives rounded to 0.1 g
    from scipy.optimize import minimize_scalar

    brent = [minimize_scalar(lambda m, h=h: -float(en.available_energy(m, h)), bounds=(0.0, 20.0), method="bounded",
                             options={"xatol": 1e-9}).x for h in (100.0, 300.0, 500.0)]
    np.testing.assert_allclose(energy.battery_mass, brent, atol=1e-6)  # flat maximum: E resolves ~1e-7 kg
    np.testing.assert_allclose(brent, [17.7181, 16.4336, 15.2356], atol=1e-4)
    # Fig. 2(a): about 16.5 kg at H = 100 m and 14.5 kg at H = 500 m -- read off a plot, +-1 kg.
    # Reproduced by the throughput optimum with Eq. 5 read literally (40 dBm -> 10,000).
    assert thr_paper.battery_mass[0] == pytest.approx(16.5, abs=1.0)
    assert thr_paper.battery_mass[2] == pytest.approx(14.5, abs=1.0)
    # with consistent units the throughput optimum sits next to the hover-time one (seed note 6)
    np.testing.assert_allclose(thr_si.battery_mass, hover.battery_mass, atol=0.05)
    # Fig. 2(c): about 10.5 kg for maximum hover time -- read off a plot, +-0.5 kg
    np.testing.assert_allclose(hover.battery_mass, 10.5, atol=0.5)
    # Fig. 2(b): the Eq. 13 optimum is below the exact one by about 1.5 kg at H = 300 m -- plot, +-0.5 kg
    gap = energy.battery_mass[1] - eq14.battery_mass[1]
    assert gap == pytest.approx(1.5, abs=0.5)
    assert np.all(eq14.battery_mass < energy.battery_mass)
    # optimum decreases with H, for every objective
    for res in (energy, hover, thr_paper, eq14):
        if res is not hover:
            assert np.all(np.diff(res.battery_mass) < 0)
    # hover-time optimum barely depends on H (about 10.7 kg for all three heights)
    assert np.ptp(hover.battery_mass) < 0.2


def test_optimum_decreases_with_airframe_mass():
    ms = b.Mission(height=300.0, airframe_mass=np.linspace(3.5, 12.0, 18))
    for res in (b.bisection(ms), b.approx(ms)):
        assert np.all(np.diff(res.battery_mass) < 0)


def test_horizontal_speed_cases_of_fig3c():
    ms = b.Mission(height=300.0, speed=np.array([15.0, 30.0]))
    eq14 = en.approximate_optimum_battery_mass(**ms.quadratic_kwargs())
    approx = b.approx(ms)
    exact = b.bisection(ms)
    # V_h = 15 m/s: about 2 kg by Eq. 14 (read off Fig. 3(c), +-0.5 kg) with E_A2G < 0
    assert eq14[0] == pytest.approx(2.0, abs=0.5)
    assert approx.status[0] == "infeasible" and approx.e_a2g[0] < 0
    assert exact.status[0] == "infeasible" and exact.e_a2g[0] < 0 and 0 < exact.battery_mass[0] < 20
    # V_h = 30 m/s: beyond m_b,max = 20 kg
    assert eq14[1] > 20.0
    assert approx.at_bound[1] == "upper" and approx.battery_mass[1] == 20.0
    assert exact.at_bound[1] == "upper" and exact.battery_mass[1] == 20.0 and exact.status[1] == "optimal"


def test_eq14_near_zero_airframe_mass_is_judged_by_the_exact_model():
    """h''(0) of Eq. 12 grows as m0^(-1/2), so Eq. 14 gives m_b* -> 0 as m0 -> 0 (0.147 kg at
    m0 = 1e-9 kg, H = 100 m). That mass delivers E_A2G < 0, yet the exact optimum (bisection and
    IPOPT) is feasible: the verdict must say the approximation failed, not the mission."""
    ms = b.Mission(height=np.array([100.0, 300.0, 500.0]), airframe_mass=1e-9)
    _, _, h2 = en.vertical_energy_taylor(np.array([1e-12, 1e-9]), 100.0)
    assert h2[0] / h2[1] == pytest.approx(np.sqrt(1e3), rel=1e-3)  # the m0^(-1/2) term dominates
    exact, ref = b.bisection(ms), b.ipopt(ms)
    assert np.all(exact.status == "optimal") and np.all(ref.status == "optimal")
    np.testing.assert_allclose(exact.battery_mass, 20.0)
    np.testing.assert_allclose(ref.battery_mass, 20.0, atol=1e-6)
    for res in (b.approx(ms), b.qp(ms), b.approx(ms, objective="hover-time"), b.approx(ms, objective="throughput")):
        assert np.all(res.battery_mass < 0.15), res.method
        e = en.available_energy(res.battery_mass, **ms.energy_kwargs())  # the exact E_A2G at that mass
        np.testing.assert_allclose(res.e_a2g, e, rtol=1e-12)
        assert np.all(e < 0) and np.all(res.status == b.APPROXIMATION_INFEASIBLE), (res.method, res.status)


@pytest.mark.parametrize("method", ["approx", "qp"])
def test_approximate_verdicts_agree_with_the_exact_model_at_the_extremes(method):
    """Over the allowed corners (m0 from 1e-9 kg to 10 t, H from the shortest climb to 10 km) the
    status of the quadratic-model masses is the exact model's: "optimal" iff the exact E_A2G at
    that mass is >= 0, "infeasible" iff the exact optimum (bisection) is infeasible too."""
    m0, h = np.meshgrid(np.logspace(-9, 4, 27), np.array([8.0, 100.0, 500.0, 2e3, 1e4]))
    ms = b.Mission(height=h, airframe_mass=m0)
    res, exact = b.optimise(ms, method=method), b.bisection(ms)
    e = en.available_energy(res.battery_mass, **ms.energy_kwargs())
    assert np.all((res.status == "optimal") == (e >= 0))
    assert np.all((res.status == "infeasible") == ((e < 0) & (exact.status == "infeasible")))
    assert np.all((res.status == b.APPROXIMATION_INFEASIBLE) == ((e < 0) & (exact.status == "optimal")))
    counts = {s: int(np.count_nonzero(res.status == s)) for s in ("optimal", "infeasible", b.APPROXIMATION_INFEASIBLE)}
    assert min(counts.values()) >= 5, counts  # every verdict is exercised
    # where both are feasible, Eq. 14 never beats the exact optimum
    both = res.status == "optimal"
    assert np.all(res.e_a2g[both] <= exact.e_a2g[both] * (1 + 1e-12))


def test_gp_matches_quadratic_root_and_exact_root_within_approximation_error():
    ms = b.Mission(height=np.array([100.0, 300.0, 500.0])[:, None])
    req = np.linspace(0.0, 1.0e6, 6)[None, :]
    assert b._GpProblem().is_dgp()
    g = b.gp(req, ms)
    exact = b.minimum_battery_mass(req, ms)
    assert np.all(g.status == "optimal") and np.all(exact.status == "optimal")
    c2, c1, c0 = en.quadratic_coefficients(np.array([100.0, 300.0, 500.0])[:, None])
    closed = (c1 - np.sqrt(c1 ** 2 - 4 * c2 * (c0 - req))) / (-2 * c2)  # smaller root of Eq. 13 = E_req
    np.testing.assert_allclose(g.battery_mass, closed, atol=1e-8)
    np.testing.assert_allclose(exact.e_a2g, np.broadcast_to(req, exact.e_a2g.shape), atol=1e-3)
    # quantify: the exact E_A2G at the GP mass misses E_req by the approximation error there,
    # and the mass error is that miss divided by the slope (first order)
    kw = {k: v for k, v in ms.energy_kwargs().items()}
    e_at_gp = en.available_energy(g.battery_mass, **kw)
    approx_error = e_at_gp - en.available_energy_quadratic(g.battery_mass, **ms.quadratic_kwargs())
    np.testing.assert_allclose(e_at_gp - req, approx_error, atol=1e-2)
    slope = en.available_energy_derivative(g.battery_mass, **kw)
    predicted = -approx_error / slope
    actual = exact.battery_mass - g.battery_mass
    # first order holds where the slope is large (E_req up to half the peak); near the peak the
    # root moves faster than linearly, and the exact root is still the smaller one
    peak = b.bisection(ms).e_a2g
    linear = np.broadcast_to(req <= 0.5 * peak, actual.shape)
    assert linear.sum() >= 9
    assert np.all(np.abs(actual - predicted)[linear] <= 0.1 * np.abs(predicted)[linear])
    assert np.all(actual < 0)  # the approximation overestimates consumption: it asks for more battery
    # size of the approximation's error in mass [kg]: under 0.3 kg up to half the peak E_A2G,
    # 1.14 kg at H = 500 m for E_req = 1 MJ (82 % of that height's peak)
    assert 0.05 < np.abs(actual[linear]).max() < 0.3
    assert 1.0 < np.abs(actual).max() < 1.3


def test_least_mass_infeasible_and_lower_bound():
    ms = b.Mission(height=300.0)
    res = b.minimum_battery_mass(np.array([5e6]), ms)
    assert res.status[0] == "infeasible" and np.isnan(res.battery_mass[0])
    assert b.gp(np.array([5e6]), ms).status[0] == "infeasible"
    low = b.minimum_battery_mass(0.0, b.Mission(height=300.0, min_battery_mass=8.0))
    assert low.at_bound == "lower" and low.battery_mass == 8.0


def test_mission_validation():
    with pytest.raises(InputError, match="acceleration"):
        b.Mission(acceleration=9.8)
    with pytest.raises(InputError, match="no room for the cruise phase"):
        b.Mission(height=5.0)
    with pytest.raises(InputError, match="efficiency"):
        b.Mission(efficiency=1.2)
    with pytest.raises(InputError, match="airframe_mass"):
        b.Mission(airframe_mass=np.array([1.0, -1.0]))
    with pytest.raises(InputError, match="profile"):
        b.Mission(profile="loop")
    with pytest.raises(InputError, match="objective"):
        b.bisection(b.Mission(), objective="range")
    with pytest.raises(InputError, match="qp"):
        b.optimise(b.Mission(), method="qp", objective="hover-time")


def test_result_frame_columns_and_one_way_profile():
    res = b.bisection(b.Mission(height=np.array([100.0, 300.0]), profile="one-way"))
    frame = res.to_frame()
    assert list(frame.columns) == ["battery_mass", "e_a2g", "objective_value", "status", "at_bound", "iterations",
                                   "method", "objective"]
    rt = b.bisection(b.Mission(height=np.array([100.0, 300.0])))
    assert np.all(res.battery_mass > rt.battery_mass)  # half the propulsion: a larger battery pays off
    ref = b.ipopt(b.Mission(height=np.array([100.0, 300.0]), profile="one-way"))
    np.testing.assert_allclose(res.battery_mass, ref.battery_mass, atol=1e-6)


def test_solver_helpers_record_failures():
    import casadi as ca
    import cvxpy as cp

    from optim.design.solvers import ipopt_solver, solve_cvxpy, solve_nlp

    x = ca.SX.sym("x")
    s = ipopt_solver(x, (x - 3) ** 4 + ca.exp(x), options={"ipopt.max_iter": 1})
    res = solve_nlp(s, x0=100.0)
    assert not res.success and res.status == "Maximum_Iterations_Exceeded" and np.isnan(res.x[0])
    ok = solve_nlp(ipopt_solver(x, (x - 3) ** 2), x0=0.0)
    assert ok.success and ok.x[0] == pytest.approx(3.0)
    y = cp.Variable()
    bad = solve_cvxpy(cp.Problem(cp.Minimize(y), [y >= 1, y <= 0]))
    assert bad.status == "infeasible" and np.isnan(bad.value) and not bad.usable


@pytest.mark.parametrize("objective", ["hover-time", "throughput"])
def test_ipopt_ratio_objectives_follow_the_infeasible_rule_of_bisection(objective):
    """Where no battery mass leaves E_A2G > 0 the ratio objectives report the energy optimum with
    status "infeasible" (module docstring); IPOPT maximised the negative ratio instead, a different
    mass per method (8 kg against bisection's 0 kg at 1e-300 Wh/kg), or failed with NaN (V = 1e-9 m/s)."""
    ms = b.Mission(height=np.array([100.0, 300.0, 100.0, 300.0]),
                   energy_density=np.array([1e-300, 1e-300, 150.0, 150.0]) * en.WH_PER_KG,
                   speed=np.array([25.0, 25.0, 1e-9, 25.0]), airframe_mass=np.array([5.5, 5.5, 5.5, 1e4]))
    ours = b.bisection(ms, objective=objective)
    ref = b.ipopt(ms, objective=objective)
    assert np.all(ours.status == "infeasible") and np.all(ref.status == "infeasible")
    np.testing.assert_allclose(ref.battery_mass, ours.battery_mass, atol=1e-6)
    np.testing.assert_allclose(ref.objective_value, ours.objective_value, rtol=1e-6)


def test_fig2a_statements_approximation_below_algorithm1_and_throughput_falls_with_height():
    """[1] on Fig. 2(a) (throughput, Eq. 5 read literally as the figure needs, seed note 6): "the
    values from approximation are smaller than those from Algorithm 1", and "the higher the altitude
    H, the smaller the optimum m_b and the achievable throughput". Statements, no printed numbers:
    asserted as inequalities at H = 100, 300, 500 m, in both readings of the units."""
    ms = b.Mission(height=np.array([100.0, 300.0, 500.0]))
    for units in ("paper", "si"):
        exact = b.bisection(ms, objective="throughput", units=units)
        eq13 = b.approx(ms, objective="throughput", units=units)
        assert np.all(eq13.battery_mass < exact.battery_mass), units
        assert np.all(np.diff(exact.objective_value) < 0), units
    paper = b.bisection(ms, objective="throughput", units="paper")
    assert np.all(np.diff(paper.battery_mass) < 0)


def test_fig2a_and_fig2c_need_different_readings_of_eq5():
    """Fig. 2 of [1] plots throughput (a), E_A2G (b) and tau (c, its caption) against m_b. R = tau
    log2(1 + SNR) with an SNR free of m_b (Eq. 5), so R and tau peak at one mass in either reading of
    the units: under the literal 10^(40/10) both peak near Fig. 2(a)'s 16.5 kg (16.01 kg at H = 100 m),
    under SI units both near Fig. 2(c)'s 10.5 kg (10.72 kg), next to E_A2G / P(0) (10.69 kg). So the
    printed 16.5 kg (a) and 10.5 kg (c) contradict each other under any one reading; the rule that
    reproduces (a) is the literal reading (``units="paper"``), that which reproduces (c) is tau in SI
    units or the hover time E_A2G / P(0) (``objective="hover-time"``). Plot readings, +-0.5 kg."""
    from optim.model import link, propulsion

    ms = b.Mission(height=np.array([100.0, 300.0, 500.0]))
    for units, paper_value in (("paper", 16.5), ("si", 10.5)):
        thr = b.bisection(ms, objective="throughput", units=units)
        c = link.transmit_power_term(link.LinkParameters().transmit_power_dBm, units)
        mb = np.linspace(0.0, 20.0, 200001)[:, None]
        tau = en.available_energy(mb, ms.height) / (c + propulsion.hover_power(5.5 + mb))
        np.testing.assert_allclose(mb[np.argmax(tau, axis=0), 0], thr.battery_mass, atol=1e-4)  # grid step
        assert thr.battery_mass[0] == pytest.approx(paper_value, abs=0.5), units
    hover = b.bisection(ms, objective="hover-time")
    assert abs(hover.battery_mass[0] - 16.5) > 5.0  # the hover time cannot give Fig. 2(a)
