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

Hover-time and throughput: both are E(m_b) / (c + P(0)(m)) (times a constant), with c = 0
or the transmit-power term. Their derivative has the sign of
N(m_b) = E'(c + P(0)) - E P(0)', with N' = E''(c + P(0)) - E P(0)'' (P(0)' = 1.5 P1/m,
P(0)'' = 0.75 P1/m^2, all analytic). On [m_lo, m_E*] (m_E* the energy optimum) N is > 0 where
E < 0 (both terms are >= 0) and strictly decreasing where E > 0 (E concave, P(0) convex), so it
changes sign once: the same bracketed bisection + Newton applies on that interval. When
E_A2G(m_E*) <= 0 no mass delivers positive energy; the energy optimum is reported with status
``"infeasible"``.

Every method returns a :class:`BatteryOptimum` whose arrays have the shape of the mission.

References
----------
.. [1] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
.. [2] Y. Zeng, J. Xu, R. Zhang, "Energy Minimization for Wireless Communication With
   Rotary-Wing UAV", IEEE Trans. Wireless Commun. 18(4), 2329-2345, 2019.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optim.model import energy as _energy
from optim.errors import InputError, check_positive
from optim.model.propulsion import GRAVITY, Rotor

OBJECTIVES = ("energy", "hover-time", "throughput")
METHODS = ("bisection", "approx", "ipopt", "qp")

_NUMERIC = ("height", "airframe_mass", "distance", "speed", "climb_speed", "acceleration",
            "energy_density", "efficiency", "min_battery_mass", "max_battery_mass")


