"""Parameters of a scenario by name: which FMU each name belongs to, checked against the modelDescriptions.

A name is a parameter of the plant or the controller as its modelDescription spells it
(``mu``, ``load.m1``, ``Gamma[2]``, ``law``). A name both FMUs have (the link data, ``d1``,
``d2``: the plant's truth and the controller's nominal model) must say which one it means:
``plant.d2`` or ``controller.d2``. The base of an array (``Gamma``) sets all its elements. Every
value is converted to its variable's FMI type here (a law by its item name), so a bad name or
value is refused before any run starts; an unknown name comes with the closest real ones.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from typing import Mapping

from fmpy import read_model_description
from fmpy.model_description import ModelDescription

from .. import facts
from ..cosim.fmus import CONTROLLER, PLANT, enumeration, fmu_folder, fmu_path, typed

FMUS = ("plant", "controller")
_ELEMENT = re.compile(r"^(?P<base>.+)\[\d+\]$")


class ParameterError(ValueError):
    """A name or value no FMU takes; the message says why and what would be taken."""

    def __init__(self, message: str, name: str | None = None):
        super().__init__(message)
        self.name = name


@dataclass(frozen=True)
class Names:
    """The parameters of both FMUs: name -> ModelVariable, per FMU."""

    plant: dict
    controller: dict

    @classmethod
    def of(cls, plant: ModelDescription, controller: ModelDescription) -> "Names":
        def params(md):
            return {v.name: v for v in md.modelVariables if v.causality == "parameter"}
        return cls(params(plant), params(controller))

    @classmethod
    def packaged(cls, fmi: int = 2) -> "Names":
        """The parameters of the packaged FMUs of FMI version `fmi` (`fmus.fmu_folder`)."""
        folder = fmu_folder(fmi)
        return cls.of(read_model_description(fmu_path(PLANT, folder=folder)),
                      read_model_description(fmu_path(CONTROLLER, folder=folder)))

    def by_fmu(self, fmu: str) -> dict:
        return self.plant if fmu == "plant" else self.controller

    def arrays(self, fmu: str) -> dict[str, list[str]]:
        """Array bases -> their element names, in order."""
        out: dict[str, list[str]] = {}
        for name in self.by_fmu(fmu):
            if m := _ELEMENT.match(name):
                out.setdefault(m["base"], []).append(name)
        return out

    def spellings(self) -> list[str]:
        """Every name a scenario may use: plain where one FMU has it, else qualified."""
        names = {fmu: set(self.by_fmu(fmu)) | set(self.arrays(fmu)) for fmu in FMUS}
        both = names["plant"] & names["controller"]
        out = {n for fmu in FMUS for n in names[fmu] - both}
        out |= {f"{fmu}.{n}" for fmu in FMUS for n in both}
        return sorted(out)

    def _targets(self, name: str) -> list[tuple[str, list[str]]]:
        """(fmu, variable names) that `name` sets, for each FMU that has it."""
        fmu, _, rest = name.partition(".")
        candidates = [(fmu, rest)] if fmu in FMUS and rest else [(f, name) for f in FMUS]
        out = []
        for f, n in candidates:
            if n in self.by_fmu(f):
                out.append((f, [n]))
            elif n in self.arrays(f):
                out.append((f, self.arrays(f)[n]))
        return out

    def closest(self, name: str, n: int = 5) -> list[str]:
        return difflib.get_close_matches(name, self.spellings(), n=n, cutoff=0.5)

    def split(self, values: Mapping[str, object]) -> tuple[dict, dict]:
        """(plant parameters, controller parameters) by variable name, each value typed."""
        out = {"plant": {}, "controller": {}}
        for name, value in values.items():
            targets = self._targets(name)
            if not targets:
                near = self.closest(name)
                hint = f"; closest: {', '.join(near)}" if near else ""
                raise ParameterError(f"unknown parameter {name!r}{hint}", name)
            if len(targets) > 1:
                raise ParameterError(f"{name!r} is a parameter of both FMUs: write plant.{name} "
                                     f"(the plant's) or controller.{name} (the controller's nominal model)", name)
            fmu, names = targets[0]
            for n in names:
                try:
                    out[fmu][n] = typed(self.by_fmu(fmu)[n], value)
                except (KeyError, TypeError, ValueError) as e:
                    msg = e.args[0] if e.args else str(e)
                    raise ParameterError(f"{name} = {value!r}: {msg}", name) from None
        return out["plant"], out["controller"]


def with_paper_gain(controller: dict, names: Names) -> dict:
    """`controller` with its law's gain at the paper's value (facts.toml [paper.gains]) on every
    joint the scenario leaves unset: a law runs at the paper's settings unless told otherwise."""
    items = {v: k for k, v in enumeration(names.controller["law"]).items()}
    gain = facts.PAPER["gains"].get(items.get(controller.get("law"), ""))
    if gain is None:
        return controller
    elements = names.arrays("controller")[gain["name"]]
    return {**{n: gain["value"] for n in elements}, **controller}

