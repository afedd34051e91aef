"""The fmpy master on the paper scenario, beside the same master on FMUs that do no work.

    .venv/bin/python benchmarks/fmpy_loop.py [--fmu-dir DIR] [--idle-dir DIR] [--baseline-dir DIR]

Runs one process on one core. Measures, in one run:

- the paper's SMC run (5 s at h = 1e-4 s, every signal of the paper scenario recorded) through
  python/dualarm/cosim/master.py on our FMUs and on the idle FMUs (built with the `idle` feature:
  every FMI call does its checks and dispatch, fmi2DoStep advances the time but computes
  nothing), each with the master's raw C calls (its default) and with fmpy's wrappers, as whole
  runs (each variant `--repeat` times, the order rotated every round, medians): the real-time
  factors;
- the same runs stepped side by side in turns of `--block` steps (`ClosedLoop.steps`), each turn
  timed: the difference ours - idle is what the FMUs' own work costs, the idle time is the
  master's own. On a shared machine whole runs of the same variant vary by tens of percent,
  more than the difference to measure; turns of a fraction of a millisecond see the same
  machine, so their ratio is steady;
- in the same turns, our plant with the idle controller and the idle plant with our controller:
  what each FMU's own work costs in the loop;
- optionally a baseline build of the FMUs (`--baseline-dir`) in both, checked to compute the
  same as ours (to rounding);
- how the cost grows with the simulated time (1, 2, 5, 10 s) and with the number of closed
  loops stepped side by side in one process (1, 2, 4, 8).

FMUs: `--fmu-dir` (default: `fmi2/` of the FMU root, env DUALARM_FMU_DIR, else target/fmu),
`--idle-dir` (default: `fmi2/` of env DUALARM_IDLE_FMU_DIR, else of `fmu-idle` next to the FMU root). Build them with
`cargo run --release -p packaging` and `cargo run --release -p packaging -- --idle`.
"""

from __future__ import annotations

import argparse
import gc
import os
import shutil
import statistics
import sys
import tempfile
import time

# One core: NumPy's OpenBLAS would otherwise keep worker threads spinning on the other core
# after any BLAS call, competing with the process being measured.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))

from dualarm import facts, paper  # noqa: E402
from dualarm.cosim.master import ClosedLoop, drain, load_pair  # noqa: E402

SCENARIO = next(r for r in paper.RUNS if r.name == "SMC")


def machine() -> str:
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), model)
    except OSError:
        pass
    return f"{os.cpu_count()} CPUs ({model}), Python {sys.version.split()[0]}"


def load(directory: str, scratch: str, label: str) -> ClosedLoop:
    try:
        return load_pair(os.path.join(scratch, label), directory)
    except FileNotFoundError as e:
        sys.exit(f"{e} ({label} FMUs: see the module docstring for how to build them)")


def timed(fn):
    """Wall time, CPU time of this process (not counting the time other processes take the core,
    so steadier on a shared machine) and the result of `fn()`."""
    gc.collect()
    t0, c0 = time.perf_counter(), time.process_time()
    result = fn()
    return (time.perf_counter() - t0, time.process_time() - c0), result


def scenario_args(stop_time: float, calls: str) -> dict:
    return dict(
        stop_time=stop_time,
        step=paper.STEP,
        plant_parameters=dict(SCENARIO.plant),
        controller_parameters=SCENARIO.controller_parameters(),
        record_plant=paper.PLANT_RECORD,
        record_controller=paper.CONTROLLER_RECORD,
        calls=calls,
    )


def scenario(loop: ClosedLoop, stop_time: float, calls: str):
    return loop.run(**scenario_args(stop_time, calls))


def interleaved(variants: dict, repeat: int):
    """Each variant `repeat` times, rotating the order every round: the median wall and CPU
    times, every wall time, and the last result of each."""
    names = list(variants)
    times = {n: [] for n in names}
    results = {}
    for r in range(repeat):
        for n in names[r % len(names):] + names[: r % len(names)]:
            t, results[n] = timed(variants[n])
            times[n].append(t)
    wall = {n: statistics.median(w for w, _ in ts) for n, ts in times.items()}
    cpu = {n: statistics.median(c for _, c in ts) for n, ts in times.items()}
    every = {n: [w for w, _ in ts] for n, ts in times.items()}
    return wall, cpu, every, results


