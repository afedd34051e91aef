"""The paper's scenario through our fmpy master: every figure of the job equal to the committed
baseline (tests/paper_baseline.py), Table 1's PID rows and Table 2 against the paper's values, SMC
better than PID, errors under the paper's bounds, the residual squeeze, and SMC-sign's chattering."""

from __future__ import annotations

import numpy as np
import pytest

import paper_baseline
from dualarm import paper
from dualarm.metrics import measure
from dualarm.cosim.master import load_pair


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    simulated = paper_baseline.simulate_all(str(tmp_path_factory.mktemp("closed-loop")))
    return ({name: r for name, (r, _) in simulated.items()},
            {name: m for name, (_, m) in simulated.items()})


def test_every_figure_of_the_job_equals_the_committed_baseline_bit_for_bit(runs):
    """Every figure `metrics.measure` gives for the eight runs (both tables, the largest errors, the
    squeezes, m g / mu, the chattering counts) against tests/data/paper_baseline.json, exactly.

    Exact because the run is deterministic: the same FMUs give the same bits on every run, every
    platform (test_windows_wine.py, test_aarch64_qemu.py) and both FMI versions
    (test_versions_agree.py), the master's arithmetic is numpy's float64 sums in a fixed order. Were
    it not, the tolerance would come from that spread, rounding at about 1e-15 relative per step over
    50,000 steps, say rel 1e-9 on the tables' cells. What it must catch moves them by more: a 2 %
    plant damping moves 136 of the figures, ISE(e) by about 4 %; the controller's reference one
    sample (1e-4 s) late moves 123, the tables' cells by 1e-7 to 7e-6 relative (the squeezes by as
    little as 4e-16, so only the exact comparison sees those).

    A change of the results that is meant: `python tests/paper_baseline.py
    --write`, and commit the file with the change."""
    _, metrics = runs
    differences = paper_baseline.differences(paper_baseline.read(), metrics)
    assert not differences, "\n".join(differences)


def test_the_fmus_own_defaults_run_the_papers_smc(runs, tmp_path):
    """Both FMUs at their start values, nothing set, give the SMC run of the job bit for bit: the
    controller's defaults are the paper's SMC (law, Gamma and the other gains), the plant's the
    paper's plant. The job sets the law and the gain it scales, so the baseline alone would not
    see a changed default of those."""
    result = load_pair(str(tmp_path)).run(record_plant=paper.PLANT_RECORD,
                                          record_controller=paper.CONTROLLER_RECORD)
    _, metrics = runs
    differences = paper_baseline.differences({"SMC": paper_baseline.figures(metrics["SMC"])},
                                             {"SMC": measure(result)})
    assert not differences, "\n".join(differences)


# Ours against the paper: each PID cell of Table 1 is within 3.8 % of the paper's (joint 2 of
# PID-20 % the farthest, 3.83 % below); 4 % holds them there. Any drift at all shows in the
# baseline; this says how far from the paper we are.
PID_TABLE_1 = 0.04


@pytest.mark.parametrize("name", ["PID", "PID+20%", "PID-20%"])
def test_pid_ise_within_four_percent_of_table_1(runs, name):
    _, metrics = runs
    ours = np.array(metrics[name].ise_e) / 1e-5
    theirs = np.array(paper.PAPER_ISE_E[name])
    assert np.all(np.abs(ours / theirs - 1) < PID_TABLE_1), f"{name}: ours {ours}, paper {theirs}"


# Table 2 (ISE of the torques): every cell of the six rows is 1.6-7.6 % below the paper's (joint 2
# the farthest, 7.64 % for PID+20 %); 8 % holds them there.
TABLE_2 = 0.08


@pytest.mark.parametrize("name", list(paper.PAPER_ISE_U))
def test_torque_ise_within_table_2(runs, name):
    _, metrics = runs
    ours = np.array(metrics[name].ise_u) / 1e4
    theirs = np.array(paper.PAPER_ISE_U[name])
    assert np.all(np.abs(ours / theirs - 1) < TABLE_2), f"{name}: ours {ours}, paper {theirs}"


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


# Without disturbances the load comes to rest and the squeeze is m g / mu: ours is 2.3e-7 above it
# at 5 s (the last of the settling), held within 3e-7.
QUIET_SQUEEZE = 3e-7


def test_residual_squeeze_is_the_weight_over_mu(runs):
    results, metrics = runs
    quiet = metrics["SMC_quiet"]
    assert quiet.residual_expected == pytest.approx(2.0 * 9.81 / 0.3, rel=1e-15)
    assert quiet.residual_force == pytest.approx(quiet.residual_expected, rel=QUIET_SQUEEZE)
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
