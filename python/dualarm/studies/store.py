"""A study's results on disk: one JSON file per finished run, written whole or not at all, and the table from them.

A run's file is ``runs/<run id>.json``: the run's key (a digest of what it computes), case, swept
values, metrics row, and where and how long it ran (wall and CPU seconds, the worker's address). The table
holds everything but those, in the order of
the runs, so it is the same whatever the workers and the order they finished in. JSON writes
floats as their shortest repr, which reads back to the same bits.
"""

from __future__ import annotations

import json
import os

import pandas as pd

from ..metrics import COLUMNS

class StoreError(RuntimeError):
    pass


class Store:
    def __init__(self, folder):
        self.folder = str(folder)
        self.runs = os.path.join(self.folder, "runs")

    def path(self, run_id: str) -> str:
        return os.path.join(self.runs, f"{run_id}.json")

    def write(self, record: dict):
        """Writes one run's record atomically: a reader sees all of it or nothing."""
        os.makedirs(self.runs, exist_ok=True)
        path = self.path(record["run_id"])
        partial = f"{path}.{os.getpid()}.partial"
        with open(partial, "w") as f:
            json.dump(record, f)
        os.replace(partial, path)

    def read(self) -> dict:
        """Every finished run on disk: run id -> record."""
        if not os.path.isdir(self.runs):
            return {}
        out = {}
        for name in sorted(os.listdir(self.runs)):
            if name.endswith(".json"):
                with open(os.path.join(self.runs, name)) as f:
                    record = json.load(f)
                out[record["run_id"]] = record
        return out

    def finished(self, specs, resume: bool) -> dict:
        """The runs of `specs` already on disk. Without `resume` there must be none; with it,
        each must be the same run as its spec (same key), else the folder holds another study."""
        records = self.read()
        if records and not resume:
            raise StoreError(f"{self.folder} already holds {len(records)} finished runs: --resume runs "
                             "only the missing ones, or choose another --out")
        by_id = {s.run_id: s for s in specs}
        for run_id, record in records.items():
            spec = by_id.get(run_id)
            if spec is None or record["key"] != spec.key():
                raise StoreError(f"{self.path(run_id)} is not a run of this study file (it was changed "
                                 "since, or another study wrote there): choose another --out")
        return records

    def table(self, specs, records: dict) -> pd.DataFrame:
        """One row per finished run of `specs`, in their order: id, index, case, the swept
        values, the status and the metrics."""
        axes = list(dict.fromkeys(k for s in specs for k in s.coords))
        rows = []
        for spec in specs:
            record = records.get(spec.run_id)
            if record is None:
                continue
            rows.append({"run_id": spec.run_id, "index": spec.index, "case": spec.case, **spec.coords,
                         **record["row"]})
        columns = ["run_id", "index", "case", *axes, *COLUMNS]
        table = pd.DataFrame(rows, columns=columns)
        return table.astype({"status": "string"}) if len(table) else table

    def save(self, table: pd.DataFrame) -> list[str]:
        paths = [os.path.join(self.folder, "runs.parquet"), os.path.join(self.folder, "runs.csv")]
        table.to_parquet(paths[0], index=False)
        table.to_csv(paths[1], index=False, float_format="%.17g")
        return paths
