"""Sweep kernels: how one chunk of scenarios becomes designs and local fronts.

One protocol, :class:`Kernel`; the rest of the package asks the spec's kernel
(:func:`kernel_of`) for its columns, its chunk evaluation, its fronts and their merge, and never
branches on the kernel's name.

- :class:`SearchKernel` (``kernel = "search"``): the design search of
  :mod:`optim.design.search_batch` over all the scenarios of a chunk at once (battery optimum,
  every hop count; :func:`evaluate_scenario` is one scenario), :data:`SWEEP_COLUMNS` +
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
from optim.sweep.spec import catalogs, spec_message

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
    import numpy as np
    import pandas as pd

    frame = frame.reindex(columns=_columns())
    text = pd.Series([], dtype="str").dtype
    out = {}
    for field in _schema():
        s = frame[field.name]
        kind = str(field.type)
        if kind == "int64":
            out[field.name] = pd.array(s, dtype="Int64") if field.name not in ("scenario_id",) else s.astype("int64")
        elif kind == "string":
            # a column already of text without NA (a typed table's) is kept as it is
            keep = s.dtype == text and not s.isna().any()
            out[field.name] = s if keep else s.astype(object).where(s.notna(), "").astype("str")
        elif kind == "bool":
            out[field.name] = s if s.dtype == bool else s.fillna(False).astype(bool)
        else:
            out[field.name] = s if s.dtype == np.float64 else pd.to_numeric(s, errors="coerce").astype("float64")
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
        (designs of the chunk's scenarios in scenario order, their local fronts): a
        pyarrow.Table (:func:`_schema`) and a pandas.DataFrame for the search kernel; a pyarrow.Table (:data:`CHAIN_COLUMNS`) and a
        pandas.DataFrame (:data:`CHAIN_FRONT_COLUMNS`) for the chain kernel [-].
    """
    return kernel_of(spec).run_chunk(spec, chunk_index)


def run_search_chunk(spec, chunk_index):
    """One chunk of a ``kernel = "search"`` sweep: (designs as a pyarrow.Table, local fronts as a
    pandas.DataFrame), every scenario of the chunk solved at once (:mod:`optim.sweep.search_kernel`) [-]."""
    from optim.sweep import search_kernel

    return search_kernel.run_search_chunk(spec, chunk_index)


from optim.sweep.chain_kernel import (  # noqa: E402, F401  (the chain kernel's functions, re-exported)
    CHAIN_COLUMNS,
    CHAIN_FRONT_COLUMNS,
    _chain_front_schema,
    _chain_schema,
    chain_options,
    chain_scenarios,
    merge_chain,
    run_chain_chunk,
)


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
    not_evaluated_columns : tuple of str
        Designs columns :meth:`not_evaluated` reads [-].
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

    def fresh_front(self, front):
        """The merged form of the front :meth:`run_chunk` just returned (``merge([front])``) [-]."""
        return self.merge([front])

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

    not_evaluated_columns: tuple = ()

    def not_evaluated(self, designs):
        """Rows of a chunk's designs (pyarrow.Table) standing for a scenario without designs.

        Returns
        -------
        list of tuple
            (scenario_id, status, reason) [-].
        """
        return []


class SearchKernel(Kernel):
    """``kernel = "search"``: the design search over the scenarios of a chunk at once."""

    name = "search"
    fronts = FRONTS
    figures = True
    dictionary_columns = ("front", "scenario_id", "drone_id", "cell_id", "drone", "model_kind", "binding", "status",
                          "reason", "hops")
    not_evaluated_columns = ("scenario_id", "status", "reason")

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

    def fresh_front(self, front):
        """A chunk's fronts as :func:`optim.sweep.search_kernel.chunk_fronts` builds them, which is
        already their merged form: one scenario's front per group, sorted and typed as
        :func:`merge` returns it (tested), so the pandas reduction is skipped [-]."""
        return front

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

    def fresh_front(self, front):
        """A chunk's front as :func:`run_chain_chunk` builds it, which is already its merged form:
        per scenario every non-dominated design, ties kept, sorted as :func:`merge_chain` sorts
        (:func:`optim.design.fastchain.front_designs` applies the same rule; tested), so the
        pandas reduction is skipped [-]."""
        return front

    def designs_schema(self):
        return _chain_schema()

    def front_schema(self):
        return _chain_front_schema()


#: Kernel name -> kernel.
KERNEL_TYPES = {"search": SearchKernel(), "chain": ChainKernel()}


def kernel_of(spec):
    """The :class:`Kernel` of a spec (``[run] kernel``) [-]."""
    return KERNEL_TYPES[spec.kernel]
