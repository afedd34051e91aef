"""`dualarm linearize`: A, B, C, D of the plant at an operating point from its FMU's directional derivatives, their files, A's eigenvalues and a Bode plot per joint.

The default operating point is the paper's grasped pose at rest at the end of its run: t = 5 s
(the load's mass stepped), `grasp` true, the joint angles the controller's reference at that time
(its own inverse kinematics; the transport has ended there, so the reference velocities are 0),
velocities 0, the load's filtered acceleration 0, no generated noise, and the torques that hold
that state at rest (x' = 0, found from the exact B). `--time`, `--state NAME=VALUE`,
`--input NAME=VALUE` and `--set NAME=VALUE` (a plant parameter) change it; a torque given by
`--input` is kept, the others still hold the rest.

Written to --out: linearization.npz (A, B, C, D, the eigenvalues), A.csv, B.csv, C.csv, D.csv,
linearization.json (the names of the states, inputs and outputs, the operating point and the
eigenvalues), bode.png (u[i] -> theta[i] for each joint). The eigenvalues are printed beside
those of a forward finite-difference Jacobian of the FMU's derivatives, the check on the exact
ones.
"""

from __future__ import annotations

import json
import os
import tempfile

import numpy as np

from ..cosim import linearization as lin
from ..cosim.fmus import Instance
from ..cosim.master import cleanup, load_pair
from ..cosim.wiring import GRASP, JOINTS, MEASUREMENTS, TORQUES
from ..studies.scenario import parse_sets

# The paper's run ends here: the default time of the operating point.
DEFAULT_TIME = 5.0
QUIET = {"noise.sigma": 0.0}


def reference_pose(controller, time: float) -> dict:
    """The controller's reference joint angles and velocities at `time` (a Co-Simulation
    instance initialized there), as plant state values by name."""
    inst = Instance(controller, "reference")
    try:
        inst.api.enter_initialization(inst.slave, time, None)
        inst.slave.exitInitializationMode()
        inst.initialized = True
        refs = inst.get_real([f"theta_ref[{j}]" for j in JOINTS] + [f"omega_ref[{j}]" for j in JOINTS])
    finally:
        inst.close()
    return dict(zip(MEASUREMENTS, refs))


def outputs_of(md) -> list:
    from . import run

    return run.outputs(md)


def linearize(plant, controller, time=DEFAULT_TIME, states=None, inputs=None, parameters=None):
    """(exact, finite-difference) Linearization of `plant` at the operating point the module
    describes, with `states`, `inputs` and `parameters` (by name) over the defaults."""
    states = {**reference_pose(controller, time), **(states or {})}
    given = dict(inputs or {})
    point_inputs = {GRASP: True, **given}
    parameters = {**QUIET, **(parameters or {})}
    outputs = outputs_of(plant.md)
    with lin.operating_point(plant, time=time, parameters=parameters, inputs=point_inputs, states=states) as p:
        free = [u for u in TORQUES if u not in given]
        if free:  # the torques that make the joint accelerations omega' zero
            lin.equilibrium_inputs(p, free, [p.states.index(s) for s in p.states if s.startswith("omega[")])
        exact = lin.directional(p, TORQUES, outputs)
        fd = lin.finite_differences(p, TORQUES, outputs)
    return exact, fd


def write(result: lin.Linearization, out: str, fd: lin.Linearization | None = None) -> list:
    os.makedirs(out, exist_ok=True)
    eig = result.eigenvalues()
    paths = [os.path.join(out, "linearization.npz")]
    np.savez(paths[0], A=result.A, B=result.B, C=result.C, D=result.D, eigenvalues=eig)
    for name in "ABCD":
        paths.append(os.path.join(out, f"{name}.csv"))
        np.savetxt(paths[-1], getattr(result, name), delimiter=",", fmt="%.17g")
    paths.append(os.path.join(out, "linearization.json"))
    doc = {"states": result.states, "inputs": result.inputs, "outputs": result.outputs,
           "operating_point": result.point,
           "eigenvalues": [[float(e.real), float(e.imag)] for e in eig]}
    if fd is not None:
        doc["eigenvalues_finite_differences"] = [[float(e.real), float(e.imag)] for e in fd.eigenvalues()]
    with open(paths[-1], "w") as f:
        json.dump(doc, f, indent=1)
    paths.append(bode(result, os.path.join(out, "bode.png")))
    return paths


def bode(result: lin.Linearization, path: str, omega=None) -> str:
    """Magnitude and phase of u[i] -> theta[i] for each joint."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    omega = np.logspace(-1, 4, 400) if omega is None else omega
    fig, (mag, phase) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for j in JOINTS:
        g = result.frequency_response(f"theta[{j}]", f"u[{j}]", omega)
        mag.semilogx(omega, 20 * np.log10(np.abs(g)), label=f"u[{j}] -> theta[{j}]")
        phase.semilogx(omega, np.degrees(np.unwrap(np.angle(g))))
    mag.set_ylabel("magnitude, dB (rad / N m)")
    phase.set_ylabel("phase, deg")
    phase.set_xlabel("frequency, rad/s")
    mag.legend()
    for ax in (mag, phase):
        ax.grid(True, which="both", alpha=0.3)
    t = result.point.get("time")
    fig.suptitle(f"The plant linearised at t = {t} s: each joint's torque to its angle")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(time, states, inputs, sets, out, fmi: int = 2) -> int:
    loop = load_pair(tempfile.mkdtemp(prefix="dualarm-"), fmi=fmi)
    try:
        exact, fd = linearize(loop.plant, loop.controller, time, parse_sets(states), parse_sets(inputs),
                              parse_sets(sets))
    finally:
        cleanup(loop)
    print(f"The plant (FMI {fmi}) linearised at t = {time} s: {len(exact.states)} states, "
          f"{len(exact.inputs)} inputs, {len(exact.outputs)} outputs")
    print("operating point:", ", ".join(f"{k} = {v:.6g}" for k, v in exact.point["states"].items()))
    print("holding torques:", ", ".join(f"{k} = {v:.6g}" for k, v in exact.point["inputs"].items()))
    eig, eig_fd = exact.eigenvalues(), fd.eigenvalues()
    gaps = lin.match(eig, eig_fd)
    print("\neigenvalues of A (directional derivatives)   finite differences    |difference|")
    for i in np.argsort(eig.real):
        k = int(np.argmin(np.abs(eig_fd - eig[i])))
        print(f"  {eig[i].real:14.6f} {eig[i].imag:+14.6f}j   {eig_fd[k].real:14.6f} {eig_fd[k].imag:+14.6f}j"
              f"   {gaps[i]:.2e}")
    print(f"largest |A - A_fd| = {np.max(np.abs(exact.A - fd.A)):.3e}, |B - B_fd| = {np.max(np.abs(exact.B - fd.B)):.3e}")
    print()
    for path in write(exact, out, fd):
        print("wrote", path)
    return 0
