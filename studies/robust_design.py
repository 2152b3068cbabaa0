"""Study: how much does the ranking of [1] move under a real sun, and under real weather?

D = 100 km, the paper's payloads (0 kg, Tables 4-5, and 0.2 kg, Tables 6-7 of [1]), every
catalog drone with cell 25 on the paper's 100 cm^2 panel and its stock battery, the panel counted
as the paper counts it (no mass, the 100 USD charging system: ``panel_model="paper"``, so the
rankings differ by the sun alone), hop counts from the smallest (Eq. 2 of [1]) up to 12. Four rankings by TJT side by side:

``constant``   the paper's endless sunshine (Eq. 3 of [1]);
``clear_sky``  pvlib clear sky at Sand Point, Alaska (55.3 N), the median over the window's starts;
``tmy_p50``    the Sand Point TMY3 file pvlib ships (real clouds, Faiman cell temperature), median;
``tmy_p90``    the same, 90th percentile over the starts (the robust ranking).

Start window: every hour of September (``--small``: two days). A TMY is a typical year: the
window's dates are matched to it by month, day and hour. Writes only under ``out`` (atomically):
``rankings.csv`` (one row per design and payload, the four TJTs and ranks), ``rank_changes.csv``,
``tjt_distribution.png`` (the spread over the starts of the top designs) and ``findings.md``.

Run ``python studies/robust_design.py [--out DIR] [--small]``.

References
----------
.. [1] W. Woźniak, M. Jessa, "Selection of Solar Powered Unmanned Aerial Vehicles for a Long
   Range Data Acquisition Chain", Sensors 21 (2021) 2772.
"""

from __future__ import annotations

import argparse
import pathlib

OUT = pathlib.Path(__file__).resolve().parent / "output" / "robust_design"
PAYLOADS = (0.0, 0.2)  # Tables 4-5 and 6-7 of [1] [kg]
DISTANCE = 100e3  # [m], as Tables 4-9 of [1]
WINDOW = ("2025-09-01", "2025-09-30")
SMALL_WINDOW = ("2025-09-01", "2025-09-02")
TOP = 5
KEYS = ["drone_id", "drone", "cell_id", "panel_area_cm2", "hops"]


