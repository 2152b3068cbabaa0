"""A numpy/CasADi backend switch for the model equations.

Each function picks its backend from its arguments: if any argument is a CasADi value
(``SX``, ``MX`` or ``DM``) the CasADi function runs, otherwise numpy's. The model functions
of :mod:`optim.model` are written once with these and therefore evaluate on numpy arrays
(vectorised solvers, tables) and on CasADi symbols (IPOPT, automatic differentiation).

Two traps are avoided on purpose: ``np.asarray`` of a CasADi symbol silently gives ``nan``
(so :func:`asarray` passes symbols through untouched), and numpy functions applied to CasADi
values emit a ``FutureWarning`` (so every function here calls CasADi directly). CasADi is
imported only when a CasADi value is met.
"""

from __future__ import annotations

import numpy as np


_NUMERIC = {np.ndarray, float, int, np.float64}


def is_symbolic(*values):
    """True if any value is a CasADi object (decided without importing CasADi).

    Parameters
    ----------
    *values : object
        Values to inspect; lists and tuples are searched one level deep [-].

    Returns
    -------
    bool
        Whether the CasADi backend is needed [-].
    """
    for value in values:
        if type(value) in _NUMERIC:
            continue
        if isinstance(value, (list, tuple)):
            if is_symbolic(*value):
                return True
        elif type(value).__module__.split(".")[0] == "casadi":
            return True
    return False


def asarray(value):
    """``numpy.asarray(value, dtype=float)`` for numeric input; CasADi values unchanged.

    Parameters
    ----------
    value : array_like or casadi.SX or casadi.MX or casadi.DM
        Input [any unit].

    Returns
    -------
    numpy.ndarray or casadi value
        Float array, or the CasADi value itself [same unit].
    """
    if is_symbolic(value):
        return value
    return np.asarray(value, dtype=float)


def _pair(np_fn, casadi_name):
    def fn(*args):
        if is_symbolic(*args):
            import casadi

            return getattr(casadi, casadi_name)(*args)
        return np_fn(*args)

    fn.__name__ = np_fn.__name__
    fn.__doc__ = (f"``numpy.{np_fn.__name__}`` on numeric input, ``casadi.{casadi_name}`` when an argument "
                  "is a CasADi value.")
    return fn


sqrt = _pair(np.sqrt, "sqrt")
log = _pair(np.log, "log")
exp = _pair(np.exp, "exp")
fabs = _pair(np.abs, "fabs")
fmax = _pair(np.fmax, "fmax")
fmin = _pair(np.fmin, "fmin")
#: ``where(condition, a, b)``: elementwise choice (``casadi.if_else`` on symbols); model code
#: never writes ``if x > 0:`` on an argument.
where = _pair(np.where, "if_else")

__all__ = ["is_symbolic", "asarray", "sqrt", "log", "exp", "fabs", "fmax", "fmin", "where"]
