"""The files of a sweep: chunk files, designs.parquet, pareto.csv and manifest.json.

Every file is written atomically (:func:`optim.io.atomic_path`): it is whole or absent.

- ``chunks/chunk-NNNNN.parquet`` and ``chunks/front-NNNNN.parquet``: a chunk's designs (the
  checkpoint a resumed run keeps, not an output) and its local fronts, one row group each, tagged in
  the footer with the sweep's hash, the chunk index and the row count, so a resumed run keeps
  exactly the complete chunks of the same sweep (:func:`chunk_rows`);
- ``designs.parquet``: the chunk files' row groups in chunk order, copied, not encoded again
  (:class:`DesignsWriter`);
- ``pareto.csv``: :mod:`optim.sweep.pareto_csv`.

Parquet settings: dictionary encoding only for the columns a kernel names
(:attr:`optim.sweep.kernels.Kernel.dictionary_columns`: ids, names, statuses, and values repeated
across the cells of a chain), where it pays; statistics for scenario_id only; Snappy compression.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from optim.errors import InputError



def chunk_paths(out_dir, index):
    """(designs file, front file) of chunk ``index`` [-]."""
    folder = Path(out_dir) / "chunks"
    return folder / f"chunk-{index:05d}.parquet", folder / f"front-{index:05d}.parquet"


def _parquet_options(schema, dictionary):
    return {"use_dictionary": [n for n in schema.names if n in dictionary], "compression": "snappy",
            "write_statistics": ["scenario_id"] if "scenario_id" in schema.names else False}


def _tags(spec, index, rows):
    return {b"optim_sweep_sha256": spec.sha256.encode(), b"optim_chunk": str(index).encode(),
            b"optim_rows": str(rows).encode()}


def encode_chunk(table, spec, index, dictionary=()):
    """A chunk's table as the bytes of a whole Parquet file: one row group, tagged in the footer
    with the sweep hash, chunk index and rows, encoded as designs.parquet encodes it.

    Parameters
    ----------
    table : pyarrow.Table
        The chunk's designs or front [-].
    spec : Spec
        The sweep [-].
    index : int
        Chunk number [-].
    dictionary : tuple of str
        Columns to dictionary-encode [-].

    Returns
    -------
    pyarrow.Buffer
        The file's bytes [-].
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    sink = pa.BufferOutputStream()
    pq.write_table(table.replace_schema_metadata(_tags(spec, index, table.num_rows)), sink,
                   row_group_size=max(table.num_rows, 1), **_parquet_options(table.schema, dictionary))
    return sink.getvalue()


def write_chunk_file(path, table, spec, index, dictionary=()):
    """Write one chunk file (:func:`encode_chunk` of a pyarrow.Table) atomically; returns its bytes [-]."""
    from optim.io import atomic_path

    data = encode_chunk(table, spec, index, dictionary)
    with atomic_path(path) as tmp, open(tmp, "wb") as sink:
        sink.write(data)
    return data


def _tagged(meta, spec, index, rows):
    kv = meta or {}
    return (kv.get(b"optim_sweep_sha256") == spec.sha256.encode() and kv.get(b"optim_chunk") == str(index).encode()
            and kv.get(b"optim_rows") == str(rows).encode())


def chunk_rows(path, spec, index):
    """Rows of a chunk file when it is complete and of this sweep (footer only), else None [-]."""
    import pyarrow.parquet as pq

    try:
        parquet = pq.ParquetFile(path).metadata
    except Exception:  # noqa: BLE001 - a missing, truncated or foreign file is recomputed
        return None
    return parquet.num_rows if _tagged(parquet.metadata, spec, index, parquet.num_rows) else None


def read_chunk_table(source, spec, index, columns=None):
    """A chunk file's pyarrow.Table when it is complete and of this sweep, else None.

    Parameters
    ----------
    source : str, Path or bytes-like
        The chunk file, or its bytes [-].
    spec : Spec
        The sweep [-].
    index : int
        Chunk number [-].
    columns : list of str, optional
        Read only these [-].
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        file = pq.ParquetFile(source if isinstance(source, (str, Path)) else pa.BufferReader(source))
        if not _tagged(file.schema_arrow.metadata, spec, index, file.metadata.num_rows):
            return None
        table = file.read(columns=columns)
    except Exception:  # noqa: BLE001 - a missing, truncated or foreign file is recomputed
        return None
    return table.replace_schema_metadata(None)


def read_chunk_bytes(path, spec, index, columns):
    """(the bytes of a complete chunk file of this sweep, those of its columns as a pyarrow.Table),
    or None [-]."""
    try:
        data = Path(path).read_bytes()
    except OSError:
        return None
    table = read_chunk_table(data, spec, index, columns)
    return None if table is None else (data, table)


def front_frame(table):
    """A front file's table as the pandas.DataFrame the kernels merge (nullable integers) [-]."""
    import pandas as pd
    import pyarrow as pa

    def mapper(arrow_type):
        return pd.Int64Dtype() if arrow_type == pa.int64() else None

    return table.to_pandas(types_mapper=mapper)


