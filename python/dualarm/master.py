"""A Gauss-Seidel co-simulation master for the dual-arm FMUs on fmpy's FMU2Slave.

The plant steps first, then the controller: after ``plant.doStep(t, h)`` the plant's outputs are
its values at t + h; the controller takes them as its measurement at t + h, steps, and publishes
the torques for t + h, which the plant uses over its next step. Because the controller's outputs
have no direct feedthrough (they change only in doStep), this order adds no delay.

FMI 2.0 call rules followed here: each FMU's outputs are read after its doStep and before its
inputs are set again (never get-after-set without a step), every status is checked (fmpy raises
on fmi2Error and worse), and every instance is terminated and freed, also on error.

The per-step loop calls the ctypes functions directly with value-reference and value arrays
built once, and wires the plant's angle/rate buffer straight into the controller's inputs.
"""

from __future__ import annotations

import ctypes
import os
import shutil
from contextlib import ExitStack
from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2True

PLANT = "DualArmPlant"
CONTROLLER = "DualArmController"

# The wiring of the closed loop, by name: plant output -> controller input, and back.
MEASUREMENTS = [f"theta[{j}]" for j in range(1, 5)] + [f"omega[{j}]" for j in range(1, 5)]
TORQUES = [f"u[{j}]" for j in range(1, 5)]


def fmu_dir() -> str:
    """The folder holding the packaged FMUs (env DUALARM_FMU_DIR, default target/fmu)."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return os.environ.get("DUALARM_FMU_DIR", os.path.join(root, "target", "fmu"))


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
    ) -> Result:
        n_steps = int(round((stop_time - start_time) / step))
        if n_steps <= 0 or abs(start_time + n_steps * step - stop_time) > 1e-9 * max(1.0, abs(stop_time)):
            raise ValueError(f"stop_time - start_time = {stop_time - start_time} is not a multiple of step = {step}")
        record_plant = list(record_plant)
        record_controller = list(record_controller)
        P, C = self.plant, self.controller

        # Value references and buffers, built once. The plant's measurement buffer is the
        # prefix of its recording buffer and is passed to the controller as its inputs.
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
        n_p, n_c, n_m, n_u = len(plant_out_names), len(ctrl_out_names), len(MEASUREMENTS), len(TORQUES)

        rec_p = np.empty((n_steps + 1, n_p))
        rec_c = np.empty((n_steps + 1, n_c))
        view_p = np.ctypeslib.as_array(p_out)
        view_c = np.ctypeslib.as_array(c_out)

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
            for k in range(n_steps):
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

        time = start_time + step * np.arange(n_steps + 1)
        values = {}
        for i, n in enumerate(plant_out_names):
            values[n] = rec_p[:, i]
        for i, n in enumerate(ctrl_out_names):
            values["ctrl." + n if n in values else n] = rec_c[:, i]
        return Result(time=time, values=values)


def load_pair(directory: str | None = None) -> ClosedLoop:
    """The packaged plant and controller, extracted into `directory` (default: a temporary one)."""
    return ClosedLoop(
        Unpacked(fmu_path(PLANT), directory and os.path.join(directory, PLANT)),
        Unpacked(fmu_path(CONTROLLER), directory and os.path.join(directory, CONTROLLER)),
    )


def cleanup(loop: ClosedLoop):
    for u in (loop.plant, loop.controller):
        shutil.rmtree(u.dir, ignore_errors=True)


__all__ = ["ClosedLoop", "Instance", "Result", "Unpacked", "load_pair", "cleanup", "fmu_path"]
