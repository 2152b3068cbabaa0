"""Progress of a sweep: what :func:`optim.sweep.run_sweep` reports, and to whom.

The library never prints unless asked. ``run_sweep(progress=...)`` takes

- ``None`` or ``False``: silent (the default);
- a callable: called with a :class:`Progress` after every chunk and once more at the end
  (``final=True``);
- ``True``: :class:`Lines` on stderr (a line every few seconds and a summary line).

The command line picks a terminal bar when stderr is a terminal and :class:`Lines` otherwise.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass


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
        return self.designs_computed / self.elapsed_s if self.elapsed_s > 0 and self.designs_computed else float("nan")

    @property
    def time_left_s(self):
        """Estimated time to the last chunk, from this run's chunk rate [s] (NaN: unknown) [-]."""
        computed = self.chunks_done - self.chunks_kept
        if computed <= 0 or self.elapsed_s <= 0:
            return float("nan")
        return (self.chunks_total - self.chunks_done) * self.elapsed_s / computed


def describe(p):
    """One line of text for a :class:`Progress` (no line end) [-]."""
    if p.final:
        return (f"sweep: {p.chunks_total} chunks ({p.chunks_kept} kept from an earlier run), {p.designs} designs, "
                f"{p.elapsed_s:.1f} s")
    rate = "" if p.designs_per_s != p.designs_per_s else f", {p.designs_per_s:,.0f} designs/s"
    left = "" if p.time_left_s != p.time_left_s else f", {p.time_left_s:.0f} s left"
    return f"sweep: {p.chunks_done}/{p.chunks_total} chunks, {p.designs} designs{rate}{left}"


class Lines:
    """Report progress as a line every ``every_s`` seconds and a summary line at the end.

    Parameters
    ----------
    stream : file, optional
        Where to write (default: stderr) [-].
    every_s : float
        Least time between two progress lines [s].
    """

    def __init__(self, stream=None, every_s=5.0):
        self.stream, self.every_s = stream, every_s
        self._last = time.perf_counter()

    def __call__(self, p):
        stream = self.stream or sys.stderr
        now = time.perf_counter()
        if p.final or now - self._last >= self.every_s:
            self._last = now
            stream.write(describe(p) + "\n")
            stream.flush()


def reporter(progress):
    """The callable behind a ``progress`` argument (None: silent) [-]."""
    if progress is None or progress is False:
        return None
    if progress is True:
        return Lines()
    if not callable(progress):
        from optim.errors import InputError

        raise InputError(f"progress: got {progress!r}; allowed: None, False, True or a callable")
    return progress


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
