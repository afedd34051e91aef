"""The closed loop's stepping: exit initialization and step Gauss-Seidel, by raw C calls or fmpy's wrappers.

``step_raw`` (the master's default, ``calls="raw"``) calls the FMUs' C functions directly: private
ctypes function objects that convert no argument, each call's arguments a tuple of ctypes
objects built once (the time and the two row pointers are updated in place), and the plant and
controller writing their outputs straight into the rows of the recording arrays, which are also
the next calls' inputs (the measurements and torques come first in each row). Every status is
checked as fmpy checks it: anything above Warning raises FMICallException; so does an FMI 3.0
step that asks to terminate the simulation.
``step_fmpy`` (``calls="fmpy"``) runs the same call sequence through fmpy's wrappers (two Python
calls and a status check around each C call, plus a NumPy copy per recorded row): it is kept to
measure the difference (benchmarks/fmpy_loop.py).

Both serve FMI 2.0 and FMI 3.0 alike: the FMUs' version adapter (``versions``) names the C
functions and lays out their arguments. Both are generators: they yield the number of steps
taken, 0 once both FMUs are initialized and then after every block of the grid. Every value they
use per step is bound to a local before the loop, so a step makes no attribute lookup.
"""

from __future__ import annotations

import ctypes

import numpy as np
from fmpy.fmi1 import FMICallException

from .fmus import Instance
from .wiring import Grid, Wiring

# Warning: fmpy raises on any status above it (the same value in FMI 2.0 and 3.0), and so does
# the raw loop.
_WARNING = 1
# fmi3Error: the status a step that asked to terminate is reported with.
_ERROR = 3


def raw_functions(instance: Instance) -> tuple:
    """Set and get of reals, set and get of Booleans and doStep of `instance`'s library as
    private ctypes function objects (fmpy's own keep their types) without argtypes: ctypes then
    skips converting each argument (about a third of a call's cost), so every argument must
    already be a ctypes object of the C type: c_void_p for the instance and pointers, c_size_t,
    c_double, c_int or c_bool, or an array for a pointer to its elements."""
    functions = []
    for name in instance.api.functions:
        f = instance.slave.dll[name]  # indexing gives a new object, unlike attribute access
        f.restype = ctypes.c_int
        functions.append(f)
    return tuple(functions)


def failed(function: str, status: int, instance: str):
    """The exception fmpy raises for a failed call, naming the instance."""
    e = FMICallException(function=function, status=status)
    e.args = (f"{instance}: {e.args[0]}",)
    return e


def stopped(function: str, status: int, instance: str, t: float):
    """The exception for a failed step, or one whose FMU asked to terminate the simulation."""
    if status > _WARNING:
        return failed(function, status, instance)
    e = failed(function, _ERROR, instance)
    e.args = (f"{instance}: {function} at t = {t}: the FMU asked to terminate the simulation",)
    return e


def step_raw(plant: Instance, ctrl: Instance, grid: Grid, wiring: Wiring):
    """Exit initialization and step, through the C functions; outputs land in their rows."""
    ps, cs = plant.slave, ctrl.slave
    n_steps, block, start_time, step = grid.n_steps, grid.block, grid.start_time, grid.step
    w = wiring
    rec_p, rec_c = w.plant_record, w.controller_record
    names = plant.api.functions
    p_setr, p_getr, p_setb, _, p_step = raw_functions(plant)
    c_setr, c_getr, _, c_getb, c_step = raw_functions(ctrl)
    ptr, size = ctypes.c_void_p, ctypes.c_size_t
    pc, cc = ptr(ps.component), ptr(cs.component)
    # Row k of a C-contiguous array starts at base + k * stride. The measurements lead the
    # plant's rows and the torques the controller's, so a row is also the next call's
    # input array; u, y and t are updated in place each step.
    rp, sp = rec_p.ctypes.data, rec_p.strides[0]
    rc, sc = rec_c.ctypes.data, rec_c.strides[0]
    u, y, t, h = ptr(rc), ptr(rp), ctypes.c_double(start_time), ctypes.c_double(step)

    def args(inst, api, refs, values):
        return api.value_args(inst, refs, size(len(refs)), values)

    P, C = plant.api, ctrl.api
    a_p_out = args(pc, P, w.plant_out_vr, y)
    a_c_in = args(cc, C, w.controller_in_vr, y)
    a_c_out = args(cc, C, w.controller_out_vr, u)
    a_c_grasp = args(cc, C, w.controller_grasp_vr, w.grasp)
    a_p_u = args(pc, P, w.plant_u_vr, u)
    a_p_grasp = args(pc, P, w.plant_grasp_vr, w.grasp)
    a_p_step, p_stop = P.step_args(pc, t, h)
    a_c_step, c_stop = C.step_args(cc, t, h)
    SETR, GETR, SETB, GETB, STEP = names
    W = _WARNING

    ps.exitInitializationMode()
    plant.initialized = True
    if (s := p_getr(*a_p_out)) > W:
        raise failed(GETR, s, "plant")
    if (s := c_setr(*a_c_in)) > W:
        raise failed(SETR, s, "controller")
    cs.exitInitializationMode()
    ctrl.initialized = True
    if (s := c_getr(*a_c_out)) > W:
        raise failed(GETR, s, "controller")
    if (s := c_getb(*a_c_grasp)) > W:
        raise failed(GETB, s, "controller")
    yield 0

    for k0 in range(0, n_steps, block):
        for k in range(k0, min(k0 + block, n_steps)):
            t.value = start_time + k * step
            y.value = rp + (k + 1) * sp
            if (s := p_setr(*a_p_u)) > W:
                raise failed(SETR, s, "plant")
            if (s := p_setb(*a_p_grasp)) > W:
                raise failed(SETB, s, "plant")
            if (s := p_step(*a_p_step)) > W or p_stop.value:
                raise stopped(STEP, s, "plant", t.value)
            if (s := p_getr(*a_p_out)) > W:
                raise failed(GETR, s, "plant")
            if (s := c_setr(*a_c_in)) > W:
                raise failed(SETR, s, "controller")
            if (s := c_step(*a_c_step)) > W or c_stop.value:
                raise stopped(STEP, s, "controller", t.value)
            u.value = rc + (k + 1) * sc
            if (s := c_getr(*a_c_out)) > W:
                raise failed(GETR, s, "controller")
            if (s := c_getb(*a_c_grasp)) > W:
                raise failed(GETB, s, "controller")
        yield min(k0 + block, n_steps)


