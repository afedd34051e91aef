"""`dualarm run`: one scenario, with every output of both FMUs as CSV and Parquet, its metrics,
the paper-style figures and an animation of the arms carrying the load."""

from __future__ import annotations

import dataclasses
import json
import os
import tempfile

import pandas as pd

from .. import metrics
from ..cosim import fmus, model_exchange
from ..cosim.master import cleanup
from ..runner import open_loop
from ..paper import animation, figures
from ..studies import scenario
from ..studies.params import Names


def outputs(md) -> list[str]:
    """The Real outputs of an FMU (the recording is of Reals; the grasp flag follows t_grasp)."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type in fmus.REALS]


def main(path, sets, stop_time, step, out, name, animate, fmi: int = 2, master: str = "fmpy",
         interface: str = "cs", solver: dict | None = None) -> int:
    """`solver`: ModelExchangeLoop's keywords for `interface` "me" (which runs on the fmpy master)."""
    chosen = scenario.load(path) if path else scenario.Scenario()
    values = {**chosen.values, **scenario.parse_sets(sets)}
    chosen = dataclasses.replace(chosen, values=values, stop_time=stop_time or chosen.stop_time,
                                 step=step or chosen.step)
    loop = open_loop(tempfile.mkdtemp(prefix="dualarm-"), fmi, master)
    try:
        names = Names.of(loop.plant.md, loop.controller.md)
        plant, controller = scenario.checked(chosen, names, path)
        laws = {v: k for k, v in loop.laws.items()}
        label = name or laws[controller.get("law", loop.controller.parameters()["law"])]
        print(f"{label} ({interface.upper()}): {chosen.stop_time} s at h = {chosen.step} s, "
              + (", ".join(f"{k} = {v}" for k, v in values.items()) or "the FMUs' defaults"), flush=True)
        chosen_loop = model_exchange.load(loop, interface, **(solver or {}))
        outcome = scenario.simulate(chosen_loop, plant, controller, chosen.stop_time, chosen.step,
                                    outputs(loop.plant.md), outputs(loop.controller.md))
    finally:
        cleanup(loop)
    os.makedirs(out, exist_ok=True)
    row = metrics.row(outcome.result) if outcome.result is not None else metrics.failed(outcome.status)
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump(row, f, indent=1)
    pd.DataFrame([row]).to_csv(os.path.join(out, "metrics.csv"), index=False, float_format="%.17g")
    if outcome.result is None:
        print(outcome.status)
        return 1
    result = outcome.result
    table = pd.DataFrame({"time": result.time, **result.values})
    table.to_parquet(os.path.join(out, "outputs.parquet"), index=False)
    table.to_csv(os.path.join(out, "outputs.csv"), index=False, float_format="%.17g")
    for key, value in row.items():
        print(f"  {key:24s} {value:.6g}" if isinstance(value, float) else f"  {key:24s} {value}")
    written = figures.single_run(result, out, label)
    if animate:
        written.append(animation.gif(result, os.path.join(out, "animation.gif"), label))
    for p in ["outputs.csv", "outputs.parquet", "metrics.json", "metrics.csv"]:
        print("wrote", os.path.join(out, p))
    for p in written:
        print("wrote", p)
    return 0
