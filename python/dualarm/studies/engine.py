"""Running a study's runs on dask.distributed (or one after another in this process), writing each as it finishes.

By default a local cluster of one worker process per core, one thread each (an FMU run is
CPU-bound Python and C), so nothing has to be started; with a scheduler address the same runs go
to an existing cluster, which gets the package and the FMUs from the client (`remote`). Every run
is a pure function of its payload, so a run lost with its worker is simply run again, and a run's
numbers do not depend on where or when it ran.
"""

from __future__ import annotations

import logging
import os
import tempfile
import time
from contextlib import contextmanager

from . import facts, metrics, remote, scenario
from .fmus import CONTROLLER, PLANT, fmu_folder, fmu_path
from .master import cleanup, load_pair
from .store import Store


def run_payload(loop, payload: dict) -> dict:
    """One run: its record (metrics row, or the status of a failure) and its timing: wall
    seconds, the CPU seconds of the process (all its threads) and of the thread that ran it."""
    started, cpu, own = time.perf_counter(), time.process_time(), time.thread_time()
    outcome = scenario.simulate(loop, payload["plant"], payload["controller"], payload["stop_time"],
                                payload["step"], metrics.PLANT_RECORD, metrics.CONTROLLER_RECORD)
    row = metrics.row(outcome.result) if outcome.result is not None else metrics.failed(outcome.status)
    return {"run_id": payload["run_id"], "row": row, "seconds": time.perf_counter() - started,
            "cpu": time.process_time() - cpu, "thread_cpu": time.thread_time() - own}


def on_worker(payload: dict, plugin: str) -> dict:
    """`run_payload` on a dask worker, with the FMUs its Payload plugin unpacked there (the
    closed loop is built once per worker process)."""
    from distributed import get_worker

    worker = get_worker()
    shipped = worker.plugins[plugin]
    if shipped.loop is None:
        shipped.loop = load_pair(tempfile.mkdtemp(dir=shipped.root), shipped.fmu_dir)
    record = run_payload(shipped.loop, payload)
    record["worker"] = worker.address
    return record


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


def ship(client, fmi: int = 2) -> str:
    """Sends the package, facts.toml and the FMUs (of FMI version `fmi`) to every worker, present
    and future; returns the plugin's name, which the runs take to find them."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(remote)
    package = os.path.dirname(os.path.abspath(__file__))
    folder = fmu_folder(fmi)
    fmus = [fmu_path(PLANT, folder=folder), fmu_path(CONTROLLER, folder=folder)]
    data = remote.bundle(str(facts.REPO), package, fmus)
    payload = remote.Payload(data)
    client.register_plugin(payload)
    return payload.name


def run(specs, payloads, store: Store, *, client=None, progress=None, on_record=None,
        fmi: int = 2) -> list[str]:
    """Runs `payloads` (of `specs`) on the FMUs of FMI version `fmi` and writes each record as it
    arrives; on `client`, else serially in this process. Returns the problems of runs that
    produced no record (a run lost more often than dask allows), which stay missing for a later
    --resume."""
    keys = {s.run_id: s.key() for s in specs}

    def finish(record):
        record["key"] = keys[record["run_id"]]
        store.write(record)
        if progress is not None:
            progress.update(1)
        if on_record is not None:
            on_record(record)

    if client is None:
        loop = load_pair(tempfile.mkdtemp(prefix="dualarm-"), fmi=fmi)
        try:
            for payload in payloads:
                finish(run_payload(loop, payload))
        finally:
            cleanup(loop)
        return []

    from distributed import as_completed

    plugin = ship(client, fmi)
    futures = client.map(on_worker, payloads, plugin=plugin, pure=False,
                         key=[f"{p['run_id']}-{keys[p['run_id']]}" for p in payloads])
    lost = []
    for future in as_completed(futures):
        try:
            record = future.result()
        except Exception as e:  # noqa: BLE001 - the run stays missing, the others go on
            lost.append(f"{future.key}: {type(e).__name__}: {e}")
            continue
        finally:
            future.release()
        finish(record)
    return lost
