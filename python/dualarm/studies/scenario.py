"""One scenario: its parameters by name, stop time and step, from a TOML file and `--set NAME=VALUE`, and its run.

A scenario file::

    [scenario]
    stop_time = 5.0      # s (default: the paper's, facts.toml [paper])
    step = 1e-4          # s, the communication step
    [parameters]
    law = "SMC"          # any parameter of either FMU by its modelDescription name
    "load.m1" = 3.0

A run's failure (a value the FMU refuses, a target it cannot reach) is its status, with what the
FMU logged, never an exception: the other runs of a study go on.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .. import facts
from ..cosim import messages
from ..cosim.master import ClosedLoop, Result
from .params import Names, ParameterError, with_paper_gain
from .tomlfile import Document, FileError, tomllib

SCENARIO_KEYS = ("stop_time", "step")


@dataclass(frozen=True)
class Scenario:
    """Parameters by the names a user writes (see `params`), stop time and step."""

    values: dict = field(default_factory=dict)
    stop_time: float = facts.PAPER["stop_time"]
    step: float = facts.PAPER["step"]

    def resolve(self, names: Names) -> tuple[dict, dict]:
        """(plant, controller) parameters by variable name, typed; the law at its paper gain
        unless the scenario sets that gain. Raises ParameterError before any run."""
        plant, controller = names.split(self.values)
        return plant, with_paper_gain(controller, names)


def parse_value(text: str):
    """A --set value as TOML reads it (3, 2.5, true, "SMC"), else the bare text (SMC)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_sets(items) -> dict:
    """`NAME=VALUE` options, in order."""
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ParameterError(f"--set {item!r}: write NAME=VALUE")
        out[name.strip()] = parse_value(value.strip())
    return out


def load(path) -> Scenario:
    """The scenario of a TOML file (see the module's docstring)."""
    doc = Document(path)
    for key in doc.data:
        if key not in ("scenario", "parameters"):
            raise doc.error("", key, "unknown table: a scenario file has [scenario] and [parameters]")
    settings = doc.data.get("scenario", {})
    for key, value in settings.items():
        if key not in SCENARIO_KEYS:
            raise doc.error("scenario", key, f"unknown key (known: {', '.join(SCENARIO_KEYS)})")
        if not isinstance(value, (int, float)) or isinstance(value, bool) or value <= 0:
            raise doc.error("scenario", key, f"{value!r}: must be a positive number of seconds")
    return Scenario(dict(doc.data.get("parameters", {})), **{k: float(v) for k, v in settings.items()})


def checked(scenario: Scenario, names: Names, path=None) -> tuple[dict, dict]:
    """`scenario.resolve`, with a bad parameter named on its line of the file `path`."""
    try:
        return scenario.resolve(names)
    except ParameterError as e:
        if path is None:
            raise
        line = Document(path).line_of("parameters", e.name)
        raise FileError(path, line, e.name and f"parameters.{e.name}", str(e)) from None


@dataclass
class Outcome:
    """A run's Result, or None with the reason it failed."""

    result: Result | None
    status: str


def simulate(loop: ClosedLoop, plant: dict, controller: dict, stop_time: float, step: float,
             record_plant=(), record_controller=()) -> Outcome:
    """Runs the closed loop; a failure becomes the Outcome's status with the FMUs' messages."""
    with messages.collect() as log:
        try:
            result = loop.run(stop_time=stop_time, step=step, plant_parameters=plant,
                              controller_parameters=controller, record_plant=record_plant,
                              record_controller=record_controller, logger=log)
        except Exception as e:  # noqa: BLE001 - any failure of one run is that run's status
            said = log.errors()
            return Outcome(None, "error: " + ("; ".join(said) if said else f"{type(e).__name__}: {e}"))
    return Outcome(result, "ok")
