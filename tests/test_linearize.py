"""The plant linearised at rest from its FMU's directional derivatives, in the FMI versions whose FMUs declare it (conftest.MODEL_EXCHANGE_VERSIONS): A's eigenvalues equal those of a finite-difference Jacobian, the structure the kinematics dictates, the files and the figure of `dualarm linearize`.

Independent truths: second-order forward differences of the FMU's own derivatives (GetDerivatives after
SetContinuousStates / SetReal: no directional derivative involved); theta' = omega (so A's theta
rows are unit rows on omega, and B's are zero); and the operating point is a rest (x' = 0 there).
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import MODEL_EXCHANGE_VERSIONS
from dualarm.commands import linearize as command
from dualarm.cosim import linearization as lin
from dualarm.cosim.master import cleanup, load_pair
from dualarm.cosim.wiring import JOINTS

VERSIONS = MODEL_EXCHANGE_VERSIONS


@pytest.fixture(scope="module")
def linearized(tmp_path_factory):
    """(exact, finite differences) at the default operating point, by FMI version."""
    out = {}
    for fmi in VERSIONS:
        loop = load_pair(str(tmp_path_factory.mktemp(f"lin{fmi}")), fmi=fmi)
        try:
            out[fmi] = command.linearize(loop.plant, loop.controller)
        finally:
            cleanup(loop)
    return out


@pytest.mark.parametrize("fmi", VERSIONS)
def test_eigenvalues_from_directional_derivatives_equal_finite_differences(linearized, fmi):
    exact, fd = linearized[fmi]
    eig, eig_fd = exact.eigenvalues(), fd.eigenvalues()
    assert len(eig) == len(exact.states) >= 8
    gaps = lin.match(eig, eig_fd)
    assert np.all(gaps <= 1e-6 * np.maximum(1.0, np.abs(eig))), (eig, eig_fd)


@pytest.mark.parametrize("fmi", VERSIONS)
def test_the_matrices_have_the_kinematic_structure_and_agree_with_finite_differences(linearized, fmi):
    exact, fd = linearized[fmi]
    for j in JOINTS:
        row = exact.states.index(f"theta[{j}]")
        unit = np.zeros(len(exact.states))
        unit[exact.states.index(f"omega[{j}]")] = 1.0
        assert np.array_equal(exact.A[row], unit)
        assert np.array_equal(exact.B[row], np.zeros(len(exact.inputs)))
    for name in "ABCD":
        a, b = getattr(exact, name), getattr(fd, name)
        scale = max(1.0, float(np.max(np.abs(a))))
        assert np.max(np.abs(a - b)) <= 1e-6 * scale, name


@pytest.mark.parametrize("fmi", VERSIONS)
def test_the_default_operating_point_is_the_grasped_pose_at_rest(linearized, fmi):
    exact, _ = linearized[fmi]
    point = exact.point
    assert point["time"] == command.DEFAULT_TIME
    assert all(point["states"][f"omega[{j}]"] == 0.0 for j in JOINTS)
    # The holding torques balance the squeeze on the tips: not zero, and at rest x' = 0.
    torques = np.array([point["inputs"][f"u[{j}]"] for j in JOINTS])
    assert np.max(np.abs(torques)) > 1.0
    loop = load_pair(fmi=fmi)
    try:
        with lin.operating_point(loop.plant, time=point["time"], parameters=command.QUIET,
                                 inputs={"grasp": True, **point["inputs"]}, states=point["states"]) as p:
            assert np.max(np.abs(p.derivatives())) < 1e-9
    finally:
        cleanup(loop)


def test_the_command_writes_the_matrices_their_names_and_the_bode_plot(tmp_path):
    done = subprocess.run([sys.executable, "-m", "dualarm", "linearize", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "eigenvalues of A" in done.stdout
    saved = np.load(tmp_path / "linearization.npz")
    names = json.loads((tmp_path / "linearization.json").read_text())
    assert saved["A"].shape == (len(names["states"]),) * 2
    assert saved["B"].shape == (len(names["states"]), len(names["inputs"]))
    assert saved["C"].shape == (len(names["outputs"]), len(names["states"]))
    for name in "ABCD":
        assert np.array_equal(np.loadtxt(tmp_path / f"{name}.csv", delimiter=",", ndmin=2), saved[name])
    png = (tmp_path / "bode.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 10_000
