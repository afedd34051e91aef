"""The FMI 2.0 Co-Simulation rules, checked on both FMUs through fmpy: the archive and its
modelDescription, instantiation, the call sequence, refused arguments and parameters, FMU state
get/set/serialize, reset, and instances in threads.

Each test runs on each FMU (the `fmu` fixture); what differs between the two is data, from
plant_spec and controller_spec. A refused call must change nothing: the instance then finishes
its FMU's reference run (`reference`) bit for bit."""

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
from ctypes import byref, c_double, c_int

import pytest
from fmpy.fmi2 import fmi2Error
from fmpy.validation import validate_fmu

import fmi_checks
from fmi_checks import cases
import fmi_host as H
from conftest import SPECS
from dualarm.cosim import fmus
from fmi_host import assert_same_run, last_error, raw, reals, refs, texts


def other(fmu) -> str:
    return next(name for name in SPECS if name != fmu.spec.name)


# ============================================================================================
# 1. The archive and its modelDescription


def test_validate_fmu_reports_no_problem(fmu):
    assert validate_fmu(fmu.path) == []


def test_fmpy_validate_cli_exits_with_zero_problems(fmu):
    # The CLI's exit status is the number of problems found.
    cli = subprocess.run([sys.executable, "-m", "fmpy", "validate", fmu.path],
                         capture_output=True, text=True, timeout=60)
    assert cli.returncode == 0, cli.stdout + cli.stderr


def test_archive_layout(fmu):
    with zipfile.ZipFile(fmu.path) as zf:
        names = zf.namelist()
    for required in ["modelDescription.xml", f"binaries/linux64/{fmu.spec.model_identifier}.so",
                     "documentation/index.html"]:
        assert required in names
    assert not [n for n in names if "\\" in n or n.startswith(("/", "."))]


def test_header(fmu):
    md = fmu.md
    assert md.fmiVersion == "2.0"
    assert md.variableNamingConvention == "structured"
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}",
                        md.guid, re.IGNORECASE), md.guid
    cs = md.coSimulation
    assert cs.modelIdentifier == fmu.spec.model_identifier
    # The tests below rely on these capabilities.
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def test_default_experiment(fmu):
    de = fmu.md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 5.0, 1e-4)


def test_guids_differ(packages):
    assert packages["plant"].md.guid != packages["controller"].md.guid


def test_every_variable_has_a_description(fmu):
    assert [v.name for v in fmu.md.modelVariables if not (v.description or "").strip()] == []


def test_units_are_declared(fmu):
    md, unitless = fmu.md, fmu.spec.unitless
    declared = {u.name: u for u in md.unitDefinitions}
    display = {d.name for u in md.unitDefinitions for d in u.displayUnits}
    interface = [v for v in md.modelVariables
                 if v.type == "Real" and v.causality in ("parameter", "input", "output")]
    assert interface
    missing = [v.name for v in interface if v.name not in unitless and not v.unit]
    assert missing == [], "variables without a unit"
    assert [v.name for v in interface if v.name in unitless and v.unit] == [], \
        "variables declared without a unit that have one"
    undeclared = [(v.name, v.unit) for v in interface if v.unit and v.unit not in declared]
    assert undeclared == [], "units missing from UnitDefinitions"
    bad_display = [(v.name, v.displayUnit) for v in interface
                   if v.displayUnit and v.displayUnit not in display]
    assert bad_display == []


def test_inputs_outputs_and_parameters_are_exactly_the_interface(fmu):
    spec = fmu.spec
    by_causality = lambda c: [v.name for v in fmu.md.modelVariables if v.causality == c]
    assert sorted(by_causality("input")) == sorted(spec.inputs)
    assert sorted(by_causality("output")) == sorted(spec.outputs)
    assert sorted(by_causality("parameter")) == sorted([*spec.parameters, *spec.other_parameters])


