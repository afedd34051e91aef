"""A Gauss-Seidel co-simulation master for the dual-arm FMUs on fmpy's FMU2Slave.

The plant steps first, then the controller: after ``plant.doStep(t, h)`` the plant's outputs are
its values at t + h; the controller takes them as its measurement at t + h, steps, and publishes
the torques for t + h, which the plant uses over its next step. Because the controller's outputs
have no direct feedthrough (they change only in doStep), this order adds no delay.

FMI 2.0 call rules followed here: each FMU's outputs are read after its doStep and before its
inputs are set again (never get-after-set without a step), every status is checked (fmpy raises
on fmi2Error and worse), and every instance is terminated and freed, also on error.

The per-step loop calls the FMUs' C functions directly (``calls="raw"``, the default): private
ctypes function objects that convert no argument, every argument a ctypes object built once (the
time and the two row pointers are updated in place), and the plant and controller writing their
outputs straight into the rows of the recording arrays, which are also the next calls' inputs
(the measurements and torques come first in each row). Every status is checked as fmpy checks
it: anything above fmi2Warning raises FMICallException.
``calls="fmpy"`` runs the same call sequence through fmpy's wrappers (two Python calls and a
status check around each C call, plus a NumPy copy per recorded row): it is kept to measure
the difference (benchmarks/fmpy_loop.py).
"""

from __future__ import annotations

import ctypes
import os
import shutil
from contextlib import ExitStack
from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2True

from . import facts

PLANT = "DualArmPlant"
CONTROLLER = "DualArmController"

# The wiring of the closed loop, by name: plant output -> controller input, and back.
MEASUREMENTS = [f"theta[{j}]" for j in range(1, 5)] + [f"omega[{j}]" for j in range(1, 5)]
TORQUES = [f"u[{j}]" for j in range(1, 5)]


def fmu_dir() -> str:
    """The folder holding the packaged FMUs (`facts.fmu_dir`)."""
    return str(facts.fmu_dir())


def fmu_path(name: str) -> str:
    path = os.path.join(fmu_dir(), f"{name}.fmu")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path} not found: build it with `cargo run --release -p packaging`")
    return path


class Unpacked:
    """An FMU extracted once, reusable by many instances (and processes)."""

    def __init__(self, path: str, directory: str | None = None):
        self.path = path
        self.md = read_model_description(path)
        self.dir = extract(path, unzipdir=directory)
        self.variables = {v.name: v for v in self.md.modelVariables}

    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise KeyError(f"{self.md.modelName} has no variable named {name!r}") from None

    def type_of(self, name: str) -> str:
        return self.variables[name].type


def _array(ctype, values):
    return (ctype * len(values))(*values)


# fmi2Warning: fmpy raises on any status above it, and so does the raw loop.
_WARNING = 1
RAW_FUNCTIONS = ("fmi2SetReal", "fmi2GetReal", "fmi2SetBoolean", "fmi2GetBoolean", "fmi2DoStep")


def raw_functions(slave: FMU2Slave) -> tuple:
    """fmi2SetReal, fmi2GetReal, fmi2SetBoolean, fmi2GetBoolean and fmi2DoStep of `slave`'s
    library as private ctypes function objects (fmpy's own keep their types) without argtypes:
    ctypes then skips converting each argument (about a third of a call's cost), so every
    argument must already be a ctypes object of the C type: c_void_p for the instance and
    pointers, c_size_t, c_double, c_int, or an array for a pointer to its elements."""
    functions = []
    for name in RAW_FUNCTIONS:
        f = slave.dll[name]  # indexing gives a new object, unlike attribute access
        f.restype = ctypes.c_int
        functions.append(f)
    return tuple(functions)


def failed(function: str, status: int, instance: str):
    """The exception fmpy raises for a failed call, naming the instance."""
    e = FMICallException(function=function, status=status)
    e.args = (f"{instance}: {e.args[0]}",)
    return e


