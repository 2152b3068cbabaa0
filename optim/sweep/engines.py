"""Sweep engines: run the chunks in this process or on a Dask cluster, and write the outputs.

:func:`chunk_task` (compute one chunk and write its two files) is the unit of work of every
engine. The local engine streams each chunk into designs.parquet and pareto.csv as it is
computed, encoding its chunk files on two background threads while it computes the next ones;
the dask engine runs chunk tasks on the workers and, as they complete, appends each chunk in
chunk order: its file's row group to designs.parquet (laid out by its task:
:class:`~optim.sweep.parquet_splice.Layout`), the front its task returned to pareto.csv.
Chunks split the scenarios cleanly and a front is per scenario, so the union of the chunks'
fronts is their concatenation in chunk order, and both engines write the same bytes.
"""

from __future__ import annotations

import time
from pathlib import Path

from optim.sweep import pareto_csv, store
from optim.sweep.kernels import SCENARIO_STATUSES, kernel_of, run_chunk
from optim.sweep.progress import Meter
from optim.sweep.spec import MANIFEST_FORMAT, catalogs

#: Sweep engines of :func:`run_sweep`.
ENGINES = ("local", "dask")


def chunk_task(spec, out_dir, index):
    """Compute one chunk and write its two files (the unit of work of every engine).

    Parameters
    ----------
    spec : Spec
        The sweep [-].
    out_dir : str or Path
        Output folder of the sweep (shared by every worker) [-].
    index : int
        Chunk number [-].

    Returns
    -------
    tuple
        (index, the chunk's designs as a pyarrow.Table, its local front as a pandas.DataFrame) [-].
    """
    return (index, *_computed(spec, out_dir, index)[1:3])


def _computed(spec, out_dir, index):
    """(kernel, designs table, front, designs file bytes) of chunk ``index``, its two files written [-]."""
    kernel = kernel_of(spec)
    designs, front = run_chunk(spec, index)
    designs = kernel.designs_table(designs)
    return kernel, designs, front, _write_checkpoint(spec, out_dir, kernel, index, designs, front)


def _remote_chunk(spec, out_dir, index):
    """:func:`chunk_task` on a worker: (index, :func:`_summary` of its designs, merged front, the
    :class:`~optim.sweep.parquet_splice.Layout` of its designs file); the designs stay in their
    file, and the driver decodes no footer to copy its row group."""
    from optim.sweep.parquet_splice import Layout

    kernel, designs, front, data = _computed(spec, out_dir, index)
    return index, _summary(kernel, designs), kernel.fresh_front(front), Layout(data)


def _summary(kernel, designs):
    """What the driver keeps of a chunk's designs (pyarrow.Table): (rows, status counts, rows of
    scenarios not evaluated) [-]."""
    return designs.num_rows, store.status_counts(designs), kernel.not_evaluated(designs)


def _dask_client(workers, scheduler, stack):
    """A dask.distributed Client: a quiet LocalCluster of ``workers`` processes, or ``scheduler``."""
    import os
    import signal
    import threading

    from dask.distributed import Client

    if scheduler is not None:
        return _running_client(scheduler) or stack.enter_context(Client(scheduler, timeout="30s"))
    # The workers are started with SIGINT ignored (they keep it): Ctrl-C at a terminal reaches the
    # whole process group, and only this process should answer it, by stopping the sweep cleanly.
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        cluster = stack.enter_context(local_cluster(workers or os.cpu_count() or 1))
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    return stack.enter_context(Client(cluster))


def _running_client(address):
    """This process's default Client when it is running, synchronous and connected to the scheduler
    at ``address``, else None: a sweep then uses it (and leaves it open) rather than connecting a
    Client of its own, with its own event loop thread, for every run."""
    from distributed import default_client

    try:
        client = default_client()
    except ValueError:  # no Client in this process
        return None
    scheduler = getattr(client, "scheduler", None)
    if client.status != "running" or client.asynchronous or getattr(scheduler, "address", None) != address:
        return None
    return client


