"""The controller's reference, written out from the model notes (Eqs. 22, 40-45) independent of the
controller's code: the task-space plan, and the joint angles, rates and accelerations the nominal
arms need to follow it. The expected values of the controller tests, and the measured angles of
their busy runs."""

from __future__ import annotations

import math

import numpy as np

import fmi_host as H
from dualarm import facts

PI = math.pi


def blend(t: float) -> tuple[float, float, float]:
    """s(t) = exp(-50 t^3) and its first two derivatives; s = 1 before the blend starts."""
    if t <= 0.0:
        return 1.0, 0.0, 0.0
    s = math.exp(-50.0 * t ** 3)
    return s, -150.0 * t ** 2 * s, (22500.0 * t ** 4 - 300.0 * t) * s


def blended(start, end, t):
    """Position, velocity, acceleration of p = end + (start - end) s(t)."""
    s, ds, dds = blend(t)
    span = np.subtract(start, end, dtype=float)
    return np.asarray(end, float) + span * s, span * ds, span * dds


def grasp_at(p: dict, t: float) -> bool:
    # A time that is the same instant as t_grasp (facts.toml: within 1e-9 relative) counts as
    # t_grasp (documented), so that a time summed from communication steps does not miss the
    # grasp by rounding.
    return t >= p["t_grasp"] - facts.SAME_INSTANT * max(1.0, abs(p["t_grasp"]))


def task_reference(p: dict, t: float):
    """(grasp, load centre, [(x, v, a) of tip 1, tip 2]): Eqs. (40)-(45)."""
    point = lambda name, which: (p[f"{name}.x{which}"], p[f"{name}.y{which}"])
    if grasp_at(p, t):
        x, v, a = blended(point("load", "i"), point("load", "f"), t - p["t_grasp"])
        half = np.array([p["d1"] / 2, 0.0])
        return True, x, [(x + half, v, a), (x - half, v, a)]
    tips = [blended(point(f"tip{i}", "i"), point(f"tip{i}", "f"), t) for i in (1, 2)]
    return False, np.array(point("load", "i")), tips


def base(p: dict, arm: int) -> tuple[float, float]:
    return (p["d2"] / 2 if arm == 0 else -p["d2"] / 2, 0.0)


def lengths(p: dict, arm: int) -> tuple[float, float]:
    return p[f"L[{2 * arm + 1}]"], p[f"L[{2 * arm + 2}]"]


def jdot_qdot(q, qd, ls) -> np.ndarray:
    """The velocity-product part of the tip acceleration (d/dt J) qd."""
    l1, l2 = ls
    w1, w12 = qd[0], qd[0] + qd[1]
    return np.array([-l1 * math.cos(q[0]) * w1 ** 2 - l2 * math.cos(q[0] + q[1]) * w12 ** 2,
                     -l1 * math.sin(q[0]) * w1 ** 2 - l2 * math.sin(q[0] + q[1]) * w12 ** 2])


def joint_reference(p: dict, t: float, near):
    """theta_ref, omega_ref, alpha_ref and the task reference at t: closed-form inverse kinematics
    on the branches theta2 > 0, theta4 < 0, each angle within pi of `near`, then the rates and
    accelerations through the inverse Jacobian."""
    grasp, load, tips = task_reference(p, t)
    q, qd, qdd = np.empty(4), np.empty(4), np.empty(4)
    for arm, (x, v, a) in enumerate(tips):
        i = slice(2 * arm, 2 * arm + 2)
        ls = lengths(p, arm)
        qa = np.array(H.two_link_ik(x, base(p, arm), ls, elbow_sign=1.0 if arm == 0 else -1.0))
        qa += 2 * PI * np.round((np.asarray(near, float)[i] - qa) / (2 * PI))
        jac = H.two_link_jacobian(qa, ls)
        q[i] = qa
        qd[i] = np.linalg.solve(jac, v)
        qdd[i] = np.linalg.solve(jac, a - jdot_qdot(qa, qd[i], ls))
    return q, qd, qdd, grasp, load, tips

