"""The Windows libraries run for real: the native host built for Windows runs under Wine, loads each
FMU's win64 DLL out of the .fmu as a Windows master does, and runs the paper's closed loop for
every law (its every output at every step equal, bit for bit, to the Linux host's run of the
linux64 libraries), 1000 instance life cycles with refused calls among them, and 1000 instances
alive at once; and each FMU alone as Model Exchange (`fmu-me-run`: the host's Euler with the
FMU's events), its states and outputs at every step equal, bit for bit, to the Linux run's. An
FMU whose modelDescription declares no <ModelExchange> skips that test, saying so.

`scripts/test.sh` builds the Windows host (`cargo zigbuild --target x86_64-pc-windows-gnu -p
fmu-host --bins`) and the Linux one, and prepares the Wine prefix (`DUALARM_WINEPREFIX`, with the
bcryptprimitives.dll stand-in of tests/wine/ that Wine 8 lacks); the test fails where one is
missing.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import locate
from dualarm import facts

WINDOWS = "x86_64-pc-windows-gnu"
LAWS = list(facts.PAPER["gains"])


def program(path: Path) -> Path:
    if not path.is_file():
        pytest.fail(f"{path} is missing: bash scripts/test.sh builds it", pytrace=False)
    return path


def windows_host(name: str) -> Path:
    return program(facts.target_dir() / WINDOWS / "debug" / f"{name}.exe")


def linux_host(name: str) -> Path:
    return program(facts.target_dir() / "release" / name)


def wine(*args, timeout: float = 600) -> str:
    """Runs a Windows program under Wine; its output, or the test fails with it."""
    wine = shutil.which("wine")
    prefix = os.environ.get("DUALARM_WINEPREFIX")
    if wine is None or prefix is None:
        pytest.fail("wine or DUALARM_WINEPREFIX missing: bash scripts/test.sh sets them up", pytrace=False)
    env = dict(os.environ, WINEPREFIX=prefix, WINEDEBUG="-all")
    proc = subprocess.run([wine, *map(str, args)], capture_output=True, text=True, env=env, timeout=timeout)
    assert proc.returncode == 0, f"{args[0]} under Wine failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


def closed_loop(run, out: Path, law: str) -> np.ndarray:
    run(locate("DualArmPlant"), locate("DualArmController"), "--law", law, "--out", out)
    return np.fromfile(out, dtype="<u8")


@pytest.mark.parametrize("law", LAWS)
def test_the_closed_loop_under_wine_gives_the_linux_outputs_bit_for_bit(law, tmp_path):
    def native(*args):
        subprocess.run([linux_host("fmu-closed-loop"), *map(str, args)], check=True, capture_output=True)

    def windows(*args):
        wine(windows_host("fmu-closed-loop"), *args)

    linux = closed_loop(native, tmp_path / "linux.bin", law)
    win = closed_loop(windows, tmp_path / "windows.bin", law)
    steps = round(facts.PAPER["stop_time"] / facts.PAPER["step"])
    assert linux.size > steps and linux.size % steps == 0, linux.size
    # The run moved: the values are finite and not constant.
    values = linux.view("<f8")
    assert np.isfinite(values).all() and np.ptp(values) > 0
    differing = int(np.count_nonzero(linux != win)) if linux.size == win.size else -1
    print(f"{law}: {linux.size} values, {differing} differ between win64 under Wine and linux64")
    assert differing == 0


@pytest.mark.parametrize("model_identifier", ["DualArmPlant", "DualArmController"])
def test_1000_life_cycles_and_1000_instances_under_wine(model_identifier):
    out = wine(windows_host("fmu-cycles"), locate(model_identifier))
    # Every cycle ran (the host stops at the first failing one, with its number).
    assert re.search(r": 1000 cycles of \d+ \+ \d+ steps, \d+ messages logged", out), out
    out = wine(windows_host("fmu-instances"), locate(model_identifier))
    assert "1000 instances alive" in out and "all equal to a lone instance" in out, out


def declares_model_exchange(fmu: Path) -> bool:
    """Whether the modelDescription.xml of the .fmu `fmu` has a <ModelExchange> element."""
    with zipfile.ZipFile(fmu) as z:
        return b"<ModelExchange" in z.read("modelDescription.xml")


@pytest.mark.parametrize("model_identifier", ["DualArmPlant", "DualArmController"])
def test_model_exchange_under_wine_gives_the_linux_states_and_outputs_bit_for_bit(model_identifier,
                                                                                   tmp_path):
    fmu = locate(model_identifier)
    if not declares_model_exchange(fmu):
        pytest.skip(f"{fmu} declares no <ModelExchange>")
    linux_bin, win_bin = tmp_path / "linux.bin", tmp_path / "windows.bin"
    subprocess.run([linux_host("fmu-me-run"), fmu, "--out", linux_bin], check=True, capture_output=True)
    out = wine(windows_host("fmu-me-run"), fmu, "--out", win_bin)
    linux, win = np.fromfile(linux_bin, dtype="<u8"), np.fromfile(win_bin, dtype="<u8")
    values = linux.view("<f8")
    assert linux.size > 0 and np.isfinite(values).all() and np.ptp(values) > 0, out
    differing = int(np.count_nonzero(linux != win)) if linux.size == win.size else -1
    print(f"{model_identifier} as Model Exchange: {linux.size} values, {differing} differ between "
          f"win64 under Wine and linux64 ({out.strip()})")
    assert differing == 0