#: Worker environment of :func:`local_cluster`: dask sets ``MALLOC_TRIM_THRESHOLD_=65536`` in the
#: workers it spawns, which turns off glibc's dynamic mmap threshold, so every large temporary
#: array is mapped and faulted in anew; the search kernel then runs about 1.3x slower per chunk
#: (measured in ``benchmarks/bench_scaling.py``). None leaves the variable unset (glibc's default).
WORKER_ENVIRON = {"MALLOC_TRIM_THRESHOLD_": None}

#: Dask settings of :func:`local_cluster`'s processes (its scheduler and nannies run in this
#: process, beside the sweep's own work, on the cores the workers compute on). Each server checks
#: its event loop's health every 20 ms by default, only to log a warning when the loop stalls;
#: these processes log only CRITICAL records, so the check is kept at 1 s. The system monitor
#: feeds the dashboard's plots. With the defaults an idle 2-worker cluster cost this process
#: 0.05 s of CPU a second, 0.014 s with these.
CLUSTER_CONFIG = {"distributed.admin.tick.interval": "1s", "distributed.admin.system-monitor.interval": "2s"}


def local_cluster(workers):
    """The LocalCluster the dask engine starts: ``workers`` processes of one thread, quiet, no fixed port.

    Its processes log only CRITICAL records: a Ctrl-C reaches the workers with the rest of the
    process group, and a worker whose scheduler has just closed logged a 30-line ERROR traceback
    of its failed heartbeat over the sweep's one-line stop message. A failed task still reaches
    the sweep as its exception (recorded with its reason), not as a log line.

    Parameters
    ----------
    workers : int
        Worker processes [-].

    Returns
    -------
    distributed.LocalCluster
        Running; close it (or use it as a context manager) [-].
    """
    import logging

    import dask
    from dask.distributed import LocalCluster

    environ = {f"distributed.nanny.pre-spawn-environ.{k}": v for k, v in WORKER_ENVIRON.items()}
    with dask.config.set({**environ, **CLUSTER_CONFIG}):  # the nannies pass it on to their workers
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                            silence_logs=logging.CRITICAL)


class _StopNoise:
    """Keeps distributed's shutdown noise off the one-line stop message.

    ``distributed.utils.sync`` schedules ``cancel`` on its loop when a KeyboardInterrupt reaches
    the waiting thread; if that happens before the awaited call started, ``cancel`` raises a
    NameError that tornado logs as a traceback. After a stop, the transfers still in flight fail
    as the cluster closes and are logged the same way. Nothing is left running (the sweep cancels
    every task itself), so those records are dropped; any other record passes.
    """

    LOGGERS = ("tornado.application", "distributed")

    def __init__(self):
        self.stopping = False

    def filter(self, record):
        if self.stopping:
            return False
        exc = record.exc_info[1] if record.exc_info else None
        return not (isinstance(exc, NameError) and "'future'" in str(exc))

    def __enter__(self):
        import logging

        for name in self.LOGGERS:
            logging.getLogger(name).addFilter(self)
        return self

    def __exit__(self, *exc):
        import logging

        for name in self.LOGGERS:
            logging.getLogger(name).removeFilter(self)


#: Results the dask engine gathers in one round trip, at most, while tasks finish less than
#: :data:`GATHER_WAIT_S` apart: each gather costs the driver (and the scheduler beside it) a
#: request, a fetch from each worker and a reply; gathered one by one, 32 results cost a 2-worker
#: sweep about 0.06 s more of the driver's CPU (the sweep of ``benchmarks/bench_scaling.py``).
GATHER_BATCH = 8
#: Seconds between two tasks finishing above which the finished results are gathered at once [s].
GATHER_WAIT_S = 0.25


