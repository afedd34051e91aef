"""The paper job's printed answer: Tables 1-2 beside the paper's values, the largest errors, the residual squeeze."""

from __future__ import annotations

from ..cosim.wiring import JOINTS
from ..metrics import RESIDUAL_WINDOW
from .experiment import TABLE_RUNS
from .published import PAPER_ISE_E, PAPER_ISE_U


def table(title: str, scale: float, ours: dict, paper: dict, unit: str, digits: int) -> str:
    lines = [title, f"{'':10s}" + "".join(f"{'ISE(' + unit + str(j) + ')':>22s}" for j in JOINTS)]
    lines.append(f"{'':10s}" + "".join(f"{'ours / paper':>22s}" for _ in JOINTS))
    for name, values in ours.items():
        ref = paper.get(name)
        cells = []
        for i, v in enumerate(values):
            p = f"{ref[i]:.2f}" if ref else "-"
            cells.append(f"{v / scale:>13.{digits}f} / {p:>6s}")
        lines.append(f"{name:10s}" + "".join(f"{c:>22s}" for c in cells))
    return "\n".join(lines)


def report(all_metrics: dict) -> str:
    out = []
    rows = {n: m for n, m in all_metrics.items() if n in TABLE_RUNS}
    out.append(table("Table 1. ISE of the joint errors, x 1e-5 rad^2 s", 1e-5,
                     {n: m.ise_e for n, m in rows.items()}, PAPER_ISE_E, "e", 3))
    out.append("")
    out.append(table("Table 2. ISE of the joint torques, x 1e4 N^2 m^2 s", 1e4,
                     {n: m.ise_u for n, m in rows.items()}, PAPER_ISE_U, "u", 2))
    out.append("")
    out.append("Largest joint errors, degrees (joints 1-4)")
    for n, m in all_metrics.items():
        out.append(f"  {n:10s}" + "".join(f"{v:10.3f}" for v in m.max_error_deg))
    out.append("")
    end = max(m.end_time for m in all_metrics.values())
    out.append(f"Residual squeeze F1 + F2 against m g / mu (at t = {end:g} s, and averaged over "
               f"{end - RESIDUAL_WINDOW:g}-{end:g} s)")
    for n, m in all_metrics.items():
        rel = (m.residual_force - m.residual_expected) / m.residual_expected
        rel_mean = (m.residual_mean - m.residual_expected) / m.residual_expected
        out.append(
            f"  {n:10s} {m.residual_force:8.3f} N ({100 * rel:+.2f} %), mean {m.residual_mean:8.3f} N "
            f"({100 * rel_mean:+.2f} %), m g / mu = {m.residual_expected:.3f} N"
        )
    out.append("  (with disturbances the load keeps jittering, which adds m |a_x| to the squeeze; the")
    out.append("   quiet run has no disturbances, so its load comes to rest)")
    out.append("")
    out.append("Torque slope sign changes per joint (chattering indicator)")
    for n, m in all_metrics.items():
        out.append(f"  {n:10s}" + "".join(f"{v:8d}" for v in m.torque_sign_changes))
    return "\n".join(out)
