"""The bounds taken before the real-sun journeys hold under a sun brighter than 1000 W/m^2.

The hop count, the battery cap and the max-tjt check of the design search are bounded from
D / v + (n - 1) E / P before any real-sun journey; with P the constant sun's power (1000 W/m^2)
they cut designs that a clear sky at altitude, brighter than that, makes feasible or best. Each
test compares the search with a limit against the search without it, the limit applied to the
real-sun TJT afterwards: the same feasible designs and the same best ones.
"""

import pytest

import optim
from optim.design import robust
from optim.design.search import Scenario

#: The Atacama at 4500 m on the December solstice, from 10:00 local time: a flat panel's clear sky
#: peaks at 1440 W/m^2 (Ineichen), the day's charges are short, the journeys end within hours.
SUN = dict(sun="clear-sky", site="-23,-67.8,4500", start="2025-12-21T13:00Z")
DRONES = ("Hubsan H501A", "Yuneec Mantis Q", "DJI Mavic Mini")


@pytest.fixture(scope="module")
def catalogs():
    from optim import catalog

    drones = catalog.load_drones()
    cells = catalog.load_cells()
    return drones[drones["model"].isin(DRONES)], cells[cells["cell_id"].isin([17, 20, 21, 25])]


@pytest.fixture(scope="module")
def unlimited(catalogs):
    """Every design up to 12 hops under that sun, without a time limit [-]."""
    drones, cells = catalogs
    res = optim.run_design(distance_km=20, objective="energy", max_hops=12, panel_area_cm2=[400], top=10**6,
                           drones=drones, cells=cells, **SUN)
    return res.designs


def test_the_sun_is_brighter_than_the_constant_one():
    sc = Scenario(objective="tjt", sun="clear-sky", site=(-23.0, -67.8, 4500.0), start=SUN["start"])
    assert robust.real_sun(sc).irradiance.peak_until(6 * 3600.0) > 1400.0


def _key(frame):
    return [tuple(r) for r in frame[["drone", "cell_id", "hops"]].itertuples(index=False)]


@pytest.mark.parametrize("objective, max_tjt_h", [("energy", 3.0), ("energy", 6.0), ("tjt", 3.0), ("cost", 6.0)])
def test_a_time_limit_cuts_no_design_the_real_sun_makes_feasible(catalogs, unlimited, objective, max_tjt_h):
    """With the limit the search finds the designs (and the best) that the unlimited search finds
    within it: it missed the 3-hop Hubsan H501A (5.29 h, 47.4 kJ) for 6 h and marked the 2-hop one
    (2.94 h, 35.2 kJ) over 3 h, from Eq. 3 at 1000 W/m^2 (the bound's 1 + (6 h - D/v) P / E)."""
    drones, cells = catalogs
    res = optim.run_design(distance_km=20, objective=objective, max_tjt_h=max_tjt_h, max_hops=12, panel_area_cm2=[400],
                           top=10**6, drones=drones, cells=cells, **SUN)
    want = unlimited[unlimited["feasible"] & (unlimited["tjt_h"] <= max_tjt_h)]
    got = res.feasible
    assert len(want) >= 5
    assert sorted(_key(got)) == sorted(_key(want))
    column, ascending = {"energy": ("e_a2g_J", False), "tjt": ("tjt_h", True), "cost": ("cost_usd", True)}[objective]
    best = want.sort_values(column, ascending=ascending, kind="stable").iloc[0]
    assert got.iloc[0][column] == pytest.approx(best[column], rel=1e-12)
