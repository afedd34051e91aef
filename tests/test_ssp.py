"""DualArm.ssp, the wired system as SSP 1.0, run by fmpy's SSP master and compared with ours; and
the FMI 3.0 pair's DualArm.ssp, the same system of the FMI 3.0 FMUs, read and checked against
their modelDescriptions (fmpy's SSP master instantiates FMI 2.0 FMUs only, so it runs the FMI 2.0
archive alone).

fmpy's SSP master differs from ours in three ways, each allowed for here:
1. Every connector starts at 0 and is only updated after the first step, so in [0, h] the
   controller sees theta = omega = 0 (the arms are really at (0, pi/2, pi, -pi/2)) and answers with
   a torque spike of several kN m (SMC: M Gamma sigma with sigma = lambda * pi), which the plant
   receives over [h, 2h]; the SMC's equivalent-control filter then carries it for a few tau. The
   transient is over after about 50 ms for the torques and 2 s for the tiny SMC error integrals.
2. It is a Jacobi master: all FMUs step with the connector values of the previous step, which
   adds one communication step of delay in the loop.
3. Each result row is labelled with the time at the start of the step, but holds the outputs at
   its end: row k is the state at t_(k+1).
"""

from __future__ import annotations

import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd
from fmpy.ssp.simulation import simulate_ssp

from conftest import locate
from dualarm import facts, paper
from dualarm.cosim.master import load_pair

STOP, H = 5.0, 1e-4


# The FMI major version of each version's DualArm.ssp, which is in that version's FMU folder.
SSPS = {"2.0": 2, "3.0": 3}


@pytest.fixture(scope="module")
def ssp_path():
    return str(locate("DualArm", ".ssp"))


@pytest.fixture(scope="module")
def both(ssp_path, tmp_path_factory):
    ssp = simulate_ssp(ssp_path, stop_time=STOP, step_size=H)
    ours = paper.simulate(load_pair(str(tmp_path_factory.mktemp("ssp-ref"))), paper.Run("SMC", "SMC"), STOP, H)
    return ssp, ours


@pytest.mark.parametrize("version", SSPS)
def test_ssd_is_valid_and_wires_the_loop(version):
    ssd = read_ssd(str(locate("DualArm", ".ssp", facts.fmu_dir(SSPS[version]))), validate=True)  # raises on an XSD violation
    names = {c.name: c.source for c in ssd.system.elements}
    assert names == {"plant": "resources/DualArmPlant.fmu", "controller": "resources/DualArmController.fmu"}
    wires = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    expected = {("plant", f"{q}[{j}]", "controller", f"{q}[{j}]") for q in ("theta", "omega") for j in range(1, 5)}
    expected |= {("controller", f"u[{j}]", "plant", f"u[{j}]") for j in range(1, 5)}
    expected |= {("controller", "grasp", "plant", "grasp")}
    assert wires == expected


@pytest.mark.parametrize("version", SSPS)
def test_connectors_are_variables_of_the_fmus_it_carries(version, tmp_path):
    path = locate("DualArm", ".ssp", facts.fmu_dir(SSPS[version]))
    ssd = read_ssd(str(path), validate=True)
    with zipfile.ZipFile(path) as archive:
        archive.extractall(tmp_path)
    for component in ssd.system.elements:
        md = read_model_description(str(tmp_path / component.source))
        assert md.fmiVersion == version, component.source
        variables = {v.name: v for v in md.modelVariables}
        assert component.connectors, component.name
        for connector in component.connectors:
            variable = variables.get(connector.name)
            assert variable is not None, f"{component.source} has no variable {connector.name}"
            assert variable.causality == connector.kind, connector.name


def test_first_step_sees_zero_connectors(both):
    ssp, ours = both
    # Row 0 is the controller's answer to theta = 0: a spike, where our master starts smoothly.
    assert abs(ssp["controller.u[3]"][0]) > 1000.0
    assert abs(ours["u[3]"][1]) < 200.0


def test_trajectories_agree_with_our_master(both):
    ssp, ours = both
    n = len(ssp)
    assert n == round(STOP / H)
    for j in range(1, 5):
        # Row k of the SSP result is the state at t_(k+1), our index k + 1.
        diff = np.degrees(np.abs(ssp[f"plant.theta[{j}]"] - ours[f"theta[{j}]"][1 : n + 1]))
        # The start spike moves the arms by a few hundredths of a degree; the delay of the
        # Jacobi loop keeps a smaller difference afterwards.
        assert diff.max() < 0.1, f"theta[{j}] differs by up to {diff.max():.4f} deg"
        assert diff[int(0.05 / H) :].max() < 0.04, f"theta[{j}] after 50 ms: {diff[500:].max():.4f} deg"
    assert ssp["plant.load.x"][-1] == pytest.approx(ours["load.x"][-1], abs=1e-5)
    assert ssp["plant.load.y"][-1] == pytest.approx(ours["load.y"][-1], abs=1e-5)


def test_integrals_agree_once_the_start_transient_is_over(both):
    ssp, ours = both
    n = len(ssp)

    def since(series_ssp, series_ours, t):
        k = int(round(t / H))
        # SSP row k - 1 and our index k are both the value at t.
        return series_ssp[-1] - series_ssp[k - 1], series_ours[n] - series_ours[k]

    for j in range(1, 5):
        a, b = since(ssp[f"controller.ise_u[{j}]"], ours[f"ise_u[{j}]"], 0.05)
        assert a == pytest.approx(b, rel=0.01), f"ISE(u{j}) after 50 ms"
        a, b = since(ssp[f"controller.ise_e[{j}]"], ours[f"ise_e[{j}]"], 2.0)
        assert a == pytest.approx(b, rel=0.02), f"ISE(e{j}) after 2 s"
