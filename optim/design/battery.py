"""Optimum battery mass m_b* of the battery-weight paper [1], by several methods.

Objectives (``objective=``):

- ``"energy"``: maximise E_A2G ([1], Eq. 7).
- ``"hover-time"``: maximise E_A2G / P(0) with m = m0 + m_b ([1], Fig. 2(c)).
- ``"throughput"``: maximise R = tau log2(1 + SNR) ([1], Eq. 5), with
  tau = E_A2G / (P_t + P(0)) in consistent (``units="si"``) or the paper's literal units.

Methods:

- :func:`bisection`: Algorithm 1 of [1] vectorised over arrays of missions, with the
  paper's bound rule, followed by a safeguarded Newton polish (default) on the analytic
  derivatives of :mod:`optim.model.energy`.
- :func:`approx`: Eq. 14 clipped to the bounds (the quadratic model Eq. 13).
- :func:`ipopt`: CasADi + IPOPT on the exact model, one instance at a time.
- :func:`qp`: cvxpy + Clarabel on the quadratic model Eq. 13, built once with parameters
  (DPP) and re-solved per instance.
- :func:`gp` / :func:`minimum_battery_mass`: the least battery mass that still delivers a
  required E_A2G (the future work of [1]): a geometric program on the quadratic model, and
  the exact model by vectorised root finding.

:func:`ipopt`, :func:`qp` and :func:`gp` live in :mod:`optim.design.battery_convex` (they import
CasADi or cvxpy) and are importable from here too.

Hover-time and throughput: both are E(m_b) / (c + P(0)(m)) (times a constant), with c = 0
or the transmit-power term. Their derivative has the sign of
N(m_b) = E'(c + P(0)) - E P(0)', with N' = E''(c + P(0)) - E P(0)'' (P(0)' = 1.5 P1/m,
P(0)'' = 0.75 P1/m^2, all analytic). On [m_lo, m_E*] (m_E* the energy optimum) N is > 0 where
E < 0 (both terms are >= 0) and strictly decreasing where E > 0 (E concave, P(0) convex), so it
changes sign once: the same bracketed bisection + Newton applies on that interval. When
E_A2G(m_E*) <= 0 no mass delivers positive energy; the energy optimum is reported with status
``"infeasible"``; ``approx`` and ``qp`` say ``"approximation-infeasible"`` where only their mass fails.

Every method returns a :class:`BatteryOptimum` whose arrays have the shape of the mission.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper: Eqs. 5-14, Algorithm 1, Fig. 2
   (full entry in :mod:`optim.model.link`).
.. [2] Zeng, Xu, Zhang, the rotor parameters of Table I (full entry in
   :mod:`optim.model.propulsion`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optim.design.battery_roots import _bracketed_root, _energy_optimum, _ratio_optimum
from optim.model import energy as _energy
from optim.model import propulsion as _propulsion
from optim.errors import InputError, check_positive
from optim.model.propulsion import GRAVITY, Rotor

OBJECTIVES = ("energy", "hover-time", "throughput")
METHODS = ("bisection", "approx", "ipopt", "qp")
#: Status of an approximate (Eq. 13/14) mass whose exact E_A2G is < 0 while the exact optimum's is >= 0.
APPROXIMATION_INFEASIBLE = "approximation-infeasible"

_NUMERIC = ("height", "airframe_mass", "distance", "speed", "climb_speed", "acceleration",
            "energy_density", "efficiency", "min_battery_mass", "max_battery_mass")


@dataclass(frozen=True, eq=False)
class Mission:
    """Parameters of one or many battery-mass problems (numeric fields broadcast together).

    Attributes
    ----------
    height, airframe_mass, distance, speed, climb_speed, acceleration, energy_density, \