def paired(loops: dict, stop_time: float, calls: str, block: int):
    """The paper scenario on every loop of `loops` at once, in turns of `block` steps (the order
    rotated every turn), each turn timed: the stepping time of each loop (initialization not
    included) and its Result. Turns of a fraction of a millisecond put every loop through the
    same moments of the machine, so the difference of two loops' times is steady even where
    whole runs vary by tens of percent."""
    names = list(loops)
    steppers = {n: loops[n].steps(**scenario_args(stop_time, calls), block=block) for n in names}
    for n in names:
        next(steppers[n])  # both FMUs initialized
    spent = dict.fromkeys(names, 0.0)
    results = {}
    clock = time.perf_counter
    gc.collect()
    turn = 0
    while len(results) < len(names):
        for n in names[turn % len(names):] + names[: turn % len(names)]:
            if n in results:
                continue
            t0 = clock()
            try:
                next(steppers[n])
            except StopIteration as done:
                results[n] = done.value
            spent[n] += clock() - t0
        turn += 1
    return spent, results


# Steps of each loop per turn in the side-by-side runs: few enough that the loops advance
# together, enough that resuming master.py's loop costs nothing next to the steps.
TURN = 10


def side_by_side(loop: ClosedLoop, n_loops: int, stop_time: float):
    """`n_loops` closed loops in one process advancing together, `TURN` steps of each in turn
    (master.py's loop, resumed every `TURN` steps). Returns the stepping time and each loop's
    Result."""
    steppers = [loop.steps(**scenario_args(stop_time, "raw"), block=TURN) for _ in range(n_loops)]
    for st in steppers:
        next(st)
    n_steps = round(stop_time / paper.STEP)
    gc.collect()
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(0, n_steps, TURN):
        for st in steppers:
            next(st)
    seconds = (time.perf_counter() - t0, time.process_time() - c0)
    return seconds, [drain(st) for st in steppers]


def largest_difference(a, b) -> float:
    """The largest difference between two recordings, relative to each signal's range."""
    worst = 0.0
    for name, v in a.values.items():
        span = float(np.ptp(v)) or 1.0
        worst = max(worst, float(np.max(np.abs(v - b[name]))) / span)
    return worst


def moved(result) -> bool:
    """Whether the plant's first joint moved during the run."""
    theta = result["theta[1]"]
    return bool(np.any(theta != theta[0]))


