"""Table 3 of the selection paper [1] with the hop length bounded by the radio link.

Ranks every drone of Table 3 (D = 100 km, cell 25, the hop rule ``paper`` that reproduces the
printed table) three ways: by flight range alone as in [1]; with relays that land to charge
(two-ray link [3] between antennas 0.3 m above the ground); with relays that hover at 100 m
(air-to-ground link [4]), for the default radio module, the Digi XBee-PRO 900HP at 200 kbps [5].

Writes, under its output folder only (default ``studies/output/radio_links/``):

- ``ranking.csv``: per drone the rank, hop count, hop limit, TJT and throughput of each case;
- ``link_ranges.csv``: the radio range of each link model, placement and module;
- ``tjt_flight_vs_radio.png``: TJT per drone, flight-only against the two radio cases (log);
- ``findings.md``: the numbers, and a "Radio links" section for the README.

Run ``python studies/radio_links.py [--out DIR]`` or ``optim study radio-links``.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772.
.. [2] H. T. Friis, Proc. IRE 34(5), 254-256, 1946.
.. [3] T. S. Rappaport, Wireless Communications, 2nd ed., 2002, section 4.6.
.. [4] A. Al-Hourani, S. Kandeepan, S. Lardner, IEEE Wireless Commun. Lett. 3(6), 569-572, 2014.
.. [5] Digi International, "XBee-PRO 900HP" datasheet.
.. [6] ITU-R Recommendation P.834 (effective earth radius factor 4/3).
"""

from __future__ import annotations

import argparse
from pathlib import Path

HERE = Path(__file__).resolve().parent
D = 100e3  # chain length of Table 3 [m]
CELL = 25  # cell of Table 3 [-]
ANTENNA_HEIGHT = 0.3  # antenna of a landed node [m]
HOVER_HEIGHT = 100.0  # height of a hovering relay [m]
HOPS = "paper"  # the rule that reproduces Table 3 [-]


def rankings(drones, cell):
    """Flight-only, landed-relay and hovering-relay rankings side by side (one row per drone)."""
    import pandas as pd

    from optim.design.ranking import rank_drones

    cases = {
        "flight": rank_drones(drones, cell, D, hops=HOPS),
        "ground": rank_drones(drones, cell, D, hops=HOPS, radio="default", relay="ground",
                              antenna_height=ANTENNA_HEIGHT),
        "hover": rank_drones(drones, cell, D, hops=HOPS, radio="default", relay="hover",
                             antenna_height=ANTENNA_HEIGHT, hover_height=HOVER_HEIGHT),
    }
    base = cases["flight"]
    base = base[base["status"] != "skipped"].set_index("drone_id")
    out = pd.DataFrame({"drone": base["drone"], "flight_range_km": base["range_km"],
                        "charge_time_h": base["charge_time_h"]})
    for name, frame in cases.items():
        f = frame.set_index("drone_id").loc[out.index]
        out[f"rank_{name}"] = f["rank"].astype(int)
        out[f"hops_{name}"] = f["hops"].astype(int)
        out[f"hop_limit_{name}"] = f["hop_limit"]
        out[f"tjt_h_{name}"] = f["tjt_h"]
        if name != "flight":
            out[f"hop_km_{name}"] = f["range_km"]
            out[f"throughput_bps_{name}"] = f["throughput_bps"]
            out[f"tjt_ratio_{name}"] = f["tjt_h"] / out["tjt_h_flight"]
    hover = cases["hover"].set_index("drone_id").loc[out.index]
    out["hover_power_W"] = hover["hover_power_W"]
    out["hover_endurance_h"] = hover["hover_endurance_h"]
    return out.sort_values("rank_flight").reset_index()


