"""Reproduce Figs. 2 and 3 of the battery-weight paper and compare with its figure-read values.

Writes, under ``studies/output/battery_paper/`` (or ``--out``):

- ``fig2.png`` / ``fig2.csv``: throughput (both readings of Eq. 5), E_A2G and hover time
  versus battery mass for H = 100, 300, 500 m; exact model (Eq. 7) and quadratic
  approximation (Eq. 13), optimum markers.
- ``fig3.png`` / ``fig3.csv``: m_b* versus m0, V_v and V_h by Eq. 14 (as in the paper) and
  by the exact model (bisection, within [0, 20] kg).
- ``comparison.md``: the values read off the paper's figures beside the toolkit's values.

Run ``python studies/battery_paper.py [--out DIR] [--small]``.

References
----------
.. [1] H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, "Optimum Battery Weight for Maximizing
   Available Energy in UAV-Enabled Wireless Communications", IEEE Wireless Commun. Lett.
.. [2] Y. Zeng, J. Xu, R. Zhang, "Energy Minimization for Wireless Communication With
   Rotary-Wing UAV", IEEE Trans. Wireless Commun. 18(4), 2329-2345, 2019.
"""

from __future__ import annotations

import argparse
import pathlib

DEFAULT_OUT = pathlib.Path(__file__).resolve().parent / "output" / "battery_paper"
HEIGHTS = (100.0, 300.0, 500.0)
COLOURS = {100.0: "#1f77b4", 300.0: "#d62728", 500.0: "#2ca02c"}


def _curves(masses):
    """Long table of Fig. 2: one row per (height, model, battery mass)."""
    import pandas as pd

    from optim.model import energy
    from optim.model import link
    from optim.model import propulsion

    rows = []
    for h in HEIGHTS:
        p_hover = propulsion.hover_power(5.5 + masses)
        for model in ("exact", "approx"):
            if model == "exact":
                e = energy.available_energy(masses, h)
            else:
                e = energy.available_energy_quadratic(masses, h)
            rows.append(pd.DataFrame({
                "height_m": h,
                "model": model,
                "battery_mass_kg": masses,
                "e_a2g_J": e,
                "hover_time_s": e / p_hover,
                "throughput_si_bits_per_Hz": link.achievable_rate(e, p_hover, h, units="si"),
                "throughput_paper_bits_per_Hz": link.achievable_rate(e, p_hover, h, units="paper"),
            }))
    return pd.concat(rows, ignore_index=True)


def _optima():
    """Optimum masses of Fig. 2 for every objective, model and reading."""
    import numpy as np

    from optim.design import battery

    mission = battery.Mission(height=np.array(HEIGHTS))
    out = {}
    for objective, units in (("energy", "si"), ("hover-time", "si"), ("throughput", "si"), ("throughput", "paper")):
        for method in ("bisection", "approx"):
            res = battery.optimise(mission, method=method, objective=objective, units=units)
            out[(objective, units, method)] = res
    return out


def _fig3_table(small):
    import numpy as np
    import pandas as pd

    from optim.design import battery
    from optim.model import energy

    n = 15 if small else 60
    rows = []
    sweeps = {
        "airframe_mass": np.linspace(1.0, 15.0, n),
        "climb_speed": np.linspace(1.0, 10.0, n),
        "speed": np.linspace(10.0, 35.0, n),
    }
    for name, values in sweeps.items():
        heights = (300.0,) if name == "speed" else HEIGHTS
        for h in heights:
            kw = {name: values}
            mission = battery.Mission(height=h, **kw)
            eq14 = energy.approximate_optimum_battery_mass(**mission.quadratic_kwargs())
            exact = battery.bisection(mission)
            rows.append(pd.DataFrame({
                "sweep": name,
                "height_m": h,
                "value": values,
                "eq14_battery_mass_kg": eq14,
                "exact_battery_mass_kg": exact.battery_mass,
                "exact_e_a2g_J": exact.e_a2g,
                "exact_at_bound": exact.at_bound.astype(str),
                "exact_status": exact.status.astype(str),
            }))
    return pd.concat(rows, ignore_index=True)


