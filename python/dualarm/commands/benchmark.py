"""`python -m dualarm.commands.benchmark`: the study engine's cost, measured side by side in one invocation.

    python -m dualarm.commands.benchmark overhead [--runs 12]        # alone, 1 worker, 2 workers
    python -m dualarm.commands.benchmark growth [--sizes 25,50,100,200]

Each run is the paper's scenario (5 s at h = 1e-4 s, SMC) with its own disturbance seed.
`overhead` runs the same runs one after another in this process, then as a study on a local
cluster of one worker process, then of two, in turn for some rounds: the engine's overhead is a
run's CPU time inside the study against alone, and the one-worker wall time against the serial
one; the speed-up the one-worker wall time against the two-worker one. `growth` times whole studies of several sizes on two workers, cluster start included.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time

import click

from ..studies import engine, study
from ..studies.params import Names
from ..studies.store import Store


def specs(n: int, folder: str):
    path = os.path.join(folder, f"bench{n}.toml")
    with open(path, "w") as f:
        f.write(f'[study]\nname = "bench"\n[[case]]\nname = "SMC"\nlaw = "SMC"\n[seeds]\ncount = {n}\n')
    return study.load(path).runs()


def timed_study(runs, names, folder, client=None):
    """Wall seconds of a study of `runs` (on `client`, else serial) and its records."""
    store = Store(folder)
    payloads = [r.payload(names) for r in runs]
    started = time.perf_counter()
    engine.run(runs, payloads, store, client=client)
    return time.perf_counter() - started, list(store.read().values())


def _per_run(records) -> str:
    wall, cpu, own = (statistics.median(r[k] for r in records) for k in ("seconds", "cpu", "thread_cpu"))
    return f"a run {wall:.3f} s wall, {cpu:.3f} s CPU ({own:.3f} s in its thread; medians)"


def overhead(n: int, rounds: int):
    """Alone, on one worker, on two, `rounds` times in turn (the machine's load drifts)."""
    names = Names.packaged()
    walls = {"alone": [], 1: [], 2: []}
    records = {"alone": [], 1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        runs = specs(n, tmp)
        for r in range(rounds):
            for how in ("alone", 1, 2):
                folder = os.path.join(tmp, f"{how}-{r}")
                if how == "alone":
                    wall, recs = timed_study(runs, names, folder)
                else:
                    with engine.connect(workers=how) as client:
                        client.wait_for_workers(how)
                        wall, recs = timed_study(runs, names, folder, client)
                walls[how].append(wall)
                records[how] += recs
                label = "alone in one process" if how == "alone" else f"on {how} worker(s)"
                print(f"round {r + 1}: {n} runs {label}: {wall:6.2f} s; {_per_run(recs)}", flush=True)
    alone, one, two = (sum(walls[k]) for k in ("alone", 1, 2))
    for key, what in (("cpu", "CPU"), ("thread_cpu", "CPU in its thread")):
        cost = {k: statistics.median(x[key] for x in records[k]) for k in records}
        print(f"a run's {what} inside a study (1 worker) against alone: {100 * (cost[1] / cost['alone'] - 1):+.1f} %")
    print(f"wall, 1 worker against alone (shipping and scheduling included): {100 * (one / alone - 1):+.1f} %")
    print(f"speed-up, 2 workers against 1: {one / two:.2f}x")


def growth(sizes):
    names = Names.packaged()
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            runs = specs(n, tmp)
            started = time.perf_counter()
            with engine.connect(workers=2) as client:
                wall, recs = timed_study(runs, names, os.path.join(tmp, f"g{n}"), client)
            total = time.perf_counter() - started
            print(f"{n:5d} runs on 2 workers: {total:7.2f} s with the cluster's start and stop "
                  f"({wall:.2f} s of runs, {1e3 * total / n:.0f} ms per run); {_per_run(recs)}", flush=True)


@click.group()
def main():
    """The study engine's cost, measured side by side in one invocation."""


@main.command("overhead")
@click.option("--runs", default=12, show_default=True)
@click.option("--rounds", default=2, show_default=True, help="alone, 1 worker, 2 workers, in turn this often")
def overhead_command(runs, rounds):
    """A run alone against inside a study; one worker against two."""
    overhead(runs, rounds)


@main.command("growth")
@click.option("--sizes", default="25,50,100,200", show_default=True, help="study sizes, comma-separated")
def growth_command(sizes):
    """Whole studies of several sizes on two workers."""
    growth([int(n) for n in sizes.split(",")])


if __name__ == "__main__":
    main(prog_name="python -m dualarm.commands.benchmark")
