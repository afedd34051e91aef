"""An animation of the two arms carrying the load, as a GIF (matplotlib's animation with its Pillow writer).

The arms are drawn with the plant's geometry of the run (`figures.arms`), the load as a box of the
plant's width d1 at its centre once grasped (at rest at load.x0, load.y0 before), and the reference
path of the load centre dashed.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402

from .figures import arms  # noqa: E402

# Frames per second of the GIF, and one frame per this much simulated time.
FPS = 20
FRAME = 0.05  # s


def _joints(result, k, base, lengths, first):
    q1, q2 = result[f"theta[{first}]"][k], result[f"theta[{first + 1}]"][k]
    ex, ey = base[0] + lengths[0] * np.cos(q1), base[1] + lengths[0] * np.sin(q1)
    tx, ty = ex + lengths[1] * np.cos(q1 + q2), ey + lengths[1] * np.sin(q1 + q2)
    return [base[0], ex, tx], [base[1], ey, ty]


def gif(result, path: str, title: str = "") -> str:
    """Writes the animation of `result` (recording theta[1..4], load.x, load.y) to `path`."""
    p = result.plant_parameters
    geometry = arms(p)
    grasp_time = result.controller_parameters["t_grasp"]
    frames = np.unique(np.searchsorted(result.time, np.arange(result.time[0], result.time[-1] + 1e-12, FRAME)))
    frames = frames[frames < len(result.time)]
    reach = sum(geometry[0][1]) + abs(geometry[0][0][0])

    fig, ax = plt.subplots(figsize=(5, 4))
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-0.3, reach)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if "load_ref.x" in result.values:
        ax.plot(result["load_ref.x"], result["load_ref.y"], "--", color="tab:red", lw=0.8)
    lines = [ax.plot([], [], "o-", lw=3, color="tab:blue")[0] for _ in geometry]
    load = plt.Rectangle((0, 0), p["d1"], p["d1"], color="tab:green", alpha=0.7)
    ax.add_patch(load)
    label = ax.set_title("")

    def draw(k):
        for arm, (line, (base, lengths)) in enumerate(zip(lines, geometry)):
            line.set_data(*_joints(result, k, base, lengths, 2 * arm + 1))
        t = result.time[k]
        x, y = (result["load.x"][k], result["load.y"][k]) if t >= grasp_time else (p["load.x0"], p["load.y0"])
        load.set_xy((x - p["d1"] / 2, y - p["d1"] / 2))
        label.set_text(f"{title}  t = {t:.2f} s" + ("" if t >= grasp_time else " (approach)"))
        return [*lines, load, label]

    animation = FuncAnimation(fig, draw, frames=frames, blit=False)
    animation.save(path, writer=PillowWriter(fps=FPS), dpi=80)
    plt.close(fig)
    return path
