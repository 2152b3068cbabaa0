"""Reproduce Tables 3-9 and Figures 5 and 10 of the selection paper [1].

Writes, under its output folder only (default ``studies/output/selection_paper/``):

- ``table3.csv`` ... ``table9.csv``: the toolkit's values beside the printed ones (Table 3's
  "No. by ..." ranks under a named tie rule, :data:`TIE_RULES`, default ``partner``: all 156
  printed entries);
- ``section4_payload.csv``: the payload-reduced distances of Section 4 beside the printed ones;
- ``fig5_tjt_matrix.png``: TJT over cells x drones at D = 100 km (Figure 5 of [1]);
- ``fig10_range_reduction.png``: the curve of Eq. (9) (Figure 10 of [1]);
- ``summary.md``: which rule reproduces which table, and the paper's inconsistencies.

Run ``python studies/selection_paper.py [--out DIR] [--ties RULE]`` or ``optim study selection-paper``
(the default rule).

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772.
"""

from __future__ import annotations

import argparse
from pathlib import Path

HERE = Path(__file__).resolve().parent
PUBLISHED = HERE / "data" / "selection_paper_published.csv"
D = 100e3  # chain length of every table [m]
PAYLOAD = 0.2  # payload of Tables 6, 7, 9 and Section 4 [kg]


def published():
    """The values printed in [1] (long format: table, rank, drone, quantity, value, note)."""
    import pandas as pd

    return pd.read_csv(PUBLISHED, comment="#", dtype={"table": str})


def _printed(pub, table, quantity):
    sel = pub[(pub["table"] == table) & (pub["quantity"] == quantity)]
    return dict(zip(sel["drone"], sel["value"].astype(float)))


#: Table 3's "No. by ..." columns [1]: the parameter each ranks and the column's name.
PARAMETERS = (("flight_time_min", "no_by_flight_time"), ("battery_Wh", "no_by_battery"),
              ("range_km", "no_by_range"), ("speed_kmh", "no_by_speed"))
#: The partner of each parameter in the tie rule ``partner``: flight time <-> battery, range <-> speed.
PARTNER = {"flight_time_min": "battery_Wh", "battery_Wh": "flight_time_min",
           "range_km": "speed_kmh", "speed_kmh": "range_km"}
#: Named rules for Table 3's "No. by ..." columns (Table 3 of [1] does not say how ties were ordered).
TIE_RULES = {
    "partner": "ascending; ties by the partner parameter ascending (flight time <-> battery capacity, "
               "flight range <-> speed), then in Table 1 order (drone ID)",
    "catalog": "ascending; ties in Table 1 order (drone ID)",
    "tjt": "ascending; ties in TJT order (Table 3's row order)",
    "alphabetical": "ascending; ties by model name",
    "competition": "ascending; tied drones share the smallest rank (1, 2, 2, 4)",
    "dense": "ascending; tied drones share a rank and the next value takes the next one (1, 2, 2, 3)",
}
#: The default: the only rule that reproduces all 156 printed "No. by ..." entries of Table 3.
TIES = "partner"


def parameter_ranks(frame, ties=TIES, decimals=6):
    """Table 3's "No. by flight time / battery / range / speed" of each drone under one tie rule.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per drone in TJT order, with ``drone``, ``drone_id`` and the columns of
        :data:`PARAMETERS` (``flight_time_min`` [min], ``battery_Wh`` [Wh], ``range_km`` [km],
        ``speed_kmh`` [km/h]) [-].
    ties : str
        A rule of :data:`TIE_RULES` [-].
    decimals : int
        Values are compared rounded to this many decimals: 6 keeps s = v t_f of equal products
        (23.333... km twice) tied despite floating-point noise; 2 ranks the values as Table 3
        prints them [-].

    Returns
    -------
    pandas.DataFrame
        One column per name of :data:`PARAMETERS`, integer ranks from 1 [-], on ``frame``'s index.
    """
    import numpy as np
    import pandas as pd

    if ties not in TIE_RULES:
        raise ValueError(f"ties={ties!r}: unknown; allowed: {', '.join(TIE_RULES)}")
    values = {column: frame[column].round(decimals).to_numpy() for column, _ in PARAMETERS}
    then = {"catalog": frame["drone_id"].to_numpy(), "tjt": np.arange(len(frame)),
            "alphabetical": frame["drone"].str.lower().to_numpy()}
    out = pd.DataFrame(index=frame.index)
    for column, name in PARAMETERS:
        if ties in ("competition", "dense"):
            method = "min" if ties == "competition" else "dense"
            out[name] = pd.Series(values[column]).rank(method=method).astype(int).to_numpy()
            continue
        if ties == "partner":
            keys = (values[column], values[PARTNER[column]], then["catalog"])
        else:
            keys = (values[column], then[ties])
        order = np.lexsort(keys[::-1])  # lexsort sorts by its last key first
        ranks = np.empty(len(frame), dtype=int)
        ranks[order] = np.arange(1, len(frame) + 1)
        out[name] = ranks
    return out


