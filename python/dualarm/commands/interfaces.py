"""`python -m dualarm.commands.interfaces`: the paper's job as Model Exchange against Co-Simulation, side by side in one invocation.

    python -m dualarm.commands.interfaces [--stop-time 5] [--jobs 2] [--fmi 2|3] [--solver cvode] [--rtol 1e-10]
                                          [--runs PID,SMC] [--cs-h-max 1e-5] [--jacobian fd|exact|both]

Each of the paper's runs is made twice in the same process, through the CS master and through
the ME master (``cosim.model_exchange``), and compared at every sample: the largest joint-angle
difference, and each cell of Tables 1-2 (ISE of e and u per joint) as a relative difference.
Printed per run with both wall times and the ME solver's counts; then the largest of each over
the job. The targets of issue 21: every cell within 1 %, the PID and SMC angles within 1e-6 rad.
``--cs-h-max`` shortens the CS plant's internal RK4 step (``solver.h_max``, the exchange step stays
``--step``): the reference for SMC-sign, whose CS run at the paper's step is not converged.
"""

from __future__ import annotations

import time
from dataclasses import replace

import click
import numpy as np

from .. import metrics, paper, runner
from ..cosim import model_exchange, solvers
from ..cosim.wiring import JOINTS

THETA = [f"theta[{j}]" for j in JOINTS]
BOTH = "both"  # --jacobian: each ME run with either Jacobian


def compare(loop, task) -> dict:
    """One of the paper's runs through both masters: timings, differences, the ME solver's counts."""
    run, stop_time, step, solver, cs_h_max = task
    started = time.perf_counter()
    cs_run = run if cs_h_max is None else replace(run, plant=run.plant + (("solver.h_max", cs_h_max),))
    cs = paper.simulate(loop, cs_run, stop_time, step)
    cs_seconds = time.perf_counter() - started
    both = solver.get("jacobian") == BOTH
    me_loop = model_exchange.load(loop, "me", **(solver | {"jacobian": "fd"} if both else solver))
    started = time.perf_counter()
    me = paper.simulate(me_loop, run, stop_time, step)
    me_seconds = time.perf_counter() - started
    a, b = metrics.measure(me), metrics.measure(cs)
    cells = {key: [abs(x / y - 1) if y else abs(x) for x, y in zip(getattr(a, key), getattr(b, key))]
             for key in ("ise_e", "ise_u")}
    result = {"run": run.name, "cs_seconds": cs_seconds, "me_seconds": me_seconds,
              "theta": [float(np.max(np.abs(me[n] - cs[n]))) for n in THETA], "cells": cells,
              "stats": me_loop.stats}
    if both:  # the same ME run again, CVODE's Newton Jacobian from the plant's directional derivatives
        exact_loop = model_exchange.load(loop, "me", **(solver | {"jacobian": "exact"}))
        started = time.perf_counter()
        exact = paper.simulate(exact_loop, run, stop_time, step)
        result["exact_seconds"] = time.perf_counter() - started
        result["exact_theta"] = max(float(np.max(np.abs(exact[n] - me[n]))) for n in THETA)
        result["exact_stats"] = exact_loop.stats
    return result


