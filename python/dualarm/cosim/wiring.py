"""What a closed-loop run is stepped on: its time grid, and its connections as the C calls take them."""

from __future__ import annotations

import ctypes
from dataclasses import dataclass

import numpy as np

from .. import facts
from .fmus import Unpacked

JOINTS = range(1, 5)
# The wiring of the closed loop, by name: plant output -> controller input, and back.
MEASUREMENTS = [f"theta[{j}]" for j in JOINTS] + [f"omega[{j}]" for j in JOINTS]
TORQUES = [f"u[{j}]" for j in JOINTS]
GRASP = "grasp"


@dataclass(frozen=True)
class Grid:
    """The communication points start_time + k step, k = 0..n_steps, stepped in blocks of `block`
    steps (a generator run yields after each block)."""

    start_time: float
    step: float
    n_steps: int
    block: int

    @classmethod
    def of(cls, start_time: float, stop_time: float, step: float, block: int | None = None) -> "Grid":
        n_steps = int(round((stop_time - start_time) / step))
        if n_steps <= 0 or not facts.same_instant(start_time + n_steps * step, stop_time):
            raise ValueError(f"stop_time - start_time = {stop_time - start_time} is not a multiple of step = {step}")
        block = n_steps if block is None else block
        if block < 1:
            raise ValueError(f"block = {block}: must be at least 1")
        return cls(start_time, step, n_steps, block)

    def times(self) -> np.ndarray:
        return self.start_time + self.step * np.arange(self.n_steps + 1)


def _refs(unpacked: Unpacked, names) -> ctypes.Array:
    return (ctypes.c_uint * len(names))(*(unpacked.vr(n) for n in names))


@dataclass(frozen=True)
class Wiring:
    """The connections of one run, built once: value-reference arrays for the C calls, the grasp
    buffer, and the recording arrays (row k: the outputs at communication point k).

    The measurements lead the plant's outputs and the torques the controller's, so a row of one
    recording is also the other FMU's input array: the loops pass rows, not copies."""

    plant_outputs: list  # names: MEASUREMENTS, then the other recorded plant outputs
    controller_outputs: list  # names: TORQUES, then the other recorded controller outputs
    plant_out_vr: ctypes.Array  # the plant's outputs read after each step
    controller_in_vr: ctypes.Array  # the controller's measurement inputs
    controller_out_vr: ctypes.Array  # the controller's outputs read after each step
    plant_u_vr: ctypes.Array  # the plant's torque inputs
    controller_grasp_vr: ctypes.Array
    plant_grasp_vr: ctypes.Array
    grasp: ctypes.Array  # the one Boolean (fmi2Boolean or fmi3Boolean) passed from controller to plant
    plant_record: np.ndarray  # (n_steps + 1) x len(plant_outputs)
    controller_record: np.ndarray  # (n_steps + 1) x len(controller_outputs)

    @classmethod
    def build(cls, plant: Unpacked, controller: Unpacked, record_plant, record_controller,
              n_steps: int) -> "Wiring":
        plant_outputs, controller_outputs = outputs(record_plant, record_controller)
        return cls(
            plant_outputs=plant_outputs,
            controller_outputs=controller_outputs,
            plant_out_vr=_refs(plant, plant_outputs),
            controller_in_vr=_refs(controller, MEASUREMENTS),
            controller_out_vr=_refs(controller, controller_outputs),
            plant_u_vr=_refs(plant, TORQUES),
            controller_grasp_vr=_refs(controller, [GRASP]),
            plant_grasp_vr=_refs(plant, [GRASP]),
            grasp=(plant.api.boolean * 1)(),
            plant_record=np.empty((n_steps + 1, len(plant_outputs))),
            controller_record=np.empty((n_steps + 1, len(controller_outputs))),
        )

    def recorded(self) -> dict:
        return recorded(self.plant_outputs, self.controller_outputs, self.plant_record, self.controller_record)


def outputs(record_plant, record_controller) -> tuple[list, list]:
    """The names of the plant's and the controller's recorded outputs: the measurements and the
    torques first, then the other recorded ones."""
    plant_outputs = MEASUREMENTS + [n for n in record_plant if n not in MEASUREMENTS]
    controller_outputs = TORQUES + [n for n in record_controller if n not in TORQUES]
    return plant_outputs, controller_outputs


def recorded(plant_outputs, controller_outputs, plant_record, controller_record) -> dict:
    """The recordings by variable name (a column each); a controller output that has a plant
    output's name is called "ctrl." + name."""
    values = {n: plant_record[:, i] for i, n in enumerate(plant_outputs)}
    for i, n in enumerate(controller_outputs):
        values["ctrl." + n if n in values else n] = controller_record[:, i]
    return values