def table3(drones, cell, ties=TIES):
    """Table 3: every drone with a speed, cell 25, D = 100 km, both hop rules.

    Parameters
    ----------
    drones : pandas.DataFrame
        The drone catalog (:func:`optim.catalog.drones`) [-].
    cell : pandas.Series
        The solar cell, 25 in [1] (:func:`optim.design.ranking.best_cell`) [-].
    ties : str
        How the "No. by ..." columns order tied values, a rule of :data:`TIE_RULES` [-].

    Returns
    -------
    pandas.DataFrame
        One row per drone in TJT order: the parameters, the "No. by ..." ranks under ``ties`` beside
        the printed ones (``*_printed``), both hop rules and the TJT beside the printed one [-].
    """
    import numpy as np
    import pandas as pd

    from optim.design.ranking import rank_drones

    paper = rank_drones(drones, cell, D, hops="paper")
    paper = paper[paper["status"] != "skipped"].reset_index(drop=True)
    ceil = rank_drones(drones, cell, D, hops="ceil").set_index("drone_id")
    out = pd.DataFrame({
        "drone": paper["drone"],
        "flight_time_min": paper["flight_time_min"],
        "battery_Wh": paper["battery_Wh"],
        "range_km": paper["range_km"],
        "speed_kmh": paper["speed_kmh"],
        "no_by_tjt": np.arange(1, len(paper) + 1),
    })
    pub = published()
    ranks = parameter_ranks(paper, ties)
    for _, name in PARAMETERS:
        out[name] = ranks[name]
        out[f"{name}_printed"] = out["drone"].map(_printed(pub, "3", name)).astype("Int64")
    out["hops_paper_rule"] = paper["hops"].astype(int)
    out["hops_eq2"] = ceil.loc[paper["drone_id"], "hops"].to_numpy().astype(int)
    out["tjt_h"] = paper["tjt_h"]
    out["tjt_h_eq2"] = ceil.loc[paper["drone_id"], "tjt_h"].to_numpy()
    out["tjt_h_printed"] = out["drone"].map(_printed(pub, "3", "tjt_h"))
    out["difference_h"] = out["tjt_h"] - out["tjt_h_printed"]
    return out


def rank_matches(t3):
    """How many of Table 3's printed "No. by ..." entries a :func:`table3` frame reproduces.

    Parameters
    ----------
    t3 : pandas.DataFrame
        :func:`table3`'s result [-].

    Returns
    -------
    dict
        Column name of :data:`PARAMETERS` -> number of drones whose rank equals the printed one [-].
    """
    return {name: int((t3[name] == t3[f"{name}_printed"]).sum()) for _, name in PARAMETERS}


def _with_mass_rows(rank_frame, table, quantities):
    import pandas as pd

    pub = published()
    rows = []
    sel = pub[pub["table"] == table]
    for drone in dict.fromkeys(sel["drone"]):
        row = rank_frame[rank_frame["drone"] == drone].iloc[0]
        printed = sel[sel["drone"] == drone].set_index("quantity")["value"].astype(float)
        entry = {"rank_printed": int(sel[sel["drone"] == drone]["rank"].iloc[0]), "drone": drone,
                 "rank_toolkit": int(row["rank"]) if pd.notna(row["rank"]) else None}
        for q, value in quantities(row).items():
            entry[q] = value
            if q in printed.index:
                entry[f"{q}_printed"] = printed[q]
        rows.append(entry)
    return pd.DataFrame(rows)