def test_model_structure_lists_exactly_the_outputs_with_their_dependencies(fmu):
    # Read the raw XML: fmpy turns a missing dependencies attribute and an empty one alike
    # into "no dependencies", but for other tools a missing one means "all inputs". Every
    # output carries the attribute; under Model Exchange it names the continuous states and
    # inputs the output depends on between events, never a parameter (Co-Simulation outputs
    # still change in fmi2DoStep only).
    with zipfile.ZipFile(fmu.path) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    variables = root.find("ModelVariables").findall("ScalarVariable")
    output_indices = [str(i) for i, v in enumerate(variables, start=1)
                      if v.get("causality") == "output"]
    unknowns = root.find("ModelStructure").find("Outputs").findall("Unknown")
    assert [u.get("index") for u in unknowns] == output_indices
    assert all(u.get("dependencies") is not None for u in unknowns)
    states = {v.find("Real").get("derivative") for v in variables
              if v.find("Real") is not None and v.find("Real").get("derivative")}
    inputs = {str(i) for i, v in enumerate(variables, start=1) if v.get("causality") == "input"}
    for u in unknowns:
        assert set(u.get("dependencies").split()) <= states | inputs, u.get("index")


def perturbed(v) -> object:
    """A value of `v`'s type other than its start value."""
    if v.type == "Boolean":
        return v.start not in ("true", "1")
    if v.type == "Enumeration":
        return next(x for x in fmus.enumeration(v).values() if x != int(v.start))
    if v.type == "Integer":
        return int(v.start) + 1
    return float(v.start) * 1.1 + 0.1


@pytest.mark.parametrize("fmu,known", cases(lambda s: [(k, k) for k in s.knowns]),
                         indirect=["fmu"])
def test_initial_unknowns_list_the_knowns_they_depend_on(make, fmu, known):
    # In initialization mode a master may set a known and read the initial unknowns (the
    # controller's initial torques from the measured inputs); it relies on
    # InitialUnknowns/dependencies to order that (FMI 2.0.4, 2.2.8). So every output whose
    # initial value changes with a known must list it.
    # The state derivatives (Model Exchange) are initial unknowns too, and checked alike.
    md = fmu.md
    listed = {u.variable.name: {d.name for d in u.dependencies or []} for u in md.initialUnknowns}
    derivatives = [u.variable.name for u in md.derivatives]
    assert sorted(listed) == sorted([*fmu.spec.outputs, *derivatives])
    slave = make()
    if fmu.spec.initial_inputs:
        # Off the reference, so that the initial values depend on everything they can.
        H.set_values(slave, md, fmu.spec.initial_inputs)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    outputs = [o for o in [*fmu.spec.outputs, *derivatives] if H.variables(md)[o].type == "Real"]
    refs_ = H.vr(md, *outputs)
    before = slave.getReal(refs_)
    H.set_values(slave, md, {known: perturbed(H.variables(md)[known])})
    after = slave.getReal(refs_)
    changed = [o for o, b, a in zip(outputs, before, after) if a != b]
    assert [o for o in changed if known not in listed[o]] == [], \
        f"initial values that change with {known} without listing it"


# ============================================================================================
# 2. Instantiation


def one_digit_off(guid: str) -> str:
    return guid[:-2] + ("0" if guid[-2] != "0" else "1") + "}"


@pytest.mark.parametrize("wrong", ["other FMU", "one digit off"])
def test_wrong_guid_is_refused_with_a_message(make, fmu, packages, wrong):
    # The other FMU's GUID has the right form but names another FMU; one digit off shows that
    # the whole GUID is compared.
    guid = packages[other(fmu)].md.guid if wrong == "other FMU" else one_digit_off(fmu.md.guid)
    slave = make(guid=guid, instantiate=False)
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
    (b"p", 7, RIGHT_GUID, ["unknown fmuType", "(7)"]),
    (b"", 1, RIGHT_GUID, ["instanceName"]),
    (None, 1, RIGHT_GUID, ["instanceName"]),
], ids=["other GUID", "empty GUID", "NULL GUID", "unknown fmuType", "empty name", "NULL name"])
def test_instantiate_refusals_return_null_and_say_why(make, fmu, name, fmu_type, guid, words):
    slave = make(instantiate=False)
    if guid == RIGHT_GUID:
        guid = fmu.md.guid.encode()
    c = slave.dll.fmi2Instantiate(name, fmu_type, guid, None, byref(slave.recording_callbacks),
                                  0, 0)
    assert c is None
    text = last_error(slave).text
    assert text.startswith("fmi2Instantiate: ") and all(w in text for w in words), text


