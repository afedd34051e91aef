"""What differs between FMI 2.0 and FMI 3.0 for the masters, as one small adapter per version over fmpy.

The loops and the runs are one code path for both; an FMU's modelDescription (its fmiVersion)
picks the adapter. The differences, from the FMI 3.0.2 text and headers:
- the slave is fmpy's FMU2Slave or FMU3Slave, instantiated with fmi2 callbacks or an fmi3
  logMessage function;
- FMI 2.0's fmi2SetupExperiment is part of fmi3EnterInitializationMode;
- the types: Real, Integer are Float64, Int32; an Enumeration is set with fmi3SetInt64
  ("Getting and Setting Variable Values"); fmi3Boolean is a C bool, fmi2Boolean a C int;
- every fmi3 get/set function takes the number of values after the values;
- fmi3DoStep reports eventHandlingNeeded, terminateSimulation, earlyReturn and
  lastSuccessfulTime through pointers ("State: Step Mode").
Model Exchange (fmpy's FMU2Model or FMU3Model, ``model_exchange``):
- fmi2NewDiscreteStates fills an fmi2EventInfo, fmi3UpdateDiscreteStates six pointers (the same
  facts: discrete states need an update, terminate, nominals and values of the states changed,
  the next time event);
- fmi2GetDerivatives is fmi3GetContinuousStateDerivatives;
- fmi3GetDirectionalDerivative takes the seed's and the sensitivity's lengths too.
"""

from __future__ import annotations

import ctypes
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2True
from fmpy.fmi3 import FMU3Model, FMU3Slave


class Fmi2:
    """FMI 2.0 through fmpy's FMU2Slave."""

    version = "2.0"
    # The modelDescription's type name -> fmpy's setter (an Enumeration is set as an Integer).
    setters = {"Real": "setReal", "Integer": "setInteger", "Enumeration": "setInteger", "Boolean": "setBoolean"}
    boolean = ctypes.c_int  # fmi2Boolean
    # The C functions of the stepping loop: set and get Real, set and get Boolean, doStep.
    functions = ("fmi2SetReal", "fmi2GetReal", "fmi2SetBoolean", "fmi2GetBoolean", "fmi2DoStep")

    @staticmethod
    def slave(guid: str, unzip_dir: str, model_identifier: str, name: str) -> FMU2Slave:
        return FMU2Slave(guid=guid, unzipDirectory=unzip_dir, modelIdentifier=model_identifier, instanceName=name)

    @staticmethod
    def instantiate(slave: FMU2Slave, name: str, logging_on: bool = False, log=None) -> None:
        """`log`: a messages.Log whose callbacks the instance logs through (default: fmpy's)."""
        slave.instantiate(loggingOn=logging_on, callbacks=None if log is None else log.callbacks)

    @staticmethod
    def enter_initialization(slave: FMU2Slave, start_time: float = 0.0, stop_time: float | None = None) -> None:
        slave.setupExperiment(startTime=start_time, stopTime=stop_time)
        slave.enterInitializationMode()

    @staticmethod
    def get_real(slave: FMU2Slave, refs) -> list:
        return slave.getReal(refs)

    @staticmethod
    def value_args(instance, refs, n, values) -> tuple:
        """The arguments of a get or set call of the loop, in C order."""
        return instance, refs, n, values

    @staticmethod
    def step_args(instance, t, h) -> tuple[tuple, ctypes.c_bool]:
        """The arguments of the loop's doStep (t, h: c_double updated in place), and the flag
        that says the FMU asked to stop there (FMI 2.0 has none: always false)."""
        return (instance, t, h, ctypes.c_int(fmi2True)), ctypes.c_bool(False)

    # Model Exchange.
    model_class = FMU2Model

    @staticmethod
    def instantiate_model(model: FMU2Model, name: str, logging_on: bool = False, log=None) -> None:
        model.instantiate(loggingOn=logging_on, callbacks=None if log is None else log.callbacks)

    @staticmethod
    def update_discrete_states(model: FMU2Model) -> tuple[bool, bool, bool, float | None]:
        """One step of the event iteration: (again, terminate, states changed, next time event or None)."""
        again, terminate, _, changed, defined, next_time = model.newDiscreteStates()
        return again, terminate, changed, next_time if defined else None

    @staticmethod
    def get_derivatives(model: FMU2Model, dx, nx: int) -> None:
        model.fmi2GetDerivatives(model.component, dx, nx)

    @staticmethod
    def directional_derivative(model: FMU2Model, unknowns, knowns, seed) -> list:
        return model.getDirectionalDerivative(list(unknowns), list(knowns), list(seed))

    @staticmethod
    def directional_derivative_into(model: FMU2Model, unknowns, nu: int, knowns, nk: int, seed, out) -> None:
        """As directional_derivative, on C arrays: the product of the nu x nk Jacobian block with
        seed written to out (no Python lists: CVODE asks for it a column at a time)."""
        model.fmi2GetDirectionalDerivative(model.component, unknowns, nu, knowns, nk, seed, out)


