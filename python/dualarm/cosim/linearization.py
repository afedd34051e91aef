"""The plant linearised at an operating point: A, B, C, D from its FMU's directional derivatives, and the same by finite differences.

    x' = A dx + B du,  y = C dx + D du

x: the continuous states in the order of ModelStructure's derivatives, u: chosen Real inputs, y:
chosen Real outputs. Each column of [A; C] and [B; D] is one call of
fmi2GetDirectionalDerivative / fmi3GetDirectionalDerivative on a Model Exchange instance in
Continuous-Time Mode, seeded with a unit vector of the state or input (FMI 2.0, 3.2.2 and
fmi2GetDirectionalDerivative; FMI 3.0, "Getting Partial Derivatives": the derivative with respect
to a state is taken by seeding its value reference). `finite_differences` gives the same matrices
by second-order forward differences of the FMU's derivatives and outputs (fmi2GetDerivatives and GetReal after
SetContinuousStates and SetReal), the check on the exact ones. The frequency responses are
evaluated from the matrices directly (C (jw I - A)^-1 B + D, one solve per frequency): four
transfer functions of a ten-state system need no control-systems package.
"""

from __future__ import annotations

import ctypes
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from .fmus import Unpacked
from .me_instance import ModelInstance

_DOUBLES = ctypes.POINTER(ctypes.c_double)