def link_ranges():
    """Radio range of each model, placement and module (the horizon caps landed free space)."""
    import pandas as pd

    from optim.model import radio as radiolink

    rows = []
    for key in radiolink.RADIO_MODULES:
        radio = radiolink.radio_module(key)
        for label, model, ht, hr in (
            ("landed, two-ray", "two-ray", ANTENNA_HEIGHT, ANTENNA_HEIGHT),
            ("landed, free space", "free-space", ANTENNA_HEIGHT, ANTENNA_HEIGHT),
            ("hover 30 m, air-to-ground", "air-to-ground", 30.0, ANTENNA_HEIGHT),
            ("hover 60 m, air-to-ground", "air-to-ground", 60.0, ANTENNA_HEIGHT),
            ("hover 100 m, air-to-ground", "air-to-ground", HOVER_HEIGHT, ANTENNA_HEIGHT),
            ("hover 120 m, air-to-ground", "air-to-ground", 120.0, ANTENNA_HEIGHT),
        ):
            lr = radiolink.link_range(radio, model, ht, hr)
            rows.append({"radio": key, "case": label, "model": model, "tx_height_m": ht, "rx_height_m": hr,
                         "max_path_loss_dB": radiolink.max_path_loss_dB(radio),
                         "budget_distance_km": float(lr.budget_distance) / 1e3,
                         "horizon_km": float(lr.horizon) / 1e3,
                         "radio_range_km": float(lr.distance) / 1e3,
                         "horizon_limited": bool(lr.horizon_limited),
                         "snr_at_range_dB": float(lr.snr_dB)})
    return pd.DataFrame(rows)


