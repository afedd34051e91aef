"""Running a study's runs on dask.distributed (or one after another in this process), writing each as it finishes.

By default a local cluster of one worker process per core, one thread each (an FMU run is
CPU-bound Python and C), so nothing has to be started; with a scheduler address the same runs go
to an existing cluster, which gets the package and the FMUs from the client (``runner.ship``).
Every run is a pure function of its payload, so a run lost with its worker is simply run again,
and a run's numbers do not depend on where or when it ran.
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
        fmi: int = 2) -> list[str]:
    """Runs `payloads` (of `specs`) on the FMUs of FMI version `fmi` and writes each record as it
    arrives; on `client`, else serially in this process. Returns the problems of runs that
    produced no record (a run lost more often than dask allows), which stay missing for a later
    --resume."""
    keys = {s.run_id: s.key() for s in specs}
    names = [f"{p['run_id']}-{keys[p['run_id']]}" for p in payloads]
    lost = []
    for done in runner.run(run_payload, payloads, fmi=fmi, jobs=0, client=client, keys=names):
        if done.error is not None:
            lost.append(done.error)
            continue
        record = done.value
        if done.worker is not None:
            record["worker"] = done.worker
        record["key"] = keys[record["run_id"]]
        store.write(record)
        if progress is not None:
            progress.update(1)
        if on_record is not None:
            on_record(record)
    return lost