def us_per_step(seconds: float, stop_time: float) -> float:
    return seconds / round(stop_time / paper.STEP) * 1e6


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=str(facts.fmu_dir(2)), help="our FMUs (default: %(default)s)")
    ap.add_argument("--idle-dir", default=None, help="the idle FMUs (default: fmu-idle next to --fmu-dir)")
    ap.add_argument("--baseline-dir", default=os.environ.get("DUALARM_BASELINE_FMU_DIR"),
                    help="another build of the FMUs to compare with (env DUALARM_BASELINE_FMU_DIR)")
    ap.add_argument("--repeat", type=int, default=7, help="runs of each variant (default: %(default)s)")
    ap.add_argument("--block", type=int, default=100,
                    help="steps per turn in the paired runs (default: %(default)s)")
    ap.add_argument("--scaling-repeat", type=int, default=5, help="runs per scaling point (default: %(default)s)")
    ap.add_argument("--loops-time", type=float, default=2.0,
                    help="simulated time of the side-by-side runs, s (default: %(default)s)")
    ap.add_argument("--calls", choices=("raw", "fmpy", "both"), default="both",
                    help="master calls to measure (default: %(default)s)")
    ap.add_argument("--skip-scaling", action="store_true", help="only the ours/idle comparison")
    args = ap.parse_args(argv)
    idle_dir = args.idle_dir or str(facts.fmu_idle_dir(2))

    print(f"machine: {machine()}; load average {os.getloadavg()[0]:.2f} at the start")
    scratch = tempfile.mkdtemp(prefix="dualarm-bench-")
    try:
        ours = load(args.fmu_dir, scratch, "ours")
        idle = load(idle_dir, scratch, "idle")
        baseline = load(args.baseline_dir, scratch, "baseline") if args.baseline_dir else None
        T = paper.STOP_TIME
        steps = round(T / paper.STEP)
        builds = {"ours": ours, "idle": idle} | ({"baseline": baseline} if baseline else {})

        # Whole runs, as a user runs master.py: the real-time factors.
        kinds = ("raw", "fmpy") if args.calls == "both" else (args.calls,)
        variants = {f"{who}/{calls}": (lambda lp=lp, c=calls: scenario(lp, T, c))
                    for calls in kinds for who, lp in builds.items()}
        print(f"\npaper scenario ({SCENARIO.name}, {T} s, h = {paper.STEP} s, {steps} steps), whole runs, "
              f"{args.repeat} interleaved runs each, medians (CPU: this process's CPU time):")
        wall, cpu, every, results = interleaved(variants, args.repeat)
        print(f"  {'FMUs/master calls':18s} {'wall/run':>9s} {'us/step':>8s} {'real-time':>10s} "
              f"{'CPU/run':>8s} {'us/step':>8s}   every run, wall (s)")
        for n in variants:
            print(f"  {n:18s} {wall[n]:8.3f}s {us_per_step(wall[n], T):8.2f} {T / wall[n]:9.1f}x "
                  f"{cpu[n]:7.3f}s {us_per_step(cpu[n], T):8.2f}   " + " ".join(f"{x:.3f}" for x in every[n]))
        for who in builds if len(kinds) == 2 else ():
            r, f = wall[f"{who}/raw"], wall[f"{who}/fmpy"]
            print(f"  raw C calls instead of fmpy's wrappers, {who:8s}: {us_per_step(f, T):6.2f} -> "
                  f"{us_per_step(r, T):6.2f} us per step ({f / r:.2f}x)")

        # The same runs stepped in turns, side by side: the FMUs' share, and each FMU's part of it
        # (one of ours beside the other's idle build; the libraries are the ones the other lanes
        # load).
        lanes = builds | {"plant only": ClosedLoop(ours.plant, idle.controller),
                          "controller only": ClosedLoop(idle.plant, ours.controller)}
        print(f"\nthe same scenario on {', '.join(lanes)} at once, in turns of {args.block} steps "
              f"({args.repeat} runs after one dropped; us per step of stepping, initialization not included;"
              f" plant only: our plant with the idle controller, controller only: the other way round):")
        share = {}
        for calls in kinds:
            per_run = []
            # The first paired run of a process is off by several percent either way (the
            # lanes warming up at different moments): it is run and dropped.
            paired(lanes, T, calls, args.block)
            for _ in range(args.repeat):
                spent, paired_results = paired(lanes, T, calls, args.block)
                per_run.append(spent)
                results |= {f"{who}/{calls}/paired": r for who, r in paired_results.items()}
            med = {who: statistics.median(r[who] for r in per_run) for who in lanes}
            added = [(r["ours"] - r["idle"]) / r["idle"] for r in per_run]
            share[calls] = statistics.median(added)
            own = {fmu: statistics.median(r[f"{fmu} only"] - r["idle"] for r in per_run)
                   for fmu in ("plant", "controller")}
            print(f"  master calls {calls}: " + ", ".join(f"{who} {us_per_step(med[who], T):.2f}" for who in lanes)
                  + f"; ours - idle = {us_per_step(med['ours'] - med['idle'], T):.2f} us per step")
            print(f"    our FMUs add {100 * share[calls]:.1f} % to the master's own cost (median; runs "
                  f"{', '.join(f'{100 * a:.1f}' for a in added)} %); share of the loop "
                  f"(ours - idle) / ours = {100 * share[calls] / (1 + share[calls]):.1f} %")
            print(f"    each FMU's own work (its lane - idle, median): plant {us_per_step(own['plant'], T):.2f}, "
                  f"controller {us_per_step(own['controller'], T):.2f}, together "
                  f"{us_per_step(own['plant'] + own['controller'], T):.2f} us per step")
            if baseline:
                faster = [r["baseline"] / r["ours"] for r in per_run]
                print(f"    this build against the baseline: {statistics.median(faster):.3f}x as fast "
                      f"(runs {', '.join(f'{x:.3f}' for x in faster)})")
        for calls in kinds:
            o = wall[f"ours/{calls}"]
            print(f"  targets, master calls {calls:4s}: FMUs add < 10 % to the master's cost: "
                  f"{100 * share[calls]:.1f} % ({'met' if share[calls] < 0.1 else 'NOT met'}); "
                  f">= 10x real time on one core: {T / o:.1f}x ({'met' if T / o >= 10 else 'NOT met'})")

        # The idle FMUs must not move and ours must; both call paths and every way of stepping
        # must agree bit for bit; a baseline build must compute the same (to rounding).
        first = f"ours/{kinds[0]}"
        assert moved(results[first]) and not moved(results[f"idle/{kinds[0]}"]), "idle and our FMUs mixed up"
        assert moved(results[f"plant only/{kinds[0]}/paired"]), "the plant-only lane's plant stands still"
        assert not moved(results[f"controller only/{kinds[0]}/paired"]), "the controller-only lane's plant moves"
        same = [n for n in results if n.startswith("ours/")]
        for n in same:
            r = results[n]
            for name, v in results[first].values.items():
                assert np.array_equal(v, r[name]), f"{n} differs from {first} in {name}"
        print(f"  checked: the idle FMUs stand still, ours move (our plant also beside the idle controller); "
              f"{', '.join(same)} give identical results")
        if baseline:
            worst = max(largest_difference(results[first], results[n])
                        for n in results if n.startswith("baseline/"))
            print(f"  baseline against ours: largest difference {worst:.1e} of a signal's range")
            assert worst < 1e-6, "the baseline build computes something else"

        if args.skip_scaling:
            return 0

        print(f"\ncost against the simulated time (raw calls, median of {args.scaling_repeat} interleaved runs; "
              "marginal = extra wall time per extra step since the previous row):")
        spans = (1.0, 2.0, 5.0, 10.0)
        span_variants = {(who, T_): (lambda lp=lp, T_=T_: scenario(lp, T_, "raw"))
                         for who, lp in (("ours", ours), ("idle", idle)) for T_ in spans}
        span_wall, span_cpu, _, _ = interleaved(span_variants, args.scaling_repeat)
        print(f"  {'FMUs':5s} {'simulated':>9s} {'steps':>7s} {'wall':>8s} {'us/step':>8s} {'marginal':>9s} "
              f"{'real-time':>10s} {'CPU us/step':>12s} {'marginal':>9s}")
        for who in ("ours", "idle"):
            prev = None
            for T_ in spans:
                m, c = span_wall[who, T_], span_cpu[who, T_]
                n = round(T_ / paper.STEP)
                mw = "" if prev is None else f"{(m - prev[0]) / (n - prev[2]) * 1e6:8.2f}"
                mc = "" if prev is None else f"{(c - prev[1]) / (n - prev[2]) * 1e6:8.2f}"
                print(f"  {who:5s} {T_:8.0f}s {n:7d} {m:7.3f}s {m / n * 1e6:8.2f} {mw:>9s} {T_ / m:9.1f}x "
                      f"{c / n * 1e6:12.2f} {mc:>9s}")
                prev = (m, c, n)

        print(f"\ncost against closed loops stepped side by side in one process ({args.loops_time} s each, "
              f"{TURN} steps of each in turn, median of {args.scaling_repeat}):")
        counts = (1, 2, 4, 8)
        lt = args.loops_time
        walls = {n: [] for n in counts}
        finals = {}
        for r in range(args.scaling_repeat):
            for n in counts[r % len(counts):] + counts[: r % len(counts)]:
                gc.collect()
                seconds, finals[n] = side_by_side(ours, n, lt)
                walls[n].append(seconds)
        med_w = {n: statistics.median(w for w, _ in walls[n]) for n in counts}
        med_c = {n: statistics.median(c for _, c in walls[n]) for n in counts}
        per_1, cpu_1 = us_per_step(med_w[1], lt), us_per_step(med_c[1], lt)
        print(f"  {'loops':>6s} {'wall':>9s} {'us/step':>9s} {'us/step/loop':>13s} {'ratio to 1 loop':>16s} "
              f"{'CPU us/step/loop':>17s} {'ratio':>6s}")
        for n in counts:
            per_loop, cpu_loop = us_per_step(med_w[n], lt) / n, us_per_step(med_c[n], lt) / n
            print(f"  {n:6d} {med_w[n]:8.3f}s {us_per_step(med_w[n], lt):9.2f} {per_loop:13.2f} "
                  f"{per_loop / per_1:16.3f} {cpu_loop:17.2f} {cpu_loop / cpu_1:6.3f}")
        # Side by side, every loop must record what a loop alone records.
        alone = finals[1][0]
        assert all(np.array_equal(r[name], alone[name]) for n in counts for r in finals[n]
                   for name in alone.values), "loops differ"
        print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
