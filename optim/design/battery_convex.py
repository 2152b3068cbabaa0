"""The solver-based battery-mass methods: CasADi + IPOPT, and cvxpy QP and GP.

- :func:`ipopt`: CasADi + IPOPT on the exact model, one instance at a time. The CasADi
  expression is built by calling :func:`optim.model.energy.available_energy` and
  :func:`optim.model.propulsion.hover_power` with CasADi symbols: the same code as the numpy
  path, not a transcription.
- :func:`qp`: cvxpy + Clarabel on the quadratic model Eq. 13 of [1] (DPP, built once).
- :func:`gp`: the least battery mass delivering a required E_A2G on Eq. 13, as a geometric
  program.

Mission, results and the vectorised methods are in :mod:`optim.design.battery`; every name
here is importable from there as well.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Eqs. 7 and 13 (full entry in
   :mod:`optim.model.link`).
"""

from __future__ import annotations

import numpy as np

from optim.design.battery import _check, _exact_energy, _objective_constants, _result
from optim.errors import check_positive
from optim.model import energy as _energy
from optim.model import propulsion as _propulsion

#: E_A2G of [1], Eq. 7 on numpy arrays or CasADi symbols (the model function itself).
casadi_available_energy = _energy.available_energy


class _IpoptProblem:
    """One CasADi/IPOPT solver, built once, re-solved with the parameters of each instance."""

    def __init__(self, mission, objective, tolerance):
        import casadi as ca

        from optim.design.solvers import ipopt_solver

        mb = ca.SX.sym("battery_mass")
        p = ca.SX.sym("p", 10)
        H, m0, D, V, vv, a, rho_e, eta, c, s = (p[i] for i in range(10))
        e = _energy.available_energy(mb, H, m0, D, V, vv, a, rho_e, eta, mission.rotor, mission.profile,
                                     mission.gravity)
        ph = _propulsion.hover_power(m0 + mb, mission.rotor, mission.gravity)
        if objective == "energy":
            f = -e / 1e6
        else:
            f = -s * e / (c + ph) / 1e2
        self.value = ca.Function("value", [mb, p], [e if objective == "energy" else s * e / (c + ph)])
        self.solver = ipopt_solver(mb, f, parameters=p, name="battery_mass",
                                   options={"ipopt.tol": tolerance, "ipopt.acceptable_tol": tolerance,
                                            "ipopt.bound_relax_factor": 0.0})


def ipopt(mission, *, objective="energy", link=None, units="si", tolerance=1e-12):
    """Optimum battery mass with CasADi + IPOPT on the exact model, one instance at a time.

    Parameters
    ----------
    mission : Mission
        Problem parameters [-].
    objective : {"energy", "hover-time", "throughput"}
        What to maximise; the ratio objectives are maximised directly over [L_m, R_m], except
        where the energy optimum leaves E_A2G <= 0: there, as in :func:`optim.design.battery.bisection`,
        the energy optimum is the answer (status ``"infeasible"``) [-].
    link : optim.model.link.LinkParameters, optional
        Radio settings [-].
    units : {"si", "paper"}
        Reading of Eq. 5 [-].
    tolerance : float
        IPOPT ``tol`` on the scaled problem (E_A2G in MJ, ratios in 100 s) [-].

    Returns
    -------
    BatteryOptimum
        With ``method="ipopt"``; a failed solve gives NaN and IPOPT's return status; ``at_bound``
        marks solutions within 1e-7 kg of a bound [-].
    """
    from optim.design.solvers import solve_nlp

    _check(objective, units)
    problem = _IpoptProblem(mission, objective, tolerance)
    c, s = _objective_constants(mission, objective, link, units)
    n = mission.size
    mass = np.full(n, np.nan)
    value = np.full(n, np.nan)
    status = np.full(n, "", dtype=object)
    iterations = np.zeros(n, dtype=np.int64)
    lo, hi = mission.min_battery_mass.ravel(), mission.max_battery_mass.ravel()
    cols = [mission.height, mission.airframe_mass, mission.distance, mission.speed, mission.climb_speed,
            mission.acceleration, mission.energy_density, mission.efficiency, c, s]
    params = np.stack([np.asarray(v, dtype=float).ravel() for v in cols], axis=1)
    solve = np.ones(n, dtype=bool)
    if objective != "energy":  # no positive E_A2G anywhere: the energy optimum, "infeasible" (as bisection)
        best = ipopt(mission, objective="energy", tolerance=tolerance)
        none = ~(best.e_a2g.ravel() > 0) & np.isfinite(best.battery_mass.ravel())
        mass[none], iterations[:] = best.battery_mass.ravel()[none], best.iterations.ravel()
        solve = ~none
    for i in range(n):
        if not solve[i]:
            value[i] = float(problem.value(mass[i], params[i]))
            continue
        res = solve_nlp(problem.solver, x0=0.5 * (lo[i] + hi[i]), lbx=lo[i], ubx=hi[i], p=params[i])
        iterations[i] += res.iterations
        if res.success:
            mass[i] = res.x[0]
            value[i] = float(problem.value(mass[i], params[i]))
        else:
            status[i] = res.status
    at_bound = np.where(np.abs(mass - hi) <= 1e-7, "upper", np.where(np.abs(mass - lo) <= 1e-7, "lower", ""))
    return _result(mission, mass, _exact_energy(mission, mass), value, at_bound, iterations, "ipopt", objective,
                   failed=status)