def _run_chunks_dask(spec, out, todo, workers, scheduler, on_done):
    """Chunks ``todo`` as tasks on a Dask cluster; ``on_done(*result)`` with each :func:`_remote_chunk`
    result, in completion order, gathered in batches of up to :data:`GATHER_BATCH` while tasks
    finish quickly (a result waits at most about GATHER_BATCH x GATHER_WAIT_S), at once after a
    failed task or a slow one.

    Each task returns its chunk's :func:`_summary`, merged front and designs file layout, so nothing
    is transferred or computed after the tasks.
    """
    import contextlib

    if not todo:
        return
    with contextlib.ExitStack() as stack:
        import uuid

        from dask.distributed import as_completed

        noise = stack.enter_context(_StopNoise())  # entered first: it stays until the cluster is closed
        client = _dask_client(workers, scheduler, stack)
        # Keys of this run only: a scheduler takes a key it holds for the task it already has, so
        # another run of the same sweep (another output folder) would get this run's results and
        # find its own chunk files missing. Zero-padded: the tasks start in chunk order.
        run = uuid.uuid4().hex[:12]
        keys = [f"optim-chunk-{spec.sha256[:12]}-{run}-{index:05d}" for index in todo]
        futures = client.map(_remote_chunk, [spec] * len(todo), [str(out)] * len(todo), todo, key=keys, pure=False)
        try:
            batch, left, last = [], len(futures), time.perf_counter()
            for future in as_completed(futures):
                batch.append(future)
                left -= 1
                now, previous = time.perf_counter(), last
                last = now
                if (len(batch) >= GATHER_BATCH or not left or future.status != "finished"
                        or now - previous > GATHER_WAIT_S):  # tasks finishing slowly: no batch to wait for
                    for result in client.gather(batch):
                        on_done(*result)
                    batch = []
        except BaseException:  # a stop or a failed task: no task keeps writing into the folder
            noise.stopping = True
            client.cancel(futures)
            raise


def _kept_chunks(spec, out, resume):
    """Chunk index -> rows of the chunks an earlier run left complete (footers only) [-]."""
    kept = {}
    if not resume:
        return kept
    for index in range(spec.n_chunks):
        designs_path, front_path = store.chunk_paths(out, index)
        if store.chunk_rows(front_path, spec, index) is not None:
            rows = store.chunk_rows(designs_path, spec, index)
            if rows is not None:
                kept[index] = rows
    return kept


def _read_kept(spec, out, kernel, index):
    """(designs file bytes, :func:`_summary` of its designs, front frame) of a kept chunk, or None
    when a file went bad since [-]."""
    designs_path, front_path = store.chunk_paths(out, index)
    designs = _read_designs(spec, out, kernel, index)
    front = store.read_chunk_table(front_path, spec, index)
    if designs is None or front is None:
        return None
    return (*designs, store.front_frame(front))


def _read_designs(spec, out, kernel, index):
    """(bytes, :func:`_summary`) of a chunk's designs file, reading only the columns the summary
    needs, or None when it is missing, incomplete or of another sweep [-]."""
    columns = list(dict.fromkeys(["status", *kernel.not_evaluated_columns]))
    read = store.read_chunk_bytes(store.chunk_paths(out, index)[0], spec, index, columns)
    return None if read is None else (read[0], _summary(kernel, read[1]))


def _write_checkpoint(spec, out, kernel, index, designs, front):
    """Write a chunk's two files; returns the designs file's bytes (what designs.parquet copies) [-]."""
    designs_path, front_path = store.chunk_paths(out, index)
    store.write_chunk_file(front_path, kernel.front_table(front), spec, index, kernel.dictionary_columns)
    return store.write_chunk_file(designs_path, designs, spec, index, kernel.dictionary_columns)


def _encoded(spec, out, kernel, index, designs, front):
    """(:func:`_write_checkpoint`, :func:`_summary`): a computed chunk's work off the main thread [-]."""
    return _write_checkpoint(spec, out, kernel, index, designs, front), _summary(kernel, designs)


