"""A Model Exchange master for the dual-arm FMUs: the plant integrated by a solver between the sampled controller's events.

The same closed loop as the Co-Simulation master (``master``), with the same Result: the plant's
continuous states are integrated by CVODE (or fixed-step RK4 or Euler, ``solvers``) from one
sample of the controller to the next, with the controller's torques held; the controller is a
sampled-data FMU (``sampled``: Model Exchange with a time event per sample, or, for an FMU
without Model Exchange, Co-Simulation stepped at the samples). At each sample t_k, as the CS
master at its communication point: the plant's measurements at t_k go to the controller, which
computes the torques and grasp for [t_k, t_k+1), which go to the plant; row k of the recording
holds both FMUs' outputs after that event.

The ME protocol of FMI 2.0 (3.2.3) and 3.0 ("Model Exchange" state machine), the same for both
through the version adapters (``versions``): exitInitializationMode leads to Event Mode, where
newDiscreteStates / updateDiscreteStates is called until the FMU asks for no other round; then
Continuous-Time Mode, where the solver sets the time and the states and reads the derivatives
and event indicators; completedIntegratorStep after every interval the solver integrated. The
plant enters Event Mode at each sample, at a time event it announced (nextEventTime: its
disturbance samples, the load-mass step), at a state event the solver found (a root of its event
indicator: the contact-force branch) and when completedIntegratorStep asks for it; after each
event the solver restarts, since inputs and states may jump there. A plant event between samples
involves the plant only: the controller's outputs are held and its inputs read at its samples.
"""

from __future__ import annotations

from contextlib import ExitStack

from .. import facts
from . import messages, sampled, solvers
from .master import ClosedLoop, Result
from .me_instance import ModelInstance
from .wiring import Grid, Wiring

INTERFACES = ("cs", "me")


