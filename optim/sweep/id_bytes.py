"""Design ids ``s<scenario:05d>-d<drone>-c<cell>-a<area:g>-n<hops>`` written as bytes by compiled loops.

:func:`optim.sweep.search_kernel.design_ids` names every design row of a chunk. Formatting each
row (or each distinct panel area) in Python dominated a chunk's table, so the digits are written
here straight into the buffers of one Arrow string array: integers as Python's ``str`` and
``:05d`` write them, and the panel area as Python's ``f"{v:g}"`` (6 significant digits, trailing
zeros and point dropped) by integer arithmetic. A value whose 6-digit rounding could go either way
in binary (a decimal tie within 1e-6 of a unit of the last digit), or that ``:g`` writes in
exponent form, zero, negative or not finite, is formatted by Python instead, so every id is the
one Python's formatting gives (the tests check both on every row of the bundled chunks and on
random values over 1e-5..1e7). The integer parts (scenario, drone, cell, hops) take few values in
a chunk: each value is written once into a table (:func:`_part_tables`) and copied from it.

The module imports numba, so it is imported only by ``design_ids``; the loops are compiled on the
first call and cached on disk (``cache=True``).
"""

from __future__ import annotations

import sys

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _g_parts(v, mantissa, fraction, ok):  # pragma: no cover
    """Per value: the 6 significant digits without trailing zeros (mantissa), the digits after the
    point (fraction) and whether these are exactly ``f"{v:g}"`` (ok)."""
    powers = np.array([1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9])  # exact in binary
    steps = np.array([1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5])  # 10^(e + 1) for e = -4 .. 4
    ten = np.uint64(10)
    for r in range(v.shape[0]):
        x = v[r]
        ok[r] = False
        if not (np.isfinite(x) and 1e-4 <= x < 1e6):
            continue  # zero, negative, not finite or written in exponent form: Python
        # the decimal exponent e, 10^e <= x < 10^(e + 1), as the count of thresholds passed (no
        # branch); one off near a power of ten (the thresholds below 1 are not exact) gives either
        # the same digits or an m out of range
        k = 9  # k = 5 - e: x * 10^k, 10^k exact in binary (0 <= k <= 9), one rounding in the product
        for i in range(9):
            k -= x >= steps[i]
        s = x * powers[k]
        whole = np.floor(s)
        frac = s - whole
        if abs(frac - 0.5) <= 1e-6:
            continue  # a tie to within the product's rounding: the binary value decides (Python)
        m = np.uint64(whole) + np.uint64(frac > 0.5)
        if m < 100_000 or m > 999_999:
            continue  # the exponent one too small near a power of ten, or rounded up to one: Python
        while k > 0 and m % ten == 0:
            m //= ten
            k -= 1
        mantissa[r], fraction[r], ok[r] = m, k, True


@numba.njit(cache=True, nogil=True)
def _int_length(v, width):  # pragma: no cover
    n = 1
    a = -v if v < 0 else v
    bound = 10
    while n < 19 and a >= bound:
        bound *= 10
        n += 1
    if v < 0:
        n += 1
    return max(n, width)


@numba.njit(cache=True, nogil=True)
def _write_int(out, pos, v, width):  # pragma: no cover
    """``f"{v:0{width}d}"`` (``str(v)`` for width 0) at out[pos:]; returns the position after it."""
    n = _int_length(v, width)
    end = pos + n
    a = -v if v < 0 else v
    stop = pos + 1 if v < 0 else pos
    if v < 0:
        out[pos] = 45  # '-'
    for i in range(end - 1, stop - 1, -1):
        out[i] = 48 + a % 10
        a //= 10
    return end


@numba.njit(cache=True, nogil=True)
def _area_length(mantissa, fraction):  # pragma: no cover
    """Length of ``mantissa / 10**fraction`` (0 < mantissa < 10**6) written with ``fraction`` digits after the point."""
    digits = 1
    bound = 10
    while digits < 7 and mantissa >= bound:
        bound *= 10
        digits += 1
    if fraction == 0:
        return digits
    return max(digits, fraction + 1) + 1


@numba.njit(cache=True, nogil=True)
def _part_table(values, width, prefix, suffix, stride):  # pragma: no cover
    """(lengths, bytes) of ``prefix``, ``f"{v:0{width}d}"`` and ``suffix`` for every v of ``values``,
    entry i at bytes[i * stride:]."""
    size = values.shape[0]
    lengths = np.empty(size, dtype=np.int64)
    data = np.zeros(size * stride, dtype=np.uint8)
    for i in range(size):
        pos = i * stride
        for j in range(prefix.shape[0]):
            data[pos + j] = prefix[j]
        pos = _write_int(data, pos + prefix.shape[0], values[i], width)
        for j in range(suffix.shape[0]):
            data[pos + j] = suffix[j]
        lengths[i] = pos + suffix.shape[0] - i * stride
    return lengths, data


