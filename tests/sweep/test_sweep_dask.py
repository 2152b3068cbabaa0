"""The dask engine gives the local engine's bytes; the chain kernel; the spec's sun and radio keys."""

import json
import logging
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from optim import sweep
from optim.model import chain
from optim.design import fastchain
from optim.errors import InputError
from optim.design.pareto import nondominated_mask

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "studies" / "specs" / "small.toml"
LARGE = ROOT / "studies" / "specs" / "large.toml"
CHAIN = """\
[grid]
distance_km = [10, 50, 100, 300]
payload_kg = [0, 0.2]
max_tjt_h = [1000]
budget_usd = [4000, 20000]
panel_area_cm2 = [50, 200]

[model]
max_hops = 40

[run]
chunk_size = 5
kernel = "chain"
"""


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as c, Client(c) as client:
        yield c, client


@pytest.fixture(scope="module")
def chain_spec(tmp_path_factory):
    path = tmp_path_factory.mktemp("spec") / "chain.toml"
    path.write_text(CHAIN)
    return sweep.load_spec(path)


@pytest.mark.parametrize("which", ["search", "chain"])
def test_dask_two_workers_byte_identical_to_local(which, chain_spec, cluster, tmp_path):
    spec = sweep.load_spec(SMALL) if which == "search" else chain_spec
    local = sweep.run_sweep(spec, tmp_path / "local", progress=False, figures=False)
    remote = sweep.run_sweep(spec, tmp_path / "dask", progress=False, figures=False, engine="dask",
                             scheduler=cluster[0].scheduler_address)
    assert remote["engine"] == "dask" and local["engine"] == "local"
    assert (tmp_path / "dask" / "pareto.csv").read_bytes() == (tmp_path / "local" / "pareto.csv").read_bytes()
    assert len(pd.read_csv(tmp_path / "local" / "pareto.csv")) > 0
    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "dask" / "designs.parquet"),
                                  pd.read_parquet(tmp_path / "local" / "designs.parquet"))
    assert remote["counts"] == local["counts"]


def test_local_cluster_settings_reach_its_scheduler_and_workers():
    """engines.CLUSTER_CONFIG holds in the dask engine's scheduler and in each worker process (the
    nannies pass it on), not in this process's own dask config."""
    import dask
    from dask.distributed import Client
    from dask.utils import parse_timedelta

    from optim.sweep.engines import CLUSTER_CONFIG, local_cluster

    key = "distributed.admin.tick.interval"
    before = dask.config.get(key)
    with local_cluster(1) as c, Client(c) as client:
        workers = client.run(lambda dask_worker: dask_worker._tick_interval)
        scheduler = client.run_on_scheduler(lambda dask_scheduler: dask_scheduler._tick_interval)
    assert list(workers.values()) == [parse_timedelta(CLUSTER_CONFIG[key])]
    assert scheduler == parse_timedelta(CLUSTER_CONFIG[key]) != parse_timedelta(before)
    assert dask.config.get(key) == before


@pytest.mark.parametrize("seen", ["missing", "another chunk's", "encoded otherwise"])
def test_chunk_file_not_as_its_task_wrote_it(seen, tmp_path, monkeypatch):
    """The driver copies a chunk file's row group only when the file is the one its task wrote
    (the layout the task returned) or, failing that, of this sweep and chunk (its footer's tags);
    else one line names the file (e.g. an output folder the workers do not share)."""
    from dask.distributed import Client, LocalCluster

    from optim.sweep import engines, store

    spec = sweep.load_spec(SMALL)
    write = engines._write_checkpoint

    def worker_writes(spec, out, kernel, index, designs, front):  # what the driver then finds
        data = write(spec, out, kernel, index, designs, front)
        path = store.chunk_paths(out, index)[0]
        if index == 1 and seen == "missing":
            path.unlink()
        elif index == 1 and seen == "another chunk's":
            path.write_bytes(store.encode_chunk(designs, spec, 0, kernel.dictionary_columns))
        elif index == 1:
            path.write_bytes(store.encode_chunk(designs, spec, index))  # tags right, no dictionary pages
        return data

    monkeypatch.setattr(engines, "_write_checkpoint", worker_writes)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0",
                      silence_logs=logging.CRITICAL) as c, Client(c):
        run = lambda: sweep.run_sweep(spec, tmp_path / "dask", progress=False, figures=False, engine="dask",
                                      scheduler=c.scheduler_address)
        if seen == "encoded otherwise":
            run()
        else:
            with pytest.raises(InputError, match=r"chunk-00001\.parquet: missing or incomplete after the run; "
                                                 "the output folder must be on a file system every worker shares"):
                run()
    if seen == "encoded otherwise":
        sweep.run_sweep(spec, tmp_path / "local", progress=False, figures=False)
        pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "dask" / "designs.parquet"),
                                      pd.read_parquet(tmp_path / "local" / "designs.parquet"))


