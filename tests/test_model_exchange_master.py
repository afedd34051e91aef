"""The FMUs as Model Exchange, in the FMI versions whose FMUs declare it (conftest.MODEL_EXCHANGE_VERSIONS): fmpy simulates each alone with CVODE and with Euler, and the Model Exchange master closes the paper's loop as the Co-Simulation master does.

Independent truths: the Co-Simulation FMUs (the plant's own fixed-step RK4 at h_max = 1e-4 s,
the controller's laws at each communication step), run by fmpy and by the CS master. The ME
master with fixed-step RK4 at the same step integrates with the method and the grid of the CS
plant, so the two agree to rounding; with CVODE they agree to the CS plant's RK4 error. The
whole 5 s scenario is the command `python -m dualarm paper --interface me` (BENCHMARKS.md); here
a short stretch of it, so that CI stays cheap.
"""

from __future__ import annotations

import subprocess
import sys

import fmpy
import numpy as np
import pytest

from conftest import MODEL_EXCHANGE_VERSIONS, locate
from dualarm import facts, metrics, paper
from dualarm.cosim.fmus import CONTROLLER, PLANT
from dualarm.cosim.master import cleanup, load_pair
from dualarm.cosim.model_exchange import ModelExchangeLoop
from dualarm.cosim.wiring import JOINTS

VERSIONS = MODEL_EXCHANGE_VERSIONS
THETA = [f"theta[{j}]" for j in JOINTS]
QUIET = {"noise.sigma": 0.0}


@pytest.fixture(scope="module")
def loops(tmp_path_factory):
    made = {fmi: load_pair(str(tmp_path_factory.mktemp(f"me{fmi}")), fmi=fmi) for fmi in VERSIONS}
    yield made
    for loop in made.values():
        cleanup(loop)


# fmpy's simulate_fmu alone, as Model Exchange against Co-Simulation.

def simulate(fmi, name, fmi_type, output_interval=1e-3, **options):
    """fmpy's simulate_fmu over 50 ms; for Co-Simulation the output interval is the
    communication step."""
    path = str(locate(name, folder=facts.fmu_dir(fmi)))
    md = fmpy.read_model_description(path)
    assert md.modelExchange is not None, f"{path} declares no <ModelExchange>"
    assert md.coSimulation is not None, f"{path} declares no <CoSimulation>"
    return fmpy.simulate_fmu(path, fmi_type=fmi_type, stop_time=0.05, output_interval=output_interval, **options)


@pytest.mark.parametrize("fmi", VERSIONS)
@pytest.mark.parametrize("solver, step, tolerance", [("CVode", None, 1e-9), ("Euler", 1e-5, 1e-5)])
def test_fmpy_runs_the_plant_alone_as_model_exchange_close_to_co_simulation(fmi, solver, step, tolerance):
    # The default disturbances (10 N m, a new sample each ms) move the free arms: the angles
    # change by about 1e-3 rad over the 50 ms. CVODE at rtol 1e-9 gives the CS plant's
    # RK4 result (8e-11 rad apart when measured); Euler at 1e-5 s its first-order error (3.6e-6).
    options = {"solver": solver, "relative_tolerance": 1e-9} if solver == "CVode" else {"solver": solver,
                                                                                          "step_size": step}
    me = simulate(fmi, PLANT, "ModelExchange", output=THETA, output_interval=1e-4, **options)
    cs = simulate(fmi, PLANT, "CoSimulation", output=THETA, output_interval=1e-4)
    for name in THETA:
        x = np.interp(cs["time"], me["time"], me[name])
        assert np.ptp(cs[name]) > 1e-4, f"{name} does not move: the comparison would show nothing"
        assert np.max(np.abs(x - cs[name])) < tolerance, name


@pytest.mark.parametrize("fmi", VERSIONS)
@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_fmpy_runs_the_controller_alone_as_model_exchange(fmi, solver):
    # Without its measurements wired, the controller still computes its references, errors and
    # torques at its sample events: the same as the CS controller at its communication points.
    outputs = [f"theta_ref[{j}]" for j in JOINTS] + [f"u[{j}]" for j in JOINTS]
    me = simulate(fmi, CONTROLLER, "ModelExchange", output=outputs, solver=solver, step_size=1e-4,
                  output_interval=1e-4)
    cs = simulate(fmi, CONTROLLER, "CoSimulation", output=outputs, output_interval=1e-4)
    assert np.all(np.isfinite([me[n] for n in outputs]))
    # fmpy records an event's instant twice, before and after it: the last row is after it.
    at = np.searchsorted(me["time"], cs["time"], side="right") - 1
    assert np.allclose(me["time"][at], cs["time"], rtol=0, atol=1e-12)
    for name in outputs:
        assert np.allclose(me[name][at], cs[name], rtol=1e-9, atol=1e-9), name


