"""Cost versus total journey time: Pareto fronts over chain length and payload.

Runs the sweep of ``studies/specs/cost_vs_tjt.toml`` (every bundled drone and cell, stock
batteries, the panel area a continuous decision in [5, 2500] cm^2 with its catalog mass and price,
D = 25-200 km, payload 0 and 0.2 kg) and traces each (D, payload) front by the epsilon-constraint
method: for every TJT limit of the spec the cheapest chain that meets it (objective ``cost``,
solved exactly in panel area and battery per drone, cell and n by
:mod:`optim.design.search_panel`). It writes, under its output folder only (default
``studies/output/cost_vs_tjt/``):

- ``sweep/``: the sweep itself (designs.parquet, pareto.csv, per-scenario figures, manifest.json);
- ``cost_vs_tjt.png``: the headline figure, cost versus TJT at payload 0 and 0.2 kg for every D,
  with the designs of Tables 8 and 9 of the selection paper [1] marked (computed under the
  paper's panel model: 100 cm^2, no panel mass);
- ``best_per_drone.csv``: per scenario (D, payload, TJT limit) and priced drone its cheapest
  feasible design (the points of the figure), with ``on_front`` (non-dominated in its (D,
  payload) over every TJT limit);
- ``front.csv``: the distinct designs of ``best_per_drone.csv`` on their (D, payload) front, fastest first;
- ``study.json``: the spec's path and SHA-256, and whether ``--small`` was given;
- ``findings.md``: what the fronts say, next to the figure.

Run ``python studies/cost_vs_tjt.py [--out DIR] [--small]`` or ``optim study cost-vs-tjt``.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

HERE = Path(__file__).resolve().parent
SPEC = HERE / "specs" / "cost_vs_tjt.toml"
DEFAULT_OUT = HERE / "output" / "cost_vs_tjt"
#: Payloads of the headline figure [kg].
FIGURE_PAYLOADS = (0.0, 0.2)
#: The reduced spec of ``small=True`` (seconds).
SMALL_SPEC = """\
# Reduced cost-vs-tjt sweep (optim study cost-vs-tjt --small).
[grid]
distance_km = [25, 100]
payload_kg = [0, 0.2]
max_tjt_h = [12, 100]

[model]
objective = "cost"
panel_area_range_cm2 = [5, 2500]
max_hops = 60

[catalogs]
drone_ids = {drone_ids}
cell_ids = [1, 25]

