"""A dask worker killed mid-sweep: the sweep still completes with the local engine's bytes."""

import logging
import os
import signal
import threading
import time

from optim import sweep

SPEC = """\
[grid]
distance_km = [10, 25, 50, 75, 100, 150, 200, 300]
payload_kg = [0, 0.1, 0.2]
max_tjt_h = [500]
panel_area_cm2 = [50, 100]

[model]
objective = "tjt"

[run]
chunk_size = 1
"""


def test_worker_killed_mid_sweep_gives_identical_result(tmp_path):
    from dask.distributed import Client, LocalCluster

    path = tmp_path / "spec.toml"
    path.write_text(SPEC)
    spec = sweep.load_spec(path)
    sweep.run_sweep(spec, tmp_path / "local", progress=False, figures=False)

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.CRITICAL) as cluster, Client(cluster) as client:
        pids = client.run(os.getpid)  # worker address -> process id
        result = {}

        def run():
            try:
                result["manifest"] = sweep.run_sweep(spec, tmp_path / "dask", progress=False, figures=False,
                                                     engine="dask", scheduler=cluster.scheduler_address)
            except BaseException as exc:  # reported below
                result["error"] = exc

        worker = threading.Thread(target=run)
        worker.start()
        chunks = tmp_path / "dask" / "chunks"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (chunks.is_dir() and len(list(chunks.glob("chunk-*.parquet"))) >= 3):
            time.sleep(0.02)
        done_before_kill = len(list(chunks.glob("chunk-*.parquet")))
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)  # the nanny restarts it; its tasks are rescheduled
        worker.join(timeout=300)
        assert not worker.is_alive()
    assert "error" not in result, result.get("error")
    assert 3 <= done_before_kill < spec.n_chunks  # the kill happened mid-sweep
    assert result["manifest"]["status"] == "complete"
    assert (tmp_path / "dask" / "pareto.csv").read_bytes() == (tmp_path / "local" / "pareto.csv").read_bytes()
    import pandas as pd

    pd.testing.assert_frame_equal(pd.read_parquet(tmp_path / "dask" / "designs.parquet"),
                                  pd.read_parquet(tmp_path / "local" / "designs.parquet"))
    assert not list((tmp_path / "dask").rglob(".*.tmp"))
