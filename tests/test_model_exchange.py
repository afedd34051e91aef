"""Both FMUs as FMI 2.0 Model Exchange through fmpy's own master: simulate_fmu with CVODE and
with Euler, and the Model Exchange plant against the Co-Simulation plant's RK4 (an independent
integration of the same derivative function) under constant torques, free and grasped, with the
load-mass step and the contact-force branch switch at their event times."""

from __future__ import annotations

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description

from conftest import MODEL_EXCHANGE_VERSIONS, locate
from dualarm import facts
from dualarm.cosim.fmus import CONTROLLER, PLANT

# Constant torques that move every joint (N m; b = 100 N m s keeps the rates near u / b).
TORQUES = {"u[1]": 20.0, "u[2]": -15.0, "u[3]": 10.0, "u[4]": 25.0}
QUIET = {"noise.sigma": 0.0, **TORQUES}
ANGLES = [f"theta[{j}]" for j in range(1, 5)]


def me(path, solver, stop_time=0.5, start_values=QUIET, rtol=1e-12, interval=1e-3):
    return fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", solver=solver,
                             stop_time=stop_time, output_interval=interval,
                             relative_tolerance=rtol, start_values=start_values)


def cs(path, stop_time=0.5, start_values=QUIET, interval=1e-3):
    return fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=stop_time,
                             output_interval=interval, start_values=start_values)


@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_simulate_fmu_runs_both_fmus_as_model_exchange(plant_fmu, controller_package, solver):
    for path in (plant_fmu, controller_package.path):
        result = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", solver=solver,
                                   stop_time=0.02, output_interval=1e-3, step_size=1e-4)
        assert result["time"][-1] == pytest.approx(0.02)
        for name in result.dtype.names:
            assert np.all(np.isfinite(result[name].astype(float))), (path, name)


def at(result, times):
    """The rows of `result` at `times` (the last row of each instant: after its events)."""
    t = result["time"]
    rows = [np.flatnonzero(np.isclose(t, x, rtol=0, atol=1e-12))[-1] for x in times]
    return result[rows]


@pytest.mark.parametrize("grasp", [False, True], ids=["free", "grasped"])
def test_model_exchange_agrees_with_the_co_simulation_rk4(plant_fmu, grasp):
    start = {**QUIET, "grasp": grasp}
    ref = cs(plant_fmu, start_values=start)
    got = me(plant_fmu, "CVode", start_values=start)
    times = ref["time"]
    mine = at(got, times)
    worst = max(np.max(np.abs(mine[n] - ref[n])) for n in ANGLES)
    assert worst < 1e-8, worst
    moved = max(np.ptp(ref[n]) for n in ANGLES)
    assert moved > 0.01, "the torques must move the arms"


def test_mass_step_is_a_time_event(plant_fmu):
    start = {**QUIET, "grasp": True, "load.t_mass": 0.123}
    got = me(plant_fmu, "CVode", stop_time=0.2, start_values=start, rtol=1e-8)
    t, m = got["time"], got["load.m"]
    first = t[np.flatnonzero(m == 2.0)[0]]
    assert first == 0.123
    assert np.all(m[t < 0.123] == 1.0)


def test_branch_switch_is_a_state_event(plant_fmu):
    # Grasped under these torques the filtered x-acceleration changes sign; the solver stops at
    # the zero crossing of the event indicator, where F1 and F2 swap roles (Eqs. (13)-(16)).
    start = {**QUIET, "grasp": True}
    got = me(plant_fmu, "CVode", start_values=start, rtol=1e-10)
    ax = got["load.ax"]
    crossings = np.flatnonzero(np.diff(np.sign(ax)) != 0)
    assert crossings.size > 0, "the scenario must switch branch"
    # At a located event the row before and after are at the same instant, a_x within the
    # solver's tolerance of 0.
    t = got["time"]
    events = np.flatnonzero(np.diff(t) == 0)
    assert events.size > 0
    assert min(abs(ax[i]) for i in events) < 1e-6


@pytest.mark.parametrize("fmi", sorted(facts.FMI))
def test_exactly_the_model_exchange_versions_declare_model_exchange(fmi):
    for name in (PLANT, CONTROLLER):
        md = read_model_description(str(locate(name, folder=facts.fmu_dir(fmi))))
        assert md.coSimulation is not None, name
        assert (md.modelExchange is not None) == (fmi in MODEL_EXCHANGE_VERSIONS), (fmi, name)
