"""Small FMI Co-Simulation host helpers on top of fmpy's FMU2Slave and FMU3Slave.

The runs take an instance of either version with its modelDescription, whose FMI version picks
the master's adapter (`dualarm.versions`) for the calls that differ. Kept free of pytest so that
they can be used from scripts too.
"""

from __future__ import annotations

from ctypes import c_double, c_uint
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Sequence, Union

import numpy as np
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions
from fmpy.fmi3 import FMU3Slave
from fmpy.model_description import ModelDescription, ModelVariable

from dualarm.cosim import fmus, messages, versions

# An instance of either FMI version.
Slave = Union[FMU2Slave, FMU3Slave]

# --------------------------------------------------------------------------------------------
# Logging
#
# Every instance's messages go through the one recorder of the process (`dualarm.messages`),
# which tells instances apart by their componentEnvironment. simulate_fmu must therefore never be
# given `logger=`: that would redirect fmpy's logger proxy.


@dataclass(frozen=True)
class LogRecord:
    instance: str
    status: int
    category: str
    text: str


def recording_callbacks() -> tuple[fmi2CallbackFunctions, list[LogRecord]]:
    """Callbacks whose logger appends to a fresh list, returned with it."""
    records: list[LogRecord] = []
    return messages.callbacks(lambda *entry: records.append(LogRecord(*entry))), records


def recording_log_message(instance: str) -> tuple[Callable, list[LogRecord]]:
    """An FMI 3.0 logMessage callback for `instance` that appends to a fresh list, returned with it."""
    records: list[LogRecord] = []
    return messages.log_message(lambda *entry: records.append(LogRecord(*entry)), instance), records


def texts(slave) -> list[str]:
    """The text of every message `slave` (an instance from the make, make_plant or
    make_controller fixture) logged."""
    return [m.text for m in slave.messages]


def forget_callbacks(callbacks: fmi2CallbackFunctions) -> None:
    messages.forget(callbacks)


# --------------------------------------------------------------------------------------------
# Raw FMI calls: status codes instead of exceptions, NULL pointers where asked


def raw(slave: Slave, function: str, *args) -> int:
    return getattr(slave.dll, function)(slave.component, *args)


def refs(*vrs: int):
    return (c_uint * len(vrs))(*vrs)


def reals(*values: float):
    return (c_double * len(values))(*values)


def last_error(slave) -> LogRecord:
    """The last message `slave` logged at status Error (3 in FMI 2.0 and 3.0)."""
    errors = [m for m in slave.messages if m.status == 3]
    assert errors, f"nothing logged at status Error; log: {texts(slave)}"
    return errors[-1]


# --------------------------------------------------------------------------------------------
# Variables


def variables(md: ModelDescription) -> dict[str, ModelVariable]:
    return fmus.variables(md)


def vr(md: ModelDescription, *names: str) -> list[int]:
    """Value references of `names`, in order; KeyError names the missing variable."""
    try:
        return fmus.value_references(variables(md), names)
    except KeyError as e:
        raise KeyError(f"{md.modelName}: {e.args[0]}") from None


def set_values(slave, md: ModelDescription, values: Mapping[str, object]) -> None:
    """Sets variables of any type by name, one typed call per type (the master's way: an
    Enumeration takes an item name too)."""
    fmus.set_values(slave, variables(md), values, versions.of(md))


def get_real(slave, md: ModelDescription, refs) -> list[float]:
    """The values of the Real (FMI 3.0: Float64) variables `refs`."""
    return versions.of(md).get_real(slave, refs)


def enter_initialization(slave, md: ModelDescription, start_time: float = 0.0,
                         stop_time: float | None = None) -> None:
    versions.of(md).enter_initialization(slave, start_time, stop_time)


