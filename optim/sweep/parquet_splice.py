"""One Parquet file from whole Parquet files, their encoded row groups copied, never re-encoded.

A sweep encodes each chunk's designs once, as its checkpoint file (one row group), and
designs.parquet is those row groups one after another. pyarrow has no call that appends an
encoded row group to a file ([1]_), so this module does what such a call would: it copies the
bytes between a chunk file's leading ``PAR1`` and its footer, and writes one footer whose row
groups are the chunks' own with their file offsets moved by where their bytes now start.

The footer is a Thrift compact-protocol ``FileMetaData`` ([2]_, [3]_). :func:`decode` reads any
Thrift struct into nested ``[field id, type, value]`` lists and :func:`encode` writes it back
byte for byte (tested on the footers pyarrow writes); only the offset fields below are changed.
:class:`Layout` does that decoding once, where a file is written (a Dask worker), and keeps each
row group encoded around its offsets, so the process that splices only fills those in.
The file this writes is byte-identical to the one ``pyarrow.parquet.ParquetWriter`` writes from
the same tables, one ``write_table`` per chunk (tested), so readers see no difference.

Refused (:class:`SpliceError`): a footer with a page index, bloom filter, encryption or a
column chunk in another file, and a chunk whose schema differs from the file's.

References
----------
.. [1] Apache Arrow issue 42896, "[C++][Parquet] Ability to concat parquet files",
   https://github.com/apache/arrow/issues/42896 (open).
.. [2] Apache Parquet, "parquet.thrift" (the file format's metadata definitions),
   https://github.com/apache/parquet-format/blob/master/src/main/thrift/parquet.thrift
.. [3] Apache Thrift, "Thrift Compact protocol encoding",
   https://github.com/apache/thrift/blob/master/doc/specs/thrift-compact-protocol.md
"""

from __future__ import annotations

import struct

MAGIC = b"PAR1"

# compact-protocol type codes [3]
_TRUE, _FALSE, _BYTE, _I16, _I32, _I64, _DOUBLE, _BINARY, _LIST, _SET, _MAP, _STRUCT = range(1, 13)
_INTS = (_I16, _I32, _I64)

# field ids of parquet.thrift [2]
_FMD_SCHEMA, _FMD_NUM_ROWS, _FMD_ROW_GROUPS = 2, 3, 4
_FMD_ENCRYPTED = (8, 9)                                  # encryption_algorithm, footer_signing_key_metadata
_RG_COLUMNS, _RG_FILE_OFFSET, _RG_ORDINAL = 1, 5, 7
_CC_FILE_PATH, _CC_FILE_OFFSET, _CC_META = 1, 2, 3
_CC_REFUSED = {4: "an offset index", 6: "a column index", 8: "column encryption", 9: "column encryption"}
_CMD_OFFSETS = (9, 10, 11)                               # data, index and dictionary page offsets
_CMD_BLOOM = 14


class SpliceError(ValueError):
    """A Parquet file this module cannot splice (the message says why) [-]."""


# ------------------------------------------------------------------------------------------
# Thrift compact protocol
# ------------------------------------------------------------------------------------------
def _varint(buf, pos):
    shift = result = 0
    while True:
        byte = buf[pos]
        pos += 1
        result |= (byte & 0x7F) << shift
        if byte < 0x80:
            return result, pos
        shift += 7


def _value(buf, pos, kind):
    if kind in _INTS:
        raw, pos = _varint(buf, pos)
        return (raw >> 1) ^ -(raw & 1), pos
    if kind == _BINARY:
        size, pos = _varint(buf, pos)
        return bytes(buf[pos:pos + size]), pos + size
    if kind == _STRUCT:
        return _struct(buf, pos)
    if kind in (_LIST, _SET):
        head = buf[pos]
        pos += 1
        size, element = head >> 4, head & 0x0F
        if size == 15:
            size, pos = _varint(buf, pos)
        items = []
        for _ in range(size):
            item, pos = _value(buf, pos, element)
            items.append(item)
        return [element, items], pos
    if kind in (_TRUE, _FALSE, _BYTE):  # a bool or byte inside a list: one byte
        return buf[pos], pos + 1
    if kind == _DOUBLE:
        return bytes(buf[pos:pos + 8]), pos + 8
    if kind == _MAP:
        size, pos = _varint(buf, pos)
        if size == 0:
            return [0, []], pos
        types = buf[pos]
        pos += 1
        items = []
        for _ in range(size):
            key, pos = _value(buf, pos, types >> 4)
            item, pos = _value(buf, pos, types & 0x0F)
            items.append([key, item])
        return [types, items], pos
    raise SpliceError(f"unknown Thrift compact type {kind}")