def tables_4_to_7(drones, cell):
    """Tables 4-5 (no payload, Table 3's rule) and 6-7 (0.2 kg, Eq. 2 with the speed reading)."""
    from optim.design.ranking import rank_drones

    mass = drones.set_index("model")["mass"]
    base = rank_drones(drones, cell, D, hops="paper")

    def q0(row):
        return {"tjt_h": row["tjt_h"], "flight_time_min": row["flight_time_min"], "battery_Wh": row["battery_Wh"],
                "range_km": row["range_km"], "speed_kmh": row["speed_kmh"], "mass_kg": mass[row["drone"]]}

    t4 = _with_mass_rows(base, "4", q0)
    t5 = _with_mass_rows(base, "5", q0)
    loaded = rank_drones(drones, cell, D, PAYLOAD, hops="ceil", payload_model="speed")
    loaded_time = rank_drones(drones, cell, D, PAYLOAD, hops="ceil", payload_model="time").set_index("drone")

    def q1(row):
        return {"tjt_h": row["tjt_h"], "tjt_h_time_model": loaded_time.loc[row["drone"], "tjt_h"],
                "hops": int(row["hops"]), "flight_time_min": row["flight_time_min"],
                "battery_Wh": row["battery_Wh"], "range_km": row["range_km"],
                "speed_kmh": row["speed_kmh"], "mass_with_payload_kg": mass[row["drone"]] + PAYLOAD}

    t6 = _with_mass_rows(loaded, "6", q1)
    t7 = _with_mass_rows(loaded, "7", q1)
    for t in (t6, t7):
        # Columns of Tables 6-7 that contradict Table 1 (seed note 3): flagged, not bent.
        t["contradicts_table1"] = [
            ", ".join(c for c in ("flight_time_min", "battery_Wh", "speed_kmh")
                      if abs(r[c] - r[f"{c}_printed"]) > (0.6 if c == "flight_time_min" else 0.01)
                      and not (c == "speed_kmh" and abs(r[c] * r["mass_with_payload_kg"] / (r["mass_with_payload_kg"] - PAYLOAD) - r[f"{c}_printed"]) < 0.01))
            for _, r in t.iterrows()
        ]
    return t4, t5, t6, t7


def tables_8_9(drones, cell):
    """Tables 8 and 9: n (Eq. 2 / Eq. 10), c0 and c = n c0 (Eq. 11)."""
    import pandas as pd

    from optim.design.ranking import rank_drones

    pub = published()
    price = drones.set_index("model")["price_usd"]
    out = []
    for table, payload in (("8", 0.0), ("9", PAYLOAD)):
        ranking = rank_drones(drones, cell, D, payload, hops="ceil").set_index("drone")
        sel = pub[pub["table"] == table]
        rows = []
        for drone in dict.fromkeys(sel["drone"]):
            p = sel[sel["drone"] == drone].set_index("quantity")["value"].astype(float)
            n = int(ranking.loc[drone, "hops"])
            c0 = price[drone] + 100.0
            rows.append({"rank_printed": int(sel[sel["drone"] == drone]["rank"].iloc[0]), "drone": drone,
                         "hops": n, "hops_printed": int(p["hops"]), "c0_usd": c0, "c0_usd_printed": p["c0_usd"],
                         "cost_usd": ranking.loc[drone, "cost_usd"], "cost_usd_printed": p["cost_usd"],
                         "misprint": bool(p["cost_usd"] != p["hops"] * p["c0_usd"])})
        out.append(pd.DataFrame(rows))
    return out


