"""The integrators of the Model Exchange master: CVODE (fmpy's SUNDIALS) with root finding and a stop time, and fixed-step Euler and RK4.

Each integrates an `Ode` (the plant as seen through its FMI calls: set the time and the states,
get the derivatives or the event indicators) from the time it was last reset to, and stops at the
end of the interval it is asked for or, CVODE only, at a root of an event indicator (a state
event) located to its tolerance. A solver is reset after every event (the inputs and the states
may jump there), so that no step reaches across one.

CVODE is fmpy's build of SUNDIALS 7 through fmpy's ctypes bindings, driven as fmpy's own
`CVodeSolver` drives it (BDF, dense Newton, absolute tolerance the relative one times each
state's nominal) with three differences: a stop time at each interval's end (`CVodeSetStopTime`,
which fmpy does not bind: bound here from the same library), so that no derivative is evaluated
beyond an event with the inputs of before it; the Jacobian of the Newton iteration from the
Ode's exact `jacobian` where it has one (`CVodeSetJacFn`, as fmusim does with an FMU's
directional derivatives, ``jacobian="exact"``; fmpy's CVODE always takes CVODE's finite
differences, the default here too); and the counts of steps, right-hand-side and Jacobian
evaluations for the benchmarks. The fixed-step solvers find a state event only as a sign change
of an indicator at the end of a step (not located): they are for checks.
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
from fmpy.sundials.libraries import sundials_cvode, sundials_sunmatrixdense
from fmpy.sundials.sundials_matrix import SUNMatrix
from fmpy.sundials.sundials_nvector import N_Vector

# The CVODE functions fmpy does not bind, from the libraries it loads.
_set_stop_time = sundials_cvode.CVodeSetStopTime
_set_stop_time.argtypes, _set_stop_time.restype = [ctypes.c_void_p, realtype], ctypes.c_int
# int CVLsJacFn(t, y, fy, Jac, user_data, tmp1, tmp2, tmp3) of cvode_ls.h.
CVLsJacFn = ctypes.CFUNCTYPE(ctypes.c_int, realtype, N_Vector, N_Vector, SUNMatrix, ctypes.c_void_p, N_Vector,
                             N_Vector, N_Vector)
_set_jac_fn = sundials_cvode.CVodeSetJacFn
_set_jac_fn.argtypes, _set_jac_fn.restype = [ctypes.c_void_p, CVLsJacFn], ctypes.c_int
# The dense matrix's data: column-major, element (i, j) at j * rows + i.
_dense_data = sundials_sunmatrixdense.SUNDenseMatrix_Data
_dense_data.argtypes, _dense_data.restype = [SUNMatrix], ctypes.POINTER(realtype)
_counters = {}
# CVODE's Newton Jacobian: CVODE's own finite differences of the derivatives, or the model's
# exact one (the FMU's directional derivatives). Finite differences by default: with the plant
# the two give the same steps and agree to 1e-11 rad, and the exact one, ten directional
# derivatives through fmpy per Jacobian, costs about what CVODE's ten derivative evaluations do
# (BENCHMARKS.md, "CVODE's Newton Jacobian").
JACOBIANS = ("fd", "exact")
JACOBIAN = "fd"
for _name in ("CVodeGetNumSteps", "CVodeGetNumRhsEvals", "CVodeGetNumJacEvals"):
    _f = getattr(sundials_cvode, _name)
    _f.argtypes, _f.restype = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_long)], ctypes.c_int
    _counters[_name] = _f


@dataclass
class Ode:
    """x' = f(t, x) and the event indicators z(t, x) of a model, as callbacks on C arrays of
    doubles: ``derivatives(t, x, dx)``, ``indicators(t, x, z)``; ``nx`` states, ``nz`` indicators,
    ``nominals`` (an array of nx); where the model gives it, its exact Jacobian df/dx as
    ``jacobian(t, x, J)``, filling the (nx, nx) array J (J[i, j] = df_i/dx_j)."""

    nx: int
    nz: int
    derivatives: Callable
    indicators: Callable
    nominals: np.ndarray
    jacobian: Callable | None = None


def _ok(status: int, what: str):
    if status != CV_SUCCESS:
        raise RuntimeError(f"CVODE: {what} returned {status}")


class Cvode:
    """CVODE (BDF) over an Ode; `advance(t_end)` integrates from the current time up to t_end or
    the first root of an indicator, whichever comes first."""

    name = "cvode"

    def __init__(self, ode: Ode, t0: float, x0: np.ndarray, rtol: float = 1e-10, max_step: float = np.inf,
                 max_steps: int = 100_000, jacobian: str = JACOBIAN):
        if jacobian not in JACOBIANS:
            raise ValueError(f"jacobian = {jacobian!r}: must be one of {', '.join(JACOBIANS)}")
        if jacobian == "exact" and ode.nx and ode.jacobian is None:
            raise ValueError("jacobian = 'exact': the model gives no Jacobian (no directional derivatives)")
        self.ode = ode
        self.failure: BaseException | None = None  # raised by a callback, re-raised by advance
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
        self.jacobian = jacobian if ode.nx else "fd"
        if self.jacobian == "exact":
            self._j = CVLsJacFn(self._jac)
            _ok(_set_jac_fn(self.mem, self._j), "CVodeSetJacFn")
        _ok(CVodeSetMaxStep(self.mem, max_step), "CVodeSetMaxStep")
        _ok(CVodeSetMaxNumSteps(self.mem, max_steps), "CVodeSetMaxNumSteps")
        _ok(CVodeSetNoInactiveRootWarn(self.mem), "CVodeSetNoInactiveRootWarn")
        self.roots = np.zeros(ode.nz, dtype=np.int32)
        self.steps = self.evaluations = self.jacobians = 0  # totals over every reset
        self.advanced = False  # integrated since the counts were last added

    def _rhs(self, t, y, ydot, _data):
        if self.ode.nx:
            self.ode.derivatives(t, NV_DATA_S(y), NV_DATA_S(ydot))
        else:
            np.ctypeslib.as_array(NV_DATA_S(ydot), (1,))[0] = 0.0
        return 0

    def _roots(self, t, y, gout, _data):
        self.ode.indicators(t, NV_DATA_S(y), gout)
        return 0

    def _jac(self, t, y, _fy, matrix, _data, _tmp1, _tmp2, _tmp3):
        n = self.ode.nx
        try:
            J = np.ctypeslib.as_array(_dense_data(matrix), (n * n,)).reshape((n, n), order="F")
            self.ode.jacobian(t, NV_DATA_S(y), J)
        except Exception as e:  # an exception cannot cross CVODE: it fails the step, advance raises it
            self.failure = e
            return -1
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
        self.advanced = True
        if self.failure is not None:
            raise RuntimeError(f"CVODE: the Jacobian failed at t <= {t_end}: {self.failure}") from self.failure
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
        # Once per stretch since the last (re)start: CVodeReInit zeroes the integrator's counts
        # at once, the linear solver's (the Jacobians) only at the next step.
        if not self.advanced:
            return
        self.advanced = False
        n = ctypes.c_long()
        _ok(_counters["CVodeGetNumSteps"](self.mem, ctypes.byref(n)), "CVodeGetNumSteps")
        self.steps += n.value
        _ok(_counters["CVodeGetNumRhsEvals"](self.mem, ctypes.byref(n)), "CVodeGetNumRhsEvals")
        self.evaluations += n.value
        _ok(_counters["CVodeGetNumJacEvals"](self.mem, ctypes.byref(n)), "CVodeGetNumJacEvals")
        self.jacobians += n.value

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
        self.steps = self.evaluations = self.jacobians = 0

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


def make(name: str, ode: Ode, t0: float, x0: np.ndarray, *, rtol: float = 1e-10, step: float = 1e-4,
         jacobian: str = JACOBIAN):
    """The solver `name` (one of SOLVERS): CVODE at relative tolerance `rtol` with the Jacobian
    `jacobian` (one of JACOBIANS), or a fixed-step one at steps of at most `step`."""
    if name == "cvode":
        return Cvode(ode, t0, x0, rtol=rtol, jacobian=jacobian)
    if name in ("rk4", "euler"):
        return FixedStep(ode, t0, x0, name, step)
    raise ValueError(f"solver = {name!r}: must be one of {', '.join(SOLVERS)}")
