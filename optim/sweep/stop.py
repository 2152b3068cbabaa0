"""Stopping a sweep cleanly: SIGINT (Ctrl-C) and SIGTERM end it between two file writes.

While :func:`optim.sweep.run_sweep` runs in the main thread, :func:`stop_on_signals` turns the
first SIGINT or SIGTERM into :class:`Interrupted` (a ``KeyboardInterrupt``) and ignores any
further one until the sweep has unwound: the atomic writers remove their temporary files, the
chunks already on disk stay (a resumed run keeps them), the manifest says ``interrupted``. The
previous handlers are restored on the way out.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

#: Signals that stop a sweep cleanly.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """A sweep stopped by a signal (or Ctrl-C), with what it left on disk.

    Attributes
    ----------
    signum : int
        The signal (``signal.SIGINT`` for a plain KeyboardInterrupt) [-].
    chunks_done : int or None
        Chunks complete on disk, kept ones included (None: unknown) [-].
    chunks_total : int or None
        Chunks of the sweep [-].
    """

    def __init__(self, signum=signal.SIGINT, chunks_done=None, chunks_total=None):
        self.signum, self.chunks_done, self.chunks_total = int(signum), chunks_done, chunks_total
        super().__init__(self.describe())

    @property
    def signal_name(self):
        """SIGINT, SIGTERM, ... [-]."""
        try:
            return signal.Signals(self.signum).name
        except ValueError:
            return f"signal {self.signum}"

    @property
    def exit_code(self):
        """The shell's code for death by this signal, 128 + signum [-]."""
        return 128 + self.signum

    def describe(self):
        """'stopped by SIGINT after 3 of 10 chunks' [-]."""
        done = "" if self.chunks_done is None else f" after {self.chunks_done} of {self.chunks_total} chunks"
        return f"stopped by {self.signal_name}{done}"


@contextmanager
def stop_on_signals():
    """Within the block, the first SIGINT/SIGTERM raises :class:`Interrupted`; later ones wait.

    Outside the main thread (where Python cannot set handlers) the block runs unchanged.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    fired = []

    def handler(signum, frame):
        if not fired:
            fired.append(signum)
            raise Interrupted(signum)

    previous = {}
    try:
        for signum in STOP_SIGNALS:
            previous[signum] = signal.signal(signum, handler)
        yield
    finally:
        for signum, old in previous.items():
            signal.signal(signum, old)
