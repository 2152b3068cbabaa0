"""optim.fast_agg: text drawn one string at a time lands where matplotlib's own Agg renderer puts it.

Compared against matplotlib's FigureCanvasAgg on the same figure: the same measured extents, the ink
of each string on the same rows and in the same columns within one (matplotlib 3.11 places glyphs
at 1/64 px across, a string bitmap sits on whole pixels) and of the same amount (within 1 %: the
antialiasing of other subpixel offsets); rotated text and mathtext are left to matplotlib's renderer
and are pixel-identical.
"""

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from optim.fast_agg import new_figure

TEXTS = [
    dict(x=0.05, y=0.8, s="D 100 km, payload 0.2 kg, TJT <= 12 h", fontsize=6.5),
    dict(x=0.5, y=0.5, s="no feasible design", ha="center", va="center", fontsize=7),
    dict(x=0.3, y=0.2, s="gpqy |Ag 10000", fontsize=12, color="C0"),
    dict(x=0.6, y=0.7, s="two\nlines", fontsize=9, ha="right", va="top"),
]
#: Drawn by matplotlib's own renderer [-].
OWN = [
    dict(x=0.2, y=0.5, s=r"$E_{A2G} = 10^{3}$ kJ", fontsize=10),
    dict(x=0.95, y=0.5, s="chain cost [USD]", rotation=90, ha="right", va="center", fontsize=8),
    dict(x=0.3, y=0.2, s="gpqy |Ag 10000", rotation=30, fontsize=12, color="C0"),
]


def _both(text):
    """(ink, extent) of ``text`` drawn by matplotlib's Agg canvas and by the fast one [-]."""
    out = []
    for make in (lambda: FigureCanvasAgg(Figure(figsize=(4, 3), dpi=100)).figure, lambda: new_figure((4, 3), 100)):
        fig = make()
        artist = fig.text(**text)
        fig.canvas.draw()
        pixels = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(float)
        out.append((255.0 - pixels.mean(axis=2), artist.get_window_extent(fig.canvas.get_renderer()).extents))
    return out


def _box(ink):
    rows, cols = np.nonzero(ink > 64)
    return np.array([rows.min(), rows.max(), cols.min(), cols.max()])


@pytest.mark.parametrize("text", TEXTS, ids=[t["s"].split()[0] for t in TEXTS])
def test_strings_land_where_matplotlib_draws_them(text):
    (ink_mpl, extent_mpl), (ink_fast, extent_fast) = _both(text)
    assert np.allclose(extent_fast, extent_mpl, atol=1e-9)  # the same layout
    box_fast, box_mpl = _box(ink_fast), _box(ink_mpl)
    assert np.array_equal(box_fast[:2], box_mpl[:2])  # first and last row
    assert np.abs(box_fast[2:] - box_mpl[2:]).max() <= 1  # first and last column
    assert ink_fast.sum() == pytest.approx(ink_mpl.sum(), rel=0.01)


@pytest.mark.parametrize("text", OWN, ids=["mathtext", "rotated-90", "rotated-30"])
def test_mathtext_and_rotated_text_are_matplotlibs_own(text):
    (ink_mpl, _), (ink_fast, _) = _both(text)
    assert ink_mpl.sum() > 0 and np.array_equal(ink_fast, ink_mpl)


def test_a_string_drawn_again_is_the_same_bitmap():
    fig = new_figure((4, 3), 100)
    for x in (0.1, 0.6):  # whole pixels apart: 0.5 x 400 px
        fig.text(x, 0.5, "x23 feasible", fontsize=7)
    fig.canvas.draw()
    ink = 255.0 - np.asarray(fig.canvas.buffer_rgba())[..., :3].mean(axis=2)
    left, right = ink[:, :200], ink[:, 200:]
    assert left.sum() > 0 and np.array_equal(left, right)