def _struct(buf, pos):
    fields, last = [], 0
    while True:
        head = buf[pos]
        pos += 1
        if head == 0:
            return fields, pos
        kind, delta = head & 0x0F, head >> 4
        if delta:
            fid = last + delta
        else:
            raw, pos = _varint(buf, pos)
            fid = (raw >> 1) ^ -(raw & 1)
        if kind in (_TRUE, _FALSE):
            value = kind == _TRUE
        else:
            value, pos = _value(buf, pos, kind)
        fields.append([fid, kind, value])
        last = fid


def decode(buf):
    """A Thrift compact-protocol struct as nested ``[field id, type, value]`` lists.

    Parameters
    ----------
    buf : bytes-like
        The encoded struct, nothing after it [-].

    Returns
    -------
    list
        The fields in file order; a struct's value is such a list, a list's ``[element type,
        items]``, a map's ``[key << 4 | value type, [[key, value], ...]]``, integers as ``int``,
        binary and double as ``bytes`` [-].
    """
    try:
        fields, pos = _struct(memoryview(buf).cast("B"), 0)
    except (IndexError, RecursionError):
        pos = len(buf) + 1
    if pos > len(buf):
        raise SpliceError("a footer that ends inside a value")
    if pos != len(buf):
        raise SpliceError(f"{len(buf) - pos} bytes after the footer's struct")
    return fields


def _put_varint(out, value):
    while value > 0x7F:
        out.append((value & 0x7F) | 0x80)
        value >>= 7
    out.append(value)


def _put_value(out, kind, value):
    if kind in _INTS:
        if type(value) is _Hole:  # left out: filled in where the row group is placed (:class:`Layout`)
            out.holes.append((len(out), value))
            return
        _put_varint(out, (value << 1) ^ (value >> 63))
    elif kind == _BINARY:
        _put_varint(out, len(value))
        out += value
    elif kind == _STRUCT:
        _put_struct(out, value)
    elif kind in (_LIST, _SET):
        element, items = value
        if len(items) < 15:
            out.append(len(items) << 4 | element)
        else:
            out.append(0xF0 | element)
            _put_varint(out, len(items))
        if isinstance(items, Encoded):
            out += b"".join(items)
        else:
            for item in items:
                _put_value(out, element, item)
    elif kind in (_TRUE, _FALSE, _BYTE):
        out.append(value)
    elif kind == _DOUBLE:
        out += value
    elif kind == _MAP:
        types, items = value
        _put_varint(out, len(items))
        if items:
            out.append(types)
        for key, item in items:
            _put_value(out, types >> 4, key)
            _put_value(out, types & 0x0F, item)
    else:
        raise SpliceError(f"unknown Thrift compact type {kind}")


class Encoded(list):
    """Items of a list already encoded (``bytes`` each, e.g. :func:`encode` of structs), which
    :func:`encode` writes as they are [-]."""


def _put_struct(out, fields):
    last = 0
    for fid, kind, value in fields:
        if kind in (_TRUE, _FALSE):
            kind, value = (_TRUE if value else _FALSE), None
        delta = fid - last
        if 0 < delta <= 15:
            out.append(delta << 4 | kind)
        else:
            out.append(kind)
            _put_varint(out, (fid << 1) ^ (fid >> 63))
        if value is not None:
            _put_value(out, kind, value)
        last = fid
    out.append(0)


def encode(fields):
    """The bytes of a struct from :func:`decode` (its inverse) [-]."""
    out = bytearray()
    _put_struct(out, fields)
    return bytes(out)


