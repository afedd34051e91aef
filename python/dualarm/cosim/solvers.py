"""The integrators of the Model Exchange master: CVODE (fmpy's SUNDIALS) with root finding and a stop time, and fixed-step Euler and RK4.

Each integrates an `Ode` (the plant as seen through its FMI calls: set the time and the states,
get the derivatives or the event indicators) from the time it was last reset to, and stops at the
end of the interval it is asked for or, CVODE only, at a root of an event indicator (a state
event) located to its tolerance. A solver is reset after every event (the inputs and the states
may jump there), so that no step reaches across one.

CVODE is fmpy's build of SUNDIALS 7 through fmpy's ctypes bindings, driven as fmpy's own
`CVodeSolver` drives it (BDF, dense Newton, finite-difference Jacobian, absolute tolerance the
relative one times each state's nominal) with two differences: a stop time at each interval's end
(`CVodeSetStopTime`, which fmpy does not bind: bound here from the same library), so that no
derivative is evaluated beyond an event with the inputs of before it; and the counts of steps
and right-hand-side evaluations for the benchmarks. The fixed-step solvers find a state event
only as a sign change of an indicator at the end of a step (not located): they are for checks.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from typing import Callable

import numpy as np
from fmpy.sundials import (CV_BDF, CV_NORMAL, CV_ROOT_RETURN, CV_SUCCESS, CVode, CVodeCreate, CVodeFree,
                           CVodeGetRootInfo, CVodeInit, CVodeReInit, CVodeRootInit, CVodeSetLinearSolver,
                           CVodeSetMaxNumSteps, CVodeSetMaxStep, CVodeSetNoInactiveRootWarn, CVodeSVtolerances,
                           CVRhsFn, CVRootFn, N_VDestroy_Serial, N_VNew_Serial, NV_DATA_S, SUN_COMM_NULL,
                           SUNContext, SUNContext_Create, SUNDenseMatrix, SUNLinSol_Dense, realtype)
from fmpy.sundials.libraries import sundials_cvode

# The CVODE functions fmpy does not bind, from the library it loads.
_set_stop_time = sundials_cvode.CVodeSetStopTime
_set_stop_time.argtypes, _set_stop_time.restype = [ctypes.c_void_p, realtype], ctypes.c_int
_counters = {}
for _name in ("CVodeGetNumSteps", "CVodeGetNumRhsEvals"):
    _f = getattr(sundials_cvode, _name)
    _f.argtypes, _f.restype = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_long)], ctypes.c_int
    _counters[_name] = _f


@dataclass
class Ode:
    """x' = f(t, x) and the event indicators z(t, x) of a model, as callbacks on C arrays of
    doubles: ``derivatives(t, x, dx)``, ``indicators(t, x, z)``; ``nx`` states, ``nz`` indicators,
    ``nominals`` (an array of nx)."""

    nx: int
    nz: int
    derivatives: Callable
    indicators: Callable
    nominals: np.ndarray


def _ok(status: int, what: str):
    if status != CV_SUCCESS:
        raise RuntimeError(f"CVODE: {what} returned {status}")


class Cvode:
    """CVODE (BDF) over an Ode; `advance(t_end)` integrates from the current time up to t_end or
    the first root of an indicator, whichever comes first."""

    name = "cvode"

    def __init__(self, ode: Ode, t0: float, x0: np.ndarray, rtol: float = 1e-10, max_step: float = np.inf,
                 max_steps: int = 100_000):
        self.ode = ode
        self.x = x0  # the master's state array: read at a reset, written after each advance
        self.t = t0
        self.ctx = SUNContext()
        _ok(SUNContext_Create(SUN_COMM_NULL, ctypes.byref(self.ctx)), "SUNContext_Create")
        n = max(ode.nx, 1)  # CVODE needs a state: a model without any gets a constant dummy
        self.y = N_VNew_Serial(n, self.ctx)
        self.abstol = N_VNew_Serial(n, self.ctx)
        self.py = np.ctypeslib.as_array(NV_DATA_S(self.y), (n,))
        atol = np.ctypeslib.as_array(NV_DATA_S(self.abstol), (n,))
        atol[:] = rtol * (np.abs(ode.nominals) if ode.nx else 1.0)
        self.py[:] = x0 if ode.nx else 0.0
        self.mem = CVodeCreate(CV_BDF, self.ctx)
        self._f = CVRhsFn(self._rhs)  # kept referenced: CVODE calls them
        self._g = CVRootFn(self._roots)
        _ok(CVodeInit(self.mem, self._f, t0, self.y), "CVodeInit")
        _ok(CVodeSVtolerances(self.mem, rtol, self.abstol), "CVodeSVtolerances")
        _ok(CVodeRootInit(self.mem, ode.nz, self._g), "CVodeRootInit")
        self.A = SUNDenseMatrix(n, n, self.ctx)
        self.LS = SUNLinSol_Dense(self.y, self.A, self.ctx)
        _ok(CVodeSetLinearSolver(self.mem, self.LS, self.A), "CVodeSetLinearSolver")
        _ok(CVodeSetMaxStep(self.mem, max_step), "CVodeSetMaxStep")
        _ok(CVodeSetMaxNumSteps(self.mem, max_steps), "CVodeSetMaxNumSteps")
        _ok(CVodeSetNoInactiveRootWarn(self.mem), "CVodeSetNoInactiveRootWarn")
        self.roots = np.zeros(ode.nz, dtype=np.int32)
        self.steps = self.evaluations = 0  # totals over every reset

    def _rhs(self, t, y, ydot, _data):
        if self.ode.nx:
            self.ode.derivatives(t, NV_DATA_S(y), NV_DATA_S(ydot))
        else:
            np.ctypeslib.as_array(NV_DATA_S(ydot), (1,))[0] = 0.0
        return 0

    def _roots(self, t, y, gout, _data):
        self.ode.indicators(t, NV_DATA_S(y), gout)
        return 0

    def reset(self, t: float):
        """Restarts at time t from the master's state array (after an event)."""
        self._count()
        self.t = t
        if self.ode.nx:
            self.py[:] = self.x
        _ok(CVodeReInit(self.mem, t, self.y), "CVodeReInit")

    def advance(self, t_end: float) -> tuple[float, bool]:
        """Integrates to t_end, or to an earlier root; writes the state array; (time, root?)."""
        _ok(_set_stop_time(self.mem, t_end), "CVodeSetStopTime")
        tret = realtype(0.0)
        flag = CVode(self.mem, t_end, self.y, ctypes.byref(tret), CV_NORMAL)
        if flag < 0:
            raise RuntimeError(f"CVODE failed (flag {flag}) between t = {self.t} and {t_end}")
        self.t = tret.value
        if self.ode.nx:
            self.x[:] = self.py
        root = flag == CV_ROOT_RETURN
        if root:
            _ok(CVodeGetRootInfo(self.mem, self.roots.ctypes.data_as(ctypes.POINTER(ctypes.c_int))),
                "CVodeGetRootInfo")
        return self.t, root

    def _count(self):
        n = ctypes.c_long()
        _ok(_counters["CVodeGetNumSteps"](self.mem, ctypes.byref(n)), "CVodeGetNumSteps")
        self.steps += n.value
        _ok(_counters["CVodeGetNumRhsEvals"](self.mem, ctypes.byref(n)), "CVodeGetNumRhsEvals")
        self.evaluations += n.value

    def close(self):
        if self.mem:
            self._count()
            CVodeFree(ctypes.byref(ctypes.c_void_p(self.mem)))
            N_VDestroy_Serial(self.y)
            N_VDestroy_Serial(self.abstol)
            self.mem = None


