"""A parameter study of the battery paper: the optimum battery mass over energy density and height.

Yan, Yang, Chen, Fahmy (IEEE Wireless Commun. Lett.) maximise the energy left for
communication E_A2G over the battery mass m_b for the rotor of Zeng et al. 2019. Here the
optimum (exact model, bisection) is computed for battery specific energies of 150-350 Wh/kg
at the paper's three heights (battery mass bounded at 100 kg, not the CLI's 20 kg, so every
optimum is interior); the optimum battery mass and its E_A2G are plotted, the hover time is in
the CSV.

Run ``python examples/battery_study.py [OUT_DIR]`` (a temporary folder by default). Writes
``battery_study.csv`` and ``battery_study.png``.
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

import optim  # noqa: E402

DENSITIES_WH_KG = [150, 200, 250, 300, 350]  # below ~150 Wh/kg the 40 km round trip does not close
HEIGHTS_M = [100, 300, 500]
MAX_BATTERY_KG = 100.0  # wide enough that every optimum is interior, not the bound


def main(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = [optim.optimise_battery(height_m=HEIGHTS_M, energy_density_wh_kg=w, max_battery_mass_kg=MAX_BATTERY_KG)
            .assign(energy_density_wh_kg=w) for w in DENSITIES_WH_KG]
    table = pd.concat(rows, ignore_index=True)
    table.to_csv(out / "battery_study.csv", index=False)

    fig, (ax_m, ax_e) = plt.subplots(1, 2, figsize=(9, 3.5))
    for height, group in table.groupby("height_m"):
        ax_m.plot(group["energy_density_wh_kg"], group["battery_mass_kg"], "o-", label=f"H = {height:g} m")
        ax_e.plot(group["energy_density_wh_kg"], group["e_a2g_J"] / 1e6, "o-", label=f"H = {height:g} m")
    ax_m.set(xlabel="battery specific energy [Wh/kg]", ylabel="optimum battery mass [kg]")
    ax_e.set(xlabel="battery specific energy [Wh/kg]", ylabel="E_A2G at the optimum [MJ]")
    ax_m.legend()
    fig.tight_layout()
    fig.savefig(out / "battery_study.png", dpi=100)
    plt.close(fig)
    print(table[["energy_density_wh_kg", "height_m", "battery_mass_kg", "e_a2g_J", "hover_time_s"]]
          .to_string(index=False))
    return out


if __name__ == "__main__":
    print("wrote", main(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="battery_study_")))
