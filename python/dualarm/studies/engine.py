"""Running a study's runs on dask.distributed (or one after another in this process), writing each as it finishes.

By default a local cluster of one worker process per core, one thread each (an FMU run is
CPU-bound Python and C), so nothing has to be started; with a scheduler address the same runs go
to an existing cluster, which gets the package and the FMUs from the client (``runner.ship``).
Every run is a pure function of its payload, so a run lost with its worker is simply run again,
and a run's numbers do not depend on where or when it ran.

A run on the native master (``master="native"``, the `sweep` command's default) takes a few tens
of milliseconds, where a task's own cost on dask (scheduling, the round trips, the result's
transfer) is a few milliseconds: so its runs go in batches of up to `BATCH` per task (fewer in a
study too short to give every worker four batches), and a batch lost
with its worker is run again whole (its records are written only when it returns, so each run is
still written exactly once). An fmpy run is ten times longer: one run per task.
"""

from __future__ import annotations

import logging
import os
import time
from contextlib import contextmanager

from .. import metrics, runner
from ..cosim import model_exchange
from . import scenario
from .store import Store


# Runs per task, by master.
BATCH = {"native": 8, "fmpy": 1}


def run_payload(loop, payload: dict) -> dict:
    """One run: its record (metrics row, or the status of a failure) and its timing: wall
    seconds, the CPU seconds of the process (all its threads) and of the thread that ran it."""
    started, cpu, own = time.perf_counter(), time.process_time(), time.thread_time()
    if "interface" in payload:  # Model Exchange, with its solver's options
        options = dict(payload["interface"])
        loop = model_exchange.load(loop, options.pop("name"), **options)
    outcome = scenario.simulate(loop, payload["plant"], payload["controller"], payload["stop_time"],
                                payload["step"], metrics.NEEDS_PLANT, metrics.NEEDS_CONTROLLER)
    row = metrics.row(outcome.result) if outcome.result is not None else metrics.failed(outcome.status)
    return {"run_id": payload["run_id"], "row": row, "seconds": time.perf_counter() - started,
            "cpu": time.process_time() - cpu, "thread_cpu": time.thread_time() - own}


def batch_size(master: str, runs: int, client=None) -> int:
    """`BATCH` of `master`, but small enough that every worker of `client` gets at least four
    tasks (a short study would otherwise leave workers idle while one runs a whole batch)."""
    workers = len(client.scheduler_info()["workers"]) if client is not None else 1
    return max(1, min(BATCH[master], runs // (4 * max(workers, 1))))


def run_batch(loop, payloads: list) -> list[dict]:
    """`run_payload` of each payload, in order."""
    return [run_payload(loop, p) for p in payloads]


@contextmanager
def connect(scheduler: str | None = None, workers: int | None = None):
    """A dask Client: on the cluster at `scheduler`, else on a new local cluster of `workers`
    processes (default: one per core), closed at the end."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        client, cluster = Client(scheduler), None
    else:
        # The workers' statistical profiler samples the running task's stack every 10 ms, which
        # costs a CPU-bound run time and the GIL: off, for the workers this cluster starts.
        with dask.config.set({"distributed.worker.profile.enabled": False}):
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, dashboard_address=":0", silence_logs=logging.ERROR)
        client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run(specs, payloads, store: Store, *, client=None, progress=None, on_record=None,
        fmi: int = 2, master: str = "fmpy", batch: int | None = None) -> list[str]:
    """Runs `payloads` (of `specs`) on the FMUs of FMI version `fmi` through `master`, `batch`
    runs per task (default: `BATCH` of the master), and writes each record as it arrives; on
    `client`, else serially in this process. Returns the problems of runs that produced no
    record (a run lost more often than dask allows), which stay missing for a later --resume."""
    keys = {s.run_id: s.key() for s in specs}
    names = [f"{p['run_id']}-{keys[p['run_id']]}" for p in payloads]
    size = batch or batch_size(master, len(payloads), client)
    if size < 1:
        raise ValueError(f"batch = {size}: must be at least 1")
    starts = range(0, len(payloads), size)
    batches = [payloads[i:i + size] for i in starts]
    # A batch's task is named after its first run (and how many follow), so names stay unique.
    batch_names = [names[i] if len(b) == 1 else f"{names[i]}+{len(b) - 1}" for i, b in zip(starts, batches)]
    lost = []
    for done in runner.run(run_batch, batches, fmi=fmi, jobs=0, client=client, keys=batch_names,
                           master=master):
        if done.error is not None:
            lost.append(done.error)
            continue
        for record in done.value:
            _write(record, done.worker, keys, store, progress, on_record)
    return lost


def _write(record: dict, worker, keys: dict, store: Store, progress, on_record):
    if worker is not None:
        record["worker"] = worker
    record["key"] = keys[record["run_id"]]
    store.write(record)
    if progress is not None:
        progress.update(1)
    if on_record is not None:
        on_record(record)
