"""Property: on any small search spec the chunk solved at once equals the search scenario by scenario.

Hypothesis draws a spec (grid axes, model options, a few bundled drones and cells, a chunk size),
loads it with :func:`optim.sweep.load_spec` (a spec the loader refuses with InputError is skipped:
that is correct behaviour) and, for every chunk, compares
:func:`optim.sweep.search_kernel.run_search_chunk` with the per-scenario path of
:func:`optim.sweep.evaluate_scenario` (designs and fronts) to the tolerance of
tests/sweep/test_search_batch.py. The chain kernel's chunks are checked the same way against
:func:`optim.model.chain.chain_grid` evaluated scenario by scenario. Both tests are slow (conftest).

More examples locally: ``OPTIM_FUZZ_EXAMPLES=500 pytest tests/sweep/test_search_batch_properties.py``.
"""

import math
import os

import numpy as np
import pandas as pd
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

import optim
from optim import sweep
from optim.errors import InputError
from optim.sweep import kernels, search_kernel

from test_search_batch import _assert_same, _per_scenario

_DRONES, _CELLS = optim.load_catalogs()
DRONE_IDS = sorted(int(i) for i in _DRONES["drone_id"])
CELL_IDS = sorted(int(i) for i in _CELLS["cell_id"])
FLYING = sorted(int(i) for i in _DRONES.dropna(subset=["speed", "mass", "price_usd"])["drone_id"])
EXAMPLES = int(os.environ.get("OPTIM_FUZZ_EXAMPLES", "40"))
SETTINGS = dict(max_examples=EXAMPLES, deadline=None, derandomize="OPTIM_FUZZ_EXAMPLES" not in os.environ,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                       HealthCheck.filter_too_much])


def _number(value):
    """A TOML number [-]."""
    return repr(float(value)) if isinstance(value, float) else str(value)


def _axis(values, size=3):
    return st.lists(values, min_size=1, max_size=size, unique=True)


distance = st.one_of(st.sampled_from([1, 5, 10, 25, 50, 100, 200, 400]),
                     st.floats(0.2, 600, allow_nan=False).map(lambda v: round(v, 3)))
payload = st.one_of(st.sampled_from([0, 0.05, 0.1, 0.2, 0.5]), st.floats(0, 1.5).map(lambda v: round(v, 3)))
max_tjt = st.one_of(st.sampled_from([0.05, 1, 2, 3, 6, 24, 100, 300, 1000]),
                    st.floats(0.01, 2000).map(lambda v: round(v, 3)))
budget = st.one_of(st.sampled_from([100, 1000, 3000, 20000, 100000]), st.floats(1, 2e5).map(lambda v: round(v, 1)))
min_energy = st.one_of(st.sampled_from([0, 1, 5, 50]), st.floats(0, 200).map(lambda v: round(v, 2)))
panel_area = st.one_of(st.sampled_from([10, 100, 400, 1000]), st.floats(1, 3000).map(lambda v: round(v, 1)))
fraction = st.sampled_from([0, 0.1, 0.3, 0.5, 1.0, 1.5, 2.0, 4.0])


