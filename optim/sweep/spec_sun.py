"""The real-sun ``[model]`` keys of a sweep spec, checked at load by the single-design path's rules.

A sweep shares its sun (``sun``, ``site``, ``start``, ``weather``, ``start_window``,
``start_step``, ``quantile``, ``tilt_deg``, ``azimuth_deg``) among all its scenarios, so what
``optim design`` refuses about it would be refused by every scenario. :func:`check_setup` asks
the same functions once at load (:func:`optim.design.robust.check_sun`, :func:`optim.design.robust.check_meant`
and :func:`optim.design.robust.real_sun`, which reads the weather file and builds the sun the
sweep then reuses) and turns their refusal into one line naming the spec file, the line and the
``[model]`` key. No rule is written here a second time.
"""

from __future__ import annotations

import re
from pathlib import Path

from optim.errors import InputError

# "[model] KEY[ VALUE]: REASON", as optim.sweep.spec.spec_message words a scenario's error
_KEYED = re.compile(r"^\[model\] (?P<key>[a-z_0-9]+)(?: (?P<value>[^:]+))?: (?P<reason>.*)$", re.S)


def model_keys(ck, m, model, path):
    """Read ``[model]`` weather, start_window, start_step, quantile, tilt_deg and azimuth_deg.

    Parameters
    ----------
    ck : optim.sweep.spec._Checker
        The spec's checker (``ck.fail(table, key, message)``) [-].
    m : dict
        The ``[model]`` table as read from the TOML [-].
    model : dict
        Scenario options being built (SI); the keys read here are added to it [-].
    path : pathlib.Path
        The spec file; a relative weather path is relative to its folder [-].
    """
    from optim import weather as weather_io
    from optim.design import robust

    if "weather" in m:
        value = m["weather"]
        if not isinstance(value, str) or not value:
            ck.fail("model", "weather", f"got {value!r}; allowed: a weather file path relative to the spec or "
                    + ", ".join(weather_io.BUNDLED))
        file = Path(value)
        model["weather"] = value if value in weather_io.BUNDLED else str(
            file if file.is_absolute() else (path.parent / file))
    if "start_step" in m:
        model["start_step"] = ck.choice("model", "start_step", m["start_step"], robust.START_STEPS)
    if "start_window" in m:
        try:
            model["start_window"] = robust.parse_window(m["start_window"] if isinstance(m["start_window"], str)
                                                        else tuple(m["start_window"]))
            robust.start_times(model["start_window"], model.get("start_step", "hourly"))
        except (InputError, TypeError) as exc:
            ck.fail("model", "start_window", f"{str(exc).split(': ', 1)[-1]}")
    if "quantile" in m:
        try:
            model["quantile"] = weather_io.check_quantile(m["quantile"])
        except InputError:
            ck.fail("model", "quantile", f"got {m['quantile']!r}; allowed: a number in (0, 1]")
    for key, field in (("tilt_deg", "tilt"), ("azimuth_deg", "azimuth")):
        if key in m:
            value = ck.number("model", key, m[key], zero=True)
            if value > (180.0 if key == "tilt_deg" else 360.0):
                ck.fail("model", key, f"got {value:g}; allowed: 0 to {180 if key == 'tilt_deg' else 360} deg")
            model[field] = value


def check_setup(ck, scenario):
    """Refuse, at load, a sun that ``optim design`` would refuse for every scenario of the spec.

    The checks are the single-design path's: :func:`optim.design.robust.check_sun` (site, start, weather and
    start_window against the sun; the site's altitude), :func:`optim.design.robust.check_meant`
    (a quantile or start_step without start_window, a tilt under a constant sun) and, under
    ``clear-sky`` or ``weather``, :func:`optim.design.robust.real_sun` (the weather file read and
    its columns, a start outside a measured file or past the solar position's years, a site far
    from the file's station, a tilt or azimuth the plane-of-array model does not take). The sun
    built is kept by :mod:`optim.design.robust`, so an in-process sweep does not build it again.

    Parameters
    ----------
    ck : optim.sweep.spec._Checker
        The spec's checker (``ck.fail(table, key, message)``) [-].
    scenario : optim.design.scenario.Scenario
        A scenario of the spec (its first grid point; the sun does not depend on the grid), checked
        here (:meth:`~optim.design.scenario.Scenario.check`) after its sun keys [-].

    Returns
    -------
    optim.design.scenario.Scenario
        The checked scenario [-].

    Raises
    ------
    InputError
        ``SPEC:LINE: [model] KEY: got VALUE; REASON`` (what is allowed) [-].
    """
    from optim.design import robust
    from optim.sweep.spec import spec_message

    sc = scenario
    try:  # before the scenario's check, whose 'sun constant: weather and start_window need a real sun' names
        robust.check_sun(sc.sun, sc.site, sc.start, sc.weather, sc.start_window)  # no key the spec gave
    except InputError as exc:
        _refuse(ck, exc, "weather" if sc.sun == "weather" else "sun")
    try:
        sc = sc.check()
    except InputError as exc:
        raise InputError(f"{ck.path}: {spec_message(exc)}") from None
    try:
        robust.check_meant(sc.sun, sc.start_window, sc.start_step, sc.quantile, sc.tilt, sc.azimuth)
        if sc.sun != "constant":
            robust.real_sun(sc)
    except InputError as exc:
        _refuse(ck, exc, "weather" if sc.sun == "weather" else "sun")
    return sc


def _refuse(ck, exc, default):
    """``ck.fail`` with the ``[model]`` key an error of the single-design path names (else ``default``)."""
    from optim.sweep.spec import spec_message

    text = spec_message(exc)
    found = _KEYED.match(text)
    if found is None:  # a weather file's own error: it names the file (and line and column)
        ck.fail("model", default, text)
    value = found.group("value")
    ck.fail("model", found.group("key"), (f"got {value}; " if value else "") + found.group("reason"))
