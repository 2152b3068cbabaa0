"""pareto.csv: the sweep's fronts as CSV, one row per exact tie, built column by column.

One row per exact tie (:func:`collapse_ties`, :data:`TIE_COLUMNS`), written column by column
(:func:`csv_lines`): floats as :data:`FLOAT_FORMAT`, missing values empty, text quoted only where
it holds a comma, a quote or a line break, ``\\n`` line ends. :class:`ParetoWriter` writes the
fronts in batches, each front's rows in their own part, atomically. The bytes are the same
whatever the engine, the worker count, the batches or the resumed chunks.
"""

from __future__ import annotations

import shutil
from pathlib import Path

#: Float format of pareto.csv [-].
FLOAT_FORMAT = "%.10g"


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


def column_types():
    """Type of each column pareto.csv may hold, as designs.parquet types it: int64 | float64 | string | bool [-].

    pareto.csv is text; a reader that guesses types from the values makes a column empty in every row
    text (or float), integral floats integers, and an empty front all text. ``front`` and
    :data:`TIE_COLUMNS` are added to the search kernel's columns (the chain kernel's are a subset).
    """
    from optim.sweep.kernels import _schema

    kinds = {"int64": "int64", "int32": "int64", "double": "float64", "string": "string", "bool": "bool"}
    types = {f.name: kinds.get(str(f.type), "string") for f in _schema()}
    return {"front": "string", **types, "ties": "int64", "tied_design_ids": "string"}


def read_pareto(path):
    """pareto.csv as a DataFrame with the dtypes of designs.parquet (text: '' where empty, as there) [-].

    Parameters
    ----------
    path : str or Path
        A sweep's pareto.csv [-].

    Returns
    -------
    pandas.DataFrame
        Its rows; a column the sweep does not name keeps pandas' guess [-].
    """
    import pandas as pd

    header = list(pd.read_csv(path, nrows=0).columns)
    known = column_types()
    pandas_types = {"int64": "int64", "float64": "float64", "string": "str", "bool": "bool"}
    dtype = {c: pandas_types[known[c]] for c in header if c in known}
    missing = {c: [""] for c in header if dtype.get(c) != "str"}
    frame = pd.read_csv(path, dtype=dtype, keep_default_na=False, na_values=missing)
    return frame
