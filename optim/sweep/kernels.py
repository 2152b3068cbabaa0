"""Sweep kernels: how one chunk of scenarios becomes designs and local fronts.

One protocol, :class:`Kernel`; the rest of the package asks the spec's kernel
(:func:`kernel_of`) for its columns, its chunk evaluation, its fronts and their merge, and never
branches on the kernel's name.

- :class:`SearchKernel` (``kernel = "search"``): :func:`optim.design.search.evaluate` per
  scenario (battery optimum, every hop count), :data:`SWEEP_COLUMNS` +
  :data:`optim.design.search.DESIGN_COLUMNS`, fronts :data:`FRONTS`.
- :class:`ChainKernel` (``kernel = "chain"``): the closed-form chain model of the selection paper
  vectorised in :mod:`optim.design.fastchain`, :data:`CHAIN_COLUMNS`, front ``tjt-cost``
  (:data:`CHAIN_FRONT_COLUMNS`).

Only the toolkit's own errors (:class:`optim.errors.OptimError`: input and solver errors) turn a
scenario into a row with status ``error`` or ``failed``; any other exception is a bug and
propagates.
"""

from __future__ import annotations

import abc
import math

from optim.errors import InputError, OptimError
from optim.sweep.spec import AXES, catalogs, spec_message

#: Fronts written to pareto.csv by the search kernel: name -> objectives.
FRONTS = {
    "tjt-cost": {"tjt_h": "min", "cost_usd": "min"},
    "tjt-cost-energy": {"tjt_h": "min", "cost_usd": "min", "e_a2g_J": "max"},
}
#: Columns of designs.parquet: the scenario, then :data:`optim.design.search.DESIGN_COLUMNS`.
SWEEP_COLUMNS = {
    "scenario_id": "[-] position in the product of the grids",
    "design_id": "[-] stable id: s<scenario>-d<drone>-c<cell>-a<panel cm2>-n<hops> ('' for a failed scenario)",
    "distance_km": "[km] chain length D",
    "payload_kg": "[kg] payload per node",
    "max_tjt_h": "[h] time limit (NaN: none)",
    "budget_usd": "[USD] cost limit (NaN: none)",
    "min_energy_kJ": "[kJ] least E_A2G per node",
    "scenario_panel_area_cm2": "[cm2] panel area of the scenario",
}
#: The numbers a design_id spells, in the order that breaks ties between front rows (numeric, not as text).
DESIGN_KEY = ("drone_id", "cell_id", "panel_area_cm2", "hops")
#: Status values of a row standing for a whole scenario without designs.
SCENARIO_STATUSES = {"error": "the question is rejected (e.g. unbounded)",
                     "failed": "the solver raised one of the toolkit's errors",
                     "empty": "no drone has the data the question needs"}


def _schema():
    import pyarrow as pa

    from optim.design.search import DESIGN_COLUMNS

    types = {"scenario_id": pa.int64(), "design_id": pa.string(), "distance_km": pa.float64(),
             "payload_kg": pa.float64(), "max_tjt_h": pa.float64(), "budget_usd": pa.float64(),
             "min_energy_kJ": pa.float64(), "scenario_panel_area_cm2": pa.float64()}
    ints = {"drone_id", "cell_id", "hops"}
    strings = {"drone", "model_kind", "binding", "status", "reason", "hop_limit", "panel_binding"}
    for name in DESIGN_COLUMNS:
        types[name] = (pa.int64() if name in ints else pa.string() if name in strings
                       else pa.bool_() if name == "feasible" else pa.float64())
    return pa.schema(list(types.items()))


def _columns():
    from optim.design.search import DESIGN_COLUMNS

    return list(SWEEP_COLUMNS) + list(DESIGN_COLUMNS)


def _typed(frame):
    """Fix the dtypes of a sweep table (nullable integers for failed-scenario rows)."""
    import pandas as pd

    frame = frame.reindex(columns=_columns())
    out = {}
    for field in _schema():
        s = frame[field.name]
        kind = str(field.type)
        if kind == "int64":
            out[field.name] = pd.array(s, dtype="Int64") if field.name not in ("scenario_id",) else s.astype("int64")
        elif kind == "string":
            out[field.name] = s.astype(object).where(s.notna(), "").astype("str")
        elif kind == "bool":
            out[field.name] = s.fillna(False).astype(bool)
        else:
            out[field.name] = pd.to_numeric(s, errors="coerce").astype("float64")
    return pd.DataFrame(out)


