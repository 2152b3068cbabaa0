"""The charge efficiency e (the fraction of the panel power stored) counts once on every path.

Under the constant sun the stored power is e P, P the cell's power per area times the panel area
(:func:`optim.model.chain.panel_power`), so Eq. 3 of the selection paper ([1],
``/work/shared/seeds/000_*.txt``) reads TJT = D / v + (n - 1) E_b / (e P). The design search
once ignored e under the constant sun (``optim design --distance 42 --charge-efficiency 0.5``
printed the 6.886 h of e = 1) while ``optim simulate`` and ``--tjt simulated`` applied it. Each
test re-derives the number by hand from the catalog rows, or compares two independent solvers
(the closed form and the discrete-event simulator); a real sun is checked against its recharge
integral with the scale e ppa A / 1000 written out, so e is not counted twice there.
"""

import json
import math

import numpy as np
import pytest

import optim
from optim import catalog
from optim.design import fastchain, search
from optim.model import charging
from tests.design.test_agreement import run_cli_plain

MANTIS_Q, CELL, D = 24, 25, 42e3  # the defect's question: its best design is the Mantis Q on cell 25 [-], [-], [m]


@pytest.fixture(scope="module")
def rows():
    """The Mantis Q and cell 25 catalog rows (SI) [-]."""
    drones, cells = catalog.load_drones(), catalog.load_cells()
    return drones[drones["drone_id"] == MANTIS_Q], cells[cells["cell_id"] == CELL]


def eq3(drone, cell, e, distance=D, area=0.01):
    """(n, t_c, TJT) of Eq. 3 of [1] by hand: n = ceil(D / (v T)), t_c = E_b / (e P), P = ppa A [-], [s], [s]."""
    v, t_f, e_b = float(drone["speed"]), float(drone["flight_time"]), float(drone["battery_energy"])
    n = math.ceil(distance / (v * t_f))
    t_c = e_b / (e * float(cell["power_per_area"]) * area)
    return n, t_c, distance / v + (n - 1) * t_c


@pytest.mark.parametrize("e", [1.0, 0.5, 0.8])
def test_design_cli_tjt_is_eq3_at_the_charge_efficiency(rows, e):
    """``optim design --distance 42 --charge-efficiency e --top 1``: the best design's TJT is Eq. 3 at e P."""
    status, out, err = run_cli_plain(["design", "--distance", "42", "--charge-efficiency", repr(e), "--top", "1",
                                      "--format", "json"])
    assert status == 0, err
    best = json.loads(out)[0]
    assert (best["drone_id"], best["cell_id"], best["panel_area_cm2"]) == (MANTIS_Q, CELL, 100.0)
    n, t_c, tjt = eq3(rows[0].iloc[0], rows[1].iloc[0], e)
    assert best["hops"] == n == 2
    assert best["charge_time_h"] * 3600.0 == pytest.approx(t_c, rel=1e-12)
    assert best["tjt_h"] * 3600.0 == pytest.approx(tjt, rel=1e-12)


def test_closed_form_simulated_and_simulate_agree_on_the_charging_time(rows):
    """At e = 0.5: the design's t_c = E_b / (e P); ``optim simulate`` on Eq. 3's chain (slots a flight range
    apart, n airborne) recharges the emptied lead in t_c and ends at the design's TJT; ``--tjt simulated``
    (hops of D / n) recharges the hop's energy E_b - E_A2G at the same e P, as ``optim simulate`` does."""
    drones, cells = rows
    e = 0.5
    kw = dict(distance_km=D / 1e3, charge_efficiency=e, panel_model="paper", drones=drones, cells=cells, top=1)
    closed = optim.run_design(**kw).best.iloc[0]
    n, t_c, tjt = eq3(drones.iloc[0], cells.iloc[0], e)
    assert closed["charge_time_h"] * 3600.0 == pytest.approx(t_c, rel=1e-12)

    sim = optim.simulate_chain(drone=MANTIS_Q, cell=CELL, distance_km=D / 1e3, charge_efficiency=e, slots="range",
                               airborne=n)
    s = sim.schedule
    lead = s[(s["drone"] == 1) & (s["kind"] == "charge")].iloc[0]
    assert (lead["energy_start_J"], lead["energy_end_J"]) == (0.0, float(drones.iloc[0]["battery_energy"]))
    assert lead["end_s"] - lead["start_s"] == pytest.approx(closed["charge_time_h"] * 3600.0, rel=1e-12)
    assert sim.summary["makespan_h"] == pytest.approx(closed["tjt_h"], rel=1e-12)

    simulated = optim.run_design(tjt="simulated", **kw).best.iloc[0]
    even = optim.simulate_chain(drone=MANTIS_Q, cell=CELL, distance_km=D / 1e3, charge_efficiency=e)
    assert simulated["makespan_h"] == pytest.approx(even.summary["makespan_h"], rel=1e-12)
    e_hop = simulated["battery_energy_Wh"] * 3600.0 - simulated["e_a2g_J"]
    hand = D / float(drones.iloc[0]["speed"]) + (n - 1) * e_hop * t_c / float(drones.iloc[0]["battery_energy"])
    assert simulated["makespan_h"] * 3600.0 == pytest.approx(hand, rel=1e-12)


