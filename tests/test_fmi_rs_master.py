"""A second master against ours: the Rust master in tests/fmi-rs (on the `fmi` crate) and the fmpy
master run the paper's SMC and PID scenarios over the full 5 s at h = 1e-4 s.

Both make the same FMI calls with the same values in the same order (see the Rust crate's docs),
so their trajectories must agree bit for bit; a difference would mean that an FMU's result depends
on its host (extraction folder, library loading, callbacks, instance name) or that one master
deviates from the other's call sequence."""

from __future__ import annotations

import io
import shutil
import subprocess
import time

import numpy as np
import pytest

from conftest import REPO, locate
from dualarm import facts, paper
from dualarm.master import load_pair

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

    def run(law: str, scale: float = 1.0) -> dict:
        proc = _cargo(
            "run", "--release", "-q", "-p", "fmi-rs-master", "--",
            "--fmu-dir", str(facts.fmu_dir()), "--law", law, "--scale", repr(scale),
            "--stop", repr(paper.STOP_TIME), "--step", repr(paper.STEP),
        )
        header, _, body = proc.stdout.partition("\n")
        names = header.split(",")
        assert names == ["time", *COLUMNS], header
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
    np.testing.assert_array_equal(rust["time"], ours.time)
    worst = 0.0
    differing = []
    for name in COLUMNS:
        a, b = rust[name], ours[name]
        assert np.all(np.isfinite(a)), name
        if not np.array_equal(a, b):
            differing.append(name)
            scale = np.maximum(np.abs(b), np.finfo(float).tiny)
            worst = max(worst, float(np.max(np.abs(a - b) / scale)))
    report(
        f"{law}: Rust vs fmpy",
        "bit-identical" if not differing else f"{len(differing)} columns differ, worst rel {worst:.3g}",
    )
    # Exact, not within a tolerance: the same calls with the same values must give the same bits.
    assert not differing, f"{law}: not bit-identical in {differing} (worst relative {worst:.3g})"
