"""The paper's experiment: its eight runs, what each records, and one run on a closed loop.

PID, SMC and SMC-sign at the paper's gains, PID and SMC at +/-20 %, 5 s at h = 1e-4 s with the
plant defaults (mass step, disturbances, seed), and a quiet SMC run of ours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import facts
from ..cosim.master import ClosedLoop, Result
from ..cosim.wiring import JOINTS

STOP_TIME: float = facts.PAPER["stop_time"]
STEP: float = facts.PAPER["step"]

# The gain each law's runs scale, with the paper's value, by the law's item name in the
# controller's ControlLaw enumeration (the master takes the item values from the FMU).
PAPER_GAINS = {law: (g["name"], g["value"]) for law, g in facts.PAPER["gains"].items()}


@dataclass(frozen=True)
class Run:
    name: str
    law: str  # an item of the controller's ControlLaw enumeration
    scale: float = 1.0  # Kp (PID) or Gamma (SMC) relative to the paper's
    plant: tuple = ()  # plant parameters as (name, value) pairs, on top of the defaults

    def controller_parameters(self) -> dict:
        gain, value = PAPER_GAINS[self.law]
        return {"law": self.law, **{f"{gain}[{j}]": value * self.scale for j in JOINTS}}


# The residual squeeze of the paper ("F1 + F2 = m g / mu at the end") holds for a load at rest. The
# disturbance torques keep the load jittering (about 1 m/s^2 filtered), which adds m |a_x| and the
# a_y term to the squeeze, so the same check is also made on a run without disturbances.
QUIET = {"noise.sigma": 0.0}

RUNS = [
    Run("PID", "PID"),
    Run("SMC", "SMC"),
    Run("SMC_sign", "SMC_sign"),
    Run("PID+20%", "PID", 1.2),
    Run("SMC+20%", "SMC", 1.2),
    Run("PID-20%", "PID", 0.8),
    Run("SMC-20%", "SMC", 0.8),
    Run("SMC_quiet", "SMC", plant=tuple(QUIET.items())),
]
# The rows of the paper's tables (the quiet run is ours).
TABLE_RUNS = [r.name for r in RUNS if r.name != "SMC_quiet"]

# What each of the paper's runs records: everything its tables and figures read.
PLANT_RECORD = (
    ["tip1.x", "tip1.y", "tip2.x", "tip2.y", "load.x", "load.y", "load.m", "F1", "F2", "Fs_y"]
    + [f"w[{j}]" for j in JOINTS]
)
CONTROLLER_RECORD = (
    [f"theta_ref[{j}]" for j in JOINTS]
    + [f"omega_ref[{j}]" for j in JOINTS]
    + [f"e[{j}]" for j in JOINTS]
    + [f"ise_e[{j}]" for j in JOINTS]
    + [f"ise_u[{j}]" for j in JOINTS]
    + ["load_ref.x", "load_ref.y"]
)


def simulate(loop: ClosedLoop, run: Run, stop_time: float = STOP_TIME, step: float = STEP) -> Result:
    return loop.run(
        stop_time=stop_time,
        step=step,
        plant_parameters=dict(run.plant),
        controller_parameters=run.controller_parameters(),
        record_plant=PLANT_RECORD,
        record_controller=CONTROLLER_RECORD,
    )


def write_csv(path: str, result: Result):
    names = list(result.values)
    data = np.column_stack([result.time] + [result.values[n] for n in names])
    np.savetxt(path, data, delimiter=",", fmt="%.17g", header=",".join(["time"] + names), comments="")