@dataclass(frozen=True, eq=False)
class Mission:
    """Parameters of one or many battery-mass problems (numeric fields broadcast together).

    Attributes
    ----------
    height : array_like
        Flight height H [m].
    airframe_mass : array_like
        Mass without battery m0 [kg].
    distance : array_like
        Horizontal distance D of one leg [m].
    speed : array_like
        Horizontal speed V [m/s].
    climb_speed : array_like
        Vertical cruise speed V_v [m/s].
    acceleration : array_like
        Vertical acceleration magnitude a, 0 < a < g [m/s^2].
    energy_density : array_like
        Battery specific energy rho_e [J/kg].
    efficiency : array_like
        DC-DC efficiency in (0, 1] [-].
    min_battery_mass : array_like
        Lower bound L_m of m_b (0 in [1]) [kg].
    max_battery_mass : array_like
        Upper bound m_b,max (20 kg in [1]) [kg].
    rotor : Rotor
        Rotor parameters ([2], Table I by default) [-].
    profile : {"round-trip", "one-way"}
        Mission profile (see :mod:`optim.model.energy`) [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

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
            raise InputError(f"profile: '{self.profile}' unknown; allowed: {', '.join(_energy.PROFILES)}")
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
        Optimum m_b* [kg] (NaN where the solver failed).
    e_a2g : numpy.ndarray
        Exact E_A2G ([1], Eq. 7) at ``battery_mass`` [J].
    objective_value : numpy.ndarray
        Objective as the method's model evaluates it: E_A2G [J], hover time [s], throughput
        [bit/Hz], or for the least-mass problems the battery mass [kg].
    status : numpy.ndarray of str
        ``"optimal"``, ``"infeasible"`` (E_A2G < 0 at the optimum, or no mass delivers the
        required energy), ``"inaccurate"`` (solver flagged) or a solver failure status [-].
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
            Columns ``battery_mass`` [kg], ``e_a2g`` [J], ``objective_value`` [objective
            unit], ``status`` [-], ``at_bound`` [-], ``iterations`` [-], ``method`` [-],
            ``objective`` [-]; one row per instance (flattened).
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
# models (flat arrays of instances, constants precomputed once per chunk)
# --------------------------------------------------------------------------------------
class _ExactModel:
    """E_A2G of [1], Eq. 7 and its first two derivatives, evaluated with precomputed constants.

    Same formulas as :func:`optim.model.energy.available_energy_with_derivatives` (a test checks
    they agree), arranged so that each evaluation costs a few square roots and two logarithms.
    """

    def __init__(self, p, rotor, profile, gravity):
        r, g = rotor, gravity
        rho_a = r.air_density * r.disc_area
        k = r.induced_power_correction
        p0 = _energy.blade_profile_power(r)
        H, vv, a = p["height"], p["climb_speed"], p["acceleration"]
        D, V = p["distance"], p["speed"]
        self.m0 = p["airframe_mass"]
        self.legs = float(_energy.profile_legs(profile))
        self.deb = p["energy_density"] * p["efficiency"]
        # vertical (one stage)
        self.p0 = p0
        self.c15 = k * g ** 1.5 / np.sqrt(2.0 * rho_a)
        self.tv = H / vv + vv / a
        self.half_g_tc = 0.5 * g * (H / vv - vv / a)
        self.half_g_h = 0.5 * g * H
        self.vv = vv
        self.vv2 = vv * vv
        self.beta0 = 2.0 * g / rho_a
        self.phases = []
        for alpha in (a + g, g - a):
            beta = 2.0 * alpha / rho_a
            self.phases.append((beta, np.sqrt(beta), alpha * vv / (4.0 * a), alpha * alpha / (2.0 * a * rho_a)))
        # horizontal (one leg)
        self.wpm = g / rho_a
        self.V2 = V * V
        self.V4 = self.V2 * self.V2
        t = D / V
        self.t_ci = t * (1.0 + k) * g / np.sqrt(2.0)
        self.t_base = t * (p0 * (1.0 + 3.0 * self.V2 / r.tip_speed ** 2)
                           + 0.5 * r.fuselage_drag_ratio * r.air_density * r.solidity * r.disc_area * self.V2 * V)
        # hover power P(0) = P0 + c_h m^1.5
        self.c_h = (1.0 + k) * g ** 1.5 / np.sqrt(2.0 * rho_a)

    def __call__(self, battery_mass, want_e=True, want_d2=True):
        mb = battery_mass
        m = self.m0 + mb
        sm = np.sqrt(m)
        inv_m = 1.0 / m
        # constant-speed climb, thrust m g
        z0 = np.sqrt(self.vv2 + self.beta0 * m)
        dz0 = 0.5 * self.beta0 / z0
        d1 = 1.5 * self.c15 * sm * self.tv + self.half_g_tc * (z0 + m * dz0) + self.half_g_h
        e = (self.p0 + self.c15 * m * sm) * self.tv + (self.half_g_tc * z0 + self.half_g_h) * m if want_e else None
        d2 = 0.75 * self.c15 / sm * self.tv + self.half_g_tc * (2.0 * dz0 - m * dz0 * dz0 / z0) if want_d2 else None
        for beta, sqrt_beta, k1, k2 in self.phases:
            z = np.sqrt(self.vv2 + beta * m)
            dz = 0.5 * beta / z
            vz = self.vv + z
            lam = np.log(vz / (sqrt_beta * sm))
            q = dz / vz
            mq = m * q
            d1 = d1 + k1 * (z + m * dz) + k2 * m * (2.0 * lam + mq - 0.5)
            if want_e:
                e = e + m * (k1 * z + k2 * m * lam)
            if want_d2:
                d2z = -dz * dz / z
                d2 = d2 + k1 * (2.0 * dz + m * d2z) + k2 * (2.0 * lam + 4.0 * mq - 1.5 + m * m * (d2z / vz - q * q))
        # horizontal leg
        w = self.wpm * m
        s2 = np.sqrt(w * w + self.V4)
        u = w / np.sqrt(s2 + self.V2)
        ds2 = w * self.wpm / s2
        du = 0.5 * ds2 / u
        d1 = self.deb - self.legs * (d1 + self.t_ci * (u + m * du))
        if want_e:
            e = self.deb * mb - self.legs * (e + self.t_base + self.t_ci * m * u)
        if want_d2:
            d2s2 = self.wpm * self.wpm * self.V4 / (s2 * s2 * s2)
            d2u = (0.5 * d2s2 - du * du) / u
            d2 = -self.legs * (d2 + self.t_ci * (2.0 * du + m * d2u))
        return e, d1, d2

    def take(self, index):
        """The model restricted to the instances ``index``."""
        new = object.__new__(type(self))
        for key, value in self.__dict__.items():
            if isinstance(value, np.ndarray) and value.ndim == 1:
                value = value[index]
            elif key == "phases":
                value = [tuple(v[index] if isinstance(v, np.ndarray) else v for v in phase) for phase in value]
            setattr(new, key, value)
        return new

    def hover(self, battery_mass):
        """P(0), dP(0)/dm, d^2P(0)/dm^2 at m = m0 + m_b."""
        m = self.m0 + battery_mass
        sm = np.sqrt(m)
        return self.p0 + self.c_h * m * sm, 1.5 * self.c_h * sm, 0.75 * self.c_h / sm


class _QuadraticModel:
    """The quadratic E_A2G of Eq. 13 (exact hover power for the ratio objectives)."""

    def __init__(self, p, rotor, profile, gravity, printed_second_derivative=False):
        self.c2, self.c1, self.c0 = _energy.quadratic_coefficients(
            p["height"], p["airframe_mass"], p["distance"], p["speed"], p["climb_speed"], p["energy_density"],
            p["efficiency"], rotor, profile, gravity, printed_second_derivative)
        self._hover = _ExactModel(p, rotor, profile, gravity).hover

    def __call__(self, battery_mass, want_e=True, want_d2=True):
        mb = battery_mass
        e = (self.c2 * mb + self.c1) * mb + self.c0 if want_e else None
        d2 = 2.0 * self.c2 + 0.0 * mb if want_d2 else None
        return e, 2.0 * self.c2 * mb + self.c1, d2

    def hover(self, battery_mass):
        return self._hover(battery_mass)

    def take(self, index):
        new = object.__new__(type(self))
        new.c2, new.c1, new.c0 = self.c2[index], self.c1[index], self.c0[index]
        new._hover = self._hover.__self__.take(index).hover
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
        raise InputError(f"objective: '{objective}' unknown; allowed: {', '.join(OBJECTIVES)}")
    if units not in ("si", "paper"):
        raise InputError(f"units: '{units}' unknown; allowed: si, paper")


# --------------------------------------------------------------------------------------
# vectorised bracketed root finding (Algorithm 1 + safeguarded Newton)
# --------------------------------------------------------------------------------------
def _bracketed_root(fun, lo, hi, *, tolerance, polish, active=None, coarse_steps=4, max_iterations=100):
    """Root of a decreasing sign change f(lo) > 0 >= f(hi), elementwise.

    ``fun(x, derivative)`` returns (f, f' or None). Without ``polish`` this is Algorithm 1
    of [1]: bisection until hi - lo <= tolerance. With ``polish``, ``coarse_steps``
    bisections are followed by Newton steps kept inside the current bracket (a bisection
    replaces any step that would leave it) until the step is below ``tolerance``.
    Instances outside ``active`` (a bound optimum) are not iterated on.
    Returns (root, iterations, converged).
    """
    lo = np.array(lo, dtype=float)
    hi = np.array(hi, dtype=float)
    active = np.ones(lo.shape, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    iterations = np.zeros(lo.shape, dtype=np.int64)
    if not polish:
        while np.any(active & (hi - lo > tolerance)):
            active = active & (hi - lo > tolerance)
            mid = 0.5 * (lo + hi)
            f, _ = fun(mid, False)
            pos = f > 0
            lo = np.where(active & pos, mid, lo)
            hi = np.where(active & ~pos, mid, hi)
            iterations += active
        return 0.5 * (lo + hi), iterations, np.ones(lo.shape, dtype=bool)
    for _ in range(coarse_steps):
        mid = 0.5 * (lo + hi)
        f, _ = fun(mid, False)
        pos = f > 0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    iterations += coarse_steps * active
    x = 0.5 * (lo + hi)
    done = ~active
    for _ in range(max_iterations):
        f, df = fun(x, True)
        pos = f > 0
        lo = np.where(pos, x, lo)
        hi = np.where(pos, hi, x)
        with np.errstate(divide="ignore", invalid="ignore"):
            newton = x - f / df
        ok = np.isfinite(newton) & (newton >= lo) & (newton <= hi)
        x_new = np.where(ok, newton, 0.5 * (lo + hi))
        converged = (np.abs(x_new - x) <= tolerance) | (hi - lo <= tolerance) | (f == 0)
        iterations += ~done
        x = np.where(done, x, x_new)
        done |= converged
        if done.all():
            break
    return x, iterations, done | ~active


def _energy_optimum(model, lo, hi, tolerance, polish):
    """Energy optimum with the bound rule of [1]; returns (m, at_bound, iterations, converged)."""
    g_lo = model(lo, False, False)[1]
    g_hi = model(hi, False, False)[1]
    upper = (g_lo > 0) & (g_hi >= 0)
    lower = (g_lo <= 0) & (g_hi < 0)
    interior = ~(upper | lower)

    idx = np.flatnonzero(interior)
    sub = model.take(idx)

    def fun(x, derivative):
        _, d1, d2 = sub(x, False, derivative)
        return d1, d2

    root, it_sub, conv_sub = _bracketed_root(fun, lo[idx], hi[idx], tolerance=tolerance, polish=polish)
    m = np.where(upper, hi, lo)
    m[idx] = root
    iterations = np.zeros(m.shape, dtype=np.int64)
    iterations[idx] = it_sub
    converged = np.ones(m.shape, dtype=bool)
    converged[idx] = conv_sub
    at_bound = np.where(upper, "upper", np.where(lower, "lower", "")).astype(object)
    return m, at_bound, iterations, converged


def _ratio_optimum(model, lo, c, m_energy, at_energy, tolerance, polish):
    """Maximiser of E / (c + P(0)) on [lo, m_E*] (see the module docstring)."""

    def numerator(mod, cc):
        def n_fun(x, derivative=True):
            e, d1, d2 = mod(x, True, derivative)
            ph, dph, d2ph = mod.hover(x)
            return d1 * (cc + ph) - e * dph, (d2 * (cc + ph) - e * d2ph) if derivative else None
        return n_fun

    hi = m_energy
    n_all = numerator(model, c)
    n_lo = n_all(lo, False)[0]
    n_hi = n_all(hi, False)[0]
    lower = n_lo <= 0
    upper = ~lower & (n_hi >= 0)  # possible only when the energy optimum is itself at the upper bound
    interior = ~(lower | upper)
    idx = np.flatnonzero(interior)
    root, it_sub, conv_sub = _bracketed_root(numerator(model.take(idx), c[idx]), lo[idx], hi[idx],
                                             tolerance=tolerance, polish=polish)
    m = np.where(lower, lo, hi)
    m[idx] = root
    iterations = np.zeros(m.shape, dtype=np.int64)
    iterations[idx] = it_sub
    converged = np.ones(m.shape, dtype=bool)
    converged[idx] = conv_sub
    at_bound = np.where(lower, "lower", np.where(upper & (at_energy == "upper"), "upper", "")).astype(object)
    return m, at_bound, iterations, converged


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
        e_exact[sl] = exact(m, True, False)[0]
    return _result(mission, mass, e_exact, value, at_bound, iterations, method, objective,
                   failed=np.where(converged, "", "not-converged"))


def _exact_energy(mission, battery_mass):
    """Exact E_A2G at a flat array of masses (NaN where the mass is NaN)."""
    battery_mass = np.asarray(battery_mass, dtype=float).ravel()
    e = np.full(battery_mass.shape, np.nan)
    ok = np.isfinite(battery_mass)
    if ok.any():
        p = {k: v[ok] for k, v in _flat(mission).items()}
        e[ok] = _ExactModel(p, mission.rotor, mission.profile, mission.gravity)(battery_mass[ok], True, False)[0]
    return e


def _result(mission, battery_mass, e_a2g, value, at_bound, iterations, method, objective, failed=None,
            sign_status=True):
    shape = mission.shape
    e = np.asarray(e_a2g, dtype=float).reshape(shape)
    if sign_status:
        status = np.where(e < 0, "infeasible", "optimal").astype(object)
    else:
        status = np.full(shape, "optimal", dtype=object)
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
        With ``method="bisection"``.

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
        With ``method="approx"``; ``e_a2g`` is the exact E_A2G at the approximate mass.

    Notes
    -----
    .. math:: m_b^* \\approx \\mathrm{clip}\\left(\\frac{\\rho_e\\eta_{DC-DC} - h'(0) - 2\\Phi m_0}
              {h''(0) + 2\\Phi}, L_m, R_m\\right)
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
                   np.zeros(mission.shape), "approx", objective)


def casadi_available_energy(battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration,
                            energy_density, efficiency, rotor=None, profile="round-trip", gravity=GRAVITY):
    """E_A2G of [1], Eq. 7 as a CasADi expression (transcribed from the printed closed form).

    Parameters
    ----------
    battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration, \
energy_density, efficiency : casadi.SX or float
        As in :func:`optim.model.energy.available_energy` [kg, m, kg, m, m/s, m/s, m/s^2, J/kg, -].
    rotor : Rotor, optional
        Rotor parameters [-].
    profile : {"round-trip", "one-way"}
        Mission profile [-].
    gravity : float
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    casadi.SX
        E_A2G [J].
    """
    import casadi as ca

    r = Rotor() if rotor is None else rotor
    g = gravity
    rho, area, k = r.air_density, r.disc_area, r.induced_power_correction
    mb, H, m0, D, V, vv, a = battery_mass, height, airframe_mass, distance, speed, climb_speed, acceleration
    m = m0 + mb
    p0 = r.profile_drag_coefficient / 8 * rho * r.solidity * area * r.blade_angular_velocity ** 3 * r.rotor_radius ** 3
    p2 = p0 + k * ca.sqrt((m * g) ** 3 / (2 * rho * area))
    z1 = ca.sqrt(vv ** 2 + 2 * m * (a + g) / (rho * area))
    x1 = ca.sqrt(2 * m * (a + g) / (rho * area))
    z2 = ca.sqrt(vv ** 2 + 2 * m * (g - a) / (rho * area))
    x2 = ca.sqrt(2 * m * (g - a) / (rho * area))
    e_vf = (2 * p2 * (H / vv + vv / a)
            + m * g * ca.sqrt(vv ** 2 + 2 * m * g / (rho * area)) * (H / vv - vv / a)
            + m * (a + g) * (vv / (2 * a) * z1 + m * (a + g) / (a * rho * area) * ca.log((vv + z1) / x1))
            + m * g * H
            + m * (g - a) * (vv / (2 * a) * z2 + m * (g - a) / (a * rho * area) * ca.log((vv + z2) / x2)))
    v0 = ca.sqrt(m * g / (2 * rho * area))
    p1 = (1 + k) * ca.sqrt((m * g) ** 3 / (2 * rho * area))
    varsigma1 = ca.sqrt(ca.sqrt(1 + V ** 4 / (4 * v0 ** 4)) - V ** 2 / (2 * v0 ** 2))
    e_hf = 2 * (p0 * (1 + 3 * V ** 2 / r.tip_speed ** 2) + p1 * varsigma1
                + r.fuselage_drag_ratio * rho * r.solidity * area * V ** 3 / 2) * D / V
    half = _energy.profile_legs(profile) / 2.0
    return energy_density * mb * efficiency - half * (e_vf + e_hf)


class _IpoptProblem:
    """One CasADi/IPOPT solver, built once, re-solved with the parameters of each instance."""

    def __init__(self, mission, objective, tolerance):
        import casadi as ca

        from optim.design.solvers import ipopt_solver

        mb = ca.SX.sym("battery_mass")
        p = ca.SX.sym("p", 10)
        H, m0, D, V, vv, a, rho_e, eta, c, s = (p[i] for i in range(10))
        e = casadi_available_energy(mb, H, m0, D, V, vv, a, rho_e, eta, mission.rotor, mission.profile,
                                    mission.gravity)
        r, g = mission.rotor, mission.gravity
        m = m0 + mb
        p0 = (r.profile_drag_coefficient / 8 * r.air_density * r.solidity * r.disc_area
              * r.blade_angular_velocity ** 3 * r.rotor_radius ** 3)
        ph = p0 + (1 + r.induced_power_correction) * ca.sqrt((m * g) ** 3 / (2 * r.air_density * r.disc_area))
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
        What to maximise; the ratio objectives are maximised directly over [L_m, R_m] [-].
    link : optim.model.link.LinkParameters, optional
        Radio settings [-].
    units : {"si", "paper"}
        Reading of Eq. 5 [-].
    tolerance : float
        IPOPT ``tol`` on the scaled problem (E_A2G in MJ, ratios in 100 s) [-].

    Returns
    -------
    BatteryOptimum
        With ``method="ipopt"``; a failed solve gives NaN and IPOPT's return status.
        ``at_bound`` marks solutions within 1e-7 kg of a bound.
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
    for i in range(n):
        res = solve_nlp(problem.solver, x0=0.5 * (lo[i] + hi[i]), lbx=lo[i], ubx=hi[i], p=params[i])
        iterations[i] = res.iterations
        if res.success:
            mass[i] = res.x[0]
            value[i] = float(problem.value(mass[i], params[i]))
        else:
            status[i] = res.status
    at_bound = np.where(np.abs(mass - hi) <= 1e-7, "upper", np.where(np.abs(mass - lo) <= 1e-7, "lower", ""))
    return _result(mission, mass, _exact_energy(mission, mass), value, at_bound, iterations, "ipopt", objective,
                   failed=status)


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
    from optim.design.solvers import solve_cvxpy

    c2, c1, c0 = (c.ravel() for c in _energy.quadratic_coefficients(**mission.quadratic_kwargs()))
    qp_problem = _QpProblem()
    lo, hi = mission.min_battery_mass.ravel(), mission.max_battery_mass.ravel()
    n = mission.size
    mass = np.full(n, np.nan)
    status = np.full(n, "", dtype=object)
    iterations = np.zeros(n, dtype=np.int64)
    for i in range(n):
        if not c2[i] < 0:
            status[i] = "nonconvex"
            continue
        scale = -2.0 * c2[i]
        qp_problem.quadratic.value = -c2[i] / scale
        qp_problem.linear.value = c1[i] / scale
        qp_problem.lower.value = lo[i]
        qp_problem.upper.value = hi[i]
        res = solve_cvxpy(qp_problem.problem)
        iterations[i] = res.iterations
        if res.usable:
            mass[i] = float(qp_problem.m.value)
            if res.status == "inaccurate":
                status[i] = "inaccurate"
        else:
            status[i] = res.status
    star = -c1 / (2.0 * c2)
    at_bound = np.where(star >= hi, "upper", np.where(star <= lo, "lower", ""))
    value = (c2 * mass + c1) * mass + c0
    return _result(mission, mass, _exact_energy(mission, mass), value, at_bound, iterations, "qp", "energy",
                   failed=status)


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
        The result of the chosen method.
    """
    _check(objective, units)
    if method == "bisection":
        return bisection(mission, objective=objective, link=link, units=units)
    if method == "approx":
        return approx(mission, objective=objective, link=link, units=units)
    if method == "ipopt":
        return ipopt(mission, objective=objective, link=link, units=units)
    if method == "qp":
        if objective != "energy":
            raise InputError(f"--method qp: solves the quadratic E_A2G model only; objective '{objective}' "
                             "needs bisection, approx or ipopt")
        return qp(mission)
    raise InputError(f"method: '{method}' unknown; allowed: {', '.join(METHODS)}")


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
        With ``method="root"``, ``objective="least-mass"``; status ``"infeasible"`` and NaN
        mass where even the energy optimum falls short; ``at_bound="lower"`` where L_m
        already suffices.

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
    required_energy : array_like
        Required E_A2G, >= 0 [J].
    mission : Mission
        Problem parameters [-].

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
    from optim.design.solvers import solve_cvxpy

    req = np.asarray(required_energy, dtype=float)
    mission = mission.broadcast(np.broadcast_shapes(req.shape, mission.shape))
    req = np.broadcast_to(req, mission.shape).ravel()
    check_positive("required_energy", req, allow_zero=True)
    c2, c1, c0 = (c.ravel() for c in _energy.quadratic_coefficients(**mission.quadratic_kwargs()))
    lo = np.maximum(mission.min_battery_mass.ravel(), 1e-9)
    hi = mission.max_battery_mass.ravel()
    problem = _GpProblem()
    n = mission.size
    mass = np.full(n, np.nan)
    status = np.full(n, "", dtype=object)
    iterations = np.zeros(n, dtype=np.int64)
    for i in range(n):
        if not (c1[i] > 0 and c2[i] < 0):
            status[i] = "infeasible"
            continue
        problem.alpha.value = -c2[i] / c1[i]
        problem.beta.value = (req[i] - c0[i]) / c1[i]
        problem.upper.value = hi[i]
        problem.lower.value = lo[i]
        res = solve_cvxpy(problem.problem, gp=True)
        iterations[i] = res.iterations
        if res.usable:
            mass[i] = float(problem.m.value)
            if res.status == "inaccurate":
                status[i] = "inaccurate"
        else:
            status[i] = "infeasible" if "infeasible" in res.status else res.status
    at_bound = np.where(np.abs(mass - lo) <= 1e-7 * np.maximum(1.0, lo), "lower", "")
    return _result(mission, mass, _exact_energy(mission, mass), mass, at_bound, iterations, "gp", "least-mass",
                   failed=status, sign_status=False)


__all__ = ["Mission", "BatteryOptimum", "bisection", "approx", "ipopt", "qp", "gp", "minimum_battery_mass",
           "optimise", "casadi_available_energy", "OBJECTIVES", "METHODS"]