def _run_local(spec, out, kernel, kept, meter, writer, pareto, not_evaluated):
    """Every chunk in order, streamed into the writers; returns chunk index -> (rows, kept).

    Each computed chunk is encoded (its two checkpoint files) on one of two background threads
    while the next chunks are computed (the encoders release the GIL); designs.parquet copies the
    encoded row groups in chunk order as they are ready. At most three chunks are in memory, and
    a write error stops the sweep within two chunks.
    """
    import collections
    from concurrent.futures import Future, ThreadPoolExecutor

    chunks = {}
    pending = collections.deque()  # (index, future of (chunk file bytes, summary), kept), in chunk order

    def append_first():
        index, job, reused = pending.popleft()
        data, (rows, counts, missing) = job.result()  # raises the chunk's write error, if any
        writer.append(data, counts, store.chunk_paths(out, index)[0])
        not_evaluated.extend(missing)
        chunks[index] = (rows, reused)

    with ThreadPoolExecutor(max_workers=2, thread_name_prefix="optim-sweep-encode") as pool:
        try:
            for index in range(spec.n_chunks):
                reused = _read_kept(spec, out, kernel, index) if index in kept else None
                if reused is None:
                    designs, front = run_chunk(spec, index)
                    designs = kernel.designs_table(designs)
                    job = pool.submit(_encoded, spec, out, kernel, index, designs, front)
                    pareto.write(kernel.fresh_front(front))
                    meter.step(designs.num_rows)
                    del designs
                else:
                    data, summary, front = reused
                    job = Future()
                    job.set_result((data, summary))
                    pareto.write(kernel.merge([front]))
                    meter.keep(summary[0])
                pending.append((index, job, reused is not None))
                del front
                while pending and (len(pending) > 2 or pending[0][1].done()):
                    append_first()
            while pending:
                append_first()
        except BaseException:
            for _, job, _ in pending:  # let the chunks being written finish whole before unwinding
                job.exception()
            raise
    return chunks


def _run_dask(spec, out, kernel, kept, meter, writer, pareto, not_evaluated, workers, scheduler):
    """The missing chunks on a Dask cluster; designs.parquet and pareto.csv grow meanwhile.

    As soon as a chunk and every chunk before it are complete, its file's row group is appended
    to designs.parquet and its front to pareto.csv, so the serial part overlaps the workers'
    computing and the client holds only the fronts of chunks that finished out of order.
    """
    chunks = {}
    for index, rows in kept.items():
        designs_path, front_path = store.chunk_paths(out, index)
        if store.chunk_rows(front_path, spec, index) is not None and store.chunk_rows(designs_path, spec, index) == rows:
            chunks[index] = (rows, True)
            meter.keep(rows)
    todo = [i for i in range(spec.n_chunks) if i not in chunks]  # kept files that went bad are computed again
    written = [0]  # chunks appended to both files, in order
    computed = {}  # chunk index -> (_summary, front, designs file layout), as its task returned them

    def append_ready():
        while written[0] < spec.n_chunks and written[0] in chunks:
            index = written[0]
            designs_path, front_path = store.chunk_paths(out, index)
            layout = None
            if index in computed:
                summary, front, layout = computed.pop(index)
                try:
                    data = designs_path.read_bytes()
                except OSError:
                    data = None
                if data is not None and not layout.matches(data):  # not the bytes its task wrote
                    layout = None  # kept when of this sweep and chunk (its footer's tags checked, no column read)
                    data = data if store.chunk_rows(designs_path, spec, index) == summary[0] else None
            else:
                data, summary = _read_designs(spec, out, kernel, index) or (None, None)
                front = store.read_chunk_table(front_path, spec, index)
                front = None if front is None else kernel.merge([store.front_frame(front)])
            if data is None or front is None:
                from optim.errors import InputError

                raise InputError(f"{designs_path}: missing or incomplete after the run; the "
                                 "output folder must be on a file system every worker shares")
            writer.append(data, summary[1], designs_path, layout)
            pareto.write(front)
            not_evaluated.extend(summary[2])
            written[0] += 1

    def done(index, summary, front, layout):
        chunks[index] = (summary[0], False)
        computed[index] = (summary, front, layout)
        meter.step(summary[0])
        append_ready()

    append_ready()  # the kept chunks before the first missing one
    _run_chunks_dask(spec, out, todo, workers, scheduler, done)
    append_ready()
    return chunks