def _scenario_columns(scenario_id, values):
    return {
        "scenario_id": scenario_id,
        "distance_km": values["distance_km"],
        "payload_kg": values["payload_kg"],
        "max_tjt_h": math.nan if values["max_tjt_h"] is None else values["max_tjt_h"],
        "budget_usd": math.nan if values["budget_usd"] is None else values["budget_usd"],
        "min_energy_kJ": values["min_energy_kJ"],
        "scenario_panel_area_cm2": values["panel_area_cm2"],
    }


def evaluate_scenario(spec, scenario_id, drones=None, cells=None):
    """Every design of one scenario, with the scenario columns and design ids.

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    scenario_id : int
        Position in the product of the grids [-].
    drones, cells : pandas.DataFrame, optional
        The (subset) catalogs; loaded from the spec when omitted [-].

    Returns
    -------
    pandas.DataFrame
        :data:`SWEEP_COLUMNS` + :data:`optim.design.search.DESIGN_COLUMNS`. A scenario that cannot be
        evaluated is one row with ``status`` error | failed | empty and the message in
        ``reason`` [-].
    """
    import pandas as pd

    from optim.design import search

    if drones is None or cells is None:
        drones, cells = catalogs(spec)
    values = spec.scenario_values()[scenario_id]
    head = _scenario_columns(scenario_id, values)
    try:
        result = search.evaluate(drones, cells, spec.scenario(values))
        frame = result.designs
        status, message = "empty", "; ".join(result.notes) or "no designs"
    except InputError as exc:
        frame, status, message = None, "error", spec_message(exc)
    except OptimError as exc:  # a solver failure of the toolkit is recorded and the sweep goes on
        frame, status, message = None, "failed", f"{type(exc).__name__}: {spec_message(exc)}"
    if frame is None or len(frame) == 0:
        row = dict(head, design_id="", status=status, reason=message, feasible=False)
        return _typed(pd.DataFrame([row]))
    frame = frame.reset_index(drop=True)
    for name, value in reversed(list(head.items())):
        frame.insert(0, name, value)
    frame.insert(1, "design_id", [
        f"s{scenario_id:05d}-d{d}-c{c}-a{a:g}-n{n}"
        for d, c, a, n in zip(frame["drone_id"], frame["cell_id"], frame["panel_area_cm2"].round(6), frame["hops"])])
    return _typed(frame)


def scenario_fronts(designs):
    """Per-scenario fronts of a sweep table (feasible designs with a known cost only).

    Parameters
    ----------
    designs : pandas.DataFrame
        Rows of :func:`evaluate_scenario` for one or more scenarios [-].

    Returns
    -------
    pandas.DataFrame
        ``front`` (a key of :data:`FRONTS`) followed by the design columns, sorted by front,
        scenario_id, then the objectives and :data:`DESIGN_KEY` [-].
    """
    import pandas as pd

    from optim.design.pareto import pareto_front

    ok = designs[designs["feasible"] & designs["cost_usd"].notna()]
    parts = []
    for name, objectives in FRONTS.items():
        for _, group in ok.groupby("scenario_id", sort=True):
            f = pareto_front(group, objectives).copy()
            f.insert(0, "front", name)
            parts.append(f)
    if not parts:
        return _sort_front(pd.DataFrame(columns=["front"] + _columns()).pipe(_front_typed))
    return _sort_front(_front_typed(pd.concat(parts, ignore_index=True)))


def _front_typed(frame):
    import pandas as pd

    typed = _typed(frame.drop(columns=["front"]))
    typed.insert(0, "front", pd.array(frame["front"].astype(object), dtype="str"))
    return typed


def _sort_front(frame):
    frame = frame.assign(_neg_e=-frame["e_a2g_J"])
    frame = frame.sort_values(["front", "scenario_id", "tjt_h", "cost_usd", "_neg_e", *DESIGN_KEY], kind="mergesort")
    return frame.drop(columns="_neg_e").reset_index(drop=True)