def _solve_instances(n, set_values, problem, variable, *, gp=False, failure=str):
    """Re-solve one parametrised cvxpy problem for each of ``n`` instances.

    ``set_values(i)`` sets the parameters of instance i and returns "" or, to skip it, the
    status to record. Returns (mass [kg], status, iterations): NaN and the (``failure``-mapped)
    solver status where no value came back, "inaccurate" where cvxpy flagged it.
    """
    from optim.design.solvers import solve_cvxpy

    mass = np.full(n, np.nan)
    status = np.full(n, "", dtype=object)
    iterations = np.zeros(n, dtype=np.int64)
    for i in range(n):
        status[i] = set_values(i)
        if status[i]:
            continue
        res = solve_cvxpy(problem, gp=gp)
        iterations[i] = res.iterations
        if res.usable:
            mass[i] = float(variable.value)
            if res.status == "inaccurate":
                status[i] = "inaccurate"
        else:
            status[i] = failure(res.status)
    return mass, status, iterations


class _QpProblem:
    """maximise c2 m^2 + c1 m over [lo, hi] as a DPP-compliant cvxpy QP (built once)."""

    def __init__(self):
        import cvxpy as cp

        self.m = cp.Variable(name="battery_mass")
        self.quadratic = cp.Parameter(nonneg=True, name="quadratic")  # -c2 / scale
        self.linear = cp.Parameter(name="linear")  # c1 / scale
        self.lower = cp.Parameter(name="lower")
        self.upper = cp.Parameter(name="upper")
        self.problem = cp.Problem(
            cp.Minimize(self.quadratic * cp.square(self.m) - self.linear * self.m),
            [self.m >= self.lower, self.m <= self.upper],
        )

    def is_dpp(self):
        return self.problem.is_dpp()


def qp(mission):
    """Optimum of the quadratic model Eq. 13 as a QP with cvxpy + Clarabel (energy objective).

    Parameters
    ----------
    mission : Mission
        Problem parameters [-].

    Returns
    -------
    BatteryOptimum
        With ``method="qp"``; ``objective_value`` is the quadratic E_A2G [J].

    Notes
    -----
    The problem minimise q m_b^2 - l m_b subject to L_m <= m_b <= R_m, with
    q = -c2 / S >= 0 and l = c1 / S (S = -2 c2 > 0 normalises the coefficients), is built once
    with :class:`cvxpy.Parameter` objects (DPP) and re-solved for each instance.
    """
    c2, c1, c0 = (c.ravel() for c in _energy.quadratic_coefficients(**mission.quadratic_kwargs()))
    qp_problem = _QpProblem()
    lo, hi = mission.min_battery_mass.ravel(), mission.max_battery_mass.ravel()

    def set_values(i):
        if not c2[i] < 0:
            return "nonconvex"
        scale = -2.0 * c2[i]
        qp_problem.quadratic.value = -c2[i] / scale
        qp_problem.linear.value = c1[i] / scale
        qp_problem.lower.value = lo[i]
        qp_problem.upper.value = hi[i]
        return ""

    mass, status, iterations = _solve_instances(mission.size, set_values, qp_problem.problem, qp_problem.m)
    star = -c1 / (2.0 * c2)
    at_bound = np.where(star >= hi, "upper", np.where(star <= lo, "lower", ""))
    value = (c2 * mass + c1) * mass + c0
    return _result(mission, mass, _exact_energy(mission, mass), value, at_bound, iterations, "qp", "energy",
                   failed=status, approximate=True)