def run_sweep(spec, out_dir, resume=False, progress=None, figures=True, engine="local", workers=None,
              scheduler=None):
    """Run (or resume) a sweep into a folder.

    Parameters
    ----------
    spec : Spec
        The validated sweep (:func:`optim.sweep.load_spec`) [-].
    out_dir : str or Path
        Output folder; created if needed [-].
    resume : bool
        Keep the valid chunks of an earlier run of the same sweep and compute the rest [-].
    progress : None, bool or callable
        None/False: silent; a callable: called with an :class:`optim.sweep.progress.Progress`
        after every chunk and at the end; True: a line every few seconds and a summary line on
        stderr [-].
    figures : bool
        Draw the PNG figures (kernels that have them) [-].
    engine : {"local", "dask"}
        Run the chunks in this process, or as tasks on a Dask cluster (every worker writes its
        chunk files into ``out_dir``, so a real cluster needs it on a shared file system).
        Outputs are byte-identical whatever the engine, worker count or completion order [-].
    workers : int, optional
        Worker processes of the LocalCluster the dask engine starts (default: the CPU count) [-].
    scheduler : str, optional
        Address of a running Dask scheduler (e.g. ``tcp://host:8786``) to use instead, through
        this process's default Client when it is connected there (left open), else a Client of
        the sweep's own [-].

    Returns
    -------
    dict
        The manifest written to ``manifest.json`` [-].

    Raises
    ------
    InputError
        See :func:`optim.sweep.store.check_out_dir` (another process running a sweep into
        ``out_dir`` included: :class:`optim.sweep.store.SweepLock`); an unknown engine.
    optim.sweep.stop.Interrupted
        A KeyboardInterrupt: SIGINT (Ctrl-C) or SIGTERM stopped the sweep. The complete chunks
        stay on disk for ``resume=True``, no temporary file is left and the manifest's status is
        ``interrupted`` (:mod:`optim.sweep.stop`).
    """
    from optim.errors import InputError
    from optim.sweep.stop import Interrupted, stop_on_signals

    if engine not in ENGINES:
        raise InputError(f"engine: got {engine!r}; allowed: {' | '.join(ENGINES)}")
    out = Path(out_dir)
    store.check_out_dir(spec, out, resume)
    state = {}
    with stop_on_signals():
        with store.SweepLock(out):
            store.check_out_dir(spec, out, resume, locked=True)  # again, now that nobody else can write
            try:
                return _sweep(spec, out, resume, progress, figures, engine, workers, scheduler, state)
            except KeyboardInterrupt as exc:
                signum = exc.signum if isinstance(exc, Interrupted) else Interrupted().signum
                _clean_up(out, state.get("manifest"))
                done = len(_kept_chunks(spec, out, True)) if "manifest" in state else None  # the chunks on disk
                raise Interrupted(signum, done, spec.n_chunks) from None


def _clean_up(out, manifest):
    """After a stop: no temporary file left, and the manifest says the run was interrupted."""
    for stale in out.rglob(".*.tmp"):
        stale.unlink(missing_ok=True)
    if manifest is not None:
        manifest["status"] = "interrupted"
        store.write_manifest(out, manifest)


