"""One Model Exchange instance (fmpy's FMU2Model or FMU3Model) of an unpacked FMU: its life cycle, continuous states, event iteration and its ODE for the solvers."""

from __future__ import annotations

import ctypes
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from . import solvers
from .fmus import Unpacked, set_values

# The most rounds of one event iteration (an FMU that keeps asking is refused).
MAX_ROUNDS = 100
DOUBLES = ctypes.POINTER(ctypes.c_double)


def provides_directional_derivatives(unpacked: Unpacked) -> bool:
    """Whether the FMU's <ModelExchange> says providesDirectionalDerivative (FMI 2.0) or
    providesDirectionalDerivatives (FMI 3.0), read from its XML (fmpy reads only the first)."""
    root = ElementTree.parse(Path(unpacked.dir) / "modelDescription.xml").getroot()
    me = root.find("ModelExchange")
    flag = "providesDirectionalDerivative" + ("s" if root.get("fmiVersion", "").startswith("3") else "")
    return me is not None and me.get(flag) in ("true", "1")


class ModelInstance:
    """One Model Exchange instance (fmpy's FMU2Model or FMU3Model) of an unpacked FMU, with its
    continuous states and event indicators as C arrays and typed, name-based setting."""

    def __init__(self, unpacked: Unpacked, name: str, logger=None, logging_on: bool = False):
        md = unpacked.md
        if md.modelExchange is None:
            raise ValueError(f"{md.modelName} ({unpacked.path}) offers no Model Exchange interface")
        self.unpacked, self.api, self.name = unpacked, unpacked.api, name
        self.model = self.api.model_class(guid=md.guid, unzipDirectory=unpacked.dir,
                                          modelIdentifier=md.modelExchange.modelIdentifier, instanceName=name)
        self.instantiated = self.initialized = False
        self.api.instantiate_model(self.model, name, logging_on, logger)
        self.instantiated = True
        self.nx, self.nz = md.numberOfContinuousStates, md.numberOfEventIndicators
        self.x = np.zeros(self.nx)
        self.px = self.x.ctypes.data_as(DOUBLES)
        self.next_event: float | None = None

    def set(self, values):
        set_values(self.model, self.unpacked.variables, values, self.api)

    def get_states(self):
        if self.nx:
            self.model.getContinuousStates(self.px, self.nx)

    def set_states(self):
        if self.nx:
            self.model.setContinuousStates(self.px, self.nx)

    def nominals(self) -> np.ndarray:
        out = np.ones(self.nx)
        if self.nx:
            self.model.getNominalsOfContinuousStates(out.ctypes.data_as(DOUBLES), self.nx)
        return out

    def ode(self) -> solvers.Ode:
        """The instance's states as an ODE for the solvers (it must be in Continuous-Time Mode)."""
        m, api, nx, nz = self.model, self.api, self.nx, self.nz

        def derivatives(t, x, dx):
            m.setTime(t)
            m.setContinuousStates(x, nx)
            api.get_derivatives(m, dx, nx)

        def indicators(t, x, z):
            m.setTime(t)
            if nx:
                m.setContinuousStates(x, nx)
            m.getEventIndicators(z, nz)

        ders = self.unpacked.md.derivatives
        unknowns = (ctypes.c_uint * nx)(*(d.variable.valueReference for d in ders))
        states = [d.variable.derivative.valueReference for d in ders]
        known, seed = (ctypes.c_uint * 1)(), (ctypes.c_double * 1)(1.0)

        def jacobian(t, x, J):
            """df/dx, a column per state: the directional derivative of every derivative along it,
            written straight into J's column (J is column-major)."""
            m.setTime(t)
            m.setContinuousStates(x, nx)
            for j, k in enumerate(states):
                known[0] = k
                api.directional_derivative_into(m, unknowns, nx, known, 1, seed, J[:, j].ctypes.data_as(DOUBLES))

        exact = nx and provides_directional_derivatives(self.unpacked)
        return solvers.Ode(nx, nz, derivatives, indicators, self.nominals(), jacobian if exact else None)

    def event_iteration(self):
        """newDiscreteStates / updateDiscreteStates until the FMU asks for no other round; keeps
        its next time event and reads the states back (an event may reset them)."""
        for _ in range(MAX_ROUNDS):
            again, terminate, _changed, self.next_event = self.api.update_discrete_states(self.model)
            if terminate:
                raise RuntimeError(f"{self.name}: the FMU asked to terminate the simulation")
            if not again:
                self.get_states()
                return
        raise RuntimeError(f"{self.name}: the event iteration did not settle in {MAX_ROUNDS} rounds")

    def close(self):
        """Terminates (if initialized) and frees the instance; safe to call twice."""
        if self.instantiated:
            try:
                if self.initialized:
                    self.model.terminate()
            finally:
                self.model.freeInstance()
                self.instantiated = False
