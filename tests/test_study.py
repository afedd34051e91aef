"""Study files, parameter names and runs one after another in this process (no dask): the combinations,
the bad inputs of each kind with their messages, and a refused value as one run's status."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from dualarm import metrics
from dualarm.studies import engine, study
from dualarm.studies.params import Names, ParameterError
from dualarm.studies.scenario import Scenario, parse_sets
from dualarm.studies.store import Store, StoreError
from dualarm.studies.tomlfile import FileError

SHORT = 0.1  # s: long enough for the controller's first steps, short enough for many runs


@pytest.fixture(scope="module")
def names():
    return Names.packaged()


def write(tmp_path, text, name="study.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def small(tmp_path, extra=""):
    return write(tmp_path, f"""\
        [study]
        name = "small"
        stop_time = {SHORT}
        [[case]]
        name = "PID"
        law = "PID"
        [[case]]
        name = "SMC"
        law = "SMC"
        [case.grid]
        Gamma = [500.0, 2000.0]
        [seeds]
        first = 3
        count = 2
        """ + extra)


def test_combinations_are_cases_then_grid_then_seeds_with_stable_ids(tmp_path, names):
    s = study.load(small(tmp_path))
    s.check(names)
    runs = s.runs()
    assert [r.case for r in runs] == ["PID"] * 2 + ["SMC"] * 4
    assert [r.coords for r in runs[2:]] == [{"Gamma": g, "noise.seed": n} for g in (500.0, 2000.0) for n in (3, 4)]
    assert [r.run_id for r in runs] == [f"small-{i:04d}" for i in range(6)]
    assert runs[3].values == {"law": "SMC", "Gamma": 500.0, "noise.seed": 4}
    # The keys tell runs apart by what they compute, and a second reading gives the same ones.
    assert len({r.key() for r in runs}) == 6
    assert [r.key() for r in study.load(small(tmp_path)).runs()] == [r.key() for r in runs]


def test_random_draws_are_seeded_distinct_within_their_bounds_and_reach_the_runs(tmp_path, names):
    extra = '[random]\ndraws = 4\nseed = 11\nmu = { dist = "uniform", low = 0.2, high = 0.5 }\n'
    first, again = study.load(small(tmp_path, extra)), study.load(small(tmp_path, extra))
    draws = first.random["mu"]
    assert draws == again.random["mu"] and len(draws) == 4
    # numpy's generator of that seed, so a study file keeps its draws; four different values.
    assert draws == np.random.default_rng(11).uniform(0.2, 0.5, 4).tolist()
    assert len(set(draws)) == 4 and all(0.2 <= v <= 0.5 for v in draws)
    other = study.load(small(tmp_path, extra.replace("seed = 11", "seed = 12"))).random["mu"]
    assert len(other) == 4 and set(other).isdisjoint(draws)
    # Each draw is the plant's mu in every combination of the other axes: 2 PID runs (seeds) and
    # 4 SMC runs (Gamma x seeds), in the payload a worker gets.
    runs = first.runs()
    assert len(runs) == 4 * 6
    for d in draws:
        mine = [r for r in runs if r.coords["mu"] == d]
        assert len(mine) == 6 and {r.case for r in mine} == {"PID", "SMC"}
        assert [r.payload(names)["plant"]["mu"] for r in mine] == [d] * 6


def test_a_law_runs_at_its_paper_gain_unless_the_scenario_sets_it(names):
    _, controller = Scenario({"law": "SMC_sign"}).resolve(names)
    assert [controller[f"Gamma[{j}]"] for j in range(1, 5)] == [70.0] * 4
    _, controller = Scenario({"law": "SMC_sign", "Gamma[2]": 5.0}).resolve(names)
    assert controller["Gamma[2]"] == 5.0 and controller["Gamma[1]"] == 70.0


def test_names_reach_either_fmu_and_ambiguous_ones_must_say_which(names):
    plant, controller = names.split({"mu": 0.4, "law": "PID", "plant.d2": 1.1, "Kp": 2.0})
    assert plant == {"mu": 0.4, "d2": 1.1}
    assert controller["law"] == next(int(i.value) for i in names.controller["law"].declaredType.items if i.name == "PID")
    assert [controller[f"Kp[{j}]"] for j in range(1, 5)] == [2.0] * 4
    with pytest.raises(ParameterError, match=r"both FMUs: write plant\.d2 .* or controller\.d2"):
        names.split({"d2": 1.0})
    with pytest.raises(ParameterError, match=r"unknown parameter 'Gama'; closest: Gamma"):
        names.split({"Gama": 1.0})
    assert parse_sets(["law=SMC", "mu=0.25", "noise.seed=7"]) == {"law": "SMC", "mu": 0.25, "noise.seed": 7}


@pytest.mark.parametrize("text, line, key, says", [
    ('[study]\nname = "x"\nstop_time = = 1\n', 3, None, "not valid TOML"),
    ('[study]\nname = "x"\nstoptime = 1.0\n', 3, "study.stoptime", "unknown key"),
    ('[study]\nname = "x"\n[[case]]\nname = "a"\n[[case]]\nname = "b"\nlaw = "SMC"\nGama = 3.0\n', 8,
     "case[1].Gama", "closest: Gamma"),
    ('[study]\nname = "x"\n\n[grid]\nmu = ["high"]\n', 5, "grid.mu", "mu = 'high'"),
    ('[study]\nname = "x"\n[[case]]\nname = "a"\nlaw = "LQR"\n', 5, "case[0].law", "items: PID, SMC, SMC_sign"),
    ('[study]\nname = "x"\n[random]\ndraws = 3\nseed = 1\nmu = { dist = "gauss", mean = 0.3 }\n', 6,
     "random.mu", "dist = 'gauss'"),
    ('[study]\nname = "x"\n[seeds]\ncount = -2\n', 4, "seeds.count", "positive integer"),
    ('[studdy]\nname = "x"\n', 1, "studdy", "unknown table"),
    ('[study]\nname = "x"\n[report]\nmetrics = ["max_eror_deg"]\n', 4, "report.metrics", "closest: max_error_deg"),
])
def test_a_bad_study_file_names_the_line_and_the_key(tmp_path, names, text, line, key, says):
    path = write(tmp_path, text)
    with pytest.raises(FileError) as caught:
        study.load(path).check(names)
    e = caught.value
    assert (e.line, e.key) == (line, key), str(e)
    assert says in str(e) and str(e).startswith(f"{path}:{line}: ")


def test_a_refused_value_is_that_runs_status_and_the_others_go_on(tmp_path, names):
    path = write(tmp_path, f'[study]\nname = "refused"\nstop_time = {SHORT}\n[grid]\nmu = [0.3, -1.0, 0.4]\n')
    s = study.load(path)
    s.check(names)  # a negative mu is a Real: only the FMU knows it is refused
    specs = s.runs()
    store = Store(tmp_path / "out")
    engine.run(specs, [r.payload(names) for r in specs], store)
    table = store.table(specs, store.read())
    assert list(table["status"]) == ["ok", table["status"][1], "ok"]
    assert table["status"][1].startswith("error: plant: fmi2ExitInitializationMode")
    assert "mu = -1 is invalid" in table["status"][1]
    assert table["ise_e[1]"].notna().tolist() == [True, False, True]


def test_a_folder_with_runs_needs_resume_and_refuses_another_study(tmp_path, names):
    s = study.load(small(tmp_path))
    specs = s.runs()[:2]
    store = Store(tmp_path / "out")
    engine.run(specs, [r.payload(names) for r in specs], store)
    with pytest.raises(StoreError, match="--resume"):
        store.finished(s.runs(), resume=False)
    assert set(store.finished(s.runs(), resume=True)) == {r.run_id for r in specs}
    changed = study.load(small(tmp_path, '[parameters]\n"load.m1" = 3.0\n'))
    with pytest.raises(StoreError, match="not a run of this study"):
        store.finished(changed.runs(), resume=True)


def test_a_rows_metrics_come_from_its_own_parameters(tmp_path, names):
    path = write(tmp_path, '[study]\nname = "own"\nstop_time = 2.2\n[grid]\nmu = [0.25, 0.5]\n[parameters]\n'
                 '"load.m1" = 3.0\n"noise.sigma" = 0.0\n')
    s = study.load(path)
    specs = s.runs()
    store = Store(tmp_path / "out")
    engine.run(specs, [r.payload(names) for r in specs], store)
    table = store.table(specs, store.read())
    # At 2.2 s the load has the second mass (the step is at 2.1 s): m g / mu with each run's mu.
    assert table["weight_over_mu"].tolist() == pytest.approx([3.0 * 9.81 / 0.25, 3.0 * 9.81 / 0.5])
    assert set(metrics.COLUMNS) <= set(table.columns)
