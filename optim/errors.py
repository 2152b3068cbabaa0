"""The toolkit's own errors.

Every mistake a user can make (a bad catalog row, an option out of range, a malformed spec)
raises :class:`InputError`. Library code names the *parameter* (``max_tjt``, ``payload_kg``),
the catalog place (``file:line: column``) or the spec key; only the command line knows its
flags and turns the parameter into one (``max_tjt`` -> ``--max-tjt``). The command line prints
exactly one line on stderr, exits with status 2, and writes nothing.
"""


class OptimError(Exception):
    """Base class of every error the toolkit raises on purpose."""


class SolverError(OptimError):
    """A numerical procedure of the toolkit did not finish (an iteration bound was reached)."""


class InputError(OptimError, ValueError):
    """Bad user input: the message names the file, row, column, parameter or key and what is allowed.

    Parameters
    ----------
    reason : str
        What is wrong and what is allowed; with ``refs``, a template naming other parameters as
        ``{name}`` (``"add {radio} MODULE|default"``) [-].
    parameter : str, optional
        Name of the offending parameter (a keyword of :mod:`optim.api` or a field of a model
        or design object, e.g. ``"max_tjt_h"``) [-].
    value : object, optional
        The offending value, shown after the parameter (``payload_kg 0.5: ...``) [-].
    refs : tuple of str, optional
        Other parameters the reason names; the command line shows them as its flags [-].

    Examples
    --------
    >>> str(InputError("got -1, allowed: > 0", parameter="distance_km"))
    'distance_km: got -1, allowed: > 0'
    >>> str(InputError("catalogs/d.csv:4: speed_kmh: empty"))
    'catalogs/d.csv:4: speed_kmh: empty'
    >>> str(InputError("applies to the link budget: add {radio}", parameter="antenna_height_m", refs=("radio",)))
    'antenna_height_m: applies to the link budget: add radio'
    """

    def __init__(self, reason, *, parameter=None, value=None, refs=()):
        self.template, self.parameter, self.value, self.refs = str(reason), parameter, value, tuple(refs)
        self.reason = self.template.format(**{r: r for r in self.refs}) if self.refs else self.template
        super().__init__(self.render(parameter))

    def render(self, name, name_of=None):
        """The message with ``name`` standing for the parameter and ``name_of(ref)`` for each ref [-].

        The command line passes its flag and its parameter-to-flag mapping.
        """
        reason = self.reason
        if self.refs and name_of is not None:
            reason = self.template.format(**{r: name_of(r) for r in self.refs})
        if name is None:
            return reason
        head = name if self.value is None else f"{name} {self.value}"
        return f"{head}: {reason}"


def check_positive(name, value, *, allow_zero=False, high=None):
    """Raise :class:`InputError` unless every element of ``value`` is finite and > 0 (or >= 0) (and <= ``high``).

    Parameters
    ----------
    name : str
        Parameter name used in the message (``InputError.parameter``) [-].
    value : float or array_like
        The value(s) to check [-].
    allow_zero : bool
        Accept zero [-].
    high : float, optional
        Largest value allowed [same unit as ``value``].
    """
    import numpy as np

    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr) | ((arr < 0) if allow_zero else (arr <= 0))
    if high is not None:
        bad |= arr > high
    if np.any(bad):
        first = arr[bad].flat[0] if arr.ndim else float(arr)
        allowed = "a finite number >= 0" if allow_zero else "a finite number > 0"
        if high is not None:
            allowed += f" and <= {high:g}"
        raise InputError(f"got {first:g}, allowed: {allowed}", parameter=name)
    return value


def did_you_mean(name, known):
    """`` (did you mean 'X'?)`` for the entry of ``known`` closest to a misspelt ``name``, else ``""``.

    The one "did you mean" of the toolkit's messages (a catalog column, a spec table or key, an
    API keyword); difflib's closeness, cutoff 0.6.

    Parameters
    ----------
    name : str
        The unknown name [-].
    known : iterable of str
        The names allowed [-].

    Returns
    -------
    str
        The hint, with its leading space, or an empty string when nothing is close [-].

    Examples
    --------
    >>> did_you_mean("paylod_kg", ["distance_km", "payload_kg"])
    " (did you mean 'payload_kg'?)"
    >>> did_you_mean("colour", ["distance_km"])
    ''
    """
    import difflib

    close = difflib.get_close_matches(str(name), [str(k) for k in known], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""