# ------------------------------------------------------------------------------------------
# Parquet footers
# ------------------------------------------------------------------------------------------
def split(data):
    """(the encoded row groups, the decoded footer) of a whole Parquet file.

    Parameters
    ----------
    data : bytes-like
        The file [-].

    Returns
    -------
    tuple
        (memoryview of the bytes between the leading magic and the footer, the footer's
        ``FileMetaData`` as :func:`decode` gives it) [-].
    """
    view = memoryview(data).cast("B")  # unsigned bytes (a pyarrow.Buffer's view is signed)
    if len(view) < 12 or view[:4] != MAGIC or view[-4:] != MAGIC:
        raise SpliceError("not a whole Parquet file (no PAR1 at both ends)")
    size = struct.unpack("<i", view[-8:-4])[0]
    if not 0 < size <= len(view) - 12:
        raise SpliceError(f"footer length {size} does not fit the file")
    return view[4:len(view) - 8 - size], decode(view[len(view) - 8 - size:len(view) - 8])


def _field(fields, fid):
    for field in fields:
        if field[0] == fid:
            return field
    return None


def _shift(fields, fid, move):
    """Move an offset (``move(offset)``); 0 is "not given" (the magic holds bytes 0-3), as pyarrow
    writes the deprecated ``ColumnChunk.file_offset``, and stays 0."""
    field = _field(fields, fid)
    if field is not None and field[2] > 0:
        field[2] = move(field[2])


def _moved_row_groups(meta, move, number):
    """The footer's row groups with every file offset moved (``move(offset)``) and the k-th
    numbered ``number(k)`` [-]."""
    for fid in _FMD_ENCRYPTED:
        if _field(meta, fid) is not None:
            raise SpliceError("an encrypted footer")
    groups = _field(meta, _FMD_ROW_GROUPS)[2][1]
    for k, group in enumerate(groups):
        _shift(group, _RG_FILE_OFFSET, move)
        ordinal = _field(group, _RG_ORDINAL)
        if ordinal is not None:
            ordinal[2] = number(k)
        for chunk in _field(group, _RG_COLUMNS)[2][1]:
            if _field(chunk, _CC_FILE_PATH) is not None:
                raise SpliceError("a column chunk stored in another file")
            for fid, what in _CC_REFUSED.items():
                if _field(chunk, fid) is not None:
                    raise SpliceError(f"a footer with {what}")
            _shift(chunk, _CC_FILE_OFFSET, move)
            column = _field(chunk, _CC_META)[2]
            if _field(column, _CMD_BLOOM) is not None:
                raise SpliceError("a footer with a bloom filter")
            for fid in _CMD_OFFSETS:
                _shift(column, fid, move)
    return groups


class _Hole:
    """An integer of a row group that depends on where it is placed: a file offset (``ordinal``
    False: the file's own offset) or the ordinal (``value``: its place among the file's row groups)."""

    __slots__ = ("value", "ordinal")

    def __init__(self, value, ordinal=False):
        self.value, self.ordinal = value, ordinal


class _Holed(bytearray):
    """Encoder output that skips each :class:`_Hole` and records (position, hole) in ``holes``."""

    def __init__(self):
        super().__init__()
        self.holes = []


