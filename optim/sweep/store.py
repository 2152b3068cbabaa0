"""The files of a sweep: chunk files, designs.parquet, pareto.csv and manifest.json.

Every file is written atomically (:func:`optim.io.atomic_path`): it is whole or absent.

- ``chunks/chunk-NNNNN.parquet`` and ``chunks/front-NNNNN.parquet``: a chunk's designs (the
  checkpoint a resumed run keeps, not an output) and its local fronts, one row group each, tagged in
  the footer with the sweep's hash, the chunk index and the row count, so a resumed run keeps
  exactly the complete chunks of the same sweep (:func:`chunk_rows`);
- ``designs.parquet``: the chunk files' row groups in chunk order, copied, not encoded again
  (:class:`DesignsWriter`);
- ``pareto.csv``: one row per exact tie (:func:`collapse_ties`, :data:`TIE_COLUMNS`), written
  column by column (:func:`csv_lines`): floats as :data:`FLOAT_FORMAT`,
  missing values empty, text quoted only where it holds a comma, a quote or a line break, ``\\n``
  line ends. Its bytes are the same whatever the engine, the worker count or the resumed chunks.

Parquet settings: dictionary encoding only for the columns a kernel names
(:attr:`optim.sweep.kernels.Kernel.dictionary_columns`: ids, names, statuses, and values repeated
across the cells of a chain), where it pays; statistics for scenario_id only; Snappy compression.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

from optim.errors import InputError

#: Float format of pareto.csv [-].
FLOAT_FORMAT = "%.10g"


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


def chunk_rows(source, spec, index):
    """Rows of a chunk file (path or bytes) when it is complete and of this sweep (footer only), else None [-]."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        parquet = pq.ParquetFile(source if isinstance(source, (str, Path)) else pa.BufferReader(source)).metadata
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

    def append(self, data, counts, source):
        """Append a chunk file's row group.

        Parameters
        ----------
        data : bytes-like
            The chunk file (:func:`encode_chunk` of the kernel's designs table) [-].
        counts : dict
            Its rows by status (:func:`status_counts`), added to :attr:`status_counts` [-].
        source : Path
            The chunk file, named in the error when its row group cannot be copied [-].
        """
        from optim.sweep.parquet_splice import SpliceError

        try:
            self._splicer.append(data)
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
# pareto.csv
# ------------------------------------------------------------------------------------------
def _quoted(values):
    """Text cells (pyarrow string array, no nulls) quoted as the csv module's QUOTE_MINIMAL does [-]."""
    import pyarrow as pa
    import pyarrow.compute as pc

    special = pc.match_substring_regex(values, '[,"\r\n]')
    if not pc.any(special).as_py():
        return values
    quoted = ['"' + v.replace('"', '""') + '"' if q else v
              for v, q in zip(values.to_pylist(), special.to_pylist())]  # rare: only text with a comma etc.
    return pa.array(quoted, type=pa.string())


def _cells(column):
    """One column of a front (pandas.Series) as CSV cells (pyarrow string array, missing: empty) [-]."""
    import numpy as np
    import pandas as pd
    import pyarrow as pa
    import pyarrow.compute as pc

    dtype = column.dtype
    if pd.api.types.is_bool_dtype(dtype):
        return pc.if_else(pa.array(column.to_numpy(dtype=bool, na_value=False)), "True", "False")
    if pd.api.types.is_integer_dtype(dtype):
        return pc.fill_null(pa.array(column, type=pa.int64(), from_pandas=True).cast(pa.string()), "")
    if pd.api.types.is_float_dtype(dtype):
        values = column.to_numpy(dtype="float64", na_value=np.nan)
        unique, where = np.unique(values, return_inverse=True)  # each distinct value formatted once
        text = pa.array(["" if v != v else FLOAT_FORMAT % v for v in unique.tolist()], type=pa.string())
        return text.take(pa.array(where.reshape(-1)))
    return _quoted(pc.fill_null(pa.array(column, type=pa.string(), from_pandas=True), ""))


def csv_header(columns):
    """The header line of a CSV file with these column names [-]."""
    import pyarrow as pa

    return ",".join(_quoted(pa.array([str(c) for c in columns], type=pa.string())).to_pylist()) + "\n"


def csv_lines(frame, header):
    """A front as CSV text: the same bytes as ``DataFrame.to_csv(index=False, float_format=
    FLOAT_FORMAT, lineterminator="\\n")`` for the column types a front has, built column-wise.

    Parameters
    ----------
    frame : pandas.DataFrame
        Front rows [-].
    header : bool
        Start with the header line [-].

    Returns
    -------
    str
        Lines, each ended by ``\\n`` [-].
    """
    import pyarrow as pa
    import pyarrow.compute as pc

    head = csv_header(frame.columns) if header else ""
    if len(frame) == 0:
        return head
    lines = pc.binary_join_element_wise(*(_cells(frame[name]) for name in frame.columns), ",")
    if isinstance(lines, pa.ChunkedArray):  # a column of concatenated frames
        lines = lines.combine_chunks()
    text = pc.binary_join(pa.ListArray.from_arrays(pa.array([0, len(lines)], type=pa.int32()), lines), "\n")
    return head + text[0].as_py() + "\n"


