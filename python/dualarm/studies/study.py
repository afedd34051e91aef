"""A study file: cases (say, one per law) times grids and random draws over any parameters, times
disturbance seeds; each combination is one run with a stable id (the study's name and its index).

    [study]
    name = "robustness"       # the runs' ids and the default output folder
    stop_time = 5.0           # s (default: the paper's)
    step = 1e-4
    [parameters]              # set in every run
    "load.m1" = 2.0
    [[case]]                  # one entry per case; keys other than name (and grid) are parameters
    name = "SMC"
    law = "SMC"
    [case.grid]               # this case's own axes, on top of the study's [grid]
    Gamma = { start = 10.0, stop = 1e4, num = 13, log = true }
    [grid]                    # every case: a list of values, or start/stop/num (log = geometric)
    mu = [0.2, 0.3, 0.4]
    [random]                  # `draws` values of each parameter from a generator seeded with `seed`
    draws = 10
    seed = 7
    "load.m1" = { dist = "uniform", low = 1.0, high = 4.0 }
    [seeds]                   # the disturbance seeds: first, first + 1, ... (or values = [...])
    first = 1
    count = 100
    [report]
    compare = [["SMC", "PID"]]            # paired ratios, run against run with the same axes
    target = { metric = "ise_e", paper = "SMC" }   # where the paper's Table 1 row is met
    metrics = ["max_error_deg", "peak_squeeze"]    # the summary's and figures' (default: report.py's)

The order of the runs: cases, then the grid (its keys in file order, the last fastest), then the
draws, then the seeds.
"""

from __future__ import annotations

import difflib
import hashlib
import itertools
import json
from dataclasses import dataclass, field

import numpy as np

from .. import facts
from ..metrics import COLUMNS
from ..paper.published import PAPER_ISE_E, TARGETS
from .params import Names, ParameterError
from .scenario import Scenario
from .tomlfile import Document, FileError

SEED_PARAMETER = "noise.seed"  # the plant's seed of the disturbance sequence
STUDY_KEYS = ("name", "stop_time", "step", "description")
TABLES = ("study", "parameters", "case", "grid", "random", "seeds", "report")
SEED_KEYS = ("parameter", "first", "count", "values")
REPORT_KEYS = ("compare", "target", "metrics")
# Each distribution: its numpy Generator method and the keys it takes.
DISTRIBUTIONS = {"uniform": ("uniform", ("low", "high")), "normal": ("normal", ("mean", "std")),
                 "loguniform": (None, ("low", "high")), "integers": ("integers", ("low", "high")),
                 "choice": ("choice", ("values",))}


@dataclass(frozen=True)
class RunSpec:
    """One run of a study: its index and id, its case, its swept values and all it sets."""

    index: int
    run_id: str
    case: str
    coords: dict
    values: dict
    stop_time: float
    step: float

    def key(self) -> str:
        """A digest of what the run computes: a stored run with another key is another run."""
        text = json.dumps([self.case, self.values, self.stop_time, self.step])
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def payload(self, names: Names) -> dict:
        """What a worker needs: plain data only."""
        plant, controller = Scenario(self.values, self.stop_time, self.step).resolve(names)
        return {"run_id": self.run_id, "index": self.index, "case": self.case, "coords": self.coords,
                "plant": plant, "controller": controller, "stop_time": self.stop_time, "step": self.step}


@dataclass
class Case:
    name: str
    values: dict
    grid: dict
    nth: int  # its place among the [[case]] tables, for the error messages