class Fmi3:
    """FMI 3.0 Co-Simulation through fmpy's FMU3Slave."""

    version = "3.0"
    setters = {"Float64": "setFloat64", "Int32": "setInt32", "Enumeration": "setInt64", "Boolean": "setBoolean"}
    boolean = ctypes.c_bool  # fmi3Boolean
    functions = ("fmi3SetFloat64", "fmi3GetFloat64", "fmi3SetBoolean", "fmi3GetBoolean", "fmi3DoStep")

    @staticmethod
    def slave(guid: str, unzip_dir: str, model_identifier: str, name: str) -> FMU3Slave:
        return FMU3Slave(guid=guid, unzipDirectory=unzip_dir, modelIdentifier=model_identifier, instanceName=name)

    @staticmethod
    def instantiate(slave: FMU3Slave, name: str, logging_on: bool = False, log=None) -> None:
        """`log`: a messages.Log the instance's messages go to (default: fmpy's, which prints).
        No event mode and no early return: the FMUs offer neither."""
        slave.instantiate(loggingOn=logging_on, logMessage=None if log is None else log.log_message(name))

    @staticmethod
    def enter_initialization(slave: FMU3Slave, start_time: float = 0.0, stop_time: float | None = None) -> None:
        slave.enterInitializationMode(startTime=start_time, stopTime=stop_time)

    @staticmethod
    def get_real(slave: FMU3Slave, refs) -> list:
        return slave.getFloat64(refs)

    @staticmethod
    def value_args(instance, refs, n, values) -> tuple:
        # Scalars only: as many values as value references.
        return instance, refs, n, values, n

    @staticmethod
    def step_args(instance, t, h) -> tuple[tuple, ctypes.c_bool]:
        # noSetFMUStatePriorToCurrentPoint: the master never goes back. It instantiates without
        # event mode and early return, so of the flags only terminateSimulation can be set.
        event, terminate, early, last = ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double()
        args = (instance, t, h, ctypes.c_bool(True), ctypes.byref(event), ctypes.byref(terminate),
                ctypes.byref(early), ctypes.byref(last))
        return args, terminate

    # Model Exchange.
    model_class = FMU3Model

    @staticmethod
    def instantiate_model(model: FMU3Model, name: str, logging_on: bool = False, log=None) -> None:
        model.instantiate(loggingOn=logging_on, logMessage=None if log is None else log.log_message(name))

    @staticmethod
    def update_discrete_states(model: FMU3Model) -> tuple[bool, bool, bool, float | None]:
        again, terminate, _, changed, defined, next_time = model.updateDiscreteStates()
        return again, terminate, changed, next_time if defined else None

    @staticmethod
    def get_derivatives(model: FMU3Model, dx, nx: int) -> None:
        model.fmi3GetContinuousStateDerivatives(model.component, dx, nx)

    @staticmethod
    def directional_derivative(model: FMU3Model, unknowns, knowns, seed) -> list:
        return model.getDirectionalDerivative(list(unknowns), list(knowns), list(seed))

    @staticmethod
    def directional_derivative_into(model: FMU3Model, unknowns, nu: int, knowns, nk: int, seed, out) -> None:
        model.fmi3GetDirectionalDerivative(model.component, unknowns, nu, knowns, nk, seed, nk, out, nu)


VERSIONS = {api.version: api for api in (Fmi2, Fmi3)}


def of(md):
    """The adapter of the FMI version `md` (a modelDescription) declares."""
    version = "3.0" if md.fmiVersion.startswith("3.") else md.fmiVersion
    if version not in VERSIONS:
        raise ValueError(f"{md.modelName}: FMI {md.fmiVersion} is not supported (2.0 and 3.0 are)")
    return VERSIONS[version]
