"""A second master against ours: the Rust master in tests/fmi-rs (on the `fmi` crate) and the fmpy
master run the paper's SMC and PID scenarios over the full 5 s at h = 1e-4 s, the Rust master on
the FMI 2.0 pair and on the FMI 3.0 pair, the fmpy master on the FMI 2.0 pair.

Both make the same FMI calls with the same values in the same order (see the Rust crate's docs),
so their trajectories must agree bit for bit; a difference would mean that an FMU's result depends
on its host (extraction folder, library loading, callbacks, instance name) or on its FMI version's
layer, or that one master deviates from the other's call sequence."""

from __future__ import annotations

import io
import shutil
import subprocess
import time

import numpy as np
import pytest

from conftest import REPO, locate
from dualarm import facts, paper
from dualarm.cosim.fmus import CONTROLLER, PLANT, fmu_path
from dualarm.cosim.master import load_pair

JOINTS = range(1, 5)
# The Rust master's CSV columns after `time` (plant theta, controller u, e and integrals).
COLUMNS = (
    [f"theta[{j}]" for j in JOINTS]
    + [f"u[{j}]" for j in JOINTS]
    + [f"e[{j}]" for j in JOINTS]
    + [f"ise_e[{j}]" for j in JOINTS]
    + [f"ise_u[{j}]" for j in JOINTS]
)
CARGO_TIMEOUT = 1800  # s; a cold build of the crate and its dependencies fits well within it


def _fmu_dir(fmi: int):
    """The folder of the packaged pair of FMI version `fmi` (2 or 3)."""
    return facts.fmu_dir(fmi)


def _cargo(*args: str) -> subprocess.CompletedProcess:
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.fail("cargo not found on PATH: the Rust master cannot be built", pytrace=False)
    proc = subprocess.run(
        [cargo, *args], cwd=REPO, capture_output=True, text=True, timeout=CARGO_TIMEOUT
    )
    if proc.returncode != 0:
        pytest.fail(f"cargo {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr}", pytrace=False)
    return proc


@pytest.fixture(scope="module")
def rust_master():
    """Builds the Rust master once (usually already built by `cargo test --workspace --release`)
    and returns a function running it; `build_seconds` is the time the build took, reported once."""
    for model in ("DualArmPlant", "DualArmController"):
        locate(model)
    start = time.perf_counter()
    _cargo("build", "--release", "-q", "-p", "fmi-rs-master")
    build_seconds = time.perf_counter() - start

    def run(law: str, scale: float = 1.0, fmi: int = 2, record: str = "paper") -> dict:
        """The run's CSV by column name; `fmi` picks the pair (see `_fmu_dir`), `record` the
        columns ("paper": COLUMNS, "outputs": every Real / Float64 output of the plant, then
        the controller)."""
        proc = _cargo(
            "run", "--release", "-q", "-p", "fmi-rs-master", "--",
            "--fmi", str(fmi), "--fmu-dir", str(_fmu_dir(fmi)), "--law", law, "--scale", repr(scale),
            "--stop", repr(paper.STOP_TIME), "--step", repr(paper.STEP), "--record", record,
        )
        header, _, body = proc.stdout.partition("\n")
        names = header.split(",")
        if record == "paper":
            assert names == ["time", *COLUMNS], header
        assert names[0] == "time" and len(set(names)) == len(names), header
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)
        return {name: data[:, i] for i, name in enumerate(names)}

    run.build_seconds = build_seconds
    return run


@pytest.fixture(scope="module")
def fmpy_loop(tmp_path_factory):
    return load_pair(str(tmp_path_factory.mktemp("fmi-rs-compare")))


