"""The native master (the Rust host as the extension module dualarm_native) against the fmpy master: the same results to the bit.

A slice of the shipped robustness study (every 30th of its 300 runs: PID, SMC and SMC-sign over
seeds) through both masters, in both FMI versions, with every Real output of both FMUs compared at
every communication point; the same check made to fail by one ulp of one parameter; a value the
FMU refuses and a grid that does not fit giving the same status, with the FMU's own words, on both; and a
sweep on the native master writing the same table as on fmpy. `python -m dualarm.studies.agree
studies/robustness.toml --fmi 2|3` is the whole study.
"""

from __future__ import annotations

import math
import os
import tempfile

import numpy as np
import pytest

from dualarm import metrics
from dualarm.cosim import native
from dualarm.cosim.master import cleanup, load_pair
from dualarm.studies import agree, engine, scenario, study
from dualarm.studies.params import Names
from dualarm.studies.store import Store

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBUSTNESS = os.path.join(ROOT, "studies", "robustness.toml")
SHORT = 0.05

pytestmark = pytest.mark.skipif(not native.available(), reason="the extension dualarm_native is not installed")


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def pair(request):
    loop = load_pair(tempfile.mkdtemp(prefix="dualarm-native-"), fmi=request.param)
    yield loop, native.NativeLoop(loop)
    cleanup(loop)


@pytest.mark.parametrize("fmi", [2, 3])
def test_a_slice_of_the_robustness_study_is_the_same_to_the_bit_on_both_masters(fmi):
    found = agree.compare(ROBUSTNESS, fmi=fmi, runs=10, every=30, jobs=2)
    assert len(found) == 10
    assert {k: v for k, v in found.items() if v} == {}


def test_the_check_fails_when_one_parameter_of_the_native_run_moves_by_one_ulp(pair):
    loop, _ = pair
    mu = loop.plant.parameters()["mu"]
    found = agree.compare(ROBUSTNESS, fmi=int(loop.plant.md.fmiVersion[0]), runs=1, jobs=0,
                          perturb={"mu": math.nextafter(mu, math.inf)})
    (diffs,) = found.values()
    assert diffs, "one ulp of mu must move some output"
    assert all(" at row " in d for d in diffs)


def outcome(loop, plant, controller, stop_time=SHORT):
    return scenario.simulate(loop, plant, controller, stop_time, 1e-4, metrics.NEEDS_PLANT, metrics.NEEDS_CONTROLLER)


@pytest.mark.parametrize("plant, controller, says", [
    ({"mu": -1.0}, {"law": 2}, "mu = -1 is invalid"),
    ({}, {"law": 0}, "law = 0 is not an item"),
])
def test_a_refused_value_is_the_same_status_with_the_fmus_words_on_both(pair, plant, controller, says):
    loop, nat = pair
    a, b = outcome(loop, plant, controller), outcome(nat, plant, controller)
    assert a.result is None and a.status.startswith("error: ")
    assert says in a.status
    assert b.status == a.status


def test_a_grid_that_does_not_fit_is_the_same_status_on_both(pair):
    loop, nat = pair
    a, b = outcome(loop, {}, {"law": 2}, stop_time=SHORT + 0.3e-4), outcome(nat, {}, {"law": 2}, stop_time=SHORT + 0.3e-4)
    assert a.status.startswith("error: ValueError")
    assert b.status == a.status


def test_a_native_result_has_the_fmpy_results_parameters_and_recordings(pair):
    loop, nat = pair
    a, b = (m.run(stop_time=SHORT, controller_parameters={"law": 3}, record_plant=["load.x"]) for m in (loop, nat))
    assert a.plant_parameters == b.plant_parameters and a.controller_parameters == b.controller_parameters
    assert list(a.values) == list(b.values) and a.time.tobytes() == b.time.tobytes()
    for name in a.values:
        assert np.array_equal(a[name], b[name]), name
    assert b["load.x"].shape == (round(SHORT / 1e-4) + 1,)


def test_a_sweep_on_the_native_master_writes_the_fmpy_sweeps_table(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(f'[study]\nname = "s"\nstop_time = {SHORT}\n[grid]\nmu = [0.3, -1.0, 0.4]\n[seeds]\ncount = 3\n')
    s = study.load(path)
    names = Names.packaged(2)
    specs = s.runs()
    tables = []
    for master, batch in (("fmpy", None), ("native", 4)):
        store = Store(tmp_path / master)
        engine.run(specs, [r.payload(names) for r in specs], store, master=master, batch=batch)
        tables.append(store.table(specs, store.read()))
    assert len(tables[1]) == 9 and (tables[1]["status"] != "ok").sum() == 3
    assert tables[0].to_csv(float_format="%.17g") == tables[1].to_csv(float_format="%.17g")