class Layout:
    """What :meth:`Splicer.append` needs of one whole Parquet file, computed from its bytes once
    (where it was written: a Dask worker), so the process that splices decodes no footer.

    Each row group is kept encoded as pieces of bytes between the integers that depend on where
    it lands (file offsets, ordinal), which :meth:`row_groups` fills in: the bytes ``encode`` writes
    for the moved row groups. ``tail`` (the file's footer, length and magic) ties the layout to its
    file: :meth:`Splicer.append` refuses a file whose size or tail differs.

    Parameters
    ----------
    data : bytes-like
        The whole file [-].

    Raises
    ------
    SpliceError
        What :meth:`Splicer.append` refuses.
    """

    def __init__(self, data):
        body, meta = split(data)
        self.groups = []  # per row group: (the bytes between its holes, [(value, ordinal) of each hole])
        try:
            for group in _moved_row_groups(meta, _Hole, lambda k: _Hole(k, True)):
                out = _Holed()
                _put_struct(out, group)
                cuts = [0, *(at for at, _ in out.holes), len(out)]
                self.groups.append(([bytes(out[a:b]) for a, b in zip(cuts, cuts[1:])],
                                    [(hole.value, hole.ordinal) for _, hole in out.holes]))
            self.rows = _field(meta, _FMD_NUM_ROWS)[2]
            self.schema = encode([_field(meta, _FMD_SCHEMA)])
        except (TypeError, IndexError):  # a required field missing or of another type
            raise SpliceError("a footer without the fields of a Parquet FileMetaData") from None
        self.size, self.body = len(data), len(body)
        self.tail = bytes(memoryview(data).cast("B")[len(MAGIC) + len(body):])

    def row_groups(self, by, first_ordinal):
        """The encoded row groups, file offsets moved by ``by`` bytes, numbered from ``first_ordinal`` [-]."""
        out = []
        for pieces, holes in self.groups:
            group = bytearray(pieces[0])
            for (value, ordinal), piece in zip(holes, pieces[1:]):
                value = first_ordinal + value if ordinal else value + by
                _put_varint(group, (value << 1) ^ (value >> 63))
                group += piece
            out.append(bytes(group))
        return out

    def matches(self, data):
        """Whether ``data`` (bytes-like) is the file this layout was computed from (its size and
        footer) [-]."""
        view = memoryview(data).cast("B")
        return len(view) == self.size and view[:len(MAGIC)] == MAGIC and view[len(view) - len(self.tail):] == self.tail


class Splicer:
    """Write a Parquet file from whole Parquet files of one schema, in order.

    Parameters
    ----------
    sink : file object
        Opened for binary writing, empty [-].
    template : bytes
        A whole Parquet file of the output's schema and key-value metadata, no rows (what
        ``ParquetWriter`` writes for no table): its footer becomes the output's, with the
        appended files' row groups and row count [-].
    """

    def __init__(self, sink, template):
        _, self._meta = split(template)
        self._schema = encode([_field(self._meta, _FMD_SCHEMA)])
        self._groups = Encoded()  # encoded at once: a decoded row group holds ~40x its bytes in objects
        self._rows = 0
        self._sink = sink
        self._position = len(MAGIC)
        sink.write(MAGIC)

    def append(self, data, layout=None):
        """Append the row groups of one whole Parquet file.

        Parameters
        ----------
        data : bytes-like
            The file [-].
        layout : Layout, optional
            Its :class:`Layout`, computed beforehand (default: computed here) [-].
        """
        by, first = self._position - len(MAGIC), len(self._groups)
        if layout is None:  # decoded here, the offsets moved in place (what a Layout defers)
            body, meta = split(data)
            try:
                if encode([_field(meta, _FMD_SCHEMA)]) != self._schema:
                    raise SpliceError("its Parquet schema differs from the file's")
                groups = list(map(encode, _moved_row_groups(meta, lambda offset: offset + by, lambda k: first + k)))
                rows = _field(meta, _FMD_NUM_ROWS)[2]
            except (TypeError, IndexError):  # a required field missing or of another type
                raise SpliceError("a footer without the fields of a Parquet FileMetaData") from None
        else:
            if not layout.matches(data):
                raise SpliceError("not the file its layout was computed from")
            if layout.schema != self._schema:
                raise SpliceError("its Parquet schema differs from the file's")
            body = memoryview(data).cast("B")[len(MAGIC):len(MAGIC) + layout.body]
            groups, rows = layout.row_groups(by, first), layout.rows
        self._groups += groups
        self._rows += rows
        self._sink.write(body)
        self._position += len(body)

    def close(self):
        """Write the footer and the closing magic (the file is complete after this) [-]."""
        meta = [list(field) for field in self._meta]
        _field(meta, _FMD_NUM_ROWS)[2] = self._rows
        groups = _field(meta, _FMD_ROW_GROUPS)
        groups[2] = [groups[2][0], self._groups]
        footer = encode(meta)
        self._sink.write(footer)
        self._sink.write(struct.pack("<i", len(footer)))
        self._sink.write(MAGIC)