def run_chunk(spec, chunk_index):
    """Evaluate one chunk of scenarios (a pure function of its arguments).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    chunk_index : int
        Chunk number, 0 <= chunk_index < spec.n_chunks [-].

    Returns
    -------
    tuple
        (designs of the chunk's scenarios in scenario order, their local fronts): two
        pandas.DataFrame for the search kernel; a pyarrow.Table (:data:`CHAIN_COLUMNS`) and a
        pandas.DataFrame (:data:`CHAIN_FRONT_COLUMNS`) for the chain kernel [-].
    """
    return kernel_of(spec).run_chunk(spec, chunk_index)


def run_search_chunk(spec, chunk_index):
    """One chunk of a ``kernel = "search"`` sweep: (designs, local fronts), two pandas.DataFrame [-]."""
    import pandas as pd

    drones, cells = catalogs(spec)
    first, stop = spec.chunk_range(chunk_index)
    designs = pd.concat([evaluate_scenario(spec, s, drones, cells) for s in range(first, stop)], ignore_index=True)
    designs = _typed(designs)
    return designs, scenario_fronts(designs)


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

    keys = {"hops_rule", "payload_model", "charging_system_cost", "irradiance_ratio", "max_hops", "radio_range"}
    return fastchain.Options(**{k: v for k, v in spec.model.items() if k in keys})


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

    drones, cells = catalogs(spec)
    cat = fastchain.Catalog.from_frames(drones, cells)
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
    import pandas as pd

    area = values["panel_area_cm2"][s]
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
    return _sort_chain_front(frame)


def _chain_design_ids(sid, drone_id, cell_id, area, hops):
    """``s<scenario:05d>-d<drone>-c<cell>-a<area rounded to 1e-6, %g>-n<hops>``, column-wise [-]."""
    import numpy as np
    import pandas as pd
    import pyarrow as pa
    import pyarrow.compute as pc

    def text(ints):
        return pa.array(np.asarray(ints, dtype=np.int64)).cast(pa.string())

    unique, where = np.unique(area, return_inverse=True)  # a few panel areas: each formatted once
    area_text = pa.array([f"{round(x, 6):g}" for x in unique.tolist()], type=pa.string()).take(
        pa.array(where.reshape(-1)))
    ids = pc.binary_join_element_wise("s", pc.utf8_lpad(text(sid), 5, "0"), "-d", text(drone_id), "-c",
                                      text(cell_id), "-a", area_text, "-n", text(hops), "")
    return pd.array(ids.to_numpy(zero_copy_only=False), dtype="str")


def _sort_chain_front(frame):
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


def merge(fronts):
    """Reduce chunk fronts into the sweep's fronts with :func:`optim.design.pareto.merge_fronts`.

    Parameters
    ----------
    fronts : list of pandas.DataFrame
        Outputs of :func:`run_chunk` (second item) [-].

    Returns
    -------
    pandas.DataFrame
        Per front and scenario the non-dominated rows, sorted as :func:`scenario_fronts` [-].
    """
    import pandas as pd

    from optim.design.pareto import merge_fronts

    union = pd.concat(fronts, ignore_index=True)
    parts = [union.iloc[:0]]
    for (name, _), group in union.groupby(["front", "scenario_id"], sort=True):
        parts.append(merge_fronts([group], FRONTS[name], key="design_id"))
    return _sort_front(_front_typed(pd.concat(parts, ignore_index=True)))


