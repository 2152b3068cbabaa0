"""A real Dask cluster: `dask scheduler` and two `dask worker` processes on the loopback address.

The sweep runs through ``optim sweep --engine dask --scheduler tcp://127.0.0.1:PORT`` in a
subprocess, exactly as a user on a cluster would, and must write the local engine's bytes.
"""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "studies" / "specs" / "small.toml"
BIN = Path(sys.executable).parent

pytestmark = pytest.mark.slow


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for_workers(address, n, timeout=60.0):
    from dask.distributed import Client

    with Client(address, timeout="30s") as client:
        client.wait_for_workers(n, timeout=timeout)
        return len(client.scheduler_info()["workers"])


@pytest.fixture(scope="module")
def real_cluster(tmp_path_factory):
    """Start `dask scheduler` and two `dask worker` processes; stop them at the end."""
    log = tmp_path_factory.mktemp("cluster")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
    procs, logs = [], []

    def start(args, name):
        logs.append(open(log / f"{name}.log", "wb"))
        procs.append(subprocess.Popen([str(BIN / "dask"), *args], stdout=logs[-1], stderr=subprocess.STDOUT,
                                      env=env, start_new_session=True))

    start(["scheduler", "--host", "127.0.0.1", "--port", str(port), "--dashboard-address", ":0",
           "--no-show"], "scheduler")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            break
        except OSError:
            time.sleep(0.2)
    for i in range(2):
        start(["worker", address, "--nworkers", "1", "--nthreads", "1", "--dashboard-address", ":0",
               "--no-nanny", "--name", f"w{i}", "--host", "127.0.0.1"], f"worker{i}")
    try:
        assert _wait_for_workers(address, 2) == 2
        yield address
    finally:
        for p in procs:  # the cluster's work is done and checked: stop it at once
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        for p in procs:
            p.wait()
        for f in logs:
            f.close()


def test_real_cluster_gives_the_local_bytes(real_cluster, tmp_path):
    optim = str(BIN / "optim")
    local = tmp_path / "local"
    remote = tmp_path / "remote"
    subprocess.run([optim, "sweep", str(SMALL), "--out", str(local)], check=True, cwd=tmp_path,
                   capture_output=True)
    done = subprocess.run([optim, "sweep", str(SMALL), "--out", str(remote), "--engine", "dask",
                           "--scheduler", real_cluster], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (remote / "pareto.csv").read_bytes() == (local / "pareto.csv").read_bytes()
    import pandas as pd

    a = pd.read_parquet(local / "designs.parquet")
    b = pd.read_parquet(remote / "designs.parquet")
    pd.testing.assert_frame_equal(a, b)
    import json

    manifest = json.loads((remote / "manifest.json").read_text())
    assert manifest["engine"] == "dask"
