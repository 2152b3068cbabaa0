"""Errors of the model and design layers in the words of the public API: keywords with their unit.

The layers below the API check their inputs in SI and name their own fields (``max_tjt`` in s,
``distance`` in m). A user of :mod:`optim` gave ``max_tjt_h=-1``; the error they read must say
``max_tjt_h: got -1; ...``, not ``max_tjt: got -3600.0; ...``. :func:`in_keywords` renames the
field to the keyword that sets it (:data:`FIELD_KEYWORDS`) and converts the value it quotes back
to the keyword's unit; :func:`keyword_errors` applies it to everything an API function raises.
Errors that already name a keyword, a file or a spec key pass unchanged. Before the call,
:func:`check_numbers` refuses a numeric keyword given as text, a bool or None where none is allowed,
which the layers below would turn into a raw TypeError or a silently wrong number. Standard library only.
"""

from __future__ import annotations

import functools
import numbers
import os
import re

from optim.errors import InputError, did_you_mean

#: Field of the model/design layers -> (API keyword that sets it, SI units per keyword unit) [-].
FIELD_KEYWORDS = {
    "distance": ("distance_km", 1e3), "payload": ("payload_kg", 1.0), "max_tjt": ("max_tjt_h", 3600.0),
    "budget": ("budget_usd", 1.0), "min_e_a2g": ("min_energy_kj", 1e3), "resize": ("resize_battery", 1.0),
    "height": ("height_m", 1.0), "charging_system_cost": ("charging_cost_usd", 1.0),
    "battery_cost_per_Wh": ("battery_cost_usd_per_wh", 1.0), "panel_areas": ("panel_area_cm2", 1e-4),
    "panel_area": ("panel_area_cm2", 1e-4), "max_panel_area": ("max_panel_area_cm2", 1e-4),
    "panel_area_range": ("panel_area_range_cm2", 1e-4), "panel_areal_density": ("areal_density_kg_m2", 1.0),
    "panel_price_per_area": ("panel_price_usd_per_m2", 1.0), "hops_rule": ("hops", 1.0),
    "radio_range": ("radio_range_km", 1e3), "max_hop_length": ("radio_range_km", 1e3),
    "irradiance": ("irradiance_w_m2", 1.0), "tilt": ("tilt_deg", 1.0), "azimuth": ("azimuth_deg", 1.0),
    "airborne_limit": ("airborne", 1.0), "out_dir": ("folder", 1.0),
}

#: Keywords that take a number; one whose default is a tuple (``height_m`` of ``optimise_battery``,
#: ``panel_area_cm2`` of ``design_scenario``) also takes a sequence of numbers [-].
NUMBER_KEYWORDS = frozenset((
    "distance_km", "payload_kg", "max_tjt_h", "budget_usd", "panel_area_cm2", "charging_cost_usd", "radio_range_km",
    "antenna_height_m", "hover_height_m", "relay_factor", "fade_margin_db", "required_snr_db", "noise_figure_db",
    "frequency_mhz", "bandwidth_khz", "min_energy_kj", "exponent", "height_m", "reserve", "battery_cost_usd_per_wh",
    "charge_efficiency", "max_panel_area_cm2", "areal_density_kg_m2", "panel_price_usd_per_m2", "tilt_deg",
    "azimuth_deg", "irradiance_w_m2", "airframe_mass_kg", "speed_m_s", "climb_speed_m_s", "accel_m_s2",
    "energy_density_wh_kg", "dc_efficiency", "max_battery_mass_kg", "top", "airborne", "max_hops",
))
#: Keywords that take a whole number (their own check refuses a fraction) [-].
INTEGER_KEYWORDS = frozenset(("top", "airborne", "max_hops"))
#: Keywords that take a sequence of numbers only -> what they allow [-].
SEQUENCE_KEYWORDS = {"resize_battery": "(lo, hi), two numbers", "panel_area_range_cm2": "(lo, hi), two numbers",
                     "panel_tiles": "a list of integers >= 1"}
