"""Fixtures for the FMU tests: where the FMUs are, each extracted once with what the tests require
of it, instances with a recording logger that are always freed, and the reference run of the
refused-call tests.

`fmu` runs a test on each FMU in turn (the conformance tests); a test module about one FMU
overrides it with that FMU's package, and `make` and `reference` follow. `fmu3`, `make3` and
`reference3` are the same for the FMI 3.0 FMUs (`facts.fmu_dir(3)`), `packages3` both of them."""

from __future__ import annotations

from pathlib import Path

import pytest
import controller_spec
import fmi_host
import plant_spec
from dualarm import facts
from dualarm.cosim import versions
from dualarm.cosim.fmus import Unpacked, fmu_path
from fmu_spec import Spec

REPO = Path(__file__).resolve().parent.parent
_REPORT = pytest.StashKey[dict]()
SPECS = {spec.name: spec for spec in (plant_spec.SPEC, controller_spec.SPEC)}
# The FMI versions whose FMUs declare Model Exchange beside Co-Simulation: the Model Exchange
# tests run for these, and test_model_exchange.py checks that exactly these FMUs declare it.
MODEL_EXCHANGE_VERSIONS = (2, 3)


def locate(name: str, suffix: str = ".fmu", folder=None) -> Path:
    """The packaged file `name` + `suffix` (in `folder`, default the FMI 2.0 FMUs'); a test fails
    (never skips) where it is missing, so that a green run means the file was tested."""
    try:
        return Path(fmu_path(name, suffix, folder))
    except FileNotFoundError as e:
        pytest.fail(str(e), pytrace=False)


class Fmu(Unpacked):
    """One packaged FMU for the session: its archive, model description, an extracted copy, and
    what the tests require of it."""

    def __init__(self, spec: Spec, tmp_path_factory, folder=None):
        super().__init__(str(locate(spec.model_identifier, folder=folder)),
                         str(tmp_path_factory.mktemp(spec.model_identifier)))
        self.spec = spec


def _instances(fmu: Fmu, default_name: str):
    """Factory of instances of `fmu` (FMU2Slave or FMU3Slave, by its FMI version). Each has its
    own `messages` list (LogRecords of everything the FMU logged, after fmpy's proxy formatted
    it). All are terminated where possible and freed at teardown, whatever the test did to them."""
    created: list[fmi_host.Slave] = []
    fmi3 = fmu.api is versions.Fmi3

    def make(*, name: str = default_name, guid: str | None = None, logging_on: bool = False,
             instantiate: bool = True) -> fmi_host.Slave:
        slave = fmu.slave(name, guid)
        if fmi3:
            slave.recording_log_message, slave.messages = fmi_host.recording_log_message(name)
        else:
            slave.recording_callbacks, slave.messages = fmi_host.recording_callbacks()
        created.append(slave)
        if instantiate:
            if fmi3:
                slave.instantiate(logMessage=slave.recording_log_message, loggingOn=logging_on)
            else:
                slave.instantiate(callbacks=slave.recording_callbacks, loggingOn=logging_on)
        return slave

    yield make

    prefix = "fmi3" if fmi3 else "fmi2"
    for slave in reversed(created):
        # Raw calls: they return a status instead of raising, so teardown always completes.
        if slave.component:
            getattr(slave.dll, prefix + "Terminate")(slave.component)
            getattr(slave.dll, prefix + "FreeInstance")(slave.component)
            slave.component = None
        slave.freeLibrary()
        if not fmi3:
            fmi_host.forget_callbacks(slave.recording_callbacks)


@pytest.fixture(scope="session")
def plant_package(tmp_path_factory) -> Fmu:
    return Fmu(plant_spec.SPEC, tmp_path_factory)


@pytest.fixture(scope="session")
def controller_package(tmp_path_factory) -> Fmu:
    return Fmu(controller_spec.SPEC, tmp_path_factory)


@pytest.fixture(scope="session")
def packages(plant_package, controller_package) -> dict[str, Fmu]:
    return {"plant": plant_package, "controller": controller_package}


@pytest.fixture(scope="session", params=list(SPECS))
def fmu(request, packages) -> Fmu:
    """Each FMU in turn (by spec name; tests may parametrize it indirectly)."""
    return packages[request.param]


@pytest.fixture
def make(fmu):
    """Factory of instances of `fmu` (see _instances)."""
    yield from _instances(fmu, fmu.spec.name)


def _reference(make, fmu):
    run = fmu.spec.scenario.run(make(name="reference"), fmu.md)
    fmu.spec.check_reference(run)
    return run


@pytest.fixture
def reference(make, fmu):
    """`fmu`'s reference run of the refused-call tests, on an instance of its own."""
    return _reference(make, fmu)


@pytest.fixture(scope="session")
def packages3(tmp_path_factory) -> dict[str, Fmu]:
    """Both FMI 3.0 FMUs, by spec name."""
    return {name: Fmu(spec, tmp_path_factory, facts.fmu_dir(3)) for name, spec in SPECS.items()}


@pytest.fixture(scope="session", params=list(SPECS))
def fmu3(request, packages3) -> Fmu:
    """Each FMI 3.0 FMU in turn (by spec name; tests may parametrize it indirectly)."""
    return packages3[request.param]


@pytest.fixture
def make3(fmu3):
    """Factory of instances of `fmu3` (see _instances)."""
    yield from _instances(fmu3, fmu3.spec.name)


@pytest.fixture
def reference3(make3, fmu3):
    """`fmu3`'s reference run of the refused-call tests, on an instance of its own."""
    return _reference(make3, fmu3)


@pytest.fixture(scope="session")
def plant_fmu(plant_package) -> Path:
    return Path(plant_package.path)


@pytest.fixture(scope="session")
def plant_md(plant_package):
    return plant_package.md


@pytest.fixture
def make_plant(plant_package):
    """Factory of plant instances (see _instances)."""
    yield from _instances(plant_package, "plant")


@pytest.fixture(scope="session")
def controller_md(controller_package):
    return controller_package.md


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