def main(out=None, small=False):
    """Run the study and return the output folder.

    Parameters
    ----------
    out : str or Path, optional
        Output folder; ``studies/output/robust_design/`` by default [-].
    small : bool
        A quick subset (two days of starts) for tests [-].

    Returns
    -------
    pathlib.Path
        The output folder [-].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import pandas as pd

    from optim import catalog
    from optim.design import robust, search
    from optim.io import save_figure, write_csv, write_text

    out = pathlib.Path(out) if out is not None else OUT
    drones, cells = catalog.load_drones(), catalog.load_cells()
    cells = cells[cells["cell_id"] == 25].reset_index(drop=True)
    window = SMALL_WINDOW if small else WINDOW
    w = robust._read_cached("sand-point")
    site = (w.latitude, w.longitude, w.altitude)
    suns = {
        "constant": {},
        "clear_sky": dict(sun="clear-sky", site=site, start_window=window, quantile=0.5),
        "tmy_p50": dict(sun="weather", weather="sand-point", start_window=window, quantile=0.5),
        "tmy_p90": dict(sun="weather", weather="sand-point", start_window=window, quantile=0.9),
    }
    tables, changes, spread = [], [], {}
    for payload in PAYLOADS:
        merged = None
        for name, kw in suns.items():
            sc = search.Scenario(distance=DISTANCE, payload=payload, objective="tjt", max_hops=12, panel_model="paper",
                                 **kw)
            res = search.evaluate(drones, cells, sc)
            best = res.best[KEYS + ["tjt_h"]].rename(columns={"tjt_h": f"{name}_h"})
            best[f"{name}_rank"] = np.arange(1, len(best) + 1)
            if name == "constant":  # the paper's ranking picks a drone's smallest hop count
                best = best.drop_duplicates("drone_id")
            merged = best if merged is None else merged.merge(best, on=KEYS, how="left")
            if name == "tmy_p90":
                top = merged.sort_values("tmy_p90_h").head(TOP)
                rows = res.designs.set_index(KEYS).loc[top.set_index(KEYS).index].reset_index()
                spread[payload] = (top, robust.tjt_by_start(rows, sc, drones, cells) / 3600.0)
        for name in suns:  # ranks among the paper's designs (one per drone)
            merged[f"{name}_rank"] = merged[f"{name}_h"].rank(method="min").astype(int)
        merged.insert(0, "payload_kg", payload)
        tables.append(merged)
        for name in ("clear_sky", "tmy_p50", "tmy_p90"):
            moved = merged[f"{name}_rank"] != merged["constant_rank"]
            top10 = set(merged.nsmallest(10, "constant_h")["drone_id"]) & set(merged.nsmallest(10, f"{name}_h")["drone_id"])
            changes.append({"payload_kg": payload, "ranking": name, "designs": len(merged),
                            "ranks_changed": int(moved.sum()), "top10_kept": len(top10),
                            "best": merged.sort_values(f"{name}_h").iloc[0]["drone"],
                            "best_constant": merged.sort_values("constant_h").iloc[0]["drone"]})
    rankings = pd.concat(tables, ignore_index=True)
    changed = pd.DataFrame(changes)
    write_csv(out / "rankings.csv", rankings, float_format="%.6g")
    write_csv(out / "rank_changes.csv", changed)

    fig, axes = plt.subplots(1, len(PAYLOADS), figsize=(11, 4.2), sharey=False)
    for ax, payload in zip(np.atleast_1d(axes), PAYLOADS):
        top, tjt = spread[payload]
        finite = [col[np.isfinite(col)] for col in tjt.T]
        ax.boxplot(finite, whis=(0, 100))
        ax.scatter(np.arange(1, len(top) + 1), top["constant_h"], marker="x", color="C3", zorder=3,
                   label="constant sun (Eq. 3)")
        ax.set_xticks(np.arange(1, len(top) + 1), [f"{d}\nn={h}" for d, h in zip(top["drone"], top["hops"])],
                      fontsize=7)
        ax.set_title(f"payload {payload:g} kg: TJT over {tjt.shape[0]} starts")
        ax.set_ylabel("TJT [h]")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
    fig.suptitle("Sand Point TMY3, September starts (TMY: dates matched by month, day, hour)", fontsize=9)
    fig.tight_layout()
    save_figure(out / "tjt_distribution.png", fig, dpi=120)

    lines = [
        "# Robust design under real weather (Sand Point, Alaska, 55.3 N)",
        "",
        f"D = {DISTANCE / 1e3:g} km, cell 25 on 100 cm2, stock batteries; starts every hour of "
        f"{window[0]} to {window[1]} ({spread[PAYLOADS[0]][1].shape[0]} starts). TMY: dates matched by month, "
        "day, hour. Rankings among the paper's designs (each drone at its smallest hop count, Eq. 2 of [1]).",
        "",
        changed.to_string(index=False),
        "",
    ]
    for payload in PAYLOADS:
        top, tjt = spread[payload]
        first = top.iloc[0]
        lines.append(f"Payload {payload:g} kg: robust (P90) best {first['drone']} with {int(first['hops'])} drones, "
                     f"P90 {first['tmy_p90_h']:.1f} h, median {first['tmy_p50_h']:.1f} h, worst "
                     f"{np.nanmax(tjt[:, 0]):.1f} h against {first['constant_h']:.1f} h under endless sunshine "
                     f"(rank {int(first['constant_rank'])} there).")
    lines += ["", "Figure: tjt_distribution.png (box: spread over the starts; x: Eq. 3 of [1]).", ""]
    write_text(out / "findings.md", "\n".join(lines))
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Rankings of [1] under constant sun, clear sky and a TMY.")
    parser.add_argument("--out", help="output folder (default studies/output/robust_design/)")
    parser.add_argument("--small", action="store_true", help="quick subset")
    ns = parser.parse_args()
    print(main(ns.out, ns.small))