#: Keywords that take a number or a sequence of numbers where their default is None (``panel_area_cm2`` of
#: ``design_scenario``, None standing for 100 cm^2 so that a range or tiles beside areas can be refused) [-].
LIST_KEYWORDS = frozenset(("panel_area_cm2",))
#: Keywords whose None means "no limit" although their default is a number [-].
NONE_KEYWORDS = frozenset(("airborne",))

#: ``got <number>[ <unit>]`` at the start of a reason, the rest kept [-].
_GOT = re.compile(r"got (?P<number>[^\s,;]+)(?: [A-Za-z/0-9^]+)?(?P<rest>[,;] .*)", re.S)


def _in_unit(value, si_per_unit):
    """``value`` (a number, a numeric string or a tuple of them, in SI) as text in the keyword's unit,
    ``%g`` style; None when it is none of these [-]."""
    if isinstance(value, (tuple, list)):
        parts = [_in_unit(v, si_per_unit) for v in value]
        return None if None in parts else "(" + ", ".join(parts) + ")"
    try:
        return f"{float(value) / si_per_unit:.10g}"
    except (TypeError, ValueError):
        return None


def in_keywords(exc):
    """``exc`` with the field it names spelt as the API keyword and its quoted value in that keyword's unit.

    Parameters
    ----------
    exc : optim.errors.InputError
        An error of the model or design layer [-].

    Returns
    -------
    optim.errors.InputError
        The same error in the API's words, or ``exc`` itself when it names no field of
        :data:`FIELD_KEYWORDS` (a keyword already, a file, a spec key) [-].
    """
    if exc.refs:
        return _refs_in_keywords(exc)
    if exc.parameter not in FIELD_KEYWORDS:
        return exc
    keyword, si_per_unit = FIELD_KEYWORDS[exc.parameter]
    reason, value = exc.reason, exc.value
    got = _GOT.fullmatch(reason)
    if got is not None and _in_unit(got["number"], si_per_unit) is not None:
        reason = f"got {_in_unit(got['number'], si_per_unit)}{got['rest']}"
    if value is not None and si_per_unit != 1.0 and _in_unit(value, si_per_unit) is not None:
        value = _in_unit(value, si_per_unit)
    return InputError(reason, parameter=keyword, value=value)


def _refs_in_keywords(exc):
    """An error whose reason names other parameters (``give {max_tjt} or {max_hops}``) with every field it
    names, its parameter and its refs, spelt as its keyword; unchanged when it names no field [-]."""
    if exc.parameter not in FIELD_KEYWORDS and not any(ref in FIELD_KEYWORDS for ref in exc.refs):
        return exc
    template, refs = exc.template, []
    for ref in exc.refs:
        keyword = FIELD_KEYWORDS[ref][0] if ref in FIELD_KEYWORDS else ref
        template = template.replace("{" + ref + "}", "{" + keyword + "}")
        refs.append(keyword)
    parameter, value = exc.parameter, exc.value
    if parameter in FIELD_KEYWORDS:
        parameter, si_per_unit = FIELD_KEYWORDS[parameter]
        if value is not None and si_per_unit != 1.0 and _in_unit(value, si_per_unit) is not None:
            value = _in_unit(value, si_per_unit)
    return InputError(template, parameter=parameter, value=value, refs=tuple(dict.fromkeys(refs)))