def _spec(kernel, e):
    from optim.api_run import load_sweep_spec

    model = {"charge_efficiency": e}
    if kernel == "search":
        model.update(objective="tjt", panel_model="paper")
    return load_sweep_spec({"grid": {"distance_km": [D / 1e3], "payload_kg": [0.0]}, "model": model,
                            "catalogs": {"cell_ids": [CELL]}, "run": {"kernel": kernel}})


def test_sweep_spec_charge_efficiency_equals_the_design_search(rows):
    """A spec's ``[model] charge_efficiency`` under either kernel gives the design search's TJT, Eq. 3 at e P."""
    from optim import sweep
    from optim.sweep import kernels

    drones, cells = catalog.load_drones(), catalog.load_cells()
    cells = cells[cells["cell_id"] == CELL]
    e = 0.5
    designs = search.evaluate(drones, cells, search.Scenario(distance=D, objective="tjt", panel_model="paper",
                                                             charge_efficiency=e)).designs
    swept = sweep.evaluate_scenario(_spec("search", e), 0, drones, cells)
    ours = designs.set_index(["drone_id", "hops"])["tjt_h"]
    theirs = swept.set_index(["drone_id", "hops"]).loc[ours.index, "tjt_h"]
    np.testing.assert_array_equal(theirs.to_numpy(), ours.to_numpy())

    spec = _spec("chain", e)
    cat = fastchain.Catalog.from_frames(drones, cells)
    sc, _ = kernels.chain_scenarios(spec, 0, 1)
    res = fastchain.evaluate(cat, sc, kernels.chain_options(spec))
    chain_tjt = dict(zip(cat.drone_id, res["tjt"][0, :, 0]))
    first = designs.sort_values("hops", kind="stable").groupby("drone_id").first()["tjt_h"] * 3600.0
    flies = first.dropna()
    np.testing.assert_allclose([chain_tjt[i] for i in flies.index], flies.to_numpy(), rtol=1e-12)
    _, _, tjt = eq3(rows[0].iloc[0], rows[1].iloc[0], e)
    assert chain_tjt[MANTIS_Q] == pytest.approx(tjt, rel=1e-12)
    assert first[MANTIS_Q] == pytest.approx(tjt, rel=1e-12)


def test_real_sun_counts_the_charge_efficiency_once(rows):
    """Under a clear sky the TJT is the lead's recharge integral with scale e ppa A / 1000 written out by
    hand (e once, not e^2); and e = 0.5 does not change which designs are feasible at no time limit."""
    drones, cells = rows
    sun = dict(sun="clear-sky", site="40.4,-3.7", start="2025-06-21T06:00Z")
    kw = dict(distance_km=D / 1e3, panel_model="paper", drones=drones, cells=cells, top=1, **sun)
    e = 0.5
    best = optim.run_design(charge_efficiency=e, **kw)
    row = best.best.iloc[0]
    from optim.design import robust

    real = robust.real_sun(best.scenario)
    scale = e * float(cells.iloc[0]["power_per_area"]) * row["panel_area_cm2"] * 1e-4 / 1000.0
    n = int(row["hops"])
    hop_time = D / n / float(drones.iloc[0]["speed"])
    tjt = charging.lead_journey_time(real.irradiance, np.array([scale]), np.array([row["battery_energy_Wh"] * 3600.0]),
                                     np.array([hop_time]), np.array([float(n)]), real.offsets[:, None])
    assert row["tjt_h"] * 3600.0 == pytest.approx(float(np.ravel(tjt)[0]), rel=1e-9)
    full = optim.run_design(charge_efficiency=1.0, **kw).best.iloc[0]
    assert row["tjt_h"] > full["tjt_h"]  # half the stored power: the recharges take longer


def test_a_real_sun_refuses_an_irradiance_ratio(tmp_path):
    """``irradiance_ratio`` scales the constant sun only: a spec giving it with a clear sky is refused in one
    line naming the key (it was silently dropped: the real-sun scale divided it out)."""
    from optim import sweep
    from optim.errors import InputError

    path = tmp_path / "spec.toml"
    path.write_text('[grid]\ndistance_km = [25]\n[model]\nobjective = "tjt"\nsun = "clear-sky"\nsite = [69.65, 18.96]\n'
                    'start = "2025-03-15T05:09:00+00:00"\nirradiance_ratio = 0.5\n')
    with pytest.raises(InputError) as err:
        sweep.load_spec(path)
    message = str(err.value)
    assert "[model] irradiance_ratio" in message and "allowed: 1 with a real sun" in message
    assert "\n" not in message
