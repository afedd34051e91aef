"""The sampled controller of the Model Exchange loop, and the values the two FMUs exchange at each sample.

The controller computes its torques and grasp at the samples t_k from the measurements at t_k
and holds them until t_k+1. As Model Exchange (``EventController``) that is a time event of the
controller every sample period (its parameter `SAMPLE_PERIOD`): Event Mode, the measurements set,
the event iteration, the outputs read. A controller FMU that offers Co-Simulation only
(``SteppedController``) is stepped at the same instants as the CS master steps it: the
measurements at t_k set, doStep(t_k-1, h), the outputs read; the plant is Model Exchange all the
same. Either way row k of the recording holds the values of sample k.
"""

from __future__ import annotations

import numpy as np

from .. import facts
from .fmus import Instance, Unpacked
from .me_instance import DOUBLES, ModelInstance
from .wiring import Wiring

# The ME controller's sample period (s): its laws run at time events this far apart, as the CS
# controller's at each communication step.
SAMPLE_PERIOD = "sample.period"


def _row(record: np.ndarray, k: int):
    return record[k].ctypes.data_as(DOUBLES)


class Exchange:
    """The values passed between the FMUs, by the wiring's value references, through the
    version's get and set calls (fmpy's wrappers, which check each status); `controller` is an
    FMU2Model / FMU3Model or an FMU2Slave / FMU3Slave."""

    def __init__(self, plant: ModelInstance, controller, wiring: Wiring):
        self.p, self.c, self.w = plant.model, controller, wiring
        P = plant.api
        self.setr, self.getr, self.setb, self.getb = P.functions[:4]
        self.args = P.value_args

    def _call(self, fmu, function, refs, values):
        getattr(fmu, function)(*self.args(fmu.component, refs, len(refs), values))

    def plant_outputs(self, k: int):
        w = self.w
        self._call(self.p, self.getr, w.plant_out_vr, _row(w.plant_record, k))

    def to_controller(self, k: int):
        w = self.w
        self._call(self.c, self.setr, w.controller_in_vr, _row(w.plant_record, k))

    def controller_outputs(self, k: int):
        w = self.w
        self._call(self.c, self.getr, w.controller_out_vr, _row(w.controller_record, k))
        self._call(self.c, self.getb, w.controller_grasp_vr, w.grasp)

    def to_plant(self, k: int):
        w = self.w
        self._call(self.p, self.setr, w.plant_u_vr, _row(w.controller_record, k))
        self._call(self.p, self.setb, w.plant_grasp_vr, w.grasp)


class EventController:
    """A Model Exchange controller without continuous states: a time event per sample."""

    interface = "me"

    def __init__(self, unpacked: Unpacked, logger=None):
        self.inst = ModelInstance(unpacked, "controller", logger=logger)
        self.fmu = self.inst.model

    def parameters(self, values: dict | None, step: float) -> dict:
        """`values` with the sample period the run's step (unless `values` set it)."""
        return {SAMPLE_PERIOD: step, **(values or {})}

    def start(self, io: Exchange):
        """From Initialization Mode (the measurements at the start set): the event iteration at
        the start time, the first outputs read (row 0)."""
        self.fmu.exitInitializationMode()
        self.inst.initialized = True
        self.inst.event_iteration()
        io.controller_outputs(0)
        self.fmu.enterContinuousTimeMode()

    def sample(self, io: Exchange, k: int, t: float, previous: float, step: float):
        """Sample k at time t (the one before at `previous`, `step` apart): its time event with
        the measurements of row k."""
        if self.inst.next_event is None or not facts.same_instant(self.inst.next_event, t):
            raise RuntimeError(f"controller: its next sample is at {self.inst.next_event}, the run's next "
                               f"communication point at {t}: {SAMPLE_PERIOD} must be the run's step")
        self.fmu.setTime(t)
        self.fmu.enterEventMode()
        io.to_controller(k)
        self.inst.event_iteration()
        io.controller_outputs(k)
        self.fmu.enterContinuousTimeMode()

    def close(self):
        self.inst.close()


class SteppedController:
    """A Co-Simulation controller, stepped from sample to sample."""

    interface = "cs"

    def __init__(self, unpacked: Unpacked, logger=None):
        self.inst = Instance(unpacked, "controller", logger=logger)
        self.fmu = self.inst.slave

    def parameters(self, values: dict | None, step: float) -> dict:
        return dict(values or {})

    def start(self, io: Exchange):
        self.fmu.exitInitializationMode()
        self.inst.initialized = True
        io.controller_outputs(0)

    def sample(self, io: Exchange, k: int, t: float, previous: float, step: float):
        io.to_controller(k)
        done = self.fmu.doStep(previous, step)
        if isinstance(done, tuple) and done[1]:  # FMI 3.0: terminateSimulation
            raise RuntimeError(f"controller: the FMU asked to terminate the simulation at t = {t}")
        io.controller_outputs(k)

    def close(self):
        self.inst.close()


def controller(unpacked: Unpacked, logger=None):
    """The controller's ME driver if its FMU offers Model Exchange, else its CS one."""
    if unpacked.md.modelExchange is not None:
        return EventController(unpacked, logger)
    return SteppedController(unpacked, logger)
