"""Agg figures that draw each text string in one FreeType call (import where a figure is drawn).

matplotlib 3.11's Agg renderer places and rasterises text one glyph at a time in Python, about
0.1 ms a glyph: the scenario panels of a sweep, with a title each, spent most of their drawing
time there. :func:`new_figure` gives a :class:`matplotlib.figure.Figure` on an Agg canvas whose
renderer lays out a string and rasterises it in one call (``FT2Font.set_text`` and
``draw_glyphs_to_bitmap``, the path matplotlib's Agg renderer took before 3.11), then composites it
like any text (``draw_text_image``); a string drawn again in the same font (a tick label, a title
on the next page) reuses its bitmap, and so does drawing a string measured for its layout. Sizes
and positions are matplotlib's own; rotated text, mathtext, TeX and a matplotlib without the call
are drawn by matplotlib's renderer. The figure belongs to no pyplot figure manager:
nothing to close, and it may be drawn again after a save.
"""

from __future__ import annotations

import matplotlib as mpl
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg, get_hinting_flag
from matplotlib.figure import Figure
from matplotlib.ft2font import FT2Font

#: Whether this matplotlib can rasterise a whole string in one call (else its own text drawing) [-].
_FAST = all(hasattr(FT2Font, name) for name in ("set_text", "draw_glyphs_to_bitmap", "get_image", "get_bitmap_offset")) \
    and hasattr(RendererAgg, "_prepare_font")


class _Renderer(RendererAgg):
    """RendererAgg whose plain text is laid out and rasterised once per string, font and size."""

    #: Most string bitmaps kept per renderer [-].
    MAX_CACHED = 4096

    def __init__(self, width, height, dpi):
        super().__init__(width, height, dpi)
        self._bitmaps = {}

    def _bitmap(self, s, prop, antialiased):
        """(coverage image, x and y offset [px], descent [px], width [px], height [px]) of a string."""
        key = (s, tuple(prop.get_family()), prop.get_style(), prop.get_variant(), prop.get_weight(),
               prop.get_stretch(), prop.get_size_in_points(), prop.get_file(), bool(antialiased))
        bitmap = self._bitmaps.get(key)
        if bitmap is None:
            font = self._prepare_font(prop)
            font.set_text(s, 0, flags=get_hinting_flag())  # unrotated: the layout is measured, and drawn, at 0
            font.draw_glyphs_to_bitmap(antialiased=bool(antialiased))
            (xo, yo), (w, h) = font.get_bitmap_offset(), font.get_width_height()
            bitmap = (font.get_image(), xo / 64.0, yo / 64.0, font.get_descent() / 64.0, w / 64.0, h / 64.0)
            if len(self._bitmaps) >= self.MAX_CACHED:
                self._bitmaps.clear()
            self._bitmaps[key] = bitmap
        return bitmap

    def get_text_width_height_descent(self, s, prop, ismath):
        if ismath or not _FAST:  # mathtext and TeX: matplotlib's own
            return super().get_text_width_height_descent(s, prop, ismath)
        _, _, _, descent, w, h = self._bitmap(s, prop, mpl.rcParams["text.antialiased"])
        return w, h, descent  # measured when first laid out: drawing it reuses the bitmap

    def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if ismath or not _FAST or angle % 360:  # rotated: matplotlib rotates each glyph, not a bitmap
            return super().draw_text(gc, x, y, s, prop, angle, ismath=ismath, mtext=mtext)
        image, xo, yo, descent, _, _ = self._bitmap(s, prop, gc.get_antialiased())
        self._renderer.draw_text_image(image, round(x + xo), round(y + yo + descent) + 1, 0, gc)
        return None


class _Canvas(FigureCanvasAgg):
    """FigureCanvasAgg drawing through :class:`_Renderer` (kept while size and dpi stay)."""

    def get_renderer(self):
        w, h = self.get_width_height(physical=True)
        key = w, h, self.figure.dpi
        if self._lastKey != key:
            self.renderer = _Renderer(w, h, self.figure.dpi)
            self._lastKey = key
        return self.renderer


def new_figure(figsize, dpi=100):
    """A figure on the fast-text Agg canvas.

    Parameters
    ----------
    figsize : tuple of float
        Width and height [in].
    dpi : float
        Resolution the figure is laid out at (save at the same to keep the renderer) [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
        The figure, its canvas attached [-].
    """
    figure = Figure(figsize=figsize, dpi=dpi)
    _Canvas(figure)
    return figure
