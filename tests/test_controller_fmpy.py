"""DualArmController through fmpy: its own interface and parameter values, the laws against a hand
computation, the controller replaying a closed-loop run, the timing of the Gauss-Seidel loop, and
the steps it discards. The FMI rules both FMUs follow are in test_conformance_fmi2.py."""

from __future__ import annotations

import math
import re
from ctypes import c_double, c_int
from dataclasses import dataclass, field

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (fmi2Discard, fmi2Error, fmi2LastSuccessfulTime, fmi2OK, fmi2Terminated,
                        fmi2Warning)

import fmi_host as H
from controller_reference import base, joint_reference, task_reference
from controller_spec import (D_OMEGA, D_THETA, H_STEP, INPUTS, LAWS, ODD, OUTPUTS, PAPER_THETA,
                             PARAMETERS, REAL_OUTPUTS, SCENARIO, SCENARIO_INPUTS, TUNABLE,
                             law_parameters, law_values, per_joint, read)
from dualarm.cosim.master import load_pair
from dualarm.cosim.wiring import JOINTS
from fmi_host import assert_same_run, last_error, raw, reals, refs, texts


@pytest.fixture(scope="session")
def fmu(controller_package):
    """The controller: `make` and `reference` (conftest) are the controller's here."""
    return controller_package


# ============================================================================================
# The laws, written out from the model notes (Eqs. 35-39, A.1-A.3), independent of the
# controller's code: the expected values of the tests below (the reference: controller_reference).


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


def assert_outputs(got: dict, want: dict, where: str, rel: float = 1e-9) -> None:
    bad = {n: (got[n], w) for n, w in want.items()
           if not got[n] == pytest.approx(w, rel=rel, abs=1e-9 if n.startswith(("u", "ise_u"))
                                          else 1e-12)}
    assert not bad, f"{where}: (FMU, expected) {bad}"


# ============================================================================================
# 1. The interface and the paper's parameter values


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


# ============================================================================================
# 2. Each law against the hand computation: fixed measured inputs, the FMU's outputs at the
#    initialization and after 1, 2, 3 steps.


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
    run = SCENARIO.run(slave, controller_md, state, disturb=lambda s: seen.setdefault(
        "status", raw(s, "fmi2SetInteger", refs(*H.vr(controller_md, "law")), 1, (c_int * 1)(value))))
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
        run = H.run(make_plant(), plant_md, n_steps, parameters=PLANT_START, inputs=inputs,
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
# 5. Steps the controller discards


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
    assert_same_run(SCENARIO.run(slave, controller_md, "Instantiated"), reference)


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
