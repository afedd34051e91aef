"""Figures in the manner of the paper's Figs. 5-11, from the recorded runs.

The arms are drawn with the plant's geometry of the run and the reference tips placed with the
controller's nominal one (its d2 and link lengths), each read from the run's parameters; the
approach ends at the controller's t_grasp."""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..cosim.wiring import JOINTS  # noqa: E402

COLORS = {"PID": "tab:blue", "SMC_sign": "tab:orange", "SMC": "tab:green"}
# The runs the paper's figures compare; a single run (`python -m dualarm run`) draws them for itself.
LAWS = ("PID", "SMC_sign", "SMC")


def arms(parameters: dict) -> tuple:
    """(base, link lengths) of arm 1 and arm 2 from a model's parameters: the bases at
    (+d2/2, 0) and (-d2/2, 0), arm 1 with links L[1], L[2], arm 2 with L[3], L[4]."""
    half = parameters["d2"] / 2
    return tuple(((sign * half, 0.0), (parameters[f"L[{2 * arm + 1}]"], parameters[f"L[{2 * arm + 2}]"]))
                 for arm, sign in enumerate((1.0, -1.0)))


def _tips(theta1, theta2, base, lengths):
    x = base[0] + lengths[0] * np.cos(theta1) + lengths[1] * np.cos(theta1 + theta2)
    y = base[1] + lengths[0] * np.sin(theta1) + lengths[1] * np.sin(theta1 + theta2)
    return x, y


def _color(name):
    return COLORS.get(name, "tab:purple")


def save(fig, folder, name, dpi=120):
    """Writes `fig` to `folder`/`name` as PNG and closes it; returns the path."""
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def fig5_disturbances(r, folder):
    fig, axes = plt.subplots(5, 1, figsize=(8, 9), sharex=True)
    for j, ax in zip(JOINTS, axes):
        ax.plot(r.time, r[f"w[{j}]"], lw=0.4)
        ax.set_ylabel(f"w{j} [N m]")
    axes[4].plot(r.time, r["load.m"])
    axes[4].set_ylabel("m(t) [kg]")
    axes[4].set_xlabel("t [s]")
    fig.suptitle("Disturbance torques and load mass (Fig. 5)")
    return save(fig, folder, "fig5_disturbances_mass.png")


def fig6_motion(r, folder):
    fig, ax = plt.subplots(figsize=(7, 5))
    approach = r.time < r.controller_parameters["t_grasp"]
    for tip, style in (("tip1", "-"), ("tip2", "-")):
        ax.plot(r[f"{tip}.x"][approach], r[f"{tip}.y"][approach], ":", color="gray")
        ax.plot(r[f"{tip}.x"][~approach], r[f"{tip}.y"][~approach], style, color="k")
    ax.plot(r["load_ref.x"], r["load_ref.y"], "--", color="tab:red", label="load reference")
    ax.plot(r["load.x"][~approach], r["load.y"][~approach], color="tab:green", label="load centre")
    for t in (0.0, 1.0, 2.0, 3.0, 5.0):
        k = int(np.searchsorted(r.time, t))
        k = min(k, len(r.time) - 1)
        for arm, (base, lengths) in enumerate(arms(r.plant_parameters)):
            q1, q2 = r[f"theta[{2 * arm + 1}]"][k], r[f"theta[{2 * arm + 2}]"][k]
            ex, ey = base[0] + lengths[0] * np.cos(q1), base[1] + lengths[0] * np.sin(q1)
            tx, ty = _tips(q1, q2, base, lengths)
            ax.plot([base[0], ex, tx], [base[1], ey, ty], "o-", color="tab:blue", alpha=0.3 + 0.14 * t, lw=2)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="lower center")
    ax.set_title("Motion of the arms: approach dotted, transport solid (Fig. 6, SMC)")
    return save(fig, folder, "fig6_motion.png")


def fig7_angles(results, folder, names=("PID", "SMC")):
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for j, ax in zip(JOINTS, axes.flat):
        ref = results[names[-1]]
        ax.plot(ref.time, np.degrees(ref[f"theta_ref[{j}]"]), "k--", lw=1, label="reference")
        for name in names:
            ax.plot(results[name].time, np.degrees(results[name][f"theta[{j}]"]), color=_color(name), lw=0.8, label=name)
        ax.set_ylabel(f"theta{j} [deg]")
    axes[1, 0].set_xlabel("t [s]")
    axes[1, 1].set_xlabel("t [s]")
    axes[0, 0].legend()
    fig.suptitle("Reference and actual joint angles (Fig. 7)")
    return save(fig, folder, "fig7_angles.png")