def main(stop_time: float, step: float, jobs: int, fmi: int, solver: dict, names=None,
         cs_h_max: float | None = None) -> int:
    """`names`: the runs to make (default: all eight); `cs_h_max`: the CS plant's solver.h_max."""
    runner.check(fmi)
    chosen = [r for r in paper.RUNS if not names or r.name in names]
    tasks = [(run, stop_time, step, solver, cs_h_max) for run in chosen]
    what = solver["solver"] + (f" rtol {solver['rtol']:g}, {solver.get('jacobian', solvers.JACOBIAN)} Jacobian"
                               if solver["solver"] == "cvode" else f" step {solver['solver_step']:g} s")
    print(f"{len(tasks)} runs of {stop_time} s at h = {step} s, FMI {fmi}, each as CS and as ME ({what}), "
          f"{jobs} process(es)" + ("" if cs_h_max is None else f", CS plant's solver.h_max {cs_h_max:g} s"),
          flush=True)
    print(f"{'run':10s} {'CS s':>7s} {'ME s':>8s} {'ME/CS':>6s} {'max|dtheta| rad':>16s} "
          f"{'ISE(e) cell':>12s} {'ISE(u) cell':>12s} {'steps':>8s} {'f evals':>9s} {'J evals':>8s} {'state ev':>8s}")
    rows, started = [], time.perf_counter()
    for finished in runner.run(compare, tasks, fmi=fmi, jobs=jobs):
        r = finished.value
        rows.append(r)
        s = r["stats"]
        print(f"{r['run']:10s} {r['cs_seconds']:7.2f} {r['me_seconds']:8.2f} {r['me_seconds'] / r['cs_seconds']:6.1f} "
              f"{max(r['theta']):16.3e} {100 * max(r['cells']['ise_e']):11.5f}% {100 * max(r['cells']['ise_u']):11.5f}% "
              f"{s['steps']:8d} {s['evaluations']:9d} {s['jacobians']:8d} {s['state events']:8d}", flush=True)
        if "exact_seconds" in r:
            e = r["exact_stats"]
            print(f"{'  exact J':10s} {'':7s} {r['exact_seconds']:8.2f} {r['exact_seconds'] / r['cs_seconds']:6.1f} "
                  f"{r['exact_theta']:16.3e} {'(from fd)':>12s} {'':12s} {e['steps']:8d} {e['evaluations']:9d} "
                  f"{e['jacobians']:8d} {e['state events']:8d}", flush=True)
    angles = [max(r["theta"]) for r in rows if r["run"] in ("PID", "SMC")]
    cells = [max(max(r["cells"][k]) for k in r["cells"]) for r in rows if r["run"] in paper.TABLE_RUNS]
    if angles:
        print(f"\nlargest joint-angle difference, PID and SMC: {max(angles):.3e} rad (target 1e-6)")
    if cells:
        print(f"largest difference of a cell of Tables 1-2: {100 * max(cells):.5f} % (target 1 %)")
    cs_total = sum(r["cs_seconds"] for r in rows)
    me_total = sum(r["me_seconds"] for r in rows)
    print(f"run time summed over the runs: CS {cs_total:.1f} s, ME {me_total:.1f} s ({me_total / cs_total:.1f}x); "
          f"wall {time.perf_counter() - started:.1f} s")
    if rows and "exact_seconds" in rows[0]:
        exact_total = sum(r["exact_seconds"] for r in rows)
        print(f"ME with the plant's exact Jacobian against CVODE's finite differences: {exact_total:.1f} s against "
              f"{me_total:.1f} s ({exact_total / me_total:.2f}x); largest joint-angle difference between the two "
              f"{max(r['exact_theta'] for r in rows):.3e} rad")
    return 0


@click.command()
@click.option("--stop-time", type=float, default=paper.STOP_TIME, show_default=True)
@click.option("--step", type=float, default=paper.STEP, show_default=True)
@click.option("--jobs", type=int, default=2, show_default=True, help="processes (0: in this process)")
@click.option("--fmi", type=click.Choice(["2", "3"]), default="2", show_default=True)
@click.option("--solver", type=click.Choice(["cvode", "rk4", "euler"]), default="cvode", show_default=True)
@click.option("--rtol", type=float, default=1e-10, show_default=True)
@click.option("--solver-step", type=float, default=1e-4, show_default=True)
@click.option("--jacobian", type=click.Choice([*solvers.JACOBIANS, BOTH]), default=solvers.JACOBIAN, show_default=True,
              help="CVODE's Newton Jacobian; both: each ME run with fd, then again with exact, side by side")
@click.option("--runs", default="", help="the runs to make, comma-separated (default: all eight)")
@click.option("--cs-h-max", type=float, default=None,
              help="the CS plant's internal RK4 step, solver.h_max (default: the plant's, the step)")
def cli(stop_time, step, jobs, fmi, solver, rtol, solver_step, jacobian, runs, cs_h_max):
    """The paper's job as ME against CS: timings and differences, side by side."""
    raise SystemExit(main(stop_time, step, jobs, int(fmi),
                          {"solver": solver, "rtol": rtol, "solver_step": solver_step, "jacobian": jacobian},
                          [n for n in runs.split(",") if n], cs_h_max))


if __name__ == "__main__":
    cli(prog_name="python -m dualarm.commands.interfaces")
