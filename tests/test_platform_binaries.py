"""Every platform's library in each FMU, read back from the archives with LIEF: one per platform of
facts.toml, each exporting exactly the 34 FMI 2.0 Co-Simulation functions and nothing else,
depending on the platform's system libraries only; the macOS one universal (x86_64 and arm64,
each with its minimum macOS version, the arm64 one signed as macOS requires) and with no path of
the build machine in it.
"""

from __future__ import annotations

import os
import re
import zipfile
from pathlib import Path

import lief
import pytest

from conftest import locate
from dualarm import facts

FMUS = ["DualArmPlant", "DualArmController"]

# The FMI 2.0 standard's functions of a Co-Simulation FMU (fmi2Functions.h): the 25 common ones
# and the 9 of Co-Simulation.
FMI2_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep",
    "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
}

# What a Windows 10 installation has: the kernel and its API sets, the Universal C Runtime
# (api-ms-win-crt-*, part of Windows since 10), and the few system DLLs Rust's std imports.
WINDOWS_SYSTEM = re.compile(
    r"(kernel32|ntdll|advapi32|bcrypt|bcryptprimitives|userenv|ws2_32|msvcrt"
    r"|api-ms-win-(crt|core)-[a-z0-9-]+)\.dll",
    re.IGNORECASE,
)
MACOS_SYSTEM = {"/usr/lib/libSystem.B.dylib"}
MACOS_ARCHITECTURES = {
    "x86_64-apple-darwin": lief.MachO.Header.CPU_TYPE.X86_64,
    "aarch64-apple-darwin": lief.MachO.Header.CPU_TYPE.ARM64,
}


def read(model_identifier: str) -> dict[str, bytes]:
    """The archive's entries under binaries/, by name."""
    with zipfile.ZipFile(locate(model_identifier)) as zf:
        return {n: zf.read(n) for n in zf.namelist() if n.startswith("binaries/") and not n.endswith("/")}


def entry(model_identifier: str, platform: dict) -> str:
    return f"binaries/{platform['folder']}/{model_identifier}.{platform['extension']}"


def platform(folder: str) -> dict:
    return next(p for p in facts.PLATFORMS if p["folder"] == folder)


def parsed(model_identifier: str, folder: str):
    data = read(model_identifier)[entry(model_identifier, platform(folder))]
    binary = lief.parse(list(data)) if folder != "darwin64" else lief.MachO.parse(list(data))
    assert binary is not None, f"LIEF cannot read the {folder} library of {model_identifier}"
    return binary


CASES = [(m, p["folder"]) for m in FMUS for p in facts.PLATFORMS]


@pytest.mark.parametrize("model_identifier", FMUS)
def test_each_fmu_carries_one_library_per_platform(model_identifier):
    expected = {entry(model_identifier, p) for p in facts.PLATFORMS}
    assert set(read(model_identifier)) == expected


def exports(binary) -> set[str]:
    if isinstance(binary, lief.ELF.Binary):
        return {s.name for s in binary.dynamic_symbols if s.exported}
    if isinstance(binary, lief.PE.Binary):
        return {e.name for e in binary.get_export().entries}
    # Mach-O names carry C's leading underscore.
    return {s.name.removeprefix("_") for s in binary.exported_symbols}


def slices(binary) -> list:
    return list(binary) if isinstance(binary, lief.MachO.FatBinary) else [binary]


@pytest.mark.parametrize("model_identifier, folder", CASES)
def test_library_exports_exactly_the_fmi2_functions(model_identifier, folder):
    library = parsed(model_identifier, folder)  # kept: a universal library owns its slices
    for binary in slices(library):
        names = exports(binary)
        assert names == FMI2_FUNCTIONS, (
            f"{folder}: missing {sorted(FMI2_FUNCTIONS - names)}, extra {sorted(names - FMI2_FUNCTIONS)[:20]}"
        )


@pytest.mark.parametrize("model_identifier", FMUS)
def test_windows_library_needs_only_windows_10_system_dlls(model_identifier):
    binary = parsed(model_identifier, "win64")
    assert binary.header.machine == lief.PE.Header.MACHINE_TYPES.AMD64
    imported = {i.name for i in binary.imports}
    assert any(n.lower() == "kernel32.dll" for n in imported), imported
    others = sorted(n for n in imported if not WINDOWS_SYSTEM.fullmatch(n))
    assert not others, f"{model_identifier}.dll needs {others} (no MinGW or Rust runtime DLL may be needed)"


@pytest.mark.parametrize("model_identifier", FMUS)
def test_macos_library_is_universal_signed_and_needs_only_libsystem(model_identifier):
    fat = parsed(model_identifier, "darwin64")
    targets = platform("darwin64")["targets"]
    by_cpu = {b.header.cpu_type: b for b in fat}
    assert set(by_cpu) == {MACOS_ARCHITECTURES[t["triple"]] for t in targets}
    for target in targets:
        binary = by_cpu[MACOS_ARCHITECTURES[target["triple"]]]
        own = [lib.name for lib in binary.libraries if lib.command == lief.MachO.LoadCommand.TYPE.ID_DYLIB]
        needed = {lib.name for lib in binary.libraries if lib.command != lief.MachO.LoadCommand.TYPE.ID_DYLIB}
        assert needed == MACOS_SYSTEM, needed
        minimum = binary.build_version.minos if binary.has_build_version else binary.version_min.version
        want = [int(p) for p in target["macos"].split(".")]
        assert list(minimum)[: len(want)] == want, f"{target['triple']}: minimum macOS {minimum}, not {want}"
        assert own == [f"@rpath/{model_identifier}.dylib"], own
        if target["triple"].startswith("aarch64"):
            assert binary.has_code_signature, "arm64 code must carry a signature (ad hoc) to load"


@pytest.mark.parametrize("model_identifier, folder", CASES)
def test_library_holds_no_path_of_the_build_machine(model_identifier, folder):
    data = read(model_identifier)[entry(model_identifier, platform(folder))]
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo"))
    for path in (facts.REPO, facts.target_dir(), cargo_home):
        assert str(path).encode() not in data, f"the {folder} library of {model_identifier} names {path}"
