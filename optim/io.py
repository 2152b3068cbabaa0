"""Atomic output: a file is either written whole or not at all.

Files get the mode any program would give them, ``0o666`` less the process umask (a temporary
file from :func:`tempfile.mkstemp` is private, ``0o600``, until it is renamed into place).
"""

from __future__ import annotations

import os
import sys
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path

from optim.errors import InputError


_UMASK_LOCK = threading.Lock()


def umask():
    """The process umask [-] (on Linux read from /proc, without changing it)."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    with _UMASK_LOCK:  # elsewhere: set and restore it
        value = os.umask(0o022)
        os.umask(value)
    return value


def file_mode():
    """Mode of a new file: ``0o666`` less the umask [-]."""
    return 0o666 & ~umask()


def check_output_file(path, parameter):
    """Refuse an output file a user named whose folder does not exist: the rule of every such option.

    A file the user names (``optim report --output``, ``optim simulate --gantt``) is written into a
    folder that exists; a missing one is refused, never made, so that a typo in a folder name is one
    line instead of a new folder tree. An output *folder* (``optim sweep --out``, ``optim study
    --out``) is made with its parents, as those options say. Call this before any long work.

    Parameters
    ----------
    path : str or Path
        The file to write [-].
    parameter : str
        The API keyword that names it (the command line shows its flag) [-].

    Raises
    ------
    InputError
        ``<path>: folder <folder> does not exist; ...`` or ``<path>: <folder> is a file, not a folder`` [-].
    """
    folder = Path(path).parent
    if folder.is_dir():
        return
    reason = (f"{folder} is a file, not a folder" if folder.exists() else
              f"folder {folder} does not exist; create it first (no folder is made for you)")
    raise InputError(reason, parameter=parameter, value=str(path))


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success.

    The folders of ``path`` are made if missing: the layouts the toolkit owns (a sweep's
    ``chunks/``) rely on it. A file a user names is checked first by :func:`check_output_file`.

    Parameters
    ----------
    path : str or Path
        Final destination [-].
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        try:
            os.fchmod(fd, file_mode())
        finally:
            os.close(fd)
    except OSError as exc:
        raise InputError(f"{path}: cannot write here ({exc.strerror})") from None
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        _unlink(tmp)
        raise InputError(f"{path}: cannot write ({exc.strerror})") from None
    except BaseException:
        _unlink(tmp)
        raise


def _unlink(tmp):
    try:
        os.unlink(tmp)
    except OSError:
        pass


def write_text(path, text):
    """Write ``text`` to ``path`` atomically [-]."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def write_csv(path, frame, **kwargs):
    """Write a DataFrame as CSV atomically."""
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False, **kwargs)


#: File formats :func:`save_figure` writes (matplotlib's Agg, PDF, PS and SVG back ends), by suffix [-].
FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp", "gif")


def save_figure(path, figure, **kwargs):
    """Save a matplotlib figure atomically (format from the final suffix), then close it.

    The figure is closed even when the write fails, so a failed plot leaves no open figure. A
    figure made without pyplot (no figure manager, e.g. :func:`optim.fast_agg.new_figure`) has
    nothing to close: pyplot is not imported for it.
    """
    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            figure.savefig(tmp, format=path.suffix.lstrip(".") or "png", **kwargs)
    finally:
        pyplot = sys.modules.get("matplotlib.pyplot")  # only pyplot's own figures can be open
        if pyplot is not None:
            pyplot.close(figure)
