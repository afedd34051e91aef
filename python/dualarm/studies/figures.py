"""A study's figures: each metric's distribution per case, a metric against each swept axis, and the paper targets."""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from ..cosim.wiring import JOINTS  # noqa: E402
from ..metrics import OK  # noqa: E402
from ..paper.figures import COLORS, save  # noqa: E402
from ..paper.published import TARGETS  # noqa: E402
from . import report  # noqa: E402
from .study import Study  # noqa: E402

# A study's figures are many panels: a lower resolution keeps them small.
DPI = 90


def _grid(n):
    cols = min(4, n)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.8 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes.flat


def _log_scale(values) -> bool:
    v = np.asarray(values, float)
    return bool(np.all(v > 0) and v.max() / v.min() > 50)


def distributions(table, study: Study, folder) -> str:
    """One box plot per metric, a box per case."""
    ok = table[table["status"] == OK]
    chosen = report.chosen(study)
    fig, axes = _grid(len(chosen))
    cases = [c.name for c in study.cases]
    for ax, m in zip(axes, chosen):
        data = [ok[ok["case"] == c][m].to_numpy(float) for c in cases]
        ax.boxplot(data, whis=(5, 95), showfliers=True, flierprops={"markersize": 2})
        ax.set_xticks(range(1, len(cases) + 1), cases, rotation=30, fontsize=7)
        ax.set_title(m, fontsize=9)
        if _log_scale(np.concatenate(data)):
            ax.set_yscale("log")
    fig.suptitle(f"{study.name}: distributions per case (whiskers 5-95 %)")
    return save(fig, folder, "distributions.png", DPI)


def against(table, study: Study, axis: str, folder) -> str:
    """Each chosen metric against `axis`, a line per case (and per value of a second swept axis;
    over any other axes, and over the seeds, the median, with the 5-95 % band)."""
    ok = table[table["status"] == OK]
    chosen = report.chosen(study)
    fig, axes = _grid(len(chosen))
    for ax, m in zip(axes, chosen):
        for c_i, case in enumerate(study.cases):
            runs = ok[ok["case"] == case.name]
            if axis not in study.axes(case) or runs.empty:
                continue
            others = [a for a in study.axes(case) if a != axis and a in study.grid | case.grid]
            second = others[0] if others else None
            groups = runs.groupby(second) if second else [(None, runs)]
            for k, (value, part) in enumerate(groups):
                stats = part.groupby(axis)[m].quantile([0.05, 0.5, 0.95]).unstack()
                label = case.name if second is None else f"{case.name}, {second} = {value:g}"
                color = COLORS.get(case.name, f"C{c_i}") if second is None else f"C{k}"
                style = ["-", "--", ":", "-."][c_i % 4] if second else "-"
                ax.plot(stats.index, stats[0.5], style, color=color, marker=".", label=label)
                if len(part) > len(stats):
                    ax.fill_between(stats.index, stats[0.05], stats[0.95], color=color, alpha=0.2)
        ax.set_title(m, fontsize=9)
        ax.set_xlabel(axis, fontsize=8)
        if _log_scale(ok[axis].dropna()):
            ax.set_xscale("log")
        if _log_scale(ok[m].dropna()):
            ax.set_yscale("log")
    axes[0].legend(fontsize=6)
    fig.suptitle(f"{study.name}: metrics against {axis}")
    return save(fig, folder, f"against_{axis.replace('.', '_').replace('[', '').replace(']', '')}.png", DPI)


def heatmaps(table, study: Study, axes2: list, folder) -> str:
    """Each chosen metric over the two grid axes, a panel per case (the median over any seeds
    and draws), the value written in each cell."""
    ok = table[table["status"] == OK]
    chosen = report.chosen(study)
    cases = [c for c in study.cases if [a for a in study.axes(c) if a in study.grid | c.grid] == axes2]
    fig, panels = plt.subplots(len(chosen), len(cases), figsize=(3.6 * len(cases), 3.0 * len(chosen)), squeeze=False,
                               layout="constrained")
    x_axis, y_axis = axes2
    for row, m in zip(panels, chosen):
        values = ok[m].astype(float)
        norm = LogNorm(values[values > 0].min(), values.max()) if _log_scale(values[values > 0]) else None
        for ax, case in zip(row, cases):
            grid = ok[ok["case"] == case.name].pivot_table(index=y_axis, columns=x_axis, values=m, aggfunc="median")
            image = ax.imshow(grid.to_numpy(float), origin="lower", aspect="auto", norm=norm, cmap="viridis")
            for (i, j), v in np.ndenumerate(grid.to_numpy(float)):
                ax.text(j, i, f"{v:.3g}", ha="center", va="center", fontsize=5.5, color="w")
            ax.set_xticks(range(len(grid.columns)), [f"{v:g}" for v in grid.columns], fontsize=7)
            ax.set_yticks(range(len(grid.index)), [f"{v:g}" for v in grid.index], fontsize=7)
            ax.set_xlabel(x_axis, fontsize=8)
            ax.set_ylabel(y_axis, fontsize=8)
            ax.set_title(f"{case.name}: {m}", fontsize=9)
        fig.colorbar(image, ax=list(row), shrink=0.8)
    fig.suptitle(f"{study.name}: metrics over {x_axis} and {y_axis}")
    path = os.path.join(folder, "heatmaps.png")
    fig.savefig(path, dpi=DPI)  # constrained layout: no tight_layout
    plt.close(fig)
    return path


def target_figure(table, study: Study, folder) -> str | None:
    """Per single-axis case, each joint's metric against the axis with the paper's value."""
    target = study.report.get("target")
    if target is None:
        return None
    rows, scale = TARGETS[target["metric"]]
    row = rows[target["paper"]]
    ok = table[table["status"] == OK]
    cases = [c for c in study.cases if len(study.axes(c)) == 1]
    fig, axes = _grid(len(cases))
    for ax, case in zip(axes, cases):
        axis = study.axes(case)[0]
        runs = ok[ok["case"] == case.name].sort_values(axis)
        for j, paper_value in zip(JOINTS, row):
            ax.plot(runs[axis], runs[f"{target['metric']}[{j}]"] / scale, marker=".", color=f"C{j - 1}", label=f"joint {j}")
            ax.axhline(paper_value, color=f"C{j - 1}", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(axis)
        ax.set_title(case.name, fontsize=9)
    axes[0].set_ylabel(f"{target['metric']} x {scale:g}")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{study.name}: ours (lines) and the paper's {target['paper']} row (dotted)")
    return save(fig, folder, "targets.png", DPI)


def all_figures(table, study: Study, folder) -> list[str]:
    os.makedirs(folder, exist_ok=True)
    out = [distributions(table, study, folder)]
    grids = [list(study.grid | c.grid) for c in study.cases]
    if len(grids[0]) == 2 and all(g == grids[0] for g in grids):
        out.append(heatmaps(table, study, grids[0], folder))
    else:
        for axis in dict.fromkeys(a for g in grids for a in g):
            out.append(against(table, study, axis, folder))
    if (path := target_figure(table, study, folder)) is not None:
        out.append(path)
    return out