efficiency, rotor, profile, gravity
        The common parameters of :mod:`optim.model.energy`; the efficiency lies in (0, 1]
        [m, kg, m, m/s, m/s, m/s^2, J/kg, -, -, -, m/s^2].
    min_battery_mass : array_like
        Lower bound L_m of m_b (0 in [1]) [kg].
    max_battery_mass : array_like
        Upper bound m_b,max (20 kg in [1]) [kg].

    Raises
    ------
    InputError
        A value out of its physical range, a < g violated, or H < V_v^2 / a (no cruise phase).
    """

    height: object = 300.0
    airframe_mass: object = 5.5
    distance: object = 40e3
    speed: object = 25.0
    climb_speed: object = 4.0
    acceleration: object = 2.0
    energy_density: object = _energy.PAPER_ENERGY_DENSITY
    efficiency: object = _energy.PAPER_EFFICIENCY
    min_battery_mass: object = 0.0
    max_battery_mass: object = 20.0
    rotor: Rotor = None
    profile: str = "round-trip"
    gravity: float = GRAVITY

    def __post_init__(self):
        if self.rotor is None:
            object.__setattr__(self, "rotor", Rotor())
        if self.profile not in _energy.PROFILES:
            raise InputError(f"'{self.profile}' unknown; allowed: {', '.join(_energy.PROFILES)}", parameter="profile")
        arrays = np.broadcast_arrays(*(np.asarray(getattr(self, n), dtype=float) for n in _NUMERIC))
        for name, arr in zip(_NUMERIC, arrays):
            object.__setattr__(self, name, np.array(arr, dtype=float))
        for name in _NUMERIC:
            check_positive(name, getattr(self, name), allow_zero=(name == "min_battery_mass"))
        g = self.gravity
        if np.any(self.acceleration >= g):
            bad = self.acceleration[self.acceleration >= g].flat[0]
            raise InputError(f"acceleration: got {bad:g}, allowed: < g = {g:g} m/s^2 (the deceleration "
                             "thrust m(g - a) must stay positive)")
        short = self.height < self.climb_speed ** 2 / self.acceleration
        if np.any(short):
            i = np.flatnonzero(short.ravel())[0]
            raise InputError(f"height: got {self.height.flat[i]:g} m, allowed: >= climb_speed^2 / acceleration = "
                             f"{(self.climb_speed ** 2 / self.acceleration).flat[i]:g} m (no room for the "
                             "cruise phase of the climb)")
        if np.any(self.efficiency > 1.0):
            raise InputError(f"efficiency: got {self.efficiency.max():g}, allowed: (0, 1]")
        if np.any(self.min_battery_mass >= self.max_battery_mass):
            raise InputError("min_battery_mass: must be < max_battery_mass")

    @property
    def shape(self):
        """Broadcast shape of the numeric fields [-]."""
        return self.height.shape

    @property
    def size(self):
        """Number of problem instances [-]."""
        return self.height.size

    def energy_kwargs(self):
        """Keyword arguments of :func:`optim.model.energy.available_energy` (without ``battery_mass``) [-]."""
        return dict(height=self.height, airframe_mass=self.airframe_mass, distance=self.distance,
                    speed=self.speed, climb_speed=self.climb_speed, acceleration=self.acceleration,
                    energy_density=self.energy_density, efficiency=self.efficiency, rotor=self.rotor,
                    profile=self.profile, gravity=self.gravity)

    def quadratic_kwargs(self):
        """Keyword arguments of :func:`optim.model.energy.quadratic_coefficients` [-]."""
        kw = self.energy_kwargs()
        del kw["acceleration"]
        return kw

    def broadcast(self, shape):
        """This mission with every numeric field broadcast to ``shape`` [-]."""
        values = {n: np.broadcast_to(getattr(self, n), shape) for n in _NUMERIC}
        return Mission(**values, rotor=self.rotor, profile=self.profile, gravity=self.gravity)

    def instance(self, index):
        """The mission of one instance (flat index) as a 0-d :class:`Mission` [-]."""
        values = {n: getattr(self, n).flat[index] for n in _NUMERIC}
        return Mission(**values, rotor=self.rotor, profile=self.profile, gravity=self.gravity)


@dataclass(frozen=True, eq=False)
class BatteryOptimum:
    """Result of a battery-mass optimisation; arrays have the shape of the mission.

    Attributes
    ----------
    battery_mass : numpy.ndarray
        Optimum m_b* (NaN where the solver failed) [kg].
    e_a2g : numpy.ndarray
        Exact E_A2G ([1], Eq. 7) at ``battery_mass`` [J].
    objective_value : numpy.ndarray
        Objective as the method's model evaluates it: E_A2G [J], hover time [s], throughput
        [bit/Hz], or for the least-mass problems the battery mass [kg].
    status : numpy.ndarray of str
        ``"optimal"``, ``"infeasible"`` (E_A2G < 0 at the optimum, or no mass delivers the
        required energy), ``"approximation-infeasible"`` (``approx`` and ``qp``: the exact E_A2G
        at the approximate mass is < 0, the exact optimum's is >= 0), ``"inaccurate"`` (solver
        flagged) or a solver failure status [-].
    at_bound : numpy.ndarray of str
        ``"lower"``, ``"upper"`` or ``""`` (interior optimum) [-].
    iterations : numpy.ndarray of int
        Iterations used [-].
    method : str
        Method name [-].
    objective : str
        Objective name [-].
    """

    battery_mass: np.ndarray
    e_a2g: np.ndarray
    objective_value: np.ndarray
    status: np.ndarray
    at_bound: np.ndarray
    iterations: np.ndarray
    method: str
    objective: str

    def to_frame(self):
        """The result as a DataFrame.

        Returns
        -------
        pandas.DataFrame
            One row per instance (flattened), columns ``battery_mass`` [kg], ``e_a2g`` [J],
            ``objective_value`` [objective unit], ``status`` [-], ``at_bound`` [-], ``iterations``
            [-], ``method`` [-], ``objective`` [-].
        """
        import pandas as pd

        n = self.battery_mass.size
        return pd.DataFrame({
            "battery_mass": self.battery_mass.ravel(),
            "e_a2g": self.e_a2g.ravel(),
            "objective_value": self.objective_value.ravel(),
            "status": self.status.ravel().astype(str),
            "at_bound": self.at_bound.ravel().astype(str),
            "iterations": self.iterations.ravel(),
            "method": [self.method] * n,
            "objective": [self.objective] * n,
        })


# --------------------------------------------------------------------------------------
# models (flat arrays of instances, one chunk at a time)
# --------------------------------------------------------------------------------------
class _ExactModel:
    """E_A2G of [1], Eq. 7 and its first two derivatives on a flat array of instances.

    A view of :func:`optim.model.energy.available_energy_with_derivatives` and of the hover
    power of :mod:`optim.model.propulsion` with the parameters of a chunk of instances bound.
    """

    def __init__(self, p, rotor, profile, gravity, constants=None):
        self.p, self.rotor, self.profile, self.gravity = p, rotor, profile, gravity
        self.m0 = p["airframe_mass"]
        self.constants = constants if constants is not None else _energy.available_energy_constants(
            p["height"], p["climb_speed"], p["acceleration"], p["energy_density"], p["efficiency"], rotor, gravity)

    def __call__(self, battery_mass, want_e=True, want_d2=True, want_d1=True):
        p = self.p
        return _energy.available_energy_with_derivatives(
            battery_mass, p["height"], p["airframe_mass"], p["distance"], p["speed"], p["climb_speed"],
            p["acceleration"], p["energy_density"], p["efficiency"], self.rotor, self.profile, self.gravity,
            want=(want_e, want_d1, want_d2), constants=self.constants)

    def energy(self, battery_mass):
        """E_A2G alone [J]."""
        return self(battery_mass, True, False, False)[0]

    def take(self, index):
        """The model restricted to the instances ``index``."""
        return _ExactModel({k: v[index] for k, v in self.p.items()}, self.rotor, self.profile, self.gravity,
                           _take(self.constants, index))

    def hover(self, battery_mass):
        """P(0), dP(0)/dm, d^2P(0)/dm^2 at m = m0 + m_b."""
        m = self.m0 + battery_mass
        return (_propulsion.hover_power(m, self.rotor, self.gravity),
                *_propulsion.hover_power_derivatives(m, self.rotor, self.gravity))


def _take(values, index):
    """``values`` (nested dicts and tuples of per-instance arrays and scalars) at the instances ``index``."""
    if isinstance(values, dict):
        return {k: _take(v, index) for k, v in values.items()}
    if isinstance(values, tuple):
        return tuple(_take(v, index) for v in values)
    return values[index] if np.ndim(values) == 1 else values


class _QuadraticModel:
    """The quadratic E_A2G of Eq. 13 (exact hover power for the ratio objectives)."""

    def __init__(self, p, rotor, profile, gravity, printed_second_derivative=False):
        self.c2, self.c1, self.c0 = _energy.quadratic_coefficients(
            p["height"], p["airframe_mass"], p["distance"], p["speed"], p["climb_speed"], p["energy_density"],
            p["efficiency"], rotor, profile, gravity, printed_second_derivative)
        self._exact = _ExactModel(p, rotor, profile, gravity)

    def __call__(self, battery_mass, want_e=True, want_d2=True):
        mb = battery_mass
        e = (self.c2 * mb + self.c1) * mb + self.c0 if want_e else None
        d2 = 2.0 * self.c2 + 0.0 * mb if want_d2 else None
        return e, 2.0 * self.c2 * mb + self.c1, d2

    def hover(self, battery_mass):
        return self._exact.hover(battery_mass)

    def take(self, index):
        new = object.__new__(type(self))
        new.c2, new.c1, new.c0 = self.c2[index], self.c1[index], self.c0[index]
        new._exact = self._exact.take(index)
        return new


def _flat(mission):
    return {n: getattr(mission, n).ravel() for n in _NUMERIC}


def _objective_constants(mission, objective, link, units):
    """(c, s): objective = s E / (c + P(0)) for the ratio objectives (flat arrays)."""
    from optim.model import link as _link

    n = mission.size
    if objective in ("energy", "hover-time"):
        return np.zeros(n), np.ones(n)
    p = _link.LinkParameters() if link is None else link
    c = _link.transmit_power_term(p.transmit_power_dBm, units) + np.zeros(n)
    s = _link.spectral_efficiency(mission.height.ravel(), p) + np.zeros(n)
    return c, s


def _check(objective, units="si"):
    if objective not in OBJECTIVES:
        raise InputError(f"'{objective}' unknown; allowed: {', '.join(OBJECTIVES)}", parameter="objective")
    if units not in ("si", "paper"):
        raise InputError(f"'{units}' unknown; allowed: si, paper", parameter="units")


#: Instances processed together by the vectorised solvers (fits the CPU caches).
CHUNK = 1 << 14


def _solve_model(mission, objective, link, units, tolerance, polish, method, quadratic=False,
                 printed_second_derivative=False):
    flat = _flat(mission)
    n = mission.size
    c_all, s_all = _objective_constants(mission, objective, link, units)
    mass = np.empty(n)
    e_exact = np.empty(n)
    value = np.empty(n)
    at_bound = np.empty(n, dtype=object)
    iterations = np.empty(n, dtype=np.int64)
    converged = np.empty(n, dtype=bool)
    for start in range(0, n, CHUNK):
        sl = slice(start, min(start + CHUNK, n))
        p = {k: v[sl] for k, v in flat.items()}
        exact = _ExactModel(p, mission.rotor, mission.profile, mission.gravity)
        model = (_QuadraticModel(p, mission.rotor, mission.profile, mission.gravity, printed_second_derivative)
                 if quadratic else exact)
        lo, hi = p["min_battery_mass"], p["max_battery_mass"]
        m_e, at_e, it_e, conv_e = _energy_optimum(model, lo, hi, tolerance, polish)
        if objective == "energy":
            m, at, it, conv = m_e, at_e, it_e, conv_e
            val = model(m, True, False)[0]
        else:
            c, s = c_all[sl], s_all[sl]
            feasible = model(m_e, True, False)[0] > 0
            m_r, at_r, it_r, conv_r = _ratio_optimum(model, lo, c, m_e, at_e, tolerance, polish)
            m = np.where(feasible, m_r, m_e)
            at = np.where(feasible, at_r, at_e)
            it = it_e + np.where(feasible, it_r, 0)
            conv = conv_e & np.where(feasible, conv_r, True)
            val = s * model(m, True, False)[0] / (c + model.hover(m)[0])
        mass[sl], at_bound[sl], iterations[sl], converged[sl], value[sl] = m, at, it, conv, val
        e_exact[sl] = exact.energy(m)
    return _result(mission, mass, e_exact, value, at_bound, iterations, method, objective,
                   failed=np.where(converged, "", "not-converged"), approximate=quadratic)


def _exact_energy(mission, battery_mass):
    """Exact E_A2G at a flat array of masses (NaN where the mass is NaN)."""
    battery_mass = np.asarray(battery_mass, dtype=float).ravel()
    e = np.full(battery_mass.shape, np.nan)
    ok = np.isfinite(battery_mass)
    if ok.any():
        p = {k: v[ok] for k, v in _flat(mission).items()}
        e[ok] = _ExactModel(p, mission.rotor, mission.profile, mission.gravity).energy(battery_mass[ok])
    return e


def _exactly_feasible(mission, index):
    """Whether the exact energy optimum of the flat instances ``index`` delivers E_A2G >= 0 [-]."""
    model = _ExactModel(_flat(mission), mission.rotor, mission.profile, mission.gravity).take(index)
    lo, hi = mission.min_battery_mass.ravel()[index], mission.max_battery_mass.ravel()[index]
    return model.energy(_energy_optimum(model, lo, hi, 1e-11, True)[0]) >= 0


def _result(mission, battery_mass, e_a2g, value, at_bound, iterations, method, objective, failed=None,
            sign_status=True, approximate=False):
    shape = mission.shape
    e = np.asarray(e_a2g, dtype=float).reshape(shape)
    if sign_status:
        status = np.where(e < 0, "infeasible", "optimal").astype(object)
    else:
        status = np.full(shape, "optimal", dtype=object)
    if approximate and np.any(e < 0):  # the mass of Eq. 13/14 fails; say so where the exact optimum does not
        index = np.flatnonzero(e.ravel() < 0)
        status.flat[index[_exactly_feasible(mission, index)]] = APPROXIMATION_INFEASIBLE
    if failed is not None:
        failed = np.asarray(failed, dtype=object).reshape(shape)
        status = np.where(failed != "", failed, status)
    return BatteryOptimum(
        battery_mass=np.asarray(battery_mass, dtype=float).reshape(shape),
        e_a2g=e,
        objective_value=np.asarray(value, dtype=float).reshape(shape),
        status=np.asarray(status, dtype=object).reshape(shape),
        at_bound=np.asarray(at_bound, dtype=object).reshape(shape),
        iterations=np.asarray(iterations, dtype=np.int64).reshape(shape),
        method=method,
        objective=objective,
    )


# --------------------------------------------------------------------------------------
# public methods
# --------------------------------------------------------------------------------------
def bisection(mission, *, objective="energy", link=None, units="si", tolerance=1e-11, polish=True):
    """Optimum battery mass on the exact model: Algorithm 1 of [1], vectorised.

    Parameters
    ----------
    mission : Mission
        Problem parameters (arrays broadcast to many instances) [-].
    objective : {"energy", "hover-time", "throughput"}
        What to maximise [-].
    link : optim.model.link.LinkParameters, optional
        Radio settings for the throughput objective [-].
    units : {"si", "paper"}
        Reading of the transmit-power term of Eq. 5 [-].
    tolerance : float
        Final step (with polish) or bracket width (without) [kg].
    polish : bool
        Follow 4 bisection steps by a safeguarded Newton iteration; without it, plain
        bisection until the bracket is below ``tolerance`` [-].

    Returns
    -------
    BatteryOptimum
        With ``method="bisection"`` [-].

    Notes
    -----
    Bound rule of [1], with g = dE_A2G/dm_b (or the numerator N of the ratio objectives):
    g(L_m) > 0 and g(R_m) >= 0 -> optimum at R_m (``at_bound="upper"``); g(L_m) <= 0 and
    g(R_m) < 0 -> optimum at L_m (``"lower"``); otherwise g changes sign once (E_A2G is
    concave, Eq. 9) and the root is bracketed.
    """
    _check(objective, units)
    return _solve_model(mission, objective, link, units, tolerance, polish, "bisection")


def approx(mission, *, objective="energy", link=None, units="si", printed_second_derivative=False):
    """Approximate optimum: Eq. 14 of [1] clipped to the bounds.

    Parameters
    ----------
    mission : Mission
        Problem parameters [-].
    objective : {"energy", "hover-time", "throughput"}
        What to maximise; the ratio objectives use the quadratic E_A2G of Eq. 13 with the
        exact P(0) and the bracketed root of :func:`bisection` [-].
    link : optim.model.link.LinkParameters, optional
        Radio settings [-].
    units : {"si", "paper"}
        Reading of Eq. 5 [-].
    printed_second_derivative : bool
        Use h''(0) as printed in [1] (sign error, see
        :func:`optim.model.energy.vertical_energy_taylor`) [-].

    Returns
    -------
    BatteryOptimum
        With ``method="approx"``; the status is the exact model's verdict on the approximate mass
        (``"approximation-infeasible"`` where it is < 0 although the exact optimum delivers
        E_A2G >= 0), and ``e_a2g`` is the exact E_A2G at that mass [J].

    Notes
    -----
    .. math:: m_b^* \\approx \\mathrm{clip}\\left(\\frac{\\rho_e\\eta_{DC-DC} - h'(0) - 2\\Phi m_0}
              {h''(0) + 2\\Phi}, L_m, R_m\\right)

    The Taylor coefficient h''(0) of Eq. 12 holds the induced-power term
    :math:`\\frac{3kgH}{4\\bar V_v}\\sqrt{2g/(m_0\\rho A)}`, which grows as :math:`m_0^{-1/2}`
    (m^(3/2) has unbounded curvature at m = 0): as m0 -> 0, m_b* -> 0 (m0 = 1e-9 kg, H = 100 m:
    0.147 kg, E_A2G = -6.8e5 J; the exact optimum is 20 kg with 4.5e6 J).
    """
    _check(objective, units)
    if objective != "energy":
        return _solve_model(mission, objective, link, units, 1e-11, True, "approx", quadratic=True,
                            printed_second_derivative=printed_second_derivative)
    c2, c1, c0 = _energy.quadratic_coefficients(**mission.quadratic_kwargs(),
                                                printed_second_derivative=printed_second_derivative)
    lo, hi = mission.min_battery_mass, mission.max_battery_mass
    star = -c1 / (2.0 * c2)
    m = np.clip(star, lo, hi)
    at_bound = np.where(star >= hi, "upper", np.where(star <= lo, "lower", ""))
    return _result(mission, m, _exact_energy(mission, m), (c2 * m + c1) * m + c0, at_bound,
                   np.zeros(mission.shape), "approx", objective, approximate=True)


def optimise(mission, *, method="bisection", objective="energy", link=None, units="si"):
    """Dispatch to one of the methods.

    Parameters
    ----------
    mission : Mission
        Problem parameters [-].
    method : {"bisection", "approx", "ipopt", "qp"}
        Method [-].
    objective : {"energy", "hover-time", "throughput"}
        What to maximise (``qp`` supports ``"energy"`` only) [-].
    link : optim.model.link.LinkParameters, optional
        Radio settings [-].
    units : {"si", "paper"}
        Reading of Eq. 5 [-].

    Returns
    -------
    BatteryOptimum
        The result of the chosen method [-].
    """
    _check(objective, units)
    if method == "bisection":
        return bisection(mission, objective=objective, link=link, units=units)
    if method == "approx":
        return approx(mission, objective=objective, link=link, units=units)
    if method == "ipopt":
        from optim.design.battery_convex import ipopt

        return ipopt(mission, objective=objective, link=link, units=units)
    if method == "qp":
        from optim.design.battery_convex import qp

        if objective != "energy":
            raise InputError(f"method: 'qp' solves the quadratic E_A2G model only; objective '{objective}' "
                             "needs bisection, approx or ipopt")
        return qp(mission)
    raise InputError(f"'{method}' unknown; allowed: {', '.join(METHODS)}", parameter="method")


# --------------------------------------------------------------------------------------
# least battery mass for a required E_A2G
# --------------------------------------------------------------------------------------
def minimum_battery_mass(required_energy, mission, *, tolerance=1e-11):
    """Least battery mass whose exact E_A2G reaches a required value (vectorised roots).

    Parameters
    ----------
    required_energy : array_like
        Required E_A2G, >= 0 [J].
    mission : Mission
        Problem parameters [-].
    tolerance : float
        Root tolerance [kg].

    Returns
    -------
    BatteryOptimum
        With ``method="root"``, ``objective="least-mass"``; ``at_bound="lower"`` where L_m already
        suffices; status ``"infeasible"`` where even the energy optimum falls short, with a NaN mass
        [kg].

    Notes
    -----
    E_A2G is concave and increasing on [L_m, m_E*], so the least mass is L_m when
    E_A2G(L_m) >= E_req, else the root of E_A2G(m_b) = E_req in (L_m, m_E*).
    """
    req = np.asarray(required_energy, dtype=float)
    mission = mission.broadcast(np.broadcast_shapes(req.shape, mission.shape))
    req = np.broadcast_to(req, mission.shape)
    check_positive("required_energy", req, allow_zero=True)
    flat = _flat(mission)
    req = req.ravel()
    model = _ExactModel(flat, mission.rotor, mission.profile, mission.gravity)
    lo = flat["min_battery_mass"]
    m_e, _, it_e, _ = _energy_optimum(model, lo, flat["max_battery_mass"], tolerance, True)
    feasible = model(m_e, True, False)[0] >= req
    at_lo = model(lo, True, False)[0] >= req

    def fun(x, derivative):
        e, d1, _ = model(x, True, False)
        return req - e, -d1

    hi = np.where(m_e > lo, m_e, lo + 1.0)
    root, iterations, converged = _bracketed_root(fun, lo, hi, tolerance=tolerance, polish=True,
                                                  active=feasible & ~at_lo)
    m = np.where(~feasible, np.nan, np.where(at_lo, lo, root))
    return _result(mission, m, _exact_energy(mission, m), m, np.where(feasible & at_lo, "lower", ""),
                   it_e + iterations, "root", "least-mass", sign_status=False,
                   failed=np.where(~feasible, "infeasible", np.where(converged | at_lo, "", "not-converged")))


#: Names defined in :mod:`optim.design.battery_convex`, importable from here (loaded on first use).
_CONVEX = ("ipopt", "qp", "gp", "casadi_available_energy", "_IpoptProblem", "_QpProblem", "_GpProblem")


def __getattr__(name):
    if name in _CONVEX:
        from optim.design import battery_convex

        return getattr(battery_convex, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["Mission", "BatteryOptimum", "bisection", "approx", "ipopt", "qp", "gp", "minimum_battery_mass",
           "optimise", "casadi_available_energy", "OBJECTIVES", "METHODS"]
