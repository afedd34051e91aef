"""DualArmPlant through fmpy: its own interface and parameter values, simulate_fmu, a diverging step,
the disturbances on any communication grid, and the physics a control engineer expects. The FMI
rules both FMUs follow are in test_conformance_fmi2.py."""

from __future__ import annotations

import math
from ctypes import c_double, c_int

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import fmi2Discard, fmi2Error, fmi2LastSuccessfulTime, fmi2Terminated

import fmi_host as H
from fmi_host import assert_same_run, last_error, raw, texts
from plant_spec import (ARMS, BOOLEAN, H_STEP, INPUTS, NOISE, OUTPUTS, PARAMETERS, PI, QUIET, SCENARIO,
                        TIPS, expected_type)


@pytest.fixture(scope="session")
def fmu(plant_package):
    """The plant: `make` and `reference` (conftest) are the plant's here."""
    return plant_package


# ============================================================================================
# 1. The interface and the paper's parameter values


@pytest.mark.parametrize("name", INPUTS)
def test_input_exists(plant_md, name):
    v = H.variables(plant_md)[name]
    assert (v.causality, v.type) == ("input", expected_type(name))
    assert v.start is not None, "inputs need a start value"


@pytest.mark.parametrize("name", OUTPUTS)
def test_output_exists(plant_md, name):
    v = H.variables(plant_md)[name]
    assert (v.causality, v.type) == ("output", "Real")


@pytest.mark.parametrize("name,start", list(PARAMETERS.items()))
def test_parameter_start_value(plant_md, name, start):
    v = H.variables(plant_md)[name]
    assert (v.causality, v.type) == ("parameter", expected_type(name))
    assert v.variability in ("fixed", "tunable")
    if v.type == "Integer":
        assert int(v.start) == start
    else:
        assert float(v.start) == pytest.approx(start, rel=1e-15, abs=0.0)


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
    # Settled at u / b = 1 rad/s: the noise (sigma 10 N m against b = 100 N m s) moves it by about
    # 5 %, and averages to within 0.7 % over 0.3-0.5 s (0.6 % here); a 2 % damping error fails.
    assert sign * np.mean(omega1[after]) == pytest.approx(1.0, abs=0.01)
    assert sign * (theta1[-1] - theta1[t <= 0.1][-1]) > 0.25
    # The other arm is not driven and not grasped: it only feels the noise.
    assert np.max(np.abs(result["theta[3]"] - PI)) < 0.01


@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["positive", "negative"])
def test_simulate_fmu_torque_step_without_noise_settles_at_u_over_b(plant_fmu, sign):
    # 100 N m against b = 100 N m s: omega[1] -> 1 rad/s. Not exactly: joint 2 swings back at
    # -0.005 rad/s, and the coupling leaves omega[1] 5e-5 below; held within 1e-3, so that a 2 %
    # damping error (0.98 rad/s) fails.
    signal = input_signal([{"time": 0.0}, {"time": 0.1}, {"time": 0.1, "u[1]": 100.0 * sign},
                           {"time": 0.5, "u[1]": 100.0 * sign}])
    result = fmpy.simulate_fmu(str(plant_fmu), stop_time=0.5, output_interval=1e-3, input=signal,
                               start_values=QUIET)
    settled = result["omega[1]"][result["time"] >= 0.3]
    np.testing.assert_allclose(sign * settled, 1.0, rtol=1e-3)


def test_simulate_fmu_reaches_a_stop_time_between_output_points(plant_fmu, make_plant, plant_md):
    stop = 0.0105  # 10.5 output intervals: the last communication step is 0.5 ms
    result = fmpy.simulate_fmu(str(plant_fmu), stop_time=stop, output_interval=1e-3)
    assert result["time"][-1] == pytest.approx(stop, abs=1e-12)
    # The short last step integrates exactly to the stop time: the same seed gives the same
    # disturbances at any communication step, so a run in 0.1 ms steps ends in the same state.
    fine = H.run(make_plant(), plant_md, 105, h=H_STEP)
    for name in ARMS:
        assert result[name][-1] == pytest.approx(fine[name][-1], rel=1e-9, abs=1e-12), name


# ============================================================================================
# 3. A diverging step, and the disturbances on any communication grid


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
    assert_same_run(SCENARIO.run(slave, plant_md, "Instantiated"), reference)


def test_same_seed_same_run_at_any_communication_step(make_plant, plant_md):
    # Disturbance samples are a function of seed and time only, and doStep breaks its internal
    # steps at every sample boundary: the communication grid must not change the result beyond
    # the integrator's own truncation error.
    t_end = 0.03
    runs = {h: H.run(make_plant(name=f"h{h}"), plant_md, round(t_end / h), h=h,
                     inputs={"u[1]": 20.0}, outputs=ARMS + NOISE)
            for h in (1e-4, 2.5e-4, 3e-4, 1e-3, 0.03)}
    fine = runs[1e-4]
    assert np.ptp(fine["w[1]"]) > 0
    for h, run in runs.items():
        assert run["time"][-1] == pytest.approx(t_end)
        for name in ARMS:
            assert run[name][-1] == pytest.approx(fine[name][-1], rel=1e-9, abs=1e-9), (h, name)
        for name in NOISE:
            assert run[name][-1] == fine[name][-1], (h, name)


# ============================================================================================
# 4. Physics


def test_at_rest_without_noise_or_torque(make_plant, plant_md):
    run = H.run(make_plant(), plant_md, 2000, parameters=QUIET)
    theta0 = [PARAMETERS[f"theta0[{i}]"] for i in range(1, 5)]
    for i in range(4):
        # No torque, no noise, no grasp, at rest: every derivative is exactly zero.
        assert np.all(run[f"theta[{i + 1}]"] == theta0[i])
        assert np.all(run[f"omega[{i + 1}]"] == 0.0)
        assert np.all(run[f"w[{i + 1}]"] == 0.0)
    tips = np.stack([run[n] for n in TIPS])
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
    run = H.run(make_plant(), plant_md, steps, parameters=parameters, inputs=inputs)

    # At the start of holding: the tips are on the load's sides and each squeezes m g / (2 mu).
    np.testing.assert_allclose([run[n][0] for n in TIPS], [0.1, 1.5, -0.1, 1.5], atol=1e-12)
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
    run = H.run(make_plant(), plant_md, 2000,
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
    run = H.run(make_plant(), plant_md, 600,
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