def test_null_instance_is_refused(make, fmu):
    slave = make()
    first_output = H.vr(fmu.md, fmu.spec.outputs[0])[0]
    assert slave.dll.fmi2DoStep(None, c_double(0.0), c_double(fmu.spec.h), c_int(1)) == fmi2Error
    assert slave.dll.fmi2GetReal(None, refs(first_output), 1, reals(0.0)) == fmi2Error
    slave.dll.fmi2FreeInstance(None)  # must not crash


def test_instantiate_free_cycles(make, fmu, report):
    slave = make(instantiate=False)
    cycles = 1000
    start = time.perf_counter()
    for i in range(cycles):
        c = slave.fmi2Instantiate(f"cycle{i}".encode(), 1, fmu.md.guid.encode(), None,
                                  byref(slave.recording_callbacks), 0, 0)
        assert c, f"fmi2Instantiate returned NULL in cycle {i}: {texts(slave)}"
        slave.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        slave.fmi2EnterInitializationMode(c)
        slave.fmi2ExitInitializationMode(c)
        slave.fmi2DoStep(c, 0.0, fmu.spec.h, 1)
        slave.fmi2FreeInstance(c)
    elapsed = time.perf_counter() - start
    report("instantiate/initialize/step/free", f"{cycles} cycles in {elapsed:.3f} s")
    assert texts(slave) == []


def resident_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_library_load_unload_cycles(fmu, report):
    # fmpy's freeInstance also unloads the library: loading it again must work, and cost no
    # memory for good (the library's destructor frees its variable table and GUID; before it
    # did, each cycle kept about 25 KB).
    def cycles(n: int, first: int) -> None:
        for i in range(first, first + n):
            slave = fmu.slave(f"load{i}")
            callbacks, messages = H.recording_callbacks()
            try:
                slave.instantiate(callbacks=callbacks)
                slave.setupExperiment(startTime=0.0)
                slave.enterInitializationMode()
                slave.exitInitializationMode()
                slave.doStep(0.0, fmu.spec.h)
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


# ============================================================================================
# 3. The call sequence, refused arguments and parameters: each refused with a message and
#    changing nothing


def _do_step(slave, fmu):
    return raw(slave, "fmi2DoStep", c_double(0.0), c_double(fmu.spec.h), c_int(1))


def _get_real(slave, fmu):
    # Refused for the state, whatever the value reference (here the first output's).
    return raw(slave, "fmi2GetReal", refs(*H.vr(fmu.md, fmu.spec.outputs[0])), 1, reals(0.0))


ILLEGAL_SEQUENCES = [
    # (what, state the instance is in, call, expected message)
    ("doStep before initialization", "Instantiated", _do_step,
     "fmi2DoStep: illegal call sequence in state Instantiated"),
    ("doStep in initialization mode", "InitializationMode", _do_step,
     "fmi2DoStep: illegal call sequence in state InitializationMode"),
    ("getReal in Instantiated", "Instantiated", _get_real,
     "fmi2GetReal: illegal call sequence in state Instantiated"),
    ("exitInitializationMode twice", "StepComplete",
     lambda s, fmu: raw(s, "fmi2ExitInitializationMode"),
     "fmi2ExitInitializationMode: illegal call sequence in state StepComplete"),
    ("enterInitializationMode after initialization", "StepComplete",
     lambda s, fmu: raw(s, "fmi2EnterInitializationMode"),
     "fmi2EnterInitializationMode: illegal call sequence in state StepComplete"),
    ("setupExperiment after initialization", "StepComplete",
     lambda s, fmu: raw(s, "fmi2SetupExperiment", 0, c_double(0.0), c_double(1.0), 0,
                         c_double(0.0)),
     "fmi2SetupExperiment: illegal call sequence in state StepComplete"),
    ("doStep after terminate", "Terminated", _do_step,
     "fmi2DoStep: illegal call sequence in state Terminated"),
]


@pytest.mark.parametrize("state,call,message", [c[1:] for c in ILLEGAL_SEQUENCES],
                         ids=[c[0] for c in ILLEGAL_SEQUENCES])
def test_illegal_call_sequence_is_refused_and_harmless(make, fmu, reference, state, call,
                                                       message):
    slave = make()
    seen = {}
    run = fmu.spec.scenario.run(slave, fmu.md, state,
                                disturb=lambda s: seen.setdefault("status", call(s, fmu)))
    assert seen["status"] == fmi2Error
    assert last_error(slave).text == message
    assert_same_run(run, reference)