def _is_number(value):
    """A real number, not a bool (``True`` is no distance) nor text [-]."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def check_choice(name, value, allowed):
    """Raise :class:`InputError` naming keyword ``name`` unless ``value`` is one of ``allowed`` [-]."""
    if value not in allowed:
        raise InputError(f"allowed: {'|'.join(allowed)}", parameter=name, value=f"'{value}'")


def check_path(name, value, allowed):
    """Raise :class:`InputError` naming keyword ``name`` unless ``value`` is a path (str or os.PathLike) [-].

    ``allowed`` says what the keyword takes (``"a catalog CSV path"``): the message reads ``got int;
    allowed: ...``, where the file functions would raise a raw TypeError.
    """
    if not isinstance(value, (str, os.PathLike)):
        raise InputError(f"got {type(value).__name__}; allowed: {allowed}", parameter=name)


def check_objectives(frame, objectives):
    """``objectives`` of a Pareto front, checked against ``frame``.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table the front is taken of [-].
    objectives : dict of str to {"min", "max"}
        Column -> sense [-].

    Returns
    -------
    dict
        ``objectives`` [-].

    Raises
    ------
    InputError
        Naming ``objectives``: a column not in ``frame``, a sense other than min or max, or a column
        that holds no numbers (a drone's name) [-].
    """
    missing = [c for c in objectives if c not in frame.columns]
    if missing:
        raise InputError(f"column {missing[0]!r} not in the frame; allowed: {', '.join(map(str, frame.columns))}",
                         parameter="objectives")
    bad = [f"{c}: {s!r}" for c, s in objectives.items() if s not in ("min", "max")]
    if bad:
        raise InputError(f"{bad[0]}; allowed: 'min' or 'max'", parameter="objectives")
    for column in objectives:
        try:
            frame[column].to_numpy(dtype=float)
        except (TypeError, ValueError):
            text = next((v for v in frame[column] if isinstance(v, str)), frame[column].iloc[0])
            raise InputError(f"column {column!r} is not numeric (holds {text!r}); allowed: columns of numbers",
                             parameter="objectives") from None
    return objectives


def check_numbers(defaults, given):
    """Raise :class:`InputError` for a numeric keyword of ``given`` that is no number.

    Parameters
    ----------
    defaults : dict
        Keyword -> default of the function called (:data:`inspect.Parameter.empty` for none) [-].
    given : dict
        The keywords the caller gave [-].

    Notes
    -----
    Text (``distance_km="42"``), a bool or a sequence where one number is meant, and None where
    the function has no "none" default are refused naming the keyword; the ranges are the
    function's own checks.
    """
    for name, value in given.items():
        if name not in defaults or (name not in NUMBER_KEYWORDS and name not in SEQUENCE_KEYWORDS):
            continue
        none = defaults[name] is None or name in NONE_KEYWORDS
        if value is None and none:
            continue
        many = (name in SEQUENCE_KEYWORDS or isinstance(defaults[name], (tuple, list))
                or (defaults[name] is None and name in LIST_KEYWORDS))
        one = name not in SEQUENCE_KEYWORDS
        if one and _is_number(value):
            continue
        if many and not isinstance(value, (str, bytes, dict)) and hasattr(value, "__len__") and all(
                _is_number(v) for v in value):
            continue
        allowed = SEQUENCE_KEYWORDS.get(name) or ("an integer >= 1" if name in INTEGER_KEYWORDS else "a number")
        allowed += " or a list of numbers" if many and one else ""
        raise InputError(f"allowed: {allowed}{' or None' if none else ''}", parameter=name, value=repr(value))


def known_keywords(name, given, known):
    """Raise TypeError, as Python does, for a keyword of ``given`` not in ``known``, naming the closest one.

    Python 3.11 names no close match ("did you mean") for a misspelt keyword; the API does.

    Parameters
    ----------
    name : str
        The function's name, as the message gives it [-].
    given : iterable of str
        The keywords of the call [-].
    known : collection of str
        The keywords the function takes [-].
    """
    for key in given:
        if key not in known:
            raise TypeError(f"{name}() got an unexpected keyword argument '{key}'{did_you_mean(key, known)}")


def keyword_errors(function):
    """Decorate an API function so that every :class:`InputError` it raises names API keywords (:func:`in_keywords`)
    and a numeric keyword given as no number is refused before the call (:func:`check_numbers`)."""
    import inspect  # here: optim --help imports this module (optim.cli.catalog -> api_catalog) and decorates nothing

    parameters = inspect.signature(function).parameters
    defaults = {name: p.default for name, p in parameters.items()
                if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)}
    closed = not any(p.kind == p.VAR_KEYWORD for p in parameters.values())

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        if closed:
            known_keywords(function.__name__, kwargs, defaults)
        check_numbers(defaults, kwargs)
        try:
            return function(*args, **kwargs)
        except InputError as exc:
            translated = in_keywords(exc)
            if translated is exc:
                raise
            raise translated from None
    return wrapper