def test_rejected_scenarios_recorded_with_their_reasons_as_locally(cluster, tmp_path):
    """Scenarios the search rejects reach the dask engine's manifest with their status and reason
    (from each task's summary), as the local engine records them, and the files are the same."""
    text = SMALL.read_text().replace("max_tjt_h = [300]", "max_tjt_h = [2, 300]").replace(
        'objective = "tjt"', 'objective = "energy"\nresize = [0, 2]')
    path = tmp_path / "unbounded.toml"
    path.write_text(text)
    spec = sweep.load_spec(path)
    local = sweep.run_sweep(spec, tmp_path / "local", progress=False, figures=False)
    remote = sweep.run_sweep(spec, tmp_path / "dask", progress=False, figures=False, engine="dask",
                             scheduler=cluster[0].scheduler_address)
    failed = remote["scenarios_not_evaluated"]
    assert failed and failed == local["scenarios_not_evaluated"]
    assert all("unbounded in the number of drones" in row["reason"] for row in failed.values())
    assert (tmp_path / "dask" / "pareto.csv").read_bytes() == (tmp_path / "local" / "pareto.csv").read_bytes()
    assert (tmp_path / "dask" / "designs.parquet").read_bytes() == (tmp_path / "local" / "designs.parquet").read_bytes()


def test_a_task_that_raises_stops_the_sweep_with_its_error(tmp_path, monkeypatch):
    """A chunk task's exception reaches the caller as itself, and no task is left running."""
    from dask.distributed import Client, LocalCluster

    from optim.sweep import engines

    run_chunk = engines.run_chunk

    def failing(spec, index):
        if index == 2:
            raise RuntimeError("chunk 2 cannot be computed")
        return run_chunk(spec, index)

    monkeypatch.setattr(engines, "run_chunk", failing)
    spec = sweep.load_spec(SMALL)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0",
                      silence_logs=logging.CRITICAL) as c, Client(c) as client:
        with pytest.raises(RuntimeError, match="chunk 2 cannot be computed"):
            sweep.run_sweep(spec, tmp_path / "dask", progress=False, figures=False, engine="dask",
                            scheduler=c.scheduler_address)
        assert client.run_on_scheduler(lambda dask_scheduler: [
            k for k, t in dask_scheduler.tasks.items() if t.state in ("processing", "queued", "no-worker")]) == []


def test_a_sweep_uses_the_running_client_of_its_scheduler(cluster, tmp_path, monkeypatch):
    """With a Client of this process connected to the scheduler, the sweep submits through it
    (no Client of its own, with its own event loop thread, per run) and leaves it open."""
    import distributed

    made = []
    init = distributed.Client.__init__

    def counted(self, *args, **kwargs):
        made.append(args)
        init(self, *args, **kwargs)

    monkeypatch.setattr(distributed.Client, "__init__", counted)
    manifest = sweep.run_sweep(sweep.load_spec(SMALL), tmp_path / "run", progress=False, figures=False,
                               engine="dask", scheduler=cluster[0].scheduler_address)
    assert manifest["status"] == "complete" and made == [] and cluster[1].status == "running"