@numba.njit(cache=True, nogil=True)
def _write_area(out, pos, mantissa, fraction):  # pragma: no cover
    """``mantissa / 10**fraction`` at out[pos:] with ``fraction`` digits after the point, written from
    the last digit backwards in unsigned arithmetic; returns the position after it."""
    ten = np.uint64(10)
    zero = np.uint8(48)
    m = np.uint64(mantissa)
    end = pos + _area_length(mantissa, fraction)
    i = end - 1
    for _ in range(fraction):
        high = m // ten
        out[i] = zero + np.uint8(m - high * ten)
        m = high
        i -= 1
    if fraction > 0:
        out[i] = 46  # '.'
        i -= 1
    high = m // ten  # at least one digit before the point
    out[i] = zero + np.uint8(m - high * ten)
    m = high
    while m > 0:
        i -= 1
        high = m // ten
        out[i] = zero + np.uint8(m - high * ten)
        m = high
    return end


@numba.njit(cache=True, nogil=True)
def _write_text(out, pos, text, start, stop):  # pragma: no cover
    for i in range(start, stop):
        out[pos] = text[i]
        pos += 1
    return pos


@numba.njit(cache=True, nogil=True)
def _id_bytes(scenario, drone, cell, hops, shifts, lengths, table, stride, mantissa, fraction, ok, text_at, text,
              text_offsets):  # pragma: no cover
    """(offsets, bytes) of the ids.

    Row r's scenario part (``s<scenario:05d>``) is entry ``e = scenario[r] - shifts[0]`` of the
    table, ``lengths[e]`` bytes at ``table[e * stride:]``; its drone part (``-d<drone>``), cell part
    (``-c<cell>-a``) and hops part (``-n<hops>``) likewise; the area is written between the last
    two. ``stride`` is a multiple of 8 and every entry is copied whole, a fixed count of bytes
    without a branch per byte (one 64-bit word where entries fit 8 bytes); the bytes past an
    entry's length are overwritten by the next part or row.
    """
    rows = scenario.shape[0]
    s_shift, d_shift, c_shift, n_shift = shifts[0], shifts[1], shifts[2], shifts[3]
    offsets = np.empty(rows + 1, dtype=np.int64)
    offsets[0] = 0
    for r in range(rows):
        if ok[r]:
            area = _area_length(mantissa[r], fraction[r])
        else:
            area = text_offsets[text_at[r] + 1] - text_offsets[text_at[r]]
        offsets[r + 1] = (offsets[r] + area + lengths[scenario[r] - s_shift] + lengths[drone[r] - d_shift]
                          + lengths[cell[r] - c_shift] + lengths[hops[r] - n_shift])
    out = np.empty(offsets[rows] + stride, dtype=np.uint8)
    if stride == 8:
        words = table.view(np.uint64)
        for r in range(rows):
            pos = offsets[r]
            for e in (scenario[r] - s_shift, drone[r] - d_shift, cell[r] - c_shift):
                w = words[e]
                for i in range(8):
                    out[pos + i] = (w >> np.uint64(8 * i)) & np.uint64(255)
                pos += lengths[e]
            if ok[r]:
                pos = _write_area(out, pos, mantissa[r], fraction[r])
            else:
                pos = _write_text(out, pos, text, text_offsets[text_at[r]], text_offsets[text_at[r] + 1])
            w = words[hops[r] - n_shift]
            for i in range(8):
                out[pos + i] = (w >> np.uint64(8 * i)) & np.uint64(255)
    else:
        for r in range(rows):
            pos = offsets[r]
            for e in (scenario[r] - s_shift, drone[r] - d_shift, cell[r] - c_shift, hops[r] - n_shift):
                if e == hops[r] - n_shift:  # the area before the hops
                    if ok[r]:
                        pos = _write_area(out, pos, mantissa[r], fraction[r])
                    else:
                        pos = _write_text(out, pos, text, text_offsets[text_at[r]], text_offsets[text_at[r] + 1])
                at = e * stride
                for i in range(stride):
                    out[pos + i] = table[at + i]
                pos += lengths[e]
    return offsets, out[:offsets[rows]]


