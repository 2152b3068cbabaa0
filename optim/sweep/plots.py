"""Figures of a sweep: every scenario's fronts on shared axes, and the fronts' cost against distance.

- ``fronts_cost_tjt.png`` (then ``fronts_cost_tjt-p2.png``, ... when there are more than
  :data:`PANELS_PER_PAGE` scenarios): one panel per scenario, chain cost against TJT, the
  ``tjt-cost`` front over the cloud of the other feasible designs;
- ``fronts_energy_tjt.png`` (paged alike): E_A2G per node against TJT with the
  ``tjt-cost-energy`` front, and the feasible designs of drones without a price (left out of
  every front) marked as such;
- ``fronts_cost_distance.png``: every ``tjt-cost`` front point, cost against distance,
  coloured by TJT, with a line through the cheapest front design of each scenario group.

Every page of a kind shares its axes' limits, so panels and pages compare at a glance. A front
point that stands for several exactly tied designs (pareto.csv ``ties``) is labelled with the
count. Scenarios that match the selection paper's Tables 8/9 (D = 100 km, cell 25, 100 cm^2,
payload 0 or 0.2 kg) carry the paper's designs as marks (:mod:`optim.design.paper`).

Drawn for speed, in one process: one figure per page shape drawn again for every page, its panel
artists made once (:class:`_Sheet`); tick values computed once from the shared limits and labelled
on the outer panels only; fixed margins (no layout engine); text drawn a string at a time
(:mod:`optim.fast_agg`); each page compressed to PNG in a worker thread while the next is drawn
(:class:`_PageWriter`).
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

from optim.design.paper import PAPER_CELL_ID, PAPER_DISTANCE_KM, PAPER_PANEL_AREA_CM2, paper_designs
from optim.sweep.spec import catalogs

#: Scenario panels per page of a front figure (6 columns x 5 rows) [-].
PANELS_PER_PAGE = 30
#: Most background design points drawn per panel (a deterministic thinning) [-].
MAX_CLOUD_POINTS = 2000
#: Length of the tick marks of the scenario panels [pt].
_TICK_POINTS = 3.5
#: Resolution of the PNG files [dots per inch].
DPI = 100
#: PNG writer options: zlib's fastest level (files about 40 % larger than at its default level 6,
#: compressed in three quarters of the time; pixels the same) [-].
PNG_OPTIONS = {"compress_level": 1}
#: Most scenario groups given their own colour and legend entry in the cost-distance figure [-].
MAX_GROUPS = 10

_KINDS = (("fronts_cost_tjt", "cost_usd", "tjt-cost", "chain cost [USD]", "Cost"),
          ("fronts_energy_tjt", "e_a2g_J", "tjt-cost-energy", "E_A2G per node [kJ]", "E_A2G"))


def _paper_marks(spec, values):
    """Payload of the paper's table the scenario matches, or None."""
    if abs(values["distance_km"] - PAPER_DISTANCE_KM) > 1e-9 or values["panel_area_cm2"] != PAPER_PANEL_AREA_CM2:
        return None
    if spec.cell_ids is not None and PAPER_CELL_ID not in spec.cell_ids:
        return None
    for payload in (0.0, 0.2):
        if abs(values["payload_kg"] - payload) < 1e-12:
            return payload
    return None


def _title(values, axes=None):
    """A scenario's values, the axes in ``axes`` only (default: all that are set) [-]."""
    parts = {"distance_km": f"D {values['distance_km']:g} km", "payload_kg": f"payload {values['payload_kg']:g} kg"}
    if values["max_tjt_h"] is not None:
        parts["max_tjt_h"] = f"TJT <= {values['max_tjt_h']:g} h"
    if values["budget_usd"] is not None:
        parts["budget_usd"] = f"<= {values['budget_usd']:g} USD"
    if values["min_energy_kJ"]:
        parts["min_energy_kJ"] = f"E >= {values['min_energy_kJ']:g} kJ"
    if values["panel_area_cm2"] != 100.0 or (axes is not None and "panel_area_cm2" in axes):
        parts["panel_area_cm2"] = f"{values['panel_area_cm2']:g} cm2"
    return ", ".join(text for axis, text in parts.items() if axes is None or axis in axes)


def _pages(n):
    return [range(k, min(k + PANELS_PER_PAGE, n)) for k in range(0, n, PANELS_PER_PAGE)]