def _sweep(spec, out, resume, progress, figures, engine, workers, scheduler, state):
    """The body of :func:`run_sweep` (``state`` receives the meter and the manifest as they appear)."""
    import optim

    t0 = time.perf_counter()
    kernel = kernel_of(spec)
    meter = state["meter"] = Meter(spec.n_chunks, progress)
    drones, cells = catalogs(spec)
    manifest = {
        "format": MANIFEST_FORMAT,
        "status": "running",
        "sha256": spec.sha256,
        "spec_file": None if spec.path is None else str(spec.path),
        "spec": spec.canonical,
        "optim_version": optim.__version__,
        "catalogs": {"drones": dict(drones.attrs.get("catalog", {})), "cells": dict(cells.attrs.get("catalog", {}))},
        "engine": engine,
    }
    state["manifest"] = manifest
    store.write_manifest(out, manifest)
    for stale in out.rglob(".*.tmp"):  # left by a run killed while writing (atomic writes never rename them)
        stale.unlink(missing_ok=True)
    for stale in out.glob("chunks/chunk-*.arrow"):  # Arrow IPC checkpoints of earlier versions: never kept
        stale.unlink(missing_ok=True)

    kept = _kept_chunks(spec, out, resume)
    not_evaluated = []
    t_chunks = time.perf_counter()
    front_columns = list(kernel.front_columns)
    with store.DesignsWriter(out / "designs.parquet", kernel.designs_schema(), spec,
                             kernel.dictionary_columns) as writer, \
            pareto_csv.ParetoWriter(out / "pareto.csv", kernel.fronts, front_columns) as pareto:
        if engine == "dask":
            chunks = _run_dask(spec, out, kernel, kept, meter, writer, pareto, not_evaluated, workers, scheduler)
        else:
            chunks = _run_local(spec, out, kernel, kept, meter, writer, pareto, not_evaluated)
    t_chunks = time.perf_counter() - t_chunks
    for stale in (out / "chunks").glob(".*.tmp"):  # of a worker killed mid-write (its task ran again elsewhere)
        stale.unlink(missing_ok=True)
    n_kept = sum(1 for _, reused in chunks.values() if reused)
    n_designs = sum(rows for rows, _ in chunks.values())
    chunk_list = []
    for index in range(spec.n_chunks):
        designs_path, front_path = store.chunk_paths(out, index)
        first, stop = spec.chunk_range(index)
        chunk_list.append({"index": index, "file": f"chunks/{designs_path.name}",
                           "front_file": f"chunks/{front_path.name}", "scenarios": [first, stop - 1],
                           "rows": chunks[index][0], "kept": chunks[index][1]})

    figure_files = []
    if figures and kernel.figures:
        import pandas as pd

        from optim.sweep.plots import plot_fronts

        front = pd.read_csv(out / "pareto.csv")
        designs_all = pd.read_parquet(out / "designs.parquet", columns=[
            "scenario_id", "feasible", "tjt_h", "cost_usd", "e_a2g_J", "drone"])
        figure_files = plot_fronts(spec, front, designs_all, out)
    values = spec.scenario_values() if not_evaluated else []
    failed = {int(sid): {"status": status, "reason": reason, "values": values[int(sid)]}
              for sid, status, reason in not_evaluated if status in SCENARIO_STATUSES}
    total = time.perf_counter() - t0
    manifest.update({
        "status": "complete",
        "counts": {
            "scenarios": spec.n_scenarios,
            "chunks": spec.n_chunks,
            "chunks_kept": n_kept,
            "designs_rows": n_designs,
            "rows_by_status": dict(sorted(writer.status_counts.items())),
            "pareto_rows": dict(pareto.rows),
            "scenarios_not_evaluated": len(failed),
        },
        "scenarios_not_evaluated": {str(k): v for k, v in sorted(failed.items())},
        "fronts": {name: {"objectives": objectives,
                          "rule": "per scenario, feasible designs with a known cost only (unknown-price drones are "
                                  "excluded from the cost fronts)"} for name, objectives in kernel.fronts.items()},
        "timings_s": {"chunks": round(t_chunks, 3), "total": round(total, 3),
                      "designs_per_s": round(n_designs / t_chunks, 1) if t_chunks > 0 and n_kept == 0 else None},
        "files": ["designs.parquet", "pareto.csv", *figure_files],
        "chunks": chunk_list,
    })
    store.write_manifest(out, manifest)
    meter.close()
    return manifest
