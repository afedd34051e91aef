"""The FMI 3.0 Co-Simulation FMUs checked through fmpy's FMU3Slave, on both FMUs: fmpy finds no
problem, the header and capabilities of the shared contract, the FMI 2.0 FMU's variables under
FMI 3.0 types and value references, refused calls and parameters (each named and changing
nothing), FMU state get/set/serialize and reset.

Each test runs on each FMU (the `fmu3` fixture), with the data of plant_spec and controller_spec
that the FMI 2.0 tests use. A refused call must change nothing: the instance then finishes its
FMU's reference run (`reference3`) bit for bit."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from ctypes import byref, c_bool, c_double, c_int32, c_int64

import pytest
from fmpy.fmi3 import (fmi3ClockUpdateCallback, fmi3Error, fmi3LockPreemptionCallback,
                       fmi3LogMessageCallback, fmi3UnlockPreemptionCallback)
from fmpy.validation import validate_fmu

import fmi_checks
from fmi_checks import cases
import fmi_host as H
from conftest import SPECS
from dualarm.cosim import fmus
from fmi_host import assert_same_run, last_error, raw, reals, refs


# ============================================================================================
# 1. The archive and its modelDescription


def test_validate_fmu_reports_no_problem(fmu3):
    assert validate_fmu(fmu3.path) == []


def test_fmpy_validate_cli_exits_with_zero_problems(fmu3):
    # The CLI's exit status is the number of problems found.
    cli = subprocess.run([sys.executable, "-m", "fmpy", "validate", fmu3.path],
                         capture_output=True, text=True, timeout=60)
    assert cli.returncode == 0, cli.stdout + cli.stderr


def raw_description(fmu) -> ET.Element:
    with zipfile.ZipFile(fmu.path) as zf:
        return ET.fromstring(zf.read("modelDescription.xml"))


# The CoSimulation element's capabilities, as the FMI 3.0 FMUs declare them (an absent flag is false).
CAPABILITIES = {
    "canHandleVariableCommunicationStepSize": True,
    "canGetAndSetFMUState": True,
    "canSerializeFMUState": True,
    "providesIntermediateUpdate": False,
    "hasEventMode": False,
    "canReturnEarlyAfterIntermediateUpdate": False,
}
# The plant computes exact directional derivatives, and the adjoint from the same Jacobian; the
# controller has none.
DERIVATIVES = {"plant": True, "controller": False}


def test_header_and_capabilities(fmu3, packages):
    md, root = fmu3.md, raw_description(fmu3)
    assert md.fmiVersion.startswith("3.0")
    assert root.get("modelName") == packages[fmu3.spec.name].md.modelName
    assert md.guid  # the instantiationToken
    assert root.find("ScheduledExecution") is None
    cs, me = root.find("CoSimulation"), root.find("ModelExchange")
    assert cs.get("modelIdentifier") == me.get("modelIdentifier") == fmu3.spec.model_identifier
    assert {k: cs.get(k, "false") == "true" for k in CAPABILITIES} == CAPABILITIES
    derivatives = DERIVATIVES[fmu3.spec.name]
    for element in (cs, me):
        for flag in ("providesDirectionalDerivatives", "providesAdjointDerivatives"):
            assert (element.get(flag, "false") == "true") == derivatives, (element.tag, flag)


def test_archive_holds_the_library_under_the_fmi3_platform_tuple(fmu3):
    with zipfile.ZipFile(fmu3.path) as zf:
        names = zf.namelist()
    assert f"binaries/x86_64-linux/{fmu3.spec.model_identifier}.so" in names
    assert "documentation/index.html" in names
    assert not [n for n in names if "\\" in n or n.startswith(("/", "."))]


def test_instantiation_tokens_differ(packages3):
    assert packages3["plant"].md.guid != packages3["controller"].md.guid


# The FMI 3.0 type of each FMI 2.0 type.
TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}


def test_variables_are_the_fmi2_ones_with_fmi3_types_and_value_references(fmu3, packages):
    two = packages[fmu3.spec.name].md
    three = {v.name: v for v in fmu3.md.modelVariables}
    time = three.pop("time")
    assert (time.valueReference, time.causality, time.type, time.start) == (0, "independent", "Float64", None)
    assert list(three) == [v.name for v in two.modelVariables]
    for v2 in two.modelVariables:
        v3 = three[v2.name]
        assert v3.type == TYPES[v2.type], v2.name
        assert v3.valueReference == v2.valueReference + 1, v2.name
        same = ("description", "causality", "variability", "unit", "displayUnit")
        assert [getattr(v3, a) for a in same] == [getattr(v2, a) for a in same], v2.name
        assert fmus.start_value(v3) == fmus.start_value(v2), v2.name
        if v2.type == "Enumeration":
            assert v3.declaredType.name == v2.declaredType.name
            assert fmus.enumeration(v3) == fmus.enumeration(v2)


# ============================================================================================
# 2. Instantiation


def test_other_fmus_token_is_refused(make3, fmu3, packages3):
    other = next(p for name, p in packages3.items() if name != fmu3.spec.name)
    slave = make3(guid=other.md.guid, instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave.instantiate(logMessage=slave.recording_log_message)
    assert not slave.component
    assert last_error(slave).text.startswith("fmi3InstantiateCoSimulation: ")


def test_scheduled_execution_is_not_offered(make3, fmu3):
    # Not in the modelDescription: its instantiate function returns NULL; Model Exchange's
    # makes an instance.
    slave = make3(instantiate=False)
    log = fmi3LogMessageCallback(slave.recording_log_message)  # alive for the calls
    token, resources = fmu3.md.guid.encode(), b""
    me = slave.fmi3InstantiateModelExchange(b"me", token, resources, False, False, None, log)
    assert me
    slave.fmi3FreeInstance(me)
    noop = fmi3ClockUpdateCallback(lambda _env: None)
    lock, unlock = fmi3LockPreemptionCallback(lambda: None), fmi3UnlockPreemptionCallback(lambda: None)
    assert not slave.fmi3InstantiateScheduledExecution(b"se", token, resources, False, False, None, log,
                                                       noop, lock, unlock)


# ============================================================================================
# 3. Refused calls, arguments and parameters: each refused with a message and changing nothing


def _do_step(t, h):
    def call(s, md):
        flags = [c_bool() for _ in range(3)]
        return raw(s, "fmi3DoStep", c_double(t), c_double(h), c_bool(True),
                   *(byref(f) for f in flags), byref(c_double()))
    return call


def refused(spec):
    """(what, state, call(slave, md) -> status, words the message must contain, after its
    function's name), with the variables of `spec.roles`."""
    r, vr = spec.roles, H.vr
    wrong_width = ("fmi3SetInt32", c_int32) if r.integer_type == "Enumeration" else ("fmi3SetInt64", c_int64)
    return [
        ("doStep before initialization", "Instantiated", _do_step(0.0, spec.h), ["illegal call sequence"]),
        ("doStep in initialization mode", "InitializationMode", _do_step(0.0, spec.h),
         ["illegal call sequence"]),
        ("doStep h=0", "StepComplete", _do_step(0.0, 0.0), ["communicationStepSize"]),
        ("doStep t ahead", "StepComplete", _do_step(0.5, spec.h), ["currentCommunicationPoint"]),
        ("getFloat64 NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi3GetFloat64", refs(*vr(md, r.real_output)), 1, None, 1), ["NULL"]),
        ("setFloat64 NULL vr", "StepComplete",
         lambda s, md: raw(s, "fmi3SetFloat64", None, 1, reals(5.0), 1), ["NULL"]),
        # A refused array call is all or nothing: the real input must not take the 5.
        ("setFloat64 unknown vr", "StepComplete",
         lambda s, md: raw(s, "fmi3SetFloat64", refs(*vr(md, r.real_input), 999_999), 2, reals(5.0, 5.0), 2),
         ["999999"]),
        ("setFloat64 nValues short", "StepComplete",
         lambda s, md: raw(s, "fmi3SetFloat64", refs(*vr(md, r.real_input, r.other_real_input)), 2,
                           reals(5.0, 5.0), 1), ["nValues = 1", "nValueReferences = 2"]),
        ("setFloat64 on a Boolean", "StepComplete",
         lambda s, md: raw(s, "fmi3SetFloat64", refs(*vr(md, r.other_real_input, r.boolean)), 2,
                           reals(5.0, 1.0), 2), ["Boolean"]),
        ("integer of the wrong width", "Instantiated",
         lambda s, md: raw(s, wrong_width[0], refs(*vr(md, r.integer)), 1, (wrong_width[1] * 1)(0), 1),
         [TYPES[r.integer_type]]),
        ("setFloat64 on an output", "StepComplete",
         lambda s, md: raw(s, "fmi3SetFloat64", refs(*vr(md, r.real_output)), 1, reals(1.0), 1),
         [r.real_output]),
        ("fixed parameter after initialization", "StepComplete",
         lambda s, md: raw(s, "fmi3SetFloat64", refs(*vr(md, r.fixed_parameter)), 1, reals(2.0), 1),
         [r.fixed_parameter]),
        *[(f"{name} = nan", "StepComplete",
           lambda s, md, name=name: raw(s, "fmi3SetFloat64", refs(*vr(md, name)), 1, reals(math.nan), 1),
           [f"{name} = ", "not a finite number"]) for name in spec.non_finite_inputs],
        ("getFMUState NULL", "StepComplete", lambda s, md: raw(s, "fmi3GetFMUState", None), ["NULL"]),
    ]


