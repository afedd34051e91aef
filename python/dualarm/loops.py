"""The closed loop's stepping: exit initialization and step Gauss-Seidel, by raw C calls or fmpy's wrappers.

``step_raw`` (the master's default, ``calls="raw"``) calls the FMUs' C functions directly: private
ctypes function objects that convert no argument, every argument a ctypes object built once (the
time and the two row pointers are updated in place), and the plant and controller writing their
outputs straight into the rows of the recording arrays, which are also the next calls' inputs
(the measurements and torques come first in each row). Every status is checked as fmpy checks
it: anything above fmi2Warning raises FMICallException.
``step_fmpy`` (``calls="fmpy"``) runs the same call sequence through fmpy's wrappers (two Python
calls and a status check around each C call, plus a NumPy copy per recorded row): it is kept to
measure the difference (benchmarks/fmpy_loop.py).

Both are generators: they yield the number of steps taken, 0 once both FMUs are initialized and
then after every block of the grid. Every value they use per step is bound to a local before
the loop, so a step makes no attribute lookup.
"""

from __future__ import annotations

import ctypes

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2True

from .fmus import Instance
from .wiring import Grid, Wiring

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


def step_raw(plant: Instance, ctrl: Instance, grid: Grid, wiring: Wiring):
    """Exit initialization and step, through the C functions; outputs land in their rows."""
    ps, cs = plant.slave, ctrl.slave
    n_steps, block, start_time, step = grid.n_steps, grid.block, grid.start_time, grid.step
    w = wiring
    p_out_vr, c_in_vr, c_out_vr, p_u_vr = w.plant_out_vr, w.controller_in_vr, w.controller_out_vr, w.plant_u_vr
    c_grasp_vr, p_grasp_vr, grasp = w.controller_grasp_vr, w.plant_grasp_vr, w.grasp
    rec_p, rec_c = w.plant_record, w.controller_record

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


def step_fmpy(plant: Instance, ctrl: Instance, grid: Grid, wiring: Wiring):
    """The same calls through fmpy's wrappers, copying each row from the output buffers."""
    ps, cs = plant.slave, ctrl.slave
    n_steps, block, start_time, step = grid.n_steps, grid.block, grid.start_time, grid.step
    w = wiring
    p_out_vr, c_in_vr, c_out_vr, p_u_vr = w.plant_out_vr, w.controller_in_vr, w.controller_out_vr, w.plant_u_vr
    c_grasp_vr, p_grasp_vr, grasp = w.controller_grasp_vr, w.plant_grasp_vr, w.grasp
    rec_p, rec_c = w.plant_record, w.controller_record

    n_p, n_c, n_m, n_u = len(p_out_vr), len(c_out_vr), len(c_in_vr), len(p_u_vr)
    p_out = (ctypes.c_double * n_p)()
    c_out = (ctypes.c_double * n_c)()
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


STEPPERS = {"raw": step_raw, "fmpy": step_fmpy}