def figure(table, path):
    """TJT per drone: flight-only against landed and hovering relays, log scale."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from optim import io

    x = np.arange(len(table))
    fig, ax = plt.subplots(figsize=(14, 6.5), layout="constrained")
    ax.semilogy(x, table["tjt_h_flight"], "o-", lw=1.2, label="flight range only (Table 3 of the selection paper)")
    ax.semilogy(x, table["tjt_h_hover"], "s-", lw=1.2,
                label=f"radio bound, relays hovering at {HOVER_HEIGHT:g} m (air-to-ground)")
    ax.semilogy(x, table["tjt_h_ground"], "^-", lw=1.2,
                label=f"radio bound, landed relays, antennas at {ANTENNA_HEIGHT:g} m (two-ray)")
    ax.set_xticks(x, [f"{r.drone}" for r in table.itertuples()], rotation=90, fontsize=7)
    ax.set_xlabel("drone, in the flight-only TJT order of Table 3")
    ax.set_ylabel("total journey time TJT [h] (log scale)")
    ax.set_title(f"TJT over D = {D / 1e3:g} km, cell {CELL}: flight range alone vs the XBee-PRO 900HP link "
                 "(24 dBm, 915 MHz, -101 dBm at 200 kbps, 10 dB margin)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="upper left")
    io.save_figure(path, fig, dpi=130)


def _spearman(a, b):
    import numpy as np

    ra = np.argsort(np.argsort(a))
    rb = np.argsort(np.argsort(b))
    return float(np.corrcoef(ra, rb)[0, 1])


def main(out=None, small=False):
    """Write the rankings, link ranges, figure and findings; return the output folder.

    Parameters
    ----------
    out : str or Path, optional
        Output folder [-]; ``studies/output/radio_links`` by default.
    small : bool
        Accepted for the common study interface; this study is small at any size [-].

    Returns
    -------
    pathlib.Path
        The output folder [-].
    """
    from optim import catalog, io
    from optim.model import radio as radiolink

    out = Path(out) if out is not None else HERE / "output" / "radio_links"
    drones, cells = catalog.drones(), catalog.cells()
    cell = catalog.find_cell(cells, CELL)
    table = rankings(drones, cell)
    ranges = link_ranges()
    io.write_csv(out / "ranking.csv", table, float_format="%.6g")
    io.write_csv(out / "link_ranges.csv", ranges, float_format="%.6g")
    figure(table, out / "tjt_flight_vs_radio.png")

    radio = radiolink.radio_module()
    geo = float(radiolink.radio_horizon(ANTENNA_HEIGHT, ANTENNA_HEIGHT, 1.0)) / 1e3
    std = float(radiolink.radio_horizon(ANTENNA_HEIGHT, ANTENNA_HEIGHT)) / 1e3
    d_ground = float(radiolink.radio_range_for(radio, "ground", ANTENNA_HEIGHT)) / 1e3
    d_hover = float(radiolink.radio_range_for(radio, "hover", ANTENNA_HEIGHT, HOVER_HEIGHT)) / 1e3
    fs = ranges[(ranges["radio"] == radiolink.DEFAULT_RADIO) & (ranges["model"] == "free-space")].iloc[0]
    slow = ranges[(ranges["radio"] == "xbee-pro-900hp-10k") & (ranges["case"] == "landed, two-ray")].iloc[0]
    top = {c: table.sort_values(f"rank_{c}").iloc[0] for c in ("flight", "ground", "hover")}
    n_radio = {c: int((table[f"hop_limit_{c}"] == "radio").sum()) for c in ("ground", "hover")}
    mantis = table[table["drone"] == "Yuneec Mantis Q"].iloc[0]
    moved = {c: int((table[f"rank_{c}"] != table["rank_flight"]).sum()) for c in ("ground", "hover")}
    rho = {c: _spearman(table["tjt_h_flight"].to_numpy(), table[f"tjt_h_{c}"].to_numpy()) for c in ("ground", "hover")}
    top3 = {c: ", ".join(table.sort_values(f"rank_{c}")["drone"].head(3)) for c in ("flight", "ground", "hover")}
    thr = {c: float(table[f"throughput_bps_{c}"].min()) / 1e3 for c in ("ground", "hover")}
    n_bound = {c: int(table.loc[table[f"hop_limit_{c}"] == "radio", f"hops_{c}"].max()) for c in ("ground", "hover")}

    lines = [
        "# Radio links bound the hop length",
        "",
        f"Table 3 of the selection paper (D = {D / 1e3:g} km, cell {CELL}, hop rule `{HOPS}`), {len(table)} drones, "
        f"with the default radio {radio.name}: {radio.transmit_power_dBm:g} dBm, {radio.frequency / 1e6:g} MHz, "
        f"sensitivity {radio.sensitivity_dBm:g} dBm at {radio.data_rate / 1e3:g} kbps (datasheet), "
        f"{radio.tx_gain_dBi:g} dBi dipoles, {radio.fade_margin_dB:g} dB fade margin: "
        f"path loss up to {radiolink.max_path_loss_dB(radio):.1f} dB.",
        "",
        "## Link ranges",
        "",
        f"- Radio horizon of two {ANTENNA_HEIGHT:g} m antennas: {geo:.2f} km on the geometric earth, "
        f"{std:.2f} km on the 4/3 earth.",
        f"- Landed relays, two-ray ground reflection (crossover "
        f"{float(radiolink.two_ray_crossover_distance(ANTENNA_HEIGHT, ANTENNA_HEIGHT, radio.frequency)):.2f} m): "
        f"{d_ground * 1e3:.0f} m per hop ({slow['radio_range_km'] * 1e3:.0f} m with the 10 kbps mode, "
        "-110 dBm).",
        f"- Free space would allow {fs['budget_distance_km']:.1f} km; the 4/3-earth horizon caps it at "
        f"{fs['radio_range_km']:.2f} km.",
        f"- Relays hovering at {HOVER_HEIGHT:g} m (air-to-ground, suburban): {d_hover:.2f} km per hop "
        + "(" + ", ".join(f"{r.tx_height_m:g} m: {r.radio_range_km:.2f} km" for r in ranges[
            (ranges["radio"] == radiolink.DEFAULT_RADIO) & (ranges["model"] == "air-to-ground")].itertuples()) + ").",
        "",
        "## Table 3 with the radio bound",
        "",
        f"- Flight range only: best {top['flight']['drone']} ({top['flight']['tjt_h_flight']:.2f} h, "
        f"n = {int(top['flight']['hops_flight'])}); top 3: {top3['flight']}.",
        f"- Landed relays: the radio binds for {n_radio['ground']} of {len(table)} drones, "
        f"each then needing n = {n_bound['ground']} drones; best {top['ground']['drone']} "
        f"({top['ground']['tjt_h_ground']:.1f} h = {top['ground']['tjt_h_ground'] / 24:.1f} days); top 3: "
        f"{top3['ground']}. TJT grows by a factor {table['tjt_ratio_ground'].min():.0f} to "
        f"{table['tjt_ratio_ground'].max():.0f}; {moved['ground']} drones change rank "
        f"(Spearman rho of the TJTs {rho['ground']:.3f}).",
        f"- Hovering relays at {HOVER_HEIGHT:g} m: the radio binds for {n_radio['hover']} of {len(table)} drones, "
        f"each then needing n = {n_bound['hover']} (flight-bound: "
        f"{', '.join(table.loc[table['hop_limit_hover'] == 'flight', 'drone']) or 'none'}); "
        f"best {top['hover']['drone']} ({top['hover']['tjt_h_hover']:.1f} h); "
        f"top 3: {top3['hover']}. TJT factor {table['tjt_ratio_hover'].min():.1f} to "
        f"{table['tjt_ratio_hover'].max():.1f}; {moved['hover']} drones change rank (rho {rho['hover']:.3f}).",
        f"- Yuneec Mantis Q (39.6 km flight range): n = {int(mantis['hops_flight'])} -> "
        f"{int(mantis['hops_ground'])} landed / {int(mantis['hops_hover'])} hovering; TJT "
        f"{mantis['tjt_h_flight']:.2f} h -> {mantis['tjt_h_ground']:.0f} h / {mantis['tjt_h_hover']:.0f} h; "
        f"rank {int(mantis['rank_flight'])} -> {int(mantis['rank_ground'])} / {int(mantis['rank_hover'])}.",
        f"- A hovering relay cannot recharge: hover endurance (proxy P(0) = E_0/t_f plus the 0.25 W transmit "
        f"power) {table['hover_endurance_h'].min() * 60:.1f} to {table['hover_endurance_h'].max() * 60:.1f} min "
        "after a full charge, so a hovering chain holds for minutes, a landed chain for as long as the sun shines.",
        f"- End-to-end throughput (slowest hop's Shannon rate x 1/2, half duplex): at least {thr['ground']:.0f} kbit/s "
        f"landed and {thr['hover']:.0f} kbit/s hovering: radio-bound hops sit at SNR = 0 dB + 10 dB margin. "
        f"This is the Shannon capacity over the assumed {radio.bandwidth / 1e3:g} kHz; the module signals at "
        f"{radio.data_rate / 1e3:g} kbps.",
        "",
        "## Radio links",
        "",
        "The selection paper sizes a hop by flight range alone, but a chain works only if each node hears the "
        "next. `optim rank --radio default` bounds the hop by the link budget of a Digi XBee-PRO 900HP "
        f"({radio.transmit_power_dBm:g} dBm, {radio.frequency / 1e6:g} MHz, {radio.sensitivity_dBm:g} dBm at "
        f"{radio.data_rate / 1e3:g} kbps, 2.15 dBi dipoles, {radio.fade_margin_dB:g} dB margin); "
        "`--radio-range-km R` sets a fixed range instead. The hop is min(flight range, radio range), the column "
        "`hop_limit` says which binds, Eq. (3) keeps its form with the new hop count, and `throughput_bps` gives "
        "the slowest hop's Shannon rate times a half-duplex factor 1/2. Landed drones have their antennas "
        f"{ANTENNA_HEIGHT:g} m above the ground: the radio horizon is {std:.1f} km (4/3 earth; {geo:.1f} km "
        f"geometric) and two-ray ground reflection (40 lg d - 20 lg(h_t h_r)) limits a hop to {d_ground * 1e3:.0f} m. "
        f"Table 3 then needs {n_bound['ground']} drones for 100 km and the best TJT becomes "
        f"{top['ground']['tjt_h_ground']:.0f} h ({top['ground']['drone']}) instead of "
        f"{top['flight']['tjt_h_flight']:.2f} h ({top['flight']['drone']}): the ranking follows the charge time, "
        f"not the range. Relays hovering at {HOVER_HEIGHT:g} m (`--relay hover`, air-to-ground link of "
        f"Al-Hourani et al.) reach {d_hover:.2f} km, {n_bound['hover']} drones and "
        f"{top['hover']['tjt_h_hover']:.0f} h at best, but hover only "
        f"{table['hover_endurance_h'].min() * 60:.0f}-{table['hover_endurance_h'].max() * 60:.0f} min on a full "
        "battery and cannot recharge in the air. Run `optim study radio-links` for the tables and the figure.",
    ]
    io.write_text(out / "findings.md", "\n".join(lines) + "\n")
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output folder")
    parser.add_argument("--small", action="store_true", help="small size (same as full for this study)")
    ns = parser.parse_args()
    print(main(ns.out, ns.small))
