"""The ``chain`` kernel of a sweep: the selection paper's closed-form chain over a whole chunk.

Stock batteries and one design per (scenario, drone, cell): the smallest hop count, evaluated by
:mod:`optim.design.fastchain` on arrays (the same chain equations as everywhere,
:func:`optim.model.chain.chain_terms`). :class:`optim.sweep.kernels.ChainKernel` wraps these
functions in the kernel protocol; the names are also reachable as ``optim.sweep.kernels.<name>``.
"""

from __future__ import annotations

from optim.sweep.spec import AXES, catalogs


# ------------------------------------------------------------------------------------------
# the chain kernel
# ------------------------------------------------------------------------------------------
#: Columns of designs.parquet with ``kernel = "chain"``: one row per (scenario, drone, cell).
CHAIN_COLUMNS = {
    "scenario_id": "[-] position in the product of the grids",
    "drone_id": "[-] catalog id",
    "cell_id": "[-] solar cell id",
    "hops": "[-] number of drones n (null where skipped)",
    "tjt_h": "[h] total journey time D/v + (n-1) t_c (NaN where skipped)",
    "cost_usd": "[USD] chain cost n (price + charging system) (NaN where the price is unknown)",
    "feasible": "[-] status ok, within the time limit, the budget and max_hops",
    "status": "[-] ok | infeasible (payload over a known limit) | skipped (datasheet gap)",
}
#: Columns of pareto.csv with ``kernel = "chain"`` (front ``tjt-cost`` only).
CHAIN_FRONT_COLUMNS = {
    "front": "[-] tjt-cost",
    "scenario_id": "[-] position in the product of the grids",
    "design_id": "[-] s<scenario>-d<drone>-c<cell>-a<panel cm2>-n<hops>",
    "distance_km": "[km] chain length D",
    "payload_kg": "[kg] payload per node",
    "max_tjt_h": "[h] time limit (NaN: none)",
    "budget_usd": "[USD] cost limit (NaN: none)",
    "panel_area_cm2": "[cm2] panel area",
    "drone_id": "[-] catalog id",
    "drone": "[-] model",
    "cell_id": "[-] solar cell id",
    "hops": "[-] number of drones n",
    "tjt_h": "[h] total journey time",
    "cost_usd": "[USD] chain cost",
}


def _chain_schema():
    import pyarrow as pa

    return pa.schema([("scenario_id", pa.int64()), ("drone_id", pa.int32()), ("cell_id", pa.int32()),
                      ("hops", pa.int32()), ("tjt_h", pa.float64()), ("cost_usd", pa.float64()),
                      ("feasible", pa.bool_()), ("status", pa.dictionary(pa.int8(), pa.string()))])


def _chain_front_schema():
    import pyarrow as pa

    types = {"front": pa.string(), "scenario_id": pa.int64(), "design_id": pa.string(), "drone_id": pa.int64(),
             "drone": pa.string(), "cell_id": pa.int64(), "hops": pa.int64()}
    return pa.schema([(k, types.get(k, pa.float64())) for k in CHAIN_FRONT_COLUMNS])


def chain_scenarios(spec, first, stop):
    """The scenarios ``first`` to ``stop - 1`` of a spec as :class:`optim.design.fastchain.Scenarios` (SI).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    first, stop : int
        Scenario id range [-].

    Returns
    -------
    tuple
        (optim.design.fastchain.Scenarios, dict axis -> numpy.ndarray of the spec values, NaN for
        no limit) [-].
    """
    import numpy as np

    from optim.design import fastchain

    index = np.unravel_index(np.arange(first, stop), spec.shape)
    values = {}
    for axis, idx in zip(spec.grid, index):
        column = np.array([np.nan if v is None else v for v in spec.grid[axis]], dtype=float)
        values[axis] = column[idx]
    si = {a: values[a] * AXES[a][1] for a in values}
    sc = fastchain.Scenarios(distance=si["distance_km"], payload=si["payload_kg"],
                             max_tjt=np.where(np.isnan(si["max_tjt_h"]), np.inf, si["max_tjt_h"]),
                             budget=np.where(np.isnan(si["budget_usd"]), np.inf, si["budget_usd"]),
                             panel_area=si["panel_area_cm2"])
    return sc, values


def chain_options(spec):
    """:class:`optim.design.fastchain.Options` of a spec's model [-]."""
    from optim.design import fastchain

    keys = {"hops_rule", "payload_model", "charging_system_cost", "irradiance_ratio", "charge_efficiency", "max_hops",
            "radio_range"}
    return fastchain.Options(**{k: v for k, v in spec.model.items() if k in keys})


_CATALOGS = {}


def _catalog(spec):
    """The spec's catalogs as a :class:`optim.design.fastchain.Catalog`, built once per process for
    the spec (keyed on ``spec.sha256``, which covers the catalog files' digests); its arrays are
    read-only, so no chunk can change them for the next [-]."""
    from optim.design import fastchain

    cat = _CATALOGS.get(spec.sha256)
    if cat is None:
        cat = fastchain.Catalog.from_frames(*catalogs(spec))
        for value in vars(cat).values():
            value.setflags(write=False)
        _CATALOGS.clear()
        _CATALOGS[spec.sha256] = cat
    return cat


