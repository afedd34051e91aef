"""Many closed loops at once: one function of plain data per run, on a pair of FMUs loaded once per process.

``run(work, tasks)`` calls ``work(loop, task)`` for each task and yields a ``Finished`` per task
as it finishes: in this process one after another (``jobs=0``), on a local pool of ``jobs``
processes (the default: one per core), or on a dask cluster (``client``), which gets the package
and the FMUs from here (``remote``). Each process extracts its own copy of the FMUs and builds its
closed loop once. The paper job and the studies' engine both run through it; `work` must be a
module-level function (it is pickled by reference) and a task plain data. `master` is what
steps the loops: "fmpy" (the default, `cosim.master`) or "native" (the Rust host,
`cosim.native`), which give the same results.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass

from . import facts, remote
from .cosim.fmus import CONTROLLER, PLANT, fmu_folder, fmu_path
from .cosim import native
from .cosim.master import cleanup, load_pair


@dataclass
class Finished:
    """A task's outcome: its index in `tasks`, `work`'s value, the dask worker that ran it (None
    elsewhere), and on a cluster the error of a task lost more often than dask allows (then no
    value)."""

    index: int
    value: object = None
    worker: str | None = None
    error: str | None = None


def check(fmi: int = 2) -> str:
    """The folder of the FMUs of FMI version `fmi`; a missing FMU is said before any process starts."""
    folder = fmu_folder(fmi)
    for name in (PLANT, CONTROLLER):
        fmu_path(name, folder=folder)
    return folder


def open_loop(directory: str, fmi: int = 2, master: str = "fmpy", fmus: str | None = None):
    """The pair of FMUs extracted into `directory`, as a closed loop on `master`."""
    if master == "native":
        native.require()
    return native.of(load_pair(directory, fmus=fmus, fmi=fmi), master)


def run(work, tasks: list, *, fmi: int = 2, jobs: int | None = None, client=None, keys=None,
        master: str = "fmpy"):
    """Yields a `Finished` per task, as each finishes (see the module's docstring). `keys`: the
    tasks' names on a dask cluster."""
    if master == "native":
        native.require()
    if client is not None:
        yield from _on_cluster(work, tasks, fmi, client, keys, master)
    elif jobs == 0:
        yield from _serial(work, tasks, fmi, master)
    else:
        yield from _on_pool(work, tasks, fmi, jobs or os.cpu_count() or 1, master)


def _serial(work, tasks, fmi, master):
    loop = open_loop(tempfile.mkdtemp(prefix="dualarm-"), fmi, master)
    try:
        for index, task in enumerate(tasks):
            yield Finished(index, work(loop, task))
    finally:
        cleanup(loop)


_loop = None  # a pool process's closed loop


def _pool_init(scratch, fmi, master):
    # Each process extracts its own copy; the parent removes the scratch folder at the end.
    global _loop
    _loop = open_loop(tempfile.mkdtemp(dir=scratch), fmi, master)


def _pool_call(work, index, task):
    return Finished(index, work(_loop, task))


def _on_pool(work, tasks, fmi, jobs, master):
    scratch = tempfile.mkdtemp(prefix="dualarm-")
    try:
        with ProcessPoolExecutor(max_workers=jobs, initializer=_pool_init, initargs=(scratch, fmi, master)) as pool:
            futures = [pool.submit(_pool_call, work, i, task) for i, task in enumerate(tasks)]
            for future in as_completed(futures):
                yield future.result()
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def ship(client, fmi: int = 2) -> str:
    """Sends the package (with the facts.toml it reads, as its package data) and the FMUs of FMI
    version `fmi` to every worker, present and future; returns the plugin's name, which the
    tasks take to find them."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(remote)
    package = os.path.dirname(os.path.abspath(__file__))
    folder = fmu_folder(fmi)
    fmus = [fmu_path(PLANT, folder=folder), fmu_path(CONTROLLER, folder=folder)]
    payload = remote.Payload(remote.bundle(package, str(facts.FILE), fmus))
    client.register_plugin(payload)
    return payload.name


def on_worker(index: int, task, work, plugin: str, master: str = "fmpy") -> Finished:
    """`work` on a dask worker, with the FMUs its Payload plugin unpacked there (the closed loop
    is built once per worker process and master)."""
    from distributed import get_worker

    worker = get_worker()
    shipped = worker.plugins[plugin]
    if shipped.loop is None:
        shipped.loop = load_pair(tempfile.mkdtemp(dir=shipped.root), shipped.fmu_dir)
    loops = shipped.__dict__.setdefault("masters", {})
    if master not in loops:
        loops[master] = native.of(shipped.loop, master)
    return Finished(index, work(loops[master], task), worker.address)


def _on_cluster(work, tasks, fmi, client, keys, master):
    from distributed import as_completed as completed

    plugin = ship(client, fmi)
    futures = client.map(on_worker, range(len(tasks)), tasks, work=work, plugin=plugin, master=master,
                         pure=False, key=keys)
    index = {future.key: i for i, future in enumerate(futures)}
    for future in completed(futures):
        try:
            done = future.result()
        except Exception as e:  # noqa: BLE001 - the task stays undone, the others go on
            done = Finished(index[future.key], error=f"{future.key}: {type(e).__name__}: {e}")
        finally:
            future.release()
        yield done
