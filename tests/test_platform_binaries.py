"""Every platform's library in each FMU, FMI 2.0 and FMI 3.0, read back from the archives with
LIEF: one per platform of facts.toml, each exporting exactly the functions of its FMI version's
header and nothing else (no fmi2 symbol in an FMI 3.0 library, and the other way round), built
for its folder's processor and system, depending on the platform's system libraries only; the
FMI 2.0 macOS library universal (x86_64 and arm64), the FMI 3.0 ones one architecture each, each
with its minimum macOS version and the arm64 ones signed as macOS requires; the FMI 3.0 Linux
libraries (x86-64 and aarch64) bound to no glibc newer than facts.toml's (test_binaries.py checks
the FMI 2.0 one); no path of the build machine in any.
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

# The FMI 2.0 standard's functions of an FMU with both interfaces (fmi2Functions.h): the 25
# common ones, the 9 of Co-Simulation and the 10 of Model Exchange.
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
    "fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives",
    "fmi2GetEventIndicators", "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates",
}

# Every function FMI 3.0.2's fmi3Functions.h declares (FMI3_Export), in its order: an FMU exports
# all of them, also those of the interfaces it does not offer (Model Exchange, Scheduled
# Execution), whose instantiate functions return NULL.
FMI3_FUNCTIONS = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3EnterEventMode",
    "fmi3Terminate", "fmi3Reset", "fmi3GetFloat32", "fmi3GetFloat64", "fmi3GetInt8", "fmi3GetUInt8",
    "fmi3GetInt16", "fmi3GetUInt16", "fmi3GetInt32", "fmi3GetUInt32", "fmi3GetInt64",
    "fmi3GetUInt64", "fmi3GetBoolean", "fmi3GetString", "fmi3GetBinary", "fmi3GetClock",
    "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt8", "fmi3SetUInt8", "fmi3SetInt16",
    "fmi3SetUInt16", "fmi3SetInt32", "fmi3SetUInt32", "fmi3SetInt64", "fmi3SetUInt64",
    "fmi3SetBoolean", "fmi3SetString", "fmi3SetBinary", "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies", "fmi3GetFMUState",
    "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction", "fmi3GetShiftDecimal", "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction", "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep", "fmi3SetTime",
    "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
    "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates", "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives", "fmi3DoStep", "fmi3ActivateModelPartition",
}

# Per FMI version: its platforms in facts.toml, the folder of its FMUs, the
# functions its libraries export.
VERSIONS = {
    "2.0": (facts.platforms(2), facts.fmu_dir(2), FMI2_FUNCTIONS),
    "3.0": (facts.platforms(3), facts.fmu_dir(3), FMI3_FUNCTIONS),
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


def read(version: str, model_identifier: str) -> dict[str, bytes]:
    """The archive's entries under binaries/, by name."""
    folder = VERSIONS[version][1]
    with zipfile.ZipFile(locate(model_identifier, folder=folder)) as zf:
        return {n: zf.read(n) for n in zf.namelist() if n.startswith("binaries/") and not n.endswith("/")}


def entry(model_identifier: str, platform: dict) -> str:
    return f"binaries/{platform['folder']}/{model_identifier}.{platform['extension']}"


def platform(version: str, folder: str) -> dict:
    return next(p for p in VERSIONS[version][0] if p["folder"] == folder)


def data(version: str, model_identifier: str, folder: str) -> bytes:
    return read(version, model_identifier)[entry(model_identifier, platform(version, folder))]


def parsed(version: str, model_identifier: str, folder: str):
    raw = list(data(version, model_identifier, folder))
    macos = platform(version, folder)["extension"] == "dylib"
    binary = lief.MachO.parse(raw) if macos else lief.parse(raw)
    assert binary is not None, f"LIEF cannot read the FMI {version} {folder} library of {model_identifier}"
    return binary


def cases(extension: str | None = None, versions=tuple(VERSIONS)) -> list:
    """(version, model identifier, folder) of every library, or of those with `extension`."""
    return [(v, m, p["folder"]) for v in versions for m in FMUS for p in VERSIONS[v][0]
            if extension in (None, p["extension"])]


CASES = cases()


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model_identifier", FMUS)
def test_each_fmu_carries_one_library_per_platform(version, model_identifier):
    expected = {entry(model_identifier, p) for p in VERSIONS[version][0]}
    assert set(read(version, model_identifier)) == expected


def exports(binary) -> set[str]:
    if isinstance(binary, lief.ELF.Binary):
        return {s.name for s in binary.dynamic_symbols if s.exported}
    if isinstance(binary, lief.PE.Binary):
        return {e.name for e in binary.get_export().entries}
    # Mach-O names carry C's leading underscore.
    return {s.name.removeprefix("_") for s in binary.exported_symbols}


def slices(binary) -> list:
    return list(binary) if isinstance(binary, lief.MachO.FatBinary) else [binary]