def section4_examples(drones):
    """The 100 km reduced to 71, 33 and 15 km by 0.2 kg (Section 4 of [1], Eq. 9)."""
    import pandas as pd

    from optim.model.chain import range_reduction

    pub = published()
    sel = pub[pub["table"] == "section4"]
    mass = drones.set_index("model")["mass"]
    return pd.DataFrame({
        "drone": sel["drone"].to_numpy(),
        "mass_kg": mass[sel["drone"]].to_numpy(),
        "reduced_distance_km": 100.0 * (1 - range_reduction(mass[sel["drone"]].to_numpy(), PAYLOAD)),
        "reduced_distance_km_printed": sel["value"].astype(float).to_numpy(),
    })


def figure5(drones, cells, path):
    """TJT matrix over cells x drones (Figure 5 of [1]) as a heatmap."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.colors import LogNorm

    from optim import io
    from optim.model.chain import chain_grid

    grid = chain_grid(drones, cells, D, hops="paper")
    ok = grid[grid["status"] == "ok"]
    table = ok.pivot(index="cell_id", columns="drone_id", values="tjt") / 3600.0
    names = drones.set_index("drone_id")["model"]
    fig, ax = plt.subplots(figsize=(15, 6.5), layout="constrained")
    im = ax.imshow(table.to_numpy(), aspect="auto", cmap="viridis_r", norm=LogNorm())
    ax.set_xticks(np.arange(table.shape[1]), [f"{i} {names[i]}" for i in table.columns], rotation=90, fontsize=7)
    ax.set_yticks(np.arange(table.shape[0]), [str(i) for i in table.index], fontsize=7)
    ax.set_xlabel("drone (ID, model)")
    ax.set_ylabel("solar cell (Table 2 index)")
    ax.set_title("Total journey time over D = 100 km (100 cm² panel, endless sunshine)")
    fig.colorbar(im, ax=ax, label="TJT [h] (log scale)")
    io.save_figure(path, fig, dpi=130)


def figure10(path):
    """Range reduction R_d versus payload-to-drone mass ratio (Figure 10 of [1], Eq. 9)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from optim import io
    from optim.model.chain import range_reduction

    ratio = np.linspace(0.0, 2.0, 401)
    fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
    ax.plot(ratio * 100, range_reduction(1.0, ratio) * 100, lw=2)
    for name, m_d in (("Yuneec Mantis Q", 0.48), ("Overmax OV-X-Bee 2.4", 0.10), ("Hubsan X4 H107D", 0.035)):
        x = PAYLOAD / m_d
        if x <= 2:
            ax.plot(x * 100, range_reduction(m_d, PAYLOAD) * 100, "o")
            ax.annotate(f"{name}, 0.2 kg", (x * 100, range_reduction(m_d, PAYLOAD) * 100),
                        textcoords="offset points", xytext=(6, -12) if x < 1.5 else (-150, -14), fontsize=8)
    ax.set_xlabel("payload / drone mass  m_p / m_d [%]")
    ax.set_ylabel("flight range reduction R_d [%]")
    ax.set_title("Eq. (9): R_d = 1 − 1 / (1 + m_p / m_d)")
    ax.grid(alpha=0.3)
    io.save_figure(path, fig, dpi=130)