class Instance:
    """One FMU2Slave instance with typed, name-based parameter setting."""

    def __init__(self, unpacked: Unpacked, name: str, logger=None, logging_on: bool = False):
        self.unpacked = unpacked
        self.slave = FMU2Slave(
            guid=unpacked.md.guid,
            unzipDirectory=unpacked.dir,
            modelIdentifier=unpacked.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.instantiated = False
        self.initialized = False
        self.slave.instantiate(loggingOn=logging_on, callbacks=logger)
        self.instantiated = True

    def set(self, values: dict):
        """Sets variables by name, each with the FMI type its description declares."""
        by_type: dict[str, tuple[list, list]] = {}
        for name, value in values.items():
            kind = self.unpacked.type_of(name)
            vrs, vals = by_type.setdefault(kind, ([], []))
            vrs.append(self.unpacked.vr(name))
            vals.append(value)
        for kind, (vrs, vals) in by_type.items():
            if kind == "Real":
                self.slave.setReal(vrs, [float(v) for v in vals])
            elif kind in ("Integer", "Enumeration"):
                self.slave.setInteger(vrs, [int(v) for v in vals])
            elif kind == "Boolean":
                self.slave.setBoolean(vrs, [bool(v) for v in vals])
            else:
                raise TypeError(f"cannot set {kind} variables")

    def get_real(self, names):
        return self.slave.getReal([self.unpacked.vr(n) for n in names])

    def close(self):
        """Terminates (if initialized) and frees the instance; safe to call twice."""
        if self.instantiated:
            try:
                if self.initialized:
                    self.slave.terminate()
            finally:
                self.slave.freeInstance()
                self.instantiated = False


@dataclass
class Result:
    """Recorded trajectories: ``time`` and one array per recorded variable."""

    time: np.ndarray
    values: dict = field(default_factory=dict)

    def __getitem__(self, name):
        return self.values[name]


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
        self.plant = plant
        self.controller = controller

    def run(
        self,
        stop_time: float = 5.0,
        step: float = 1e-4,
        plant_parameters: dict | None = None,
        controller_parameters: dict | None = None,
        record_plant=(),
        record_controller=(),
        start_time: float = 0.0,
        calls: str = "raw",
    ) -> Result:
        """Runs the closed loop from `start_time` to `stop_time` at `step` and returns what it
        recorded: the plant's `record_plant` and the controller's `record_controller` outputs
        (plus the measurements and torques) at every communication point."""
        return drain(self.steps(stop_time, step, plant_parameters, controller_parameters, record_plant,
                                record_controller, start_time, calls))

    def steps(
        self,
        stop_time: float = 5.0,
        step: float = 1e-4,
        plant_parameters: dict | None = None,
        controller_parameters: dict | None = None,
        record_plant=(),
        record_controller=(),
        start_time: float = 0.0,
        calls: str = "raw",
        block: int | None = None,
    ):
        """`run` as a generator, to step several closed loops in turns: yields the number of
        steps taken, 0 once both FMUs are initialized and then after every `block` steps
        (default: all of them at once), and returns the Result. Closing it early frees the
        instances."""
        n_steps = int(round((stop_time - start_time) / step))
        if n_steps <= 0 or not facts.same_instant(start_time + n_steps * step, stop_time):
            raise ValueError(f"stop_time - start_time = {stop_time - start_time} is not a multiple of step = {step}")
        if calls not in ("raw", "fmpy"):
            raise ValueError(f"calls = {calls!r}: must be 'raw' or 'fmpy'")
        block = n_steps if block is None else block
        if block < 1:
            raise ValueError(f"block = {block}: must be at least 1")
        record_plant = list(record_plant)
        record_controller = list(record_controller)
        P, C = self.plant, self.controller

        # Value references and buffers, built once. The measurements lead the plant's outputs
        # and the torques the controller's, so an output row is also the other FMU's inputs.
        plant_out_names = MEASUREMENTS + [n for n in record_plant if n not in MEASUREMENTS]
        ctrl_out_names = TORQUES + [n for n in record_controller if n not in TORQUES]
        p_out_vr = _array(ctypes.c_uint, [P.vr(n) for n in plant_out_names])
        p_out = (ctypes.c_double * len(plant_out_names))()
        c_in_vr = _array(ctypes.c_uint, [C.vr(n) for n in MEASUREMENTS])
        c_out_vr = _array(ctypes.c_uint, [C.vr(n) for n in ctrl_out_names])
        c_out = (ctypes.c_double * len(ctrl_out_names))()
        p_u_vr = _array(ctypes.c_uint, [P.vr(n) for n in TORQUES])
        c_grasp_vr = _array(ctypes.c_uint, [C.vr("grasp")])
        p_grasp_vr = _array(ctypes.c_uint, [P.vr("grasp")])
        grasp = (ctypes.c_int * 1)()

        rec_p = np.empty((n_steps + 1, len(plant_out_names)))
        rec_c = np.empty((n_steps + 1, len(ctrl_out_names)))

        with ExitStack() as stack:
            plant = Instance(P, "plant")
            stack.callback(plant.close)
            ctrl = Instance(C, "controller")
            stack.callback(ctrl.close)
            for inst, params in ((plant, plant_parameters), (ctrl, controller_parameters)):
                inst.slave.setupExperiment(startTime=start_time, stopTime=stop_time)
                inst.slave.enterInitializationMode()
                if params:
                    inst.set(params)
            ps, cs = plant.slave, ctrl.slave
            if calls == "raw":
                yield from self._loop_raw(
                    ps, cs, plant, ctrl, n_steps, block, start_time, step, rec_p, rec_c,
                    p_out_vr, c_in_vr, c_out_vr, p_u_vr, c_grasp_vr, p_grasp_vr, grasp,
                )
            else:
                yield from self._loop_fmpy(
                    ps, cs, plant, ctrl, n_steps, block, start_time, step, rec_p, rec_c,
                    p_out_vr, p_out, c_in_vr, c_out_vr, c_out, p_u_vr, c_grasp_vr, p_grasp_vr, grasp,
                )

        time = start_time + step * np.arange(n_steps + 1)
        values = {}
        for i, n in enumerate(plant_out_names):
            values[n] = rec_p[:, i]
        for i, n in enumerate(ctrl_out_names):
            values["ctrl." + n if n in values else n] = rec_c[:, i]
        return Result(time=time, values=values)

    @staticmethod
    def _loop_raw(ps, cs, plant, ctrl, n_steps, block, start_time, step, rec_p, rec_c,
                  p_out_vr, c_in_vr, c_out_vr, p_u_vr, c_grasp_vr, p_grasp_vr, grasp):
        """Exit initialization and step, through the C functions; outputs land in their rows.
        Yields the steps taken after the initialization and every `block` steps."""
        p_setr, p_getr, p_setb, _, p_step = raw_functions(ps)
        c_setr, c_getr, _, c_getb, c_step = raw_functions(cs)
        ptr, size = ctypes.c_void_p, ctypes.c_size_t
        pc, cc = ptr(ps.component), ptr(cs.component)
        n_p, n_c, n_m, n_u = (size(len(a)) for a in (p_out_vr, c_out_vr, c_in_vr, p_u_vr))
        one, h, yes = size(1), ctypes.c_double(step), ctypes.c_int(fmi2True)
        # Row k of a C-contiguous array starts at base + k * stride. The measurements lead the
        # plant's rows and the torques the controller's, so a row is also the next call's
        # input array; u, y and t are updated in place each step.
        rp, sp = rec_p.ctypes.data, rec_p.strides[0]
        rc, sc = rec_c.ctypes.data, rec_c.strides[0]
        u, y, t = ptr(rc), ptr(rp), ctypes.c_double(start_time)
        W = _WARNING

        ps.exitInitializationMode()
        plant.initialized = True
        if (s := p_getr(pc, p_out_vr, n_p, y)) > W:
            raise failed("fmi2GetReal", s, "plant")
        if (s := c_setr(cc, c_in_vr, n_m, y)) > W:
            raise failed("fmi2SetReal", s, "controller")
        cs.exitInitializationMode()
        ctrl.initialized = True
        if (s := c_getr(cc, c_out_vr, n_c, u)) > W:
            raise failed("fmi2GetReal", s, "controller")
        if (s := c_getb(cc, c_grasp_vr, one, grasp)) > W:
            raise failed("fmi2GetBoolean", s, "controller")
        yield 0

        for k0 in range(0, n_steps, block):
            for k in range(k0, min(k0 + block, n_steps)):
                t.value = start_time + k * step
                y.value = rp + (k + 1) * sp
                if (s := p_setr(pc, p_u_vr, n_u, u)) > W:
                    raise failed("fmi2SetReal", s, "plant")
                if (s := p_setb(pc, p_grasp_vr, one, grasp)) > W:
                    raise failed("fmi2SetBoolean", s, "plant")
                if (s := p_step(pc, t, h, yes)) > W:
                    raise failed("fmi2DoStep", s, "plant")
                if (s := p_getr(pc, p_out_vr, n_p, y)) > W:
                    raise failed("fmi2GetReal", s, "plant")
                if (s := c_setr(cc, c_in_vr, n_m, y)) > W:
                    raise failed("fmi2SetReal", s, "controller")
                if (s := c_step(cc, t, h, yes)) > W:
                    raise failed("fmi2DoStep", s, "controller")
                u.value = rc + (k + 1) * sc
                if (s := c_getr(cc, c_out_vr, n_c, u)) > W:
                    raise failed("fmi2GetReal", s, "controller")
                if (s := c_getb(cc, c_grasp_vr, one, grasp)) > W:
                    raise failed("fmi2GetBoolean", s, "controller")
            yield min(k0 + block, n_steps)

    @staticmethod
    def _loop_fmpy(ps, cs, plant, ctrl, n_steps, block, start_time, step, rec_p, rec_c,
                   p_out_vr, p_out, c_in_vr, c_out_vr, c_out, p_u_vr, c_grasp_vr, p_grasp_vr, grasp):
        """The same calls through fmpy's wrappers, copying each row from the output buffers."""
        n_p, n_c, n_m, n_u = len(p_out_vr), len(c_out_vr), len(c_in_vr), len(p_u_vr)
        view_p = np.ctypeslib.as_array(p_out)
        view_c = np.ctypeslib.as_array(c_out)
        ps.exitInitializationMode()
        plant.initialized = True
        ps.fmi2GetReal(ps.component, p_out_vr, n_p, p_out)
        cs.fmi2SetReal(cs.component, c_in_vr, n_m, p_out)
        cs.exitInitializationMode()
        ctrl.initialized = True
        cs.fmi2GetReal(cs.component, c_out_vr, n_c, c_out)
        cs.fmi2GetBoolean(cs.component, c_grasp_vr, 1, grasp)
        rec_p[0] = view_p
        rec_c[0] = view_c

        p_get, p_set, p_setb, p_step = ps.fmi2GetReal, ps.fmi2SetReal, ps.fmi2SetBoolean, ps.fmi2DoStep
        c_get, c_set, c_getb, c_step = cs.fmi2GetReal, cs.fmi2SetReal, cs.fmi2GetBoolean, cs.fmi2DoStep
        pc, cc = ps.component, cs.component
        yield 0
        for k0 in range(0, n_steps, block):
            for k in range(k0, min(k0 + block, n_steps)):
                t = start_time + k * step
                p_set(pc, p_u_vr, n_u, c_out)
                p_setb(pc, p_grasp_vr, 1, grasp)
                p_step(pc, t, step, fmi2True)
                p_get(pc, p_out_vr, n_p, p_out)
                c_set(cc, c_in_vr, n_m, p_out)
                c_step(cc, t, step, fmi2True)
                c_get(cc, c_out_vr, n_c, c_out)
                c_getb(cc, c_grasp_vr, 1, grasp)
                rec_p[k + 1] = view_p
                rec_c[k + 1] = view_c
            yield min(k0 + block, n_steps)


def load_pair(directory: str | None = None) -> ClosedLoop:
    """The packaged plant and controller, extracted into `directory` (default: a temporary one)."""
    return ClosedLoop(
        Unpacked(fmu_path(PLANT), directory and os.path.join(directory, PLANT)),
        Unpacked(fmu_path(CONTROLLER), directory and os.path.join(directory, CONTROLLER)),
    )


def cleanup(loop: ClosedLoop):
    for u in (loop.plant, loop.controller):
        shutil.rmtree(u.dir, ignore_errors=True)


__all__ = ["ClosedLoop", "Instance", "Result", "Unpacked", "drain", "load_pair", "cleanup", "fmu_path"]
