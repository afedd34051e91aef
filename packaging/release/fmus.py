"""What the release's Python steps share: the FMUs of a folder, the interfaces each carries (read from
its modelDescription.xml: Co-Simulation and/or Model Exchange), the short scenario of each FMU, its
simulation through fmpy, and the file names of its reference results."""

from __future__ import annotations

import pathlib
import zipfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import fmpy
import numpy as np
from fmpy.util import read_csv, read_ref_opt_file

# The fmi-ls-ref folder in an FMU (packaging/src/dist/mod.rs names the same).
LS_REF = "extra/org.fmi-standard.fmi-ls-ref"
# The element of modelDescription.xml for each interface, and its short name (the cross-check
# layout's folder and the reference files' prefix).
INTERFACES = {"CoSimulation": "cs", "ModelExchange": "me"}
FMPY_TYPE = {"cs": "CoSimulation", "me": "ModelExchange"}
# The scenario: the default experiment's start and step, for this long (a smoke test of each FMU
# rather than the paper's whole run), every communication point recorded.
DURATION = 0.1
# Relative tolerance of the ModelExchange solver, written to _ref.opt.
REL_TOL = 1e-6


@dataclass(frozen=True)
class Fmu:
    path: pathlib.Path
    fmi_version: str  # "2.0" or "3.0"
    model: str  # modelIdentifier of the first interface = the file's stem
    interfaces: tuple  # ("cs",), ("cs", "me"), ...
    platforms: tuple  # folders below binaries/
    inputs: tuple  # names of the input variables
    continuous_inputs: tuple  # those of them that are continuous (Real, Float32/64)
    start_values: dict  # input name -> start value text
    start: float
    stop: float
    step: float


def read(path: pathlib.Path) -> Fmu:
    """The facts of the FMU at `path`, from its modelDescription.xml and its file list."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
        names = z.namelist()
    interfaces = tuple(short for tag, short in INTERFACES.items() if root.find(tag) is not None)
    platforms = tuple(sorted({n.split("/")[1] for n in names if n.startswith("binaries/") and n.count("/") >= 2}))
    version = root.get("fmiVersion")
    if version.startswith("3"):
        variables = list(root.find("ModelVariables"))
    else:
        variables = list(root.find("ModelVariables").iter("ScalarVariable"))
    inputs, continuous, starts = [], [], {}
    for v in variables:
        if v.get("causality") != "input":
            continue
        inputs.append(v.get("name"))
        real = v.tag.startswith("Float") or any(c.tag == "Real" for c in v)
        if real and v.get("variability", "continuous") == "continuous":
            continuous.append(v.get("name"))
        start = v.get("start")
        if start is None:  # FMI 2.0: the start value is on the type element
            start = next((c.get("start") for c in v if c.get("start") is not None), "0")
        starts[v.get("name")] = start
    experiment = root.find("DefaultExperiment")
    start = float(experiment.get("startTime", "0")) if experiment is not None else 0.0
    step = float(experiment.get("stepSize", "1e-3")) if experiment is not None else 1e-3
    stop = start + DURATION
    return Fmu(path, "3.0" if version.startswith("3") else "2.0", path.stem, interfaces, platforms,
               tuple(inputs), tuple(continuous), starts, start, stop, step)


def fmus(folder: pathlib.Path) -> list:
    """Every FMU in the FMI version folders below `folder` (fmi2/, fmi3/), sorted."""
    return [read(p) for p in sorted(folder.glob("fmi*/*.fmu"))]


def number(text: str) -> float:
    """A start value as a number (Booleans as 0 and 1)."""
    return {"true": 1.0, "false": 0.0}[text] if text in ("true", "false") else float(text)


def input_table(fmu: Fmu, interface: str):
    """The stimuli of `interface`: every input held at its start value from start to stop (None
    without inputs). Model Exchange's table has the continuous inputs only: fmpy sets every input
    of its table at every evaluation in Continuous-Time Mode too, where the FMI standard lets no
    discrete input change (the FMUs refuse it), and a discrete input held at its start value needs
    no stimulus."""
    names = fmu.continuous_inputs if interface == "me" else fmu.inputs
    if not names:
        return None
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names]
    rows = [tuple([t] + [number(fmu.start_values[n]) for n in names]) for t in (fmu.start, fmu.stop)]
    return np.array(rows, dtype=dtype)


def simulate(fmu: Fmu, interface: str, path: pathlib.Path | None = None, inputs=None):
    """The result of `fmu` (or the archive at `path`) through `interface` in its scenario."""
    return fmpy.simulate_fmu(
        str(path or fmu.path),
        fmi_type=FMPY_TYPE[interface],
        start_time=fmu.start,
        stop_time=fmu.stop,
        step_size=fmu.step,
        output_interval=fmu.step,
        relative_tolerance=REL_TOL,
        # Model Exchange records the output grid only, as Co-Simulation does: with the states
        # before and after every event too (the controller's sample events, one per step), the
        # table passes the cross-check rules' 1 MB limit for a reference result.
        record_events=False,
        input=inputs if inputs is not None else input_table(fmu, interface),
    )


def ref_opt(fmu: Fmu) -> str:
    """`_ref.opt` of the FMI cross-check rules: the settings the reference was computed with."""
    return (f"StartTime, {fmu.start!r}\nStopTime, {fmu.stop!r}\nStepSize, {fmu.step!r}\n"
            f"RelTol, {REL_TOL!r}\n")


def write_table(path: pathlib.Path, table) -> None:
    """`table` as a CSV file of the FMI cross-check rules: quoted names, the time first, Booleans as
    0 and 1, every number written so that it reads back to the same bits."""
    names = table.dtype.names

    def literal(value) -> str:
        if isinstance(value, (bool, np.bool_)):
            return "1" if value else "0"
        if isinstance(value, (int, np.integer)):
            return str(int(value))
        return repr(float(value))

    lines = [",".join(f'"{n}"' for n in names)]
    lines += [",".join(literal(row[n]) for n in names) for row in table]
    path.write_text("\n".join(lines) + "\n")


def read_table(path: pathlib.Path):
    return read_csv(str(path))


def read_opt(path: pathlib.Path) -> dict:
    return read_ref_opt_file(str(path))
