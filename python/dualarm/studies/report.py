"""A study's answers in text: the summary per case, paired comparisons, and where a paper value is met on an axis."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..cosim.wiring import JOINTS
from ..metrics import OK
from ..paper.published import TARGETS
from .study import Study
from .summary import summary as summarise

# The metrics a summary shows unless the study's [report] metrics says otherwise.
DEFAULT_METRICS = ([f"ise_e[{j}]" for j in JOINTS] + [f"ise_u[{j}]" for j in JOINTS]
                   + ["max_error_deg", "peak_torque", "peak_squeeze", "residual_excess"])
COMPARED = [f"ise_e[{j}]" for j in JOINTS] + [f"ise_u[{j}]" for j in JOINTS] + ["max_error_deg", "peak_torque"]


def chosen(study: Study) -> list[str]:
    return study.report.get("metrics", DEFAULT_METRICS)


def _format(frame: pd.DataFrame) -> str:
    return frame.to_string(index=False, float_format=lambda v: f"{v:.4g}")


def summary(table: pd.DataFrame, study: Study) -> pd.DataFrame:
    return summarise(table, "case", chosen(study))


def compare(table: pd.DataFrame, study: Study, a: str, b: str) -> pd.DataFrame:
    """Case `a` against case `b`, run against run with equal swept values: per metric, the
    share of pairs where a is below b and the quantiles of a / b."""
    ok = table[table["status"] == OK]
    cases = {c.name: c for c in study.cases}
    on = [k for k in study.axes(cases[a]) if k in study.axes(cases[b])]
    pairs = ok[ok["case"] == a].merge(ok[ok["case"] == b], on=on, suffixes=("_a", "_b"))
    rows = []
    for m in COMPARED:
        ratio = pairs[f"{m}_a"].astype(float) / pairs[f"{m}_b"].astype(float)
        rows.append({"metric": m, "pairs": len(pairs), "a<b": int((ratio < 1).sum()),
                     "min": ratio.min(), "q05": ratio.quantile(0.05), "median": ratio.median(),
                     "q95": ratio.quantile(0.95), "max": ratio.max()})
    return pd.DataFrame(rows)


def crossings(x: np.ndarray, y: np.ndarray, level: float) -> list[float]:
    """Where y(x) passes `level`, interpolated linearly in log x and log y between grid points
    (exact grid hits included)."""
    lx, ly, ll = np.log(x), np.log(y), np.log(level)
    out = [float(x[i]) for i in range(len(x)) if ly[i] == ll]
    for i in range(len(x) - 1):
        lo, hi = ly[i] - ll, ly[i + 1] - ll
        if lo * hi < 0:
            out.append(float(np.exp(lx[i] + (lx[i + 1] - lx[i]) * lo / (lo - hi))))
    return sorted(out)


def targets(table: pd.DataFrame, study: Study) -> pd.DataFrame:
    """For each case that sweeps one axis: where on it each joint's metric equals the paper's
    value (the [report] target), with the range the sweep covered."""
    target = study.report.get("target")
    if target is None:
        return pd.DataFrame()
    metric = target["metric"]
    rows, scale = TARGETS[metric]
    row = rows[target["paper"]]
    ok = table[table["status"] == OK]
    out = []
    for case in study.cases:
        axes = study.axes(case)
        runs = ok[ok["case"] == case.name]
        if len(axes) != 1 or runs.empty:
            continue
        axis = axes[0]
        runs = runs.sort_values(axis)
        x = runs[axis].to_numpy(float)
        for j, paper_value in zip(JOINTS, row):
            y = runs[f"{metric}[{j}]"].to_numpy(float)
            level = paper_value * scale
            met = crossings(x, y, level)
            out.append({"case": case.name, "axis": axis, "joint": j, "paper": paper_value,
                        "ours from": y.min() / scale, "ours to": y.max() / scale,
                        "met at": ", ".join(f"{v:.4g}" for v in met) if met else "not in range"})
    return pd.DataFrame(out)


def text(table: pd.DataFrame, study: Study) -> str:
    """Everything the study answers, as printed and written to report.txt."""
    ok = int((table["status"] == OK).sum())
    parts = [f"Study {study.name}: {len(table)} runs, {ok} ok, {len(table) - ok} failed"]
    failed = table[table["status"] != OK]
    for status, group in failed.groupby("status"):
        parts.append(f"  {len(group)} x {status} (e.g. {group['run_id'].iloc[0]})")
    parts += ["", "Summary per case (runs with status ok)", _format(summary(table, study))]
    for a, b in study.report.get("compare", []):
        parts += ["", f"{a} against {b}, pair by pair (same swept values): a<b counts the pairs "
                  "where it is below, the rest are quantiles of the ratio", _format(compare(table, study, a, b))]
    found = targets(table, study)
    if not found.empty:
        t = study.report["target"]
        parts += ["", f"Where the paper's {t['paper']} row of {t['metric']} (x {TARGETS[t['metric']][1]:g}) would be met on each axis",
                  _format(found)]
    return "\n".join(parts)