def real_outputs(md: ModelDescription) -> list[str]:
    """Every Real (FMI 3.0: Float64) output, in the order of the modelDescription."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type in fmus.REALS]


# --------------------------------------------------------------------------------------------
# Running an instance

# An input value: constant, one value per step, or a function of (step index, time).
InputSignal = Union[float, bool, Sequence, Callable[[int, float], object]]


def _input_at(signal: InputSignal, k: int, t: float):
    if callable(signal):
        return signal(k, t)
    if isinstance(signal, (str, bytes)) or not isinstance(signal, Iterable):
        return signal
    return signal[k]


def initialize(
    slave: Slave,
    md: ModelDescription,
    *,
    parameters: Mapping[str, object] | None = None,
    inputs: Mapping[str, InputSignal] | None = None,
    start_time: float = 0.0,
    stop_time: float | None = None,
) -> None:
    """From Instantiated to StepComplete with the given parameters and inputs (at step 0)."""
    values = dict(parameters or {})
    values.update({n: _input_at(s, 0, start_time) for n, s in (inputs or {}).items()})
    if values:
        set_values(slave, md, values)
    enter_initialization(slave, md, start_time, stop_time)
    slave.exitInitializationMode()


def step(
    slave: Slave,
    md: ModelDescription,
    first: int,
    n_steps: int,
    *,
    h: float = 1e-4,
    start_time: float = 0.0,
    inputs: Mapping[str, InputSignal] | None = None,
    outputs: Sequence[str] | None = None,
) -> dict[str, np.ndarray]:
    """Steps from communication point `first` (time start_time + first h) for `n_steps` steps,
    the master's way: set inputs, doStep, read outputs (default: every Real output). Returns one
    sample per step (the values at the end of it) for each output, and 'time'."""
    outputs = real_outputs(md) if outputs is None else outputs
    out_refs = vr(md, *outputs)
    data = np.empty((n_steps, len(outputs)))
    times = np.empty(n_steps)
    for i, k in enumerate(range(first, first + n_steps)):
        t = start_time + k * h
        if inputs:
            set_values(slave, md, {n: _input_at(s, k, t) for n, s in inputs.items()})
        slave.doStep(t, h)
        times[i] = start_time + (k + 1) * h
        data[i] = get_real(slave, md, out_refs)
    result = {name: data[:, j] for j, name in enumerate(outputs)}
    result["time"] = times
    return result


def run(
    slave: Slave,
    md: ModelDescription,
    n_steps: int,
    *,
    h: float = 1e-4,
    start_time: float = 0.0,
    parameters: Mapping[str, object] | None = None,
    inputs: Mapping[str, InputSignal] | None = None,
    outputs: Sequence[str] | None = None,
) -> dict[str, np.ndarray]:
    """Initializes an Instantiated `slave` and runs it for `n_steps` communication steps of `h`.
    Returns arrays of n_steps + 1 samples (the initial values first) per output (default: every
    Real output), and 'time'."""
    outputs = real_outputs(md) if outputs is None else outputs
    initialize(slave, md, parameters=parameters, inputs=inputs, start_time=start_time)
    initial = get_real(slave, md, vr(md, *outputs))
    rest = step(slave, md, 0, n_steps, h=h, start_time=start_time, inputs=inputs, outputs=outputs)
    result = {name: np.concatenate([[initial[j]], rest[name]]) for j, name in enumerate(outputs)}
    result["time"] = np.concatenate([[start_time], rest["time"]])
    return result


# --------------------------------------------------------------------------------------------
# Kinematics of the test scenarios (independent of the plant's own code)


def two_link_ik(target, base, lengths=(1.0, 1.0), elbow_sign=1.0) -> tuple[float, float]:
    """Closed-form inverse kinematics of a planar 2-link arm with relative joint angles:
    shoulder angle from the x axis, elbow angle relative to link 1, elbow on the side of
    `elbow_sign`."""
    l1, l2 = lengths
    x, y = target[0] - base[0], target[1] - base[1]
    c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1.0 <= c2 <= 1.0:
        raise ValueError(f"target {target} out of reach from {base}")
    q2 = elbow_sign * np.arccos(c2)
    q1 = np.arctan2(y, x) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2))
    return float(q1), float(q2)


def two_link_jacobian(q, lengths=(1.0, 1.0)) -> np.ndarray:
    l1, l2 = lengths
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


@dataclass(frozen=True)
class Scenario:
    """A short reference run for "the refused call changed nothing": drive an instance to a state
    at t = 0 with `inputs` set once before initialization, optionally disturb it, finish the run
    and compare with an undisturbed instance."""

    inputs: Mapping[str, float]
    outputs: Sequence[str]
    steps: int
    h: float

    def drive(self, slave: Slave, md: ModelDescription, state: str) -> None:
        set_values(slave, md, self.inputs)
        if state == "Instantiated":
            return
        enter_initialization(slave, md)
        if state == "InitializationMode":
            return
        slave.exitInitializationMode()
        if state == "Terminated":
            slave.terminate()

    def finish(self, slave: Slave, md: ModelDescription, state: str) -> dict[str, np.ndarray]:
        if state == "Terminated":
            slave.reset()
            set_values(slave, md, self.inputs)
            state = "Instantiated"
        if state == "Instantiated":
            enter_initialization(slave, md)
            state = "InitializationMode"
        if state == "InitializationMode":
            slave.exitInitializationMode()
        initial = get_real(slave, md, vr(md, *self.outputs))
        rest = step(slave, md, 0, self.steps, h=self.h, outputs=self.outputs)
        out = {n: np.concatenate([[initial[j]], rest[n]]) for j, n in enumerate(self.outputs)}
        out["time"] = np.concatenate([[0.0], rest["time"]])
        return out

    def run(self, slave: Slave, md: ModelDescription, state: str = "StepComplete", disturb=None):
        self.drive(slave, md, state)
        if disturb is not None:
            disturb(slave)
        return self.finish(slave, md, state)


def assert_same_run(a: dict, b: dict, names=None) -> None:
    """Two recordings agree bit for bit (in `names`, default: every signal of either, which must
    be the same): as bytes, so that -0.0 against 0.0 differs and NaN equals the same NaN."""
    if names is None:
        assert sorted(a) == sorted(b), f"signals {sorted(a)} against {sorted(b)}"
    for name in names or a:
        x, y = np.ascontiguousarray(a[name]), np.ascontiguousarray(b[name])
        assert x.dtype == y.dtype and x.shape == y.shape, f"{name}: {x.dtype}{x.shape} against {y.dtype}{y.shape}"
        assert x.tobytes() == y.tobytes(), (
            f"{name} differs (first at sample {int(np.argmax(x.view(np.uint8) != y.view(np.uint8)) // x.itemsize)})"
        )