@st.composite
def search_specs(draw):
    """TOML text of a small search spec [-]."""
    grid = {"distance_km": draw(_axis(distance))}
    for key, values, present in (("payload_kg", payload, 0.7), ("max_tjt_h", max_tjt, 0.6),
                                 ("budget_usd", budget, 0.4), ("min_energy_kJ", min_energy, 0.3),
                                 ("panel_area_cm2", panel_area, 0.3)):
        if draw(st.floats(0, 1)) < present:
            grid[key] = draw(_axis(values))
    model = {"objective": draw(st.sampled_from(["energy", "tjt", "cost"]))}
    if draw(st.booleans()):
        lo, hi = sorted(draw(st.lists(fraction, min_size=2, max_size=2)))
        model["resize"] = [lo, max(hi, 0.1)]
    if draw(st.booleans()):
        model["max_hops"] = draw(st.sampled_from([1, 2, 5, 20, 60, 200]))
    for key, choices in (("panel_model", ["catalog", "paper"]), ("hops", ["ceil", "paper"]),
                         ("payload_model", ["speed", "time"]), ("exponent", [1, 1.5]),
                         ("profile", ["chain-hop", "round-trip"])):
        if draw(st.booleans()):
            model[key] = draw(st.sampled_from(choices))
    if draw(st.floats(0, 1)) < 0.2:
        model["radio_range_km"] = draw(st.sampled_from([0.5, 2, 4, 10]))
    if draw(st.floats(0, 1)) < 0.2:
        lo, hi = sorted(draw(st.lists(st.sampled_from([1, 5, 10, 100, 800, 2500]), min_size=2, max_size=2)))
        model["panel_area_range_cm2"] = [lo, hi]
    for key, values in (("charging_cost_usd", [0, 10, 100, 1000]), ("battery_cost_per_Wh", [0, 0.5, 5]),
                        ("reserve", [0, 0.1, 0.5]), ("irradiance_ratio", [0.1, 0.5, 1, 2]),
                        ("charge_efficiency", [0.25, 0.5, 1]), ("height_m", [0, 30, 200]),
                        ("max_panel_area_cm2", [5, 100, 600]),
                        ("areal_density_kg_m2", [0, 2.5, 20]), ("panel_price_usd_per_m2", [0, 300, 5000])):
        if draw(st.floats(0, 1)) < 0.15:
            model[key] = draw(st.sampled_from(values))
    # drones with a speed, a mass and a price fly designs; the others are skipped or cost NaN
    drones = draw(st.lists(st.one_of(st.sampled_from(FLYING), st.sampled_from(DRONE_IDS)), min_size=1, max_size=5,
                           unique=True).filter(lambda ids: set(ids) & set(FLYING)))
    cells = draw(st.lists(st.sampled_from(CELL_IDS), min_size=1, max_size=3, unique=True))
    chunk = draw(st.integers(1, 4))
    assume(math.prod(len(v) for v in grid.values()) <= 24)
    lines = ["[grid]"] + [f"{k} = [{', '.join(_number(v) for v in vs)}]" for k, vs in grid.items()]
    lines.append("[model]")
    for key, value in model.items():
        text = (f'"{value}"' if isinstance(value, str) else
                f"[{', '.join(_number(v) for v in value)}]" if isinstance(value, list) else _number(value))
        lines.append(f"{key} = {text}")
    lines += ["[catalogs]", f"drone_ids = {drones}", f"cell_ids = {cells}", "[run]", f"chunk_size = {chunk}"]
    return "\n".join(lines) + "\n"


def _check_every_chunk(spec):
    for index in range(spec.n_chunks):
        table, front = search_kernel.run_search_chunk(spec, index)
        single, single_front = _per_scenario(spec, index)
        _assert_same(table, single, 1e-9)
        _assert_same(kernels.SearchKernel().front_table(front), kernels.SearchKernel().front_table(single_front), 1e-9)
        event("chunk statuses: " + " ".join(sorted(set(table.column("status").to_pylist()))))


def _loaded(tmp_path_factory, text):
    """The spec of ``text``; an example the loader refuses is no example (correct behaviour, nothing to compare)."""
    path = tmp_path_factory.mktemp("spec") / "spec.toml"
    path.write_text(text)
    try:
        return sweep.load_spec(path)
    except InputError:
        assume(False)


@settings(**SETTINGS)
@given(text=search_specs())
def test_any_chunk_equals_the_search_scenario_by_scenario(tmp_path_factory, text):
    spec = _loaded(tmp_path_factory, text)
    _check_every_chunk(spec)


# ------------------------------------------------------------------------------------------
# the chain kernel: every chunk against optim.model.chain.chain_grid, scenario by scenario
# ------------------------------------------------------------------------------------------
@st.composite
def chain_specs(draw):
    """TOML text of a small ``kernel = "chain"`` spec [-]."""
    grid = {"distance_km": draw(_axis(distance))}
    for key, values, present in (("payload_kg", payload, 0.7), ("max_tjt_h", max_tjt, 0.6),
                                 ("budget_usd", budget, 0.5), ("panel_area_cm2", panel_area, 0.5)):
        if draw(st.floats(0, 1)) < present:
            grid[key] = draw(_axis(values))
    assume(math.prod(len(v) for v in grid.values()) <= 24)
    model = {}
    for key, values in (("hops", ["ceil", "paper"]), ("payload_model", ["speed", "time"]),
                        ("charging_cost_usd", [0, 10, 100, 1000]), ("irradiance_ratio", [0.1, 0.5, 1, 2]),
                        ("charge_efficiency", [0.25, 0.5, 1]), ("max_hops", [1, 2, 5, 20, 200]),
                        ("radio_range_km", [0.5, 2, 4, 10])):
        if draw(st.booleans()):
            model[key] = draw(st.sampled_from(values))
    lines = ["[grid]"] + [f"{k} = [{', '.join(_number(v) for v in vs)}]" for k, vs in grid.items()]
    lines += ["[model]"] + [f"{k} = {_number(v) if not isinstance(v, str) else repr(v)}" for k, v in model.items()]
    if draw(st.booleans()):
        drones = draw(st.lists(st.one_of(st.sampled_from(FLYING), st.sampled_from(DRONE_IDS)), min_size=1,
                               max_size=6, unique=True))
        cells = draw(st.lists(st.sampled_from(CELL_IDS), min_size=1, max_size=4, unique=True))
        lines += ["[catalogs]", f"drone_ids = {drones}", f"cell_ids = {cells}"]
    lines += ["[run]", f"chunk_size = {draw(st.integers(1, 4))}", 'kernel = "chain"']
    return "\n".join(lines).replace("'", '"') + "\n"


