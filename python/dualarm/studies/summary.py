"""A run's figures of merit as one flat table row, from the run's own parameters, and their summary per law.

The paper's metrics (`paper.metrics`: ISE of errors and torques, largest joint errors, the residual
squeeze against m g / mu with the run's mu and g, the chattering count) plus the peak torque and
the peak squeeze; a failed run has only its status.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import paper
from .master import Result
from .wiring import JOINTS

# What a run of a study records: what `row` reads, nothing else (the measurements and torques
# are always recorded).
PLANT_RECORD = ("F1", "F2", "load.m")
CONTROLLER_RECORD = tuple(f"{s}[{j}]" for s in ("e", "ise_e", "ise_u") for j in JOINTS)

OK = "ok"
PER_JOINT = ("ise_e", "ise_u", "max_error_deg", "peak_torque", "chattering")
SCALARS = ("max_error_deg", "peak_torque", "peak_squeeze", "residual_squeeze", "residual_squeeze_mean",
           "weight_over_mu", "residual_excess")
# The columns of a row after its run's id, case and swept values, in order.
COLUMNS = ("status",) + tuple(f"{m}[{j}]" for m in PER_JOINT for j in JOINTS) + SCALARS


def row(result: Result) -> dict:
    """The metrics of a finished run, one column each (see COLUMNS)."""
    m = paper.metrics(result)
    peak_torque = tuple(float(np.max(np.abs(result[f"u[{j}]"]))) for j in JOINTS)
    per_joint = {"ise_e": m.ise_e, "ise_u": m.ise_u, "max_error_deg": m.max_error_deg,
                 "peak_torque": peak_torque, "chattering": m.torque_sign_changes}
    out = {"status": OK}
    for name, values in per_joint.items():
        out.update({f"{name}[{j}]": v for j, v in zip(JOINTS, values)})
    out.update(
        max_error_deg=max(m.max_error_deg),
        peak_torque=max(peak_torque),
        peak_squeeze=float(np.max(result["F1"] + result["F2"])),
        residual_squeeze=m.residual_force,
        residual_squeeze_mean=m.residual_mean,
        weight_over_mu=m.residual_expected,
        residual_excess=(m.residual_mean - m.residual_expected) / m.residual_expected,
    )
    return out


def failed(status: str) -> dict:
    """The row of a run that did not finish: its status, no metric."""
    return {"status": status}


def numeric(table: pd.DataFrame) -> list[str]:
    """The metric columns of `table` in COLUMNS order (without the status)."""
    return [c for c in COLUMNS[1:] if c in table.columns]


def quantiles(values: pd.Series) -> dict:
    return {"n": int(values.count()), "mean": values.mean(), "std": values.std(),
            "q05": values.quantile(0.05), "q95": values.quantile(0.95)}


def summary(table: pd.DataFrame, by: str = "case", columns=None) -> pd.DataFrame:
    """Mean, standard deviation and the 5 % and 95 % quantiles of each metric per `by`, over the
    runs whose status is ok; one row per (group, metric)."""
    ok = table[table["status"] == OK]
    rows = []
    for group, runs in ok.groupby(by, sort=False):
        for column in columns or numeric(table):
            rows.append({by: group, "metric": column, **quantiles(runs[column].astype(float))})
    return pd.DataFrame(rows, columns=[by, "metric", "n", "mean", "std", "q05", "q95"])
