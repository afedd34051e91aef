"""The packaged FMUs: where they are, each extracted once, its variables by name, and instances.

Values are set by variable name, each converted to the FMI type the modelDescription declares;
an Enumeration takes one of its items by name (``"law": "SMC"``), so that the item values are
read from the modelDescription's type definitions and written nowhere else.
"""

from __future__ import annotations

import os
from typing import Mapping

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.model_description import ModelDescription, ModelVariable

from . import facts

PLANT = "DualArmPlant"
CONTROLLER = "DualArmController"


def fmu_path(name: str, suffix: str = ".fmu", folder: str | os.PathLike | None = None) -> str:
    """The packaged file `name` + `suffix` in `folder` (default: `facts.fmu_dir()`)."""
    path = os.path.join(folder if folder is not None else facts.fmu_dir(), name + suffix)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path} not found: build it with `cargo run --release -p packaging` "
                                f"(writes target/fmu/), or point {facts.FMU_DIR_ENV} at the folder holding it")
    return path


def variables(md: ModelDescription) -> dict[str, ModelVariable]:
    return {v.name: v for v in md.modelVariables}


def value_references(by_name: Mapping[str, ModelVariable], names) -> list[int]:
    """The value references of `names`, in order; the KeyError names the missing variables."""
    missing = [n for n in names if n not in by_name]
    if missing:
        raise KeyError(f"no variable named {', '.join(map(repr, missing))}")
    return [by_name[n].valueReference for n in names]


def enumeration(variable: ModelVariable) -> dict[str, int]:
    """The items of an Enumeration variable's declared type: name -> value."""
    return {item.name: int(item.value) for item in variable.declaredType.items}


def typed(variable: ModelVariable, value):
    """`value` as the Python value of `variable`'s FMI type; an Enumeration item may be named."""
    kind = variable.type
    if kind == "Real":
        return float(value)
    if kind == "Enumeration" and isinstance(value, str):
        items = enumeration(variable)
        if value not in items:
            raise KeyError(f"{variable.name} has no item {value!r} (items: {', '.join(items)})")
        return items[value]
    if kind in ("Integer", "Enumeration"):
        return int(value)
    if kind == "Boolean":
        return bool(value)
    raise TypeError(f"cannot set {kind} variables")


def start_value(variable: ModelVariable):
    """The start value the modelDescription gives `variable`, as its FMI type (None without one)."""
    start = variable.start
    if start is None:
        return None
    if variable.type == "Boolean":
        return start in ("true", "1")
    return float(start) if variable.type == "Real" else int(start)


def set_values(slave: FMU2Slave, by_name: Mapping[str, ModelVariable], values: Mapping[str, object]) -> None:
    """Sets variables of any type by name, one typed call per type (in the order of first use)."""
    groups: dict[str, tuple[list[int], list]] = {}
    for name, value in values.items():
        v = by_name[name]
        vrs, vals = groups.setdefault(v.type, ([], []))
        vrs.append(v.valueReference)
        vals.append(typed(v, value))
    for kind, (vrs, vals) in groups.items():
        if kind == "Real":
            slave.setReal(vrs, vals)
        elif kind == "Boolean":
            slave.setBoolean(vrs, vals)
        else:
            slave.setInteger(vrs, vals)


class Unpacked:
    """An FMU extracted once, reusable by many instances (and processes)."""

    def __init__(self, path: str, directory: str | None = None):
        self.path = path
        self.md = read_model_description(path)
        self.dir = extract(path, unzipdir=directory)
        self.variables = variables(self.md)

    def vr(self, name: str) -> int:
        try:
            return value_references(self.variables, [name])[0]
        except KeyError as e:
            raise KeyError(f"{self.md.modelName}: {e.args[0]}") from None

    def enumeration(self, name: str) -> dict[str, int]:
        """The items of the Enumeration variable `name`: item name -> value."""
        return enumeration(self.variables[name])

    def parameters(self, values: Mapping[str, object] | None = None) -> dict:
        """Every parameter at its start value, overlaid with `values` (as their FMI types): what
        an instance given `values` computes with."""
        out = {v.name: start_value(v) for v in self.md.modelVariables if v.causality == "parameter"}
        out.update({n: typed(self.variables[n], x) for n, x in (values or {}).items()})
        return out

    def slave(self, name: str, guid: str | None = None) -> FMU2Slave:
        """A new, not yet instantiated FMU2Slave on the extracted copy (`guid`: another GUID)."""
        return FMU2Slave(
            guid=self.md.guid if guid is None else guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )


class Instance:
    """One FMU2Slave instance with typed, name-based setting."""

    def __init__(self, unpacked: Unpacked, name: str, logger=None, logging_on: bool = False):
        self.unpacked = unpacked
        self.slave = unpacked.slave(name)
        self.instantiated = False
        self.initialized = False
        self.slave.instantiate(loggingOn=logging_on, callbacks=logger)
        self.instantiated = True

    def set(self, values: Mapping[str, object]):
        """Sets variables by name, each with the FMI type its description declares."""
        set_values(self.slave, self.unpacked.variables, values)

    def get_real(self, names):
        return self.slave.getReal([self.unpacked.vr(n) for n in names])

    def close(self):
        """Terminates (if initialized) and frees the instance; safe to call twice."""
        if self.instantiated:
            try:
                if self.initialized:
                    self.slave.terminate()
            finally:
                self.slave.freeInstance()
                self.instantiated = False