#: Columns pareto.csv adds to a kernel's front columns: how exact ties were collapsed.
TIE_COLUMNS = {
    "ties": "[-] designs of this scenario with exactly these objective values (this row stands for all of them)",
    "tied_design_ids": "[-] the other ones' design_id, space-separated, in front order ('' when ties = 1); "
                       "their rows are in designs.parquet",
}


def collapse_ties(front, objectives):
    """One row per exact tie: front rows of one scenario with equal objective values.

    The rows are sorted by scenario_id, then the objectives (as every kernel sorts its fronts),
    so ties are neighbours; the first of each run stays and gets :data:`TIE_COLUMNS`. The result
    depends only on the rows, never on how the scenarios were chunked.

    Parameters
    ----------
    front : pandas.DataFrame
        Sorted rows of one front (scenario_id, design_id and the objective columns) [-].
    objectives : iterable of str
        The front's objective columns [-].

    Returns
    -------
    pandas.DataFrame
        The first row of each tie, with ``ties`` and ``tied_design_ids`` appended [-].
    """
    import numpy as np
    import pandas as pd
    import pyarrow as pa
    import pyarrow.compute as pc

    n = len(front)
    start = np.ones(n, dtype=bool)
    if n > 1:
        same = front["scenario_id"].to_numpy()[1:] == front["scenario_id"].to_numpy()[:-1]
        for name in objectives:
            values = front[name].to_numpy(dtype="float64", na_value=np.nan)
            same &= values[1:] == values[:-1]  # NaN never ties
        start[1:] = ~same
    firsts = np.flatnonzero(start)
    counts = np.diff(np.append(firsts, n))
    kept = front.iloc[firsts].reset_index(drop=True)
    tied = np.full(len(firsts), "", dtype=object)
    many = np.flatnonzero(counts > 1)
    if len(many):
        ids = pa.array(front["design_id"].to_numpy(dtype=object), type=pa.string())
        rows = np.concatenate([np.arange(firsts[k] + 1, firsts[k] + counts[k]) for k in many])
        offsets = np.concatenate([[0], np.cumsum(counts[many] - 1)]).astype(np.int64)
        lists = pa.LargeListArray.from_arrays(pa.array(offsets), ids.take(pa.array(rows)))
        tied[many] = pc.binary_join(lists, " ").to_numpy(zero_copy_only=False)
    kept["ties"] = counts.astype("int64")
    kept["tied_design_ids"] = pd.array(tied, dtype="str")
    return kept


class ParetoWriter:
    """pareto.csv, grouped by front: each front's rows go to their own part file, joined on close.

    Chunks split the scenarios cleanly, so appending each chunk's merged front in chunk order
    gives the rows sorted by front then scenario, as the merge of all fronts sorts them. Exact
    ties are collapsed on the way (:func:`collapse_ties`), per scenario, so the bytes do not
    depend on the chunking either.

    Parameters
    ----------
    path : Path
        pareto.csv [-].
    fronts : dict
        Front name -> objectives, in file order [-].
    columns : list of str
        The kernel's front columns (:data:`TIE_COLUMNS` follow them) [-].
    """

    def __init__(self, path, fronts, columns):
        import contextlib

        from optim.io import atomic_path

        self.fronts = dict(fronts)
        self.path, self.front_names = Path(path), tuple(self.fronts)
        self.columns = list(columns) + list(TIE_COLUMNS)
        self.rows = {name: 0 for name in self.front_names}
        self._held, self._held_rows = [], 0
        self._stack = contextlib.ExitStack()
        self._final = self._stack.enter_context(atomic_path(self.path))
        self._parts = {}
        for name in self.front_names[1:]:  # the first front goes straight into the file
            part = self.path.with_name(f".{self.path.name}.{name}.part.tmp")  # removed on close, kept by no run
            self._stack.callback(part.unlink, missing_ok=True)
            self._parts[name] = self._stack.enter_context(open(part, "w", encoding="utf-8", newline=""))
        self._handle = self._stack.enter_context(open(self._final, "w", encoding="utf-8", newline=""))
        self._handle.write(csv_header(self.columns))

    #: Front rows held before they are formatted and written, in one pass for many chunks [-].
    BATCH_ROWS = 50_000

    def write(self, front):
        """Append sorted, merged front rows (pandas.DataFrame with a ``front`` column), written in
        batches of about :attr:`BATCH_ROWS` rows and the rest on close [-]."""
        if len(front):
            self._held.append(front)
            self._held_rows += len(front)
        if self._held_rows >= self.BATCH_ROWS:
            self._flush()

    def _flush(self):
        import pandas as pd

        if not self._held:
            return
        front = self._held[0] if len(self._held) == 1 else pd.concat(self._held, ignore_index=True)
        self._held, self._held_rows = [], 0
        for name in self.front_names:
            part = front[front["front"] == name] if len(self.front_names) > 1 else front
            if len(part):
                part = collapse_ties(part, self.fronts[name])
                (self._parts.get(name) or self._handle).write(csv_lines(part, header=False))
                self.rows[name] += len(part)

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if kind is None:
            try:
                self._flush()
            except BaseException as exc:  # a write error of the last batch: the file is not kept
                self._stack.__exit__(type(exc), exc, exc.__traceback__)
                raise
            for name in self.front_names[1:]:
                handle = self._parts[name]
                handle.flush()
                with open(handle.name, encoding="utf-8", newline="") as source:
                    shutil.copyfileobj(source, self._handle, 1 << 20)
        return self._stack.__exit__(kind, value, tb)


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
