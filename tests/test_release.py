"""The release folder `packaging --dist` writes (`$DUALARM_RELEASE_DIR`, else
`<target>/dist/dual-arm-fmus-<version>`): its checksums pass `sha256sum -c`, each SBOM lists exactly
the crates `cargo tree` shows for that library, every FMU names the commit it was built from, every
reference result inside an FMU (fmi-ls-ref) re-simulates through fmpy within its `_ref.opt`'s
tolerance for every interface the FMU declares, and the compatibility tree has every case with a
passing validator log. A missing release fails the tests, never skips them. No file of any FMU or
SSP, of the release or of the FMU root (every platform's libraries), holds a folder of the build
machine."""

from __future__ import annotations

import datetime
import io
import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.util import validate_result

from conftest import REPO
from dualarm import facts
from test_licenses import cargo

# The release's own reading of the FMUs (interfaces, scenario, fmpy's run), so that a test
# re-simulates exactly as the release computed.
sys.path.insert(0, str(REPO / "packaging" / "release"))
import fmus as release_fmus  # noqa: E402

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

VERSION = tomllib.loads((REPO / "Cargo.toml").read_text())["workspace"]["package"]["version"]
RELEASE = Path(os.environ.get("DUALARM_RELEASE_DIR", facts.target_dir() / "dist" / f"dual-arm-fmus-{VERSION}"))
# The export crate of each (FMI version folder, modelIdentifier).
PACKAGES = {("fmi2", "DualArmPlant"): "fmu-plant-fmi2", ("fmi2", "DualArmController"): "fmu-controller-fmi2",
            ("fmi3", "DualArmPlant"): "fmu-plant-fmi3", ("fmi3", "DualArmController"): "fmu-controller-fmi3"}


@pytest.fixture(scope="module")
def release() -> Path:
    if not (RELEASE / "SHA256SUMS").is_file():
        pytest.fail(f"no release at {RELEASE}: `cargo run --release -p packaging -- --dist` writes it",
                    pytrace=False)
    return RELEASE


@pytest.fixture(scope="module")
def fmus(release) -> list:
    found = release_fmus.fmus(release)
    assert {(f.path.parent.name, f.model) for f in found} == set(PACKAGES)
    return found