def _page_name(base, page):
    return f"{base}.png" if page == 0 else f"{base}-p{page + 1}.png"


def _limits(values, log):
    """Shared (lo, hi) of a column over every panel, padded; None when there is nothing [-]."""
    import numpy as np

    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)] if log else v[np.isfinite(v)]
    if v.size == 0:
        return None
    lo, hi = float(v.min()), float(v.max())
    if log:
        return lo / 1.3, hi * 1.3
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi) * 0.05, 1.0)
    return lo - pad, hi + pad


def plot_fronts(spec, front, designs, out_dir):
    """Draw the sweep's figures (see the module documentation).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    front : pandas.DataFrame
        The sweep's fronts (pareto.csv content, ``ties`` included) [-].
    designs : pandas.DataFrame
        Designs (columns scenario_id, feasible, tjt_h, cost_usd, e_a2g_J, drone) [-].
    out_dir : Path
        Output folder [-].

    Returns
    -------
    list of str
        Files written, relative to ``out_dir`` [-].
    """
    values = spec.scenario_values()
    ok = designs[designs["feasible"].astype(bool)]
    unpriced = ok[ok["cost_usd"].isna()]
    clouds = _per_scenario(ok, ["tjt_h", "cost_usd", "e_a2g_J"])
    drones, _ = catalogs(spec)
    marks = {p: paper_designs(p, spec.model, drones).dropna(subset=["tjt_h"]) for p in (0.0, 0.2)}
    excluded = _excluded_note(unpriced)
    with _collector_paused(), _PageWriter() as writer:
        files = _draw_pages(spec, values, ok, clouds, front, marks, excluded, out_dir, writer)
        files.append(_plot_cost_distance(spec, values, front, out_dir, writer))
    return files


