"""A Model Exchange master for the dual-arm FMUs: the plant integrated by a solver between the sampled controller's events.

The same closed loop as the Co-Simulation master (``master``), with the same Result: the
controller is a sampled-data FMU without continuous states whose laws run at time events every
sample period (its parameter `SAMPLE_PERIOD`, set to the run's step); the plant's continuous
states are integrated by CVODE (or fixed-step RK4 or Euler, ``solvers``) from one sample to the
next, with the controller's torques held. At each sample t_k, as the CS master at its
communication point: the plant's measurements at t_k go to the controller, whose event computes
the torques and grasp for [t_k, t_k+1), which go to the plant; row k of the recording holds both
FMUs' outputs after that event.

The ME protocol of FMI 2.0 (3.2.3) and 3.0 ("Model Exchange" state machine), the same for both
through the version adapters (``versions``): exitInitializationMode leads to Event Mode, where
newDiscreteStates / updateDiscreteStates is called until no FMU asks for another round; then
Continuous-Time Mode, where the solver sets the time and the states and reads the derivatives
and event indicators; completedIntegratorStep after every interval the solver integrated. An
event is entered at a sample, at a time event the plant announced (nextEventTime: its
disturbance samples, the load-mass step), at a state event the solver found (a root of an event
indicator: the contact-force branch) or when completedIntegratorStep asks for one; after it the
solver restarts, since inputs and states may jump. A plant event between samples involves the
plant only: the controller's outputs are held and its inputs read only at its samples.
"""

from __future__ import annotations

import ctypes
from contextlib import ExitStack

import numpy as np

from .. import facts
from . import messages, solvers
from .fmus import Unpacked, set_values
from .master import ClosedLoop, Result
from .wiring import Grid, Wiring

# The controller's sample period (s): the CS controller's law runs at each communication step,
# the ME controller's at time events this far apart.
SAMPLE_PERIOD = "sample_period"
# The most rounds of one event iteration (an FMU that keeps asking is refused).
MAX_ROUNDS = 100
_DOUBLES = ctypes.POINTER(ctypes.c_double)


