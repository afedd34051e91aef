"""DualArmController through fmpy: the archive and its modelDescription, the laws against a hand
computation, the controller replaying a closed-loop run, the FMI 2.0 Co-Simulation rules as a
master exercises them, and the timing of the Gauss-Seidel loop."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import threading
import time
import xml.etree.ElementTree as ET
import zipfile
from ctypes import c_double, c_int
from dataclasses import dataclass, field

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (fmi2Discard, fmi2Error, fmi2LastSuccessfulTime, fmi2OK, fmi2Terminated,
                        fmi2Warning)
from fmpy.validation import validate_fmu

import fmi_host as H
from dualarm import fmus, paper
from dualarm.master import load_pair
from fmi_host import last_error, raw, reals, refs, texts

PI = math.pi
JOINTS = range(1, 5)

# --------------------------------------------------------------------------------------------
# The interface


def per_joint(*names: str) -> list[str]:
    return [f"{n}[{j}]" for n in names for j in JOINTS]


INPUTS = per_joint("theta", "omega")
REAL_OUTPUTS = [
    *per_joint("u", "theta_ref", "omega_ref", "e", "sigma"),
    "load_ref.x", "load_ref.y",
    *per_joint("ise_e", "ise_u", "alpha_ref", "u_eq", "e_max"),
    "tip1_ref.x", "tip1_ref.y", "tip2_ref.x", "tip2_ref.y",
]
OUTPUTS = REAL_OUTPUTS + ["grasp"]
GAINS = ["Kp", "tau_i", "tau_d", "lambda", "Gamma", "tau"]
# Gamma is a rate (1/s) in SMC and an acceleration (rad/s2) in SMC_sign: declared without unit.
UNITLESS = set(per_joint("Gamma"))
PAPER_THETA = (0.0, PI / 2, PI, -PI / 2)

# The items of the ControlLaw enumeration, by name: their values come from the modelDescription
# (law_values), written only in the test of the enumeration itself.
LAWS = ("PID", "SMC", "SMC_sign")

# Parameters with the paper's values (Appendix, Eqs. 37-45) and the model notes' choices.
PARAMETERS = {
    **{f"Kp[{j}]": 30000.0 for j in JOINTS},
    **{f"tau_i[{j}]": 0.1 for j in JOINTS},
    **{f"tau_d[{j}]": 0.01 for j in JOINTS},
    **{f"lambda[{j}]": 2.0 for j in JOINTS},
    **{f"Gamma[{j}]": 1000.0 for j in JOINTS},
    **{f"tau[{j}]": 0.001 for j in JOINTS},
    **{f"m[{j}]": 1.0 for j in JOINTS},
    **{f"I[{j}]": 0.0833 for j in JOINTS},
    **{f"L[{j}]": 1.0 for j in JOINTS},
    **{f"k[{j}]": 0.5 for j in JOINTS},
    "d1": 0.2,
    "d2": 1.0,
    "tip1.xi": 1.5, "tip1.yi": 1.0, "tip1.xf": 0.1, "tip1.yf": 1.5,
    "tip2.xi": -1.5, "tip2.yi": 1.0, "tip2.xf": -0.1, "tip2.yf": 1.5,
    "load.xi": 0.0, "load.yi": 1.5, "load.xf": 0.5, "load.yf": 1.75,
    "t_grasp": 2.0,
}
TUNABLE = {"law", *per_joint(*GAINS)}

H_STEP = 1e-4


def law_parameters(law: str) -> dict:
    """The law and, for SMC_sign, the paper's Gamma = 70 (the FMU's default is SMC's 1000)."""
    p: dict = {"law": law}
    if law == "SMC_sign":
        gain, value = paper.PAPER_GAINS[law]
        p.update({f"{gain}[{j}]": value for j in JOINTS})
    return p


def law_values(md) -> dict[str, int]:
    """The ControlLaw items as the modelDescription declares them: name -> value."""
    return fmus.enumeration(H.variables(md)["law"])


# ============================================================================================
# The reference and the laws, written out from the model notes (Eqs. 22, 35-45), independent of
# the controller's code: the expected values of the tests below.


def blend(t: float) -> tuple[float, float, float]:
    """s(t) = exp(-50 t^3) and its first two derivatives; s = 1 before the blend starts."""
    if t <= 0.0:
        return 1.0, 0.0, 0.0
    s = math.exp(-50.0 * t ** 3)
    return s, -150.0 * t ** 2 * s, (22500.0 * t ** 4 - 300.0 * t) * s


def blended(start, end, t):
    """Position, velocity, acceleration of p = end + (start - end) s(t)."""
    s, ds, dds = blend(t)
    span = np.subtract(start, end, dtype=float)
    return np.asarray(end, float) + span * s, span * ds, span * dds


def grasp_at(p: dict, t: float) -> bool:
    # A time within 1e-9 (relative) of t_grasp counts as t_grasp (documented), so that a time
    # summed from communication steps does not miss the grasp by rounding.
    return t >= p["t_grasp"] - 1e-9 * max(1.0, abs(p["t_grasp"]))


def task_reference(p: dict, t: float):
    """(grasp, load centre, [(x, v, a) of tip 1, tip 2]): Eqs. (40)-(45)."""
    point = lambda name, which: (p[f"{name}.x{which}"], p[f"{name}.y{which}"])
    if grasp_at(p, t):
        x, v, a = blended(point("load", "i"), point("load", "f"), t - p["t_grasp"])
        half = np.array([p["d1"] / 2, 0.0])
        return True, x, [(x + half, v, a), (x - half, v, a)]
    tips = [blended(point(f"tip{i}", "i"), point(f"tip{i}", "f"), t) for i in (1, 2)]
    return False, np.array(point("load", "i")), tips


def base(p: dict, arm: int) -> tuple[float, float]:
    return (p["d2"] / 2 if arm == 0 else -p["d2"] / 2, 0.0)


def lengths(p: dict, arm: int) -> tuple[float, float]:
    return p[f"L[{2 * arm + 1}]"], p[f"L[{2 * arm + 2}]"]


