"""The command line as a user runs it: `paper` by default, `run` with its outputs, bad input answered
before any run, and a sweep interrupted with SIGINT whose --resume completes it with no duplicate."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest


def dualarm(*args, cwd=None, **kwargs):
    return subprocess.Popen([sys.executable, "-m", "dualarm", *map(str, args)], cwd=cwd, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kwargs)


def finish(process, timeout=300):
    out, err = process.communicate(timeout=timeout)
    return process.returncode, out, err


def test_without_a_command_it_runs_the_paper_job(tmp_path):
    code, out, err = finish(dualarm("--out", tmp_path, "--stop-time", 0.05, "--no-csv", "--jobs", 2))
    assert code == 0, err
    assert "Table 1. ISE of the joint errors" in out and "Table 2." in out
    assert "[8/8] " in out  # the progress line of the last of the eight runs
    assert (tmp_path / "fig11_torques.png").is_file()


def test_run_writes_outputs_metrics_figures_and_the_animation(tmp_path):
    scenario = tmp_path / "scenario.toml"
    scenario.write_text('[scenario]\nstop_time = 0.2\n[parameters]\nlaw = "PID"\n"load.m1" = 3.0\n')
    code, out, err = finish(dualarm("run", scenario, "--set", "mu=0.4", "--out", tmp_path / "out"))
    assert code == 0, err
    outputs = pd.read_parquet(tmp_path / "out" / "outputs.parquet")
    assert len(outputs) == 2001 and {"time", "theta[1]", "F1", "ise_e[4]", "u[4]"} <= set(outputs.columns)
    assert pd.read_csv(tmp_path / "out" / "outputs.csv")["theta[1]"].tolist() == outputs["theta[1]"].tolist()
    assert json.loads((tmp_path / "out" / "metrics.json").read_text())["status"] == "ok"
    for name in ("fig8_joint_errors.png", "fig11_torques.png", "animation.gif"):
        assert (tmp_path / "out" / name).stat().st_size > 1000, name


@pytest.mark.parametrize("args, says", [
    (["run", "--set", "Gama=3"], "error: unknown parameter 'Gama'; closest: Gamma"),
    (["run", "--set", "d1=0.3"], "'d1' is a parameter of both FMUs: write plant.d1"),
    (["run", "--set", "law=LQR"], "law has no item 'LQR' (items: PID, SMC, SMC_sign)"),
])
def test_bad_input_is_answered_before_any_run(tmp_path, args, says):
    code, out, err = finish(dualarm(*args, "--out", tmp_path / "out"))
    assert code == 2 and says in err, err
    assert not (tmp_path / "out").exists()


def test_a_refused_value_is_the_runs_answer_with_the_fmus_message(tmp_path):
    code, out, err = finish(dualarm("run", "--set", "mu=-0.3", "--stop-time", 0.01, "--out", tmp_path))
    assert code == 1
    assert "error: plant: fmi2ExitInitializationMode: invalid parameters: mu = -0.3 is invalid" in out
    assert json.loads((tmp_path / "metrics.json").read_text())["status"].startswith("error: plant:")


def test_a_malformed_study_names_the_line_and_the_key_and_runs_nothing(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[study]\nname = "bad"\n[[case]]\nname = "a"\nlaw = "SMC"\n"load.mm" = 2.0\n')
    code, out, err = finish(dualarm("sweep", path, "--out", tmp_path / "out"))
    assert code == 2
    assert f"{path}:6: case[0].load.mm: unknown parameter 'load.mm'; closest: load.m1, load.m0" in err
    assert not (tmp_path / "out").exists()


def test_an_interrupted_sweep_keeps_its_runs_and_resume_completes_it_without_duplicates(tmp_path):
    # Whole 5 s runs: on the native master a 0.5 s run takes milliseconds, and the sixty of them
    # could end between the third result on disk and the interrupt.
    path = tmp_path / "sixty.toml"
    path.write_text('[study]\nname = "sixty"\nstop_time = 5.0\n[[case]]\nname = "PID"\nlaw = "PID"\n'
                    '[[case]]\nname = "SMC"\nlaw = "SMC"\n[seeds]\ncount = 30\n')
    out = tmp_path / "out"
    runs = out / "runs"
    sweep = dualarm("sweep", path, "--out", out, "--workers", 2, "--no-progress")
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and sweep.poll() is None:
        if runs.is_dir() and len(list(runs.glob("*.json"))) >= 3:
            break
        time.sleep(0.02)
    sweep.send_signal(signal.SIGINT)
    code, _, err = finish(sweep)
    assert code == 130, err
    assert "the finished runs are on disk (--resume runs the rest)" in err
    kept = {p.name: p.read_bytes() for p in runs.glob("*.json")}
    assert 3 <= len(kept) < 60, "the interrupt came after the study had finished"
    assert all(json.loads(data)["row"]["status"] == "ok" for data in kept.values())
    assert not list(runs.glob("*.partial"))

    code, stdout, err = finish(dualarm("sweep", path, "--out", out, "--workers", 2, "--no-progress"))
    assert code == 2 and "--resume" in err  # finished runs are never silently run again
    code, stdout, err = finish(dualarm("sweep", path, "--out", out, "--workers", 2, "--resume", "--no-progress"))
    assert code == 0, err
    assert f"{len(kept)} on disk, {60 - len(kept)} to run" in stdout
    # The runs of the first attempt were not run again, and each run is in the table once.
    assert {p.name: p.read_bytes() for p in runs.glob("*.json") if p.name in kept} == kept
    table = pd.read_parquet(out / "runs.parquet")
    assert table["run_id"].tolist() == [f"sixty-{i:04d}" for i in range(60)]
    assert (table["status"] == "ok").all()
