"""The FMI 3.0 pair through fmpy's FMI 3.0 master against the FMI 2.0 pair: the paper's closed loop
for each law gives every output of both FMUs at every step bit for bit, through the master's raw
calls and through fmpy's wrappers; `python -m dualarm paper --fmi 3` prints the tables and draws
the figures of `--fmi 2`, and `run --fmi 3` gives the metrics of `run --fmi 2`."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import fmi_host as H
from dualarm import paper
from dualarm.cosim import versions
from dualarm.cosim.master import load_pair

LAWS = ["PID", "SMC", "SMC_sign"]


@pytest.fixture(scope="module")
def pairs(tmp_path_factory):
    """The closed loop of each FMI version, by version."""
    loops = {fmi: load_pair(str(tmp_path_factory.mktemp(f"fmi{fmi}")), fmi=fmi) for fmi in (2, 3)}
    assert loops[2].plant.api is versions.Fmi2 and loops[3].plant.api is versions.Fmi3
    return loops


def every_output(loop, law: str, calls: str = "raw"):
    """The paper's run of `law`, recording every Real output of both FMUs at every step."""
    run = next(r for r in paper.RUNS if r.name == law)
    return loop.run(plant_parameters=dict(run.plant), controller_parameters=run.controller_parameters(),
                    record_plant=H.real_outputs(loop.plant.md), record_controller=H.real_outputs(loop.controller.md),
                    calls=calls)


def differences(a, b) -> tuple[int, int]:
    """(values compared, values whose bits differ) of two runs, variable by variable."""
    assert sorted(a.values) == sorted(b.values)
    compared = differ = 0
    for name in [None, *a.values]:
        x, y = (a.time, b.time) if name is None else (a[name], b[name])
        assert x.shape == y.shape, name
        compared += x.size
        differ += int(np.count_nonzero(x.view(np.uint64) != y.view(np.uint64)))
    return compared, differ


def test_both_versions_have_the_same_outputs_and_parameters(pairs):
    for fmu in ("plant", "controller"):
        two, three = (getattr(pairs[v], fmu).md for v in (2, 3))
        assert H.real_outputs(three) == H.real_outputs(two)
        assert getattr(pairs[3], fmu).parameters() == getattr(pairs[2], fmu).parameters()
    assert pairs[3].laws == pairs[2].laws


@pytest.mark.parametrize("law", LAWS)
def test_fmi3_closed_loop_equals_fmi2_bit_for_bit(pairs, law, report):
    two, three = every_output(pairs[2], law), every_output(pairs[3], law)
    compared, differ = differences(two, three)
    report("FMI 3.0 against FMI 2.0", f"{compared} values compared ({len(two.values)} outputs x "
           f"{two.time.size} points, and the time), {differ} differ")
    assert two.time.size == round(paper.STOP_TIME / paper.STEP) + 1
    assert differ == 0
    assert two.plant_parameters == three.plant_parameters
    assert two.controller_parameters == three.controller_parameters


def test_fmi3_through_fmpys_wrappers_equals_fmi2_bit_for_bit(pairs, report):
    compared, differ = differences(every_output(pairs[2], "SMC"), every_output(pairs[3], "SMC", calls="fmpy"))
    report("FMI 3.0 (fmpy's wrappers) against FMI 2.0", f"{compared} values compared, {differ} differ")
    assert differ == 0


def test_a_pair_of_two_versions_is_refused(pairs):
    with pytest.raises(ValueError, match="a loop takes a pair of one version"):
        type(pairs[2])(pairs[2].plant, pairs[3].controller)


# --------------------------------------------------------------------------------------------
# The command line


def dualarm(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "dualarm", *map(str, args)], text=True,
                          capture_output=True, timeout=timeout)


def tables(stdout: str) -> str:
    """What the paper job prints from Table 1 to the chattering counts (without the timings)."""
    start = stdout.index("Table 1.")
    return stdout[start:stdout.index("\nwrote ", start)]


def test_paper_job_prints_the_same_tables_and_figures_on_either_version(tmp_path):
    printed, figures = {}, {}
    for fmi in (2, 3):
        out = tmp_path / f"fmi{fmi}"
        done = dualarm("paper", "--fmi", fmi, "--out", out, "--stop-time", 0.3, "--no-csv", "--jobs", 2)
        assert done.returncode == 0, done.stderr
        assert f"FMI {fmi} FMUs" in done.stdout
        printed[fmi] = tables(done.stdout)
        figures[fmi] = {p.name: p.read_bytes() for p in out.glob("*.png")}
    assert "Table 2." in printed[2] and "Residual squeeze" in printed[2]
    assert printed[3] == printed[2]
    assert len(figures[2]) > 5 and figures[3] == figures[2]


def test_run_gives_the_same_metrics_on_either_version(tmp_path):
    metrics = {}
    for fmi in (2, 3):
        out = tmp_path / f"fmi{fmi}"
        done = dualarm("run", "--fmi", fmi, "--set", "law=SMC_sign", "--stop-time", 0.05, "--no-animation",
                       "--out", out)
        assert done.returncode == 0, done.stderr
        metrics[fmi] = json.loads((out / "metrics.json").read_text())
    assert metrics[2]["status"] == "ok" and metrics[3] == metrics[2]


def test_sweep_gives_the_same_table_on_either_version(tmp_path):
    study = tmp_path / "pair.toml"
    study.write_text('[study]\nname = "pair"\nstop_time = 0.05\n[[case]]\nname = "PID"\nlaw = "PID"\n'
                     '[[case]]\nname = "SMC_sign"\nlaw = "SMC_sign"\n[seeds]\ncount = 2\n')
    tables = {}
    for fmi in (2, 3):
        out = tmp_path / f"fmi{fmi}"
        done = dualarm("sweep", study, "--fmi", fmi, "--workers", 0, "--no-progress", "--out", out)
        assert done.returncode == 0, done.stderr
        tables[fmi] = (out / "runs.csv").read_text()
    assert tables[2].count("\n") == 5 and tables[2].count(",ok,") == 4  # every run ok
    assert tables[3] == tables[2]


def test_a_refused_value_is_the_fmi3_runs_answer_with_the_fmus_message(tmp_path):
    done = dualarm("run", "--fmi", 3, "--set", "mu=-0.3", "--stop-time", 0.01, "--no-animation", "--out", tmp_path)
    assert done.returncode == 1
    assert "error: plant: fmi3ExitInitializationMode: " in done.stdout and "mu = -0.3" in done.stdout


def test_an_unknown_version_is_refused(tmp_path):
    done = dualarm("paper", "--fmi", 4, "--out", tmp_path)
    assert done.returncode == 2 and "--fmi" in done.stderr
