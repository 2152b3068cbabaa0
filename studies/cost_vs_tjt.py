"""Cost versus total journey time: Pareto fronts over chain length and payload.

Runs the sweep of ``studies/specs/cost_vs_tjt.toml`` (every bundled drone and cell, stock
batteries, the paper's 100 cm^2 panel, D = 10-300 km, payload 0-0.5 kg) and writes, under its
output folder only (default ``studies/output/cost_vs_tjt/``):

- ``sweep/``: the sweep itself (designs.parquet, pareto.csv, per-scenario figures, manifest.json);
- ``cost_vs_tjt.png``: the headline figure, cost versus TJT at payload 0 and 0.2 kg for every D,
  with the designs of Tables 8 and 9 of the selection paper [1] marked;
- ``best_per_drone.csv``: per scenario and priced drone its fastest feasible design (the points of
  the figure), with ``on_front``;
- ``findings.md``: what the fronts say.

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
max_tjt_h = [200]

[model]
objective = "tjt"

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
    """Fastest feasible priced design of every drone per scenario, and whether it is on the front.

    Parameters
    ----------
    designs : pandas.DataFrame
        designs.parquet of the sweep [-].

    Returns
    -------
    pandas.DataFrame
        Columns scenario_id [-], distance_km [km], payload_kg [kg], drone [-], cell_id [-],
        hops [-], tjt_h [h], cost_usd [USD], e_a2g_J [J], on_front [-] (non-dominated in
        (min tjt_h, min cost_usd) among these rows), sorted by scenario and TJT [-].
    """
    from optim.design.pareto import nondominated_mask

    ok = designs[designs["feasible"] & designs["cost_usd"].notna()]
    ok = ok.sort_values(["scenario_id", "drone", "tjt_h", "cost_usd", "cell_id", "hops"], kind="mergesort")
    best = ok.drop_duplicates(["scenario_id", "drone"], keep="first")
    best = best[["scenario_id", "distance_km", "payload_kg", "drone", "cell_id", "hops", "tjt_h", "cost_usd",
                 "e_a2g_J"]].copy()
    best["on_front"] = False
    for sid, group in best.groupby("scenario_id"):
        mask = nondominated_mask(group[["tjt_h", "cost_usd"]].to_numpy(float), ["min", "min"])
        best.loc[group.index[mask], "on_front"] = True
    return best.sort_values(["scenario_id", "tjt_h", "cost_usd", "drone"], kind="mergesort").reset_index(drop=True)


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

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter, NullFormatter

    from optim.io import save_figure

    distances = sorted(best["distance_km"].unique())
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, max(len(distances), 1)))
    payloads = [p for p in FIGURE_PAYLOADS if np.isclose(best["payload_kg"], p).any()]
    fig, axes = plt.subplots(1, len(payloads), figsize=(7.2 * len(payloads), 6.2), squeeze=False, sharey=True)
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
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
    fig.suptitle("Cost versus total journey time of solar-recharging relay chains: Pareto fronts "
                 "(lines) per chain length D", fontsize=12)
    fig.tight_layout(rect=(0, 0.08, 1, 0.96))
    save_figure(path, fig, dpi=130)
    plt.close(fig)


def findings(best, paper, manifest):
    """The text of findings.md [-]."""
    import numpy as np

    counts, timings = manifest["counts"], manifest["timings_s"]
    lines = ["# Cost versus TJT: findings", "",
             f"Sweep: {counts['scenarios']} scenarios, {counts['designs_rows']} designs evaluated "
             f"({timings['total']:.1f} s in total, chunks {timings['chunks']:.1f} s); spec sha256 "
             f"`{manifest['sha256'][:12]}`. Stock batteries, 100 cm^2 panel, TJT limit from the spec. Drones "
             "without a price are left out of the cost fronts.", "",
             "## Fronts (fastest design per priced drone; the non-dominated ones)", "",
             "| D [km] | payload [kg] | front (drone x n: TJT h, cost USD) | drones compared |",
             "|---:|---:|---|---:|"]
    for (d, p), g in best.groupby(["distance_km", "payload_kg"]):
        f = g[g["on_front"]]
        text = "; ".join(f"{r.drone} x{int(r.hops)}: {r.tjt_h:.1f} h, {r.cost_usd:.0f}" for r in f.itertuples())
        lines.append(f"| {d:g} | {p:g} | {text or 'none feasible'} | {len(g)} |")
    lines += ["", "## The paper's Tables 8 and 9 (D = 100 km, cell 25)", "",
              "| table | drone | n | cost printed [USD] | cost Eq. 11 [USD] | TJT toolkit [h] | on this front |",
              "|---|---|---:|---:|---:|---:|---|"]
    for payload, m in paper.items():
        here = best[(best["distance_km"] == 100) & np.isclose(best["payload_kg"], payload)]
        front = set(zip(here.loc[here["on_front"], "drone"], here.loc[here["on_front"], "hops"]))
        for r in m.itertuples():
            on = "yes" if (r.drone, r.hops) in front else "no"
            lines.append(f"| {r.table} | {r.drone} | {r.hops} | {r.cost_usd_printed:.0f} | {r.cost_usd:.0f} | "
                         f"{r.tjt_h:.2f} | {on} |")
    sizes = best.groupby(["distance_km", "payload_kg"])["on_front"].sum()
    single = sorted({d for (d, _), n in sizes.items() if n == 1})
    several = [(d, p, int(n)) for (d, p), n in sizes.items() if n > 1]
    lines += ["", "## Reading", ""]
    if single:
        lines.append(f"- A single design is both the fastest and the cheapest (a one-point front) for some payload at "
                     f"D = {', '.join(f'{d:g}' for d in single)} km: there is no cost/TJT trade-off to make there "
                     "among the catalog drones with stock batteries, only a choice of that drone.")
    if several:
        text = ", ".join(f"D {d:g} km / {p:g} kg: {n}" for d, p, n in several)
        lines.append(f"- Real trade-offs (several non-dominated drones): {text}.")
    for payload, m in paper.items():
        here = best[(best["distance_km"] == 100) & np.isclose(best["payload_kg"], payload)]
        front = set(zip(here.loc[here["on_front"], "drone"], here.loc[here["on_front"], "hops"]))
        on = [f"{r.drone} n={r.hops}" for r in m.itertuples() if (r.drone, r.hops) in front]
        off = [f"{r.drone} n={r.hops}" for r in m.itertuples() if (r.drone, r.hops) not in front]
        if len(m):
            lines.append(f"- Table {m['table'].iloc[0]} (payload {payload:g} kg): on the front "
                         f"{', '.join(on) or 'none'}; dominated {', '.join(off) or 'none'}.")
    misprint = [r for m in paper.values() for r in m.itertuples() if abs(r.cost_usd - r.cost_usd_printed) > 0.5]
    for r in misprint:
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
        "scenario_id", "distance_km", "payload_kg", "drone", "cell_id", "hops", "tjt_h", "cost_usd", "e_a2g_J",
        "feasible"])
    best = best_per_drone(designs)
    paper = {p: paper_designs(p, spec.model) for p in FIGURE_PAYLOADS}
    write_csv(out / "best_per_drone.csv", best, float_format="%.10g")
    figure(best, paper, out / "cost_vs_tjt.png")
    write_text(out / "findings.md", findings(best, paper, manifest))
    write_text(out / "study.json", json.dumps({"spec": str(spec_path), "sha256": spec.sha256, "small": small},
                                              indent=2) + "\n")
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output folder")
    parser.add_argument("--small", action="store_true", help="reduced grid (seconds)")
    a = parser.parse_args()
    print(main(a.out, a.small))