def jdot_qdot(q, qd, ls) -> np.ndarray:
    """The velocity-product part of the tip acceleration (d/dt J) qd."""
    l1, l2 = ls
    w1, w12 = qd[0], qd[0] + qd[1]
    return np.array([-l1 * math.cos(q[0]) * w1 ** 2 - l2 * math.cos(q[0] + q[1]) * w12 ** 2,
                     -l1 * math.sin(q[0]) * w1 ** 2 - l2 * math.sin(q[0] + q[1]) * w12 ** 2])


def joint_reference(p: dict, t: float, near):
    """theta_ref, omega_ref, alpha_ref and the task reference at t: closed-form inverse kinematics
    on the branches theta2 > 0, theta4 < 0, each angle within pi of `near`, then the rates and
    accelerations through the inverse Jacobian."""
    grasp, load, tips = task_reference(p, t)
    q, qd, qdd = np.empty(4), np.empty(4), np.empty(4)
    for arm, (x, v, a) in enumerate(tips):
        i = slice(2 * arm, 2 * arm + 2)
        ls = lengths(p, arm)
        qa = np.array(H.two_link_ik(x, base(p, arm), ls, elbow_sign=1.0 if arm == 0 else -1.0))
        qa += 2 * PI * np.round((np.asarray(near, float)[i] - qa) / (2 * PI))
        jac = H.two_link_jacobian(qa, ls)
        q[i] = qa
        qd[i] = np.linalg.solve(jac, v)
        qdd[i] = np.linalg.solve(jac, a - jdot_qdot(qa, qd[i], ls))
    return q, qd, qdd, grasp, load, tips


def mass_matrix(p: dict, arm: int, theta) -> np.ndarray:
    """The nominal arm's 2x2 mass matrix at the measured elbow angle, (A.1)-(A.3)."""
    a, b = 2 * arm + 1, 2 * arm + 2
    m, inertia, length, k = (p[f"m[{a}]"], p[f"m[{b}]"]), (p[f"I[{a}]"], p[f"I[{b}]"]), \
        p[f"L[{a}]"], (p[f"k[{a}]"], p[f"k[{b}]"])
    a1 = m[0] * k[0] ** 2 + m[1] * length ** 2 + inertia[0]
    a2 = m[1] * k[1] ** 2 + inertia[1]
    a3 = m[1] * length * k[1]
    c2 = math.cos(theta[2 * arm + 1])
    return np.array([[a1 + a2 + 2 * a3 * c2, a2 + a3 * c2], [a2 + a3 * c2, a2]])


def vec(p: dict, name: str) -> np.ndarray:
    return np.array([p[f"{name}[{j}]"] for j in JOINTS])


class HandController:
    """The controller of the model notes, one sample at a time.

    Initial sample: I_0 = 0, uhat_0 = 0 (u_{-1} = 0). Each step to t_k with h_k: I_k = I_{k-1} +
    e_k h_k, uhat_k = uhat_{k-1} + alpha (u_{k-1} - uhat_{k-1}) with alpha = 1 - exp(-h_k/tau),
    whatever the law; then PID u = Kp (e + tau_d edot + I/tau_i), SMC u = uhat + M Gamma sigma,
    SMC_sign u = uhat + M Gamma sign(sigma)."""

    def __init__(self, law: str, parameters: dict | None = None):
        self.p = {**PARAMETERS, **(parameters or {})}
        self.law = law

    def _errors(self, t, theta, omega, near):
        self.theta = np.asarray(theta, float)
        self.omega = np.asarray(omega, float)
        q, qd, qdd, self.grasp, self.load, self.tips = joint_reference(self.p, t, near)
        self.theta_ref, self.omega_ref, self.alpha_ref = q, qd, qdd
        self.e = q - self.theta
        self.edot = qd - self.omega
        self.sigma = vec(self.p, "lambda") * self.e + self.edot

    def _torque(self) -> np.ndarray:
        p = self.p
        if self.law == "PID":
            return vec(p, "Kp") * (self.e + vec(p, "tau_d") * self.edot
                                   + self.integral / vec(p, "tau_i"))
        drive = vec(p, "Gamma") * (self.sigma if self.law == "SMC" else np.sign(self.sigma))
        u = self.u_eq.copy()
        for arm in (0, 1):
            i = slice(2 * arm, 2 * arm + 2)
            u[i] += mass_matrix(p, arm, self.theta) @ drive[i]
        return u

    def initialize(self, t: float, theta, omega) -> dict:
        self._errors(t, theta, omega, near=theta)
        self.integral, self.u_eq = np.zeros(4), np.zeros(4)
        self.ise_e, self.ise_u, self.e_max = np.zeros(4), np.zeros(4), np.zeros(4)
        self.u = self._torque()
        return self.outputs()

    def step(self, t: float, h: float, theta, omega) -> dict:
        """The sample at t (the end of a step of h)."""
        u_prev = self.u
        self._errors(t, theta, omega, near=self.theta_ref)
        self.integral = self.integral + self.e * h
        alpha = 1.0 - np.exp(-h / vec(self.p, "tau"))
        self.u_eq = self.u_eq + alpha * (u_prev - self.u_eq)
        self.u = self._torque()
        self.ise_e = self.ise_e + self.e ** 2 * h
        self.ise_u = self.ise_u + self.u ** 2 * h
        self.e_max = np.maximum(self.e_max, np.abs(self.e))
        return self.outputs()

    def outputs(self) -> dict:
        out = {}
        for name, values in [("u", self.u), ("theta_ref", self.theta_ref),
                             ("omega_ref", self.omega_ref), ("alpha_ref", self.alpha_ref),
                             ("e", self.e), ("sigma", self.sigma), ("u_eq", self.u_eq),
                             ("ise_e", self.ise_e), ("ise_u", self.ise_u), ("e_max", self.e_max)]:
            out.update({f"{name}[{j}]": float(values[j - 1]) for j in JOINTS})
        out["load_ref.x"], out["load_ref.y"] = map(float, self.load)
        for i, (x, _, _) in enumerate(self.tips, start=1):
            out[f"tip{i}_ref.x"], out[f"tip{i}_ref.y"] = map(float, x)
        return out


def read(slave, md, names=REAL_OUTPUTS) -> dict:
    return dict(zip(names, slave.getReal(H.vr(md, *names))))