[run]
chunk_size = 2
"""


def _small_drone_ids():
    from optim import catalog
    from optim.design import paper

    d = catalog.drones()
    names = {r[2] for r in paper.PAPER_DESIGNS}
    ids = set(d.loc[d["model"].isin(names), "drone_id"].tolist()) | set(d["drone_id"].head(8).tolist())
    return sorted(int(i) for i in ids)


def best_per_drone(designs):
    """Cheapest feasible priced design of every drone per scenario, and whether it is on its front.

    Parameters
    ----------
    designs : pandas.DataFrame
        designs.parquet of the sweep [-].

    Returns
    -------
    pandas.DataFrame
        Columns scenario_id [-], distance_km [km], payload_kg [kg], max_tjt_h [h], drone [-],
        cell_id [-], hops [-], panel_area_cm2 [cm2], panel_binding [-], tjt_h [h], cost_usd [USD],
        e_a2g_J [J], on_front [-] (non-dominated in (min tjt_h, min cost_usd) among the rows of
        the same distance and payload, every TJT limit together), sorted by scenario and cost [-].
    """
    from optim.design.pareto import nondominated_mask

    ok = designs[designs["feasible"] & designs["cost_usd"].notna()]
    ok = ok.sort_values(["scenario_id", "drone", "cost_usd", "tjt_h", "cell_id", "hops"], kind="mergesort")
    best = ok.drop_duplicates(["scenario_id", "drone"], keep="first")
    best = best[["scenario_id", "distance_km", "payload_kg", "max_tjt_h", "drone", "cell_id", "hops",
                 "panel_area_cm2", "panel_binding", "tjt_h", "cost_usd", "e_a2g_J"]].copy()
    best["on_front"] = False
    for _, group in best.groupby(["distance_km", "payload_kg"]):
        # compared at 1e-6 h and 1e-6 USD: designs that sit on the same TJT limit differ only by rounding
        points = group[["tjt_h", "cost_usd"]].to_numpy(float).round(6)
        mask = nondominated_mask(points, ["min", "min"])
        best.loc[group.index[mask], "on_front"] = True
    return best.sort_values(["scenario_id", "cost_usd", "tjt_h", "drone"], kind="mergesort").reset_index(drop=True)


def front_designs(best):
    """The distinct non-dominated designs of every (D, payload), fastest first [-]."""
    f = best[best["on_front"]].copy()
    f["area_key"] = f["panel_area_cm2"].round(6)
    f = f.drop_duplicates(["distance_km", "payload_kg", "drone", "cell_id", "hops", "area_key"])
    return f.drop(columns="area_key").sort_values(["distance_km", "payload_kg", "tjt_h"]).reset_index(drop=True)


def figure(best, paper, path):
    """Draw the headline figure: cost versus TJT per payload, one colour per chain length.

    Parameters
    ----------
    best : pandas.DataFrame
        Output of :func:`best_per_drone` [-].
    paper : dict
        Payload [kg] -> :func:`optim.design.paper.paper_designs` table [-].
    path : Path
        PNG to write [-].
    """
    import matplotlib
    import numpy as np
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter, NullFormatter

    from optim.fast_agg import new_figure
    from optim.io import save_figure

    distances = sorted(best["distance_km"].unique())
    colours = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.9, max(len(distances), 1)))
    payloads = [p for p in FIGURE_PAYLOADS if np.isclose(best["payload_kg"], p).any()]
    width, height = max(9.0, 7.2 * len(payloads)), 6.6
    fig = new_figure((width, height), dpi=130)  # fixed margins [in], no layout engine: one draw, at the save
    axes = fig.subplots(1, max(len(payloads), 1), squeeze=False, sharey=True, gridspec_kw=dict(
        left=0.9 / width, right=1 - 0.2 / width, bottom=1.3 / height, top=1 - 1.0 / height, wspace=0.06))
    for ax, payload in zip(axes[0], payloads):
        here = best[np.isclose(best["payload_kg"], payload)]
        for colour, d in zip(colours, distances):
            g = here[here["distance_km"] == d]
            if g.empty:
                continue
            ax.scatter(g["tjt_h"], g["cost_usd"], s=14, color=colour, alpha=0.28, lw=0)
            f = g[g["on_front"]].sort_values("tjt_h")
            ax.step(f["tjt_h"], f["cost_usd"], where="post", color=colour, lw=2.0, alpha=0.9)
            ax.scatter(f["tjt_h"], f["cost_usd"], s=46, color=colour, edgecolor="black", lw=0.6, zorder=4)
        m = paper.get(payload)
        if m is not None and len(m):
            m = m.dropna(subset=["tjt_h"])
            table = m["table"].iloc[0]
            ax.scatter(m["tjt_h"], m["cost_usd_printed"], marker="*", s=300, facecolor="none", edgecolor="#d62728",
                       lw=1.4, zorder=6)
            ordered = m.sort_values("tjt_h").reset_index(drop=True)
            block = [f"selection paper, Table {table} (D = 100 km):"]
            for i, r in enumerate(ordered.itertuples(), 1):
                ax.annotate(str(i), (r.tjt_h, r.cost_usd_printed), xytext=(7, 5), textcoords="offset points",
                            fontsize=9, fontweight="bold", color="#8b0000")
                block.append(f"{i}  {r.drone}, n = {r.hops}: {r.cost_usd_printed:.0f} USD, {r.tjt_h:.1f} h")
            ax.text(0.02, 0.98, "\n".join(block), transform=ax.transAxes, va="top", ha="left", fontsize=8,
                    color="#8b0000", bbox=dict(boxstyle="round", facecolor="white", edgecolor="#d62728", alpha=0.9))
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(NullFormatter())
        ax.grid(True, which="major", alpha=0.35)
        ax.grid(True, which="minor", alpha=0.12)
        ax.set_xlabel("total journey time TJT [h]")
        ax.set_title(f"payload {payload:g} kg per drone", fontsize=11)
    axes[0][0].set_ylabel("chain cost [USD]")
    def lead(d):
        f = best[(best["distance_km"] == d) & best["on_front"]].sort_values(["tjt_h", "cost_usd"])
        names = list(dict.fromkeys(f["drone"].str.replace("Yuneec ", "", regex=False)))
        return ", ".join(names[:2]) + (" ..." if len(names) > 2 else "")

    handles = [Line2D([], [], color=c, marker="o", mec="black", lw=2, label=f"D = {d:g} km")
               for c, d in zip(colours, distances)]
    handles += [Line2D([], [], color="0.5", marker="o", ls="none", alpha=0.4, label="fastest design of each drone"),
                Line2D([], [], color="#d62728", marker="*", mec="black", ms=14, ls="none",
                       label="selection paper, Tables 8/9 (D = 100 km)", mfc="none")]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=9, frameon=False)
    fig.suptitle("Cost versus total journey time: Pareto fronts (lines) per chain length D\n"
                 "panel area and battery solved exactly for each design", fontsize=12, y=1 - 0.12 / height,
                 va="top")
    save_figure(path, fig, dpi=130, pil_kwargs={"compress_level": 1})


def findings(best, paper, manifest, spec_model=None, groups=None):
    """The text of findings.md; ``groups`` lists every (D [km], payload [kg]) of the sweep [-]."""
    import numpy as np

    counts, timings = manifest["counts"], manifest["timings_s"]
    model = spec_model or {}
    lo, hi = (a * 1e4 for a in model.get("panel_area_range", (np.nan, np.nan)))
    front = front_designs(best)
    lines = ["# Cost versus TJT with the panel as a decision: findings", "",
             f"Sweep: {counts['scenarios']} scenarios, {counts['designs_rows']} designs evaluated "
             f"({timings['total']:.1f} s in total, chunks {timings['chunks']:.1f} s); spec sha256 "
             f"`{manifest['sha256'][:12]}`.", "",
             f"Model: stock batteries; the panel area continuous in [{lo:g}, {hi:g}] cm^2 with the cell catalog's "
             "mass per area (3.6 kg/m^2 for most cells, derived) and price per area (4 USD per rated W, derived), "
             "the charging system's fixed part so that 100 cm^2 of cell 25 costs the paper's 100 USD; the panel "
             "is payload (it shortens the hop) and counts against the lift limit, or against 0.2 kg where a drone "
             "has none. Each point is the cheapest chain under one TJT limit of the spec (epsilon-constraint), "
             "solved exactly in area and battery. Drones without a price are left out.", "",
             "## Fronts: the non-dominated designs of each (D, payload)", "",
             "| D [km] | payload [kg] | non-dominated designs | front (drone x n, cell, panel cm^2 (what fixes it): "
             "TJT h, cost USD) |",
             "|---:|---:|---:|---|"]
    groups = sorted(set(groups or []) | set(zip(best["distance_km"], best["payload_kg"])))
    for d, p in groups:
        f = front[(front["distance_km"] == d) & (front["payload_kg"] == p)]
        text = "; ".join(f"{r.drone} x{int(r.hops)}, cell {int(r.cell_id)}, {r.panel_area_cm2:.0f} cm2 "
                         f"({r.panel_binding}): {r.tjt_h:.1f} h, {r.cost_usd:.0f}" for r in f.itertuples())
        lines.append(f"| {d:g} | {p:g} | {len(f)} | {text or 'none feasible'} |")
    lines += ["", "## The paper's Tables 8 and 9 (D = 100 km, cell 25, paper panel model)", "",
              "| table | drone | n | cost printed [USD] | cost Eq. 11 [USD] | TJT toolkit [h] | same drone and n on "
              "this front |", "|---|---|---:|---:|---:|---:|---|"]
    for payload, m in paper.items():
        here = front[(front["distance_km"] == 100) & np.isclose(front["payload_kg"], payload)]
        on_front = set(zip(here["drone"], here["hops"]))
        for r in m.itertuples():
            on = "yes" if (r.drone, r.hops) in on_front else "no"
            lines.append(f"| {r.table} | {r.drone} | {r.hops} | {r.cost_usd_printed:.0f} | {r.cost_usd:.0f} | "
                         f"{r.tjt_h:.2f} | {on} |")
    sizes = front.groupby(["distance_km", "payload_kg"]).size()
    lines += ["", "## Reading", ""]
    if len(sizes):
        lines.append(f"- Non-dominated designs per (D, payload): {sizes.min()} to {sizes.max()} "
                     f"({', '.join(f'{d:g} km / {p:g} kg: {n}' for (d, p), n in sizes.items())}), out of "
                     f"{best['max_tjt_h'].nunique()} TJT limits sampled. "
                     + ("A larger panel buys time (faster recharge) for money and range, so these fronts are "
                        "trade-offs, not one design: between the sampled limits the front is continuous (the "
                        "cheapest panel slides with the limit), so the count grows with the number of limits "
                        "sampled." if sizes.max() > 1 else "Every front is still a single design."))
        empty = [(d, p) for d, p in groups if (d, p) not in sizes.index]
        if empty:
            lines.append("- No feasible priced design at " + ", ".join(f"{d:g} km / {p:g} kg" for d, p in empty)
                         + ": with the payload at the 0.2 kg lift assumed for drones without a published limit "
                           "(all priced drones of the catalog), any panel makes the load lift unverified.")
        bind = front["panel_binding"].value_counts()
        lines.append("- What fixes the panel on the fronts: " + ", ".join(f"{k} {v}" for k, v in bind.items())
                     + " (max-tjt: the smallest panel that meets the time limit; lift: the 0.2 kg or catalog lift "
                       "limit; hop: the largest panel that still makes n hops; area-min/area-max: the range).")
        below = front[front["panel_area_cm2"] < hi * (1 - 1e-9)]
        lines.append(f"- {len(below)} of {len(front)} front designs have a panel below the range's upper bound "
                     f"({hi:g} cm^2).")
        cap = model.get("max_hops")
        if cap is not None:
            lines.append(f"- Largest n on any front: {int(front['hops'].max())} (the spec caps n at {cap}; "
                         f"{'the cap is not reached' if front['hops'].max() < cap else 'the cap is reached: widen it'}).")
    for r in [r for m in paper.values() for r in m.itertuples() if abs(r.cost_usd - r.cost_usd_printed) > 0.5]:
        lines.append(f"- Table {r.table} prints {r.cost_usd_printed:.0f} USD for {r.drone} n={r.hops}; n x c0 "
                     f"(Eq. 11) gives {r.cost_usd:.0f} USD.")
    lines.append("")
    return "\n".join(lines)


def main(out=None, small=False):
    """Run the study; return its output folder.

    Parameters
    ----------
    out : str or Path, optional
        Output folder (default ``studies/output/cost_vs_tjt/``) [-].
    small : bool
        Reduced grid and catalogs (seconds) [-].

    Returns
    -------
    pathlib.Path
        The output folder [-].
    """
    import pandas as pd

    from optim import sweep
    from optim.design.paper import paper_designs
    from optim.errors import InputError
    from optim.io import write_csv, write_text

    out = Path(out) if out is not None else DEFAULT_OUT
    out.mkdir(parents=True, exist_ok=True)
    spec_path = SPEC
    if small:
        spec_path = out / "spec_small.toml"
        write_text(spec_path, SMALL_SPEC.format(drone_ids=_small_drone_ids()))
    spec = sweep.load_spec(spec_path)
    folder = out / "sweep"
    try:
        sweep.check_out_dir(spec, folder, resume=True)
    except InputError:
        shutil.rmtree(folder)  # this study's own earlier sweep of another spec
    manifest = sweep.run_sweep(spec, folder, resume=True, progress=True)
    designs = pd.read_parquet(folder / "designs.parquet", columns=[
        "scenario_id", "distance_km", "payload_kg", "max_tjt_h", "drone", "cell_id", "hops", "panel_area_cm2",
        "panel_binding", "tjt_h", "cost_usd", "e_a2g_J", "feasible"])
    best = best_per_drone(designs)
    paper = {p: paper_designs(p, spec.model) for p in FIGURE_PAYLOADS}
    write_csv(out / "best_per_drone.csv", best, float_format="%.10g")
    figure(best, paper, out / "cost_vs_tjt.png")
    groups = list(dict.fromkeys(zip(designs["distance_km"], designs["payload_kg"])))
    write_text(out / "findings.md", findings(best, paper, manifest, spec.model, groups))
    write_csv(out / "front.csv", front_designs(best), float_format="%.10g")
    write_text(out / "study.json", json.dumps({"spec": str(spec_path), "sha256": spec.sha256, "small": small},
                                              indent=2) + "\n")
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output folder")
    parser.add_argument("--small", action="store_true", help="reduced grid (seconds)")
    a = parser.parse_args()
    print(main(a.out, a.small))