def run_chain_chunk(spec, chunk_index):
    """One chunk of a ``kernel = "chain"`` sweep: every design and the local fronts.

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    chunk_index : int
        Chunk number [-].

    Returns
    -------
    tuple
        (pyarrow.Table of :data:`CHAIN_COLUMNS`, pandas.DataFrame of
        :data:`CHAIN_FRONT_COLUMNS` sorted as :func:`merge_chain`) [-].
    """
    import numpy as np
    import pyarrow as pa

    from optim.design import fastchain

    cat = _catalog(spec)
    first, stop = spec.chunk_range(chunk_index)
    sc, values = chain_scenarios(spec, first, stop)
    res = fastchain.evaluate(cat, sc, chain_options(spec))
    nd, nc = cat.drone_id.size, cat.cell_id.size
    shape = res["tjt"].shape
    hops = res["hops"]
    hop_ints = np.where(np.isnan(hops), 0, hops).astype(np.int32)
    status_codes = np.broadcast_to(res["status"][:, :, None], shape).reshape(-1)
    columns = [
        pa.array(np.repeat(np.arange(first, stop, dtype=np.int64), nd * nc)),
        pa.array(np.tile(np.repeat(cat.drone_id.astype(np.int32), nc), len(sc))),
        pa.array(np.tile(cat.cell_id.astype(np.int32), len(sc) * nd)),
        pa.array(np.broadcast_to(hop_ints[:, :, None], shape).reshape(-1),
                 mask=np.broadcast_to(np.isnan(hops)[:, :, None], shape).reshape(-1)),
        pa.array(res["tjt"].reshape(-1) / 3600.0),
        pa.array(np.broadcast_to(res["cost"][:, :, None], shape).reshape(-1)),
        pa.array(res["feasible"].reshape(-1)),
        pa.DictionaryArray.from_arrays(pa.array(status_codes), pa.array(list(fastchain.STATUS_NAMES))),
    ]
    designs = pa.Table.from_arrays(columns, schema=_chain_schema())
    s, d, c = fastchain.front_designs(res)
    return designs, _chain_front_frame(spec, cat, values, first, s, d, c, res["tjt"][s, d, c] / 3600.0,
                                       res["cost"][s, d], hops[s, d])


def _chain_front_frame(spec, cat, values, first, s, d, c, tjt_h, cost, hops):
    import numpy as np
    import pandas as pd

    area = values["panel_area_cm2"][s]
    # in the order of _sort_chain_front (scenario, tjt, cost, DESIGN_KEY; stable), so the frame needs no sort
    order = np.lexsort((hops, area, cat.cell_id[c], cat.drone_id[d], cost, tjt_h, s))
    s, d, c, tjt_h, cost, hops, area = (a[order] for a in (s, d, c, tjt_h, cost, hops, area))
    sid = s + first
    frame = pd.DataFrame({
        "front": pd.array(["tjt-cost"] * len(s), dtype="str"),
        "scenario_id": sid.astype("int64"),
        "design_id": _chain_design_ids(sid, cat.drone_id[d], cat.cell_id[c], area, hops),
        "distance_km": values["distance_km"][s], "payload_kg": values["payload_kg"][s],
        "max_tjt_h": values["max_tjt_h"][s], "budget_usd": values["budget_usd"][s], "panel_area_cm2": area,
        "drone_id": cat.drone_id[d].astype("int64"), "drone": pd.array(cat.drone[d].astype(str), dtype="str"),
        "cell_id": cat.cell_id[c].astype("int64"), "hops": hops.astype("int64"), "tjt_h": tjt_h, "cost_usd": cost,
    })
    return frame


def _chain_design_ids(sid, drone_id, cell_id, area, hops):
    """The design ids of front rows (:func:`optim.sweep.search_kernel.design_ids`) as a pandas string array [-]."""
    import numpy as np
    import pandas as pd

    from optim.sweep.search_kernel import design_ids

    ids = design_ids(np.asarray(sid, dtype=np.int64), np.asarray(drone_id, dtype=np.int64),
                     np.asarray(cell_id, dtype=np.int64), np.asarray(area, dtype=float),
                     np.asarray(hops, dtype=np.int64))
    return pd.array(ids.to_numpy(zero_copy_only=False), dtype="str")


def _sort_chain_front(frame):
    from optim.sweep.kernels import DESIGN_KEY

    return frame.sort_values(["scenario_id", "tjt_h", "cost_usd", *DESIGN_KEY], kind="mergesort").reset_index(drop=True)


def merge_chain(fronts):
    """Reduce chain-kernel fronts: per scenario the (tjt, cost) front of the union of the rows.

    Parameters
    ----------
    fronts : list of pandas.DataFrame
        Fronts of :func:`run_chain_chunk` or earlier merges [-].

    Returns
    -------
    pandas.DataFrame
        :data:`CHAIN_FRONT_COLUMNS`, sorted by scenario_id, tjt_h, cost_usd, :data:`DESIGN_KEY`;
        every non-dominated row kept (ties included: pareto.csv collapses them), each design
        once [-].
    """
    import numpy as np
    import pandas as pd

    union = pd.concat(fronts, ignore_index=True).drop_duplicates("design_id")
    union = _sort_chain_front(union)
    if len(union) == 0:
        return union
    sid = union["scenario_id"].to_numpy()
    t = union["tjt_h"].to_numpy()
    c = union["cost_usd"].to_numpy()
    before = union.groupby("scenario_id", sort=False)["cost_usd"].cummin().groupby(union["scenario_id"]).shift(
        1, fill_value=np.inf).to_numpy()
    same = np.zeros(len(union), dtype=bool)
    same[1:] = (sid[1:] == sid[:-1]) & (t[1:] == t[:-1]) & (c[1:] == c[:-1])
    keep = (c < before) & ~same
    lead = np.maximum.accumulate(np.where(same, 0, np.arange(len(union))))
    return union[keep[lead]].reset_index(drop=True)
