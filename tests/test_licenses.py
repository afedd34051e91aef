"""The licences each FMU carries, FMI 2.0 and FMI 3.0, alone and inside its DualArm.ssp:
documentation/licenses/ with the project's LICENSE-MIT and LICENSE-APACHE and a license.txt naming
every crate its library is built from (the export crate's normal dependencies, read from `cargo
tree`, not listed here), and modelDescription.xml's `license` and `copyright` attributes."""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import pytest

from conftest import REPO, locate
from dualarm import facts

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

LICENSES = "documentation/licenses"
OWN = ("LICENSE-MIT", "LICENSE-APACHE")
# The Rust targets packaging builds the libraries for: a crate that any of them links is in the FMU.
TARGETS = list(facts.TARGETS)
# (FMI version, modelIdentifier, export crate): the crate whose dependency tree is in that FMU's
# library.
FMUS = [
    ("2.0", "DualArmPlant", "fmu-plant-fmi2"),
    ("2.0", "DualArmController", "fmu-controller-fmi2"),
    ("3.0", "DualArmPlant", "fmu-plant-fmi3"),
    ("3.0", "DualArmController", "fmu-controller-fmi3"),
]
# The FMI major version of each version's FMUs and SSP (their folder: facts.fmu_dir).
FOLDERS = {"2.0": 2, "3.0": 3}


def _toml(name: str) -> dict:
    with open(REPO / name, "rb") as f:
        return tomllib.load(f)


WORKSPACE_LICENSE = _toml("Cargo.toml")["workspace"]["package"]["license"]
COPYRIGHT = _toml("facts.toml")["project"]["copyright"]


def cargo(*args: str) -> str:
    """The standard output of cargo with `args`, run in the workspace."""
    program = os.environ.get("CARGO") or shutil.which("cargo")
    if program is None:
        pytest.fail("cargo not found on PATH: the FMUs' dependency trees cannot be read", pytrace=False)
    proc = subprocess.run([program, *args], cwd=REPO, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        pytest.fail(f"cargo {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr}", pytrace=False)
    return proc.stdout


@pytest.fixture(scope="module")
def metadata() -> dict:
    """`cargo metadata` of the workspace: every package's source and licence."""
    return json.loads(cargo("metadata", "--format-version", "1", "--locked"))


@pytest.fixture(scope="module")
def linked(metadata) -> dict[str, list[dict]]:
    """For each export crate, it and every crate it reaches through normal dependencies on the
    FMUs' platforms (any of them), as cargo metadata's package records. Build and dev dependencies are left out:
    neither is in the library. cargo tree gives the crates, with the features a build of that
    crate alone turns on (cargo metadata's graph has those of the whole workspace)."""
    trees = {}
    for _, _, package in FMUS:
        targets = [a for t in TARGETS for a in ("--target", t)]
        tree = cargo("tree", "--locked", "-p", package, "-e", "normal", *targets,
                     "--prefix", "none", "--format", "{p}")
        # One "name vVERSION [(path)] [(proc-macro)] [(*)]" a line.
        names = {tuple(m) for m in re.findall(r"^(\S+) v(\S+)", tree, re.MULTILINE)}
        trees[package] = [p for p in metadata["packages"] if (p["name"], p["version"]) in names]
    return trees


def packaged(version: str, name: str, suffix: str = ".fmu"):
    """The path of `name` + `suffix` among the packaged files of FMI `version`."""
    return locate(name, suffix, facts.fmu_dir(FOLDERS[version]))


def fmu_bytes(where: str, version: str, model_identifier: str) -> bytes:
    """The FMU as packaging wrote it (`fmu`) or as its version's DualArm.ssp carries it (`ssp`)."""
    if where == "fmu":
        return packaged(version, model_identifier).read_bytes()
    with zipfile.ZipFile(packaged(version, "DualArm", ".ssp")) as archive:
        return archive.read(f"resources/{model_identifier}.fmu")


def test_cargo_about_reads_the_trees_of_every_platform():
    # about.toml cannot read facts.toml: its target list is checked against it here.
    assert sorted(_toml("about.toml")["targets"]) == sorted(TARGETS)


@pytest.mark.parametrize("version, model_identifier, package", FMUS)
def test_the_ssp_carries_the_fmus_unchanged(version, model_identifier, package):
    assert fmu_bytes("ssp", version, model_identifier) == fmu_bytes("fmu", version, model_identifier)


@pytest.mark.parametrize("where", ["fmu", "ssp"])
@pytest.mark.parametrize("version, model_identifier, package", FMUS)
def test_the_fmu_carries_its_licences(where, version, model_identifier, package, linked):
    with zipfile.ZipFile(io.BytesIO(fmu_bytes(where, version, model_identifier))) as fmu:
        names = set(fmu.namelist())
        for name in ("license.txt", *OWN):
            assert f"{LICENSES}/{name}" in names, f"{model_identifier}.fmu ({where}) has no {LICENSES}/{name}"
        for name in OWN:
            assert fmu.read(f"{LICENSES}/{name}") == (REPO / name).read_bytes(), name
        notice = fmu.read(f"{LICENSES}/license.txt").decode()
        assert COPYRIGHT in fmu.read(f"{LICENSES}/LICENSE-MIT").decode()

    assert "Rust's standard library" in notice and "MIT OR Apache-2.0" in notice
    # The crate lists come before the licence texts, one indented "name version[: licence]" a line.
    lists = notice.split("\nLicence texts\n")[0]
    listed = set(re.findall(r"^    (\S+) (\S+?)(?::.*)?$", lists, re.MULTILINE))
    # The crates each licence text is given for, from the text's heading line.
    with_text = {
        tuple(krate.split(" "))
        for heading in re.findall(r"^==== .*?, for: (.*)$", notice, re.MULTILINE)
        for krate in heading.split(", ")
    }
    crates = linked[package]
    assert len(crates) > 10, "the dependency tree came out implausibly small"
    # Every crate of the tree, and no other (say, a dev or build dependency). The notices are
    # committed: one that no longer matches the tree is written anew by scripts/licenses.sh.
    tree = {(krate["name"], krate["version"]) for krate in crates}
    assert listed == tree, (
        f"packaging/licenses/{package}.txt is out of date (run `bash scripts/licenses.sh`): "
        f"missing {sorted(tree - listed)}, not in the library {sorted(listed - tree)}"
    )
    for krate in crates:
        key = (krate["name"], krate["version"])
        if krate["source"] is not None:
            assert key in with_text, f"license.txt of {model_identifier} has no licence text for {key}"
        else:
            # The project's own crates: under LICENSE-MIT / LICENSE-APACHE, beside the notice.
            assert krate["license"] == WORKSPACE_LICENSE, key


@pytest.mark.parametrize("version, model_identifier, package", FMUS)
def test_model_description_names_the_workspace_licence(version, model_identifier, package, metadata):
    with zipfile.ZipFile(packaged(version, model_identifier)) as fmu:
        root = ET.fromstring(fmu.read("modelDescription.xml"))
    assert root.get("fmiVersion") == version
    assert root.get("license") == WORKSPACE_LICENSE
    assert root.get("copyright") == COPYRIGHT
    export = next(p for p in metadata["packages"] if p["name"] == package)
    assert export["license"] == WORKSPACE_LICENSE
