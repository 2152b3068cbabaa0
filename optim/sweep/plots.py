"""Figures of a sweep: per scenario, cost versus TJT and E_A2G versus TJT with the fronts.

Scenarios that match the selection paper's Tables 8/9 (D = 100 km, cell 25, 100 cm^2, payload 0 or
0.2 kg) carry the paper's designs as marks (:mod:`optim.design.paper`).
"""

from __future__ import annotations

from pathlib import Path

from optim.design.paper import PAPER_CELL_ID, PAPER_DISTANCE_KM, PAPER_PANEL_AREA_CM2, paper_designs
from optim.sweep.spec import catalogs

#: Most scenario panels drawn in the sweep's figures (the first ones by scenario_id) [-].
MAX_PANELS = 24
#: Most background design points drawn per panel [-].
MAX_CLOUD_POINTS = 5000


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


def _title(values):
    parts = [f"D {values['distance_km']:g} km", f"payload {values['payload_kg']:g} kg"]
    if values["max_tjt_h"] is not None:
        parts.append(f"TJT <= {values['max_tjt_h']:g} h")
    if values["budget_usd"] is not None:
        parts.append(f"<= {values['budget_usd']:g} USD")
    if values["min_energy_kJ"]:
        parts.append(f"E >= {values['min_energy_kJ']:g} kJ")
    if values["panel_area_cm2"] != 100.0:
        parts.append(f"{values['panel_area_cm2']:g} cm2")
    return ", ".join(parts)


def plot_fronts(spec, front, designs, out_dir):
    """Draw the per-scenario fronts (cost vs TJT, E_A2G vs TJT).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    front : pandas.DataFrame
        The sweep's fronts (pareto.csv content) [-].
    designs : pandas.DataFrame
        Feasible and infeasible designs (columns scenario_id, feasible, tjt_h, cost_usd,
        e_a2g_J) [-].
    out_dir : Path
        Output folder [-].

    Returns
    -------
    list of str
        Files written, relative to ``out_dir`` [-].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from optim.io import save_figure

    values = spec.scenario_values()
    ids = list(range(min(len(values), MAX_PANELS)))
    cols = min(4, len(ids))
    rows = -(-len(ids) // cols)
    ok = designs[designs["feasible"].astype(bool)]
    drones, cells = catalogs(spec)
    marks = {p: paper_designs(p, spec.model, drones) for p in (0.0, 0.2)}
    files = []
    for name, ycol, ylabel in (("fronts_cost_tjt.png", "cost_usd", "chain cost [USD]"),
                               ("fronts_energy_tjt.png", "e_a2g_J", "E_A2G per node [kJ]")):
        fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
        kind = "tjt-cost" if ycol == "cost_usd" else "tjt-cost-energy"
        scale = 1e-3 if ycol == "e_a2g_J" else 1.0
        for ax, sid in zip(axes.flat, ids):
            mine = ok[ok["scenario_id"] == sid]
            f = front[(front["front"] == kind) & (front["scenario_id"] == sid)].sort_values("tjt_h")
            if len(mine) > MAX_CLOUD_POINTS:  # a deterministic thinning of the background cloud
                mine = mine.iloc[::-(-len(mine) // MAX_CLOUD_POINTS)]
            if len(mine):
                ax.scatter(mine["tjt_h"], mine[ycol] * scale, s=4, color="0.8", label="feasible designs",
                           rasterized=True)
            if len(f):
                style = dict(color="C0", marker="o", ms=4, lw=1.5, label=f"front ({kind})")
                if ycol == "cost_usd":
                    ax.step(f["tjt_h"], f[ycol], where="post", **style)
                else:
                    ax.plot(f["tjt_h"], f[ycol] * scale, ls="none", **style)
            paper = _paper_marks(spec, values[sid])
            if paper is not None and ycol == "cost_usd":
                m = marks[paper].dropna(subset=["tjt_h"])
                ax.scatter(m["tjt_h"], m["cost_usd_printed"], marker="*", s=120, color="C3", zorder=5,
                           label=f"paper Table {'8' if paper == 0 else '9'}")
                for r in m.itertuples():
                    ax.annotate(f"{r.drone} n={r.hops}", (r.tjt_h, r.cost_usd_printed), fontsize=6,
                                xytext=(4, 4), textcoords="offset points")
            if len(mine) == 0:
                ax.text(0.5, 0.5, "no feasible design", ha="center", va="center", transform=ax.transAxes)
            elif ycol == "cost_usd":
                ax.set_xscale("log")
                ax.set_yscale("log")
            else:
                ax.set_xscale("log")
            ax.set_title(_title(values[sid]), fontsize=8)
            ax.set_xlabel("TJT [h]", fontsize=8)
            ax.set_ylabel(ylabel, fontsize=8)
            ax.tick_params(labelsize=7)
            _plain_log_ticks(ax)
            ax.grid(True, which="both", alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6, loc="best")
        for ax in list(axes.flat)[len(ids):]:
            ax.set_visible(False)
        shown = "" if len(ids) == len(values) else f" (first {len(ids)} of {len(values)} scenarios)"
        fig.suptitle(f"{'Cost' if ycol == 'cost_usd' else 'E_A2G'} versus TJT per scenario{shown}", fontsize=10)
        fig.tight_layout()
        save_figure(Path(out_dir) / name, fig, dpi=110)
        plt.close(fig)
        files.append(name)
    return files


def _plain_log_ticks(ax):
    """Plain-number major tick labels and no minor labels on log axes."""
    from matplotlib.ticker import FuncFormatter, NullFormatter

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
        if scale == "log":
            axis.set_major_formatter(fmt)
            axis.set_minor_formatter(NullFormatter())
