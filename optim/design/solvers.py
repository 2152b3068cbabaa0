"""The one place where numerical solvers are chosen and configured.

- :func:`ipopt_solver` builds a silent CasADi ``nlpsol`` with IPOPT; :func:`solve_nlp` runs
  it and reads ``solver.stats()`` before it reads any value: a failed solve returns NaN and
  its IPOPT return status, never the last iterate as if it were a solution.
- :func:`solve_cvxpy` solves a cvxpy problem with Clarabel and maps ``problem.status`` to
  ``"optimal"``, ``"inaccurate"`` (cvxpy's OPTIMAL_INACCURATE: a value is returned, flagged)
  or the failure status (value NaN).

CasADi and cvxpy are imported inside the functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: IPOPT options that silence every output of CasADi 3.8 and IPOPT.
SILENT_IPOPT = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": 0}

#: Clarabel settings used for the small QPs and GPs of the toolkit: tighter than the
#: defaults (1e-8) so that optima agree with closed forms to ~1e-10 kg; 1e-12 is beyond what
#: the exponential cones of a GP reach (Clarabel then stops "almost solved").
CLARABEL_SETTINGS = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10, "max_iter": 200}


@dataclass(frozen=True)
class NlpResult:
    """Outcome of one NLP solve.

    Attributes
    ----------
    x : list of float
        Solution (NaN when the solve failed) [problem units].
    objective : float
        Objective at the solution (NaN when failed) [problem units].
    status : str
        ``"optimal"`` or IPOPT's return status (e.g. ``"Maximum_Iterations_Exceeded"``) [-].
    success : bool
        IPOPT reported success [-].
    iterations : int
        IPOPT iteration count [-].
    """

    x: list
    objective: float
    status: str
    success: bool
    iterations: int


@dataclass(frozen=True)
class ConvexResult:
    """Outcome of one cvxpy solve.

    Attributes
    ----------
    value : float
        Optimal objective (NaN unless optimal or inaccurate) [problem units].
    status : str
        ``"optimal"``, ``"inaccurate"`` or cvxpy's failure status [-].
    iterations : int
        Solver iterations (-1 when not reported) [-].
    """

    value: float
    status: str
    iterations: int

    @property
    def usable(self):
        """True when a value was returned (optimal or flagged inaccurate) [-]."""
        return self.status in ("optimal", "inaccurate")


def ipopt_solver(x, objective, *, parameters=None, constraints=None, name="nlp", options=None):
    """Build a silent CasADi IPOPT solver.

    Parameters
    ----------
    x : casadi.SX or casadi.MX
        Decision variables [-].
    objective : casadi.SX or casadi.MX
        Objective to minimise [-].
    parameters : casadi.SX or casadi.MX, optional
        Parameters, passed as ``p`` at solve time [-].
    constraints : casadi.SX or casadi.MX, optional
        Constraint expressions g(x, p), bounded at solve time [-].
    name : str
        Function name [-].
    options : dict, optional
        Further IPOPT/CasADi options (e.g. ``{"ipopt.tol": 1e-12}``) [-].

    Returns
    -------
    casadi.Function
        The nlpsol function [-].
    """
    import casadi

    nlp = {"x": x, "f": objective}
    if parameters is not None:
        nlp["p"] = parameters
    if constraints is not None:
        nlp["g"] = constraints
    opts = dict(SILENT_IPOPT)
    opts.update(options or {})
    return casadi.nlpsol(name, "ipopt", nlp, opts)


def solve_nlp(solver, *, x0, lbx=None, ubx=None, p=None, lbg=None, ubg=None):
    """Run a CasADi NLP solver and check its status before reading the solution.

    Parameters
    ----------
    solver : casadi.Function
        From :func:`ipopt_solver` [-].
    x0, lbx, ubx : array_like
        Initial guess and bounds of x [problem units].
    p : array_like, optional
        Parameter values [problem units].
    lbg, ubg : array_like, optional
        Constraint bounds [problem units].

    Returns
    -------
    NlpResult
        Solution, or NaN with the solver's status when it failed [-].
    """
    args = {"x0": x0}
    for key, value in (("lbx", lbx), ("ubx", ubx), ("p", p), ("lbg", lbg), ("ubg", ubg)):
        if value is not None:
            args[key] = value
    try:
        out = solver(**args)
    except RuntimeError as exc:  # evaluation errors (NaN in the model) abort the call
        return NlpResult([math.nan], math.nan, f"error: {exc}".splitlines()[0], False, 0)
    stats = solver.stats()
    success = bool(stats.get("success", False))
    status = str(stats.get("return_status", "unknown"))
    iterations = int(stats.get("iter_count", 0))
    if not success:
        n = int(out["x"].numel())
        return NlpResult([math.nan] * n, math.nan, status, False, iterations)
    x = [float(v) for v in out["x"].full().ravel()]
    return NlpResult(x, float(out["f"]), "optimal", True, iterations)


def solve_cvxpy(problem, *, gp=False, settings=None):
    """Solve a cvxpy problem with Clarabel and check ``problem.status``.

    Parameters
    ----------
    problem : cvxpy.Problem
        The problem (parameters already set) [-].
    gp : bool
        Solve as a geometric program (disciplined geometric programming) [-].
    settings : dict, optional
        Clarabel settings overriding :data:`CLARABEL_SETTINGS` [-].

    Returns
    -------
    ConvexResult
        ``status`` ``"optimal"`` or ``"inaccurate"`` with a value, else the failure status and NaN
        [-].
    """
    import warnings

    import cvxpy as cp

    opts = dict(CLARABEL_SETTINGS)
    opts.update(settings or {})
    try:
        with warnings.catch_warnings():
            # cvxpy warns "Solution may be inaccurate" for OPTIMAL_INACCURATE: recorded below as a status
            warnings.filterwarnings("ignore", message="Solution may be inaccurate", category=UserWarning)
            problem.solve(solver=cp.CLARABEL, gp=gp, **opts)
    except cp.error.SolverError as exc:
        return ConvexResult(math.nan, f"solver_error: {exc}".splitlines()[0], -1)
    stats = problem.solver_stats
    iterations = int(stats.num_iters) if stats is not None and stats.num_iters is not None else -1
    if problem.status == cp.OPTIMAL:
        return ConvexResult(float(problem.value), "optimal", iterations)
    if problem.status == cp.OPTIMAL_INACCURATE:
        return ConvexResult(float(problem.value), "inaccurate", iterations)
    return ConvexResult(math.nan, str(problem.status), iterations)