class _GpProblem:
    """minimise m s.t. alpha m + beta / m <= 1, lower <= m <= upper (DGP, built once)."""

    def __init__(self):
        import cvxpy as cp

        self.m = cp.Variable(pos=True, name="battery_mass")
        self.alpha = cp.Parameter(pos=True, name="alpha")  # -c2 / c1
        self.beta = cp.Parameter(pos=True, name="beta")  # (E_req - c0) / c1
        self.upper = cp.Parameter(pos=True, name="upper")
        self.lower = cp.Parameter(pos=True, name="lower")
        self.problem = cp.Problem(
            cp.Minimize(self.m),
            [self.alpha * self.m + self.beta / self.m <= 1, self.m <= self.upper, self.lower <= self.m],
        )

    def is_dgp(self):
        return self.problem.is_dgp(dpp=True)


def gp(required_energy, mission):
    """Least battery mass delivering a required E_A2G on the quadratic model, as a GP.

    Parameters
    ----------
    required_energy, mission
        As in :func:`optim.design.battery.minimum_battery_mass`: required E_A2G >= 0 [J] and
        problem parameters [-].

    Returns
    -------
    BatteryOptimum
        With ``method="gp"``, ``objective="least-mass"``; ``e_a2g`` is the exact E_A2G at the
        GP's mass, ``objective_value`` the mass [kg].

    Notes
    -----
    With Eq. 13, E_A2G ~ c2 m_b^2 + c1 m_b + c0 >= E_req (c2 < 0, c0 < 0) is, for c1 > 0,

    .. math:: \\frac{-c_2}{c_1} m_b + \\frac{E_{req} - c_0}{c_1} m_b^{-1} \\le 1

    a posynomial constraint, so minimising m_b is a geometric program (solved with cvxpy
    ``gp=True`` and Clarabel, built once with positive parameters). For c1 <= 0 no positive
    mass reaches E_req >= 0. A lower bound L_m = 0 is replaced by 1e-9 kg (a GP variable is
    positive).
    """
    req = np.asarray(required_energy, dtype=float)
    mission = mission.broadcast(np.broadcast_shapes(req.shape, mission.shape))
    req = np.broadcast_to(req, mission.shape).ravel()
    check_positive("required_energy", req, allow_zero=True)
    c2, c1, c0 = (c.ravel() for c in _energy.quadratic_coefficients(**mission.quadratic_kwargs()))
    lo = np.maximum(mission.min_battery_mass.ravel(), 1e-9)
    hi = mission.max_battery_mass.ravel()
    problem = _GpProblem()

    def set_values(i):
        if not (c1[i] > 0 and c2[i] < 0):
            return "infeasible"
        problem.alpha.value = -c2[i] / c1[i]
        problem.beta.value = (req[i] - c0[i]) / c1[i]
        problem.upper.value = hi[i]
        problem.lower.value = lo[i]
        return ""

    mass, status, iterations = _solve_instances(
        mission.size, set_values, problem.problem, problem.m, gp=True,
        failure=lambda st: "infeasible" if "infeasible" in st else st)
    at_bound = np.where(np.abs(mass - lo) <= 1e-7 * np.maximum(1.0, lo), "lower", "")
    return _result(mission, mass, _exact_energy(mission, mass), mass, at_bound, iterations, "gp", "least-mass",
                   failed=status, sign_status=False)


__all__ = ["ipopt", "qp", "gp", "casadi_available_energy"]