@dataclass
class Study:
    name: str
    path: str
    doc: Document
    stop_time: float
    step: float
    base: dict
    cases: list
    grid: dict
    random: dict  # name -> the drawn values
    seed_parameter: str
    seeds: list
    report: dict = field(default_factory=dict)

    def axes(self, case: Case) -> list[str]:
        """The names a run of `case` varies, in order."""
        out = list(self.grid) + [k for k in case.grid if k not in self.grid] + list(self.random)
        return out + ([self.seed_parameter] if self.seeds else [])

    def runs(self) -> list[RunSpec]:
        specs = []
        n_draws = len(next(iter(self.random.values()))) if self.random else 1
        seeds = self.seeds or [None]
        for case in self.cases:
            grid = {**self.grid, **case.grid}
            for point in itertools.product(*grid.values()):
                for d, seed in itertools.product(range(n_draws), seeds):
                    coords = dict(zip(grid, point))
                    coords.update({k: v[d] for k, v in self.random.items()})
                    if seed is not None:
                        coords[self.seed_parameter] = seed
                    specs.append((case, coords))
        width = max(4, len(str(len(specs) - 1)))
        return [RunSpec(i, f"{self.name}-{i:0{width}d}", case.name, coords,
                        {**self.base, **case.values, **coords}, self.stop_time, self.step)
                for i, (case, coords) in enumerate(specs)]

    def check(self, names: Names):
        """Every name and value against the FMUs, each error on its line of the file."""
        sources = [("parameters", 0, self.base.items())]
        for case in self.cases:
            sources.append(("case", case.nth, case.values.items()))
            sources.append(("case.grid", case.nth, ((k, v) for k, vs in case.grid.items() for v in vs)))
        sources.append(("grid", 0, ((k, v) for k, vs in self.grid.items() for v in vs)))
        sources.append(("random", 0, ((k, v) for k, vs in self.random.items() for v in vs)))
        if self.seeds:
            sources.append(("seeds", 0, ((self.seed_parameter, s) for s in self.seeds)))
        for table, nth, pairs in sources:
            for key, value in pairs:
                try:
                    names.split({key: value})
                except ParameterError as e:
                    where = "parameter" if table == "seeds" else key
                    label = f"case[{nth}].{key}" if table.startswith("case") else f"{table}.{key}"
                    raise FileError(self.path, self.doc.line_of(table, where, nth), label, str(e)) from None


