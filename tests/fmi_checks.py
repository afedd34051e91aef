"""The checks the conformance tests of both FMI versions make, each the body of a test: the same
rule in FMI 2.0 and 3.0 (a refused parameter or state changes nothing; a restored state or a reset
replays a run bit for bit), on an instance of either version."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.model_description import ModelDescription

from conftest import SPECS
from dualarm.cosim import versions
from fmi_host import Slave, assert_same_run, enter_initialization, last_error, raw, set_values


def cases(per_spec):
    """pytest parameters (fmu name, *case) for every FMU and every case `per_spec(spec)` lists,
    each case a tuple whose first element is its id."""
    return [pytest.param(name, *case[1:], id=f"{name}-{case[0]}")
            for name, spec in SPECS.items() for case in per_spec(spec)]


def prefix(md: ModelDescription) -> str:
    """The prefix of the FMI functions of `md`'s version: fmi2 or fmi3."""
    return "fmi3" if versions.of(md) is versions.Fmi3 else "fmi2"


@dataclass(frozen=True)
class States:
    """The FMU state functions of an instance of either version (FMI 3.0 spells them FMUState)."""

    get: Callable
    set: Callable
    free: Callable
    serialize: Callable
    deserialize: Callable
    deserialize_function: str  # the C function, as FMICallException names it

    @classmethod
    def of(cls, s: Slave) -> "States":
        if isinstance(s, FMU3Slave):
            return cls(s.getFMUState, s.setFMUState, s.freeFMUState, s.serializeFMUState,
                       s.deserializeFMUState, "fmi3DeserializeFMUState")
        return cls(s.getFMUstate, s.setFMUstate, s.freeFMUstate, s.serializeFMUstate,
                   s.deSerializeFMUstate, "fmi2DeSerializeFMUstate")


def check_bad_parameter(make, fmu, reference, bad) -> None:
    """`bad` (a BadParameter) is refused at ExitInitializationMode with its words; the instance
    stays in initialization mode, where the corrected value gives the reference run."""
    spec, md = fmu.spec, fmu.md
    slave = make()
    set_values(slave, md, {**bad.values, **spec.scenario.inputs})
    enter_initialization(slave, md)
    function = prefix(md) + "ExitInitializationMode"
    assert raw(slave, function) == 3  # Error
    text = last_error(slave).text
    assert text.startswith(function + ": ") and all(w in text for w in bad.words), text
    if bad.pattern is not None:
        assert re.search(bad.pattern, text), text
    set_values(slave, md, {n: spec.parameters[n] for n in bad.values})
    assert_same_run(spec.scenario.finish(slave, md, "InitializationMode"), reference)


def flip(b: bytes, i: int) -> bytes:
    a = bytearray(b)
    a[i] ^= 0x10
    return bytes(a)


# Serialized states damaged in every way a store or a transfer could: each must be refused.
DAMAGES = {
    "truncated by 1": lambda b: b[:-1],
    "half": lambda b: b[: len(b) // 2],
    "header only": lambda b: b[:9],
    "empty": lambda b: b"",
    "extended": lambda b: b + b"\0",
    "payload bit": lambda b: flip(b, len(b) // 2),
    "GUID bit": lambda b: flip(b, 20),  # inside the GUID
    "checksum bit": lambda b: flip(b, len(b) - 1),
    "zeros": lambda b: b"\0" * len(b),
}


def check_damaged_state_refused(make, fmu, reference, damage) -> None:
    """Deserializing `damage(serialized state)` is refused, the intact bytes still restore, and
    the run goes on as the reference."""
    slave = make()
    seen = {}

    def disturb(s):
        states = States.of(s)
        state = states.get()
        good = states.serialize(state)
        states.free(state)
        bad = damage(good)
        assert bad != good
        try:
            states.deserialize(bad)
        except FMICallException as e:
            seen["function"] = e.function
        restored = states.deserialize(good)
        states.set(restored)
        states.free(restored)
        seen["expected"] = states.deserialize_function

    run = fmu.spec.scenario.run(slave, fmu.md, "StepComplete", disturb=disturb)
    assert seen.get("function") == seen["expected"], "the damaged state was taken"
    assert last_error(slave).text.startswith(seen["expected"] + ": ")
    assert_same_run(run, reference)


def check_reset(make, fmu, terminate_first: bool) -> None:
    """After a run with other parameters and inputs (and terminate), reset gives a fresh run."""
    busy = fmu.spec.busy
    used = make(name="reused")
    busy.other_run(used, fmu.md)
    if terminate_first:
        used.terminate()
    used.reset()
    again = busy.run(used, fmu.md)
    fresh = busy.run(make(name="fresh"), fmu.md)
    busy.check(fresh)
    assert_same_run(again, fresh)


STATE_REPLAYS = ["get/set", "serialized, same instance", "serialized, other instance"]


def check_state_replay(make, fmu, how: str, save: int) -> None:
    """A state saved after step `save` of the busy run and restored (`how`: one of
    STATE_REPLAYS) replays the rest of the run bit for bit."""
    busy, md = fmu.spec.busy, fmu.md
    slave = make()
    busy.run_to(slave, md, save)
    states = States.of(slave)
    state = states.get()
    first = busy.run_from(slave, md, save)
    busy.check_rest(first)
    if how == "get/set":
        target = slave
    else:
        blob = states.serialize(state)
        assert states.serialize(state) == blob, "serializing twice must give the same bytes"
        states.free(state)
        target = slave if how == "serialized, same instance" else make(name="other")
        state = States.of(target).deserialize(blob)
    States.of(target).set(state)
    again = busy.run_from(target, md, save)
    States.of(target).free(state)
    assert_same_run(first, again)
