"""Fixtures for the FMU tests: where the FMUs are, their model descriptions, extracted copies,
and instances with a recording logger that are always freed."""

from __future__ import annotations

import os
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

import fmi_host

REPO = Path(__file__).resolve().parent.parent
_REPORT = pytest.StashKey[dict]()
BUILD_HINT = "build it with `cargo run --release -p packaging` (writes target/fmu/)"


def fmu_dir() -> Path:
    return Path(os.environ.get("DUALARM_FMU_DIR", REPO / "target" / "fmu"))


def locate(model_identifier: str) -> Path:
    path = fmu_dir() / f"{model_identifier}.fmu"
    if not path.is_file():
        # A missing FMU is a failure, never a skip: a green run must mean the FMU was tested.
        pytest.fail(
            f"{path} not found: {BUILD_HINT}, or point DUALARM_FMU_DIR at the folder holding it",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> Path:
    return locate("DualArmPlant")


@pytest.fixture(scope="session")
def plant_md(plant_fmu):
    return read_model_description(str(plant_fmu))


@pytest.fixture(scope="session")
def plant_dir(plant_fmu, tmp_path_factory) -> Path:
    """The plant FMU extracted once for the whole session."""
    target = tmp_path_factory.mktemp("DualArmPlant")
    fmpy.extract(str(plant_fmu), unzipdir=str(target))
    return target


@pytest.fixture
def make_plant(plant_md, plant_dir):
    """Factory of plant instances. Each has its own `messages` list (LogRecords of everything
    the FMU logged, after fmpy's proxy formatted it). All are terminated where possible and
    freed at teardown, whatever the test did to them."""
    created: list[FMU2Slave] = []

    def make(*, name: str = "plant", guid: str | None = None, logging_on: bool = False,
             instantiate: bool = True) -> FMU2Slave:
        slave = FMU2Slave(
            guid=guid if guid is not None else plant_md.guid,
            unzipDirectory=str(plant_dir),
            modelIdentifier=plant_md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        slave.recording_callbacks, slave.messages = fmi_host.recording_callbacks()
        created.append(slave)
        if instantiate:
            slave.instantiate(callbacks=slave.recording_callbacks, loggingOn=logging_on)
        return slave

    yield make

    for slave in reversed(created):
        # Raw calls: they return a status instead of raising, so teardown always completes.
        if slave.component:
            slave.dll.fmi2Terminate(slave.component)
            slave.dll.fmi2FreeInstance(slave.component)
            slave.component = None
        slave.freeLibrary()
        fmi_host.forget_callbacks(slave.recording_callbacks)



@pytest.fixture
def report(request):
    """Records a figure (e.g. a timing) for the summary printed at the end of the run."""
    figures = request.config.stash.setdefault(_REPORT, {})

    def add(what: str, value: str) -> None:
        figures[f"{request.node.name}: {what}"] = value

    return add


def pytest_terminal_summary(terminalreporter, config):
    figures = config.stash.get(_REPORT, {})
    if figures:
        terminalreporter.section("DualArm FMU figures")
        for what, value in figures.items():
            terminalreporter.write_line(f"{what}: {value}")
