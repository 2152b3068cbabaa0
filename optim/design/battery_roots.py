"""Vectorised bracketed root finding for the battery-mass problems of [1] (Algorithm 1).

:func:`_bracketed_root` is Algorithm 1 of [1] (bisection on dE_A2G/dm_b) applied elementwise
to arrays of instances, optionally followed by a safeguarded Newton polish;
:func:`_energy_optimum` adds the paper's bound rule and :func:`_ratio_optimum` the sign
change of the ratio objectives (see :mod:`optim.design.battery`). A model is any object
called as ``model(m_b, want_e, want_d2) -> (E, E', E'')`` with ``take(index)`` and
``hover(m_b) -> (P(0), P(0)', P(0)'')``.

References
----------
.. [1] Yan, Yang, Chen, Fahmy, the battery-weight paper, Algorithm 1 (full entry in
   :mod:`optim.model.link`).
"""

from __future__ import annotations

import numpy as np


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


def _interior_roots(make_fun, lo, hi, bound_mass, interior, tolerance, polish):
    """Bracketed roots where ``interior``, ``bound_mass`` elsewhere; (m, iterations, converged).

    ``make_fun(idx)`` returns the function of :func:`_bracketed_root` for the instances ``idx``.
    """
    idx = np.flatnonzero(interior)
    root, it_sub, conv_sub = _bracketed_root(make_fun(idx), lo[idx], hi[idx], tolerance=tolerance, polish=polish)
    m = np.array(bound_mass, dtype=float)
    m[idx] = root
    iterations = np.zeros(m.shape, dtype=np.int64)
    iterations[idx] = it_sub
    converged = np.ones(m.shape, dtype=bool)
    converged[idx] = conv_sub
    return m, iterations, converged


def _energy_optimum(model, lo, hi, tolerance, polish):
    """Energy optimum with the bound rule of [1]; returns (m, at_bound, iterations, converged)."""
    g_lo = model(lo, False, False)[1]
    g_hi = model(hi, False, False)[1]
    upper = (g_lo > 0) & (g_hi >= 0)
    lower = (g_lo <= 0) & (g_hi < 0)

    def make_fun(idx):
        sub = model.take(idx)

        def fun(x, derivative):
            _, d1, d2 = sub(x, False, derivative)
            return d1, d2
        return fun

    m, iterations, converged = _interior_roots(make_fun, lo, hi, np.where(upper, hi, lo), ~(upper | lower),
                                               tolerance, polish)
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
    m, iterations, converged = _interior_roots(lambda idx: numerator(model.take(idx), c[idx]), lo, hi,
                                               np.where(lower, lo, hi), ~(lower | upper), tolerance, polish)
    at_bound = np.where(lower, "lower", np.where(upper & (at_energy == "upper"), "upper", "")).astype(object)
    return m, at_bound, iterations, converged