def assert_outputs(got: dict, want: dict, where: str, rel: float = 1e-9) -> None:
    bad = {n: (got[n], w) for n, w in want.items()
           if not got[n] == pytest.approx(w, rel=rel, abs=1e-9 if n.startswith(("u", "ise_u"))
                                          else 1e-12)}
    assert not bad, f"{where}: (FMU, expected) {bad}"


# ============================================================================================
# 1. The archive and its modelDescription


def test_validate_fmu_reports_no_problem(controller_fmu):
    assert validate_fmu(str(controller_fmu)) == []


def test_fmpy_validate_cli_exits_with_zero_problems(controller_fmu):
    # The CLI's exit status is the number of problems found.
    cli = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(controller_fmu)],
                         capture_output=True, text=True, timeout=60)
    assert cli.returncode == 0, cli.stdout + cli.stderr


def test_archive_layout(controller_fmu):
    with zipfile.ZipFile(controller_fmu) as zf:
        names = zf.namelist()
    for required in ["modelDescription.xml", "binaries/linux64/DualArmController.so",
                     "documentation/index.html"]:
        assert required in names
    assert not [n for n in names if "\\" in n or n.startswith(("/", "."))]


def test_header(controller_md):
    md = controller_md
    assert md.fmiVersion == "2.0"
    assert md.variableNamingConvention == "structured"
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}",
                        md.guid, re.IGNORECASE), md.guid
    cs = md.coSimulation
    assert cs.modelIdentifier == "DualArmController"
    # The tests below rely on these capabilities.
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 5.0, 1e-4)


def test_guid_differs_from_the_plants(controller_md, plant_md):
    assert controller_md.guid != plant_md.guid


def test_every_variable_has_a_description(controller_md):
    assert [v.name for v in controller_md.modelVariables
            if not (v.description or "").strip()] == []


@pytest.mark.parametrize("name,start", list(zip(INPUTS, [*PAPER_THETA, 0.0, 0.0, 0.0, 0.0])))
def test_input_exists_with_the_papers_initial_state_as_start(controller_md, name, start):
    v = H.variables(controller_md)[name]
    assert (v.causality, v.type, v.variability) == ("input", "Real", "continuous")
    assert float(v.start) == start


@pytest.mark.parametrize("name", OUTPUTS)
def test_output_exists(controller_md, name):
    v = H.variables(controller_md)[name]
    expected = ("discrete", "Boolean") if name == "grasp" else ("continuous", "Real")
    assert (v.causality, (v.variability, v.type)) == ("output", expected)


def test_inputs_and_outputs_are_exactly_the_interface(controller_md):
    by_causality = lambda c: [v.name for v in controller_md.modelVariables if v.causality == c]
    assert sorted(by_causality("input")) == sorted(INPUTS)
    assert sorted(by_causality("output")) == sorted(OUTPUTS)
    assert sorted(by_causality("parameter")) == sorted([*PARAMETERS, "law"])


@pytest.mark.parametrize("name,start", list(PARAMETERS.items()))
def test_parameter_start_value(controller_md, name, start):
    v = H.variables(controller_md)[name]
    assert (v.causality, v.type) == ("parameter", "Real")
    assert v.variability == "tunable" if name in TUNABLE else v.variability in ("fixed", "tunable")
    assert float(v.start) == pytest.approx(start, rel=1e-15, abs=0.0)


def test_law_is_a_tunable_control_law_enumeration_defaulting_to_smc(controller_md):
    v = H.variables(controller_md)["law"]
    assert (v.causality, v.variability, v.type) == ("parameter", "tunable", "Enumeration")
    assert v.declaredType is not None and v.declaredType.name == "ControlLaw"
    assert v.declaredType in controller_md.typeDefinitions
    items = [(i.name, int(i.value)) for i in v.declaredType.items]
    assert items == [("PID", 1), ("SMC", 2), ("SMC_sign", 3)]
    assert int(v.start) == law_values(controller_md)["SMC"]


def test_units_are_declared(controller_md):
    declared = {u.name for u in controller_md.unitDefinitions}
    display = {d.name for u in controller_md.unitDefinitions for d in u.displayUnits}
    interface = [v for v in controller_md.modelVariables if v.type == "Real"]
    assert [v.name for v in interface if v.name not in UNITLESS and not v.unit] == []
    assert [v.name for v in interface if v.name in UNITLESS and v.unit] == []
    assert [(v.name, v.unit) for v in interface if v.unit and v.unit not in declared] == []
    assert [(v.name, v.displayUnit) for v in interface
            if v.displayUnit and v.displayUnit not in display] == []


@pytest.mark.parametrize("names,unit", [
    (per_joint("theta", "theta_ref", "e", "e_max"), "rad"),
    (per_joint("omega", "omega_ref", "sigma"), "rad/s"),
    (per_joint("alpha_ref"), "rad/s2"),
    (per_joint("u", "u_eq"), "N.m"),
    (per_joint("ise_e"), "rad2.s"),
    (per_joint("ise_u"), "N2.m2.s"),
    (per_joint("Kp"), "N.m/rad"),
    (per_joint("tau_i", "tau_d", "tau") + ["t_grasp"], "s"),
    (per_joint("lambda"), "1/s"),
    (per_joint("m"), "kg"),
    (per_joint("I"), "kg.m2"),
    (per_joint("L", "k") + ["d1", "d2", "load_ref.x", "tip2_ref.y", "tip1.xi", "load.yf"], "m"),
], ids=lambda x: x if isinstance(x, str) else x[0])
def test_units_are_the_quantities_own(controller_md, names, unit):
    by_name = H.variables(controller_md)
    assert {n: by_name[n].unit for n in names} == {n: unit for n in names}


def test_model_structure_lists_exactly_the_outputs_without_dependencies(controller_fmu):
    # Read the raw XML: fmpy turns a missing dependencies attribute and an empty one alike
    # into "no dependencies", but for other tools a missing one means "all inputs".
    with zipfile.ZipFile(controller_fmu) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    variables = root.find("ModelVariables").findall("ScalarVariable")
    output_indices = [str(i) for i, v in enumerate(variables, start=1)
                      if v.get("causality") == "output"]
    unknowns = root.find("ModelStructure").find("Outputs").findall("Unknown")
    assert [u.get("index") for u in unknowns] == output_indices
    assert [u.get("dependencies") for u in unknowns] == [""] * len(output_indices)


