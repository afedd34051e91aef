"""Fixtures for the FMU tests: where the FMUs are, their model descriptions, extracted copies,
and instances with a recording logger that are always freed."""

from __future__ import annotations

from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

import fmi_host
from dualarm import facts

REPO = Path(__file__).resolve().parent.parent
_REPORT = pytest.StashKey[dict]()
BUILD_HINT = "build it with `cargo run --release -p packaging` (writes target/fmu/)"


def fmu_dir() -> Path:
    return facts.fmu_dir()


def locate(model_identifier: str) -> Path:
    path = fmu_dir() / f"{model_identifier}.fmu"
    if not path.is_file():
        # A missing FMU is a failure, never a skip: a green run must mean the FMU was tested.
        pytest.fail(
            f"{path} not found: {BUILD_HINT}, or point DUALARM_FMU_DIR at the folder holding it",
            pytrace=False,
        )
    return path


class Fmu:
    """One packaged FMU for the session: its archive, model description and an extracted copy."""

    def __init__(self, model_identifier: str, tmp_path_factory):
        self.path = locate(model_identifier)
        self.md = read_model_description(str(self.path))
        self.dir = tmp_path_factory.mktemp(model_identifier)
        fmpy.extract(str(self.path), unzipdir=str(self.dir))


def _fmu(fixture_name: str, model_identifier: str):
    @pytest.fixture(scope="session", name=fixture_name)
    def fixture(tmp_path_factory) -> Fmu:
        return Fmu(model_identifier, tmp_path_factory)
    return fixture


def _instances(fmu: Fmu, default_name: str):
    """Factory of instances of `fmu`. Each has its own `messages` list (LogRecords of everything
    the FMU logged, after fmpy's proxy formatted it). All are terminated where possible and
    freed at teardown, whatever the test did to them."""
    created: list[FMU2Slave] = []

    def make(*, name: str = default_name, guid: str | None = None, logging_on: bool = False,
             instantiate: bool = True) -> FMU2Slave:
        slave = FMU2Slave(
            guid=guid if guid is not None else fmu.md.guid,
            unzipDirectory=str(fmu.dir),
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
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


# The archive, description and extracted copy of each FMU, for the fixtures below.
plant_package = _fmu("plant_package", "DualArmPlant")
controller_package = _fmu("controller_package", "DualArmController")


@pytest.fixture(scope="session")
def plant_fmu(plant_package) -> Path:
    return plant_package.path


@pytest.fixture(scope="session")
def plant_md(plant_package):
    return plant_package.md


@pytest.fixture(scope="session")
def plant_dir(plant_package) -> Path:
    """The plant FMU extracted once for the whole session."""
    return plant_package.dir


@pytest.fixture
def make_plant(plant_package):
    """Factory of plant instances (see _instances)."""
    yield from _instances(plant_package, "plant")


@pytest.fixture(scope="session")
def controller_fmu(controller_package) -> Path:
    return controller_package.path


@pytest.fixture(scope="session")
def controller_md(controller_package):
    return controller_package.md


@pytest.fixture(scope="session")
def controller_dir(controller_package) -> Path:
    """The controller FMU extracted once for the whole session."""
    return controller_package.dir


@pytest.fixture
def make_controller(controller_package):
    """Factory of controller instances (see _instances)."""
    yield from _instances(controller_package, "controller")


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