# The closed loop: the ME master against the CS master.

def paper_run(loop, law, stop_time):
    run = next(r for r in paper.RUNS if r.name == law)
    return paper.simulate(loop, run, stop_time, paper.STEP)


@pytest.mark.parametrize("fmi", VERSIONS)
def test_me_with_the_cs_plants_rk4_reproduces_the_cs_loop(loops, fmi):
    # Same method, same step, same grid, same held torques: only rounding differs (the CS
    # plant moves its poses by angle differences, the ME plant evaluates them from the angles).
    stop = 0.2
    cs = paper_run(loops[fmi], "PID", stop)
    me_loop = ModelExchangeLoop(loops[fmi], solver="rk4", solver_step=paper.STEP)
    me = paper_run(me_loop, "PID", stop)
    assert np.array_equal(me.time, cs.time)
    assert sorted(me.values) == sorted(cs.values)
    for name in THETA:
        assert np.max(np.abs(me[name] - cs[name])) < 1e-11, name
    assert me_loop.stats["sample events"] == round(stop / paper.STEP)


@pytest.mark.parametrize("fmi", VERSIONS)
@pytest.mark.parametrize("law", ["PID", "SMC"])
def test_me_with_cvode_follows_the_cs_loop_and_gives_its_figures_of_merit(loops, fmi, law):
    # 0.3 s of the paper's run (the whole 5 s: BENCHMARKS.md). The target: the joint angles
    # within 1e-6 rad at every sample, every ISE within 1 % (the tables' cells).
    stop = 0.3
    cs = paper_run(loops[fmi], law, stop)
    me_loop = ModelExchangeLoop(loops[fmi], solver="cvode", rtol=1e-10)
    me = paper_run(me_loop, law, stop)
    for name in THETA:
        assert np.max(np.abs(me[name] - cs[name])) < 1e-6, name
    a, b = metrics.measure(me), metrics.measure(cs)
    for key in ("ise_e", "ise_u"):
        assert np.allclose(getattr(a, key), getattr(b, key), rtol=0.01), key
    assert me_loop.stats["steps"] > 0 and me_loop.stats["evaluations"] > me_loop.stats["steps"]
    assert me_loop.stats["jacobians"] > 0


@pytest.mark.parametrize("fmi", VERSIONS)
def test_cvode_with_the_plants_jacobian_agrees_with_cvode_by_finite_differences(loops, fmi):
    # The Newton Jacobian changes the iteration, not the solution: both within CVODE's tolerance.
    stop = 0.05
    runs = {}
    for jacobian in ("exact", "fd"):
        me_loop = ModelExchangeLoop(loops[fmi], solver="cvode", rtol=1e-10, jacobian=jacobian)
        runs[jacobian] = paper_run(me_loop, "SMC", stop)
        assert me_loop.stats["jacobians"] > 0, jacobian
    for name in THETA:
        assert np.max(np.abs(runs["exact"][name] - runs["fd"][name])) < 1e-9, name
    with pytest.raises(ValueError, match="jacobian"):
        ModelExchangeLoop(loops[fmi], jacobian="secant")


def tables(out: str) -> str:
    """The printed tables and figures of merit of a paper job: its output from Table 1 on, without
    the paths written and the time taken."""
    text = out[out.index("Table 1."):]
    return "\n".join(line for line in text.splitlines() if not line.startswith(("wrote ", "total ")))


@pytest.mark.parametrize("fmi", VERSIONS)
def test_the_paper_job_as_model_exchange_prints_the_tables_of_co_simulation(tmp_path, fmi):
    # 0.05 s of each of the eight runs, both ways, through the command line.
    def job(*args):
        done = subprocess.run([sys.executable, "-m", "dualarm", "paper", "--stop-time", "0.05", "--no-csv",
                               "--jobs", "2", "--fmi", str(fmi), *args],
                              capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        return done.stdout

    cs = job("--out", str(tmp_path / "cs"))
    me = job("--out", str(tmp_path / "me"), "--interface", "me")
    assert "as Model Exchange" in me and "as Co-Simulation" in cs
    assert tables(me) == tables(cs)
    assert (tmp_path / "me" / "fig11_torques.png").is_file()