def main(out=None, small=False, ties=TIES):
    """Write the tables, figures and summary; return the output folder.

    Parameters
    ----------
    out : str or Path, optional
        Output folder [-]; ``studies/output/selection_paper`` by default.
    small : bool
        Accepted for the common study interface; this study is small at any size [-].
    ties : str
        Tie rule of Table 3's "No. by ..." columns in ``table3.csv``, one of :data:`TIE_RULES` [-];
        the summary counts the printed entries every rule reproduces.

    Returns
    -------
    pathlib.Path
        The output folder.
    """
    from optim import catalog, io
    from optim.design.ranking import best_cell

    out = Path(out) if out is not None else HERE / "output" / "selection_paper"
    drones, cells = catalog.drones(), catalog.cells()
    cell = best_cell(cells)
    t3 = table3(drones, cell, ties)
    matches = {rule: rank_matches(t3 if rule == ties else table3(drones, cell, rule)) for rule in TIE_RULES}
    at_print = parameter_ranks(t3.assign(drone_id=t3["drone"].map(drones.set_index("model")["drone_id"])),
                               ties, decimals=2)
    t4, t5, t6, t7 = tables_4_to_7(drones, cell)
    t8, t9 = tables_8_9(drones, cell)
    s4 = section4_examples(drones)
    for name, frame in (("table3", t3), ("table4", t4), ("table5", t5), ("table6", t6), ("table7", t7),
                        ("table8", t8), ("table9", t9), ("section4_payload", s4)):
        io.write_csv(out / f"{name}.csv", frame, float_format="%.6g")
    figure5(drones, cells, out / "fig5_tjt_matrix.png")
    figure10(out / "fig10_range_reduction.png")
    differs = t3[t3["hops_paper_rule"] != t3["hops_eq2"]]
    lines = [
        "# Selection paper reproduced",
        "",
        f"- Table 3: {int((t3['difference_h'].abs() < 0.005).sum())} of {len(t3)} TJT values equal the printed "
        f"ones to the printed digit (max |difference| {t3['difference_h'].abs().max():.4f} h) with the hop rule "
        "`paper` (n = floor(D/s) + 1) and cell 25 at 0.25 W / 15.21 cm².",
        f"- Table 3's \"No. by flight time / battery / range / speed\" columns with the tie rule `{ties}` "
        f"({TIE_RULES[ties]}): {sum(matches[ties].values())} of {4 * len(t3)} printed entries reproduced ("
        + ", ".join(f"{name} {n}" for name, n in matches[ties].items()) + "); the other rules: "
        + ", ".join(f"`{rule}` {sum(m.values())}" for rule, m in matches.items() if rule != ties)
        + ". Ranking the values as printed (two decimals) changes "
        f"{int((at_print != t3[list(at_print.columns)]).to_numpy().sum())} of these ranks.",
        f"- With Eq. (2) (`ceil`) exactly {len(differs)} drones differ, those whose range divides 100 km: "
        + ", ".join(f"{r.drone} (s = {r.range_km:.2f} km, n {r.hops_paper_rule} -> {r.hops_eq2}, "
                    f"TJT {r.tjt_h:.2f} -> {r.tjt_h_eq2:.2f} h)" for r in differs.itertuples()) + ".",
        "- Tables 6-7 (0.2 kg) are reproduced with Eq. (10) and the `speed` payload reading (speed reduced by "
        "m_d/(m_d+m_p), flight time kept); the `time` reading of Section 4's text gives "
        + ", ".join(f"{r.drone} {r.tjt_h_time_model:.2f} h" for r in t6.itertuples()) + " instead.",
        "- Columns of Tables 6-7 that contradict Table 1: "
        + "; ".join(f"{r.drone}: {r.contradicts_table1}" for r in pd_concat(t6, t7).itertuples() if r.contradicts_table1)
        + ".",
        "- Table 8: " + "; ".join(f"{r.drone} n = {r.hops}, c = {r.cost_usd:.0f} USD (printed {r.cost_usd_printed:.0f})"
                                  for r in t8.itertuples())
        + ". The printed 3700 USD is not n c0 = 25 x 150 = 3750 USD (misprint).",
        "- Table 9: " + "; ".join(f"{r.drone} n_p = {r.hops}, c = {r.cost_usd:.0f} USD" for r in t9.itertuples()) + ".",
        "- Section 4: 100 km reduced to " + ", ".join(f"{r.reduced_distance_km:.1f} km ({r.drone})" for r in s4.itertuples())
        + " for 0.2 kg (printed 71, 33, 15 km).",
    ]
    io.write_text(out / "summary.md", "\n".join(lines) + "\n")
    return out


def pd_concat(*frames):
    import pandas as pd

    return pd.concat(frames, ignore_index=True)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output folder")
    parser.add_argument("--small", action="store_true", help="small size (same as full for this study)")
    parser.add_argument("--ties", choices=list(TIE_RULES), default=TIES,
                        help=f"tie rule of Table 3's 'No. by ...' columns (default {TIES}: all 156 printed entries)")
    ns = parser.parse_args()
    print(main(ns.out, ns.small, ns.ties))