def invalid_arguments(spec):
    """(what, state, call(slave, md) -> status, words the message must contain), with the
    variables of `spec.roles`."""
    r, vr = spec.roles, H.vr
    return [
        ("getReal NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi2GetReal", refs(*vr(md, r.real_output)), 1, None),
         ["fmi2GetReal", "NULL"]),
        ("getReal NULL vr", "StepComplete",
         lambda s, md: raw(s, "fmi2GetReal", None, 1, reals(0.0)), ["fmi2GetReal", "NULL"]),
        ("setReal NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, r.real_input)), 1, None),
         ["fmi2SetReal", "NULL"]),
        ("setReal NULL vr", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", None, 1, reals(5.0)), ["fmi2SetReal", "NULL"]),
        ("setBoolean NULL value", "StepComplete",
         lambda s, md: raw(s, "fmi2SetBoolean", refs(*vr(md, r.boolean)), 1, None),
         ["fmi2SetBoolean", "NULL"]),
        # A refused array call is all or nothing: the real input must not take the 5.
        ("setReal unknown vr", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, r.real_input), 999_999), 2,
                           reals(5.0, 5.0)),
         ["fmi2SetReal", "999999"]),
        ("getReal unknown vr", "StepComplete",
         lambda s, md: raw(s, "fmi2GetReal", refs(999_999), 1, reals(0.0)),
         ["fmi2GetReal", "999999"]),
        ("setReal on a Boolean", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, r.other_real_input, r.boolean)), 2,
                           reals(5.0, 1.0)),
         ["fmi2SetReal", "Boolean"]),
        ("setReal on an Integer", "Instantiated",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, r.integer)), 1, reals(7.0)),
         ["fmi2SetReal", r.integer_type]),
        ("setInteger on a Real", "Instantiated",
         lambda s, md: raw(s, "fmi2SetInteger", refs(*vr(md, r.real_parameter)), 1,
                           (c_int * 1)(0)),
         ["fmi2SetInteger", "Real"]),
        ("setBoolean on a Real", "StepComplete",
         lambda s, md: raw(s, "fmi2SetBoolean", refs(*vr(md, r.real_input)), 1, (c_int * 1)(1)),
         ["fmi2SetBoolean", "Real"]),
        ("getInteger on a Real", "StepComplete",
         lambda s, md: raw(s, "fmi2GetInteger", refs(*vr(md, r.real_output)), 1, (c_int * 1)()),
         ["fmi2GetInteger", "Real"]),
        ("setReal on an output", "StepComplete",
         lambda s, md: raw(s, "fmi2SetReal", refs(*vr(md, r.real_output)), 1, reals(1.0)),
         ["fmi2SetReal", r.real_output]),
        ("getFMUstate NULL", "StepComplete",
         lambda s, md: raw(s, "fmi2GetFMUstate", None), ["fmi2GetFMUstate", "NULL"]),
        ("setFMUstate NULL", "StepComplete",
         lambda s, md: raw(s, "fmi2SetFMUstate", None), ["fmi2SetFMUstate", "NULL"]),
        *spec.extra_invalid_arguments,
    ]


@pytest.mark.parametrize("fmu,state,call,words", cases(invalid_arguments), indirect=["fmu"])
def test_invalid_arguments_are_refused_and_change_nothing(make, fmu, reference, state, call,
                                                          words):
    slave = make()
    seen = {}
    run = fmu.spec.scenario.run(slave, fmu.md, state,
                                disturb=lambda s: seen.setdefault("status", call(s, fmu.md)))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert all(w in text for w in words), text
    assert_same_run(run, reference)


def test_fixed_parameter_after_initialization_is_refused(make, fmu, reference):
    name = fmu.spec.roles.fixed_parameter
    slave = make()
    seen = {}
    run = fmu.spec.scenario.run(slave, fmu.md, "StepComplete", disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2SetReal", refs(*H.vr(fmu.md, name)), 1, reals(2.0))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2SetReal: ") and name in text, text
    assert slave.getReal(H.vr(fmu.md, name)) == [fmu.spec.parameters[name]]
    assert_same_run(run, reference)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize("fmu,name", cases(lambda s: [(n, n) for n in s.non_finite_inputs]),
                         indirect=["fmu"])
