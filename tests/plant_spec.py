"""What the tests require of DualArmPlant: its interface, the paper's parameter values, and the runs
the FMI conformance tests make with it."""

from __future__ import annotations

import math
import re

import numpy as np

import fmi_host as H
from fmu_spec import BadParameter, Busy, Roles, Spec

PI = math.pi

# --------------------------------------------------------------------------------------------
# The interface of the issue

INPUTS = [*(f"u[{i}]" for i in range(1, 5)), "grasp", *(f"w_ext[{i}]" for i in range(1, 5))]
ARMS = [f"theta[{i}]" for i in range(1, 5)] + [f"omega[{i}]" for i in range(1, 5)]
TIPS = ["tip1.x", "tip1.y", "tip2.x", "tip2.y"]
LOAD = ["load.x", "load.y", "load.ax", "load.ay", "load.m", "F1", "F2", "Fs_y"]
NOISE = [f"w[{i}]" for i in range(1, 5)]
OUTPUTS = ARMS + TIPS + LOAD + NOISE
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
# The reference run for "the refused call changed nothing": inputs set once, before
# initialization, so a call that changed one would show in the outputs.

SCENARIO_INPUTS = {"u[1]": 20.0, "u[4]": -10.0, "w_ext[2]": 3.0}
SCENARIO = H.Scenario(SCENARIO_INPUTS, OUTPUTS, 200, H_STEP)


def check_reference(run) -> None:
    # The torques drive their joints their way (u[1] = 20 N m to 0.15 rad/s, u[4] = -10 N m to
    # -0.11 rad/s in 20 ms) and the noise moves every joint, so that a refused call that changed an
    # input, a parameter or the state would show in the outputs.
    assert run["omega[1]"][-1] > 0.1 and run["omega[4]"][-1] < -0.05
    for j in range(1, 5):
        assert np.ptp(run[f"theta[{j}]"]) > 0 and np.ptp(run[f"w[{j}]"]) > 0, j


def bad(name: str, value: float, what: str) -> BadParameter:
    return BadParameter(what, {name: value}, [name], rf"{re.escape(name)} = {value:g}\b")


BAD_PARAMETERS = [bad("m[1]", -1.0, "m < 0"), bad("mu", 0.0, "mu = 0"), bad("L[2]", 0.0, "L = 0"),
                  bad("noise.period", 0.0, "noise.period = 0")]

# --------------------------------------------------------------------------------------------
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
BUSY_STEPS = 2000
# The state test runs 3000 steps; the grasp closes at step 1500 and the load mass steps at 2500,
# so a state saved at 1000 must replay the closing, one saved at 2000 must carry the grasp.
STATE_STEPS, STATE_GRASP = 3000, 1500


def busy_run(slave, md):
    return H.run(slave, md, BUSY_STEPS, parameters=BUSY_PARAMETERS, inputs=busy_inputs(1000),
                 outputs=REPRO)


def check_busy(run) -> None:
    assert np.ptp(run["w[1]"]) > 0, "noise must be on for this test"


def other_run(slave, md) -> None:
    H.run(slave, md, 700, parameters={"noise.seed": 7, "m[2]": 1.5, "mu": 0.5},
          inputs={**busy_inputs(300), "w_ext[1]": 4.0})


def run_to(slave, md, save: int) -> None:
    H.run(slave, md, save, parameters=BUSY_PARAMETERS, inputs=busy_inputs(STATE_GRASP))


def run_from(slave, md, save: int):
    return H.step(slave, md, save, STATE_STEPS - save, inputs=busy_inputs(STATE_GRASP))


def check_rest(rest) -> None:
    assert np.ptp(rest["F1"]) > 0 and np.ptp(rest["load.m"]) > 0


SPEC = Spec(
    name="plant",
    model_identifier="DualArmPlant",
    inputs=INPUTS,
    outputs=OUTPUTS,
    parameters=PARAMETERS,
    other_parameters=(),
    unitless=frozenset(DIMENSIONLESS),
    h=H_STEP,
    scenario=SCENARIO,
    check_reference=check_reference,
    roles=Roles(real_input="u[1]", other_real_input="u[2]", real_output="theta[1]",
                boolean="grasp", integer="noise.seed", integer_type="Integer",
                real_parameter="noise.sigma", fixed_parameter="m[1]"),
    non_finite_inputs=("u[1]", "w_ext[3]"),
    bad_parameters=BAD_PARAMETERS,
    busy=Busy(run=busy_run, check=check_busy, other_run=other_run,
              saves={"saved before the grasp": 1000, "saved while holding": 2000},
              run_to=run_to, run_from=run_from, check_rest=check_rest, steps=BUSY_STEPS),
)