@dataclass
class Linearization:
    """A, B, C, D at an operating point, with the names of their states, inputs and outputs."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list
    inputs: list
    outputs: list
    point: dict = field(default_factory=dict)  # time, state and inputs of the operating point

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def frequency_response(self, output: str, input: str, omega: np.ndarray) -> np.ndarray:
        """G(j omega) from `input` to `output`, one complex value per frequency (rad/s)."""
        i, j = self.outputs.index(output), self.inputs.index(input)
        n = len(self.states)
        g = np.empty(len(omega), dtype=complex)
        for k, w in enumerate(omega):
            g[k] = self.C[i] @ np.linalg.solve(1j * w * np.eye(n) - self.A, self.B[:, j]) + self.D[i, j]
        return g


def state_names(unpacked: Unpacked) -> list:
    """The continuous states in their order (that of ModelStructure's derivatives)."""
    return [d.variable.derivative.name for d in unpacked.md.derivatives]


class OperatingPoint:
    """A plant instance in Continuous-Time Mode at time `time` with the given parameters,
    Boolean and Real inputs (set in Event Mode after initialization, then the event iteration) and
    continuous states (set last, by name; the others as the initialization left them)."""

    def __init__(self, unpacked: Unpacked, time: float = 0.0, parameters: dict | None = None,
                 inputs: dict | None = None, states: dict | None = None, logger=None):
        self.unpacked = unpacked
        self.inst = ModelInstance(unpacked, "linearization", logger=logger)
        try:
            m = self.inst.model
            unpacked.api.enter_initialization(m, time, None)
            if parameters:
                self.inst.set(parameters)
            m.exitInitializationMode()
            self.inst.initialized = True
            if inputs:
                self.inst.set(inputs)
            self.inst.event_iteration()
            m.enterContinuousTimeMode()
            self.states = state_names(unpacked)
            unknown = sorted(set(states or {}) - set(self.states))
            if unknown:
                raise KeyError(f"no continuous state named {', '.join(unknown)} (states: {', '.join(self.states)})")
            for name, value in (states or {}).items():
                self.inst.x[self.states.index(name)] = float(value)
            m.setTime(time)
            self.inst.set_states()
        except BaseException:
            self.inst.close()
            raise
        self.time = time
        self.x0 = self.inst.x.copy()

    def vr(self, names) -> list:
        return [self.unpacked.vr(n) for n in names]

    def derivative_vrs(self) -> list:
        return [d.variable.valueReference for d in self.unpacked.md.derivatives]

    def state_vrs(self) -> list:
        return [d.variable.derivative.valueReference for d in self.unpacked.md.derivatives]

    def derivatives(self) -> np.ndarray:
        dx = np.empty(self.inst.nx)
        self.unpacked.api.get_derivatives(self.inst.model, dx.ctypes.data_as(_DOUBLES), self.inst.nx)
        return dx

    def reals(self, names) -> np.ndarray:
        return np.array(self.unpacked.api.get_real(self.inst.model, self.vr(names)), dtype=float)

    def set_states(self, x: np.ndarray):
        self.inst.x[:] = x
        self.inst.set_states()

    def set_reals(self, names, values):
        self.inst.set(dict(zip(names, map(float, values))))

    def close(self):
        self.inst.close()


def directional(point: OperatingPoint, inputs, outputs) -> Linearization:
    """A, B, C, D from the FMU's directional derivatives: one call per state and per input."""
    api, m = point.unpacked.api, point.inst.model
    unknowns = point.derivative_vrs() + point.vr(outputs)
    knowns = point.state_vrs() + point.vr(inputs)
    nx = len(point.states)
    columns = []
    for j in range(len(knowns)):
        seed = np.zeros(len(knowns))
        seed[j] = 1.0
        columns.append(api.directional_derivative(m, unknowns, knowns, seed))
    J = np.array(columns, dtype=float).T
    return Linearization(J[:nx, :nx], J[:nx, nx:], J[nx:, :nx], J[nx:, nx:], list(point.states), list(inputs),
                         list(outputs), describe(point, inputs))


def forward(values, d: float) -> np.ndarray:
    """The second-order forward difference of f(x), f(x + d), f(x + 2 d)."""
    return (-3.0 * values[0] + 4.0 * values[1] - values[2]) / (2.0 * d)


def finite_differences(point: OperatingPoint, inputs, outputs, relative_step: float = 1e-6) -> Linearization:
    """A, B, C, D by second-order one-sided (forward) differences of the FMU's derivatives and
    outputs, (-3 f(x) + 4 f(x + d) - f(x + 2 d)) / (2 d), each state and input moved by
    `relative_step` times its nominal (states) or max(1, |u|) (inputs). One-sided, not central:
    the contact forces switch branch at load.ax = 0, where the plant at rest sits and takes the
    branch of load.ax >= 0; a central difference there averages the two branches' slopes, a
    forward one gives the slope of the branch the model takes, as its exact derivatives do."""
    x0 = point.x0.copy()
    u0 = point.reals(inputs) if inputs else np.zeros(0)
    nominals = np.abs(point.inst.nominals())

    def evaluate():
        return np.concatenate([point.derivatives(), point.reals(outputs) if outputs else np.zeros(0)])

    columns = []
    for j in range(len(x0)):
        d = relative_step * max(nominals[j], 1e-12)
        values = []
        for k in (0, 1, 2):
            x = x0.copy()
            x[j] += k * d
            point.set_states(x)
            values.append(evaluate())
        columns.append(forward(values, d))
    point.set_states(x0)
    for j, name in enumerate(inputs):
        d = relative_step * max(1.0, abs(u0[j]))
        values = []
        for k in (0, 1, 2):
            u = u0.copy()
            u[j] += k * d
            point.set_reals(inputs, u)
            values.append(evaluate())
        columns.append(forward(values, d))
    if len(inputs):
        point.set_reals(inputs, u0)
    nx = len(x0)
    J = np.array(columns).T
    return Linearization(J[:nx, :nx], J[:nx, nx:], J[nx:, :nx], J[nx:, nx:], list(point.states), list(inputs),
                         list(outputs), describe(point, inputs))


def describe(point: OperatingPoint, inputs) -> dict:
    return {"time": point.time, "states": dict(zip(point.states, map(float, point.x0))),
            "inputs": dict(zip(inputs, map(float, point.reals(inputs)))) if len(inputs) else {}}


def equilibrium_inputs(point: OperatingPoint, inputs, rows) -> np.ndarray:
    """The inputs that make the derivatives `rows` (indices into x') zero, found by Newton steps
    on the exact B (the derivatives are affine in torques): what holds the plant at rest."""
    u = point.reals(inputs)
    for _ in range(3):
        lin = directional(point, inputs, [])
        residual = point.derivatives()[rows]
        u = u - np.linalg.lstsq(lin.B[rows], residual, rcond=None)[0]
        point.set_reals(inputs, u)
    return u


@contextmanager
def operating_point(unpacked: Unpacked, **kwargs):
    point = OperatingPoint(unpacked, **kwargs)
    try:
        yield point
    finally:
        point.close()


def match(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a_i - b_pi(i)| for the pairing pi of two sets of eigenvalues that takes, for each of a in
    turn (largest first), the nearest one of b not yet taken."""
    left = list(range(len(b)))
    out = np.empty(len(a))
    for i in np.argsort(-np.abs(a)):
        k = min(left, key=lambda j: abs(a[i] - b[j]))
        left.remove(k)
        out[i] = abs(a[i] - b[k])
    return out