def step_fmpy(plant: Instance, ctrl: Instance, grid: Grid, wiring: Wiring):
    """The same calls through fmpy's wrappers, copying each row from the output buffers."""
    ps, cs = plant.slave, ctrl.slave
    n_steps, block, start_time, step = grid.n_steps, grid.block, grid.start_time, grid.step
    w = wiring
    rec_p, rec_c = w.plant_record, w.controller_record
    P, C = plant.api, ctrl.api
    SETR, GETR, SETB, GETB, STEP = P.functions

    p_out = (ctypes.c_double * len(w.plant_out_vr))()
    c_out = (ctypes.c_double * len(w.controller_out_vr))()
    view_p = np.ctypeslib.as_array(p_out)
    view_c = np.ctypeslib.as_array(c_out)
    pc, cc = ps.component, cs.component
    a_p_out = P.value_args(pc, w.plant_out_vr, len(w.plant_out_vr), p_out)
    a_c_in = C.value_args(cc, w.controller_in_vr, len(w.controller_in_vr), p_out)
    a_c_out = C.value_args(cc, w.controller_out_vr, len(w.controller_out_vr), c_out)
    a_c_grasp = C.value_args(cc, w.controller_grasp_vr, 1, w.grasp)
    a_p_u = P.value_args(pc, w.plant_u_vr, len(w.plant_u_vr), c_out)
    a_p_grasp = P.value_args(pc, w.plant_grasp_vr, 1, w.grasp)
    # fmpy's wrappers convert the time from a float; the rest of doStep's arguments follow it.
    (_, _, _, *p_step_rest), p_stop = P.step_args(pc, None, None)
    (_, _, _, *c_step_rest), c_stop = C.step_args(cc, None, None)
    p_get, p_set, p_setb, p_step = (getattr(ps, n) for n in (GETR, SETR, SETB, STEP))
    c_get, c_set, c_getb, c_step = (getattr(cs, n) for n in (GETR, SETR, GETB, STEP))

    ps.exitInitializationMode()
    plant.initialized = True
    p_get(*a_p_out)
    c_set(*a_c_in)
    cs.exitInitializationMode()
    ctrl.initialized = True
    c_get(*a_c_out)
    c_getb(*a_c_grasp)
    rec_p[0] = view_p
    rec_c[0] = view_c
    yield 0
    for k0 in range(0, n_steps, block):
        for k in range(k0, min(k0 + block, n_steps)):
            t = start_time + k * step
            p_set(*a_p_u)
            p_setb(*a_p_grasp)
            p_step(pc, t, step, *p_step_rest)
            if p_stop.value:
                raise stopped(STEP, 0, "plant", t)
            p_get(*a_p_out)
            c_set(*a_c_in)
            c_step(cc, t, step, *c_step_rest)
            if c_stop.value:
                raise stopped(STEP, 0, "controller", t)
            c_get(*a_c_out)
            c_getb(*a_c_grasp)
            rec_p[k + 1] = view_p
            rec_c[k + 1] = view_c
        yield min(k0 + block, n_steps)


STEPPERS = {"raw": step_raw, "fmpy": step_fmpy}
