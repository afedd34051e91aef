"""Studies on a real dask.distributed cluster of two worker processes on this machine: the same table as
serial runs bit for bit, a worker killed mid-study, a cluster whose workers get everything from the
client, and a refused value as one run's status."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pandas as pd
import pytest

import dualarm
from dualarm.studies import engine, study
from dualarm.studies.params import Names
from dualarm.studies.store import Store

STUDY = """\
[study]
name = "twenty"
stop_time = {stop_time}
[[case]]
name = "PID"
law = "PID"
[case.grid]
Kp = [2e4, 4e4]
[[case]]
name = "SMC"
law = "SMC"
[case.grid]
Gamma = [300.0, 3000.0]
[random]
draws = 1
seed = 5
"lambda" = {{ dist = "uniform", low = 1.5, high = 3.0 }}
[seeds]
first = 10
count = 5
"""


@pytest.fixture(scope="module")
def names():
    return Names.packaged()


@pytest.fixture(scope="module")
def client():
    with engine.connect(workers=2) as c:
        yield c


def twenty(tmp_path, stop_time=0.1):
    path = tmp_path / "twenty.toml"
    path.write_text(STUDY.format(stop_time=stop_time))
    s = study.load(path)
    return s, s.runs()


def run_into(folder, specs, names, client=None, on_record=None):
    store = Store(folder)
    lost = engine.run(specs, [r.payload(names) for r in specs], store, client=client, on_record=on_record)
    return store, lost


@pytest.fixture(scope="module")
def serial_table(tmp_path_factory, names):
    """The twenty runs of 0.5 s one after another in this process."""
    tmp = tmp_path_factory.mktemp("serial")
    _, specs = twenty(tmp, 0.5)
    store, _ = run_into(tmp / "out", specs, names)
    return store.table(specs, store.read())


def test_twenty_runs_on_two_workers_equal_the_serial_runs_bit_for_bit(tmp_path, names, client, serial_table):
    assert len(client.scheduler_info()["workers"]) == 2
    _, specs = twenty(tmp_path, 0.5)
    assert len(specs) == 20
    store, lost = run_into(tmp_path / "out", specs, names, client)
    records = store.read()
    table = store.table(specs, records)
    assert lost == []
    assert (table["status"] == "ok").all()
    pd.testing.assert_frame_equal(table, serial_table, check_exact=True)
    # The runs really went to the workers (their records say where each ran).
    assert {r["worker"] for r in records.values()} <= set(client.scheduler_info()["workers"])


def test_a_worker_killed_mid_study_and_every_run_still_done_exactly_once(tmp_path, names, client, serial_table):
    _, specs = twenty(tmp_path, 0.5)
    pids = client.run(os.getpid)
    victim_address, victim = min(pids.items(), key=lambda item: item[1])
    seen, in_flight = [], []

    def kill_after_three(record):
        seen.append(record["run_id"])
        if len(seen) == 3:
            # The runs the scheduler has on the victim at the kill (one runs, more may wait):
            # run ids, from the task keys "<run_id>-<key>".
            keys = client.processing(workers=[victim_address])[victim_address]
            in_flight.extend(str(k).rsplit("-", 1)[0] for k in keys)
            os.kill(victim, signal.SIGKILL)

    store, lost = run_into(tmp_path / "out", specs, names, client, kill_after_three)
    assert lost == []
    with pytest.raises(ProcessLookupError):
        os.kill(victim, 0)
    assert sorted(seen) == sorted(r.run_id for r in specs)  # each arrived once
    # The victim had a run in flight when it died, and each such run was done again elsewhere:
    # its record comes from another worker (the survivor, or the victim's replacement, which
    # its nanny starts at another address).
    records = store.read()
    assert in_flight, "the victim had no run in flight when it was killed"
    redone_on = {records[run_id]["worker"] for run_id in in_flight}
    assert victim_address not in redone_on, redone_on
    assert set(seen[:3]).isdisjoint(in_flight)
    table = store.table(specs, records)
    pd.testing.assert_frame_equal(table, serial_table, check_exact=True)


def test_a_refused_value_is_one_runs_status_on_the_cluster_too(tmp_path, names, client):
    path = tmp_path / "refused.toml"
    path.write_text('[study]\nname = "refused"\nstop_time = 0.1\n[grid]\n"noise.period" = [1e-3, -1.0, 2e-3]\n')
    s = study.load(path)
    s.check(names)
    specs = s.runs()
    store, lost = run_into(tmp_path / "out", specs, names, client)
    status = store.table(specs, store.read())["status"].tolist()
    assert lost == [] and status[0] == status[2] == "ok"
    assert status[1].startswith("error: plant: fmi2ExitInitializationMode") and "noise.period = -1" in status[1]


def test_a_cluster_without_our_files_gets_the_package_and_the_fmus_from_the_client(tmp_path, names, serial_table):
    """A scheduler and a worker started apart, the worker in an empty folder with neither the
    package on its path nor the FMUs' folder: the client sends both."""
    from distributed import Client, LocalCluster

    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DUALARM_FMU_DIR")}
    # The test's environment has the package installed editable: a path entry for the checkout's
    # python/ folder, from a .pth file in site-packages. The worker drops that entry before dask
    # starts (the process its nanny spawns takes this sys.path), so it has none of our files.
    ours = os.path.realpath(os.path.dirname(os.path.dirname(dualarm.__file__)))
    boot = ("import os, sys\n"
            f"sys.path[:] = [p for p in sys.path if os.path.realpath(p or '.') != {ours!r}]\n"
            "from distributed.cli.dask_worker import main\n"
            "main()\n")
    with LocalCluster(n_workers=0, dashboard_address=":0") as cluster:
        worker = subprocess.Popen(
            [sys.executable, "-c", boot, cluster.scheduler_address,
             "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
            cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            with Client(cluster.scheduler_address) as probe:
                probe.wait_for_workers(1, timeout=60)
                assert probe.run(lambda: __import__("importlib.util").util.find_spec("dualarm")) == {
                    a: None for a in probe.scheduler_info()["workers"]}
            _, specs = twenty(tmp_path, 0.5)
            with engine.connect(scheduler=cluster.scheduler_address) as client:
                store, lost = run_into(tmp_path / "out", specs[:4], names, client)
            assert lost == []
            table = store.table(specs[:4], store.read())
            # The first four runs (PID's) sweep no Gamma: their table has no such column.
            assert set(serial_table.columns) - set(table.columns) == {"Gamma"}
            pd.testing.assert_frame_equal(table, serial_table.iloc[:4][list(table.columns)], check_exact=True)
        finally:
            worker.send_signal(signal.SIGTERM)
            try:
                worker.wait(timeout=30)
            except subprocess.TimeoutExpired:
                worker.kill()