class ModelInstance:
    """One Model Exchange instance (fmpy's FMU2Model or FMU3Model) of an unpacked FMU, with its
    continuous states and event indicators as C arrays and typed, name-based setting."""

    def __init__(self, unpacked: Unpacked, name: str, logger=None, logging_on: bool = False):
        md = unpacked.md
        if md.modelExchange is None:
            raise ValueError(f"{md.modelName} ({unpacked.path}) offers no Model Exchange interface")
        self.unpacked, self.api, self.name = unpacked, unpacked.api, name
        self.model = self.api.model_class(guid=md.guid, unzipDirectory=unpacked.dir,
                                          modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self.instantiated = self.initialized = False
        self.api.instantiate_model(self.model, name, logging_on, logger)
        self.instantiated = True
        self.nx, self.nz = md.numberOfContinuousStates, md.numberOfEventIndicators
        self.x = np.zeros(self.nx)
        self.px = self.x.ctypes.data_as(_DOUBLES)
        self.next_event: float | None = None

    def set(self, values):
        set_values(self.model, self.unpacked.variables, values, self.api)

    def get_states(self):
        if self.nx:
            self.model.getContinuousStates(self.px, self.nx)

    def set_states(self):
        if self.nx:
            self.model.setContinuousStates(self.px, self.nx)

    def nominals(self) -> np.ndarray:
        out = np.ones(self.nx)
        if self.nx:
            self.model.getNominalsOfContinuousStates(out.ctypes.data_as(_DOUBLES), self.nx)
        return out

    def ode(self) -> solvers.Ode:
        """The instance's states as an ODE for the solvers (it must be in Continuous-Time Mode)."""
        m, api, nx, nz = self.model, self.api, self.nx, self.nz

        def derivatives(t, x, dx):
            m.setTime(t)
            m.setContinuousStates(x, nx)
            api.get_derivatives(m, dx, nx)

        def indicators(t, x, z):
            m.setTime(t)
            if nx:
                m.setContinuousStates(x, nx)
            m.getEventIndicators(z, nz)

        return solvers.Ode(nx, nz, derivatives, indicators, self.nominals())

    def event_iteration(self):
        """newDiscreteStates / updateDiscreteStates until the FMU asks for no other round; keeps
        its next time event and reads the states back (an event may reset them)."""
        for _ in range(MAX_ROUNDS):
            again, terminate, _changed, self.next_event = self.api.update_discrete_states(self.model)
            if terminate:
                raise RuntimeError(f"{self.name}: the FMU asked to terminate the simulation")
            if not again:
                self.get_states()
                return
        raise RuntimeError(f"{self.name}: the event iteration did not settle in {MAX_ROUNDS} rounds")

    def close(self):
        """Terminates (if initialized) and frees the instance; safe to call twice."""
        if self.instantiated:
            try:
                if self.initialized:
                    self.model.terminate()
            finally:
                self.model.freeInstance()
                self.instantiated = False


class Exchange:
    """The values passed between the FMUs, by the wiring's value references, through the
    version's get and set calls (fmpy's wrappers, which check each status)."""

    def __init__(self, plant: ModelInstance, ctrl: ModelInstance, wiring: Wiring):
        self.p, self.c, self.w = plant.model, ctrl.model, wiring
        P = plant.api
        self.getr, self.setr, self.setb, self.getb = (P.functions[i] for i in (1, 0, 2, 3))
        self.args = P.value_args

    def _call(self, model, function, refs, values):
        getattr(model, function)(*self.args(model.component, refs, len(refs), values))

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


def _row(record: np.ndarray, k: int):
    return record[k].ctypes.data_as(_DOUBLES)


class ModelExchangeLoop:
    """The closed loop of a ClosedLoop's FMU pair, through their Model Exchange interfaces: `run`
    takes the CS loop's arguments (and gives its Result) plus the solver's."""

    def __init__(self, loop: ClosedLoop, solver: str = "cvode", rtol: float = 1e-10, solver_step: float = 1e-4):
        if solver not in solvers.SOLVERS:
            raise ValueError(f"solver = {solver!r}: must be one of {', '.join(solvers.SOLVERS)}")
        self.plant, self.controller, self.laws = loop.plant, loop.controller, loop.laws
        self.solver, self.rtol, self.solver_step = solver, rtol, solver_step
        self.stats: dict = {}  # the last run's solver counts: steps, evaluations, events

    def run(self, stop_time: float = facts.PAPER["stop_time"], step: float = facts.PAPER["step"],
            plant_parameters: dict | None = None, controller_parameters: dict | None = None,
            record_plant=(), record_controller=(), start_time: float = 0.0, calls: str = "fmpy",
            logger=None) -> Result:
        """As ClosedLoop.run (`calls` is ignored: every call goes through fmpy's wrappers)."""
        grid = Grid.of(start_time, stop_time, step)
        wiring = Wiring.build(self.plant, self.controller, record_plant, record_controller, grid.n_steps)
        controller_parameters = dict(controller_parameters or {})
        controller_parameters.setdefault(SAMPLE_PERIOD, step)
        with ExitStack() as stack:
            plant = ModelInstance(self.plant, "plant", logger=logger)
            stack.callback(plant.close)
            ctrl = ModelInstance(self.controller, "controller", logger=logger)
            stack.callback(ctrl.close)
            for inst, params in ((plant, plant_parameters), (ctrl, controller_parameters)):
                if logger is not None:
                    messages.report_failures(inst.model, inst.unpacked.md)
                inst.api.enter_initialization(inst.model, start_time, stop_time)
                if params:
                    inst.set(params)
            self._simulate(plant, ctrl, grid, Exchange(plant, ctrl, wiring), stack)
        return Result(time=grid.times(), values=wiring.recorded(),
                      plant_parameters=self.plant.parameters(plant_parameters),
                      controller_parameters=self.controller.parameters(controller_parameters))

    def _simulate(self, plant: ModelInstance, ctrl: ModelInstance, grid: Grid, io: Exchange, stack: ExitStack):
        times = grid.times()
        # Initialization: the plant's initial outputs to the controller, its first torques and
        # grasp to the plant, each FMU's event iteration at the start time.
        plant.model.exitInitializationMode()
        plant.initialized = True
        io.plant_outputs(0)
        io.to_controller(0)
        ctrl.model.exitInitializationMode()
        ctrl.initialized = True
        self._sample(plant, ctrl, io, 0, times[0], entered=True)
        plant.get_states()
        solver = solvers.make(self.solver, plant.ode(), times[0], plant.x, rtol=self.rtol, step=self.solver_step)
        stack.callback(solver.close)
        events = {"sample": grid.n_steps, "time": 0, "state": 0, "step": 0}
        for k in range(1, grid.n_steps + 1):
            t_sample = times[k]
            self._check_sample(ctrl, t_sample)
            t = times[k - 1]
            while not facts.same_instant(t, t_sample):
                nxt = plant.next_event
                end = t_sample if nxt is None or nxt > t_sample or facts.same_instant(nxt, t_sample) else nxt
                t, root = solver.advance(end)
                plant.model.setTime(t)
                plant.set_states()
                enter, terminate = plant.model.completedIntegratorStep()
                if terminate:
                    raise RuntimeError(f"plant: the FMU asked to terminate the simulation at t = {t}")
                if facts.same_instant(t, t_sample):
                    break  # the sample's event follows, for both FMUs
                if root:
                    kind = "state"
                elif end == nxt and facts.same_instant(t, end):
                    kind = "time"
                elif enter:
                    kind = "step"
                else:
                    continue
                events[kind] += 1
                plant.model.enterEventMode()
                plant.event_iteration()
                plant.model.enterContinuousTimeMode()
                solver.reset(t)
            plant.model.setTime(t_sample)
            plant.set_states()
            plant.model.enterEventMode()
            ctrl.model.setTime(t_sample)
            ctrl.model.enterEventMode()
            self._sample(plant, ctrl, io, k, t_sample)
            solver.reset(t_sample)
        solver.close()
        self.stats = {"solver": self.solver, "steps": solver.steps, "evaluations": solver.evaluations,
                      **{f"{kind} events": n for kind, n in events.items()}}

    @staticmethod
    def _sample(plant: ModelInstance, ctrl: ModelInstance, io: Exchange, k: int, t: float, entered=False):
        """The event at sample k (both FMUs in Event Mode): measurements to the controller, its
        event iteration, torques and grasp to the plant, its event iteration, both outputs
        recorded in row k, both to Continuous-Time Mode."""
        if not entered:
            io.plant_outputs(k)
            io.to_controller(k)
        ctrl.event_iteration()
        io.controller_outputs(k)
        io.to_plant(k)
        plant.event_iteration()
        io.plant_outputs(k)
        ctrl.model.enterContinuousTimeMode()
        plant.model.enterContinuousTimeMode()

    @staticmethod
    def _check_sample(ctrl: ModelInstance, t: float):
        if ctrl.next_event is None or not facts.same_instant(ctrl.next_event, t):
            raise RuntimeError(f"controller: its next sample is at {ctrl.next_event}, the run's next "
                               f"communication point at {t}: {SAMPLE_PERIOD} must be the run's step")


def load(loop: ClosedLoop, interface: str = "cs", **solver_options):
    """The loop itself (`interface` "cs"; `solver_options` are then unused) or its Model Exchange
    master ("me") with ModelExchangeLoop's `solver_options`."""
    if interface == "cs":
        return loop
    if interface == "me":
        return ModelExchangeLoop(loop, **solver_options)
    raise ValueError(f"interface = {interface!r}: must be 'cs' or 'me'")


INTERFACES = ("cs", "me")
