"""Figures of the simulator's results (matplotlib, imported where a figure is drawn).

Plotting is not physics: the schedules drawn here come from :mod:`optim.model.schedule`.

References
----------
.. [1] Woźniak, Jessa, Selection of solar powered UAVs for a long range data acquisition chain,
   Sensors 21 (2021) 2772, :doi:`10.3390/s21082772` (Fig. 2 protocol, Eq. 3).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def gantt_chart(result, path, title=None):
    """Draw the schedule as a Gantt chart PNG (one row per drone; night shaded under real sun).

    Parameters
    ----------
    result : optim.model.schedule.SimulationResult
        A simulation outcome [-].
    path : str or Path
        Output file, written atomically through :func:`optim.io.save_figure` [-].
    title : str, optional
        Figure title [-].

    Returns
    -------
    pathlib.Path
        The written file [-].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    from optim.io import save_figure

    frame = result.schedule
    n = result.hops
    colours = {"fly": "#1f77b4", "charge": "#f2a900", "wait": "#b0b0b0"}
    height = min(0.8 + 0.28 * n, 14.0)
    fig, ax = plt.subplots(figsize=(11, max(2.6, height)), dpi=110)
    span_h = result.makespan / 3600.0
    profile = result.power_profile
    if profile is not None and getattr(profile.irradiance, "has_night", False):
        grid = np.linspace(0.0, result.makespan, 4000)
        dark = profile.irradiance.irradiance(grid) <= 0.0
        edges = np.flatnonzero(np.diff(np.concatenate(([0], dark.astype(int), [0]))))
        for a, b in zip(edges[::2], edges[1::2]):
            ax.axvspan(grid[a] / 3600.0, grid[min(b, grid.size - 1)] / 3600.0, color="#1a237e",
                       alpha=0.12, lw=0)
    for kind in ("wait", "charge", "fly"):
        part = frame[frame["kind"] == kind]
        for drone, group in part.groupby("drone"):
            bars = list(zip(group["start_s"] / 3600.0, (group["end_s"] - group["start_s"]) / 3600.0))
            min_width = span_h * 0.0015 if kind == "fly" else 0.0
            bars = [(a, max(w, min_width)) for a, w in bars]
            ax.broken_barh(bars, (drone - 0.38, 0.76), facecolors=colours[kind], lw=0)
    ax.axvline(result.tjt / 3600.0, color="#c62828", ls="--", lw=1.2)
    ax.set_ylim(n + 0.7, 0.3)
    step = max(1, int(math.ceil(n / 25)))
    ax.set_yticks(range(1, n + 1, step))
    ax.set_yticklabels([("1 (lead)" if d == 1 else str(d)) for d in range(1, n + 1, step)])
    ax.set_ylabel("drone")
    ax.set_xlabel("time since the first take-off [h]" if result.start is None
                  else f"time since {result.start.strftime('%Y-%m-%d %H:%M')} UTC [h]")
    ax.set_xlim(0, max(span_h, result.tjt / 3600.0) * 1.02)
    ax.grid(axis="x", color="#dddddd", lw=0.6)
    ax.set_axisbelow(True)
    handles = [Patch(color=colours[k], label=k) for k in ("fly", "charge", "wait")]
    handles.append(plt.Line2D([], [], color="#c62828", ls="--", label="TJT (lead schedule)"))
    if profile is not None and getattr(profile.irradiance, "has_night", False):
        handles.append(Patch(color="#1a237e", alpha=0.12, label="night"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    ax.set_title(title or (f"Chain of {n} drones, K = {result.airborne_limit}: makespan "
                           f"{span_h:.2f} h, TJT {result.tjt_h:.2f} h"))
    fig.tight_layout()
    path = Path(path)
    save_figure(path, fig)
    return path
