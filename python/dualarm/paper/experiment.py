"""The paper's experiment: PID, SMC and SMC-sign at the paper's gains, PID and SMC at +/-20 %,
5 s at h = 1e-4 s with the plant defaults (mass step, disturbances, seed), Tables 1-2 and the
figures in the manner of Figs. 5-11."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import facts
from .master import ClosedLoop, Result
from .wiring import JOINTS

STOP_TIME: float = facts.PAPER["stop_time"]
STEP: float = facts.PAPER["step"]

# The paper's Tables 1-2 (ISE(e) x 1e-5, ISE(u) x 1e4), rows by run name.
PAPER_ISE_E = {
    "PID": (1.75, 0.90, 2.37, 1.65),
    "SMC": (0.08, 0.17, 0.29, 1.57),
    "PID+20%": (1.20, 0.62, 1.64, 1.14),
    "SMC+20%": (0.07, 0.13, 0.24, 1.00),
    "PID-20%": (2.75, 1.42, 3.75, 2.60),
    "SMC-20%": (0.10, 0.24, 0.39, 2.41),
}
PAPER_ISE_U = {
    "PID": (5.95, 1.64, 8.61, 3.82),
    "SMC": (5.85, 1.61, 8.48, 3.78),
    "PID+20%": (5.93, 1.64, 8.59, 3.81),
    "SMC+20%": (5.86, 1.61, 8.52, 3.76),
    "PID-20%": (5.98, 1.65, 8.65, 3.84),
    "SMC-20%": (5.84, 1.62, 8.47, 3.79),
}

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


# The residual squeeze is averaged over the last RESIDUAL_WINDOW seconds of a run.
RESIDUAL_WINDOW = 0.5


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


def metrics(result: Result) -> Metrics:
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


def write_csv(path: str, result: Result):
    names = list(result.values)
    data = np.column_stack([result.time] + [result.values[n] for n in names])
    np.savetxt(path, data, delimiter=",", fmt="%.17g", header=",".join(["time"] + names), comments="")


def table(title: str, scale: float, ours: dict, paper: dict, unit: str, digits: int) -> str:
    lines = [title, f"{'':10s}" + "".join(f"{'ISE(' + unit + str(j) + ')':>22s}" for j in JOINTS)]
    lines.append(f"{'':10s}" + "".join(f"{'ours / paper':>22s}" for _ in JOINTS))
    for name, values in ours.items():
        ref = paper.get(name)
        cells = []
        for i, v in enumerate(values):
            p = f"{ref[i]:.2f}" if ref else "-"
            cells.append(f"{v / scale:>13.{digits}f} / {p:>6s}")
        lines.append(f"{name:10s}" + "".join(f"{c:>22s}" for c in cells))
    return "\n".join(lines)


def report(all_metrics: dict) -> str:
    out = []
    rows = {n: m for n, m in all_metrics.items() if n in TABLE_RUNS}
    out.append(table("Table 1. ISE of the joint errors, x 1e-5 rad^2 s", 1e-5,
                     {n: m.ise_e for n, m in rows.items()}, PAPER_ISE_E, "e", 3))
    out.append("")
    out.append(table("Table 2. ISE of the joint torques, x 1e4 N^2 m^2 s", 1e4,
                     {n: m.ise_u for n, m in rows.items()}, PAPER_ISE_U, "u", 2))
    out.append("")
    out.append("Largest joint errors, degrees (joints 1-4)")
    for n, m in all_metrics.items():
        out.append(f"  {n:10s}" + "".join(f"{v:10.3f}" for v in m.max_error_deg))
    out.append("")
    end = max(m.end_time for m in all_metrics.values())
    out.append(f"Residual squeeze F1 + F2 against m g / mu (at t = {end:g} s, and averaged over "
               f"{end - RESIDUAL_WINDOW:g}-{end:g} s)")
    for n, m in all_metrics.items():
        rel = (m.residual_force - m.residual_expected) / m.residual_expected
        rel_mean = (m.residual_mean - m.residual_expected) / m.residual_expected
        out.append(
            f"  {n:10s} {m.residual_force:8.3f} N ({100 * rel:+.2f} %), mean {m.residual_mean:8.3f} N "
            f"({100 * rel_mean:+.2f} %), m g / mu = {m.residual_expected:.3f} N"
        )
    out.append("  (with disturbances the load keeps jittering, which adds m |a_x| to the squeeze; the")
    out.append("   quiet run has no disturbances, so its load comes to rest)")
    out.append("")
    out.append("Torque slope sign changes per joint (chattering indicator)")
    for n, m in all_metrics.items():
        out.append(f"  {n:10s}" + "".join(f"{v:8d}" for v in m.torque_sign_changes))
    return "\n".join(out)


__all__ = ["RUNS", "Run", "simulate", "metrics", "report", "write_csv"]
