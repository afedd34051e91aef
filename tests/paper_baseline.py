"""The model's own results of the paper's job, committed in tests/data/paper_baseline.json: for each
of the eight runs every figure `metrics.measure` computes (Tables 1-2 per joint, the largest joint
errors, the end time, the residual squeeze at the end and averaged, m g / mu, the chattering
counts). test_paper_scenario.py holds the model to them bit for bit.

The values are the ones `python -m dualarm paper` prints: the same `paper.simulate` and
`metrics.measure` on the same FMUs (the job runs them in a process pool, which changes nothing: a
run is a pure function of its FMUs and parameters). They are stored as JSON numbers, written
with Python's float repr, which reads back to the same double.

When a change of the results is meant, regenerate the file and commit it with the change (the
diff then shows which figures moved):

    python tests/paper_baseline.py --write

Without --write it compares the FMUs' results with the file and lists every figure that differs
(exit status 1 if one does). The FMUs are those of DUALARM_FMU_DIR, else the packaged ones.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import tempfile
from pathlib import Path

from dualarm.metrics import Metrics, measure
from dualarm import paper
from dualarm.cosim.master import cleanup, load_pair

PATH = Path(__file__).parent / "data" / "paper_baseline.json"


def simulate_all(directory: str | None = None) -> dict:
    """Every run of the paper's job, by name: (result, metrics)."""
    loop = load_pair(directory or tempfile.mkdtemp(prefix="dualarm-baseline-"))
    try:
        out = {}
        for run in paper.RUNS:
            result = paper.simulate(loop, run)
            out[run.name] = (result, measure(result))
        return out
    finally:
        if directory is None:
            cleanup(loop)


def figures(metrics: Metrics) -> dict:
    """The figures of one run as JSON values: tuples as lists, floats and ints as they are."""
    return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(metrics).items()}


def read(path: Path = PATH) -> dict:
    """The committed figures: run name -> field -> value (a list per joint or a number)."""
    return json.loads(path.read_text())["runs"]


def write(all_metrics: dict, path: Path = PATH) -> None:
    doc = {
        "about": "metrics.measure of each run of the paper's job (python -m dualarm paper), exact: "
                 "regenerate with `python tests/paper_baseline.py --write`",
        "stop_time": paper.STOP_TIME,
        "step": paper.STEP,
        "runs": {name: figures(m) for name, m in all_metrics.items()},
    }
    # One line per figure, so that a diff of the file names the figures that moved.
    runs = doc.pop("runs")
    head = json.dumps(doc, indent=1)[:-2]
    body = ",\n".join(
        f"  {json.dumps(name)}: {{\n" + ",\n".join(f"   {json.dumps(k)}: {json.dumps(v)}" for k, v in fields.items())
        + "\n  }" for name, fields in runs.items())
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f'{head},\n "runs": {{\n{body}\n }}\n}}\n')


def differences(expected: dict, all_metrics: dict) -> list[str]:
    """Every figure of `all_metrics` (run name -> metrics.Metrics) that is not bit for bit the
    expected one, with both values and their relative difference; runs missing on either side."""
    out = [f"{name}: not in the baseline" for name in all_metrics if name not in expected]
    out += [f"{name}: in the baseline, not run" for name in expected if name not in all_metrics]
    for name in [n for n in all_metrics if n in expected]:
        ours, theirs = figures(all_metrics[name]), expected[name]
        for field in sorted(set(ours) | set(theirs)):
            a, b = ours.get(field), theirs.get(field)
            if a is None or b is None:
                out.append(f"{name}.{field}: ours {a!r}, baseline {b!r}")
                continue
            cells = zip(a, b) if isinstance(a, list) else [(a, b)]
            if isinstance(a, list) and len(a) != len(b):
                out.append(f"{name}.{field}: ours {a!r}, baseline {b!r}")
                continue
            for i, (x, y) in enumerate(cells):
                if x != y or type(x) is not type(y):
                    rel = abs(x - y) / abs(y) if y else math.inf
                    cell = f"{name}.{field}[{i + 1}]" if isinstance(a, list) else f"{name}.{field}"
                    out.append(f"{cell}: ours {x!r}, baseline {y!r} (relative difference {rel:.3g})")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--write", action="store_true", help=f"write the results to {PATH.name}")
    args = parser.parse_args(argv)
    all_metrics = {name: m for name, (_, m) in simulate_all().items()}
    if args.write:
        write(all_metrics)
        print(f"wrote {PATH}")
        return 0
    diffs = differences(read(), all_metrics)
    print("\n".join(diffs) if diffs else f"every figure equals {PATH.name}")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
