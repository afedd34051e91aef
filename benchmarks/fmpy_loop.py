"""The fmpy master on the paper scenario, beside the same master on FMUs that do no work.

    .venv/bin/python benchmarks/fmpy_loop.py [--fmu-dir DIR] [--idle-dir DIR] [--baseline-dir DIR]

Runs one process on one core. Measures, interleaved in one run (each variant `--repeat` times,
the order rotated every round, the median reported):

- the paper's SMC run (5 s at h = 1e-4 s, every signal of the paper scenario recorded) through
  python/dualarm/master.py on our FMUs and on the idle FMUs (built with the `idle` feature:
  every FMI call does its checks and dispatch, fmi2DoStep advances the time but computes
  nothing), each with the master's raw C calls (its default) and with fmpy's wrappers; the
  difference ours - idle is what the FMUs' own work costs, the idle time is the master's own;
- optionally a baseline build of the FMUs (`--baseline-dir`), also checked to give bit for bit
  the same results as ours;
- how the cost grows with the simulated time (1, 2, 5, 10 s) and with the number of closed
  loops stepped side by side in one process (1, 2, 4, 8).

FMUs: `--fmu-dir` (default: env DUALARM_FMU_DIR, else target/fmu), `--idle-dir` (default: env
DUALARM_IDLE_FMU_DIR, else `fmu-idle` next to the FMU folder). Build them with
`cargo run --release -p packaging` and `cargo run --release -p packaging -- --idle`.
"""

from __future__ import annotations

import argparse
import ctypes
import gc
import os
import shutil
import statistics
import sys
import tempfile
import time
from contextlib import ExitStack

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))

from dualarm import paper  # noqa: E402
from dualarm.master import (  # noqa: E402
    CONTROLLER,
    MEASUREMENTS,
    PLANT,
    TORQUES,
    ClosedLoop,
    Instance,
    Unpacked,
    failed,
    fmu_dir,
    raw_functions,
)
from fmpy.fmi2 import fmi2True  # noqa: E402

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
    pair = []
    for name in (PLANT, CONTROLLER):
        path = os.path.join(directory, f"{name}.fmu")
        if not os.path.isfile(path):
            sys.exit(f"{path} not found ({label} FMUs): see the module docstring for how to build them")
        pair.append(Unpacked(path, os.path.join(scratch, label, name)))
    return ClosedLoop(*pair)


def timed(fn):
    """Wall time, CPU time of this process (not counting the time other processes take the core,
    so steadier on a shared machine) and the result of `fn()`."""
    gc.collect()
    t0, c0 = time.perf_counter(), time.process_time()
    result = fn()
    return (time.perf_counter() - t0, time.process_time() - c0), result


def scenario(loop: ClosedLoop, stop_time: float, calls: str):
    return loop.run(
        stop_time=stop_time,
        step=paper.STEP,
        plant_parameters=dict(SCENARIO.plant),
        controller_parameters=SCENARIO.controller_parameters(),
        record_plant=paper.PLANT_RECORD,
        record_controller=paper.CONTROLLER_RECORD,
        calls=calls,
    )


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


