"""Design ids ``s<scenario:05d>-d<drone>-c<cell>-a<area:g>-n<hops>`` written as bytes by compiled loops.

:func:`optim.sweep.search_kernel.design_ids` names every design row of a chunk. Formatting each
row (or each distinct panel area) in Python dominated a chunk's table, so the digits are written
here straight into the buffers of one Arrow string array: integers as Python's ``str`` and
``:05d`` write them, and the panel area as Python's ``f"{v:g}"`` (6 significant digits, trailing
zeros and point dropped) by integer arithmetic. A value whose 6-digit rounding could go either way
in binary (a decimal tie within 1e-6 of a unit of the last digit), or that ``:g`` writes in
exponent form, zero, negative or not finite, is formatted by Python instead, so every id is the
one Python's formatting gives (the tests check both on every row of the bundled chunks and on
random values over 1e-5..1e7).

The module imports numba, so it is imported only by ``design_ids``; the loops are compiled on the
first call and cached on disk (``cache=True``).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def _g_parts(v, mantissa, fraction, ok):  # pragma: no cover
    """Per value: the 6 significant digits without trailing zeros (mantissa), the digits after the
    point (fraction) and whether these are exactly ``f"{v:g}"`` (ok)."""
    powers = np.array([1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9])  # exact in binary
    steps = np.array([1e-3, 1e-2, 1e-1, 1e0, 1e1, 1e2, 1e3, 1e4, 1e5])  # 10^(e + 1) for e = -4 .. 4
    for r in range(v.shape[0]):
        x = v[r]
        ok[r] = False
        if not (np.isfinite(x) and 1e-4 <= x < 1e6):
            continue  # zero, negative, not finite or written in exponent form: Python
        # the decimal exponent e, 10^e <= x < 10^(e + 1); one off near a power of ten (the
        # thresholds below 1 are not exact) gives either the same digits or an m out of range
        e = -4
        while e < 5 and x >= steps[e + 4]:
            e += 1
        k = 5 - e  # x * 10^k: 10^k is exact in binary (0 <= k <= 9), one rounding in the product
        s = x * powers[k]
        whole = np.floor(s)
        frac = s - whole
        if abs(frac - 0.5) <= 1e-6:
            continue  # a tie to within the product's rounding: the binary value decides (Python)
        m = int(whole) + (1 if frac > 0.5 else 0)
        if m < 100_000 or m > 999_999:
            continue  # the exponent one too small near a power of ten, or rounded up to one: Python
        while k > 0 and m % 10 == 0:
            m //= 10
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
    return _int_length(mantissa // 10 ** fraction, 0) + (fraction + 1 if fraction > 0 else 0)


@numba.njit(cache=True, nogil=True)
def _write_area(out, pos, mantissa, fraction):  # pragma: no cover
    scale = 10 ** fraction
    pos = _write_int(out, pos, mantissa // scale, 0)
    if fraction > 0:
        out[pos] = 46  # '.'
        pos = _write_int(out, pos + 1, mantissa % scale, fraction)
    return pos


@numba.njit(cache=True, nogil=True)
def _id_bytes(scenario, drone, cell, mantissa, fraction, ok, text_at, text, text_offsets, hops):  # pragma: no cover
    rows = scenario.shape[0]
    offsets = np.empty(rows + 1, dtype=np.int64)
    offsets[0] = 0
    for r in range(rows):
        if ok[r]:
            area = _area_length(mantissa[r], fraction[r])
        else:
            area = text_offsets[text_at[r] + 1] - text_offsets[text_at[r]]
        length = (1 + _int_length(scenario[r], 5) + 2 + _int_length(drone[r], 0) + 2 + _int_length(cell[r], 0)
                  + 2 + area + 2 + _int_length(hops[r], 0))
        offsets[r + 1] = offsets[r] + length
    out = np.empty(offsets[rows], dtype=np.uint8)
    for r in range(rows):
        pos = offsets[r]
        out[pos] = 115  # 's'
        pos = _write_int(out, pos + 1, scenario[r], 5)
        out[pos], out[pos + 1] = 45, 100  # '-d'
        pos = _write_int(out, pos + 2, drone[r], 0)
        out[pos], out[pos + 1] = 45, 99  # '-c'
        pos = _write_int(out, pos + 2, cell[r], 0)
        out[pos], out[pos + 1] = 45, 97  # '-a'
        pos += 2
        if ok[r]:
            pos = _write_area(out, pos, mantissa[r], fraction[r])
        else:
            for i in range(text_offsets[text_at[r]], text_offsets[text_at[r] + 1]):
                out[pos] = text[i]
                pos += 1
        out[pos], out[pos + 1] = 45, 110  # '-n'
        _write_int(out, pos + 2, hops[r], 0)
    return offsets, out


def _parts(v):
    """(mantissa, fraction digits, ok) of :func:`_g_parts` for every value [-]."""
    mantissa = np.zeros(len(v), dtype=np.int64)
    fraction = np.zeros(len(v), dtype=np.int64)
    ok = np.zeros(len(v), dtype=np.bool_)
    if len(v):
        _g_parts(v, mantissa, fraction, ok)
    return mantissa, fraction, ok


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
    offsets, data = _id_bytes(ints[0], ints[1], ints[2], mantissa, fraction, ok, text_at, text, text_offsets, ints[3])
    if offsets[-1] >= 2**31:
        raise ValueError(f"design ids of {len(v)} rows exceed 2 GiB: split the chunk")
    return pa.StringArray.from_buffers(len(v), pa.py_buffer(offsets.astype(np.int32)), pa.py_buffer(data))
