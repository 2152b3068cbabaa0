"""The designs the selection paper [1] prints in its Tables 8 and 9, computed by the toolkit.

[1] Tables 8 (payload 0 kg) and 9 (payload 0.2 kg): chains over D = 100 km with solar cell 25 and a
100 cm^2 panel; for each, the drone, the number of drones n and the printed chain cost [USD].
:func:`paper_designs` evaluates the same designs with :func:`optim.design.search.evaluate` so a
figure can put the printed costs beside the toolkit's TJT.
"""

from __future__ import annotations

import math

from optim.errors import OptimError

#: Designs of Tables 8 and 9 of the selection paper (D = 100 km, cell 25, 100 cm^2 panel):
#: (table, payload [kg], drone, hops, printed cost [USD]).
PAPER_DESIGNS = (
    ("8", 0.0, "Yuneec Mantis Q", 3, 1800.0),
    ("8", 0.0, "Overmax OV-X-Bee Drone 2.4", 25, 3700.0),
    ("8", 0.0, "Hubsan X4 H107D", 20, 5000.0),
    ("9", 0.2, "Yuneec Mantis Q", 4, 2400.0),
    ("9", 0.2, "Hubsan H501A", 6, 2400.0),
    ("9", 0.2, "Overmax X-Bee Drone 8.0", 9, 2700.0),
)
#: Chain length of Tables 8/9 [km].
PAPER_DISTANCE_KM = 100.0
#: Solar cell of Tables 8/9 [-].
PAPER_CELL_ID = 25
#: Panel area of Tables 8/9 [cm2].
PAPER_PANEL_AREA_CM2 = 100.0


def paper_designs(payload_kg, model=None, drones=None, cells=None):
    """The paper's Table 8/9 designs at one payload, with TJT and cost computed by the toolkit.

    Parameters
    ----------
    payload_kg : float
        0 (Table 8) or 0.2 (Table 9) [kg].
    model : dict, optional
        Options of :class:`optim.design.search.Scenario` (as ``Spec.model``) [-].
    drones, cells : pandas.DataFrame, optional
        Catalogs (bundled by default) [-].

    Returns
    -------
    pandas.DataFrame
        Columns ``table`` [-], ``drone`` [-], ``hops`` [-], ``cost_usd_printed`` [USD],
        ``cost_usd`` [USD], ``tjt_h`` [h] (NaN where the toolkit finds the design infeasible) [-].
    """
    import pandas as pd

    from optim import catalog
    from optim.design import search

    rows = [r for r in PAPER_DESIGNS if abs(r[1] - payload_kg) < 1e-12]
    if not rows:
        return pd.DataFrame(columns=["table", "drone", "hops", "cost_usd_printed", "cost_usd", "tjt_h"])
    drones = catalog.drones() if drones is None else drones
    cells = catalog.cells() if cells is None else cells
    # the paper's designs under the paper's panel (100 cm^2, no panel mass, flat charging system)
    model = {k: v for k, v in (model or {}).items()
             if k not in ("max_hops", "max_tjt", "budget", "objective", "panel_area_range", "max_panel_area",
                          "panel_areal_density", "panel_price_per_area")}
    model["panel_model"] = "paper"
    out = []
    for table, payload, name, hops, printed in rows:
        d = drones[drones["model"] == name]
        c = cells[cells["cell_id"] == PAPER_CELL_ID]
        tjt = cost = math.nan
        if len(d) and len(c):
            scenario = search.Scenario(distance=PAPER_DISTANCE_KM * 1e3, payload=payload, objective="tjt",
                                       max_hops=hops, panel_areas=(PAPER_PANEL_AREA_CM2 * 1e-4,), **model)
            try:
                res = search.evaluate(d, c, scenario).designs
                hit = res[(res["hops"] == hops) & res["feasible"]]
                if len(hit):
                    tjt, cost = float(hit["tjt_h"].iloc[0]), float(hit["cost_usd"].iloc[0])
            except OptimError:  # a mark the toolkit cannot compute stays NaN; other errors are bugs
                pass
        out.append({"table": table, "drone": name, "hops": hops, "cost_usd_printed": printed,
                    "cost_usd": cost, "tjt_h": tjt})
    return pd.DataFrame(out)