class FixedStep:
    """Explicit Euler or classic RK4 at steps of at most `step`, each interval cut into equal
    steps; a state event is a sign change of an indicator between the ends of a step, taken at
    the step's end."""

    def __init__(self, ode: Ode, t0: float, x0: np.ndarray, method: str = "rk4", step: float = 1e-4):
        if method not in ("euler", "rk4"):
            raise ValueError(f"method = {method!r}: 'euler' or 'rk4'")
        if not step > 0:
            raise ValueError(f"step = {step}: must be > 0")
        self.name, self.ode, self.x, self.t, self.h = method, ode, x0, t0, step
        n = ode.nx
        self.k = [np.empty(n) for _ in range(4)]
        self.stage = np.empty(n)
        self.z0, self.z1 = np.empty(ode.nz), np.empty(ode.nz)
        self.steps = self.evaluations = 0

    def _f(self, t, x, out):
        self.evaluations += 1
        self.ode.derivatives(t, x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                             out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))

    def _z(self, t, x, out):
        if self.ode.nz:
            self.ode.indicators(t, x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                                out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))

    def reset(self, t: float):
        self.t = t

    def advance(self, t_end: float) -> tuple[float, bool]:
        n = max(1, int(np.ceil((t_end - self.t) / self.h * (1 - 1e-12))))
        t0, dt = self.t, (t_end - self.t) / n
        x, s, (k1, k2, k3, k4) = self.x, self.stage, self.k
        self._z(self.t, x, self.z0)
        for i in range(n):
            t = t0 + i * dt
            self._f(t, x, k1)
            if self.name == "euler":
                x += dt * k1
            else:
                np.multiply(k1, dt / 2, out=s)
                s += x
                self._f(t + dt / 2, s, k2)
                np.multiply(k2, dt / 2, out=s)
                s += x
                self._f(t + dt / 2, s, k3)
                np.multiply(k3, dt, out=s)
                s += x
                self._f(t + dt, s, k4)
                x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            self.steps += 1
            self.t = t_end if i == n - 1 else t0 + (i + 1) * dt
            self._z(self.t, x, self.z1)
            if np.any(np.signbit(self.z0) != np.signbit(self.z1)):
                return self.t, True
        return self.t, False

    def close(self):
        pass


SOLVERS = ("cvode", "rk4", "euler")


def make(name: str, ode: Ode, t0: float, x0: np.ndarray, *, rtol: float = 1e-10, step: float = 1e-4):
    """The solver `name` (one of SOLVERS): CVODE at relative tolerance `rtol`, or a fixed-step
    one at steps of at most `step`."""
    if name == "cvode":
        return Cvode(ode, t0, x0, rtol=rtol)
    if name in ("rk4", "euler"):
        return FixedStep(ode, t0, x0, name, step)
    raise ValueError(f"solver = {name!r}: must be one of {', '.join(SOLVERS)}")