class ModelExchangeLoop:
    """The closed loop of a ClosedLoop's FMU pair with the plant as Model Exchange: `run` takes
    the CS loop's arguments and gives its Result; the solver is chosen here."""

    def __init__(self, loop: ClosedLoop, solver: str = "cvode", rtol: float = 1e-10, solver_step: float = 1e-4,
                 jacobian: str = solvers.JACOBIAN):
        if solver not in solvers.SOLVERS:
            raise ValueError(f"solver = {solver!r}: must be one of {', '.join(solvers.SOLVERS)}")
        if jacobian not in solvers.JACOBIANS:
            raise ValueError(f"jacobian = {jacobian!r}: must be one of {', '.join(solvers.JACOBIANS)}")
        self.plant, self.controller, self.laws = loop.plant, loop.controller, loop.laws
        self.solver, self.rtol, self.solver_step, self.jacobian = solver, rtol, solver_step, jacobian
        self.stats: dict = {}  # the last run's counts: solver steps and evaluations, events by kind

    def run(self, stop_time: float = facts.PAPER["stop_time"], step: float = facts.PAPER["step"],
            plant_parameters: dict | None = None, controller_parameters: dict | None = None,
            record_plant=(), record_controller=(), start_time: float = 0.0, calls: str = "fmpy",
            logger=None) -> Result:
        """As ClosedLoop.run (`calls` is ignored: every call goes through fmpy's wrappers)."""
        grid = Grid.of(start_time, stop_time, step)
        wiring = Wiring.build(self.plant, self.controller, record_plant, record_controller, grid.n_steps)
        with ExitStack() as stack:
            plant = ModelInstance(self.plant, "plant", logger=logger)
            stack.callback(plant.close)
            ctrl = sampled.controller(self.controller, logger=logger)
            stack.callback(ctrl.close)
            controller_parameters = ctrl.parameters(controller_parameters, step)
            for inst, fmu, params in ((plant, plant.model, plant_parameters),
                                      (ctrl.inst, ctrl.fmu, controller_parameters)):
                if logger is not None:
                    messages.report_failures(fmu, inst.unpacked.md)
                inst.api.enter_initialization(fmu, start_time, stop_time)
                if params:
                    inst.set(params)
            self._simulate(plant, ctrl, grid, sampled.Exchange(plant, ctrl.fmu, wiring), stack)
        return Result(time=grid.times(), values=wiring.recorded(),
                      plant_parameters=self.plant.parameters(plant_parameters),
                      controller_parameters=self.controller.parameters(controller_parameters))

    def _simulate(self, plant: ModelInstance, ctrl, grid: Grid, io: sampled.Exchange, stack: ExitStack):
        times = grid.times()
        # The start: the plant's initial outputs to the controller, the controller's first
        # torques and grasp to the plant, the plant's event iteration at the start time.
        plant.model.exitInitializationMode()
        plant.initialized = True
        io.plant_outputs(0)
        io.to_controller(0)
        ctrl.start(io)
        self._plant_event_end(plant, io, 0)
        solver = solvers.make(self.solver, plant.ode(), times[0], plant.x, rtol=self.rtol, step=self.solver_step,
                              jacobian=self.jacobian)
        stack.callback(solver.close)
        events = {"sample": grid.n_steps, "time": 0, "state": 0, "step": 0}
        for k in range(1, grid.n_steps + 1):
            t_sample = times[k]
            t = times[k - 1]
            while not facts.same_instant(t, t_sample):
                t, kind = self._integrate(plant, solver, t_sample)
                if kind is not None:
                    events[kind] += 1
                    plant.model.enterEventMode()
                    plant.event_iteration()
                    plant.model.enterContinuousTimeMode()
                    solver.reset(t)
            # The sample: both FMUs' event at t_sample.
            plant.model.setTime(t_sample)
            plant.set_states()
            plant.model.enterEventMode()
            io.plant_outputs(k)
            ctrl.sample(io, k, t_sample, times[k - 1], grid.step)
            self._plant_event_end(plant, io, k)
            solver.reset(t_sample)
        solver.close()
        self.stats = {"solver": self.solver, "steps": solver.steps, "evaluations": solver.evaluations,
                      "jacobians": solver.jacobians,
                      **{f"{kind} events": n for kind, n in events.items()}}

    @staticmethod
    def _integrate(plant: ModelInstance, solver, t_sample: float):
        """One interval of the solver towards t_sample, stopping at the plant's next time event;
        (the time reached, the kind of plant event there or None)."""
        nxt = plant.next_event
        time_event = nxt is not None and nxt < t_sample and not facts.same_instant(nxt, t_sample)
        end = nxt if time_event else t_sample
        t, root = solver.advance(end)
        plant.model.setTime(t)
        plant.set_states()
        enter, terminate = plant.model.completedIntegratorStep()
        if terminate:
            raise RuntimeError(f"plant: the FMU asked to terminate the simulation at t = {t}")
        if facts.same_instant(t, t_sample):
            return t_sample, None  # the sample's event follows
        if root:
            return t, "state"
        if time_event and facts.same_instant(t, end):
            return t, "time"
        return t, "step" if enter else None

    @staticmethod
    def _plant_event_end(plant: ModelInstance, io: sampled.Exchange, k: int):
        """The controller's torques and grasp to the plant (in Event Mode), its event iteration,
        its outputs recorded in row k, back to Continuous-Time Mode."""
        io.to_plant(k)
        plant.event_iteration()
        io.plant_outputs(k)
        plant.model.enterContinuousTimeMode()


def load(loop: ClosedLoop, interface: str = "cs", **solver_options):
    """The loop itself (`interface` "cs"; `solver_options` are then unused) or its Model Exchange
    master ("me") with ModelExchangeLoop's `solver_options`."""
    if interface == "cs":
        return loop
    if interface == "me":
        return ModelExchangeLoop(loop, **solver_options)
    raise ValueError(f"interface = {interface!r}: must be 'cs' or 'me'")
