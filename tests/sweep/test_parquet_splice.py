"""optim.sweep.parquet_splice: footers read and written back byte for byte, and spliced files
byte-identical to pyarrow's own ParquetWriter (the independent reference)."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from optim import sweep
from optim.sweep import parquet_splice, store

OPTIONS = {"use_dictionary": ["id", "name"], "compression": "snappy", "write_statistics": ["id"]}


def _table(rows, seed):
    """Every column type a sweep writes: int32/int64, float64 with NaN, bool, strings, dictionary [-]."""
    rng = np.random.default_rng(seed)
    x = rng.normal(size=rows)
    x[rng.random(rows) < 0.1] = np.nan
    return pa.table({
        "id": pa.array(np.sort(rng.integers(0, 50, rows)), type=pa.int64()),
        "hops": pa.array(rng.integers(1, 9, rows), type=pa.int32()),
        "x": pa.array(x),
        "ok": pa.array(rng.random(rows) < 0.5),
        "name": pa.array(rng.choice(["Mantis Q", "Tello", "", "a,b"], rows)),
        "status": pa.array(rng.choice(["ok", "infeasible"], rows)).dictionary_encode(),
    })


def _file(table, **options):
    sink = io.BytesIO()
    pq.write_table(table, sink, row_group_size=max(table.num_rows, 1), **options)
    return sink.getvalue()


def _footer(data):
    size = int.from_bytes(data[-8:-4], "little")
    return data[-8 - size:-8]


@pytest.mark.parametrize("rows", [0, 1, 17, 5000])
def test_footers_decode_and_encode_back_byte_for_byte(rows):
    for options in (OPTIONS, {}, {"compression": "none", "use_dictionary": False, "write_statistics": False}):
        data = _file(_table(rows, rows).replace_schema_metadata({b"optim_chunk": b"3"}), **options)
        footer = _footer(data)
        assert parquet_splice.encode(parquet_splice.decode(footer)) == footer
        body, meta = parquet_splice.split(data)
        assert len(body) == len(data) - 12 - len(footer)


def test_pre_encoded_list_items_encode_as_the_structs_they_hold():
    """The splicer keeps each row group encoded (a decoded one holds ~40x its bytes in Python
    objects): a list of such bytes encodes as the list of the structs."""
    data = _file(_table(300, 3), **OPTIONS)
    meta = parquet_splice.split(data)[1]
    groups = next(field for field in meta if field[0] == 4)
    element, items = groups[2]
    for many in (1, 14, 15, 40):  # list headers: short form below 15 items, long form from 15
        plain = [[4, groups[1], [element, items * many]]]
        packed = [[4, groups[1], [element, parquet_splice.Encoded(parquet_splice.encode(g) for g in items * many)]]]
        assert parquet_splice.encode(packed) == parquet_splice.encode(plain)
    assert parquet_splice.encode(meta) == _footer(data)


@pytest.mark.parametrize("laid_out", [False, True])
@pytest.mark.parametrize("sizes", [[5000, 1, 2500], [0, 300], [7], [120] * 20])
def test_spliced_file_equals_parquet_writer_output(sizes, laid_out):
    """Chunk files spliced give the bytes ParquetWriter writes from the same tables, one write_table
    each; also with each file's Layout computed beforehand and passed through pickle (as a Dask
    worker returns it)."""
    import pickle

    tables = [_table(n, k) for k, n in enumerate(sizes)]
    schema = tables[0].schema.with_metadata({b"optim_sweep_sha256": b"abc"})
    want = io.BytesIO()
    with pq.ParquetWriter(want, schema, **OPTIONS) as writer:
        for t in tables:
            writer.write_table(t.replace_schema_metadata(schema.metadata), row_group_size=max(t.num_rows, 1))
    template = io.BytesIO()
    with pq.ParquetWriter(template, schema, **OPTIONS):
        pass
    got = io.BytesIO()
    splicer = parquet_splice.Splicer(got, template.getvalue())
    for k, t in enumerate(tables):  # each chunk file with its own footer tags, as the sweep writes them
        data = _file(t.replace_schema_metadata({b"optim_chunk": str(k).encode()}), **OPTIONS)
        splicer.append(data, pickle.loads(pickle.dumps(parquet_splice.Layout(data))) if laid_out else None)
    splicer.close()
    assert got.getvalue() == want.getvalue()
    back = pq.read_table(io.BytesIO(got.getvalue())).to_pandas()
    want_frame = pa.concat_tables(tables).to_pandas()
    pd.testing.assert_frame_equal(back.astype({"status": str}), want_frame.astype({"status": str}), check_exact=True)


def test_what_cannot_be_spliced_is_refused():
    table = _table(100, 1)
    template = _file(table.slice(0, 0), **OPTIONS)
    sink = io.BytesIO()
    splicer = parquet_splice.Splicer(sink, template)
    with pytest.raises(parquet_splice.SpliceError, match="offset index|column index"):
        splicer.append(_file(table, write_page_index=True, **OPTIONS))
    with pytest.raises(parquet_splice.SpliceError, match="schema differs"):
        splicer.append(_file(table.drop_columns(["x"]), **OPTIONS))
    with pytest.raises(parquet_splice.SpliceError, match="not a whole Parquet file"):
        splicer.append(b"PAR1 half a file")
    whole = _file(table, **OPTIONS)
    with pytest.raises(parquet_splice.SpliceError, match="does not fit"):
        splicer.append(whole[:40] + whole[-8:])
    size = int.from_bytes(whole[-8:-4], "little")
    cut = whole[:len(whole) - 8 - size] + _footer(whole)[:size // 2] + (size // 2).to_bytes(4, "little") + b"PAR1"
    with pytest.raises(parquet_splice.SpliceError, match="ends inside a value|after the footer|schema differs"):
        splicer.append(cut)  # a footer cut in half, its length field matching the cut
    rng = np.random.default_rng(0)
    for _ in range(200):  # random bytes as a footer: refused with a SpliceError, never another exception
        noise = rng.integers(0, 256, rng.integers(1, 300), dtype=np.uint8).tobytes()
        with pytest.raises(parquet_splice.SpliceError):
            splicer.append(b"PAR1" + noise + len(noise).to_bytes(4, "little") + b"PAR1")
    other = _file(_table(100, 2), **OPTIONS)  # same schema and size class, other values
    for data in (other, whole[:-1], whole + b"x", b"PAR2" + whole[4:]):
        with pytest.raises(parquet_splice.SpliceError, match="not the file its layout"):
            splicer.append(data, parquet_splice.Layout(whole))
    splicer.append(whole, parquet_splice.Layout(whole))  # refusals left the file as it was: it takes this one
    splicer.close()
    got, want = (pq.read_table(io.BytesIO(d)).to_pandas() for d in (sink.getvalue(), whole))
    pd.testing.assert_frame_equal(got, want, check_exact=True)


def test_designs_parquet_is_parquet_writer_output_of_the_chunks(tmp_path, root):
    """The sweep's designs.parquet against ParquetWriter writing its chunk files' tables again."""
    spec = sweep.load_spec(root / "studies" / "specs" / "small.toml")
    out = tmp_path / "run"
    sweep.run_sweep(spec, out, progress=False, figures=False)
    from optim.sweep import kernels

    kernel = kernels.kernel_of(spec)
    schema = kernel.designs_schema().with_metadata({b"optim_sweep_sha256": spec.sha256.encode()})
    want = io.BytesIO()
    with pq.ParquetWriter(want, schema, **store._parquet_options(schema, kernel.dictionary_columns)) as writer:
        for index in range(spec.n_chunks):
            table = store.read_chunk_table(store.chunk_paths(out, index)[0], spec, index)
            writer.write_table(table.replace_schema_metadata(schema.metadata), row_group_size=max(table.num_rows, 1))
    assert spec.n_chunks > 1
    assert (out / "designs.parquet").read_bytes() == want.getvalue()


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@st.composite
def _chunks(draw):
    """1-6 tables of one random schema (0-400 rows each, nulls included) and writer options."""
    kinds = draw(st.lists(st.sampled_from(["i64", "i32", "f64", "bool", "str", "dict"]), min_size=1, max_size=6))
    sizes = draw(st.lists(st.integers(0, 400), min_size=1, max_size=6))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    rng = np.random.default_rng(seed)
    names = [f"c{k}_{kind}" for k, kind in enumerate(kinds)]

    def column(kind, n):
        mask = rng.random(n) < 0.1
        if kind == "i64":
            return pa.array(rng.integers(-2 ** 40, 2 ** 40, n), mask=mask, type=pa.int64())
        if kind == "i32":
            return pa.array(rng.integers(0, 5, n), type=pa.int32())
        if kind == "f64":
            return pa.array(rng.normal(size=n) * 10.0 ** rng.integers(-5, 5), mask=mask)
        if kind == "bool":
            return pa.array(rng.random(n) < 0.3)
        if kind == "str":
            return pa.array([("x" * int(k)) if k % 7 else None for k in rng.integers(0, 40, n)], type=pa.string())
        return pa.array(rng.choice(["ok", "infeasible", "lift unverified"], n)).dictionary_encode()

    tables = [pa.table({name: column(kind, n) for name, kind in zip(names, kinds)}) for n in sizes]
    options = {"use_dictionary": draw(st.sampled_from([True, False, names[:1]])),
               "compression": draw(st.sampled_from(["snappy", "none", "zstd", "gzip"])),
               "write_statistics": draw(st.sampled_from([True, False, names[-1:]])),
               "data_page_size": draw(st.sampled_from([None, 512]))}
    return tables, {k: v for k, v in options.items() if v is not None}


@settings(max_examples=60, deadline=None)
@given(_chunks())
def test_property_splice_equals_parquet_writer(chunks):
    """Any schema, sizes and writer options (several pages per chunk included): splicing the
    chunk files (with or without a Layout computed beforehand) gives ParquetWriter's bytes."""
    tables, options = chunks
    schema = tables[0].schema
    want, template, got = io.BytesIO(), io.BytesIO(), io.BytesIO()
    with pq.ParquetWriter(want, schema, **options) as writer:
        for t in tables:
            writer.write_table(t, row_group_size=max(t.num_rows, 1))
    with pq.ParquetWriter(template, schema, **options):
        pass
    splicer = parquet_splice.Splicer(got, template.getvalue())
    for k, t in enumerate(tables):  # every other file with its Layout computed beforehand
        data = _file(t, **options)
        splicer.append(data, parquet_splice.Layout(data) if k % 2 else None)
    splicer.close()
    assert got.getvalue() == want.getvalue()