# ------------------------------------------------------------------------------------------
# the protocol
# ------------------------------------------------------------------------------------------
class Kernel(abc.ABC):
    """What the store and the engines need of a kernel.

    Attributes
    ----------
    name : str
        ``[run] kernel`` value [-].
    columns : dict
        Columns of designs.parquet -> description with unit [-].
    front_columns : dict
        Columns of pareto.csv -> description with unit [-].
    fronts : dict
        Front name -> objectives, in the order pareto.csv lists them [-].
    figures : bool
        The sweep draws the per-scenario front figures [-].
    dictionary_columns : tuple of str
        Columns of its files worth dictionary-encoding in Parquet (few distinct values) [-].
    """

    name = ""
    dictionary_columns: tuple = ()
    columns: dict = {}
    front_columns: dict = {}
    fronts: dict = {}
    figures = False

    @abc.abstractmethod
    def run_chunk(self, spec, index):
        """(designs, local fronts) of chunk ``index`` (a pure function of its arguments) [-]."""

    @abc.abstractmethod
    def merge(self, fronts):
        """The front of the union of fronts (a reduction: order and grouping do not matter) [-]."""

    @abc.abstractmethod
    def designs_schema(self):
        """pyarrow.Schema of designs.parquet and of the chunk files [-]."""

    @abc.abstractmethod
    def front_schema(self):
        """pyarrow.Schema of the chunk front files [-]."""

    def designs_table(self, designs):
        """A chunk's designs as a pyarrow.Table of :meth:`designs_schema` [-]."""
        import pyarrow as pa

        if isinstance(designs, pa.Table):
            return designs
        return pa.Table.from_pandas(designs, schema=self.designs_schema(), preserve_index=False)

    def front_table(self, front):
        """A front (pandas.DataFrame) as a pyarrow.Table of :meth:`front_schema` [-]."""
        import pyarrow as pa

        return pa.Table.from_pandas(front, schema=self.front_schema(), preserve_index=False)

    def not_evaluated(self, designs):
        """Rows of a chunk's designs (pyarrow.Table) standing for a scenario without designs.

        Returns
        -------
        list of tuple
            (scenario_id, status, reason) [-].
        """
        return []


class SearchKernel(Kernel):
    """``kernel = "search"``: :func:`optim.design.search.evaluate` per scenario."""

    name = "search"
    fronts = FRONTS
    figures = True
    dictionary_columns = ("front", "scenario_id", "drone_id", "cell_id", "drone", "model_kind", "binding", "status",
                          "reason", "hops")

    @property
    def columns(self):
        """:data:`SWEEP_COLUMNS` + :data:`optim.design.search.DESIGN_COLUMNS` [-]."""
        from optim.design.search import DESIGN_COLUMNS

        return {**SWEEP_COLUMNS, **DESIGN_COLUMNS}

    @property
    def front_columns(self):
        return {"front": "[-] a key of FRONTS", **self.columns}

    def run_chunk(self, spec, index):
        return run_search_chunk(spec, index)

    def merge(self, fronts):
        return merge(fronts)

    def designs_schema(self):
        return _schema()

    def front_schema(self):
        import pyarrow as pa

        return pa.schema([pa.field("front", pa.string())] + list(_schema()))

    def not_evaluated(self, designs):
        import pyarrow as pa
        import pyarrow.compute as pc

        statuses = pa.array(list(SCENARIO_STATUSES), type=pa.string())
        bad = designs.filter(pc.is_in(designs.column("status"), value_set=statuses))
        return list(zip(bad.column("scenario_id").to_pylist(), bad.column("status").to_pylist(),
                        bad.column("reason").to_pylist()))


class ChainKernel(Kernel):
    """``kernel = "chain"``: the closed-form chain model, vectorised over scenarios."""

    name = "chain"
    columns = CHAIN_COLUMNS
    front_columns = CHAIN_FRONT_COLUMNS
    fronts = {"tjt-cost": FRONTS["tjt-cost"]}
    # tjt and cost depend on the scenario and the drone only: repeated over the cells
    dictionary_columns = ("front", "scenario_id", "drone_id", "cell_id", "drone", "hops", "status", "tjt_h",
                          "cost_usd", "distance_km", "payload_kg", "max_tjt_h", "budget_usd", "panel_area_cm2")

    def run_chunk(self, spec, index):
        return run_chain_chunk(spec, index)

    def merge(self, fronts):
        return merge_chain(fronts)

    def designs_schema(self):
        return _chain_schema()

    def front_schema(self):
        return _chain_front_schema()


#: Kernel name -> kernel.
KERNEL_TYPES = {"search": SearchKernel(), "chain": ChainKernel()}


def kernel_of(spec):
    """The :class:`Kernel` of a spec (``[run] kernel``) [-]."""
    return KERNEL_TYPES[spec.kernel]
