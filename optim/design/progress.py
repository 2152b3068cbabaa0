"""Progress of a design search under a real sun: design-starts done, their rate, the time left.

With a start window the long part of :func:`optim.design.search.evaluate` is the journeys of
every design for every start (:class:`optim.design.node_energy.SunTJT`, in blocks of
:data:`optim.design.robust.BLOCK_DESIGN_STARTS` design-starts). A :class:`Meter` counts them and
hands a :class:`DesignProgress` to a callable after every block, and a final one at the end;
its time left is at the rate of the last :data:`RECENT_S` seconds.
The work is not known in full beforehand, so ``total`` is what is planned so far; each stage adds
its own when it begins:

``hop bound``
    the journeys of every row at its smallest hop count, which bound the hop counts of rows
    without a limit (:func:`optim.design.search_batch.solve`);
``journeys``
    the journeys of every design at its battery;
``max-tjt battery``
    the bisection that lowers a late battery to meet ``max_tjt`` (energy objective): it is planned
    with the steps its brackets need (:func:`optim.design.node_energy.bisect_steps`), and the
    total is corrected if it takes other;
``explaining``
    the searches with one limit removed, when no design is feasible
    (:func:`optim.design.explain.explain_infeasible`).

Nothing here prints: the command line passes a printer (:class:`optim.progress.Lines`). A meter
changes no result: it only counts.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass

from optim import progress as _shared

#: The stages of a design search's progress (see the module documentation) [-].
STAGES = ("hop bound", "journeys", "max-tjt battery", "explaining")
#: The rate of a snapshot's time left looks back this far: the stages' speeds differ several-fold [s].
RECENT_S = 6.0


@dataclass(frozen=True)
class DesignProgress:
    """A snapshot of a running design search.

    Attributes
    ----------
    done : int
        Design-starts (one design's journey from one start) evaluated [-].
    total : int
        Design-starts planned so far, ``done`` included [-].
    elapsed_s : float
        Time since the search started [s].
    stage : str
        What is being evaluated, one of :data:`STAGES` [-].
    final : bool
        The search is complete [-].
    recent_per_s : float
        Design-starts per second over the last :data:`RECENT_S` seconds (NaN: unknown) [1/s].
    """

    done: int
    total: int
    elapsed_s: float
    stage: str = "journeys"
    final: bool = False
    recent_per_s: float = float("nan")

    @property
    def design_starts_per_s(self):
        """Design-starts per second of the whole search [1/s] (NaN before the first) [-]."""
        return _shared.rate(self.done, self.elapsed_s)

    @property
    def time_left_s(self):
        """Estimated time to evaluate the design-starts planned so far, at the recent rate (else the
        whole search's) [s] (NaN: unknown) [-]."""
        if self.recent_per_s > 0:
            return max(self.total - self.done, 0) / self.recent_per_s
        return _shared.time_left(self.done, self.total, self.elapsed_s)

    def describe(self):
        """One line of text for this snapshot (no line end): the recent rate while running, the
        whole search's at the end [-]."""
        if self.final:
            per_s = _shared.rate_and_left(self.design_starts_per_s, float("nan"), "design-starts")
            return f"design: {self.done:,} design-starts in {self.elapsed_s:.1f} s{per_s}"
        per_s = self.recent_per_s if self.recent_per_s > 0 else self.design_starts_per_s
        tail = _shared.rate_and_left(per_s, self.time_left_s, "design-starts")
        return f"design: {self.done:,}/{self.total:,} design-starts ({self.stage}){tail}"


class Meter:
    """Count a design search's design-starts and hand snapshots to a reporter.

    Parameters
    ----------
    progress : None, bool or callable
        None or False: count only; a callable: called with a :class:`DesignProgress` after every
        block of journeys and once at :meth:`close`; True: :class:`optim.progress.Lines` [-].
    """

    def __init__(self, progress=None):
        self.report = _shared.reporter(progress)
        self.done = self.total = self.budget = 0
        self.stage = "journeys"
        self.closed = False
        self.start = time.perf_counter()
        self.recent = _shared.RecentRate(RECENT_S, self.start)
        self.recent_per_s = float("nan")

    def plan(self, count):
        """``count`` design-starts about to be evaluated; drawn from a planned stage's budget first [-]."""
        spent = min(count, self.budget)
        self.budget -= spent
        self.total += count - spent

    def step(self, count):
        """``count`` planned design-starts evaluated [-]."""
        self.done += count
        if self.report is not None:
            self.recent_per_s = self.recent.add(time.perf_counter(), self.done)
        self._send(False)

    def close(self):
        """The search is complete: the final snapshot (once) [-]."""
        if not self.closed:
            self.closed = True
            self.total = self.done
            self._send(True)

    def _send(self, final):
        if self.report is not None:
            self.report(DesignProgress(self.done, self.total, time.perf_counter() - self.start, self.stage, final,
                                       self.recent_per_s))


@contextmanager
def stage(meter, name, planned=0):
    """Label the design-starts evaluated inside the block ``name``; a no-op without a meter.

    Parameters
    ----------
    meter : Meter or None
        The search's meter [-].
    name : str
        One of :data:`STAGES` [-].
    planned : int
        Design-starts the stage is expected to take, added to the total at once; what it takes
        is drawn from them, and what it leaves is taken off the total at its end [-].
    """
    if meter is None:
        yield
        return
    before, meter.stage = meter.stage, name
    meter.total += planned
    meter.budget += planned
    try:
        yield
    finally:
        meter.total -= meter.budget
        meter.budget = 0
        meter.stage = before


def meter_for(progress):
    """(meter, owned) for a ``progress`` argument of the design search.

    Parameters
    ----------
    progress : None, bool, callable or Meter
        None or False: no meter; a :class:`Meter`: itself, shared with other work (its owner
        closes it); else a new :class:`Meter` of it, owned by the caller, who closes it [-].

    Returns
    -------
    tuple
        (Meter or None, whether the caller owns it) [-].
    """
    if progress is None or progress is False:
        return None, False
    if isinstance(progress, Meter):
        return progress, False
    return Meter(progress), True