@contextmanager
def _collector_paused():
    """Python's cyclic garbage collector off while drawing, back as it was after.

    Drawing makes many short-lived objects, each batch triggering collections that walk the whole
    heap (the sweep's tables included): about a tenth of the drawing time. The cycles made meanwhile
    are collected after.
    """
    import gc

    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _draw_pages(spec, values, ok, clouds, front, marks, excluded, out_dir, writer):
    """Draw every page of both front figures, one :class:`_Sheet` per page shape; return the file names [-]."""
    files, sheets = [], {}
    for base, ycol, kind, ylabel, word in _KINDS:
        scale = 1e-3 if ycol == "e_a2g_J" else 1.0
        log_y = ycol == "cost_usd"
        xlim = _limits(ok["tjt_h"], True)
        ylim = _limits((ok[ycol].dropna() * scale), log_y)
        fronts = _per_scenario(front[front["front"] == kind].sort_values(["scenario_id", "tjt_h"], kind="stable"),
                               ["tjt_h", ycol, "ties"])
        pages = _pages(len(values))
        for page, ids in enumerate(pages):
            name = _page_name(base, page)
            title = (f"{word} versus TJT per scenario, front '{kind}'"
                     + (f" (page {page + 1} of {len(pages)}: scenarios {ids.start}-{ids.stop - 1} of "
                        f"{len(values)})" if len(pages) > 1 else ""))
            cols = min(6, len(ids))
            shape = (-(-len(ids) // cols), cols)
            sheet = sheets.get(shape) or sheets.setdefault(shape, _Sheet(*shape))
            _draw_page(sheet, spec, values, ids, clouds, fronts, marks, title, ycol, ylabel, scale, log_y, xlim, ylim,
                       excluded)
            writer.save(Path(out_dir) / name, sheet.fig)
            files.append(name)
    return files


def _per_scenario(table, columns):
    """Scenario id -> {column: float array} of the rows of ``table``, in their order [-]."""
    import numpy as np

    sid = table["scenario_id"].to_numpy()
    order = np.argsort(sid, kind="stable")
    arrays = {c: table[c].to_numpy(dtype=float)[order] for c in columns}  # no text columns: numbers only
    ids, starts = np.unique(sid[order], return_index=True)
    stops = np.append(starts[1:], len(order))
    return {int(s): {c: v[a:b] for c, v in arrays.items()} for s, a, b in zip(ids, starts, stops)}


def _excluded_note(unpriced):
    """What the figures leave out, one line [-]."""
    if len(unpriced) == 0:
        return "not drawn: infeasible designs"
    names = sorted(unpriced["drone"].astype(str).unique())
    shown = ", ".join(names[:3]) + (", ..." if len(names) > 3 else "")
    return (f"not drawn: infeasible designs; not on any front: {len(unpriced)} feasible designs of drones without a "
            f"price ({shown}): no cost, drawn as x in the E_A2G figures")


def _thin(n):
    """Slice keeping at most MAX_CLOUD_POINTS of ``n`` points, evenly (a deterministic thinning) [-]."""
    return slice(None, None, -(-n // MAX_CLOUD_POINTS)) if n > MAX_CLOUD_POINTS else slice(None)


def _draw_page(sheet, spec, values, ids, clouds, fronts, marks, title, ycol, ylabel, scale, log_y, xlim, ylim,
               excluded):
    """Give ``sheet`` the panels of scenarios ``ids`` (``clouds``/``fronts`` from :func:`_per_scenario`).

    ``ycol`` is drawn times ``scale`` on a log (``log_y``) or linear axis within the shared ``xlim`` and
    ``ylim``; ``title``, ``ylabel`` and ``excluded`` are the page's texts [-].
    """
    import numpy as np

    sheet.clear()
    sheet.frame(len(ids), log_y, xlim, ylim)
    handles = {}
    for panel, sid in zip(sheet.panels, ids):
        mine, f = clouds.get(sid), fronts.get(sid)
        for line in (panel.cloud, panel.off, panel.front, panel.paper):
            line.set_visible(False)
        if mine is not None:
            priced = ~np.isnan(mine["cost_usd"])
            x, y = mine["tjt_h"][priced], mine[ycol][priced] * scale  # the front is drawn over its own designs
            if x.size:  # Line2D markers draw far faster than a scatter collection
                keep = _thin(x.size)
                handles["feasible designs (a known price)"] = panel.show(panel.cloud, x[keep], y[keep])
            x, y = mine["tjt_h"][~priced], mine[ycol][~priced] * scale
            if ycol != "cost_usd" and x.size:
                keep = _thin(x.size)
                handles["drone without a price: not on the front"] = panel.show(panel.off, x[keep], y[keep])
        panel.empty.set_text("" if mine is not None else "no feasible design")
        if f is not None and f["tjt_h"].size:
            x, y, ties = f["tjt_h"], f[ycol] * scale, f["ties"]
            panel.front.set_drawstyle("steps-post" if ycol == "cost_usd" else "default")
            panel.front.set_linestyle("-" if ycol == "cost_usd" else "none")
            handles["front (pareto.csv)"] = panel.show(panel.front, x, y)
            sheet.drawn += [panel.ax.text(x[i], y[i], f"x{int(ties[i])}", transform=panel.beside, fontsize=6,
                                          color="C0") for i in np.flatnonzero(ties > 1)]
        paper = _paper_marks(spec, values[sid])
        if paper is not None and ycol == "cost_usd" and len(marks[paper]):
            m = marks[paper]
            handles["paper Tables 8/9 (selection paper [1])"] = panel.show(
                panel.paper, m["tjt_h"].to_numpy(), m["cost_usd_printed"].to_numpy())
        panel.title.set_text(_title(values[sid]))
    height = sheet.fig.get_size_inches()[1]
    sheet.ylabel.set_text(ylabel)
    sheet.suptitle.set_text(title)
    sheet.note.set_text(excluded)
    if handles:
        sheet.legend = sheet.fig.legend(list(handles.values()), list(handles), loc="lower center",
                                        bbox_to_anchor=(0.5, sheet.top + 0.4 / height), ncol=len(handles),
                                        fontsize=7, frameon=False)


class _PageWriter:
    """Writes each drawn page to its PNG file in a worker thread while the next page is drawn.

    The page is drawn here (Agg), its pixels copied (the next page draws over the buffer); the
    thread compresses and writes them, the file written atomically (:func:`optim.io.atomic_path`):
    the same bytes ``savefig`` writes. zlib releases the GIL, so the compression overlaps the next
    page's drawing. Leaving the ``with`` block waits for every write and raises the first error.
    """

    def __enter__(self):
        from concurrent.futures import ThreadPoolExecutor

        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="optim-png")
        self._writes = []
        return self

    def save(self, path, figure):
        """Draw ``figure`` and queue its PNG at ``path`` [-]."""
        import numpy as np

        figure.canvas.draw()
        pixels = np.array(figure.canvas.buffer_rgba())  # a copy: the next page draws over the buffer
        self._writes.append(self._pool.submit(_write_png, path, pixels, figure.dpi))

    def __exit__(self, *exc):
        self._pool.shutdown(wait=True)  # on an error too: no write left running, each whole or not at all
        if exc[0] is None:
            for write in self._writes:
                write.result()
        return False


def _write_png(path, pixels, dpi):
    """Write RGBA ``pixels`` to ``path`` as a PNG, atomically [-]."""
    from matplotlib.image import imsave

    from optim.io import atomic_path

    with atomic_path(path) as tmp:
        imsave(tmp, memoryview(pixels), format="png", origin="upper", dpi=dpi, pil_kwargs=dict(PNG_OPTIONS))


def _ticks(lim, log):
    """Major tick values inside ``lim``, computed once for every panel of a kind [-]."""
    import numpy as np
    from matplotlib.ticker import LogLocator, MaxNLocator

    if lim is None:
        return np.array([])
    lo, hi = min(lim), max(lim)
    locator = LogLocator(numticks=6) if log else MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10])
    values = np.asarray(locator.tick_values(lo, hi), dtype=float)
    values = values[(values >= lo) & (values <= hi)]
    for subs in ((1.0, 2.0, 5.0), np.arange(1.0, 10.0)):  # less than a decade shown: 1-2-5, then every digit
        if not log or values.size >= 2:
            break
        values = np.asarray(LogLocator(subs=subs, numticks=12).tick_values(lo, hi), dtype=float)
        values = values[(values >= lo) & (values <= hi)]
    return values


class _Panel:
    """The artists of one scenario panel, made once and given new data on every page."""

    def __init__(self, ax, fig, tick_pad):
        """Artists of ``ax`` in ``fig``; tick labels ``tick_pad`` beyond the axes [pt]."""
        from matplotlib.collections import LineCollection
        from matplotlib.lines import Line2D
        from matplotlib.markers import TICKDOWN, TICKLEFT
        from matplotlib.transforms import ScaledTranslation, offset_copy

        self.ax = ax
        ax.set_autoscale_on(False)  # the limits are shared and set: drawing need not autoscale each artist
        ax.set_xscale("log")
        self.no_axis_ticks()
        for hidden in (ax.xaxis, ax.yaxis, ax.patch):  # nothing to draw on these (white on white for the patch,
            hidden.set_visible(False)  # which still clips): skipping them saves about a fifth of a page
        self.along_x, self.along_y = ax.get_xaxis_transform(), ax.get_yaxis_transform()  # data x / axes y, back
        self.below = self.along_x + ScaledTranslation(0, -tick_pad / 72, fig.dpi_scale_trans)
        self.left = self.along_y + ScaledTranslation(-tick_pad / 72, 0, fig.dpi_scale_trans)
        self.beside = offset_copy(ax.transData, fig=fig, x=4, y=1, units="points")  # tie labels
        self.grid = ax.add_collection(LineCollection([], colors="#b0b0b0", linewidths=0.8, alpha=0.3, zorder=1.5),
                                      autolim=False)
        marks = dict(ls="none", ms=_TICK_POINTS, mew=0.8, color="k", clip_on=False)
        self.xmarks = ax.add_line(Line2D([], [], transform=self.along_x, marker=TICKDOWN, **marks))
        self.ymarks = ax.add_line(Line2D([], [], transform=self.along_y, marker=TICKLEFT, **marks))
        self.cloud = ax.add_line(Line2D([], [], ls="none", marker=".", ms=2, mew=0, color="0.75"))
        self.off = ax.add_line(Line2D([], [], ls="none", marker="x", ms=2.5, mew=0.5, color="C1"))
        self.front = ax.add_line(Line2D([], [], color="C0", lw=1.2, marker="o", ms=3.5))
        self.paper = ax.add_line(Line2D([], [], ls="none", marker="*", ms=70 ** 0.5, mew=1.0, color="C3", zorder=5))
        self.empty = ax.text(0.5, 0.5, "", ha="center", va="center", transform=ax.transAxes, fontsize=7)
        self.title = ax.text(0.5, 1.02, "", transform=ax.transAxes, ha="center", va="bottom",
                             fontsize=6.5)  # not set_title: placing a title measures the tick labels

    def no_axis_ticks(self):
        """No matplotlib ticks on either axis (a new scale brings its own locators)."""
        from matplotlib.ticker import NullLocator

        for axis in (self.ax.xaxis, self.ax.yaxis):
            axis.set_major_locator(NullLocator())
            axis.set_minor_locator(NullLocator())

    @staticmethod
    def show(line, x, y):
        """Give ``line`` its data and show it; returns it (a legend handle) [-]."""
        line.set_data(x, y)
        line.set_visible(True)
        return line


class _Sheet:
    """A figure of ``rows`` x ``cols`` scenario panels, drawn again for every page of that shape.

    The axes and their artists (:class:`_Panel`), titles and figure texts are made once; a page gives
    them new data and adds only its tick and tie labels. No axis ticks: the tick values are computed
    once from the shared limits (:func:`_ticks`) and drawn as one grid collection and one line of
    tick marks per panel, labelled on the outer panels (left column, lowest panel of each column).
    No pyplot, no layout engine (fixed margins in inches), text drawn one string at a time
    (:mod:`optim.fast_agg`).
    """

    def __init__(self, rows, cols):
        from optim.fast_agg import new_figure

        self.rows, self.cols = rows, cols
        self.fig = fig = new_figure((2.9 * cols + 0.6, 2.3 * rows + 1.3), dpi=DPI)
        width, height = fig.get_size_inches()
        self.top = top = 1 - 0.95 / height  # room for the title, legend and note
        axes = fig.subplots(rows, cols, squeeze=False, gridspec_kw=dict(
            left=0.75 / width, right=1 - 0.15 / width, bottom=0.55 / height, top=top, wspace=0.08, hspace=0.28))
        self.panels = [_Panel(ax, fig, _TICK_POINTS + 2.0) for ax in axes.flat]
        fig.supxlabel("TJT [h]", fontsize=8, y=0.1 / height, va="bottom")
        self.ylabel = fig.supylabel("", fontsize=8, x=0.1 / width, ha="left")
        self.suptitle = fig.suptitle("", fontsize=9, y=1 - 0.1 / height, va="top")
        self.note = fig.text(0.5, top + 0.25 / height, "", ha="center", fontsize=6.5, color="0.3")
        self.legend = None
        self.drawn = []  # the tick and tie labels of the last page, removed before the next

    def clear(self):
        """Remove the labels and the legend of the last page."""
        for artist in self.drawn:
            artist.remove()
        self.drawn = []
        if self.legend is not None:
            self.legend.remove()
            self.legend = None

    def frame(self, n, log_y, xlim, ylim):
        """Scales, limits, grid, tick marks and tick labels of the first ``n`` panels; the others hidden."""
        xticks, yticks = _ticks(xlim, True), _ticks(ylim, log_y)
        (x0, x1), (y0, y1) = xlim or (1.0, 10.0), ylim or ((1.0, 10.0) if log_y else (0.0, 1.0))
        grid = [[(x, y0), (x, y1)] for x in xticks] + [[(x0, y), (x1, y)] for y in yticks]
        for k, panel in enumerate(self.panels):
            ax = panel.ax
            ax.set_visible(k < n)
            if k >= n:
                continue
            if ax.get_yscale() != ("log" if log_y else "linear"):
                ax.set_yscale("log" if log_y else "linear")
                panel.no_axis_ticks()
            if ax.get_xlim() != (x0, x1) or ax.get_ylim() != (y0, y1):
                ax.set_xlim(x0, x1)
                ax.set_ylim(y0, y1)
            panel.grid.set_segments(grid)
            panel.xmarks.set_data(xticks, [0.0] * len(xticks))
            panel.ymarks.set_data([0.0] * len(yticks), yticks)
            if k + self.cols >= n:  # the lowest panel of its column
                self.drawn += [ax.text(x, 0, _plain(x), transform=panel.below, ha="center", va="top", fontsize=6)
                               for x in xticks]
            if k % self.cols == 0:
                self.drawn += [ax.text(0, y, _plain(y), transform=panel.left, ha="right", va="center", fontsize=6)
                               for y in yticks]


def _plot_cost_distance(spec, values, front, out_dir, writer):
    """fronts_cost_distance.png: the tjt-cost front points, cost against distance [-]."""
    import numpy as np
    import pandas as pd
    from matplotlib.colors import LogNorm
    from matplotlib.ticker import FixedLocator, FuncFormatter

    from optim.fast_agg import new_figure

    name = "fronts_cost_distance.png"
    f = front[front["front"] == "tjt-cost"]
    width, height = 8.5, 5.6
    fig = new_figure((width, height), dpi=110)
    left, bottom, right, top = 0.85 / width, 0.6 / height, 1 - 1.35 / width, 1 - 0.45 / height  # fixed margins [in]
    ax = fig.add_axes((left, bottom, right - left, top - bottom))
    varying = [axis for axis, grid in spec.grid.items() if axis != "distance_km" and len(grid) > 1]
    if len(f):
        tjt = f["tjt_h"].to_numpy(float)
        norm = LogNorm(vmin=max(tjt.min(), 1e-6), vmax=max(tjt.max(), tjt.min() * 1.01, 1e-6))
        points = ax.scatter(f["distance_km"].to_numpy(), f["cost_usd"].to_numpy(), c=tjt, norm=norm, cmap="viridis",
                            s=14, zorder=3, lw=0, label="front design (colour: TJT)")
        colorbar = fig.colorbar(points, cax=fig.add_axes((right + 0.3 / width, bottom, 0.2 / width, top - bottom)),
                                label="TJT [h]", ticks=_ticks((norm.vmin, norm.vmax), True),
                                format=FuncFormatter(_plain))  # plain numbers: no mathtext to lay out
        colorbar.minorticks_off()
        cheapest = f.loc[f.groupby("scenario_id", sort=True)["cost_usd"].idxmin()]
        group_of = pd.Series([_title(values[s], varying) if varying else "all scenarios"
                              for s in cheapest["scenario_id"]], index=cheapest.index)
        groups = list(dict.fromkeys(group_of))
        for k, group in enumerate(groups):
            rows = cheapest[group_of == group].sort_values("distance_km")
            own = k < MAX_GROUPS
            ax.plot(rows["distance_km"].to_numpy(), rows["cost_usd"].to_numpy(), color=f"C{k % 10}" if own else "0.7",
                    lw=1.2 if own else 0.6, zorder=2, label=(
                        f"cheapest front design: {group}" if own else
                        (f"... {len(groups) - MAX_GROUPS} more groups (grey)" if k == MAX_GROUPS else None)))
        ties = int((f["ties"] - 1).sum()) if "ties" in f else 0
        note = (f"{len(f)} front rows of {f['scenario_id'].nunique()} scenarios"
                + (f" standing for {len(f) + ties} designs (exact ties collapsed)" if ties else ""))
        ax.text(0.01, 0.99, note, transform=ax.transAxes, va="top", fontsize=7, color="0.3")
        ax.set_xscale("log" if np.nanmin(f["distance_km"]) > 0 and f["distance_km"].nunique() > 2 else "linear")
        ax.set_yscale("log")
        ax.legend(fontsize=7, loc="lower right")
    else:
        ax.text(0.5, 0.5, "no front design in any scenario", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("chain length D [km]")
    ax.set_ylabel("chain cost [USD]")
    ax.set_title("Front of cost versus TJT ('tjt-cost'): cost against distance, every scenario", fontsize=10)
    ax.grid(True, alpha=0.3)
    _plain_log_ticks(ax)
    distances = np.unique(f["distance_km"].to_numpy(float))
    if 0 < distances.size <= 8:  # few chain lengths: a tick at each
        ax.xaxis.set_major_locator(FixedLocator(distances))
        ax.xaxis.set_major_formatter(FuncFormatter(_plain))
    writer.save(Path(out_dir) / name, fig)
    return name


def _plain(value, _=None):
    """A tick label: the plain number [-]."""
    return f"{value:g}"


def _plain_log_ticks(ax):
    """Fixed plain-number major ticks (:func:`_ticks` of the current limits) and no minor ticks on log axes."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    for axis, scale, lim in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()), (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
        if scale == "log":
            axis.set_major_locator(FixedLocator(_ticks(lim, True)))
            axis.set_major_formatter(FuncFormatter(_plain))
            axis.set_minor_locator(NullLocator())
