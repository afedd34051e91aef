"""The aarch64-linux libraries of the FMI 3.0 FMUs run for real: the native host cross-built for
aarch64 (`cargo zigbuild --target aarch64-unknown-linux-gnu -p fmu-host --bins`) runs the paper's
closed loop for every law (50,000 steps) under QEMU's user-mode emulator on the aarch64-linux
libraries of the FMI 3.0 FMUs, and its every output at every step must equal, bit for bit, the
x86_64 host's run of the x86_64-linux libraries. Each FMU alone as Model Exchange (`fmu-me-run`,
the host's Euler with the FMU's events) must do the same; both FMUs declare <ModelExchange>, and
one that did not would fail that test.

`scripts/test.sh` builds both hosts and installs QEMU with the aarch64 C library
(`scripts/env.sh ensure_qemu`, which exports QEMU_LD_PREFIX); the test fails where one is
missing, and skips, saying why, only when an FMU carries no aarch64-linux library.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from dualarm import facts
from dualarm.cosim.fmus import fmu_path

AARCH64 = "aarch64-unknown-linux-gnu"
LAWS = list(facts.PAPER["gains"])
FMUS = ("DualArmPlant", "DualArmController")


def fmi3_fmu(name: str) -> Path:
    """The packaged FMI 3.0 FMU `name`; the test fails (never skips) where it is missing."""
    try:
        return Path(fmu_path(name, folder=facts.fmu_dir(3)))
    except FileNotFoundError as e:
        pytest.fail(str(e), pytrace=False)


def program(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"{path} is missing: bash scripts/test.sh builds it", pytrace=False)
    return path


def qemu(*args, timeout: float = 1200) -> None:
    """Runs an aarch64 program under qemu-aarch64 with the aarch64 C library of QEMU_LD_PREFIX."""
    emulator = shutil.which("qemu-aarch64")
    prefix = os.environ.get("QEMU_LD_PREFIX")
    if emulator is None or prefix is None or not Path(prefix, "lib").is_dir():
        pytest.fail("qemu-aarch64 or QEMU_LD_PREFIX missing: `source scripts/env.sh; ensure_qemu` "
                    "installs them", pytrace=False)
    proc = subprocess.run([emulator, "-L", prefix, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)
    assert proc.returncode == 0, f"{args[0]} under QEMU failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"


def native(*args) -> None:
    proc = subprocess.run(list(map(str, args)), capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"{args[0]} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"


@pytest.fixture(scope="module")
def pair() -> tuple[Path, Path]:
    """The FMI 3.0 pair, each with an aarch64-linux library (else the tests skip, saying which)."""
    fmus = tuple(fmi3_fmu(name) for name in FMUS)
    for name, fmu in zip(FMUS, fmus):
        with zipfile.ZipFile(fmu) as z:
            if f"binaries/aarch64-linux/{name}.so" not in z.namelist():
                pytest.skip(f"{fmu} has no binaries/aarch64-linux/{name}.so: packaging built no "
                            f"aarch64-linux library")
    return fmus


@pytest.mark.parametrize("law", LAWS)
def test_the_closed_loop_under_qemu_gives_the_x86_64_outputs_bit_for_bit(law, pair, tmp_path):
    plant, controller = pair
    x86 = tmp_path / "x86_64.bin"
    arm = tmp_path / "aarch64.bin"
    args = (plant, controller, "--law", law)
    start = time.perf_counter()
    native(program(facts.target_dir() / "release" / "fmu-closed-loop"), *args, "--out", x86)
    native_seconds = time.perf_counter() - start
    start = time.perf_counter()
    qemu(program(facts.target_dir() / AARCH64 / "debug" / "fmu-closed-loop"), *args, "--out", arm)
    qemu_seconds = time.perf_counter() - start

    expected, got = np.fromfile(x86, dtype="<u8"), np.fromfile(arm, dtype="<u8")
    steps = round(facts.PAPER["stop_time"] / facts.PAPER["step"])
    assert expected.size > steps and expected.size % steps == 0, expected.size
    # The run moved: the values are finite and not constant.
    values = expected.view("<f8")
    assert np.isfinite(values).all() and np.ptp(values) > 0
    assert got.size == expected.size, f"{got.size} values under QEMU, {expected.size} natively"
    differing = int(np.count_nonzero(expected != got))
    print(f"{law}: {expected.size} values ({steps} steps), {differing} differ between aarch64-linux "
          f"under QEMU ({qemu_seconds:.1f} s) and x86_64-linux ({native_seconds:.1f} s)")
    assert differing == 0


@pytest.mark.parametrize("index", range(len(FMUS)), ids=FMUS)
def test_model_exchange_under_qemu_gives_the_x86_64_states_and_outputs_bit_for_bit(index, pair,
                                                                                    tmp_path):
    fmu = pair[index]
    with zipfile.ZipFile(fmu) as z:
        assert b"<ModelExchange" in z.read("modelDescription.xml"), f"{fmu} declares no <ModelExchange>"
    x86, arm = tmp_path / "x86_64.bin", tmp_path / "aarch64.bin"
    native(program(facts.target_dir() / "release" / "fmu-me-run"), fmu, "--out", x86)
    qemu(program(facts.target_dir() / AARCH64 / "debug" / "fmu-me-run"), fmu, "--out", arm)
    expected, got = np.fromfile(x86, dtype="<u8"), np.fromfile(arm, dtype="<u8")
    values = expected.view("<f8")
    assert expected.size > 0 and np.isfinite(values).all() and np.ptp(values) > 0
    assert got.size == expected.size, f"{got.size} values under QEMU, {expected.size} natively"
    differing = int(np.count_nonzero(expected != got))
    print(f"{FMUS[index]} as Model Exchange: {expected.size} values, {differing} differ between "
          f"aarch64-linux under QEMU and x86_64-linux")
    assert differing == 0