@pytest.mark.parametrize("fmu3,state,call,words", cases(refused), indirect=["fmu3"])
def test_refused_calls_are_named_and_change_nothing(make3, fmu3, reference3, state, call, words):
    slave = make3()
    seen = {}
    run = fmu3.spec.scenario.run(slave, fmu3.md, state,
                                 disturb=lambda s: seen.setdefault("status", call(s, fmu3.md)))
    assert seen["status"] == fmi3Error
    text = last_error(slave).text
    assert re.match(r"fmi3\w+: ", text) and all(w in text for w in words), text
    assert_same_run(run, reference3)


@pytest.mark.parametrize("fmu3,bad", cases(lambda s: [(b.what, b) for b in s.bad_parameters]),
                         indirect=["fmu3"])
def test_bad_parameter_refused_at_exit_initialization_then_fixable(make3, fmu3, reference3, bad):
    fmi_checks.check_bad_parameter(make3, fmu3, reference3, bad)


# ============================================================================================
# 4. FMU state and reset: the rest of a run reproduced bit for bit


@pytest.mark.parametrize("fmu3,save", cases(lambda s: list(s.busy.saves.items())), indirect=["fmu3"])
@pytest.mark.parametrize("how", fmi_checks.STATE_REPLAYS)
def test_fmu_state_reproduces_the_rest_of_the_run(make3, fmu3, how, save):
    fmi_checks.check_state_replay(make3, fmu3, how, save)


@pytest.mark.parametrize("damage", fmi_checks.DAMAGES.values(), ids=fmi_checks.DAMAGES.keys())
def test_damaged_serialized_state_is_refused(make3, fmu3, reference3, damage):
    fmi_checks.check_damaged_state_refused(make3, fmu3, reference3, damage)


@pytest.mark.parametrize("terminate_first", [False, True], ids=["from StepMode", "from Terminated"])
def test_reset_then_new_run_equals_fresh_instance(make3, fmu3, terminate_first):
    fmi_checks.check_reset(make3, fmu3, terminate_first)
