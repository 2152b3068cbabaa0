"""The toolkit's own errors.

Every mistake a user can make (a bad catalog row, an option out of range, a malformed spec)
raises :class:`InputError`. The command line turns it into exactly one line on stderr and exit
status 2, and writes nothing.
"""


class OptimError(Exception):
    """Base class of every error the toolkit raises on purpose."""


class InputError(OptimError, ValueError):
    """Bad user input: the message names the file, row, column or option and what is allowed."""


def check_positive(name, value, *, allow_zero=False):
    """Raise :class:`InputError` unless every element of ``value`` is finite and > 0 (or >= 0).

    Parameters
    ----------
    name : str
        Option or parameter name used in the message.
    value : float or array_like
        The value(s) to check.
    allow_zero : bool
        Accept zero.
    """
    import numpy as np

    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr) | ((arr < 0) if allow_zero else (arr <= 0))
    if np.any(bad):
        first = arr[bad].flat[0] if arr.ndim else float(arr)
        allowed = "a finite number >= 0" if allow_zero else "a finite number > 0"
        raise InputError(f"{name}: got {first:g}, allowed: {allowed}")
    return value