@pytest.mark.parametrize("version, model_identifier, folder", CASES)
def test_library_exports_exactly_its_versions_functions(version, model_identifier, folder):
    functions = VERSIONS[version][2]
    library = parsed(version, model_identifier, folder)  # kept: a universal library owns its slices
    for binary in slices(library):
        names = exports(binary)
        assert names == functions, (
            f"FMI {version} {folder}: missing {len(functions - names)} {sorted(functions - names)[:20]}, "
            f"extra {sorted(names - functions)[:20]}"
        )


def architecture(triple: str):
    """The LIEF binary class and processor a library for the Rust target `triple` must have."""
    arch, _, system = triple.partition("-")
    if system.endswith("linux-gnu"):
        return lief.ELF.Binary, {"x86_64": lief.ELF.ARCH.X86_64, "aarch64": lief.ELF.ARCH.AARCH64}[arch]
    if system.endswith("windows-gnu"):
        return lief.PE.Binary, {"x86_64": lief.PE.Header.MACHINE_TYPES.AMD64}[arch]
    return lief.MachO.Binary, MACOS_ARCHITECTURES[triple]


def processor(binary):
    if isinstance(binary, lief.ELF.Binary):
        return binary.header.machine_type
    if isinstance(binary, lief.PE.Binary):
        return binary.header.machine
    return binary.header.cpu_type


# The first four bytes of a universal (fat) Mach-O file.
FAT_MAGIC = bytes.fromhex("cafebabe")


@pytest.mark.parametrize("version, model_identifier, folder", CASES)
def test_library_is_built_for_its_folders_processor_and_system(version, model_identifier, folder):
    targets = platform(version, folder)["targets"]
    library = parsed(version, model_identifier, folder)
    found = sorted(str(processor(b)) for b in slices(library))
    want = []
    for target in targets:
        kind, cpu = architecture(target["triple"])
        assert all(isinstance(b, kind) for b in slices(library)), f"{folder}: not a {kind.__module__} library"
        want.append(str(cpu))
    assert found == sorted(want), f"FMI {version} {folder}: built for {found}, not {want}"
    # One target, one plain library (FMI 3.0 has no universal ones); several, one universal file.
    universal = data(version, model_identifier, folder)[:4] == FAT_MAGIC
    assert universal == (len(targets) > 1), f"FMI {version} {folder}: universal {universal}"
    for binary in slices(library):
        if isinstance(binary, lief.ELF.Binary):
            assert binary.header.identity_class == lief.ELF.Header.CLASS.ELF64


@pytest.mark.parametrize("version, model_identifier, folder", cases("dll"))
def test_windows_library_needs_only_windows_10_system_dlls(version, model_identifier, folder):
    binary = parsed(version, model_identifier, folder)
    imported = {i.name for i in binary.imports}
    assert any(n.lower() == "kernel32.dll" for n in imported), imported
    others = sorted(n for n in imported if not WINDOWS_SYSTEM.fullmatch(n))
    assert not others, f"{model_identifier}.dll needs {others} (no MinGW or Rust runtime DLL may be needed)"


@pytest.mark.parametrize("version, model_identifier, folder", cases("dylib"))
def test_macos_library_is_signed_and_needs_only_libsystem(version, model_identifier, folder):
    fat = parsed(version, model_identifier, folder)
    targets = platform(version, folder)["targets"]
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


# glibc's own libraries, and libgcc_s for unwinding: on every glibc system, of either processor.
GLIBC_LIBRARIES = re.compile(
    r"lib(c\.so\.6|m\.so\.6|pthread\.so\.0|dl\.so\.2|rt\.so\.1|gcc_s\.so\.1)|ld-linux-(x86-64|aarch64)\.so\.[12]"
)


def version_numbers(text: str) -> tuple[int, ...]:
    return tuple(int(n) for n in text.split("."))


@pytest.mark.parametrize("version, model_identifier, folder", cases("so", versions=("3.0",)))
def test_linux_library_needs_no_newer_glibc_than_facts_names(version, model_identifier, folder):
    binary = parsed(version, model_identifier, folder)
    (target,) = platform(version, folder)["targets"]
    oldest = version_numbers(target["glibc"])
    others = sorted(n for n in binary.libraries if not GLIBC_LIBRARIES.fullmatch(n))
    assert not others, f"{folder}: needs {others} besides glibc and libgcc_s"
    bound = {a.name for r in binary.symbols_version_requirement for a in r.get_auxiliary_symbols()}
    assert bound, f"{folder}: binds to no symbol version at all (not linked against glibc?)"
    too_new = sorted(v for v in bound if (m := re.fullmatch(r"GLIBC_([\d.]+)", v))
                     and version_numbers(m.group(1)) > oldest)
    assert not too_new, f"{folder}: needs symbol versions newer than glibc {target['glibc']}: {too_new}"
    assert all(re.fullmatch(r"(GLIBC|GCC)_[\d.]+", v) for v in bound), sorted(bound)


@pytest.mark.parametrize("version, model_identifier, folder", CASES)
def test_library_holds_no_path_of_the_build_machine(version, model_identifier, folder):
    raw = data(version, model_identifier, folder)
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo"))
    for path in (facts.REPO, facts.target_dir(), cargo_home):
        assert str(path).encode() not in raw, f"the FMI {version} {folder} library of {model_identifier} names {path}"