def test_two_sweeps_of_one_spec_at_once_on_one_cluster(cluster, tmp_path):
    """Two runs of the same sweep into two folders at the same time, through this process's Client:
    each task computes its own run's chunk (the task keys are per run), so both complete."""
    import threading

    spec = sweep.load_spec(SMALL)
    results = {}

    def run(name):
        try:
            results[name] = sweep.run_sweep(spec, tmp_path / name, progress=False, figures=False, engine="dask",
                                            scheduler=cluster[0].scheduler_address)
        except BaseException as exc:  # reported below
            results[name] = exc

    threads = [threading.Thread(target=run, args=(name,)) for name in ("a", "b")]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=300)
    assert all(isinstance(results.get(name), dict) for name in "ab"), results
    assert (tmp_path / "a" / "pareto.csv").read_bytes() == (tmp_path / "b" / "pareto.csv").read_bytes()
    assert (tmp_path / "a" / "designs.parquet").read_bytes() == (tmp_path / "b" / "designs.parquet").read_bytes()


def test_dask_resume_after_losing_chunks(chain_spec, cluster, tmp_path):
    out = tmp_path / "run"
    sweep.run_sweep(chain_spec, out, progress=False)
    reference = (out / "pareto.csv").read_bytes()
    (out / "pareto.csv").unlink()
    (out / "chunks" / "front-00002.parquet").write_bytes(b"cut")
    (out / "chunks" / "chunk-00004.parquet").unlink()
    manifest = sweep.run_sweep(chain_spec, out, resume=True, progress=False, engine="dask",
                               scheduler=cluster[0].scheduler_address)
    assert manifest["counts"]["chunks_kept"] == chain_spec.n_chunks - 2
    assert (out / "pareto.csv").read_bytes() == reference


def test_cli_dask_engine_starts_its_own_cluster(chain_spec, tmp_path, cli):
    status, out, err = cli("sweep", chain_spec.path, "--out", tmp_path / "d", "--engine", "dask", "--workers", "2",
                           "--quiet")
    assert status == 0, err
    status, _, err = cli("sweep", chain_spec.path, "--out", tmp_path / "l", "--quiet")
    assert status == 0, err
    assert (tmp_path / "d" / "pareto.csv").read_bytes() == (tmp_path / "l" / "pareto.csv").read_bytes()
    assert json.loads((tmp_path / "d" / "manifest.json").read_text())["engine"] == "dask"


def test_cli_workers_needs_dask(chain_spec, tmp_path, cli):
    status, _, err = cli("sweep", chain_spec.path, "--out", tmp_path / "x", "--workers", "2")
    assert status == 2 and "--engine dask" in err
    assert not (tmp_path / "x").exists()


def test_chain_front_is_the_brute_force_front(chain_spec, tmp_path):
    out = tmp_path / "c"
    sweep.run_sweep(chain_spec, out, progress=False)
    designs = pd.read_parquet(out / "designs.parquet")
    front = pd.read_csv(out / "pareto.csv")
    assert len(designs) == chain_spec.n_scenarios * 54 * 25
    assert 0 < len(front) and front["design_id"].is_unique
    for sid, group in designs.groupby("scenario_id"):
        ok = group[group["feasible"] & group["cost_usd"].notna()]
        expected = set()
        if len(ok):
            mask = nondominated_mask(ok[["tjt_h", "cost_usd"]].to_numpy())
            expected = {(d, c) for d, c in zip(ok["drone_id"][mask], ok["cell_id"][mask])}
        f = front[front["scenario_id"] == sid]
        tied = [ids.split() if isinstance(ids, str) else [] for ids in f["tied_design_ids"]]
        assert (f["ties"] == [1 + len(t) for t in tied]).all()
        on_front = {(d, c) for d, c in zip(f["drone_id"], f["cell_id"])}
        on_front |= {(int(i.split("-")[1][1:]), int(i.split("-")[2][1:])) for t in tied for i in t}  # s-d-c-a-n
        assert on_front == expected, sid
        assert len(on_front) == f["ties"].sum()


