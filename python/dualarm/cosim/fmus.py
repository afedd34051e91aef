"""The packaged FMUs: where they are, each extracted once, its variables by name, and instances.

Values are set by variable name, each converted to the FMI type the modelDescription declares;
an Enumeration takes one of its items by name (``"law": "SMC"``), so that the item values are
read from the modelDescription's type definitions and written nowhere else. An FMU of either
FMI version is driven through its version's adapter (``versions``).
"""

from __future__ import annotations

import os
from typing import Mapping

from fmpy import extract, read_model_description
from fmpy.model_description import ModelDescription, ModelVariable

from .. import facts
from . import versions

PLANT = "DualArmPlant"
CONTROLLER = "DualArmController"
# The type names of real and integer variables in FMI 2.0 and FMI 3.0 modelDescriptions.
REALS = ("Real", "Float64")
INTEGERS = ("Integer", "Int32")


def fmu_folder(fmi: int = 2):
    """The folder of the packaged FMUs of FMI version `fmi` (2 or 3)."""
    return facts.fmu_dir(fmi)


def fmu_path(name: str, suffix: str = ".fmu", folder: str | os.PathLike | None = None) -> str:
    """The packaged file `name` + `suffix` in `folder` (default: the FMI 2.0 FMUs', `facts.fmu_dir(2)`)."""
    path = os.path.join(folder if folder is not None else facts.fmu_dir(2), name + suffix)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path} not found: build it with `cargo run --release -p packaging` (writes "
                                f"target/fmu/fmi2/ and target/fmu/fmi3/ of the checkout), or point {facts.FMU_DIR_ENV} "
                                f"(the commands' --fmu-dir) at the FMU root holding them")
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
    if kind in REALS:
        return float(value)
    if kind == "Enumeration" and isinstance(value, str):
        items = enumeration(variable)
        if value not in items:
            raise KeyError(f"{variable.name} has no item {value!r} (items: {', '.join(items)})")
        return items[value]
    if kind in INTEGERS or kind == "Enumeration":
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
    return float(start) if variable.type in REALS else int(start)


def set_calls(by_name: Mapping[str, ModelVariable], values: Mapping[str, object], api=None) -> list:
    """The calls that set variables of any type by name (`api`: the FMI version's adapter,
    default FMI 2.0): one (fmpy setter name, value references, typed values) per type, in the
    order of first use. Both masters make these calls."""
    setters = (api or versions.Fmi2).setters
    groups: dict[str, tuple[list[int], list]] = {}
    for name, value in values.items():
        v = by_name[name]
        vrs, vals = groups.setdefault(v.type, ([], []))
        vrs.append(v.valueReference)
        vals.append(typed(v, value))
    calls = []
    for kind, (vrs, vals) in groups.items():
        if kind not in setters:
            raise TypeError(f"cannot set {kind} variables")
        calls.append((setters[kind], vrs, vals))
    return calls


def set_values(slave, by_name: Mapping[str, ModelVariable], values: Mapping[str, object], api=None) -> None:
    """Sets variables of any type by name on an FMU2Slave or FMU3Slave (`api`: its version's
    adapter, default FMI 2.0), one typed call per type (in the order of first use)."""
    for setter, vrs, vals in set_calls(by_name, values, api):
        getattr(slave, setter)(vrs, vals)


class Unpacked:
    """An FMU extracted once, reusable by many instances (and processes)."""

    def __init__(self, path: str, directory: str | None = None):
        self.path = path
        self.md = read_model_description(path)
        self.api = versions.of(self.md)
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

    def slave(self, name: str, guid: str | None = None):
        """A new, not yet instantiated FMU2Slave or FMU3Slave on the extracted copy (`guid`:
        another GUID or instantiation token)."""
        return self.api.slave(self.md.guid if guid is None else guid, self.dir,
                              self.md.coSimulation.modelIdentifier, name)


class Instance:
    """One instance (fmpy's FMU2Slave or FMU3Slave) with typed, name-based setting."""

    def __init__(self, unpacked: Unpacked, name: str, logger=None, logging_on: bool = False):
        """`logger`: a messages.Log the instance logs to (default: fmpy's, which prints)."""
        self.unpacked = unpacked
        self.api = unpacked.api
        self.slave = unpacked.slave(name)
        self.instantiated = False
        self.initialized = False
        self.api.instantiate(self.slave, name, logging_on, logger)
        self.instantiated = True

    def set(self, values: Mapping[str, object]):
        """Sets variables by name, each with the FMI type its description declares."""
        set_values(self.slave, self.unpacked.variables, values, self.api)

    def get_real(self, names):
        return self.api.get_real(self.slave, [self.unpacked.vr(n) for n in names])

    def close(self):
        """Terminates (if initialized) and frees the instance; safe to call twice."""
        if self.instantiated:
            try:
                if self.initialized:
                    self.slave.terminate()
            finally:
                self.slave.freeInstance()
                self.instantiated = False