def perturbed(v) -> object:
    if v.type == "Enumeration":
        return next(x for x in fmus.enumeration(v).values() if x != int(v.start))
    return float(v.start) * 1.1 + 0.1


@pytest.mark.parametrize("known", INPUTS + ["law"] + list(PARAMETERS))
def test_initial_unknowns_list_the_knowns_they_depend_on(make_controller, controller_md, known):
    # In initialization mode a master sets the inputs and reads the initial torques; it relies on
    # InitialUnknowns/dependencies to order that (FMI 2.0.4, 2.2.8).
    listed = {u.variable.name: {d.name for d in u.dependencies or []}
              for u in controller_md.initialUnknowns}
    assert sorted(listed) == sorted(OUTPUTS)
    slave = make_controller()
    # Off the reference, so that the initial torques depend on everything they can.
    H.set_values(slave, controller_md, {"theta[2]": 1.5, "omega[4]": 0.3})
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    refs_ = H.vr(controller_md, *REAL_OUTPUTS)
    before = slave.getReal(refs_)
    H.set_values(slave, controller_md, {known: perturbed(H.variables(controller_md)[known])})
    after = slave.getReal(refs_)
    changed = [o for o, b, a in zip(REAL_OUTPUTS, before, after) if a != b]
    assert [o for o in changed if known not in listed[o]] == [], \
        f"initial values that change with {known} without listing it"


# ============================================================================================
# 2. Each law against the hand computation: fixed measured inputs, the FMU's outputs at the
#    initialization and after 1, 2, 3 steps.

# Measured angles off the reference and rates that are not its rates, so that every term of
# every law counts; |sigma| stays far from 0 so that sign(sigma) is well defined.
D_THETA = (0.012, -0.021, 0.017, -0.009)
D_OMEGA = (0.30, -0.25, 0.15, 0.40)

# Per-joint gains and a nominal model unlike the defaults: a mixed-up index shows.
ODD = {
    **dict(zip(per_joint("Kp"), (25000.0, 31000.0, 28000.0, 35000.0))),
    **dict(zip(per_joint("tau_i"), (0.08, 0.12, 0.1, 0.15))),
    **dict(zip(per_joint("tau_d"), (0.008, 0.012, 0.01, 0.02))),
    **dict(zip(per_joint("lambda"), (1.5, 2.5, 3.0, 2.2))),
    **dict(zip(per_joint("Gamma"), (900.0, 1100.0, 1200.0, 800.0))),
    **dict(zip(per_joint("tau"), (0.002, 0.0015, 0.001, 0.003))),
    **dict(zip(per_joint("m"), (1.2, 0.9, 1.1, 0.8))),
    **dict(zip(per_joint("I"), (0.09, 0.07, 0.1, 0.06))),
    **dict(zip(per_joint("k"), (0.45, 0.55, 0.5, 0.4))),
    **dict(zip(per_joint("L"), (1.0, 0.95, 1.05, 1.0))),
    "d1": 0.25,
    "d2": 1.1,
}


@dataclass(frozen=True)
class Case:
    start: float
    steps: tuple
    parameters: dict = field(default_factory=dict)
    # Measured angles: the reference at the start (else the paper's initial angles) + D_THETA.
    on_reference: bool = False

    def inputs(self) -> tuple[np.ndarray, np.ndarray]:
        if self.on_reference:
            p = {**PARAMETERS, **self.parameters}
            q, qd, *_ = joint_reference(p, self.start, near=PAPER_THETA)
            return q + D_THETA, qd + D_OMEGA
        return np.add(PAPER_THETA, D_THETA), np.array(D_OMEGA)


CASES = {
    "t0=0, paper gains": Case(0.0, (H_STEP,) * 3),
    # The reference moves fast at 0.3 s; the steps vary, as a master may make them.
    "approach, odd gains, variable steps": Case(0.3, (1e-3, 2.5e-4, 2e-3), ODD, True),
    "transport": Case(2.1, (1e-3,) * 3, ODD, True),
}


@pytest.mark.parametrize("case", CASES.values(), ids=CASES.keys())
@pytest.mark.parametrize("law", LAWS)
def test_law_against_hand_computation(make_controller, controller_md, law, case):
    parameters = {**case.parameters, **law_parameters(law)}
    theta, omega = case.inputs()
    measured = dict(zip(INPUTS, [*theta, *omega]))
    hand = HandController(law, parameters)
    slave = make_controller()
    H.initialize(slave, controller_md, parameters=parameters, inputs=measured,
                 start_time=case.start)
    want = hand.initialize(case.start, theta, omega)
    assert_outputs(read(slave, controller_md), want, "initialization")
    assert np.all(np.abs(hand.u) > 0.1), "the check needs torques well away from 0"
    t = case.start
    for k, h in enumerate(case.steps, start=1):
        slave.doStep(t, h)
        t += h
        want = hand.step(t, h, theta, omega)
        assert np.all(np.abs(hand.sigma) > 1e-3)
        assert_outputs(read(slave, controller_md), want, f"after step {k}")
        assert slave.getBoolean(H.vr(controller_md, "grasp")) == [hand.grasp]
    if case.start > PARAMETERS["t_grasp"]:
        assert hand.grasp, "the transport case must be in the transport phase"


def test_law_switched_between_steps_takes_effect_at_the_next_one(make_controller, controller_md):
    # law is tunable: the integral and uhat carry over, so each switch gives the new law's
    # torque with the state the old one left.
    case = CASES["approach, odd gains, variable steps"]
    theta, omega = case.inputs()
    slave = make_controller()
    H.initialize(slave, controller_md, parameters={**case.parameters, "law": "PID"},
                 inputs=dict(zip(INPUTS, [*theta, *omega])), start_time=case.start)
    hand = HandController("PID", case.parameters)
    hand.initialize(case.start, theta, omega)
    t, torques = case.start, set()
    for law, h in zip(["PID", "SMC", "SMC_sign", "PID", "SMC"], [1e-3, 5e-4, 1e-3, 2e-3, 1e-3]):
        H.set_values(slave, controller_md, {"law": law})
        hand.law = law
        slave.doStep(t, h)
        t += h
        want = hand.step(t, h, theta, omega)
        assert_outputs(read(slave, controller_md), want, f"{law} at t = {t}")
        torques.add(tuple(hand.u))
        assert slave.getInteger(H.vr(controller_md, "law")) == [law_values(controller_md)[law]]
    assert len(torques) == 5