def test_chain_kernel_equals_chain_grid(drones, cells):
    cat = fastchain.Catalog.from_frames(drones, cells)
    D, P = np.array([25e3, 100e3, 250e3]), np.array([0.0, 0.1, 0.3])
    DD, PP = np.meshgrid(D, P, indexing="ij")
    n = DD.size
    sc = fastchain.Scenarios(DD.ravel(), PP.ravel(), np.full(n, np.inf), np.full(n, np.inf), np.full(n, 0.01))
    res = fastchain.evaluate(cat, sc, fastchain.Options())
    grid = chain.chain_grid(drones, cells, D, P)
    shape = (len(drones), len(cells), D.size, P.size)
    expected = grid["tjt"].to_numpy().reshape(shape).transpose(2, 3, 0, 1).reshape(res["tjt"].shape)
    assert np.allclose(expected, res["tjt"], rtol=1e-14, atol=0, equal_nan=True)
    assert np.array_equal(np.isnan(expected), np.isnan(res["tjt"]))
    status = grid["status"].to_numpy().reshape(shape)[:, 0].transpose(1, 2, 0).reshape(res["status"].shape)
    assert np.array_equal(np.array(fastchain.STATUS_NAMES)[res["status"]], status)


def test_candidate_front_keeps_ties_and_drops_dominated():
    t = np.array([[1.0, 1.0, 2.0, 0.5, np.inf, 3.0]])
    c = np.array([[5.0, 5.0, 4.0, 9.0, 1.0, 4.0]])
    assert fastchain.candidate_front(t, c).tolist() == [[True, True, True, True, False, False]]


def test_merge_chain_is_a_reduction(chain_spec):
    fronts = [sweep.run_chunk(chain_spec, i)[1] for i in range(chain_spec.n_chunks)]
    whole = sweep.merge_chain(fronts)
    tree = sweep.merge_chain([sweep.merge_chain(fronts[:2]), sweep.merge_chain(fronts[2:][::-1])])
    pd.testing.assert_frame_equal(whole, tree)
    assert len(sweep.merge_chain([whole, whole])) == len(whole)


def test_large_spec_has_ten_million_designs():
    spec = sweep.load_spec(LARGE)
    assert spec.kernel == "chain" and spec.n_scenarios * 54 * 25 >= 10_000_000


def _spec(tmp_path, model):
    path = tmp_path / "s.toml"
    path.write_text(f"[grid]\ndistance_km = [50]\nmax_tjt_h = [300]\n\n[model]\nobjective = \"tjt\"\n{model}\n")
    return path


def test_sun_and_radio_keys_reach_the_scenario(tmp_path):
    spec = sweep.load_spec(_spec(tmp_path, 'sun = "clear-sky"\nsite = [48.1, 11.6, 520]\n'
                                           'start = "2026-06-21T06:00:00+00:00"\ncharge_efficiency = 0.9\n'
                                           'radio_range_km = 4'))
    sc = spec.scenario(spec.scenario_values()[0])
    assert (sc.sun, sc.site, sc.start, sc.charge_efficiency, sc.radio_range) == (
        "clear-sky", (48.1, 11.6, 520.0), "2026-06-21T06:00:00+00:00", 0.9, 4000.0)
    two = sweep.load_spec(_spec(tmp_path, 'sun = "clear-sky"\nsite = [48.1, 11.6]\nstart = "2026-06-21T06:00:00Z"'))
    assert two.scenario(two.scenario_values()[0]).site == (48.1, 11.6, 0.0)


@pytest.mark.parametrize("model, message", [
    ('sun = "cloudy"', "allowed: constant | clear-sky"),
    ('sun = "clear-sky"', "needs site"),
    ('site = [95, 0]', "-90 <= lat"),
    ('site = [1]', "[lat, lon]"),
    ('start = "tomorrow"', "ISO-8601"),
    ('charge_efficiency = 1.5', "0 < value <= 1"),
    ('radio_range_km = 0', "> 0"),
])
def test_bad_sun_and_radio_keys(tmp_path, model, message):
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("|", r"\|")):
        sweep.load_spec(_spec(tmp_path, model))


def test_chain_kernel_rejects_search_options(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[grid]\ndistance_km = [50]\n[model]\nresize = [0.5, 2]\n[run]\nkernel = "chain"\n')
    with pytest.raises(InputError, match="not used by kernel chain"):
        sweep.load_spec(path)
