"""The public API of the start instant: ``sunrise[:DATE]`` / ``dawn[:DATE]`` at a site as a time.

The ``--start`` option of ``optim design`` and ``optim simulate`` calls :func:`resolve_start`;
a script passes its result as ``start=`` to :func:`optim.run_design` or
:func:`optim.simulate_chain`. Same conventions as :mod:`optim.api`; only the standard library is
imported at start-up.
"""

from __future__ import annotations

from optim.errors import InputError


def resolve_start(start, *, site=None):
    """An ISO-8601 instant with zone, ``sunrise[:DATE]`` and ``dawn[:DATE]`` computed for ``site``.

    A date-time must name its zone (``Z`` or ``+03:00``): a bare time would silently be read as UTC
    while the user meant the site's clock. ``site`` is checked first, so its error comes first.

    Parameters
    ----------
    start : str or None
        ISO 8601 with zone (``2025-09-21T06:00+03:00``), or ``sunrise[:YYYY-MM-DD]`` /
        ``dawn[:YYYY-MM-DD]`` (sunrise, or civil dawn, by pvlib's solar position; default date
        today, UTC) [-].
    site : str or sequence of float, optional
        ``"LAT,LON[,ALT]"`` or ``(lat, lon[, alt])``: latitude [deg], longitude [deg], altitude [m].

    Returns
    -------
    str or None
        The instant, ISO 8601 with zone (a sun event in UTC, to the second); None for None [-].

    Examples
    --------
    >>> optim.resolve_start("sunrise:2025-06-21", site="60.2,24.9")  # doctest: +SKIP
    '2025-06-21T00:53:25+00:00'
    """
    if start is None:
        return None
    from optim import solar_io

    text = str(start).strip()
    word, _, date = text.partition(":")
    if word in ("sunrise", "dawn"):
        import datetime as dt

        if site is None:
            raise InputError(f"'{text}' needs {{site}} LAT,LON[,ALT]", parameter="start", refs=("site",))
        where = solar_io.parse_site(site)
        day = date or dt.datetime.now(dt.timezone.utc).date().isoformat()
        return solar_io.sun_event(where, day, word).isoformat()
    if site is not None:
        solar_io.parse_site(site)
    solar_io.parse_time(text)  # refuses what is not ISO 8601
    if not solar_io.is_zoned(text):
        raise InputError(f"'{text}' has no time zone; add one (e.g. {text}Z for UTC, {text}+03:00) or use "
                         "sunrise[:DATE] / dawn[:DATE]", parameter="start")
    return text
