"""The lead drone's journey under any sun, vectorised over designs and start times.

Under a power series P(t) the lead makes n flights and n - 1 recharges of its battery energy E
([1] Fig. 2 and Eq. 3: every recharge is a full one). With C(t) the cumulative energy of the
panel (piecewise linear on the profile's grid, periodic for a typical year), a recharge that
starts when the lead lands at t_a ends at C^-1(C(t_a) + E): one :func:`numpy.searchsorted` on
the cumulative array for all designs and starts at once, inside a loop over the hop index only
(n <= max_hops). Under a constant power P this is D / v + (n - 1) E / P, Eq. 3 of [1].

The journeys run sorted by n, so those that arrive at hop k leave the arrays as a prefix. At
hops 1, 2, 4, 8, ... a journey that cannot arrive within the horizon however short its remaining
flights (:func:`_beyond`: C^-1(C(t) + recharges left x E) past it) is stopped as ``inf``, the
answer its full schedule would give; most designs of a sweep with a TJT limit end that way.

The irradiance profiles of :mod:`optim.model.solar` provide C per unit of power scale
(``PowerProfile.scale`` [m^2]); their :meth:`~optim.model.solar.IrradianceProfile.curve` gives
C and C^-1 on a horizon fixed once, so no profile is extended inside the loop.

:func:`lead_journey_time` is the one implementation of the TJT under a real sun: the design
search (:class:`optim.design.node_energy.SunTJT`), the robust ranking
(:mod:`optim.design.robust`) and the simulator's lead schedule
(:func:`optim.model.schedule.lead_schedule_tjt`) call it.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

import numpy as np

from optim.errors import InputError
from optim.model.solar import MAX_HORIZON

#: Longest journey searched by default [s]: as far as the profiles are extended (400 days).
HORIZON = MAX_HORIZON


def lead_journey_time(irradiance, scale, battery_energy, flight_time, hops, start=0.0, horizon=HORIZON,
                      per_hop=False):
    """Time the lead drone takes from the base station to D: n flights, n - 1 full recharges.

    Parameters
    ----------
    irradiance : optim.model.solar.IrradianceProfile
        The sun (constant, clear sky, or a series) [-].
    scale : array_like
        Power scale of each design, charging power / plane-of-array irradiance
        (``PowerProfile.scale``) [m^2].
    battery_energy : array_like
        Energy E of each recharge, >= 0 [J].
    flight_time : array_like
        Duration of each of the lead's flights (a hop of D / n at the travel speed) [s]; with
        ``per_hop`` an array whose last axis runs over the n flights (unequal hops) [s].
    hops : array_like
        Number of flights n >= 1 [-].
    start : array_like
        Departure from the base station, seconds since the profile's start [s]; broadcast with
        the design arrays (e.g. shape (starts, 1) against (designs,)) [s].
    horizon : float
        Longest journey searched; a journey not over by then is ``inf`` [s].
    per_hop : bool
        True: ``flight_time[..., k]`` is the (k + 1)-th flight and ``hops`` must equal the length
        of that axis [-].

    Returns
    -------
    numpy.ndarray
        Total journey time TJT = arrival at D - start, broadcast over the inputs; NaN where an input
        is NaN, ``inf`` where the journey does not end within ``horizon`` [s].
    """
    flights = np.asarray(flight_time, dtype=float)
    first = flights[..., 0] if per_hop else flights
    scale, energy, flight, n, t0 = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (scale, battery_energy, first, hops, start)))
    if per_hop:
        flights = np.broadcast_to(flights, flight.shape + flights.shape[-1:])
        if np.any(np.isfinite(n) & (n != flights.shape[-1])):
            raise InputError(f"hops: with per-hop flight times, allowed: {flights.shape[-1]} (their count)")
        flight = np.where(np.all(np.isfinite(flights), axis=-1), flight, np.nan)
    ok = (np.isfinite(scale) & (scale > 0) & np.isfinite(energy) & np.isfinite(flight) & np.isfinite(n)
          & (n >= 1) & np.isfinite(t0))
    if np.any(ok & ((energy < 0) | (t0 < 0) | (flight < 0))):
        raise InputError("battery_energy, flight_time, start: allowed: finite values >= 0")
    shape = ok.shape
    ok, n, t0 = ok.ravel(), n.ravel(), t0.ravel()
    need = (energy / np.where(scale > 0, scale, 1.0)).ravel()  # [J/m^2] of irradiance per recharge
    flight = flight.ravel()
    if per_hop:
        flights = flights.reshape(-1, flights.shape[-1])
    t = np.where(ok, t0, 0.0)
    latest = float(t.max()) + horizon if t.size else horizon
    cumulative, inverse = irradiance.curve(latest)
    # the journeys still under way, by hop count so that those ending at hop k are a prefix: their
    # index, time, hops, need, flight and horizon; cut off as they end
    live = np.flatnonzero(ok)
    live = live[np.argsort(n[live], kind="stable")]
    t_live, n_live, need_live, f_live, end_live = t[live], n[live], need[live], flight[live], t0[live] + horizon
    charged = bool(np.all(need_live > 0))
    k = 0
    while live.size:
        k += 1
        t_live = t_live + (flights[live, k - 1] if per_hop else f_live)
        done = int(np.searchsorted(n_live, k, side="right"))  # n <= k: arrived
        late = ~np.isfinite(t_live)
        if k & (k - 1) == 0:  # k = 1, 2, 4, ...: the journeys that cannot end in time
            late |= _beyond(cumulative, inverse, t_live, n_live - k, need_live, end_live)
        if late.any():
            t_live = np.where(late, np.inf, t_live)
            late[:done] = True
            t[live[late]] = t_live[late]
            keep = ~late
            live, t_live, n_live, need_live, f_live, end_live = (
                x[keep] for x in (live, t_live, n_live, need_live, f_live, end_live))
        elif done:
            t[live[:done]] = t_live[:done]
            live, t_live, n_live, need_live, f_live, end_live = (
                x[done:] for x in (live, t_live, n_live, need_live, f_live, end_live))
        if live.size:
            end = inverse(cumulative(t_live) + need_live)
            end = np.maximum(end, t_live) if charged else np.where(need_live > 0, np.maximum(end, t_live), t_live)
            t_live = np.where(t_live > latest, np.inf, end)
    tjt = (t - np.where(ok, t0, 0.0)).reshape(shape)
    tjt = np.where(tjt > horizon, np.inf, tjt)
    ok = ok.reshape(shape)
    return np.where(ok, tjt, np.nan)


def _beyond(cumulative, inverse, t, recharges, need, end):
    """True where a journey at ``t`` [s] with ``recharges`` [-] of ``need`` [J/m^2] left cannot
    arrive by ``end`` [s] (then set to ``inf``).

    However short its flights, the lead lands at least ``recharges`` times from ``t`` on and
    each recharge gathers ``need`` after the energy H had reached at its start, so it arrives no
    earlier than H^-1(H(t) + recharges x need): past ``end`` its TJT is over the horizon, as the
    full schedule would find.
    """
    late = np.zeros(t.shape, dtype=bool)
    ask = (recharges >= 1) & (need > 0) & np.isfinite(t)
    if ask.any():
        earliest = inverse(cumulative(t[ask]) + recharges[ask] * need[ask])
        # a margin of 1e-9 relative: a journey within rounding of the horizon is scheduled in full
        late[ask] = earliest > end[ask] * (1.0 + 1e-9) + 1e-9
    return late