def side_by_side(loop: ClosedLoop, n_loops: int, stop_time: float, step: float = paper.STEP):
    """`n_loops` closed loops in one process, all stepped at each communication point, each with
    the calls and the recording of master.py's raw loop. Returns the stepping time and each
    loop's last recorded plant row."""
    P, C = loop.plant, loop.controller
    p_names = MEASUREMENTS + [n for n in paper.PLANT_RECORD if n not in MEASUREMENTS]
    c_names = TORQUES + [n for n in paper.CONTROLLER_RECORD if n not in TORQUES]
    ptr, size = ctypes.c_void_p, ctypes.c_size_t

    def vrs(u, names):
        return (ctypes.c_uint * len(names))(*[u.vr(n) for n in names])

    p_out_vr, c_in_vr, c_out_vr = vrs(P, p_names), vrs(C, MEASUREMENTS), vrs(C, c_names)
    p_u_vr, c_grasp_vr, p_grasp_vr = vrs(P, TORQUES), vrs(C, ["grasp"]), vrs(P, ["grasp"])
    n_p, n_c, n_m, n_u = size(len(p_names)), size(len(c_names)), size(len(MEASUREMENTS)), size(len(TORQUES))
    one, h, yes, t = size(1), ctypes.c_double(step), ctypes.c_int(fmi2True), ctypes.c_double(0.0)
    n_steps = int(round(stop_time / step))
    W = 1
    with ExitStack() as stack:
        lanes = []
        for i in range(n_loops):
            plant, ctrl = Instance(P, f"plant{i}"), Instance(C, f"controller{i}")
            stack.callback(plant.close)
            stack.callback(ctrl.close)
            for inst, params in ((plant, dict(SCENARIO.plant)), (ctrl, SCENARIO.controller_parameters())):
                inst.slave.setupExperiment(startTime=0.0, stopTime=stop_time)
                inst.slave.enterInitializationMode()
                if params:
                    inst.set(params)
            rec_p, rec_c = np.empty((n_steps + 1, len(p_names))), np.empty((n_steps + 1, len(c_names)))
            grasp = (ctypes.c_int * 1)()
            ps, cs = plant.slave, ctrl.slave
            p_setr, p_getr, p_setb, _, p_step = raw_functions(ps)
            c_setr, c_getr, _, c_getb, c_step = raw_functions(cs)
            pc, cc = ptr(ps.component), ptr(cs.component)
            rp, sp, rc, sc = rec_p.ctypes.data, rec_p.strides[0], rec_c.ctypes.data, rec_c.strides[0]
            u, y = ptr(rc), ptr(rp)
            ps.exitInitializationMode()
            plant.initialized = True
            if (s := p_getr(pc, p_out_vr, n_p, y)) > W or (s := c_setr(cc, c_in_vr, n_m, y)) > W:
                raise failed("initial exchange", s, f"loop {i}")
            cs.exitInitializationMode()
            ctrl.initialized = True
            if (s := c_getr(cc, c_out_vr, n_c, u)) > W or (s := c_getb(cc, c_grasp_vr, one, grasp)) > W:
                raise failed("initial exchange", s, f"loop {i}")
            lanes.append((p_setr, p_getr, p_setb, p_step, c_setr, c_getr, c_getb, c_step,
                          pc, cc, u, y, rp, sp, rc, sc, grasp, rec_p, rec_c))
        t0, c0 = time.perf_counter(), time.process_time()
        for k in range(n_steps):
            t.value = k * step
            for (p_setr, p_getr, p_setb, p_step, c_setr, c_getr, c_getb, c_step,
                 pc, cc, u, y, rp, sp, rc, sc, grasp, _, _) in lanes:
                y.value = rp + (k + 1) * sp
                if (s := p_setr(pc, p_u_vr, n_u, u)) > W:
                    raise failed("fmi2SetReal", s, "plant")
                if (s := p_setb(pc, p_grasp_vr, one, grasp)) > W:
                    raise failed("fmi2SetBoolean", s, "plant")
                if (s := p_step(pc, t, h, yes)) > W:
                    raise failed("fmi2DoStep", s, "plant")
                if (s := p_getr(pc, p_out_vr, n_p, y)) > W:
                    raise failed("fmi2GetReal", s, "plant")
                if (s := c_setr(cc, c_in_vr, n_m, y)) > W:
                    raise failed("fmi2SetReal", s, "controller")
                if (s := c_step(cc, t, h, yes)) > W:
                    raise failed("fmi2DoStep", s, "controller")
                u.value = rc + (k + 1) * sc
                if (s := c_getr(cc, c_out_vr, n_c, u)) > W:
                    raise failed("fmi2GetReal", s, "controller")
                if (s := c_getb(cc, c_grasp_vr, one, grasp)) > W:
                    raise failed("fmi2GetBoolean", s, "controller")
        seconds = (time.perf_counter() - t0, time.process_time() - c0)
        finals = [lane[17][-1].copy() for lane in lanes]
    return seconds, finals


def moved(result) -> bool:
    """Whether the plant's first joint moved during the run."""
    theta = result["theta[1]"]
    return bool(np.any(theta != theta[0]))


