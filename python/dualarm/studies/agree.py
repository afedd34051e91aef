"""The native master against the fmpy master over a study: every run through both, every output of both FMUs compared bit for bit.

    python -m dualarm.studies.agree STUDY.toml [--fmi 2|3] [--runs N] [--every N] [--jobs N]

Each run of the study (or its first N) is made twice in one process, through fmpy
(`cosim.master`) and through the native host (`cosim.native`), with every Real output of both
FMUs recorded (not only those the metrics read); the two must have the same status, the same
time grid and, for every recorded output, the same bytes at every communication point. The
differences are listed by run and output; the exit status is 1 if there are any.
`perturb` (for the test that shows the check can fail) changes one parameter of the native runs.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from .. import runner
from ..commands.run import outputs
from ..cosim import native
from . import scenario, study
from .params import Names

_native = {}  # a process's native loop, per fmpy loop


def _native_of(loop):
    if id(loop) not in _native:
        _native[id(loop)] = native.NativeLoop(loop)
    return _native[id(loop)]


def differences(a: scenario.Outcome, b: scenario.Outcome) -> list[str]:
    """What differs between two outcomes of one run (empty: the same to the bit)."""
    if a.status != b.status:
        return [f"status {a.status!r} != {b.status!r}"]
    if a.result is None:
        return []
    out = []
    if a.result.time.tobytes() != b.result.time.tobytes():
        out.append("time")
    if list(a.result.values) != list(b.result.values):
        return out + [f"outputs {list(a.result.values)} != {list(b.result.values)}"]
    for name, x in a.result.values.items():
        y = b.result.values[name]
        if np.ascontiguousarray(x).tobytes() != np.ascontiguousarray(y).tobytes():
            k = int(np.flatnonzero(x.view(np.int64) != y.view(np.int64))[0])
            out.append(f"{name} at row {k}: {x[k]!r} != {y[k]!r}")
    return out


def compare_payload(loop, task) -> tuple[str, list[str]]:
    """One run through both masters: (run id, its differences)."""
    payload, perturb = task
    runs = []
    for master_loop, plant in ((loop, payload["plant"]), (_native_of(loop), {**payload["plant"], **(perturb or {})})):
        runs.append(scenario.simulate(master_loop, plant, payload["controller"], payload["stop_time"],
                                      payload["step"], outputs(loop.plant.md), outputs(loop.controller.md)))
    return payload["run_id"], differences(*runs)


def compare(path, fmi: int = 2, runs: int | None = None, jobs: int | None = None, perturb: dict | None = None,
            every: int = 1) -> dict[str, list[str]]:
    """Run id -> differences, for every `every`-th run of the study at `path`, the first `runs` of them."""
    native.require()
    s = study.load(path)
    names = Names.packaged(fmi)
    s.check(names)
    specs = s.runs()
    specs = specs[::every][:runs]
    tasks = [(spec.payload(names), perturb) for spec in specs]
    found = {}
    for done in runner.run(compare_payload, tasks, fmi=fmi, jobs=jobs):
        run_id, diffs = done.value
        found[run_id] = diffs
    return found


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m dualarm.studies.agree", description=__doc__.splitlines()[0])
    parser.add_argument("study")
    parser.add_argument("--fmi", type=int, choices=(2, 3), default=2)
    parser.add_argument("--runs", type=int, default=None, help="only the first N runs")
    parser.add_argument("--every", type=int, default=1, help="every N-th run only")
    parser.add_argument("--jobs", type=int, default=None, help="processes (default: one per core)")
    args = parser.parse_args(argv)
    found = compare(args.study, args.fmi, args.runs, args.jobs, every=args.every)
    bad = {k: v for k, v in found.items() if v}
    for run_id, diffs in sorted(bad.items()):
        print(f"{run_id}: " + "; ".join(diffs[:5]) + (f" (+{len(diffs) - 5} more)" if len(diffs) > 5 else ""))
    print(f"FMI {args.fmi}: {len(found)} runs, every output of both FMUs compared at every step: "
          f"{len(found) - len(bad)} the same to the bit, {len(bad)} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
