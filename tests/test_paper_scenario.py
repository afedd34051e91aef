"""The paper's scenario through our fmpy master: Tables 1-2 within tolerance, SMC better than PID,
errors under the paper's bounds, the residual squeeze, and SMC-sign's chattering."""

from __future__ import annotations

import numpy as np
import pytest

from dualarm import metrics, paper
from dualarm.cosim.master import load_pair


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    loop = load_pair(str(tmp_path_factory.mktemp("closed-loop")))
    results = {run.name: paper.simulate(loop, run) for run in paper.RUNS}
    return results, {name: metrics.measure(r) for name, r in results.items()}


@pytest.mark.parametrize("name", ["PID", "PID+20%", "PID-20%"])
def test_pid_ise_within_ten_percent_of_table_1(runs, name):
    _, metrics = runs
    ours = np.array(metrics[name].ise_e) / 1e-5
    theirs = np.array(paper.PAPER_ISE_E[name])
    assert np.all(np.abs(ours / theirs - 1) < 0.10), f"{name}: ours {ours}, paper {theirs}"


@pytest.mark.parametrize("gain", ["", "+20%", "-20%"])
def test_smc_tracks_better_than_pid_on_every_joint(runs, gain):
    _, metrics = runs
    smc, pid = np.array(metrics["SMC" + gain].ise_e), np.array(metrics["PID" + gain].ise_e)
    assert np.all(smc < pid), f"SMC{gain} {smc} vs PID{gain} {pid}"


@pytest.mark.parametrize("gain", ["", "+20%", "-20%"])
def test_smc_needs_no_more_torque_than_pid(runs, gain):
    _, metrics = runs
    smc, pid = np.array(metrics["SMC" + gain].ise_u), np.array(metrics["PID" + gain].ise_u)
    assert np.all(smc <= 1.02 * pid), f"SMC{gain} {smc} vs PID{gain} {pid}"


def test_largest_joint_errors_are_within_the_papers_bounds(runs):
    _, metrics = runs
    assert max(metrics["PID"].max_error_deg) < 0.6
    assert max(metrics["SMC"].max_error_deg) < 0.5


def test_residual_squeeze_is_the_weight_over_mu(runs):
    results, metrics = runs
    quiet = metrics["SMC_quiet"]
    assert quiet.residual_expected == pytest.approx(2.0 * 9.81 / 0.3)
    assert quiet.residual_force == pytest.approx(quiet.residual_expected, rel=0.005)
    # With disturbances the jittering load needs a little more squeeze on average, never less.
    noisy = metrics["SMC"]
    assert noisy.residual_expected <= noisy.residual_mean < 1.06 * noisy.residual_expected
    assert np.min(results["SMC"]["F1"] + results["SMC"]["F2"]) >= 0.0


def test_smc_sign_chatters_and_smc_does_not(runs):
    _, metrics = runs
    sign, smooth = np.array(metrics["SMC_sign"].torque_sign_changes), np.array(metrics["SMC"].torque_sign_changes)
    assert np.all(sign > 5 * smooth), f"SMC_sign {sign} vs SMC {smooth}"


def test_controller_integrals_match_the_recorded_signals(runs):
    """The controller's ise_e/ise_u outputs against sums over the recorded e and u (independent of
    the controller's own bookkeeping): ISE = sum over steps of x(t_k)^2 h, k = 1..N."""
    results, _ = runs
    r = results["PID"]
    h = r.time[1] - r.time[0]
    for j in range(1, 5):
        assert r[f"ise_e[{j}]"][-1] == pytest.approx(np.sum(r[f"e[{j}]"][1:] ** 2) * h, rel=1e-9)
        assert r[f"ise_u[{j}]"][-1] == pytest.approx(np.sum(r[f"u[{j}]"][1:] ** 2) * h, rel=1e-9)


def test_grasp_and_mass_step_happen_when_the_paper_says(runs):
    results, _ = runs
    r = results["SMC"]
    held = r["F1"] > 0
    assert r.time[np.argmax(held)] == pytest.approx(2.0 + (r.time[1] - r.time[0]), abs=1e-9)
    assert r["load.m"][r.time < 2.1 - 1e-9].max() == 1.0
    assert r["load.m"][r.time >= 2.1 - 1e-9].min() == 2.0
    # The load reaches its target: (0.5, 1.75) within a millimetre.
    assert abs(r["load.x"][-1] - 0.5) < 1e-3 and abs(r["load.y"][-1] - 1.75) < 1e-3