def _plot_fig2(curves, optima, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from optim.io import save_figure

    panels = [
        ("throughput_paper_bits_per_Hz", "(a) throughput, Eq. 5 as printed", "throughput R [bit/Hz]",
         ("throughput", "paper")),
        ("throughput_si_bits_per_Hz", "(a') throughput, Eq. 5 in SI units", "throughput R [bit/Hz]",
         ("throughput", "si")),
        ("e_a2g_J", "(b) energy for communication", "$E_{A2G}$ [MJ]", ("energy", "si")),
        ("hover_time_s", "(c) hover time on $E_{A2G}$", "hover time [min]", ("hover-time", "si")),
    ]
    scale = {"e_a2g_J": 1e-6, "hover_time_s": 1.0 / 60.0}
    fig, axes = plt.subplots(2, 2, figsize=(11.5, 8.5), constrained_layout=True)
    for ax, (column, title, ylabel, key) in zip(axes.ravel(), panels):
        f = scale.get(column, 1.0)
        for i, h in enumerate(HEIGHTS):
            colour = COLOURS[h]
            for model, style in (("exact", "-"), ("approx", "--")):
                sel = curves[(curves["height_m"] == h) & (curves["model"] == model)]
                label = f"H = {h:.0f} m, {'exact (7)' if model == 'exact' else 'approx. (13)'}"
                ax.plot(sel["battery_mass_kg"], sel[column] * f, style, color=colour, lw=1.6, label=label)
            for method, marker in (("bisection", "o"), ("approx", "x")):
                res = optima[(key[0], key[1], method)]
                mb = res.battery_mass[i]
                ax.plot([mb], [res.objective_value[i] * f], marker, color=colour, ms=8, mew=2, mfc="none" if marker == "o" else colour)
                ax.axvline(mb, color=colour, lw=0.6, ls=":" if method == "approx" else "-", alpha=0.6)
        ax.axhline(0.0, color="black", lw=0.8)
        ax.set_title(title)
        ax.set_xlabel("battery mass $m_b$ [kg]")
        ax.set_ylabel(ylabel)
        ax.set_xlim(0, 20)
        ax.grid(True, alpha=0.3)
        lo = np.nanmin([np.nanmax(curves[column] * f) * -0.6, 0])
        ax.set_ylim(lo, np.nanmax(curves[column] * f) * 1.1)
    axes[0, 0].legend(fontsize=8, loc="lower right", ncol=1)
    axes[0, 1].plot([], [], "ko", mfc="none", label="optimum, exact (Algorithm 1)")
    axes[0, 1].plot([], [], "kx", label="optimum, approximation")
    axes[0, 1].legend(fontsize=8, loc="lower right")
    fig.suptitle("Fig. 2 of the battery-weight paper: $m_0$ = 5.5 kg, D = 40 km, V = 25 m/s, "
                 "$V_v$ = 4 m/s, a = 2 m/s$^2$, 150 Wh/kg, $\\eta$ = 0.9")
    save_figure(path, fig, dpi=130)


def _plot_fig3(table, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from optim.io import save_figure

    panels = [("airframe_mass", "(a) versus airframe mass", "airframe mass $m_0$ [kg]"),
              ("climb_speed", "(b) versus vertical speed", "vertical speed $V_v$ [m/s]"),
              ("speed", "(c) versus horizontal speed (H = 300 m)", "horizontal speed $V_h$ [m/s]")]
    fig, axes = plt.subplots(1, 3, figsize=(14.5, 4.6), constrained_layout=True)
    for ax, (name, title, xlabel) in zip(axes, panels):
        sub = table[table["sweep"] == name]
        for h in sorted(sub["height_m"].unique()):
            sel = sub[sub["height_m"] == h]
            colour = COLOURS[h]
            ax.plot(sel["value"], sel["eq14_battery_mass_kg"], "--", color=colour, lw=1.6,
                    label=f"H = {h:.0f} m, Eq. (14)")
            feasible = sel["exact_e_a2g_J"] >= 0
            ax.plot(sel["value"], sel["exact_battery_mass_kg"].where(feasible), "-", color=colour, lw=1.6,
                    label=f"H = {h:.0f} m, exact")
            if (~feasible).any():
                ax.plot(sel["value"], sel["exact_battery_mass_kg"].where(~feasible), ":", color=colour, lw=2.2)
        ax.plot([], [], ":", color="grey", lw=2.2, label="exact, $E_{A2G}$ < 0 (infeasible)")
        ax.axhline(20.0, color="black", lw=0.8, ls=":", label="$m_{b,max}$ = 20 kg")
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("optimum battery mass $m_b^*$ [kg]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7.5)
    fig.suptitle("Fig. 3 of the battery-weight paper: optimum battery mass by Eq. (14) and exactly")
    save_figure(path, fig, dpi=130)


def _comparison(optima):
    import numpy as np

    from optim.design import battery
    from optim.model import energy

    def om(objective, units, method, i):
        return float(optima[(objective, units, method)].battery_mass[i])

    eq14_printed = energy.approximate_optimum_battery_mass(np.array(HEIGHTS), printed_second_derivative=True)
    speeds = battery.Mission(height=300.0, speed=np.array([15.0, 30.0]))
    eq14_v = energy.approximate_optimum_battery_mass(**speeds.quadratic_kwargs())
    exact_v = battery.bisection(speeds)
    e_at_eq14 = energy.available_energy(np.minimum(eq14_v, 20.0), 300.0, speed=np.array([15.0, 30.0]))

    lines = [
        "# Battery-weight paper: figure-read values versus the toolkit",
        "",
        "Paper: H. Yan, S.-H. Yang, Y. Chen, S. A. Fahmy, \"Optimum Battery Weight for Maximizing",
        "Available Energy in UAV-Enabled Wireless Communications\", IEEE Wireless Commun. Lett.;",
        "rotor of Zeng et al. 2019, Table I. Settings of section IV: m0 = 5.5 kg, D = 40 km,",
        "V = 25 m/s, V_v = 4 m/s, a = 2 m/s^2, 150 Wh/kg, eta = 0.9, m_b in [0, 20] kg.",
        "",
        "The paper's values are read off its plots (about +-0.5 to 1 kg). \"si\" adds the",
        "transmit power as 10 W to P(0) in Eq. 5; \"paper\" adds the literal 10^(40/10) = 10,000",
        "(seed note 6). Energy and hover-time optima do not depend on that reading.",
        "",
        "| quantity | paper (read off) | toolkit exact, si | toolkit exact, paper units | toolkit Eq. 13/14 approx. | note |",
        "|---|---|---|---|---|---|",
    ]

    def row(q, paper, si, pap, appr, note):
        lines.append(f"| {q} | {paper} | {si} | {pap} | {appr} | {note} |")

    for i, h in ((0, 100), (2, 500)):
        row(f"Fig. 2(a) optimum m_b, H = {h} m (throughput)", "16.5 kg" if h == 100 else "14.5 kg",
            f"{om('throughput', 'si', 'bisection', i):.2f} kg", f"{om('throughput', 'paper', 'bisection', i):.2f} kg",
            f"{om('throughput', 'paper', 'approx', i):.2f} kg (paper units)",
            "reproduced with the literal units; the SI reading moves it to the hover-time optimum")
        row(f"Fig. 2(b) optimum m_b, H = {h} m (E_A2G)", "not stated (\"similar observations\")",
            f"{om('energy', 'si', 'bisection', i):.2f} kg", f"{om('energy', 'si', 'bisection', i):.2f} kg",
            f"{om('energy', 'si', 'approx', i):.2f} kg",
            "the E_A2G optimum lies above the Fig. 2(a) reading; the paper-unit throughput optimum matches it")
    gap = om("energy", "si", "bisection", 1) - om("energy", "si", "approx", 1)
    row("Fig. 2(b) gap exact - Eq. 13 optimum, H = 300 m", "about 1.5 kg", f"{gap:.2f} kg", f"{gap:.2f} kg",
        f"{om('energy', 'si', 'bisection', 1):.2f} - {om('energy', 'si', 'approx', 1):.2f}", "approximation below exact, as stated")
    for i, h in enumerate(HEIGHTS):
        row(f"Fig. 2(c) hover-time optimum, H = {h:.0f} m", "about 10.5 kg",
            f"{om('hover-time', 'si', 'bisection', i):.2f} kg", f"{om('hover-time', 'si', 'bisection', i):.2f} kg",
            f"{om('hover-time', 'si', 'approx', i):.2f} kg",
            "E_A2G / P(0), no units reading; the caption's tau = E_A2G / (P_t + P(0)) peaks with the throughput: "
            f"{om('throughput', 'si', 'bisection', i):.2f} kg in SI units, at the Fig. 2(a) mass under the literal "
            "units, so Fig. 2(a) and 2(c) need different readings")
    row("Fig. 3(c) m_b*, V_h = 15 m/s, H = 300 m (Eq. 14)", "about 2 kg, E_A2G < 0",
        f"exact {exact_v.battery_mass[0]:.2f} kg, E_A2G = {exact_v.e_a2g[0] / 1e6:.2f} MJ ({exact_v.status[0]})",
        "same", f"{eq14_v[0]:.2f} kg, E_A2G = {e_at_eq14[0] / 1e6:.2f} MJ", "reproduced; reported infeasible")
    row("Fig. 3(c) m_b*, V_h = 30 m/s, H = 300 m (Eq. 14)", "beyond 20 kg",
        f"exact {exact_v.battery_mass[1]:.2f} kg (at_bound = {exact_v.at_bound[1]})", "same",
        f"{eq14_v[1]:.2f} kg", "reproduced; clipped to the 20 kg bound")
    printed_text = ", ".join(f"{v:.2f}" for v in eq14_printed)
    corrected_text = ", ".join(f"{om('energy', 'si', 'approx', i):.2f}" for i in range(3))
    lines += [
        "",
        "## Printed formulas that were corrected",
        "",
        "- Eq. 8, dE_vF/dm_b: the term -(V_v g / 2a)(zeta_1 + zeta_2) must be +(V_v g / 2a)(zeta_1 + zeta_2)"
        " (checked against CasADi automatic differentiation).",
        "- Eq. 12, h''(0): the last term +m0 g^3 H / (V_v rho^2 A^2 zeta_3^3) must carry a minus sign.",
        f"  With the printed sign Eq. 14 gives {printed_text} kg at H = 100, 300,"
        f" 500 m instead of {corrected_text} kg.",
        "",
        "## Exact optima of the toolkit (bisection + Newton, |dm| < 1e-9 kg)",
        "",
        "| H [m] | E_A2G | hover time | throughput, si | throughput, paper units |",
        "|---|---|---|---|---|",
    ]
    for i, h in enumerate(HEIGHTS):
        lines.append(f"| {h:.0f} | {om('energy', 'si', 'bisection', i):.4f} kg | {om('hover-time', 'si', 'bisection', i):.4f} kg"
                     f" | {om('throughput', 'si', 'bisection', i):.4f} kg | {om('throughput', 'paper', 'bisection', i):.4f} kg |")
    return "\n".join(lines) + "\n"


def main(out=None, small=False):
    """Regenerate Figs. 2-3 and the comparison table.

    Parameters
    ----------
    out : str or pathlib.Path, optional
        Output folder; ``studies/output/battery_paper/`` by default [-].
    small : bool
        Coarser grids (for tests) [-].

    Returns
    -------
    pathlib.Path
        The output folder.
    """
    import numpy as np

    from optim.io import write_csv, write_text

    out = pathlib.Path(out) if out is not None else DEFAULT_OUT
    masses = np.linspace(0.0, 20.0, 81 if small else 401)
    curves = _curves(masses)
    optima = _optima()
    table = _fig3_table(small)
    write_csv(out / "fig2.csv", curves)
    write_csv(out / "fig3.csv", table)
    _plot_fig2(curves, optima, out / "fig2.png")
    _plot_fig3(table, out / "fig3.png")
    write_text(out / "comparison.md", _comparison(optima))
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output folder (default studies/output/battery_paper/)")
    parser.add_argument("--small", action="store_true", help="coarse grids")
    ns = parser.parse_args()
    print(main(ns.out, ns.small))