def _chain_reference(spec, scenario_id, drones, cells):
    """hops, TJT [h], cost [USD], feasible and status of every (drone, cell) of one scenario by chain_grid."""
    from optim.model import chain

    values = spec.scenario_values()[scenario_id]
    m = spec.model
    grid = chain.chain_grid(drones, cells, values["distance_km"] * 1e3, values["payload_kg"],
                            hops=m.get("hops_rule", "ceil"), payload_model=m.get("payload_model", "speed"),
                            panel_area=values["panel_area_cm2"] * 1e-4 * m.get("irradiance_ratio", 1.0)
                            * m.get("charge_efficiency", 1.0),
                            charging_system_cost=m.get("charging_system_cost", chain.PAPER_CHARGING_SYSTEM_COST),
                            max_hop_length=m.get("radio_range"))
    tjt_h, cost, hops = grid["tjt"].to_numpy() / 3600.0, grid["cost_usd"].to_numpy(), grid["hops"].to_numpy()
    feasible = (grid["status"] == "ok").to_numpy().copy()
    if values["max_tjt_h"] is not None:
        feasible &= tjt_h <= values["max_tjt_h"]
    if values["budget_usd"] is not None:
        feasible &= np.isfinite(cost) & (cost <= values["budget_usd"])
    if m.get("max_hops") is not None:
        feasible &= hops <= m["max_hops"]
    return {"drone_id": grid["drone_id"].to_numpy(), "cell_id": grid["cell_id"].to_numpy(), "hops": hops,
            "tjt_h": tjt_h, "cost_usd": cost, "feasible": feasible, "status": grid["status"].to_numpy()}


@settings(**SETTINGS)
@given(text=chain_specs())
def test_any_chain_chunk_equals_the_chain_model_scenario_by_scenario(tmp_path_factory, text):
    from optim.design.pareto import nondominated_mask
    from optim.sweep import chain_kernel

    spec = _loaded(tmp_path_factory, text)
    drones, cells = kernels.catalogs(spec)
    for index in range(spec.n_chunks):
        table, front = chain_kernel.run_chain_chunk(spec, index)
        frame = table.to_pandas()
        first, stop = spec.chunk_range(index)
        assert frame["scenario_id"].tolist() == np.repeat(np.arange(first, stop), len(drones) * len(cells)).tolist()
        for sid, got in frame.groupby("scenario_id", sort=True):
            want = _chain_reference(spec, sid, drones, cells)
            assert got["drone_id"].tolist() == want["drone_id"].tolist()
            assert got["cell_id"].tolist() == want["cell_id"].tolist()
            assert got["status"].astype(str).tolist() == want["status"].tolist()
            assert got["feasible"].tolist() == want["feasible"].tolist(), sid
            hops = got["hops"].to_numpy(dtype=float, na_value=np.nan)
            for name, value in (("hops", hops), ("tjt_h", got["tjt_h"].to_numpy(dtype=float)),
                                ("cost_usd", got["cost_usd"].to_numpy(dtype=float))):
                assert np.array_equal(np.isnan(value), np.isnan(want[name])), (sid, name)
                ok = ~np.isnan(value)
                np.testing.assert_allclose(value[ok], want[name][ok], rtol=1e-9, atol=0, err_msg=name)
            # the local front: every feasible design with a known cost that no other dominates
            ok = got[got["feasible"] & got["cost_usd"].notna()]
            expected = set()
            if len(ok):
                mask = nondominated_mask(ok[["tjt_h", "cost_usd"]].to_numpy())
                expected = set(zip(ok["drone_id"][mask], ok["cell_id"][mask]))
            mine = front[front["scenario_id"] == sid]
            assert set(zip(mine["drone_id"], mine["cell_id"])) == expected, sid
        # already merged: the engines write it as it is (ChainKernel.fresh_front)
        pd.testing.assert_frame_equal(kernels.merge_chain([front]), front, check_exact=True)