def _parts(v):
    """(mantissa, fraction digits, ok) of :func:`_g_parts` for every value [-]."""
    mantissa = np.zeros(len(v), dtype=np.int64)
    fraction = np.zeros(len(v), dtype=np.int64)
    ok = np.zeros(len(v), dtype=np.bool_)
    if len(v):
        _g_parts(v, mantissa, fraction, ok)
    return mantissa, fraction, ok


#: (prefix, zero-padded width, suffix) of the integer parts of an id: scenario, drone, cell (with the
#: area's prefix), hops.
_PARTS = ((b"s", 5, b""), (b"-d", 0, b""), (b"-c", 0, b"-a"), (b"-n", 0, b""))


def _part_tables(ints):
    """The integer parts of the ids as entries of one table of bytes [-].

    Returns (codes, shifts, lengths, table, stride): row r's part k is entry
    ``e = codes[k][r] - shifts[k]``, ``lengths[e]`` bytes at ``table[e * stride:]``. A part whose
    values span at most as many integers as there are rows has an entry for every integer of that
    span (the codes are the values); else an entry per distinct value (the codes are their positions).
    """
    spans = []
    for values, (prefix, width, suffix) in zip(ints, _PARTS):
        low = int(values.min()) if len(values) else 0
        high = int(values.max()) if len(values) else -1
        if high - low < max(len(values), 1):
            spans.append((np.arange(low, high + 1, dtype=np.int64), values, low))
        else:
            unique, inverse = np.unique(values, return_inverse=True)
            spans.append((unique, inverse.ravel().astype(np.int64), 0))
    # the longest entry of a part is that of its lowest or highest value
    longest = max((len(prefix) + len(suffix) + max(len(f"{v:0{width}d}") for v in (t[0], t[-1]))
                   for (t, _, _), (prefix, width, suffix) in zip(spans, _PARTS) if len(t)), default=1)
    stride = -(-longest // 8) * 8
    if sys.byteorder != "little":
        stride = max(stride, 16)  # the 64-bit word copy reads the bytes of a word from the lowest
    codes, shifts, lengths, tables, base = [], [], [], [], 0
    for (table_values, code, low), (prefix, width, suffix) in zip(spans, _PARTS):
        part_lengths, part = _part_table(table_values, width, np.frombuffer(prefix, dtype=np.uint8),
                                         np.frombuffer(suffix, dtype=np.uint8), stride)
        codes.append(code)
        shifts.append(low - base)
        lengths.append(part_lengths)
        tables.append(part)
        base += len(table_values)
    return codes, np.array(shifts, dtype=np.int64), np.concatenate(lengths), np.concatenate(tables), stride


def design_ids(scenario_id, drone_id, cell_id, panel_area_cm2, hops):
    """The design id of every row as one pyarrow string array [-].

    Parameters
    ----------
    scenario_id, drone_id, cell_id : numpy.ndarray of int
        Scenario, drone and cell ids [-].
    panel_area_cm2 : numpy.ndarray
        Panel area, already rounded as the id shows it [cm^2].
    hops : numpy.ndarray of int
        Hop count [-].

    Returns
    -------
    pyarrow.StringArray
        ``s<scenario:05d>-d<drone>-c<cell>-a<area:g>-n<hops>`` [-].
    """
    import pyarrow as pa

    ints = [np.ascontiguousarray(a, dtype=np.int64) for a in (scenario_id, drone_id, cell_id, hops)]
    v = np.ascontiguousarray(panel_area_cm2, dtype=float)
    mantissa, fraction, ok = _parts(v)
    # the values Python formats: each distinct one once, as one buffer of UTF-8 bytes
    text_at = np.zeros(len(v), dtype=np.int64)
    texts = [b""]
    if not ok.all():
        rows = np.flatnonzero(~ok)
        unique, inverse = np.unique(v[rows], return_inverse=True)
        texts = [f"{u:g}".encode() for u in unique.tolist()]
        text_at[rows] = inverse.ravel()
    text_offsets = np.concatenate([[0], np.cumsum([len(t) for t in texts])]).astype(np.int64)
    text = np.frombuffer(b"".join(texts), dtype=np.uint8) if text_offsets[-1] else np.zeros(1, dtype=np.uint8)
    codes, shifts, lengths, table, stride = _part_tables(ints)
    offsets, data = _id_bytes(*codes, shifts, lengths, table, stride, mantissa, fraction, ok, text_at, text,
                              text_offsets)
    if offsets[-1] >= 2**31:
        raise ValueError(f"design ids of {len(v)} rows exceed 2 GiB: split the chunk")
    return pa.StringArray.from_buffers(len(v), pa.py_buffer(offsets.astype(np.int32)), pa.py_buffer(data))
