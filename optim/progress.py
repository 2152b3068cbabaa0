"""Progress of long work, the pieces a sweep's and a design search's progress share.

Both :func:`optim.sweep.run_sweep` and the design search (:mod:`optim.design.progress`) take a
``progress`` argument:

- ``None`` or ``False``: silent (the default);
- a callable: called with a snapshot (an :class:`optim.sweep.progress.Progress` or an
  :class:`optim.design.progress.DesignProgress`) as the work goes, and once more at the end
  (``final=True``);
- ``True``: :class:`Lines` on stderr (a line every few seconds and a summary line).

A snapshot has ``final`` and a ``describe()`` method giving its line of text; :func:`rate` and
:func:`time_left` are the arithmetic behind the "per second" and "s left" of those lines. Only the
standard library is imported (the command line's start-up stays light).
"""

from __future__ import annotations

import sys
import time
from collections import deque

NAN = float("nan")


def rate(count, elapsed_s):
    """``count`` per second of ``elapsed_s`` [1/s]; NaN before anything is counted or timed.

    Parameters
    ----------
    count : float
        Work done (designs, design-starts) [-].
    elapsed_s : float
        Time it took [s].

    Returns
    -------
    float
        Rate [1/s].
    """
    return count / elapsed_s if elapsed_s > 0 and count else NAN


def time_left(done, total, elapsed_s):
    """Time to finish ``total`` at the rate ``done`` took ``elapsed_s`` [s]; NaN when unknown.

    Parameters
    ----------
    done : float
        Work done by this run [-].
    total : float
        Work this run has to do, ``done`` included [-].
    elapsed_s : float
        Time ``done`` took [s].

    Returns
    -------
    float
        Estimated time left [s].
    """
    if done <= 0 or elapsed_s <= 0:
        return NAN
    return max(total - done, 0) * elapsed_s / done


class RecentRate:
    """The rate of the last ``window_s`` seconds of a running count, so a time left follows work
    whose speed changes (a design search's stages differ several-fold).

    Parameters
    ----------
    window_s : float
        Time the rate looks back, at least [s].
    start : float, optional
        :func:`time.perf_counter` at which the count was 0 (default: now) [s].
    """

    def __init__(self, window_s=6.0, start=None):
        self.window_s = window_s
        self.marks = deque([(time.perf_counter() if start is None else start, 0)])

    def add(self, now, count):
        """The running ``count`` at ``now`` (:func:`time.perf_counter`) [s]; returns the rate over
        the window, the oldest mark at least ``window_s`` back where there is one [1/s]."""
        marks = self.marks
        marks.append((now, count))
        while len(marks) > 2 and now - marks[1][0] >= self.window_s:
            marks.popleft()
        then, before = marks[0]
        return rate(count - before, now - then)


def rate_and_left(per_s, left_s, unit):
    """The ``, 250 designs/s, 12 s left`` of a progress line; a NaN part is left out [-].

    Parameters
    ----------
    per_s : float
        Rate (NaN: unknown) [1/s].
    left_s : float
        Time left (NaN: unknown) [s].
    unit : str
        What the rate counts, e.g. ``designs`` [-].

    Returns
    -------
    str
        The text, empty when both are unknown [-].
    """
    rate_text = "" if per_s != per_s else f", {per_s:,.0f} {unit}/s"
    return rate_text + ("" if left_s != left_s else f", {left_s:.0f} s left")


def reporter(progress):
    """The callable behind a ``progress`` argument (None: silent).

    Parameters
    ----------
    progress : None, bool or callable
        None or False: silent; True: :class:`Lines` on stderr; a callable: itself [-].

    Returns
    -------
    callable or None
        What to call with each snapshot [-].
    """
    if progress is None or progress is False:
        return None
    if progress is True:
        return Lines()
    if not callable(progress):
        from optim.errors import InputError

        raise InputError(f"got {progress!r}; allowed: None, False, True or a callable", parameter="progress")
    return progress


class Lines:
    """Report progress as a line every ``every_s`` seconds and a summary line at the end.

    Parameters
    ----------
    stream : file, optional
        Where to write (default: stderr) [-].
    every_s : float
        Least time between two lines, and from the start to the first [s].
    quiet_if_short : bool
        Write the summary line only after a progress line, so work that ends within ``every_s``
        writes nothing at all [-].
    """

    def __init__(self, stream=None, every_s=5.0, quiet_if_short=False):
        self.stream, self.every_s, self.quiet_if_short = stream, every_s, quiet_if_short
        self.lines = 0
        self._last = time.perf_counter()

    def __call__(self, p):
        now = time.perf_counter()
        if p.final and self.quiet_if_short and not self.lines:
            return
        if p.final or now - self._last >= self.every_s:
            self._last = now
            self.lines += 1
            stream = self.stream or sys.stderr
            stream.write(p.describe() + "\n")
            stream.flush()