def test_non_finite_input_refused(make, fmu, reference, name, value):
    slave = make()
    seen = {}
    run = fmu.spec.scenario.run(slave, fmu.md, "StepComplete", disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2SetReal", refs(*H.vr(fmu.md, name)), 1, reals(value))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2SetReal: ") and f"{name} = " in text and "not a finite number" in text, text
    assert_same_run(run, reference)


@pytest.mark.parametrize("fmu,bad", cases(lambda s: [(b.what, b) for b in s.bad_parameters]),
                         indirect=["fmu"])
def test_bad_parameter_refused_at_exit_initialization_then_fixable(make, fmu, reference, bad):
    fmi_checks.check_bad_parameter(make, fmu, reference, bad)


@pytest.mark.parametrize("t,h,words", [
    (0.0, 0.0, ["communicationStepSize"]),
    (0.0, -1e-4, ["communicationStepSize"]),
    (0.0, math.nan, ["communicationStepSize"]),
    (0.0, math.inf, ["communicationStepSize"]),
    (0.5, 1e-4, ["currentCommunicationPoint", "0.5"]),
    (-1e-4, 1e-4, ["currentCommunicationPoint"]),
    (math.nan, 1e-4, ["currentCommunicationPoint"]),
], ids=["h=0", "h<0", "h=nan", "h=inf", "t ahead", "t behind", "t=nan"])
def test_bad_do_step_refused(make, fmu, reference, t, h, words):
    slave = make()
    seen = {}
    run = fmu.spec.scenario.run(slave, fmu.md, "StepComplete", disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2DoStep", c_double(t), c_double(h), c_int(1))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2DoStep: ") and all(w in text for w in words), text
    assert_same_run(run, reference)


def test_step_past_stop_time_refused(make, fmu):
    h = fmu.spec.h
    slave = make()
    slave.setupExperiment(startTime=0.0, stopTime=1e-3)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    H.step(slave, fmu.md, 0, round(1e-3 / h), h=h)
    assert raw(slave, "fmi2DoStep", c_double(1e-3), c_double(h), c_int(1)) == fmi2Error
    assert "stopTime" in last_error(slave).text


# ============================================================================================
# 4. FMU state, reset, threads: the rest of a run reproduced bit for bit


@pytest.mark.parametrize("damage", fmi_checks.DAMAGES.values(), ids=fmi_checks.DAMAGES.keys())
def test_damaged_serialized_state_is_refused(make, fmu, reference, damage):
    fmi_checks.check_damaged_state_refused(make, fmu, reference, damage)


@pytest.mark.parametrize("terminate_first", [False, True], ids=["from StepComplete",
                                                                "from Terminated"])
def test_reset_then_new_run_equals_fresh_instance(make, fmu, terminate_first):
    fmi_checks.check_reset(make, fmu, terminate_first)


@pytest.mark.parametrize("fmu,save", cases(lambda s: [(what, step) for what, step
                                                      in s.busy.saves.items()]),
                         indirect=["fmu"])
@pytest.mark.parametrize("how", fmi_checks.STATE_REPLAYS)
def test_fmu_state_reproduces_the_rest_of_the_run(make, fmu, how, save):
    fmi_checks.check_state_replay(make, fmu, how, save)


def test_instances_in_threads_give_identical_results(make, fmu, report):
    busy, n_threads = fmu.spec.busy, 4
    slaves = [make(name=f"thread{i}", instantiate=False) for i in range(n_threads)]
    results: list = [None] * n_threads
    errors: list = []
    barrier = threading.Barrier(n_threads)

    def work(i):
        try:
            slave = slaves[i]
            barrier.wait()
            slave.instantiate(callbacks=slave.recording_callbacks)
            results[i] = busy.run(slave, fmu.md)
        except BaseException as e:  # reported in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n_threads)]
    start = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join(timeout=60)
    report("threads", f"{n_threads} x {busy.steps} steps in {time.perf_counter() - start:.3f} s")
    assert not errors, errors
    sequential = busy.run(make(name="sequential"), fmu.md)
    busy.check(sequential)
    for r in results:
        assert_same_run(r, sequential)
