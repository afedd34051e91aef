"""The closed loop on the native FMI host (the extension module `dualarm_native`), with the fmpy master's calls and results.

``NativeLoop`` takes a `master.ClosedLoop` (its extracted FMUs, their modelDescriptions as fmpy
reads them) and runs it the way `ClosedLoop.run` does, but the FMI calls are made by the Rust
host (`host/src/run_plan.rs`) with the GIL released: the same calls in the same order with the
same values, so every recorded output is the same to the bit. Python resolves everything a call
takes (the grid, the value references, the typed parameter groups of `fmus.set_calls`, the
failure categories) into a plan of plain values; the extension returns the records as NumPy
arrays, the FMUs' messages (handed to the run's `messages.Log` as fmpy's logger would) and the
failed call, raised here as the exception the fmpy master raises for it.

The extension is the wheel `dualarm-native` (`host/python/`, built by maturin; scripts/env.sh
installs it). Without it `available()` is false and the fmpy master is the only one.
"""

from __future__ import annotations

from fmpy.fmi1 import FMICallException

from .. import facts
from . import messages
from .loops import failed, stopped
from .master import ClosedLoop, Result, result
from .fmus import set_calls
from .wiring import GRASP, MEASUREMENTS, TORQUES, Grid, outputs, recorded

try:
    import dualarm_native
except ImportError:  # the wheel is not installed: the fmpy master only
    dualarm_native = None

MASTERS = ("native", "fmpy")
# fmpy's setter of a type -> the extension's set call.
_KINDS = {"setReal": "real", "setFloat64": "real", "setInteger": "int32", "setInt32": "int32",
          "setInt64": "int64", "setBoolean": "bool"}
# What fmpy raises when an instantiate call returns NULL, per FMI version.
_NOT_INSTANTIATED = {2: "Failed to instantiate model", 3: "Failed to instantiate FMU"}


def available() -> bool:
    return dualarm_native is not None


def require():
    if dualarm_native is None:
        raise RuntimeError("the native master needs the extension module dualarm_native (the wheel of "
                           "host/python, built with maturin: `source scripts/env.sh; setup_python`); "
                           "or run with --master fmpy")
    return dualarm_native


class NativeLoop:
    """`ClosedLoop`'s run on the native host: the same arguments, the same Result."""

    def __init__(self, loop: ClosedLoop):
        self.plant = loop.plant
        self.controller = loop.controller
        self.laws = loop.laws
        self.pair = require().Pair(loop.plant.dir, loop.controller.dir)
        self.fmi = self.pair.fmi

    def plan(self, grid: Grid, stop_time: float, plant_parameters, controller_parameters, plant_outputs,
             controller_outputs, logging: bool) -> dict:
        """The plan of one run (see `fmu_host::run_plan::Plan`)."""
        p, c = self.plant, self.controller
        plan = {"start_time": grid.start_time, "stop_time": stop_time,
                "step": grid.step, "n_steps": grid.n_steps,
                "plant_out": [p.vr(n) for n in plant_outputs],
                "controller_in": [c.vr(n) for n in MEASUREMENTS],
                "controller_out": [c.vr(n) for n in controller_outputs],
                "plant_u": [p.vr(n) for n in TORQUES],
                "plant_grasp": p.vr(GRASP), "controller_grasp": c.vr(GRASP)}
        for side, unpacked, params in (("plant", p, plant_parameters), ("controller", c, controller_parameters)):
            categories = messages.failure_categories(unpacked.md) if logging else []
            plan[f"{side}_categories"] = categories or None
            plan[f"{side}_sets"] = [(_KINDS[setter], vrs, vals)
                                    for setter, vrs, vals in set_calls(unpacked.variables, params or {}, unpacked.api)]
        return plan

    def run(
        self,
        stop_time: float = facts.PAPER["stop_time"],
        step: float = facts.PAPER["step"],
        plant_parameters: dict | None = None,
        controller_parameters: dict | None = None,
        record_plant=(),
        record_controller=(),
        start_time: float = 0.0,
        calls: str = "raw",
        logger=None,
    ) -> Result:
        """`ClosedLoop.run` (`calls` is accepted and ignored: the host makes the raw calls)."""
        grid = Grid.of(start_time, stop_time, step)
        plant_outputs, controller_outputs = outputs(record_plant, record_controller)
        plan = self.plan(grid, stop_time, plant_parameters, controller_parameters, plant_outputs,
                         controller_outputs, logger is not None)
        rec_p, rec_c, said, failure = self.pair.run(plan)
        for instance, status, category, text in said:
            if logger is not None:
                logger.sink(instance, status, category, text)
            else:  # as fmpy's default logger, which prints
                print(f"[{instance}] {text}")
        if failure is not None:
            raise self.exception(*failure)
        values = recorded(plant_outputs, controller_outputs, rec_p, rec_c)
        return result(self, grid, values, plant_parameters, controller_parameters)

    def exception(self, instance: str, function: str, status: int, stage: str, t: float) -> Exception:
        """What the fmpy master raises for this failed call."""
        if stage == "instantiate":
            return Exception(_NOT_INSTANTIATED[self.fmi])
        if stage == "loop":
            return failed(function, status, instance)
        if stage == "stopped":
            return stopped(self.plant.api.functions[4], 0, instance, t)
        return FMICallException(function=function, status=status)


def of(loop: ClosedLoop, master: str):
    """`loop` on `master`: "fmpy" (itself) or "native"."""
    if master not in MASTERS:
        raise ValueError(f"master = {master!r}: must be one of {', '.join(MASTERS)}")
    return NativeLoop(loop) if master == "native" else loop