def test_sha256sum_checks_every_file(release):
    proc = subprocess.run(["sha256sum", "--strict", "-c", "SHA256SUMS"], cwd=release, capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    listed = {line.split("  ", 1)[1] for line in (release / "SHA256SUMS").read_text().splitlines()}
    files = {p.relative_to(release).as_posix() for p in release.rglob("*") if p.is_file()} - {"SHA256SUMS"}
    assert listed == files


def test_a_changed_file_fails_the_check(release, tmp_path):
    # The check above can fail: a copy with one byte changed does.
    copy = tmp_path / "copy"
    subprocess.run(["cp", "-r", str(release), str(copy)], check=True)
    fmu = next(copy.glob("fmi2/*.fmu"))
    data = bytearray(fmu.read_bytes())
    data[len(data) // 2] ^= 1
    fmu.write_bytes(bytes(data))
    proc = subprocess.run(["sha256sum", "-c", "--quiet", "SHA256SUMS"], cwd=copy, capture_output=True, text=True)
    assert proc.returncode != 0 and fmu.relative_to(copy).as_posix() in proc.stdout


def tree(package: str, triple: str) -> set:
    """(name, version) of every crate `cargo tree` shows linked into `package` built for `triple`."""
    out = cargo("tree", "--locked", "-p", package, "-e", "normal", "--target", triple, "--prefix", "none",
                "--format", "{p}")
    return {tuple(m) for m in re.findall(r"^(\S+) v(\S+)", out, re.MULTILINE)}


def sbom_crates(path: Path) -> set:
    bom = json.loads(path.read_text())
    assert bom["bomFormat"] == "CycloneDX"
    top = bom["metadata"]["component"]
    return {(c["name"], c["version"]) for c in bom.get("components", [])} | {(top["name"], top["version"])}


def sbom_cases():
    """(path, export crate, Rust target) of every SBOM: sbom/<fmi dir>/<model>/<platform>/<target>.cdx.json."""
    found = []
    for p in sorted((RELEASE / "sbom").rglob("*.cdx.json")):
        fmi, model, _ = p.relative_to(RELEASE / "sbom").parts[:3]
        found.append((p.relative_to(RELEASE).as_posix(), PACKAGES.get((fmi, model)), p.name[: -len(".cdx.json")]))
    return found


def targets_of(fmi_version: str, platform: str) -> list:
    """The Rust targets of the library in the folder `platform` (facts.toml)."""
    return [t["triple"] for p in facts.platforms(int(fmi_version[0])) if p["folder"] == platform
            for t in p["targets"]]


def test_there_is_an_sbom_for_every_library(release, fmus):
    libraries = {f"sbom/{f.path.parent.name}/{f.model}/{p}/{t}.cdx.json"
                 for f in fmus for p in f.platforms for t in targets_of(f.fmi_version, p)}
    assert {path for path, _, _ in sbom_cases()} == libraries


@pytest.mark.parametrize("path, package, triple", sbom_cases() or [("sbom/missing", None, None)])
def test_each_sbom_lists_exactly_the_crates_of_cargo_tree(release, path, package, triple):
    # The crates cargo tree shows linked into the library for its target, no more and no fewer,
    # and a dependency graph between those crates only.
    assert (release / path).is_file() and package is not None, f"no SBOM at {path} of a known library"
    listed = sbom_crates(release / path)
    linked = tree(package, triple)
    assert linked - listed == set(), f"crates linked but not in the SBOM: {sorted(linked - listed)}"
    assert listed - linked == set(), f"crates in the SBOM but not linked: {sorted(listed - linked)}"
    bom = json.loads((release / path).read_text())
    refs = {c["bom-ref"] for c in bom["components"]} | {bom["metadata"]["component"]["bom-ref"]}
    graph = bom.get("dependencies", [])
    assert {d["ref"] for d in graph} <= refs
    assert {r for d in graph for r in d.get("dependsOn", [])} <= refs


def commit_time() -> int:
    return int(subprocess.run(["git", "log", "-1", "--format=%ct"], cwd=REPO, capture_output=True, text=True,
                              check=True).stdout)


@pytest.mark.parametrize("path, package, triple", sbom_cases() or [("sbom/missing", None, None)])
def test_each_sbom_is_the_same_from_any_clone_on_any_day(release, path, package, triple):
    # Nothing of the build machine or the build's time: no folder of the checkout or of cargo's
    # home, the commit's time as the timestamp, and no random serial number. (packaging/reproducible.sh
    # compares the SBOMs of two clones byte for byte.)
    text = (release / path).read_text()
    cargo_home = Path(os.environ.get("CARGO_HOME", Path.home() / ".cargo"))
    for folder in {REPO, REPO.resolve(), cargo_home, facts.target_dir()}:
        assert str(folder) not in text, f"{path} names the build folder {folder}"
    bom = json.loads(text)
    when = datetime.datetime.fromtimestamp(commit_time(), datetime.timezone.utc)
    assert bom["metadata"]["timestamp"].startswith(when.strftime("%Y-%m-%dT%H:%M:%S")), bom["metadata"]["timestamp"]
    assert "serialNumber" not in bom


def test_each_fmu_names_the_commit_it_was_built_from(fmus):
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True, text=True).stdout.strip()
    for fmu in fmus:
        with zipfile.ZipFile(fmu.path) as z:
            root = ET.fromstring(z.read("modelDescription.xml"))
        assert f"commit {head}" in root.get("generationTool"), (fmu.path, root.get("generationTool"))
        assert root.get("version").startswith(f"{VERSION}+g{head[:12]}"), (fmu.path, root.get("version"))


def ls_ref(fmu) -> dict:
    with zipfile.ZipFile(fmu.path) as z:
        return {n[len(release_fmus.LS_REF) + 1:]: z.read(n) for n in z.namelist()
                if n.startswith(release_fmus.LS_REF + "/")}


def cases():
    return [(f, i) for f in release_fmus.fmus(RELEASE) for i in f.interfaces] if RELEASE.is_dir() else []


@pytest.mark.parametrize("fmu, interface", cases(),
                         ids=lambda c: f"{c.fmi_version}-{c.model}" if isinstance(c, release_fmus.Fmu) else c)
def test_every_reference_result_resimulates_within_its_tolerance(fmu, interface, tmp_path):
    files = ls_ref(fmu)
    manifest = ET.fromstring(files["fmi-ls-manifest.xml"])
    assert manifest.get("{http://fmi-standard.org/fmi-ls-manifest}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    sources = {r.get("source") for r in manifest.iter("Related")}
    assert {f"{interface}_ref.csv", f"{interface}_ref.opt", "reference.exp"} <= sources
    for name in files.keys() - {"fmi-ls-manifest.xml"}:
        assert name in sources, f"{name} is not in the manifest"
    for name in sources:
        (tmp_path / name).write_bytes(files[name])
    opt = release_fmus.read_opt(tmp_path / f"{interface}_ref.opt")
    reference = release_fmus.read_table(tmp_path / f"{interface}_ref.csv")
    stimuli = tmp_path / f"{interface}_in.csv"
    inputs = release_fmus.read_table(stimuli) if stimuli.is_file() else None
    scenario = release_fmus.Fmu(**{**fmu.__dict__, "start": opt["StartTime"], "stop": opt["StopTime"],
                                   "step": opt["StepSize"]})
    result = release_fmus.simulate(scenario, interface, inputs=inputs)
    assert validate_result(result, reference, stop_time=opt["StopTime"]) == 0
    assert np.array_equal(result["time"], reference["time"])
    for name in reference.dtype.names[1:]:
        ref, res = reference[name], result[name]
        scale = max(float(np.max(np.abs(ref))), 1e-12)
        assert np.all(np.abs(res - ref) <= opt["RelTol"] * scale), name


def test_the_compatibility_tree_has_every_case(release, fmus):
    for fmu in fmus:
        for interface in fmu.interfaces:
            for platform in fmu.platforms:
                case = (release / "compatibility" / fmu.fmi_version / interface / platform / "dual-arm-fmus"
                        / VERSION / fmu.model)
                m = fmu.model
                for name in (f"{m}.fmu", f"{m}_ref.csv", f"{m}_ref.opt", "ReadMe.txt", f"{m}_cc.log"):
                    assert (case / name).is_file(), case / name
                assert (case / f"{m}.fmu").read_bytes() == fmu.path.read_bytes()
                log = (case / f"{m}_cc.log").read_text()
                assert "problem:" not in log, log
                if fmu.fmi_version == "2.0":
                    assert validate_test_fmu(str(case)) == []
                if platform in ("linux64", "x86_64-linux"):
                    assert "validate_result against" in log and log.rstrip().endswith("passed"), log


@pytest.mark.parametrize("check", ["sbom", "references"])
def test_the_shipped_verify_script_passes(release, check):
    # What the README tells a user to run in a downloaded release.
    proc = subprocess.run([sys.executable, "verify.py", check], cwd=release, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    if check == "references":
        assert proc.stdout.count("passed") == len(cases())


def build_folders() -> set:
    """The absolute folders of this build that must not reach an FMU: the checkout, cargo's home,
    rustup's home and the target directory, each as given and as resolved ("/" alone says nothing)."""
    home = Path.home()
    folders = {REPO, Path(os.environ.get("CARGO_HOME", home / ".cargo")),
               Path(os.environ.get("RUSTUP_HOME", home / ".rustup")), facts.target_dir()}
    return {str(f) for folder in folders for f in (folder.absolute(), folder.resolve())} - {"/"}


def folders_in(data: bytes, folders: set) -> set:
    """The folders of `folders` that `data` holds, as UTF-8 or as UTF-16 (Windows' wide strings)."""
    return {f for f in folders if f.encode() in data or f.encode("utf-16-le") in data}


def archive_files(name: str, archive):
    """(name, bytes) of every file of the FMU or SSP `archive` (a path or a file object), the FMUs
    inside an SSP opened too."""
    with zipfile.ZipFile(archive) as z:
        for member in z.namelist():
            content = z.read(member)
            yield f"{name}!{member}", content
            if member.endswith(".fmu"):
                yield from archive_files(f"{name}!{member}", io.BytesIO(content))


def built_archives() -> list:
    """Every FMU and SSP of the FMU root (each FMI version's folder) and of the release."""
    roots = [facts.fmu_dir(2), facts.fmu_dir(3), RELEASE / "fmi2", RELEASE / "fmi3"]
    return sorted(p for root in roots for pattern in ("*.fmu", "*.ssp") for p in root.glob(pattern))


@pytest.mark.parametrize("archive", built_archives() or [Path("no FMU built")],
                         ids=lambda p: "/".join(p.parts[-3:]))
def test_no_fmu_holds_a_folder_of_the_build_machine(archive):
    # rustc's --remap-path-prefix (packaging/src/compile.rs) writes these folders under fixed
    # names; a path that escaped it would make a clone at another path build other bytes.
    assert archive.is_file(), f"{archive}: no FMU or SSP built (cargo run --release -p packaging)"
    folders = build_folders()
    libraries = 0
    for name, content in archive_files(str(archive), archive):
        libraries += name.rsplit("!", 1)[1].startswith("binaries/")
        found = folders_in(content, folders)
        assert not found, f"{name} holds the build folder(s) {sorted(found)}"
    assert libraries > 0 or archive.suffix == ".ssp", f"{archive} holds no library"


def test_a_folder_of_the_build_machine_is_found():
    # The search above can fail: a library with the checkout's path appended, as UTF-8 or as
    # UTF-16, is caught; the remapped name alone is not.
    archive = next(iter(built_archives()), None)
    assert archive is not None, "no FMU built"
    library = next(c for n, c in archive_files(str(archive), archive) if "!binaries/" in n)
    folders = build_folders()
    assert folders_in(library, folders) == set()
    for encoding in ("utf-8", "utf-16-le"):
        planted = library + str(REPO / "fmu-core" / "src" / "lib.rs").encode(encoding)
        assert str(REPO.absolute()) in folders_in(planted, folders)
    assert folders_in(library + b"/dual-arm/fmu-core/src/lib.rs", folders) == set()
