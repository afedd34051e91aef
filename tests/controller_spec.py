"""What the tests require of DualArmController: its interface, the paper's parameter values, and the
runs the FMI conformance tests make with it."""

from __future__ import annotations

import math
from ctypes import c_int

import numpy as np

import fmi_host as H
from controller_reference import PI, joint_reference
from dualarm import paper
from dualarm.cosim import fmus
from dualarm.cosim.wiring import JOINTS
from fmi_host import raw, reals, refs
from fmu_spec import BadParameter, Busy, Roles, Spec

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


def read(slave, md, names=None) -> dict:
    """The Real outputs `names` (default: all of them) by name."""
    names = REAL_OUTPUTS if names is None else names
    return dict(zip(names, H.get_real(slave, md, H.vr(md, *names))))


# --------------------------------------------------------------------------------------------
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


# --------------------------------------------------------------------------------------------
# The reference run for "the refused call changed nothing": inputs off the reference, set once
# before initialization, so that a call that changed one would show in the outputs.

SCENARIO_INPUTS = dict(zip(INPUTS, [*np.add(PAPER_THETA, D_THETA), *D_OMEGA]))
SCENARIO = H.Scenario(SCENARIO_INPUTS, REAL_OUTPUTS, 200, H_STEP)


def check_reference(run) -> None:
    assert np.ptp(run["u[1]"]) > 0 and np.ptp(run["u_eq[2]"]) > 0


BAD_PARAMETERS = [
    BadParameter("tau_i = 0", {"tau_i[1]": 0.0}, ["tau_i[1] = 0 "]),
    BadParameter("tau < 0", {"tau[2]": -1.0}, ["tau[2] = -1 "]),
    BadParameter("Kp < 0", {"Kp[3]": -5.0}, ["Kp[3] = -5 "]),
    BadParameter("L = 0", {"L[4]": 0.0}, ["L[4] = 0 "]),
    BadParameter("tip target out of reach", {"tip1.xf": 5.0}, ["tip1.xf", "(5, 1.5)"]),
    BadParameter("load target out of reach", {"load.xf": 3.0}, ["load.xf", "(3, 1.75)"]),
    # Reachable, but only with the arm stretched: a singular Jacobian.
    BadParameter("tip start stretched", {"tip2.xi": -2.5, "tip2.yi": 0.0}, ["tip2.xi", "(-2.5, 0)"]),
]

# Settings refused after initialization beyond the FMI rules both FMUs share: a tunable value is
# checked when it is set, and a refused array call is all or nothing (the Kp[1] of the same call
# must not be taken); the Boolean output cannot be set.
REFUSED_SETTINGS = [
    ("tunable tau < 0", "StepComplete",
     lambda s, md: raw(s, "fmi2SetReal", refs(*H.vr(md, "tau[3]")), 1, reals(-1.0)), ["tau[3] = -1"]),
    ("tunable tau_i = 0 with Kp", "StepComplete",
     lambda s, md: raw(s, "fmi2SetReal", refs(*H.vr(md, "Kp[1]", "tau_i[2]")), 2, reals(1.0, 0.0)),
     ["tau_i[2] = 0"]),
    ("Boolean output", "StepComplete",
     lambda s, md: raw(s, "fmi2SetBoolean", refs(*H.vr(md, "grasp")), 1, (c_int * 1)(1)), ["grasp"]),
]

# --------------------------------------------------------------------------------------------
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


def check_busy(run) -> None:
    assert not run["grasp"][0] and run["grasp"][-1], "the busy run must cross t_grasp"


def other_run(slave, md) -> None:
    H.run(slave, md, 150, h=1e-3, start_time=0.4, outputs=REAL_OUTPUTS,
          parameters={**ODD, **law_parameters("SMC_sign"), "t_grasp": 0.5},
          inputs={"theta[1]": 0.3, "omega[3]": -1.0})


def check_rest(rest) -> None:
    assert rest["grasp"][-1] and np.ptp(rest["u[1]"]) > 0


SPEC = Spec(
    name="controller",
    model_identifier="DualArmController",
    inputs=INPUTS,
    outputs=OUTPUTS,
    parameters=PARAMETERS,
    other_parameters=("law", "sample.period"),
    unitless=frozenset(UNITLESS),
    h=H_STEP,
    scenario=SCENARIO,
    roles=Roles(real_input="theta[1]", other_real_input="theta[2]", real_output="u[1]",
                boolean="grasp", integer="law", integer_type="Enumeration",
                real_parameter="Kp[1]", fixed_parameter="m[2]"),
    non_finite_inputs=("theta[1]", "omega[4]"),
    bad_parameters=BAD_PARAMETERS,
    busy=Busy(run=busy_run, check=check_busy, other_run=other_run,
              saves={"saved before the grasp and the switch": 50, "saved after them": 200},
              run_to=lambda slave, md, save: busy_run(slave, md, 0, save),
              run_from=lambda slave, md, save: busy_run(slave, md, save, BUSY_STEPS - save,
                                                        initialize=False),
              check_rest=check_rest, steps=BUSY_STEPS),
    initial_inputs={"theta[2]": 1.5, "omega[4]": 0.3},
    check_reference=check_reference,
    extra_invalid_arguments=REFUSED_SETTINGS,
)