def _number(doc, table, key, value, nth=0, positive=True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (positive and value <= 0):
        raise FileError(doc.path, doc.line_of(table, key, nth), f"{table}.{key}",
                        f"{value!r}: must be a {'positive ' if positive else ''}number")
    return float(value)


def _axis(doc, table, key, spec, nth) -> list:
    """A grid axis: a list of values, or {start, stop, num, log}."""
    if isinstance(spec, list) and spec:
        return list(spec)
    if isinstance(spec, dict) and set(spec) <= {"start", "stop", "num", "log"} and {"start", "stop", "num"} <= set(spec):
        num = spec["num"]
        if not isinstance(num, int) or num < 1:
            raise FileError(doc.path, doc.line_of(table, key, nth), f"{table}.{key}", f"num = {num!r}: a positive integer")
        start, stop = (_number(doc, table, key, spec[k], nth, positive=spec.get("log", False)) for k in ("start", "stop"))
        values = np.geomspace(start, stop, num) if spec.get("log", False) else np.linspace(start, stop, num)
        return [float(v) for v in values]
    raise FileError(doc.path, doc.line_of(table, key, nth), f"{table}.{key}",
                    "an axis is a non-empty list of values or {start, stop, num, log}")


def _draws(doc, table: dict) -> dict:
    extra = {k: v for k, v in table.items() if k not in ("draws", "seed")}
    if not extra:
        return {}
    draws, seed = table.get("draws"), table.get("seed")
    for key, value in (("draws", draws), ("seed", seed)):
        if not isinstance(value, int) or isinstance(value, bool) or value < (1 if key == "draws" else 0):
            raise FileError(doc.path, doc.line_of("random", key), f"random.{key}",
                            f"{value!r}: [random] needs draws (a positive integer) and seed (an integer >= 0)")
    rng = np.random.default_rng(seed)
    out = {}
    for key, spec in extra.items():
        dist = spec.get("dist") if isinstance(spec, dict) else None
        if dist not in DISTRIBUTIONS:
            raise FileError(doc.path, doc.line_of("random", key), f"random.{key}",
                            f"dist = {dist!r}: one of {', '.join(DISTRIBUTIONS)}")
        method, keys = DISTRIBUTIONS[dist]
        if set(spec) != {"dist", *keys}:
            raise FileError(doc.path, doc.line_of("random", key), f"random.{key}",
                            f"{dist} takes {', '.join(keys)}")
        args = [spec[k] for k in keys]
        if dist == "loguniform":
            values = np.exp(rng.uniform(np.log(args[0]), np.log(args[1]), draws))
        elif dist == "integers":
            values = rng.integers(args[0], args[1], draws, endpoint=True)
        else:
            values = getattr(rng, method)(*args, draws) if dist != "choice" else rng.choice(args[0], draws)
        out[key] = [v.item() for v in np.asarray(values)]
    return out


def _seeds(doc, table: dict) -> tuple[str, list]:
    for key in table:
        if key not in SEED_KEYS:
            raise doc.error("seeds", key, f"unknown key (known: {', '.join(SEED_KEYS)})")
    parameter = table.get("parameter", SEED_PARAMETER)
    if "values" in table:
        return parameter, list(table["values"])
    if not table:
        return parameter, []
    first, count = table.get("first", 1), table.get("count")
    if not isinstance(count, int) or count < 1 or not isinstance(first, int):
        raise doc.error("seeds", "count", f"{count!r}: a positive integer (and first an integer)")
    return parameter, list(range(first, first + count))


def _report(doc, table: dict, cases: list) -> dict:
    names = {c.name for c in cases}
    for key, value in table.items():
        if key not in REPORT_KEYS:
            raise doc.error("report", key, f"unknown key (known: {', '.join(REPORT_KEYS)})")
    for pair in table.get("compare", []):
        if not (isinstance(pair, list) and len(pair) == 2 and set(pair) <= names):
            raise doc.error("report", "compare", f"{pair!r}: a pair of case names (cases: {', '.join(sorted(names))})")
    known = COLUMNS[1:]
    for name in table.get("metrics", []):
        if name not in known:
            near = difflib.get_close_matches(str(name), known, n=3)
            raise doc.error("report", "metrics", f"no metric {name!r}" + (f"; closest: {', '.join(near)}" if near else ""))
    target = table.get("target")
    if target is not None and (not isinstance(target, dict) or target.get("metric") not in TARGETS
                               or target.get("paper") not in TARGETS[target["metric"]][0]):
        raise doc.error("report", "target", f"{target!r}: {{metric = one of {', '.join(TARGETS)}, "
                        f"paper = one of {', '.join(PAPER_ISE_E)}}}")
    return table


def _cases(doc) -> list:
    tables = doc.data.get("case", [{"name": "run"}])
    if not isinstance(tables, list):
        raise doc.error("case", None, "write each case as a [[case]] table")
    cases, seen = [], set()
    for nth, table in enumerate(tables):
        name = table.get("name")
        if not isinstance(name, str) or not name or name in seen:
            raise FileError(doc.path, doc.line_of("case", "name", nth), f"case[{nth}].name",
                            f"{name!r}: each case needs a name of its own")
        seen.add(name)
        grid = table.get("grid", {})
        axes = {k: _axis(doc, "case.grid", k, v, nth) for k, v in grid.items()}
        values = {k: v for k, v in table.items() if k not in ("name", "grid")}
        cases.append(Case(name, values, axes, nth))
    return cases


def load(path) -> Study:
    """The study of a TOML file; every error names the file, the line and the key."""
    doc = Document(path)
    for key in doc.data:
        if key not in TABLES:
            raise FileError(path, doc.line_of(key) or doc.line_of("", key), key,
                            f"unknown table (known: {', '.join(TABLES)})")
    head = doc.data.get("study", {})
    for key in head:
        if key not in STUDY_KEYS:
            raise doc.error("study", key, f"unknown key (known: {', '.join(STUDY_KEYS)})")
    name = head.get("name")
    if not isinstance(name, str) or not name.replace("-", "").replace("_", "").isalnum():
        raise doc.error("study", "name", f"{name!r}: a name of letters, digits, - and _")
    timing = {k: _number(doc, "study", k, head.get(k, facts.PAPER[k])) for k in ("stop_time", "step")}
    cases = _cases(doc)
    grid = {k: _axis(doc, "grid", k, v, 0) for k, v in doc.data.get("grid", {}).items()}
    seed_parameter, seeds = _seeds(doc, doc.data.get("seeds", {}))
    return Study(name=name, path=str(path), doc=doc, base=dict(doc.data.get("parameters", {})), cases=cases,
                 grid=grid, random=_draws(doc, doc.data.get("random", {})), seed_parameter=seed_parameter,
                 seeds=seeds, report=_report(doc, doc.data.get("report", {}), cases), **timing)
