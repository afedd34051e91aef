"""DualArmPlant through fmpy: the archive and its modelDescription, simulate_fmu, the FMI 2.0
Co-Simulation rules as a master exercises them, and the physics a control engineer expects."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET
import zipfile
from ctypes import byref, c_double, c_int, c_uint

import fmpy
import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2Discard, fmi2Error, fmi2LastSuccessfulTime,
                        fmi2Terminated)
from fmpy.validation import validate_fmu

import fmi_host as H
from fmi_host import texts

PI = math.pi

# --------------------------------------------------------------------------------------------
# The interface of the issue

INPUTS = [*(f"u[{i}]" for i in range(1, 5)), "grasp", *(f"w_ext[{i}]" for i in range(1, 5))]
OUTPUTS = H.ALL_OUTPUTS
BOOLEAN = {"grasp"}
INTEGER = {"noise.seed"}
DIMENSIONLESS = {"mu"}

# Parameters with the paper's values (Appendix, Fig. 5) and the model notes' choices.
PARAMETERS = {
    **{f"m[{i}]": 1.0 for i in range(1, 5)},
    **{f"I[{i}]": 0.0833 for i in range(1, 5)},
    **{f"L[{i}]": 1.0 for i in range(1, 5)},
    **{f"k[{i}]": 0.5 for i in range(1, 5)},
    **{f"b[{i}]": 100.0 for i in range(1, 5)},
    "mu": 0.3,
    "d1": 0.2,
    "d2": 1.0,
    "g": 9.81,
    "load.m0": 1.0,
    "load.m1": 2.0,
    "load.t_mass": 2.1,
    "load.x0": 0.0,
    "load.y0": 1.5,
    "load.T_f": 0.005,
    "noise.sigma": 10.0,
    "noise.period": 0.001,
    "noise.seed": 1,
    "theta0[1]": 0.0,
    "theta0[2]": PI / 2,
    "theta0[3]": PI,
    "theta0[4]": -PI / 2,
    **{f"omega0[{i}]": 0.0 for i in range(1, 5)},
    "solver.h_max": 1e-4,
}

H_STEP = 1e-4
QUIET = {"noise.sigma": 0.0}


def expected_type(name: str) -> str:
    return "Boolean" if name in BOOLEAN else "Integer" if name in INTEGER else "Real"


# --------------------------------------------------------------------------------------------
# Raw FMI calls: status codes instead of exceptions, NULL pointers where asked


def raw(slave: FMU2Slave, function: str, *args) -> int:
    return getattr(slave.dll, function)(slave.component, *args)


def refs(*vrs: int):
    return (c_uint * len(vrs))(*vrs)


def reals(*values: float):
    return (c_double * len(values))(*values)


def last_error(slave: FMU2Slave) -> H.LogRecord:
    errors = [m for m in slave.messages if m.status == fmi2Error]
    assert errors, f"nothing logged at status fmi2Error; log: {texts(slave)}"
    return errors[-1]


# --------------------------------------------------------------------------------------------
# One short reference scenario for "the refused call changed nothing": drive an instance to a
# state at t = 0, disturb it, finish the run, and compare with an undisturbed instance. Inputs
# are set once, before initialization, so a call that changed one would show in the outputs.

SCENARIO_INPUTS = {"u[1]": 20.0, "u[4]": -10.0, "w_ext[2]": 3.0}
SCENARIO_STEPS = 200

_SCENARIO = H.Scenario(SCENARIO_INPUTS, OUTPUTS, SCENARIO_STEPS, H_STEP)
drive, finish, scenario = _SCENARIO.drive, _SCENARIO.finish, _SCENARIO.run


def assert_same_run(a: dict, b: dict, names=None) -> None:
    for name in names or a:
        assert np.array_equal(a[name], b[name]), (
            f"{name} differs (first at sample {int(np.argmax(a[name] != b[name]))})"
        )


@pytest.fixture
def reference(make_plant, plant_md):
    return scenario(make_plant(name="reference"), plant_md)


# ============================================================================================
# 1. The archive and its modelDescription


def test_validate_fmu_reports_no_problem(plant_fmu):
    assert validate_fmu(str(plant_fmu)) == []


def test_fmpy_validate_cli_exits_with_zero_problems(plant_fmu):
    # The CLI's exit status is the number of problems found.
    cli = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(plant_fmu)],
                         capture_output=True, text=True, timeout=60)
    assert cli.returncode == 0, cli.stdout + cli.stderr


def test_archive_layout(plant_fmu):
    with zipfile.ZipFile(plant_fmu) as zf:
        names = zf.namelist()
    for required in ["modelDescription.xml", "binaries/linux64/DualArmPlant.so",
                     "documentation/index.html"]:
        assert required in names
    assert not [n for n in names if "\\" in n or n.startswith(("/", "."))]


def test_every_variable_has_a_description(plant_md):
    assert [v.name for v in plant_md.modelVariables if not (v.description or "").strip()] == []


def test_units_are_declared(plant_md):
    declared = {u.name: u for u in plant_md.unitDefinitions}
    display = {d.name for u in plant_md.unitDefinitions for d in u.displayUnits}
    interface = [v for v in plant_md.modelVariables
                 if v.type == "Real" and v.causality in ("parameter", "input", "output")]
    assert interface
    missing = [v.name for v in interface if v.name not in DIMENSIONLESS and not v.unit]
    assert missing == [], "variables without a unit"
    undeclared = [(v.name, v.unit) for v in interface if v.unit and v.unit not in declared]
    assert undeclared == [], "units missing from UnitDefinitions"
    bad_display = [(v.name, v.displayUnit) for v in interface
                   if v.displayUnit and v.displayUnit not in display]
    assert bad_display == []


@pytest.mark.parametrize("name", INPUTS)
def test_input_exists(plant_md, name):
    v = H.variables(plant_md)[name]
    assert (v.causality, v.type) == ("input", expected_type(name))
    assert v.start is not None, "inputs need a start value"


@pytest.mark.parametrize("name", OUTPUTS)
def test_output_exists(plant_md, name):
    v = H.variables(plant_md)[name]
    assert (v.causality, v.type) == ("output", "Real")


def test_inputs_and_outputs_are_exactly_the_interface(plant_md):
    by_causality = lambda c: [v.name for v in plant_md.modelVariables if v.causality == c]
    assert sorted(by_causality("input")) == sorted(INPUTS)
    assert sorted(by_causality("output")) == sorted(OUTPUTS)


@pytest.mark.parametrize("name,start", list(PARAMETERS.items()))
def test_parameter_start_value(plant_md, name, start):
    v = H.variables(plant_md)[name]
    assert (v.causality, v.type) == ("parameter", expected_type(name))
    assert v.variability in ("fixed", "tunable")
    if v.type == "Integer":
        assert int(v.start) == start
    else:
        assert float(v.start) == pytest.approx(start, rel=1e-15, abs=0.0)


def test_model_structure_lists_exactly_the_outputs_without_dependencies(plant_fmu):
    # Read the raw XML: fmpy turns a missing dependencies attribute and an empty one alike
    # into "no dependencies", but for other tools a missing one means "all inputs".
    with zipfile.ZipFile(plant_fmu) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    variables = root.find("ModelVariables").findall("ScalarVariable")
    output_indices = [str(i) for i, v in enumerate(variables, start=1)
                      if v.get("causality") == "output"]
    unknowns = root.find("ModelStructure").find("Outputs").findall("Unknown")
    assert [u.get("index") for u in unknowns] == output_indices
    assert [u.get("dependencies") for u in unknowns] == [""] * len(output_indices)


def perturbed(v) -> object:
    if v.type == "Boolean":
        return v.start not in ("true", "1")
    if v.type == "Integer":
        return int(v.start) + 1
    return float(v.start) * 1.1 + 0.1


@pytest.mark.parametrize("known", INPUTS + list(PARAMETERS))
def test_initial_unknowns_list_the_knowns_they_depend_on(make_plant, plant_md, known):
    # In initialization mode a master may set a known and read the initial unknowns; it relies
    # on InitialUnknowns/dependencies to order that (FMI 2.0.4, 2.2.8). So every output whose
    # initial value changes with a known must list it.
    listed = {u.variable.name: {d.name for d in u.dependencies or []}
              for u in plant_md.initialUnknowns}
    assert sorted(listed) == sorted(OUTPUTS)
    slave = make_plant()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    refs_ = H.vr(plant_md, *OUTPUTS)
    before = slave.getReal(refs_)
    H.set_values(slave, plant_md, {known: perturbed(H.variables(plant_md)[known])})
    after = slave.getReal(refs_)
    changed = [o for o, b, a in zip(OUTPUTS, before, after) if a != b]
    assert [o for o in changed if known not in listed[o]] == [], \
        f"initial values that change with {known} without listing it"


def test_default_experiment(plant_md):
    de = plant_md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 5.0, 1e-4)


def test_header(plant_md):
    assert plant_md.fmiVersion == "2.0"
    assert plant_md.variableNamingConvention == "structured"
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}",
                        plant_md.guid, re.IGNORECASE), plant_md.guid
    cs = plant_md.coSimulation
    assert cs.modelIdentifier == "DualArmPlant"
    # The tests below rely on these capabilities.
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


# ============================================================================================
# 2. fmpy.simulate_fmu


def input_signal(rows):
    """A structured array over time and every input (fmpy warns about inputs left out)."""
    names = ["time", *INPUTS]
    dtype = [(n, np.bool_ if n in BOOLEAN else np.float64) for n in names]
    return np.array([tuple(r.get(n, 0.0) for n in names) for r in rows], dtype=dtype)


@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["positive", "negative"])
def test_simulate_fmu_torque_step_turns_joint_1_its_way(plant_fmu, sign):
    # 100 N m against b = 100 N m s: joint 1 settles near 1 rad/s within ~0.1 s.
    torque = 100.0 * sign
    signal = input_signal([
        {"time": 0.0}, {"time": 0.1},
        {"time": 0.1, "u[1]": torque}, {"time": 0.5, "u[1]": torque},
    ])
    result = fmpy.simulate_fmu(str(plant_fmu), stop_time=0.5, output_interval=1e-3, input=signal)
    t = result["time"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(0.5)
    for name in OUTPUTS:
        assert np.all(np.isfinite(result[name])), name
    before, after = t <= 0.1, t >= 0.3
    theta1, omega1 = result["theta[1]"], result["omega[1]"]
    # Before the step only the noise (sigma 10 N m, 1 ms samples) moves the arm: milliradians.
    assert np.max(np.abs(theta1[before])) < 0.01
    assert np.all(sign * omega1[after] > 0.5)
    assert sign * (theta1[-1] - theta1[t <= 0.1][-1]) > 0.25
    # The other arm is not driven and not grasped: it only feels the noise.
    assert np.max(np.abs(result["theta[3]"] - PI)) < 0.01


def test_simulate_fmu_reaches_a_stop_time_between_output_points(plant_fmu, make_plant, plant_md):
    stop = 0.0105  # 10.5 output intervals: the last communication step is 0.5 ms
    result = fmpy.simulate_fmu(str(plant_fmu), stop_time=stop, output_interval=1e-3)
    assert result["time"][-1] == pytest.approx(stop, abs=1e-12)
    # The short last step integrates exactly to the stop time: the same seed gives the same
    # disturbances at any communication step, so a run in 0.1 ms steps ends in the same state.
    fine = H.run_plant(make_plant(), plant_md, 105, h=H_STEP)
    for name in H.ARMS:
        assert result[name][-1] == pytest.approx(fine[name][-1], rel=1e-9, abs=1e-12), name


# ============================================================================================
# 3. The FMI rules, with a hand-written FMU2Slave master


def _do_step(slave):
    return raw(slave, "fmi2DoStep", c_double(0.0), c_double(H_STEP), c_int(1))


def _get_real(slave):
    # Refused for the state, whatever the value reference.
    return raw(slave, "fmi2GetReal", refs(0), 1, reals(0.0))


def _set_fixed_parameter(md):
    def call(slave):
        return raw(slave, "fmi2SetReal", refs(*H.vr(md, "m[1]")), 1, reals(2.0))
    return call


ILLEGAL_SEQUENCES = [
    # (what, state the instance is in, call, expected message)
    ("doStep before initialization", "Instantiated", _do_step,
     "fmi2DoStep: illegal call sequence in state Instantiated"),
    ("doStep in initialization mode", "InitializationMode", _do_step,
     "fmi2DoStep: illegal call sequence in state InitializationMode"),
    ("getReal in Instantiated", "Instantiated", _get_real,
     "fmi2GetReal: illegal call sequence in state Instantiated"),
    ("exitInitializationMode twice", "StepComplete",
     lambda s: raw(s, "fmi2ExitInitializationMode"),
     "fmi2ExitInitializationMode: illegal call sequence in state StepComplete"),
    ("enterInitializationMode after initialization", "StepComplete",
     lambda s: raw(s, "fmi2EnterInitializationMode"),
     "fmi2EnterInitializationMode: illegal call sequence in state StepComplete"),
    ("setupExperiment after initialization", "StepComplete",
     lambda s: raw(s, "fmi2SetupExperiment", 0, c_double(0.0), c_double(1.0), 0, c_double(0.0)),
     "fmi2SetupExperiment: illegal call sequence in state StepComplete"),
    ("doStep after terminate", "Terminated", _do_step,
     "fmi2DoStep: illegal call sequence in state Terminated"),
]


@pytest.mark.parametrize("state,call,message",
                         [c[1:] for c in ILLEGAL_SEQUENCES], ids=[c[0] for c in ILLEGAL_SEQUENCES])
def test_illegal_call_sequence_is_refused_and_harmless(make_plant, plant_md, reference,
                                                       state, call, message):
    slave = make_plant()
    seen = {}
    run = scenario(slave, plant_md, state, disturb=lambda s: seen.setdefault("status", call(s)))
    assert seen["status"] == fmi2Error
    assert last_error(slave).text == message
    assert_same_run(run, reference)


def test_fixed_parameter_after_initialization_is_refused(make_plant, plant_md, reference):
    slave = make_plant()
    seen = {}
    run = scenario(slave, plant_md, "StepComplete",
                   disturb=lambda s: seen.setdefault("status", _set_fixed_parameter(plant_md)(s)))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2SetReal: ") and "m[1]" in text, text
    assert slave.getReal(H.vr(plant_md, "m[1]")) == [1.0]
    assert_same_run(run, reference)


def test_wrong_guid_is_refused_with_a_message(make_plant, plant_md):
    # One hex digit off: the FMU must compare the whole GUID.
    last = plant_md.guid[-2]
    wrong = plant_md.guid[:-2] + ("0" if last != "0" else "1") + "}"
    slave = make_plant(guid=wrong, instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave.instantiate(callbacks=slave.recording_callbacks)
    assert slave.component is None
    assert any("wrong GUID" in t for t in texts(slave)), texts(slave)
    assert last_error(slave).text.startswith("fmi2Instantiate: ")


RIGHT_GUID = "the FMU's GUID"


@pytest.mark.parametrize("name,fmu_type,guid,words", [
    (b"p", 1, b"{00000000-0000-0000-0000-000000000000}", ["wrong GUID"]),
    (b"p", 1, b"", ["wrong GUID"]),
    (b"p", 1, None, ["wrong GUID", "NULL"]),
    (b"p", 0, RIGHT_GUID, ["fmi2CoSimulation"]),
    (b"", 1, RIGHT_GUID, ["instanceName"]),
    (None, 1, RIGHT_GUID, ["instanceName"]),
], ids=["other GUID", "empty GUID", "NULL GUID", "Model Exchange", "empty name", "NULL name"])
def test_instantiate_refusals_return_null_and_say_why(make_plant, plant_md, name, fmu_type,
                                                      guid, words):
    slave = make_plant(instantiate=False)
    if guid == RIGHT_GUID:
        guid = plant_md.guid.encode()
    c = slave.dll.fmi2Instantiate(name, fmu_type, guid, None, byref(slave.recording_callbacks),
                                  0, 0)
    assert c is None
    text = last_error(slave).text
    assert text.startswith("fmi2Instantiate: ") and all(w in text for w in words), text


def _invalid_argument_cases():
    # (what, state, call(slave, md) -> status, words the message must contain)
    vr = H.vr
    return [
        ("getReal NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi2GetReal", refs(*vr(md, "theta[1]")), 1, None),
         ["fmi2GetReal", "NULL"]),
        ("getReal NULL vr", "StepComplete",
         lambda s, md: raw(s, "fmi2GetReal", None, 1, reals(0.0)), ["fmi2GetReal", "NULL"]),
        ("setReal NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, "u[1]")), 1, None),
         ["fmi2SetReal", "NULL"]),
        ("setReal NULL vr", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", None, 1, reals(5.0)), ["fmi2SetReal", "NULL"]),
        ("setBoolean NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi2SetBoolean", refs(*vr(md, "grasp")), 1, None),
         ["fmi2SetBoolean", "NULL"]),
        # A refused array call is all or nothing: u[1] must not take the 5.
        ("setReal unknown vr", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, "u[1]"), 999_999), 2, reals(5.0, 5.0)),
         ["fmi2SetReal", "999999"]),
        ("getReal unknown vr", "StepComplete",
         lambda s, md: raw(s, "fmi2GetReal", refs(999_999), 1, reals(0.0)),
         ["fmi2GetReal", "999999"]),
        ("setReal on a Boolean", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, "u[2]", "grasp")), 2, reals(5.0, 1.0)),
         ["fmi2SetReal", "Boolean"]),
        ("setReal on an Integer", "Instantiated",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, "noise.seed")), 1, reals(7.0)),
         ["fmi2SetReal", "Integer"]),
        ("setInteger on a Real", "Instantiated",
         lambda s, md: raw(s, "fmi2SetInteger", refs(*vr(md, "noise.sigma")), 1, (c_int * 1)(0)),
         ["fmi2SetInteger", "Real"]),
        ("setBoolean on a Real", "StepComplete",
         lambda s, md: raw(s, "fmi2SetBoolean", refs(*vr(md, "u[1]")), 1, (c_int * 1)(1)),
         ["fmi2SetBoolean", "Real"]),
        ("getInteger on a Real", "StepComplete",
         lambda s, md: raw(s, "fmi2GetInteger", refs(*vr(md, "theta[1]")), 1, (c_int * 1)()),
         ["fmi2GetInteger", "Real"]),
        ("setReal on an output", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, "theta[1]")), 1, reals(1.0)),
         ["fmi2SetReal", "theta[1]"]),
        ("getFMUstate NULL", "StepComplete",
         lambda s, md: raw(s, "fmi2GetFMUstate", None), ["fmi2GetFMUstate", "NULL"]),
        ("setFMUstate NULL", "StepComplete",
         lambda s, md: raw(s, "fmi2SetFMUstate", None), ["fmi2SetFMUstate", "NULL"]),
    ]


INVALID_ARGUMENTS = _invalid_argument_cases()


@pytest.mark.parametrize("state,call,words", [c[1:] for c in INVALID_ARGUMENTS],
                         ids=[c[0] for c in INVALID_ARGUMENTS])
def test_invalid_arguments_are_refused_and_change_nothing(make_plant, plant_md, reference,
                                                          state, call, words):
    slave = make_plant()
    seen = {}
    run = scenario(slave, plant_md, state,
                   disturb=lambda s: seen.setdefault("status", call(s, plant_md)))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert all(w in text for w in words), text
    assert_same_run(run, reference)


def test_null_instance_is_refused(make_plant):
    slave = make_plant()
    assert slave.dll.fmi2DoStep(None, c_double(0.0), c_double(H_STEP), c_int(1)) == fmi2Error
    assert slave.dll.fmi2GetReal(None, refs(9), 1, reals(0.0)) == fmi2Error
    slave.dll.fmi2FreeInstance(None)  # must not crash


@pytest.mark.parametrize("name,bad,good", [
    ("m[1]", -1.0, 1.0),
    ("mu", 0.0, 0.3),
    ("L[2]", 0.0, 1.0),
    ("noise.period", 0.0, 0.001),
])
def test_bad_parameter_refused_at_exit_initialization_then_fixable(
        make_plant, plant_md, reference, name, bad, good):
    slave = make_plant()
    H.set_values(slave, plant_md, {name: bad, **SCENARIO_INPUTS})
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    assert raw(slave, "fmi2ExitInitializationMode") == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2ExitInitializationMode: ") and name in text, text
    assert re.search(rf"{re.escape(name)} = {bad:g}\b", text), text
    # Still in initialization mode: correct the value and initialize.
    H.set_values(slave, plant_md, {name: good})
    run = finish(slave, plant_md, "InitializationMode")
    assert_same_run(run, reference)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize("name", ["u[1]", "w_ext[3]"])
def test_non_finite_input_refused(make_plant, plant_md, reference, name, value):
    slave = make_plant()
    seen = {}
    run = scenario(slave, plant_md, "StepComplete", disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2SetReal", refs(*H.vr(plant_md, name)), 1, reals(value))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2SetReal: ") and name in text, text
    assert_same_run(run, reference)


@pytest.mark.parametrize("t,h,words", [
    (0.0, 0.0, ["communicationStepSize"]),
    (0.0, -1e-4, ["communicationStepSize"]),
    (0.0, math.nan, ["communicationStepSize"]),
    (0.0, math.inf, ["communicationStepSize"]),
    (0.5, 1e-4, ["currentCommunicationPoint", "0.5"]),
    (-1e-4, 1e-4, ["currentCommunicationPoint"]),
    (math.nan, 1e-4, ["currentCommunicationPoint"]),
], ids=["h=0", "h<0", "h=nan", "h=inf", "t ahead", "t behind", "t=nan"])
def test_bad_do_step_refused(make_plant, plant_md, reference, t, h, words):
    slave = make_plant()
    seen = {}
    run = scenario(slave, plant_md, "StepComplete", disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2DoStep", c_double(t), c_double(h), c_int(1))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2DoStep: ") and all(w in text for w in words), text
    assert_same_run(run, reference)


def test_step_past_stop_time_refused(make_plant, plant_md):
    slave = make_plant()
    slave.setupExperiment(startTime=0.0, stopTime=1e-3)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    H.step(slave, plant_md, 0, 10, h=H_STEP)
    assert raw(slave, "fmi2DoStep", c_double(1e-3), c_double(H_STEP), c_int(1)) == fmi2Error
    assert "stopTime" in last_error(slave).text


def test_diverging_step_is_discarded_and_recoverable(make_plant, plant_md, reference):
    slave = make_plant(logging_on=True)
    H.initialize(slave, plant_md, inputs={"u[1]": 1e300, "u[2]": -1e300})
    assert raw(slave, "fmi2DoStep", c_double(0.0), c_double(1e-3), c_int(1)) == fmi2Discard
    assert any(m.status == fmi2Discard and m.category == "logStatusDiscard"
               for m in slave.messages), texts(slave)
    # What a master asks after fmi2Discard (FMI 2.0.4, 4.2.3).
    reached = slave.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 <= reached < 1e-3
    assert slave.getBooleanStatus(fmi2Terminated) is False
    assert all(math.isfinite(x) for x in slave.getReal(H.vr(plant_md, *OUTPUTS)))
    assert raw(slave, "fmi2DoStep", c_double(reached), c_double(H_STEP), c_int(1)) == fmi2Error
    assert last_error(slave).text == "fmi2DoStep: illegal call sequence in state StepFailed"
    slave.terminate()
    slave.reset()
    assert_same_run(scenario(slave, plant_md, "Instantiated"), reference)


def test_same_seed_same_run_at_any_communication_step(make_plant, plant_md):
    # Disturbance samples are a function of seed and time only, and doStep breaks its internal
    # steps at every sample boundary: the communication grid must not change the result beyond
    # the integrator's own truncation error.
    t_end = 0.03
    runs = {h: H.run_plant(make_plant(name=f"h{h}"), plant_md, round(t_end / h), h=h,
                           inputs={"u[1]": 20.0}, outputs=H.ARMS + H.NOISE)
            for h in (1e-4, 2.5e-4, 3e-4, 1e-3, 0.03)}
    fine = runs[1e-4]
    assert np.ptp(fine["w[1]"]) > 0
    for h, run in runs.items():
        assert run["time"][-1] == pytest.approx(t_end)
        for name in H.ARMS:
            assert run[name][-1] == pytest.approx(fine[name][-1], rel=1e-9, abs=1e-9), (h, name)
        for name in H.NOISE:
            assert run[name][-1] == fine[name][-1], (h, name)


# A busy scenario for the reproducibility tests: noise on, torques that vary every step, the
# grasp closing half way, the load-mass step inside the run.
BUSY_PARAMETERS = {"load.t_mass": 0.25}


def busy_inputs(grasp_step: int):
    return {
        "u[1]": lambda k, t: 30.0 * math.sin(40.0 * t),
        "u[2]": lambda k, t: -15.0 + 0.01 * k,
        "u[3]": lambda k, t: 25.0 * math.cos(25.0 * t),
        "grasp": lambda k, t: k >= grasp_step,
    }


REPRO = ["theta[1]", "theta[4]", "omega[2]", "omega[3]", "F1", "F2", "load.y", "w[1]", "w[4]"]


@pytest.mark.parametrize("terminate_first", [False, True], ids=["from StepComplete",
                                                                "from Terminated"])
def test_reset_then_new_run_equals_fresh_instance(make_plant, plant_md, terminate_first):
    inputs = busy_inputs(1000)
    used = make_plant(name="reused")
    # A first run with other parameters and inputs, which reset must all undo.
    H.run_plant(used, plant_md, 700, parameters={"noise.seed": 7, "m[2]": 1.5, "mu": 0.5},
                inputs={**busy_inputs(300), "w_ext[1]": 4.0})
    if terminate_first:
        used.terminate()
    used.reset()
    again = H.run_plant(used, plant_md, 2000, parameters=BUSY_PARAMETERS, inputs=inputs,
                        outputs=REPRO)
    fresh = H.run_plant(make_plant(name="fresh"), plant_md, 2000, parameters=BUSY_PARAMETERS,
                        inputs=inputs, outputs=REPRO)
    assert np.ptp(fresh["w[1]"]) > 0, "noise must be on for this test"
    assert_same_run(again, fresh)


@pytest.mark.parametrize("save", [1000, 2000], ids=["saved before the grasp",
                                                    "saved while holding"])
@pytest.mark.parametrize("how", ["get/set", "serialized, same instance",
                                 "serialized, other instance"])
def test_fmu_state_reproduces_the_rest_of_the_run(make_plant, plant_md, how, save):
    # 3000 steps; the grasp closes at step 1500 and the load mass steps at 2500, so a state
    # saved at 1000 must replay the closing, one saved at 2000 must carry the grasp itself.
    steps, inputs = 3000, busy_inputs(1500)
    slave = make_plant()
    H.run_plant(slave, plant_md, save, parameters=BUSY_PARAMETERS, inputs=inputs)
    state = slave.getFMUstate()
    first = H.step(slave, plant_md, save, steps - save, inputs=inputs)
    assert np.ptp(first["F1"]) > 0 and np.ptp(first["load.m"]) > 0

    if how == "get/set":
        target = slave
    else:
        blob = slave.serializeFMUstate(state)
        assert slave.serializeFMUstate(state) == blob, "serializing twice must give the same bytes"
        slave.freeFMUstate(state)
        target = slave if how == "serialized, same instance" else make_plant(name="other")
        state = target.deSerializeFMUstate(blob)
    target.setFMUstate(state)
    again = H.step(target, plant_md, save, steps - save, inputs=inputs)
    target.freeFMUstate(state)
    assert_same_run(first, again)


@pytest.mark.parametrize("damage", [
    lambda b: b[:-1],
    lambda b: b[: len(b) // 2],
    lambda b: b[:9],
    lambda b: b"",
    lambda b: b + b"\0",
    lambda b: flip(b, len(b) // 2),
    lambda b: flip(b, 20),  # inside the GUID
    lambda b: flip(b, len(b) - 1),  # the checksum
    lambda b: b"\0" * len(b),
], ids=["truncated by 1", "half", "header only", "empty", "extended", "payload bit",
        "GUID bit", "checksum bit", "zeros"])
def test_damaged_serialized_state_is_refused(make_plant, plant_md, reference, damage):
    slave = make_plant()
    seen = {}

    def disturb(s):
        state = s.getFMUstate()
        good = s.serializeFMUstate(state)
        s.freeFMUstate(state)
        bad = damage(good)
        assert bad != good
        with pytest.raises(FMICallException) as err:
            s.deSerializeFMUstate(bad)
        seen["function"] = err.value.function
        # The intact bytes still restore.
        restored = s.deSerializeFMUstate(good)
        s.setFMUstate(restored)
        s.freeFMUstate(restored)

    run = scenario(slave, plant_md, "StepComplete", disturb=disturb)
    assert seen["function"] == "fmi2DeSerializeFMUstate"
    assert last_error(slave).text.startswith("fmi2DeSerializeFMUstate: ")
    assert_same_run(run, reference)


def flip(b: bytes, i: int) -> bytes:
    a = bytearray(b)
    a[i] ^= 0x10
    return bytes(a)


def test_instantiate_free_cycles(make_plant, plant_md, report):
    slave = make_plant(instantiate=False)
    cycles = 1000
    start = time.perf_counter()
    for i in range(cycles):
        c = slave.fmi2Instantiate(f"cycle{i}".encode(), 1, plant_md.guid.encode(), None,
                                  byref(slave.recording_callbacks), 0, 0)
        assert c, f"fmi2Instantiate returned NULL in cycle {i}: {texts(slave)}"
        slave.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        slave.fmi2EnterInitializationMode(c)
        slave.fmi2ExitInitializationMode(c)
        slave.fmi2DoStep(c, 0.0, H_STEP, 1)
        slave.fmi2FreeInstance(c)
    elapsed = time.perf_counter() - start
    report("instantiate/initialize/step/free", f"{cycles} cycles in {elapsed:.3f} s")
    assert texts(slave) == []


def resident_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_library_load_unload_cycles(plant_md, plant_dir, report):
    # fmpy's freeInstance also unloads the library: loading it again must work, and cost no
    # memory for good (the library's destructor frees its variable table and GUID; before it
    # did, each cycle kept about 25 KB).
    def cycles(n: int, first: int) -> None:
        for i in range(first, first + n):
            slave = FMU2Slave(guid=plant_md.guid, unzipDirectory=str(plant_dir),
                              modelIdentifier="DualArmPlant", instanceName=f"load{i}")
            callbacks, messages = H.recording_callbacks()
            try:
                slave.instantiate(callbacks=callbacks)
                slave.setupExperiment(startTime=0.0)
                slave.enterInitializationMode()
                slave.exitInitializationMode()
                slave.doStep(0.0, H_STEP)
                slave.terminate()
            finally:
                slave.freeInstance()
                H.forget_callbacks(callbacks)
            assert messages == []

    warm_up, measured = 50, 500
    start = time.perf_counter()
    cycles(warm_up, 0)
    before = resident_bytes()
    cycles(measured, warm_up)
    growth = (resident_bytes() - before) / measured
    report("load/instantiate/free/unload",
           f"{warm_up + measured} cycles in {time.perf_counter() - start:.3f} s, "
           f"{growth:.0f} bytes more resident memory per cycle")
    assert growth < 4096


def test_instances_in_threads_give_identical_results(make_plant, plant_md, report):
    n_threads, steps = 4, 2000
    inputs = busy_inputs(1000)
    slaves = [make_plant(name=f"thread{i}", instantiate=False) for i in range(n_threads)]
    results: list = [None] * n_threads
    errors: list = []
    barrier = threading.Barrier(n_threads)

    def work(i):
        try:
            slave = slaves[i]
            barrier.wait()
            slave.instantiate(callbacks=slave.recording_callbacks)
            results[i] = H.run_plant(slave, plant_md, steps, parameters=BUSY_PARAMETERS,
                                     inputs=inputs, outputs=REPRO)
        except BaseException as e:  # reported in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n_threads)]
    start = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join(timeout=60)
    report("threads", f"{n_threads} x {steps} steps in {time.perf_counter() - start:.3f} s")
    assert not errors, errors
    sequential = H.run_plant(make_plant(name="sequential"), plant_md, steps,
                             parameters=BUSY_PARAMETERS, inputs=inputs, outputs=REPRO)
    for r in results:
        assert_same_run(r, sequential)


# ============================================================================================
# 4. Physics


def test_at_rest_without_noise_or_torque(make_plant, plant_md):
    run = H.run_plant(make_plant(), plant_md, 2000, parameters=QUIET)
    theta0 = [PARAMETERS[f"theta0[{i}]"] for i in range(1, 5)]
    for i in range(4):
        # No torque, no noise, no grasp, at rest: every derivative is exactly zero.
        assert np.all(run[f"theta[{i + 1}]"] == theta0[i])
        assert np.all(run[f"omega[{i + 1}]"] == 0.0)
        assert np.all(run[f"w[{i + 1}]"] == 0.0)
    tips = np.stack([run[n] for n in H.TIPS])
    np.testing.assert_allclose(tips[:, 0], [1.5, 1.0, -1.5, 1.0], atol=1e-12)
    assert np.all(tips == tips[:, :1])
    # Not grasped: the load rests at (load.x0, load.y0) and no force acts.
    assert np.all(run["load.x"] == 0.0) and np.all(run["load.y"] == 1.5)
    for name in ["F1", "F2", "Fs_y", "load.ax", "load.ay"]:
        assert np.all(run[name] == 0.0), name
    assert np.all(run["load.m"] == 1.0)


BASES = ((0.5, 0.0), (-0.5, 0.0))
GRASP_TIPS = ((0.1, 1.5), (-0.1, 1.5))


def grasp_pose() -> list[float]:
    """theta0 that puts the tips on the load's sides: arm 1 elbow up (theta2 > 0), arm 2 the
    mirror image (theta4 < 0)."""
    q12 = H.two_link_ik(GRASP_TIPS[0], BASES[0], elbow_sign=+1.0)
    q34 = H.two_link_ik(GRASP_TIPS[1], BASES[1], elbow_sign=-1.0)
    assert q12[1] > 0 > q34[1]
    return [*q12, *q34]


def holding_torques(q, squeeze: float) -> list[float]:
    """Motor torques that cancel the contact torques J^T f of a static grasp: the load pushes
    tip 1 by (+F, 0) and tip 2 by (-F, 0)."""
    u12 = -H.two_link_jacobian(q[:2]).T @ np.array([squeeze, 0.0])
    u34 = -H.two_link_jacobian(q[2:]).T @ np.array([-squeeze, 0.0])
    return [*u12, *u34]


def assert_load_between_tips(run, d1=0.2):
    # Eqs. (7)-(8): the load centre is the mean of the two estimates from the tips.
    np.testing.assert_allclose(
        run["load.x"], 0.5 * ((run["tip1.x"] - d1 / 2) + (run["tip2.x"] + d1 / 2)), atol=1e-12)
    np.testing.assert_allclose(run["load.y"], 0.5 * (run["tip1.y"] + run["tip2.y"]), atol=1e-12)


def test_grasp_pose_holds_with_static_forces(make_plant, plant_md):
    q = grasp_pose()
    m0, m1, g, mu = 1.0, 2.0, 9.81, 0.3
    t_mass, steps = 0.1, 2000  # the load-mass step half way
    f0, f1 = m0 * g / (2 * mu), m1 * g / (2 * mu)
    u0, u1 = holding_torques(q, f0), holding_torques(q, f1)
    inputs = {"grasp": True}
    for i in range(4):
        inputs[f"u[{i + 1}]"] = lambda k, t, i=i: (u1 if t >= t_mass - 1e-12 else u0)[i]
    parameters = {**QUIET, "load.t_mass": t_mass,
                  **{f"theta0[{i + 1}]": q[i] for i in range(4)}}
    run = H.run_plant(make_plant(), plant_md, steps, parameters=parameters, inputs=inputs)

    # At the start of holding: the tips are on the load's sides and each squeezes m g / (2 mu).
    np.testing.assert_allclose([run[n][0] for n in H.TIPS], [0.1, 1.5, -0.1, 1.5], atol=1e-12)
    assert run["F1"][0] == pytest.approx(f0, rel=1e-12)
    assert run["F2"][0] == pytest.approx(f0, rel=1e-12)
    assert run["Fs_y"][0] == pytest.approx(0.0, abs=1e-12)

    before, after = run["time"] < t_mass - 1e-9, run["time"] >= t_mass + 1e-9
    np.testing.assert_array_equal(run["load.m"][before], m0)
    np.testing.assert_array_equal(run["load.m"][after], m1)
    # Balanced torques: the grasp stays static, before and after the mass step, and the
    # residual forces are the paper's F1 = F2 = m g / (2 mu).
    for name, f in [("F1", f0), ("F2", f0)]:
        np.testing.assert_allclose(run[name][before], f, rtol=1e-9)
    for name, f in [("F1", f1), ("F2", f1)]:
        np.testing.assert_allclose(run[name][after], f, rtol=1e-9)
    for i in range(4):
        np.testing.assert_allclose(run[f"theta[{i + 1}]"], q[i], atol=1e-9)
    assert_load_between_tips(run)
    np.testing.assert_allclose([run["load.x"][-1], run["load.y"][-1]], [0.0, 1.5], atol=1e-9)


def test_grasp_forces_follow_eqs_13_to_16(make_plant, plant_md):
    # No holding torque: the squeeze pushes the tips apart and the forces follow the filtered
    # load acceleration. Noise on, so that every branch and sign occurs.
    q = grasp_pose()
    g, mu = 9.81, 0.3
    run = H.run_plant(make_plant(), plant_md, 2000,
                      parameters={f"theta0[{i + 1}]": q[i] for i in range(4)},
                      inputs={"grasp": True})
    m = run["load.m"]
    assert run["F1"][0] == pytest.approx(g / (2 * mu), rel=1e-12)
    assert run["F2"][0] == pytest.approx(g / (2 * mu), rel=1e-12)
    # The load pushes tip 1 to +x and tip 2 to -x.
    assert run["tip1.x"][-1] > 0.1 + 1e-3 and run["tip2.x"][-1] < -0.1 - 1e-3
    assert np.all(run["F1"] + run["F2"] >= m * g / mu * (1 - 1e-12))
    np.testing.assert_allclose(run["F2"] - run["F1"], m * run["load.ax"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(run["Fs_y"], 0.5 * m * run["load.ay"], rtol=1e-12, atol=1e-12)
    squeeze = np.hypot(run["Fs_y"], 0.5 * m * g) / mu
    np.testing.assert_allclose(np.minimum(run["F1"], run["F2"]), squeeze, rtol=1e-12)
    assert np.any(run["load.ax"] > 0) and np.any(run["load.ax"] < 0)
    assert_load_between_tips(run)


def test_opening_the_grasp_leaves_the_load_where_it_was(make_plant, plant_md):
    q = grasp_pose()
    run = H.run_plant(make_plant(), plant_md, 600,
                      parameters={f"theta0[{i + 1}]": q[i] for i in range(4)},
                      inputs={"grasp": lambda k, t: k < 300})
    held = run["time"] <= 300 * H_STEP + 1e-12
    released = ~held
    assert np.all(run["F1"][held] > 0)
    for name in ["F1", "F2", "Fs_y"]:
        assert np.all(run[name][released] == 0.0), name
    assert_load_between_tips({n: v[held] for n, v in run.items()})
    # From the release on the load stays where the tips left it.
    for name in ["load.x", "load.y"]:
        assert np.all(run[name][released] == run[name][held][-1]), name