def status_counts(table):
    """Rows of a designs table (pyarrow.Table with a ``status`` column) by status [-]."""
    import pyarrow.compute as pc

    counts = pc.value_counts(table.column("status"))
    return dict(zip(counts.field("values").to_pylist(), counts.field("counts").to_pylist()))


class DesignsWriter:
    """designs.parquet, the chunk files' row groups copied in order (atomic on close).

    Each chunk is encoded once, as its chunk file (:func:`encode_chunk`), and
    :class:`optim.sweep.parquet_splice.Splicer` copies its encoded row group into designs.parquet:
    the same bytes ``pyarrow.parquet.ParquetWriter`` writes from the chunk tables (tested), with
    no chunk decoded or encoded again.

    Parameters
    ----------
    path : Path
        designs.parquet [-].
    schema : pyarrow.Schema
        The kernel's designs schema [-].
    spec : Spec
        The sweep (its hash goes into the footer) [-].
    dictionary : tuple of str
        Columns to dictionary-encode [-].
    """

    def __init__(self, path, schema, spec, dictionary=()):
        import contextlib

        import pyarrow as pa
        import pyarrow.parquet as pq

        from optim.io import atomic_path
        from optim.sweep.parquet_splice import Splicer

        self.schema = schema.with_metadata({b"optim_sweep_sha256": spec.sha256.encode()})
        self.status_counts = {}
        template = pa.BufferOutputStream()
        with pq.ParquetWriter(template, self.schema, **_parquet_options(schema, dictionary)):
            pass
        self._stack = contextlib.ExitStack()
        tmp = self._stack.enter_context(atomic_path(path))
        sink = self._stack.enter_context(open(tmp, "wb"))
        self._splicer = Splicer(sink, template.getvalue().to_pybytes())
        self._stack.callback(self._close)

    def _close(self):
        if not self._failed:
            self._splicer.close()

    def append(self, data, counts, source, layout=None):
        """Append a chunk file's row group.

        Parameters
        ----------
        data : bytes-like
            The chunk file (:func:`encode_chunk` of the kernel's designs table) [-].
        counts : dict
            Its rows by status (:func:`status_counts`), added to :attr:`status_counts` [-].
        source : Path
            The chunk file, named in the error when its row group cannot be copied [-].
        layout : optim.sweep.parquet_splice.Layout, optional
            Its layout, computed where it was written (default: computed here) [-].
        """
        from optim.sweep.parquet_splice import SpliceError

        try:
            self._splicer.append(data, layout)
        except SpliceError as exc:  # e.g. written by a worker with another Parquet writer
            raise InputError(f"{source}: cannot be copied into designs.parquet ({exc}); delete it and run the sweep "
                             "again with --resume") from None
        for value, count in counts.items():
            self.status_counts[value] = self.status_counts.get(value, 0) + count

    _failed = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._failed = exc[0] is not None
        return self._stack.__exit__(*exc)


# ------------------------------------------------------------------------------------------
# the manifest and the output folder
# ------------------------------------------------------------------------------------------
def read_manifest(out_dir):
    """The manifest of a folder (None: none; ``{"sha256": None}``: unreadable) [-]."""
    path = Path(out_dir) / "manifest.json"
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (OSError, ValueError):
        return {"sha256": None}


def write_manifest(out_dir, manifest):
    """Write manifest.json atomically [-]."""
    from optim.io import write_text

    write_text(Path(out_dir) / "manifest.json", json.dumps(manifest, indent=2) + "\n")


class OutDirError(InputError):
    """An output folder that cannot take the sweep.

    Attributes
    ----------
    problem : str
        What is wrong, naming the folder [-].
    remedy : str or None
        A key of :data:`REMEDIES`: what the caller can do about it [-].
    """

    def __init__(self, problem, remedy=None):
        self.problem, self.remedy = problem, remedy
        super().__init__(problem if remedy is None else f"{problem}; {REMEDIES[remedy]}")


