"""`dualarm sweep STUDY.toml`: a study's runs on dask (`engine`), its table, report and figures.

Writes to the output folder: runs/<run id>.json as each run finishes, then runs.parquet and
runs.csv (one row per run, in the study's order), summary.csv, report.txt and the figures.
"""

from __future__ import annotations

import os

from tqdm import tqdm

from .. import metrics
from ..cosim import native
from ..studies import engine, report, study
from ..studies import figures as study_figures
from ..studies.params import Names
from ..studies.store import Store


# The progress bar redraws at most this often (s), however fast the runs finish.
PROGRESS_INTERVAL = 0.5


def main(path, out, scheduler, workers, resume, progress, fmi: int = 2, master: str = "native",
         interface: str = "cs", solver: dict | None = None) -> int:
    """`interface` "me": every run through the Model Exchange master (on fmpy) with `solver`'s
    options (carried in each run's payload)."""
    if master == "native":
        native.require()
    s = study.load(path)
    names = Names.packaged(fmi)
    s.check(names)
    specs = s.runs()
    payloads = {spec.run_id: spec.payload(names) for spec in specs}
    if interface != "cs":
        for payload in payloads.values():
            payload["interface"] = {"name": interface, **(solver or {})}
    out = out or os.path.join("results", s.name)
    store = Store(out)
    finished = store.finished(specs, resume)
    todo = [spec for spec in specs if spec.run_id not in finished]
    where = ("in this process" if workers == 0 else scheduler
             or f"{workers or os.cpu_count()} local worker process(es)")
    print(f"{s.name}: {len(specs)} runs of {s.stop_time} s at h = {s.step} s; {len(finished)} on disk, "
          f"{len(todo)} to run {where} on the {master} master; results in {out}", flush=True)
    todo_payloads = [payloads[spec.run_id] for spec in todo]
    lost = []
    with tqdm(total=len(todo), disable=not progress or not todo, unit="run", smoothing=0.1,
              mininterval=PROGRESS_INTERVAL) as bar:
        if workers == 0:
            engine.run(todo, todo_payloads, store, progress=bar, fmi=fmi, master=master)
        elif todo:
            with engine.connect(scheduler, workers) as client:
                lost = engine.run(todo, todo_payloads, store, client=client, progress=bar, fmi=fmi,
                                  master=master)
    table = store.table(specs, store.read())
    written = store.save(table)
    text = report.text(table, s)
    print()
    print(text)
    with open(os.path.join(out, "report.txt"), "w") as f:
        f.write(text + "\n")
    report.summary(table, s).to_csv(os.path.join(out, "summary.csv"), index=False, float_format="%.17g")
    ok = table[table["status"] == metrics.OK]
    if len(ok):
        written += study_figures.all_figures(table, s, out)
    print()
    for p in written:
        print("wrote", p)
    missing = len(specs) - len(table)
    if missing:
        for problem in lost:
            print("lost:", problem)
        print(f"{missing} runs missing: `--resume` runs them")
        return 1
    return 0
