"""A Gauss-Seidel co-simulation master for the dual-arm FMUs on fmpy's FMU2Slave or FMU3Slave.

The plant steps first, then the controller: after ``plant.doStep(t, h)`` the plant's outputs are
its values at t + h; the controller takes them as its measurement at t + h, steps, and publishes
the torques for t + h, which the plant uses over its next step. Because the controller's outputs
have no direct feedthrough (they change only in doStep), this order adds no delay.

FMI call rules followed here: each FMU's outputs are read after its doStep and before its
inputs are set again (never get-after-set without a step), every status is checked (fmpy raises
on Error and worse), and every instance is terminated and freed, also on error. The pair is of
one FMI version, 2.0 or 3.0 (`load_pair`'s `fmi`), whose adapter (``versions``) makes the calls.

The per-step loop calls the FMUs' C functions directly (``calls="raw"``, the default) or goes
through fmpy's wrappers (``calls="fmpy"``): see ``loops``. The FMUs' connections are built once
per run (``wiring.Wiring``) and the loops bind them to locals before they step.
"""

from __future__ import annotations

import os
import shutil
from contextlib import ExitStack
from dataclasses import dataclass, field

import numpy as np

from .. import facts
from . import messages
from .fmus import CONTROLLER, PLANT, Instance, Unpacked, fmu_folder, fmu_path
from .loops import STEPPERS
from .wiring import Grid, Wiring


@dataclass
class Result:
    """Recorded trajectories: ``time`` and one array per recorded variable, with every parameter
    of each FMU as the run had it (set by the run, else the modelDescription's start value)."""

    time: np.ndarray
    values: dict = field(default_factory=dict)
    plant_parameters: dict = field(default_factory=dict)
    controller_parameters: dict = field(default_factory=dict)

    def __getitem__(self, name):
        return self.values[name]


def result(loop, grid: Grid, values: dict, plant_parameters: dict | None,
           controller_parameters: dict | None) -> Result:
    """The Result of a run of `loop` (its `plant` and `controller`, as a ClosedLoop has them)
    on `grid` that recorded `values`, given the parameters the run was asked to set."""
    return Result(
        time=grid.times(),
        values=values,
        plant_parameters=loop.plant.parameters(plant_parameters),
        controller_parameters=loop.controller.parameters(controller_parameters),
    )


def drain(stepper):
    """Runs a `ClosedLoop.steps` generator to its end and returns its Result."""
    while True:
        try:
            next(stepper)
        except StopIteration as done:
            return done.value


class ClosedLoop:
    """The plant and the controller wired in a loop, stepped Gauss-Seidel at a fixed step."""

    def __init__(self, plant: Unpacked, controller: Unpacked):
        if plant.api is not controller.api:
            raise ValueError(f"the plant is an FMI {plant.md.fmiVersion} FMU, the controller an FMI "
                             f"{controller.md.fmiVersion} one: a loop takes a pair of one version")
        self.plant = plant
        self.controller = controller
        # The control laws, item name -> value, from the controller's modelDescription; runs
        # name a law by its item ({"law": "SMC"}) and the instance sets its value.
        self.laws = controller.enumeration("law")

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
        """Runs the closed loop from `start_time` to `stop_time` at `step` and returns what it
        recorded: the plant's `record_plant` and the controller's `record_controller` outputs
        (plus the measurements and torques) at every communication point. `logger`: a
        messages.Log both instances log to (default: fmpy's logger, which prints)."""
        return drain(self.steps(stop_time, step, plant_parameters, controller_parameters, record_plant,
                                record_controller, start_time, calls, logger=logger))

    def steps(
        self,
        stop_time: float = facts.PAPER["stop_time"],
        step: float = facts.PAPER["step"],
        plant_parameters: dict | None = None,
        controller_parameters: dict | None = None,
        record_plant=(),
        record_controller=(),
        start_time: float = 0.0,
        calls: str = "raw",
        block: int | None = None,
        logger=None,
    ):
        """`run` as a generator, to step several closed loops in turns: yields the number of
        steps taken, 0 once both FMUs are initialized and then after every `block` steps
        (default: all of them at once), and returns the Result. Closing it early frees the
        instances."""
        grid = Grid.of(start_time, stop_time, step, block)
        if calls not in STEPPERS:
            raise ValueError(f"calls = {calls!r}: must be 'raw' or 'fmpy'")
        wiring = Wiring.build(self.plant, self.controller, record_plant, record_controller, grid.n_steps)

        with ExitStack() as stack:
            plant = Instance(self.plant, "plant", logger=logger)
            stack.callback(plant.close)
            ctrl = Instance(self.controller, "controller", logger=logger)
            stack.callback(ctrl.close)
            for inst, params in ((plant, plant_parameters), (ctrl, controller_parameters)):
                if logger is not None:
                    messages.report_failures(inst.slave, inst.unpacked.md)
                inst.api.enter_initialization(inst.slave, start_time, stop_time)
                if params:
                    inst.set(params)
            yield from STEPPERS[calls](plant, ctrl, grid, wiring)

        return result(self, grid, wiring.recorded(), plant_parameters, controller_parameters)


def load_pair(directory: str | None = None, fmus: str | None = None, fmi: int = 2) -> ClosedLoop:
    """The packaged plant and controller of the folder `fmus` (default: that of FMI version
    `fmi`, `fmus.fmu_folder`), extracted into `directory` (default: a temporary one)."""
    fmus = fmu_folder(fmi) if fmus is None else fmus
    return ClosedLoop(
        Unpacked(fmu_path(PLANT, folder=fmus), directory and os.path.join(directory, PLANT)),
        Unpacked(fmu_path(CONTROLLER, folder=fmus), directory and os.path.join(directory, CONTROLLER)),
    )


def cleanup(loop: ClosedLoop):
    for u in (loop.plant, loop.controller):
        shutil.rmtree(u.dir, ignore_errors=True)


__all__ = ["ClosedLoop", "Result", "drain", "load_pair", "cleanup"]