def fig8_joint_errors(results, folder, names=LAWS):
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for j, ax in zip(JOINTS, axes):
        for name in names:
            ax.plot(results[name].time, np.degrees(results[name][f"e[{j}]"]), color=_color(name), lw=0.6, label=name)
        ax.set_ylabel(f"e{j} [deg]")
    axes[0].legend(ncol=3)
    axes[3].set_xlabel("t [s]")
    fig.suptitle("Tracking errors of the joint angles (Fig. 8)")
    return save(fig, folder, "fig8_joint_errors.png")


def fig9_tip_errors(results, folder, names=LAWS):
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for arm, ax in enumerate(axes):
        for name in names:
            r = results[name]
            # The reference angles are the nominal model's inverse kinematics of the reference
            # tips: its forward kinematics gives them back.
            q1r, q2r = r[f"theta_ref[{2 * arm + 1}]"], r[f"theta_ref[{2 * arm + 2}]"]
            xr, yr = _tips(q1r, q2r, *arms(r.controller_parameters)[arm])
            err = np.hypot(r[f"tip{arm + 1}.x"] - xr, r[f"tip{arm + 1}.y"] - yr)
            ax.plot(r.time, 1e3 * err, color=_color(name), lw=0.6, label=name)
        ax.set_ylabel(f"|tip {arm + 1} error| [mm]")
    axes[0].legend(ncol=3)
    axes[1].set_xlabel("t [s]")
    fig.suptitle("Tracking errors of the arm tips (Fig. 9)")
    return save(fig, folder, "fig9_tip_errors.png")


def fig10_forces(results, folder, names=LAWS):
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for force, ax in zip(("F1", "F2"), axes):
        for name in names:
            ax.plot(results[name].time, results[name][force], color=_color(name), lw=0.6, label=name)
        ax.set_ylabel(f"{force} [N]")
    axes[0].legend(ncol=3)
    axes[1].set_xlabel("t [s]")
    fig.suptitle("Interaction forces (Fig. 10)")
    return save(fig, folder, "fig10_forces.png")


def fig11_torques(results, folder, names=LAWS,
                  title="Applied joint torques: SMC_sign chatters, SMC does not (Fig. 11)"):
    fig, axes = plt.subplots(4, len(names), figsize=(13 * len(names) / 3, 9), sharex=True, sharey="row", squeeze=False)
    for col, name in enumerate(names):
        for j in JOINTS:
            ax = axes[j - 1, col]
            ax.plot(results[name].time, results[name][f"u[{j}]"], color=_color(name), lw=0.4)
            if col == 0:
                ax.set_ylabel(f"u{j} [N m]")
        axes[0, col].set_title(name)
        axes[3, col].set_xlabel("t [s]")
    fig.suptitle(title)
    return save(fig, folder, "fig11_torques.png")


def fig11_zoom(results, folder, names=LAWS):
    """A close-up of the torques, where chattering is visible sample by sample."""
    fig, ax = plt.subplots(figsize=(9, 4))
    for name in names:
        r = results[name]
        window = (r.time >= 3.0) & (r.time <= 3.05)
        ax.plot(r.time[window], r["u[1]"][window], color=_color(name), lw=0.8, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("u1 [N m]")
    ax.legend()
    ax.set_title("Joint 1 torque, 3.00-3.05 s")
    return save(fig, folder, "fig11_torques_zoom.png")


def all_figures(results: dict, folder: str) -> list:
    os.makedirs(folder, exist_ok=True)
    smc = results["SMC"]
    return [
        fig5_disturbances(smc, folder),
        fig6_motion(smc, folder),
        fig7_angles(results, folder),
        fig8_joint_errors(results, folder),
        fig9_tip_errors(results, folder),
        fig10_forces(results, folder),
        fig11_torques(results, folder),
        fig11_zoom(results, folder),
    ]


def single_run(result, folder: str, name: str) -> list:
    """The same figures for one run (`python -m dualarm run`), labelled `name`."""
    os.makedirs(folder, exist_ok=True)
    results, names = {name: result}, (name,)
    return [
        fig5_disturbances(result, folder),
        fig6_motion(result, folder),
        fig7_angles(results, folder, names),
        fig8_joint_errors(results, folder, names),
        fig9_tip_errors(results, folder, names),
        fig10_forces(results, folder, names),
        fig11_torques(results, folder, names, title=f"Applied joint torques ({name})"),
        fig11_zoom(results, folder, names),
    ]