def us_per_step(seconds: float, stop_time: float) -> float:
    return seconds / round(stop_time / paper.STEP) * 1e6


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=fmu_dir(), help="our FMUs (default: %(default)s)")
    ap.add_argument("--idle-dir", default=None, help="the idle FMUs (default: fmu-idle next to --fmu-dir)")
    ap.add_argument("--baseline-dir", default=os.environ.get("DUALARM_BASELINE_FMU_DIR"),
                    help="another build of the FMUs to compare with (env DUALARM_BASELINE_FMU_DIR)")
    ap.add_argument("--repeat", type=int, default=7, help="runs of each variant (default: %(default)s)")
    ap.add_argument("--scaling-repeat", type=int, default=5, help="runs per scaling point (default: %(default)s)")
    ap.add_argument("--loops-time", type=float, default=1.0,
                    help="simulated time of the side-by-side runs, s (default: %(default)s)")
    ap.add_argument("--skip-scaling", action="store_true", help="only the ours/idle comparison")
    args = ap.parse_args(argv)
    idle_dir = args.idle_dir or os.environ.get("DUALARM_IDLE_FMU_DIR") or os.path.join(
        os.path.dirname(os.path.abspath(args.fmu_dir)), "fmu-idle")

    print(f"machine: {machine()}; load average {os.getloadavg()[0]:.2f} at the start")
    scratch = tempfile.mkdtemp(prefix="dualarm-bench-")
    try:
        ours = load(args.fmu_dir, scratch, "ours")
        idle = load(idle_dir, scratch, "idle")
        baseline = load(args.baseline_dir, scratch, "baseline") if args.baseline_dir else None
        T = paper.STOP_TIME
        steps = round(T / paper.STEP)

        variants = {}
        for calls in ("raw", "fmpy"):
            variants[f"ours/{calls}"] = lambda c=calls: scenario(ours, T, c)
            variants[f"idle/{calls}"] = lambda c=calls: scenario(idle, T, c)
            if baseline:
                variants[f"baseline/{calls}"] = lambda c=calls: scenario(baseline, T, c)
        print(f"\npaper scenario ({SCENARIO.name}, {T} s, h = {paper.STEP} s, {steps} steps), "
              f"{args.repeat} interleaved runs each, medians (CPU: this process's CPU time):")
        wall, cpu, every, results = interleaved(variants, args.repeat)
        print(f"  {'FMUs/master calls':18s} {'wall/run':>9s} {'us/step':>8s} {'real-time':>10s} "
              f"{'CPU/run':>8s} {'us/step':>8s}   every run, wall (s)")
        for n in variants:
            print(f"  {n:18s} {wall[n]:8.3f}s {us_per_step(wall[n], T):8.2f} {T / wall[n]:9.1f}x "
                  f"{cpu[n]:7.3f}s {us_per_step(cpu[n], T):8.2f}   " + " ".join(f"{x:.3f}" for x in every[n]))
        for calls in ("raw", "fmpy"):
            for label, m in (("wall", wall), ("CPU", cpu)):
                o, i = m[f"ours/{calls}"], m[f"idle/{calls}"]
                print(f"  master calls {calls:4s}, {label:4s}: our FMUs' share of the loop (ours - idle) / ours = "
                      f"{100 * (o - i) / o:5.1f} %; they add {100 * (o - i) / i:5.1f} % to the master's own cost "
                      f"({us_per_step(o - i, T):.2f} of {us_per_step(o, T):.2f} us per step)")
        for calls in ("raw", "fmpy"):
            o, i = wall[f"ours/{calls}"], wall[f"idle/{calls}"]
            print(f"  targets, master calls {calls:4s}: FMUs add < 10 % to the master's cost: {100 * (o - i) / i:.1f} % "
                  f"({'met' if o - i < 0.1 * i else 'NOT met'}); >= 10x real time on one core: {T / o:.1f}x "
                  f"({'met' if T / o >= 10 else 'NOT met'})")
        for who in ("ours", "idle") + (("baseline",) if baseline else ()):
            r, f = wall[f"{who}/raw"], wall[f"{who}/fmpy"]
            rc, fc = cpu[f"{who}/raw"], cpu[f"{who}/fmpy"]
            print(f"  raw C calls instead of fmpy's wrappers, {who:8s}: {us_per_step(f, T):6.2f} -> "
                  f"{us_per_step(r, T):6.2f} us per step ({f / r:.2f}x; CPU {fc / rc:.2f}x)")
        if baseline:
            for calls in ("raw", "fmpy"):
                o, b = wall[f"ours/{calls}"], wall[f"baseline/{calls}"]
                oc, bc = cpu[f"ours/{calls}"], cpu[f"baseline/{calls}"]
                print(f"  this build against the baseline build, {calls:4s} calls: {us_per_step(b, T):.2f} -> "
                      f"{us_per_step(o, T):.2f} us per step ({b / o:.2f}x; CPU {us_per_step(bc, T):.2f} -> "
                      f"{us_per_step(oc, T):.2f}, {bc / oc:.2f}x)")

        # The idle FMUs must not move and ours must; every build and both call paths must agree.
        assert moved(results["ours/raw"]) and not moved(results["idle/raw"]), "idle and our FMUs mixed up"
        same = [n for n in results if n.startswith("ours/") or n.startswith("baseline/")]
        for n in same:
            r = results[n]
            for name, v in results["ours/raw"].values.items():
                assert np.array_equal(v, r[name]), f"{n} differs from ours/raw in {name}"
        print(f"  checked: the idle FMUs stand still, ours move; {', '.join(same)} give identical results")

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
              f"median of {args.scaling_repeat}):")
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
        # Side by side, every loop must give what a loop alone gives.
        assert all(np.array_equal(f, finals[1][0]) for n in counts for f in finals[n]), "loops differ"
        print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
