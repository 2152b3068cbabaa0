"""Progress of a sweep: what :func:`optim.sweep.run_sweep` reports, and to whom.

The library never prints unless asked. ``run_sweep(progress=...)`` takes

- ``None`` or ``False``: silent (the default);
- a callable: called with a :class:`Progress` after every chunk and once more at the end
  (``final=True``);
- ``True``: :class:`Lines` on stderr (a line every few seconds and a summary line).

The command line picks a terminal bar when stderr is a terminal and :class:`Lines` otherwise.
:class:`Lines`, :func:`reporter` and the rate and time-left arithmetic are :mod:`optim.progress`'s,
shared with the design search's progress (:mod:`optim.design.progress`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from optim import progress as _shared
from optim.progress import Lines, reporter  # noqa: F401  (re-exported: the sweep's names)


@dataclass(frozen=True)
class Progress:
    """A snapshot of a running sweep.

    Attributes
    ----------
    chunks_done : int
        Chunks complete, kept ones included [-].
    chunks_total : int
        Chunks of the sweep [-].
    chunks_kept : int
        Chunks kept from an earlier run [-].
    designs : int
        Design rows of the complete chunks [-].
    designs_computed : int
        Design rows computed by this run [-].
    elapsed_s : float
        Time since the run started [s].
    final : bool
        The sweep is complete (every file written) [-].
    """

    chunks_done: int
    chunks_total: int
    chunks_kept: int
    designs: int
    designs_computed: int
    elapsed_s: float
    final: bool = False

    @property
    def designs_per_s(self):
        """Designs computed per second of this run [1/s] (NaN before the first) [-]."""
        return _shared.rate(self.designs_computed, self.elapsed_s)

    @property
    def time_left_s(self):
        """Estimated time to the last chunk, from this run's chunk rate [s] (NaN: unknown) [-]."""
        return _shared.time_left(self.chunks_done - self.chunks_kept, self.chunks_total - self.chunks_kept,
                                 self.elapsed_s)

    def describe(self):
        """One line of text for this snapshot (no line end) [-]."""
        return describe(self)


def describe(p):
    """One line of text for a :class:`Progress` (no line end) [-]."""
    if p.final:
        return (f"sweep: {p.chunks_total} chunks ({p.chunks_kept} kept from an earlier run), {p.designs} designs, "
                f"{p.elapsed_s:.1f} s")
    tail = _shared.rate_and_left(p.designs_per_s, p.time_left_s, "designs")
    return f"sweep: {p.chunks_done}/{p.chunks_total} chunks, {p.designs} designs{tail}"


class Meter:
    """Count chunks and designs and hand snapshots to a reporter.

    Parameters
    ----------
    total : int
        Chunks of the sweep [-].
    progress : None, bool or callable
        See :func:`reporter` [-].
    """

    def __init__(self, total, progress):
        self.report = reporter(progress)
        self.total, self.kept, self.done, self.designs, self.computed = total, 0, 0, 0, 0
        self.start = time.perf_counter()

    def keep(self, rows):
        """A chunk kept from an earlier run, with ``rows`` designs [-]."""
        self.kept += 1
        self.done += 1
        self.designs += rows

    def step(self, rows):
        """A chunk computed by this run, with ``rows`` designs [-]."""
        self.done += 1
        self.designs += rows
        self.computed += rows
        self._send(False)

    def close(self):
        """The sweep is complete [-]."""
        self._send(True)

    def _send(self, final):
        if self.report is not None:
            self.report(Progress(self.done, self.total, self.kept, self.designs, self.computed,
                                 time.perf_counter() - self.start, final))
