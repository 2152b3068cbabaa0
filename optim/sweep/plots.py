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
"""

from __future__ import annotations

from pathlib import Path

from optim.design.paper import PAPER_CELL_ID, PAPER_DISTANCE_KM, PAPER_PANEL_AREA_CM2, paper_designs
from optim.sweep.spec import catalogs

#: Scenario panels per page of a front figure (6 columns x 5 rows) [-].
PANELS_PER_PAGE = 30
#: Most background design points drawn per panel (a deterministic thinning) [-].
MAX_CLOUD_POINTS = 2000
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


def _thin(frame):
    return frame if len(frame) <= MAX_CLOUD_POINTS else frame.iloc[::-(-len(frame) // MAX_CLOUD_POINTS)]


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
    import matplotlib

    matplotlib.use("Agg")

    values = spec.scenario_values()
    ok = designs[designs["feasible"].astype(bool)]
    unpriced = ok[ok["cost_usd"].isna()]
    numbers = ok[["scenario_id", "tjt_h", "cost_usd", "e_a2g_J"]]  # text columns cost time in every take
    by_scenario = {sid: g for sid, g in numbers.groupby("scenario_id", sort=False)}
    fronts = {kind: {sid: g.sort_values("tjt_h", kind="stable") for sid, g in front[front["front"] == kind]
                     .groupby("scenario_id", sort=False)} for _, _, kind, _, _ in _KINDS}
    drones, _ = catalogs(spec)
    marks = {p: paper_designs(p, spec.model, drones).dropna(subset=["tjt_h"]) for p in (0.0, 0.2)}
    excluded = _excluded_note(unpriced)
    files = []
    for base, ycol, kind, ylabel, word in _KINDS:
        scale = 1e-3 if ycol == "e_a2g_J" else 1.0
        log_y = ycol == "cost_usd"
        xlim = _limits(ok["tjt_h"], True)
        ylim = _limits((ok[ycol].dropna() * scale), log_y)
        pages = _pages(len(values))
        for page, ids in enumerate(pages):
            name = _page_name(base, page)
            title = (f"{word} versus TJT per scenario, front '{kind}'"
                     + (f" (page {page + 1} of {len(pages)}: scenarios {ids.start}-{ids.stop - 1} of "
                        f"{len(values)})" if len(pages) > 1 else ""))
            _draw_page(spec, values, ids, by_scenario, fronts[kind], marks, out_dir, name, title, ycol, ylabel,
                       scale, log_y, xlim, ylim, excluded)
            files.append(name)
    files.append(_plot_cost_distance(spec, values, front, out_dir))
    return files


def _excluded_note(unpriced):
    """What the figures leave out, one line [-]."""
    if len(unpriced) == 0:
        return "not drawn: infeasible designs"
    names = sorted(unpriced["drone"].astype(str).unique())
    shown = ", ".join(names[:3]) + (", ..." if len(names) > 3 else "")
    return (f"not drawn: infeasible designs; not on any front: {len(unpriced)} feasible designs of drones without a "
            f"price ({shown}): no cost, drawn as x in the E_A2G figures")


def _draw_page(spec, values, ids, by_scenario, fronts, marks, out_dir, name, title, ycol, ylabel, scale, log_y,
               xlim, ylim, excluded):
    import matplotlib.pyplot as plt

    from optim.io import save_figure

    cols = min(6, len(ids))
    rows = -(-len(ids) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.9 * cols + 0.6, 2.3 * rows + 1.3), squeeze=False,
                             sharex=True, sharey=True)
    handles = {}
    ax0 = axes.flat[0]
    ax0.set_xscale("log")
    if log_y:
        ax0.set_yscale("log")
    if xlim is not None:
        ax0.set_xlim(*xlim)
    if ylim is not None:
        ax0.set_ylim(*ylim)
    for ax in axes.flat:  # the limits are shared and set: drawing need not autoscale each artist
        ax.set_autoscale_on(False)
    for ax, sid in zip(axes.flat, ids):
        mine = by_scenario.get(sid)
        f = fronts.get(sid)
        if mine is not None:
            cloud = _thin(mine[mine["cost_usd"].notna()])  # the front is drawn over its own designs
            if len(cloud):  # Line2D markers draw far faster than a scatter collection
                handles["feasible designs (a known price)"] = ax.plot(
                    cloud["tjt_h"], cloud[ycol] * scale, ls="none", marker=".", ms=2, mew=0, color="0.75")[0]
            off = _thin(mine[mine["cost_usd"].isna()])
            if ycol != "cost_usd" and len(off):
                handles["drone without a price: not on the front"] = ax.plot(
                    off["tjt_h"], off[ycol] * scale, ls="none", marker="x", ms=2.5, mew=0.5, color="C1")[0]
        if f is not None and len(f):
            label = "front (pareto.csv)"
            if ycol == "cost_usd":
                handles[label] = ax.step(f["tjt_h"], f[ycol], where="post", color="C0", lw=1.2, marker="o", ms=3.5)[0]
            else:
                handles[label] = ax.plot(f["tjt_h"], f[ycol] * scale, ls="none", color="C0", marker="o", ms=3.5)[0]
            for r in f[f["ties"] > 1].itertuples():
                ax.annotate(f"x{r.ties}", (r.tjt_h, getattr(r, ycol) * scale), fontsize=6, color="C0",
                            xytext=(4, 1), textcoords="offset points")
        paper = _paper_marks(spec, values[sid])
        if paper is not None and ycol == "cost_usd" and len(marks[paper]):
            m = marks[paper]
            handles["paper Tables 8/9 (selection paper [1])"] = ax.scatter(
                m["tjt_h"], m["cost_usd_printed"], marker="*", s=70, color="C3", zorder=5)
        if mine is None:
            ax.text(0.5, 0.5, "no feasible design", ha="center", va="center", transform=ax.transAxes, fontsize=7)
        ax.text(0.5, 1.02, _title(values[sid]), transform=ax.transAxes, ha="center", va="bottom",
                fontsize=6.5)  # not set_title: placing a title measures the tick labels of every panel
        ax.tick_params(labelsize=6)
        ax.grid(True, alpha=0.3)
    for ax in axes.flat:
        _plain_log_ticks(ax)
    for ax in list(axes.flat)[len(ids):]:
        ax.set_visible(False)
    width, height = fig.get_size_inches()
    top = 1 - 0.95 / height  # fixed margins in inches: room for the title, legend and note (no tight_layout:
    fig.subplots_adjust(left=0.75 / width, right=1 - 0.15 / width, bottom=0.55 / height, top=top,  # it would
                        wspace=0.08, hspace=0.28)  # measure every tick of every panel, seconds per page)
    fig.supxlabel("TJT [h]", fontsize=8, y=0.1 / height, va="bottom")
    fig.supylabel(ylabel, fontsize=8, x=0.1 / width, ha="left")
    fig.suptitle(title, fontsize=9, y=1 - 0.1 / height, va="top")
    if handles:
        fig.legend(list(handles.values()), list(handles), loc="lower center", bbox_to_anchor=(0.5, top + 0.4 / height),
                   ncol=len(handles), fontsize=7, frameon=False)
    fig.text(0.5, top + 0.25 / height, excluded, ha="center", fontsize=6.5, color="0.3")
    save_figure(Path(out_dir) / name, fig, dpi=100)


def _plot_cost_distance(spec, values, front, out_dir):
    """fronts_cost_distance.png: the tjt-cost front points, cost against distance [-]."""
    import matplotlib.pyplot as plt
    import numpy as np
    import pandas as pd
    from matplotlib.colors import LogNorm

    from optim.io import save_figure

    name = "fronts_cost_distance.png"
    f = front[front["front"] == "tjt-cost"]
    fig, ax = plt.subplots(figsize=(8.5, 5.6))
    varying = [axis for axis, grid in spec.grid.items() if axis != "distance_km" and len(grid) > 1]
    if len(f):
        tjt = f["tjt_h"].to_numpy(float)
        norm = LogNorm(vmin=max(tjt.min(), 1e-6), vmax=max(tjt.max(), tjt.min() * 1.01, 1e-6))
        points = ax.scatter(f["distance_km"], f["cost_usd"], c=tjt, norm=norm, cmap="viridis", s=14, zorder=3,
                            lw=0, label="front design (colour: TJT)")
        fig.colorbar(points, ax=ax, label="TJT [h]")
        cheapest = f.loc[f.groupby("scenario_id", sort=True)["cost_usd"].idxmin()]
        group_of = pd.Series([_title(values[s], varying) if varying else "all scenarios"
                              for s in cheapest["scenario_id"]], index=cheapest.index)
        groups = list(dict.fromkeys(group_of))
        for k, group in enumerate(groups):
            rows = cheapest[group_of == group].sort_values("distance_km")
            own = k < MAX_GROUPS
            ax.plot(rows["distance_km"], rows["cost_usd"], color=f"C{k % 10}" if own else "0.7", lw=1.2 if own else 0.6,
                    zorder=2, label=(f"cheapest front design: {group}" if own else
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
    fig.tight_layout()
    save_figure(Path(out_dir) / name, fig, dpi=110)
    return name


def _plain_log_ticks(ax):
    """Plain-number major tick labels and no minor ticks on log axes (each costs time to lay out)."""
    from matplotlib.ticker import FuncFormatter, NullLocator

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
        if scale == "log":
            axis.set_major_formatter(fmt)
            axis.set_minor_locator(NullLocator())

