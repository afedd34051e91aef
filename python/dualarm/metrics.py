"""A run's figures of merit, from its recorded signals and its own parameters: as a record and as one flat table row.

The ISE of the joint errors and torques (the controller's running integrals), the largest joint
errors, the residual squeeze F1 + F2 against m g / mu with the run's mu and g, the chattering
count, the peak torque and the peak squeeze; a failed run has only its status. Nothing here is
of one experiment: the paper (``dualarm.paper``) and the studies (``dualarm.studies``) both read
their runs through it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cosim.master import Result
from .cosim.wiring import JOINTS

# What `measure` and `row` read, beyond the measurements and torques a run always records: the
# least a run must record (a study's runs record nothing else).
NEEDS_PLANT = ("F1", "F2", "load.m")
NEEDS_CONTROLLER = tuple(f"{s}[{j}]" for s in ("e", "ise_e", "ise_u") for j in JOINTS)

# The residual squeeze is averaged over the last RESIDUAL_WINDOW seconds of a run.
RESIDUAL_WINDOW = 0.5

OK = "ok"
PER_JOINT = ("ise_e", "ise_u", "max_error_deg", "peak_torque", "chattering")
SCALARS = ("max_error_deg", "peak_torque", "peak_squeeze", "residual_squeeze", "residual_squeeze_mean",
           "weight_over_mu", "residual_excess")
# The columns of a row after its run's id, case and swept values, in order.
COLUMNS = ("status",) + tuple(f"{m}[{j}]" for m in PER_JOINT for j in JOINTS) + SCALARS


@dataclass
class Metrics:
    ise_e: tuple
    ise_u: tuple
    max_error_deg: tuple
    end_time: float  # s
    residual_force: float  # F1 + F2 at the end, N
    residual_mean: float  # F1 + F2 averaged over the last RESIDUAL_WINDOW, N
    residual_expected: float  # m g / mu at the end, N
    torque_sign_changes: tuple


def measure(result: Result) -> Metrics:
    """The figures of merit, from the controller's running integrals, the recorded signals and
    the plant's parameters of the run (mu, g)."""
    mu, g = result.plant_parameters["mu"], result.plant_parameters["g"]
    ise_e = tuple(float(result[f"ise_e[{j}]"][-1]) for j in JOINTS)
    ise_u = tuple(float(result[f"ise_u[{j}]"][-1]) for j in JOINTS)
    max_e = tuple(float(np.degrees(np.max(np.abs(result[f"e[{j}]"])))) for j in JOINTS)
    end = float(result.time[-1])
    squeeze = result["F1"] + result["F2"]
    residual = float(squeeze[-1])
    residual_mean = float(np.mean(squeeze[result.time >= end - RESIDUAL_WINDOW]))
    expected = float(result["load.m"][-1]) * g / mu
    changes = tuple(int(np.count_nonzero(np.diff(np.sign(np.diff(result[f"u[{j}]"]))))) for j in JOINTS)
    return Metrics(ise_e, ise_u, max_e, end, residual, residual_mean, expected, changes)


def row(result: Result) -> dict:
    """The metrics of a finished run, one column each (see COLUMNS)."""
    m = measure(result)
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