# Values that are no item, from the item values: 0, 4 and -1 for items 1-3.
OUT_OF_RANGE = {"below the first": lambda values: min(values) - 1,
                "past the last": lambda values: max(values) + 1, "-1": lambda values: -1}


@pytest.mark.parametrize("state", ["Instantiated", "InitializationMode", "StepComplete"])
@pytest.mark.parametrize("value_of", OUT_OF_RANGE.values(), ids=OUT_OF_RANGE.keys())
def test_law_out_of_range_is_refused(make_controller, controller_md, reference, state, value_of):
    value = value_of(law_values(controller_md).values())
    slave = make_controller()
    seen = {}
    run = scenario(slave, controller_md, state, disturb=lambda s: seen.setdefault("status", raw(
        s, "fmi2SetInteger", refs(*H.vr(controller_md, "law")), 1, (c_int * 1)(value))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2SetInteger: ") and f"law = {value}" in text, text
    assert slave.getInteger(H.vr(controller_md, "law")) == [law_values(controller_md)["SMC"]]
    assert_same_run(run, reference)


# ============================================================================================
# 3. The lone controller, fed the plant outputs of a closed-loop run, gives its torques


STOP = 0.5
# The plant starts off the reference, so that the initial torques are large.
PLANT_START = {
    **{f"theta0[{j}]": PAPER_THETA[j - 1] + d for j, d in zip(JOINTS, (0.02, -0.01, 0.015, 0.01))},
    **{f"omega0[{j}]": w for j, w in zip(JOINTS, (0.1, 0.0, -0.2, 0.05))},
}
RECORDED = per_joint("u", "e", "sigma", "u_eq", "theta_ref", "omega_ref", "ise_e")


@pytest.fixture(scope="module")
def closed_loop(tmp_path_factory):
    """The closed loop run once per law with our Gauss-Seidel master (0.5 s at 0.1 ms)."""
    loop = load_pair(str(tmp_path_factory.mktemp("closed-loop")))
    runs: dict = {}

    def run(law: str):
        if law not in runs:
            runs[law] = loop.run(stop_time=STOP, step=H_STEP, plant_parameters=PLANT_START,
                                 controller_parameters=law_parameters(law), record_plant=[],
                                 record_controller=RECORDED)
        return runs[law]

    return run


@pytest.mark.parametrize("law", LAWS)
def test_lone_controller_replays_the_closed_loop_bit_for_bit(closed_loop, make_controller,
                                                             controller_md, law):
    r = closed_loop(law)
    measured = np.column_stack([r[n] for n in INPUTS])  # the plant side of the loop
    n_steps = len(r.time) - 1
    assert np.all(np.ptp(measured, axis=0) > 0) and np.ptp(r["u[1]"]) > 0
    slave = make_controller()
    H.set_values(slave, controller_md, law_parameters(law))
    H.set_values(slave, controller_md, dict(zip(INPUTS, measured[0])))
    slave.setupExperiment(startTime=0.0, stopTime=STOP)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    in_refs, out_refs = H.vr(controller_md, *INPUTS), H.vr(controller_md, *RECORDED)
    replay = np.empty((n_steps + 1, len(RECORDED)))
    replay[0] = slave.getReal(out_refs)
    for k in range(n_steps):
        # The measurement at t + h, then the step to t + h: as the master feeds it.
        slave.setReal(in_refs, list(measured[k + 1]))
        slave.doStep(k * H_STEP, H_STEP)
        replay[k + 1] = slave.getReal(out_refs)
    for i, name in enumerate(RECORDED):
        differ = replay[:, i] != r[name]
        assert not differ.any(), f"{name} differs first at t = {r.time[np.argmax(differ)]}"


# ============================================================================================
# 4. Gauss-Seidel timing


@pytest.mark.parametrize("law", LAWS)
def test_torques_answer_the_plant_state_of_the_same_instant(closed_loop, law):
    # No delay: u(t_k) is the law applied to the plant's theta(t_k), omega(t_k), from the
    # initialization (the plant's initial state, not the controller's start values) on.
    r = closed_loop(law)
    theta = np.column_stack([r[n] for n in per_joint("theta")])
    omega = np.column_stack([r[n] for n in per_joint("omega")])
    np.testing.assert_array_equal(theta[0], [PLANT_START[f"theta0[{j}]"] for j in JOINTS])
    np.testing.assert_array_equal(omega[0], [PLANT_START[f"omega0[{j}]"] for j in JOINTS])
    hand = HandController(law, law_parameters(law))
    want = hand.initialize(0.0, theta[0], omega[0])
    assert np.all(np.abs(hand.u) > 0.1)
    got = lambda k: {n: r[n][k] for n in per_joint("u", "e", "sigma")}
    assert_outputs(got(0), {n: want[n] for n in got(0)}, "t = 0")
    for k in range(1, 4):
        want = hand.step(k * H_STEP, H_STEP, theta[k], omega[k])
        assert_outputs(got(k), {n: want[n] for n in got(k)}, f"t = {r.time[k]}")


def test_plant_applies_each_torque_over_the_step_that_follows(closed_loop, make_plant, plant_md):
    # The plant fed u(t_k) over [t_k, t_k + h] reproduces the closed loop; fed one step late
    # (what a Jacobi master or outputs one step behind would give) it does not.
    r = closed_loop("SMC")
    n_steps = len(r.time) - 1
    u = {n: r[n] for n in per_joint("u")}
    late = {n: np.concatenate([[0.0], v[:-1]]) for n, v in u.items()}
    for inputs, same in [(u, True), (late, False)]:
        run = H.run_plant(make_plant(), plant_md, n_steps, parameters=PLANT_START, inputs=inputs,
                          outputs=INPUTS)
        assert all(np.array_equal(run[n], r[n]) for n in INPUTS) == same


@pytest.mark.parametrize("t_grasp", [0.7, 0.70005], ids=["on the grid", "between points"])
def test_plant_grasp_closes_one_step_after_t_grasp(tmp_path, t_grasp):
    # The controller's grasp is true from the first sample t_k >= t_grasp; the plant takes it
    # at the start of its step from t_k, so F1 > 0 from t_k + h on. By 0.7 s the approach has
    # brought the tips to the load (s(0.7) ~ 4e-8).
    loop = load_pair(str(tmp_path))
    stop = 0.701
    r = loop.run(stop_time=stop, step=H_STEP, controller_parameters={"t_grasp": t_grasp},
                 record_plant=["F1"], record_controller=[])
    k_grasp = math.ceil(round(t_grasp / H_STEP, 6))
    held = r["F1"] > 0
    assert not held[: k_grasp + 1].any()
    assert held[k_grasp + 1:].all()
    assert r.time[k_grasp + 1] == pytest.approx(k_grasp * H_STEP + H_STEP, abs=1e-12)


@pytest.mark.parametrize("t_grasp,h", [(0.01, 1e-3), (0.0105, 1e-3), (0.003, 1e-4)])
def test_grasp_output_is_true_from_t_grasp_on(make_controller, controller_md, t_grasp, h):
    slave = make_controller()
    H.initialize(slave, controller_md, parameters={"t_grasp": t_grasp})
    grasp_ref = H.vr(controller_md, "grasp")
    seen = [slave.getBoolean(grasp_ref)[0]]
    n = round(2 * t_grasp / h)
    for k in range(n):
        slave.doStep(k * h, h)
        seen.append(slave.getBoolean(grasp_ref)[0])
    # On the decimal grid t_k = k h; t_k >= t_grasp, decided in integers.
    expected = [k * round(h * 1e6) >= round(t_grasp * 1e6) for k in range(n + 1)]
    assert seen == expected


@pytest.mark.parametrize("parameters,warned", [
    ({}, False),
    ({"d1": 0.25}, True),  # the tips are held at +/- d1/2, the approach ends at +/- 0.1
    ({"load.yi": 1.6}, True),
], ids=["paper plan", "other load width", "other load start"])
def test_reference_jump_at_t_grasp_is_warned_at_initialization(make_controller, controller_md,
                                                               parameters, warned):
    slave = make_controller(logging_on=True)
    H.initialize(slave, controller_md, parameters=parameters)
    jumps = [m.text for m in slave.messages if m.status == fmi2Warning and "jump" in m.text]
    assert bool(jumps) == warned, texts(slave)


def test_grasp_is_true_at_initialization_from_t_grasp_on(make_controller, controller_md):
    slave = make_controller()
    H.initialize(slave, controller_md, start_time=2.0)
    assert slave.getBoolean(H.vr(controller_md, "grasp")) == [True]
    assert read(slave, controller_md, ["load_ref.x", "load_ref.y"]) == \
        {"load_ref.x": 0.0, "load_ref.y": 1.5}


# ============================================================================================
# 5. The FMI rules, with a hand-written FMU2Slave master

# The reference scenario for "the refused call changed nothing": inputs off the reference, set
# once before initialization, so that a call that changed one would show in the outputs.
SCENARIO_INPUTS = dict(zip(INPUTS, [*np.add(PAPER_THETA, D_THETA), *D_OMEGA]))
SCENARIO_STEPS = 200


_SCENARIO = H.Scenario(SCENARIO_INPUTS, REAL_OUTPUTS, SCENARIO_STEPS, H_STEP)
drive, finish, scenario = _SCENARIO.drive, _SCENARIO.finish, _SCENARIO.run


def assert_same_run(a: dict, b: dict, names=None) -> None:
    for name in names or a:
        assert np.array_equal(a[name], b[name]), (
            f"{name} differs (first at sample {int(np.argmax(a[name] != b[name]))})"
        )


@pytest.fixture
def reference(make_controller, controller_md):
    run = scenario(make_controller(name="reference"), controller_md)
    assert np.ptp(run["u[1]"]) > 0 and np.ptp(run["u_eq[2]"]) > 0
    return run


def _do_step(slave):
    return raw(slave, "fmi2DoStep", c_double(0.0), c_double(H_STEP), c_int(1))


def _get_real(slave):
    # Refused for the state, whatever the value reference.
    return raw(slave, "fmi2GetReal", refs(8), 1, reals(0.0))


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
    ("doStep after terminate", "Terminated", _do_step,
     "fmi2DoStep: illegal call sequence in state Terminated"),
]


@pytest.mark.parametrize("state,call,message",
                         [c[1:] for c in ILLEGAL_SEQUENCES], ids=[c[0] for c in ILLEGAL_SEQUENCES])
def test_illegal_call_sequence_is_refused_and_harmless(make_controller, controller_md, reference,
                                                       state, call, message):
    slave = make_controller()
    seen = {}
    run = scenario(slave, controller_md, state,
                   disturb=lambda s: seen.setdefault("status", call(s)))
    assert seen["status"] == fmi2Error
    assert last_error(slave).text == message
    assert_same_run(run, reference)


def one_digit_off(guid: str) -> str:
    return guid[:-2] + ("0" if guid[-2] != "0" else "1") + "}"


@pytest.mark.parametrize("wrong", ["plant", "one digit off"])
def test_wrong_guid_is_refused_with_a_message(make_controller, controller_md, plant_md, wrong):
    # The plant's GUID has the right form but names another FMU; one digit off shows that the
    # whole GUID is compared.
    guid = plant_md.guid if wrong == "plant" else one_digit_off(controller_md.guid)
    slave = make_controller(guid=guid, instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave.instantiate(callbacks=slave.recording_callbacks)
    assert slave.component is None
    assert any("wrong GUID" in t for t in texts(slave)), texts(slave)
    assert last_error(slave).text.startswith("fmi2Instantiate: ")


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
@pytest.mark.parametrize("name", ["theta[1]", "omega[4]"])
def test_non_finite_input_refused(make_controller, controller_md, reference, name, value):
    slave = make_controller()
    seen = {}
    run = scenario(slave, controller_md, "StepComplete", disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2SetReal", refs(*H.vr(controller_md, name)), 1, reals(value))))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2SetReal: ") and name in text, text
    assert_same_run(run, reference)


@pytest.mark.parametrize("call,words", [
    (lambda s, md: raw(s, "fmi2SetReal", refs(*H.vr(md, "u[1]")), 1, reals(1.0)), ["u[1]"]),
    (lambda s, md: raw(s, "fmi2SetReal", refs(*H.vr(md, "m[2]")), 1, reals(2.0)), ["m[2]"]),
    (lambda s, md: raw(s, "fmi2SetReal", refs(*H.vr(md, "tau[3]")), 1, reals(-1.0)),
     ["tau[3] = -1"]),
    (lambda s, md: raw(s, "fmi2SetReal", refs(*H.vr(md, "Kp[1]", "tau_i[2]")), 2,
                       reals(1.0, 0.0)), ["tau_i[2] = 0"]),
    (lambda s, md: raw(s, "fmi2SetBoolean", refs(*H.vr(md, "grasp")), 1, (c_int * 1)(1)),
     ["grasp"]),
], ids=["output", "fixed parameter", "tunable tau < 0", "tunable tau_i = 0 with Kp",
        "Boolean output"])
def test_refused_settings_after_initialization_change_nothing(make_controller, controller_md,
                                                              reference, call, words):
    # A tunable value is checked when it is set; a refused array call is all or nothing (the
    # Kp[1] of the same call must not be taken).
    slave = make_controller()
    seen = {}
    run = scenario(slave, controller_md, "StepComplete",
                   disturb=lambda s: seen.setdefault("status", call(s, controller_md)))
    assert seen["status"] == fmi2Error
    text = last_error(slave).text
    assert all(w in text for w in words), text
    assert_same_run(run, reference)


BAD_PARAMETERS = [
    # (what, bad values, words the message must contain)
    ("tau_i = 0", {"tau_i[1]": 0.0}, ["tau_i[1] = 0 "]),
    ("tau < 0", {"tau[2]": -1.0}, ["tau[2] = -1 "]),
    ("Kp < 0", {"Kp[3]": -5.0}, ["Kp[3] = -5 "]),
    ("L = 0", {"L[4]": 0.0}, ["L[4] = 0 "]),
    ("tip target out of reach", {"tip1.xf": 5.0}, ["tip1.xf", "(5, 1.5)"]),
    ("load target out of reach", {"load.xf": 3.0}, ["load.xf", "(3, 1.75)"]),
    # Reachable, but only with the arm stretched: a singular Jacobian.
    ("tip start stretched", {"tip2.xi": -2.5, "tip2.yi": 0.0}, ["tip2.xi", "(-2.5, 0)"]),
]


@pytest.mark.parametrize("bad,words", [c[1:] for c in BAD_PARAMETERS],
                         ids=[c[0] for c in BAD_PARAMETERS])
def test_bad_parameter_refused_at_exit_initialization_then_fixable(
        make_controller, controller_md, reference, bad, words):
    slave = make_controller()
    H.set_values(slave, controller_md, {**bad, **SCENARIO_INPUTS})
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    assert raw(slave, "fmi2ExitInitializationMode") == fmi2Error
    text = last_error(slave).text
    assert text.startswith("fmi2ExitInitializationMode: ") and all(w in text for w in words), text
    # Still in initialization mode: correct the value and initialize.
    H.set_values(slave, controller_md, {n: PARAMETERS[n] for n in bad})
    assert_same_run(finish(slave, controller_md, "InitializationMode"), reference)


# A busy scenario for the reproducibility tests: from just before the grasp, measured angles
# that follow the reference with a wobble, the law switched half way.
BUSY_START, BUSY_STEPS = 1.99, 300


def busy_inputs():
    q, qd, *_ = joint_reference(PARAMETERS, BUSY_START, near=PAPER_THETA)
    signals = {}
    for j in JOINTS:
        signals[f"theta[{j}]"] = lambda k, t, j=j: q[j - 1] + 0.01 * math.sin(300 * t + j)
        signals[f"omega[{j}]"] = lambda k, t, j=j: qd[j - 1] + 0.2 * math.cos(170 * t - j)
    return signals


def busy_run(slave, md, first: int = 0, n_steps: int = BUSY_STEPS, initialize=True):
    if initialize:
        H.initialize(slave, md, parameters=law_parameters("PID"), inputs=busy_inputs(),
                     start_time=BUSY_START)
    out = {n: [] for n in REAL_OUTPUTS + ["grasp"]}
    for k in range(first, first + n_steps):
        if k == BUSY_STEPS // 2:
            H.set_values(slave, md, {"law": "SMC"})
        t = BUSY_START + k * H_STEP
        H.set_values(slave, md, {n: s(k, t) for n, s in busy_inputs().items()})
        slave.doStep(t, H_STEP)
        for n, v in read(slave, md).items():
            out[n].append(v)
        out["grasp"].append(slave.getBoolean(H.vr(md, "grasp"))[0])
    return {n: np.array(v) for n, v in out.items()}


@pytest.mark.parametrize("terminate_first", [False, True], ids=["from StepComplete",
                                                                "from Terminated"])
def test_reset_then_new_run_equals_fresh_instance(make_controller, controller_md,
                                                  terminate_first):
    used = make_controller(name="reused")
    # A first run with other parameters and inputs, which reset must all undo.
    H.run(used, controller_md, 150, h=1e-3, start_time=0.4, outputs=REAL_OUTPUTS,
          parameters={**ODD, **law_parameters("SMC_sign"), "t_grasp": 0.5},
          inputs={"theta[1]": 0.3, "omega[3]": -1.0})
    if terminate_first:
        used.terminate()
    used.reset()
    again = busy_run(used, controller_md)
    fresh = busy_run(make_controller(name="fresh"), controller_md)
    assert not fresh["grasp"][0] and fresh["grasp"][-1], "the busy run must cross t_grasp"
    assert_same_run(again, fresh)


@pytest.mark.parametrize("save", [50, 200], ids=["saved before the grasp and the switch",
                                                 "saved after them"])
@pytest.mark.parametrize("how", ["get/set", "serialized, same instance",
                                 "serialized, other instance"])
def test_fmu_state_reproduces_the_rest_of_the_run(make_controller, controller_md, how, save):
    slave = make_controller()
    busy_run(slave, controller_md, 0, save)
    state = slave.getFMUstate()
    first = busy_run(slave, controller_md, save, BUSY_STEPS - save, initialize=False)
    if how == "get/set":
        target = slave
    else:
        blob = slave.serializeFMUstate(state)
        assert slave.serializeFMUstate(state) == blob, "serializing twice must give the same bytes"
        slave.freeFMUstate(state)
        target = slave if how == "serialized, same instance" else make_controller(name="other")
        state = target.deSerializeFMUstate(blob)
    target.setFMUstate(state)
    again = busy_run(target, controller_md, save, BUSY_STEPS - save, initialize=False)
    target.freeFMUstate(state)
    assert first["grasp"][-1] and np.ptp(first["u[1]"]) > 0
    assert_same_run(first, again)


def test_controller_instances_in_threads_give_identical_results(make_controller, controller_md,
                                                                report):
    n_threads = 4
    slaves = [make_controller(name=f"thread{i}", instantiate=False) for i in range(n_threads)]
    results: list = [None] * n_threads
    errors: list = []
    barrier = threading.Barrier(n_threads)

    def work(i):
        try:
            slave = slaves[i]
            barrier.wait()
            slave.instantiate(callbacks=slave.recording_callbacks)
            results[i] = busy_run(slave, controller_md)
        except BaseException as e:  # reported in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n_threads)]
    start = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join(timeout=60)
    report("threads", f"{n_threads} x {BUSY_STEPS} steps in {time.perf_counter() - start:.3f} s")
    assert not errors, errors
    sequential = busy_run(make_controller(name="sequential"), controller_md)
    for r in results:
        assert_same_run(r, sequential)


# A transport that leaves the nominal workspace between two reachable end points: arm 1's
# nominal forearm is 0.7 m, so its tip cannot come closer than 0.3 m to its base, and the
# load's path from (0, 1.5) to (0.4, -1) takes tip 1 past its base at 0.16 m.
HOLE = {"L[2]": 0.7, "t_grasp": 0.7, "load.xf": 0.4, "load.yf": -1.0}
HOLE_H = 1e-3


def assert_kept_last_good_sample(slave, md, before: dict) -> None:
    # Raw reads (fmpy's wrappers raise on error statuses): every output finite, and as it was
    # before the discarded step.
    out_refs = H.vr(md, *REAL_OUTPUTS)
    values = reals(*[0.0] * len(out_refs))
    assert raw(slave, "fmi2GetReal", refs(*out_refs), len(out_refs), values) == fmi2OK
    after = dict(zip(REAL_OUTPUTS, values))
    assert [n for n, v in after.items() if not math.isfinite(v)] == []
    assert after == before


def first_unreachable_step() -> int:
    """The step k whose end t_k + h puts tip 1 less than |L1 - L2| from its base."""
    p = {**PARAMETERS, **HOLE}
    inner = abs(p["L[1]"] - p["L[2]"])
    for k in range(2000):
        t = k * HOLE_H + HOLE_H
        _, _, tips = task_reference(p, t)
        distance = float(np.hypot(*(tips[0][0] - base(p, 0))))
        assert abs(distance - inner) > 1e-6, "a sample on the edge would make the test fragile"
        if distance < inner:
            return k
    raise AssertionError("the path never leaves the workspace")


def test_unreachable_target_mid_run_discards_the_step_without_nan(make_controller, controller_md,
                                                                  reference):
    k_fail = first_unreachable_step()
    t_fail = k_fail * HOLE_H
    assert t_fail > HOLE["t_grasp"]
    slave = make_controller(logging_on=True)
    H.initialize(slave, controller_md, parameters=HOLE)
    H.step(slave, controller_md, 0, k_fail, h=HOLE_H, outputs=REAL_OUTPUTS)
    before = read(slave, controller_md)
    with pytest.raises(FMICallException) as err:
        slave.doStep(t_fail, HOLE_H)
    assert (err.value.function, err.value.status) == ("fmi2DoStep", fmi2Discard)

    discards = [m.text for m in slave.messages if m.status == fmi2Discard]
    assert discards, texts(slave)
    text = discards[-1]
    m = re.search(r"t = (\S+): .*tip 1 target \((\S+), (\S+)\) m is not reachable by nominal "
                  r"arm 1", text)
    assert m, text
    p = {**PARAMETERS, **HOLE}
    want_tip = task_reference(p, t_fail + HOLE_H)[2][0][0]
    assert float(m.group(1)) == pytest.approx(t_fail + HOLE_H, abs=1e-12)
    assert [float(m.group(2)), float(m.group(3))] == pytest.approx(list(want_tip), abs=1e-12)
    kept = re.search(r"keeps its state at t = (\S+)$", text)
    assert kept and float(kept.group(1)) == t_fail, text

    # What a master asks after fmi2Discard (FMI 2.0.4, 4.2.3).
    assert slave.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(t_fail, abs=1e-12)
    assert slave.getBooleanStatus(fmi2Terminated) is False
    assert_kept_last_good_sample(slave, controller_md, before)
    assert raw(slave, "fmi2DoStep", c_double(t_fail), c_double(HOLE_H), c_int(1)) == fmi2Error
    assert last_error(slave).text == "fmi2DoStep: illegal call sequence in state StepFailed"
    slave.terminate()
    slave.reset()
    assert_same_run(scenario(slave, controller_md, "Instantiated"), reference)


def test_non_finite_torque_discards_the_step_without_nan(make_controller, controller_md):
    slave = make_controller(logging_on=True)
    H.initialize(slave, controller_md, parameters={"law": "PID"}, inputs=SCENARIO_INPUTS)
    H.step(slave, controller_md, 0, 10, h=H_STEP, outputs=REAL_OUTPUTS)
    before = read(slave, controller_md)
    # Tunable and each legal on its own, but Kp tau_d edot overflows.
    H.set_values(slave, controller_md, {"Kp[2]": 1e300, "tau_d[2]": 1e10})
    t = 10 * H_STEP
    with pytest.raises(FMICallException) as err:
        slave.doStep(t, H_STEP)
    assert err.value.status == fmi2Discard
    text = [m.text for m in slave.messages if m.status == fmi2Discard][-1]
    assert "non-finite" in text and re.search(r"t = (\S+):", text).group(1) == repr(t + H_STEP), \
        text
    assert slave.getRealStatus(fmi2LastSuccessfulTime) == t
    assert_kept_last_good_sample(slave, controller_md, before)