#: What to do about an :class:`OutDirError`, in the library's words.
REMEDIES = {"other": "choose another output folder", "other-or-empty": "choose another output folder or empty it",
            "resume-or-other": "resume it (resume=True) or choose another output folder",
            "wait-or-other": "wait for it to finish or choose another output folder"}

#: The lock file of a running sweep, inside its output folder.
LOCK_NAME = ".optim-sweep.lock"


def _holder(path):
    """What a lock file says of its holder: 'pid N on HOST since TIME' (or 'another process') [-]."""
    try:
        info = json.loads(Path(path).read_text(encoding="utf-8"))
        return f"pid {int(info['pid'])} on {info['host']} since {info['since']}"
    except (OSError, ValueError, KeyError, TypeError):
        return "another process"


class SweepLock:
    """An exclusive lock on an output folder, held while a sweep writes into it.

    The lock is an advisory ``fcntl.flock`` on :data:`LOCK_NAME`, which also records the holder
    (pid, host, start time) for the refusal message. The operating system releases it when its
    process ends however it ends, so the file a killed run leaves behind is stale and blocks
    nobody; a clean end removes it.

    Parameters
    ----------
    out_dir : str or Path
        Output folder (created if needed) [-].

    Raises
    ------
    OutDirError
        Another live process holds the folder (the message names it).
    """

    def __init__(self, out_dir):
        self.path = Path(out_dir) / LOCK_NAME
        self._fd = None

    def acquire(self):
        """Take the lock (see the class) [-]."""
        import datetime
        import fcntl
        import socket

        from optim.io import file_mode

        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutDirError(f"{self.path.parent}: cannot write here ({exc.strerror})") from None
        while True:
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, file_mode())
            except OSError as exc:
                raise OutDirError(f"{self.path.parent}: cannot write here ({exc.strerror})") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                raise OutDirError(f"{self.path.parent}: a running sweep holds it ({_holder(self.path)})",
                                  "wait-or-other") from None
            try:  # the file we locked may have been removed by a holder finishing meanwhile
                same = os.path.samestat(os.fstat(fd), os.stat(self.path))
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        since = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat()
        info = json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "since": since}) + "\n"
        os.ftruncate(fd, 0)
        os.write(fd, info.encode())
        self._fd = fd
        return self

    def release(self):
        """Remove the lock file and release the lock [-]."""
        if self._fd is None:
            return
        try:
            self.path.unlink(missing_ok=True)
        finally:
            os.close(self._fd)
            self._fd = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()


def holder_of(out_dir):
    """'pid N on HOST since TIME' when a live process holds ``out_dir``'s lock, else None [-]."""
    import fcntl

    path = Path(out_dir) / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return None
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except OSError:
        return _holder(path)
    finally:
        os.close(fd)
    return None


def check_out_dir(spec, out_dir, resume=False, locked=False):
    """Refuse an output folder that cannot take this sweep.

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    out_dir : str or Path
        Output folder [-].
    resume : bool
        Continue an interrupted (or re-check a complete) run of the same sweep [-].
    locked : bool
        The caller holds the folder's :class:`SweepLock` (skip that check) [-].

    Raises
    ------
    OutDirError
        The folder is a file, a running sweep holds it (:class:`SweepLock`), it is not empty and
        holds no sweep, holds a different sweep, or holds this sweep and ``resume`` is False.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise OutDirError(f"{out}: exists and is not a folder")
    if not out.exists():
        return
    holder = None if locked else holder_of(out)
    if holder is not None:
        raise OutDirError(f"{out}: a running sweep holds it ({holder})", "wait-or-other")
    if not any(p.name != LOCK_NAME for p in out.iterdir()):  # a stale lock alone is an empty folder
        return
    manifest = read_manifest(out)
    if manifest is None:
        raise OutDirError(f"{out}: not empty and holds no sweep (no manifest.json)", "other")
    if manifest.get("sha256") != spec.sha256:
        raise OutDirError(f"{out}: holds a different sweep (spec sha256 {str(manifest.get('sha256'))[:12]}, this spec "
                          f"{spec.sha256[:12]})", "other-or-empty")
    if not resume:
        state = "a complete run" if manifest.get("status") == "complete" else "an interrupted run"
        raise OutDirError(f"{out}: already holds {state} of this sweep", "resume-or-other")
