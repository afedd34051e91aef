"""`python -m dualarm.commands.benchmark`: the study engine's cost, measured side by side in one invocation.

    python -m dualarm.commands.benchmark overhead [--runs 12]        # alone, 1 worker, 2 workers
    python -m dualarm.commands.benchmark growth [--sizes 25,50,100,200]
    python -m dualarm.commands.benchmark native [--rounds 5] [--fmi 2|3]   # a run: host loop, native, fmpy
    python -m dualarm.commands.benchmark study [--runs 1000] [--masters native,fmpy]

Each run is the paper's scenario (5 s at h = 1e-4 s, SMC) with its own disturbance seed.
`overhead` runs the same runs one after another in this process, then as a study on a local
cluster of one worker process, then of two, in turn for some rounds: the engine's overhead is a
run's CPU time inside the study against alone, and the one-worker wall time against the serial
one; the speed-up the one-worker wall time against the two-worker one. `growth` times whole studies of several sizes on two workers, cluster start included.
`native` times, in turn for some rounds, the host's own closed loop of the same scenario (Rust
end to end, `fmu_host::closed_loop`, which records every Real output of both FMUs), the run's plan
alone (`fmu_host::run_plan` called from Python: the native loop without the Python around it), a study's run on the native master and one on the fmpy
master (each `engine.run_payload`: the run and its metrics). `study` runs a real study of that
many runs on the native master on two workers and on one, then on fmpy on two: wall times, runs
per second, the client process's CPU time (what writing the results and the progress cost).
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


def timed_study(runs, names, folder, client=None, master="fmpy"):
    """Wall seconds of a study of `runs` (on `client`, else serial) and its records."""
    store = Store(folder)
    payloads = [r.payload(names) for r in runs]
    started = time.perf_counter()
    engine.run(runs, payloads, store, client=client, master=master)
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


def native_run(rounds: int, fmi: int):
    """The host's closed loop, a native study run and an fmpy study run, `rounds` times in turn."""
    from .. import metrics
    from ..cosim import native
    from ..cosim.master import cleanup, load_pair
    from ..cosim.wiring import Grid, outputs

    names = Names.packaged(fmi)
    with tempfile.TemporaryDirectory() as tmp:
        payload = specs(1, tmp)[0].payload(names)
        loop = load_pair(os.path.join(tmp, "fmus"), fmi=fmi)
        nat = native.NativeLoop(loop)
        steps = round(payload["stop_time"] / payload["step"])
        grid = Grid.of(0.0, payload["stop_time"], payload["step"])
        plan = nat.plan(grid, payload["stop_time"], payload["plant"], payload["controller"],
                        *outputs(metrics.NEEDS_PLANT, metrics.NEEDS_CONTROLLER), True)
        times = {"host": [], "plan": [], "native": [], "fmpy": []}
        try:
            for r in range(rounds):
                times["host"].append(nat.pair.closed_loop("SMC", steps, payload["step"]))
                started = time.perf_counter()
                nat.pair.run(plan)
                times["plan"].append(time.perf_counter() - started)
                for master, m in (("native", nat), ("fmpy", loop)):
                    started = time.perf_counter()
                    record = engine.run_payload(m, payload)
                    times[master].append(time.perf_counter() - started)
                    assert record["row"]["status"] == "ok", record["row"]["status"]
                print(f"round {r + 1}: host loop {times['host'][-1]:.4f} s, the run's plan alone "
                      f"{times['plan'][-1]:.4f} s, native run {times['native'][-1]:.4f} s, "
                      f"fmpy run {times['fmpy'][-1]:.4f} s", flush=True)
        finally:
            cleanup(loop)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"FMI {fmi}, SMC {payload['stop_time']} s at h = {payload['step']} s ({steps} steps), medians of {rounds}: "
          f"host loop {med['host']:.4f} s ({1e9 * med['host'] / steps:.0f} ns/step), the plan alone "
          f"{med['plan']:.4f} s ({1e9 * med['plan'] / steps:.0f} ns/step), native study run "
          f"{med['native']:.4f} s, fmpy study run {med['fmpy']:.4f} s")
    print(f"native study run against the host's loop: {med['native'] / med['host']:.3f}x, against its plan "
          f"alone: {med['native'] / med['plan']:.3f}x; "
          f"fmpy study run against the native one: {med['fmpy'] / med['native']:.1f}x")


def whole_study(n: int, masters):
    """A study of `n` runs on the native master on two workers and on one, then on the other
masters on two."""
    names = Names.packaged()
    walls = {}
    with tempfile.TemporaryDirectory() as tmp:
        runs = specs(n, tmp)
        plan = ([("native", 2), ("native", 1)] if "native" in masters else []) + [(m, 2) for m in masters if m != "native"]
        for master, workers in plan:
            with engine.connect(workers=workers) as client:
                client.wait_for_workers(workers)
                cpu = time.process_time()
                wall, recs = timed_study(runs, names, os.path.join(tmp, f"{master}-{workers}"), client, master)
                cpu = time.process_time() - cpu
            walls[(master, workers)] = wall
            assert len(recs) == n
            print(f"{n} runs, {master} master, {workers} worker(s): {wall:7.2f} s, {n / wall:6.1f} runs/s; the "
                  f"client's CPU {cpu:.2f} s ({100 * cpu / wall:.0f} % of a core); {_per_run(recs)}", flush=True)
    if ("native", 2) in walls and ("fmpy", 2) in walls:
        print(f"2 workers, native against fmpy: {walls[('fmpy', 2)] / walls[('native', 2)]:.1f}x faster")
    if ("native", 1) in walls:
        print(f"native, 2 workers against 1: {walls[('native', 1)] / walls[('native', 2)]:.2f}x")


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


@main.command("native")
@click.option("--rounds", default=5, show_default=True)
@click.option("--fmi", type=click.Choice(["2", "3"]), default="2", show_default=True)
def native_command(rounds, fmi):
    """A run: the host's closed loop, on the native master, on the fmpy master."""
    native_run(rounds, int(fmi))


@main.command("study")
@click.option("--runs", default=1000, show_default=True)
@click.option("--masters", default="native,fmpy", show_default=True)
def study_command(runs, masters):
    """A whole study on the native master on two workers and one, and on fmpy on two."""
    whole_study(runs, masters.split(","))


if __name__ == "__main__":
    main(prog_name="python -m dualarm.commands.benchmark")
