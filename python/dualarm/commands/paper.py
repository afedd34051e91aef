"""`dualarm paper [--out DIR] [--jobs N] [--fmi 2|3] [--interface cs|me]` (the default command): the paper's scenario through fmpy.

Runs PID, SMC and SMC-sign at the paper's gains and PID and SMC at +/-20 % (Kp and Gamma),
5 s at h = 1e-4 s, one process per core (``runner``); prints Tables 1-2 beside the paper's
values, the largest joint errors and the residual squeeze force; writes a CSV per run and the
figures to DIR. The FMUs are the FMI 2.0 pair or (`--fmi 3`) the FMI 3.0 one, run as
Co-Simulation (the default) or (`--interface me`) as Model Exchange, the plant integrated by the
master's solver (``cosim.model_exchange``).
"""

from __future__ import annotations

import os
import time

from .. import metrics, paper, runner
from ..cosim import model_exchange
from ..paper import figures


INTERFACES = {"cs": "Co-Simulation", "me": "Model Exchange"}


def simulate(loop, task) -> tuple:
    """One of the paper's runs, every signal its tables and figures read recorded: (run, its
    Result, wall seconds)."""
    run, stop_time, step, interface, solver = task
    t0 = time.perf_counter()
    result = paper.simulate(model_exchange.load(loop, interface, **solver), run, stop_time, step)
    return run, result, time.perf_counter() - t0


def main(args) -> int:
    """Runs the job; `args` has out, jobs, stop_time, step, no_csv, fmi, interface and solver
    (the solver's options for `--interface me`: a dict of ModelExchangeLoop's keywords)."""
    runner.check(args.fmi)
    master, interface = getattr(args, "master", "fmpy"), getattr(args, "interface", "cs")
    os.makedirs(args.out, exist_ok=True)
    started = time.perf_counter()
    results, measured = {}, {}
    print(f"{len(paper.RUNS)} runs of {args.stop_time} s at h = {args.step} s on {args.jobs} process(es), "
          f"FMI {args.fmi} FMUs as {INTERFACES[interface]}, master {master}", flush=True)
    solver = args.solver if interface == "me" else {}
    tasks = [(run, args.stop_time, args.step, interface, solver) for run in paper.RUNS]
    for done, finished in enumerate(runner.run(simulate, tasks, fmi=args.fmi, jobs=args.jobs,
                                               master=master), 1):
        run, result, seconds = finished.value
        results[run.name] = result
        measured[run.name] = metrics.measure(result)
        rtf = args.stop_time / seconds
        print(f"[{done}/{len(tasks)}] {run.name:9s} {seconds:6.2f} s ({rtf:5.1f}x real time)", flush=True)
        if not args.no_csv:
            paper.write_csv(os.path.join(args.out, f"{run.name}.csv"), result)
    print()
    print(paper.report({r.name: measured[r.name] for r in paper.RUNS}))
    print()
    for path in figures.all_figures(results, args.out):
        print("wrote", path)
    print(f"\ntotal {time.perf_counter() - started:.1f} s")
    return 0