@pytest.mark.parametrize("law", ["SMC", "PID"])
def test_rust_and_fmpy_masters_agree_bit_for_bit(rust_master, fmpy_loop, report, law):
    if rust_master.build_seconds is not None:
        report("cargo build of fmi-rs-master", f"{rust_master.build_seconds:.1f} s")
        rust_master.build_seconds = None
    start = time.perf_counter()
    rust = rust_master(law)
    report(f"{law}: Rust master, 5 s", f"{time.perf_counter() - start:.1f} s")
    start = time.perf_counter()
    ours = paper.simulate(fmpy_loop, paper.Run(law, law))
    report(f"{law}: fmpy master, 5 s", f"{time.perf_counter() - start:.1f} s")

    assert len(rust["time"]) == len(ours.time) == int(round(paper.STOP_TIME / paper.STEP)) + 1
    np.testing.assert_array_equal(rust["time"].view(np.uint64), ours.time.view(np.uint64))
    worst = 0.0
    differing = []
    for name in COLUMNS:
        a, b = rust[name], ours[name]
        assert np.all(np.isfinite(a)), name
        # As bits, so that -0.0 against 0.0 would count as a difference.
        if not np.array_equal(a.view(np.uint64), b.view(np.uint64)):
            differing.append(name)
            scale = np.maximum(np.abs(b), np.finfo(float).tiny)
            worst = max(worst, float(np.max(np.abs(a - b) / scale)))
    report(
        f"{law}: Rust vs fmpy",
        "bit-identical" if not differing else f"{len(differing)} columns differ, worst rel {worst:.3g}",
    )
    # Exact, not within a tolerance: the same calls with the same values must give the same bits.
    assert not differing, f"{law}: not bit-identical in {differing} (worst relative {worst:.3g})"


def _real_outputs(unpacked) -> list[str]:
    return [v.name for v in unpacked.md.modelVariables if v.causality == "output" and v.type == "Real"]


@pytest.mark.parametrize("law", ["SMC", "PID"])
@pytest.mark.parametrize("fmi", [3, 2], ids=["fmi3", "fmi2"])
def test_every_output_through_rust_equals_fmi2_through_fmpy(rust_master, fmpy_loop, report, fmi, law):
    """Every Real / Float64 output of both FMUs of the FMI `fmi` pair at every communication
    point, from the Rust master, against the same output of the FMI 2.0 pair from the fmpy
    master, as bits: FMI 3.0 against FMI 2.0, and (fmi = 2) the whole output set of the FMI 2.0
    pair through both masters."""
    for model in (PLANT, CONTROLLER):
        try:
            fmu_path(model, folder=_fmu_dir(fmi))
        except FileNotFoundError as e:
            pytest.fail(str(e), pytrace=False)
    start = time.perf_counter()
    rust = rust_master(law, fmi=fmi, record="outputs")
    report(f"{law}: Rust master on FMI {fmi}.0, every output, 5 s", f"{time.perf_counter() - start:.1f} s")
    plant_outputs, ctrl_outputs = _real_outputs(fmpy_loop.plant), _real_outputs(fmpy_loop.controller)
    run = paper.Run(law, law)
    ours = fmpy_loop.run(
        stop_time=paper.STOP_TIME, step=paper.STEP, plant_parameters=dict(run.plant),
        controller_parameters=run.controller_parameters(),
        record_plant=plant_outputs, record_controller=ctrl_outputs,
    )

    # The same outputs by name, in the same order: FMI 3.0's Float64 outputs are FMI 2.0's Reals.
    assert list(rust)[1:] == plant_outputs + ctrl_outputs
    n_rows = int(round(paper.STOP_TIME / paper.STEP)) + 1
    assert len(rust["time"]) == len(ours.time) == n_rows
    np.testing.assert_array_equal(rust["time"], ours.time)
    differing = []
    for name in plant_outputs + ctrl_outputs:
        a, b = rust[name], ours[name]
        assert np.all(np.isfinite(a)), name
        # As bits, so that -0.0 against 0.0 would count as a difference.
        if not np.array_equal(a.view(np.uint64), b.view(np.uint64)):
            differing.append(name)
    compared = n_rows * len(plant_outputs + ctrl_outputs)
    report(
        f"{law}: FMI {fmi}.0 (fmi-rs) vs FMI 2.0 (fmpy)",
        f"{compared} values of {len(plant_outputs)} + {len(ctrl_outputs)} outputs, "
        + ("bit-identical" if not differing else f"{len(differing)} outputs differ"),
    )
    assert not differing, f"{law}: FMI {fmi}.0 through fmi-rs not bit-identical to fmpy's FMI 2.0 in {differing}"
