"""`python -m dualarm [paper] [--out DIR] [--jobs N] [--fmi 2|3]`: the paper's scenario through fmpy.

Runs PID, SMC and SMC-sign at the paper's gains and PID and SMC at +/-20 % (Kp and Gamma),
5 s at h = 1e-4 s, one process per core; prints Tables 1-2 beside the paper's values, the largest
joint errors and the residual squeeze force; writes a CSV per run and the figures to DIR. The FMUs
are the FMI 2.0 pair or (`--fmi 3`) the FMI 3.0 one.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed

from . import figures, paper
from .fmus import CONTROLLER, PLANT, fmu_folder, fmu_path
from .master import load_pair

_loop = None


def _worker_init(scratch, fmi):
    # Each worker extracts its own copy; the parent removes the scratch folder at the end.
    global _loop
    _loop = load_pair(tempfile.mkdtemp(dir=scratch), fmi=fmi)


def _simulate(run, stop_time, step):
    t0 = time.perf_counter()
    result = paper.simulate(_loop, run, stop_time, step)
    return run, result, time.perf_counter() - t0


def main(args) -> int:
    """Runs the job; `args` has out, jobs, stop_time, step, no_csv and fmi (the command line's)."""
    for name in (PLANT, CONTROLLER):
        fmu_path(name, folder=fmu_folder(args.fmi))  # a missing FMU is said before any process starts
    os.makedirs(args.out, exist_ok=True)
    started = time.perf_counter()
    results, metrics = {}, {}
    print(f"{len(paper.RUNS)} runs of {args.stop_time} s at h = {args.step} s on {args.jobs} process(es), "
          f"FMI {args.fmi} FMUs", flush=True)
    scratch = tempfile.mkdtemp(prefix="dualarm-")
    try:
        _run_all(args, scratch, results, metrics)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    ordered = {r.name: metrics[r.name] for r in paper.RUNS}
    print()
    print(paper.report(ordered))
    print()
    for path in figures.all_figures(results, args.out):
        print("wrote", path)
    print(f"\ntotal {time.perf_counter() - started:.1f} s")
    return 0


def _run_all(args, scratch, results, metrics):
    with ProcessPoolExecutor(max_workers=args.jobs, initializer=_worker_init,
                             initargs=(scratch, args.fmi)) as pool:
        futures = [pool.submit(_simulate, run, args.stop_time, args.step) for run in paper.RUNS]
        for done, future in enumerate(as_completed(futures), 1):
            run, result, seconds = future.result()
            results[run.name] = result
            metrics[run.name] = paper.metrics(result)
            rtf = args.stop_time / seconds
            print(f"[{done}/{len(futures)}] {run.name:9s} {seconds:6.2f} s ({rtf:5.1f}x real time)", flush=True)
            if not args.no_csv:
                paper.write_csv(os.path.join(args.out, f"{run.name}.csv"), result)
