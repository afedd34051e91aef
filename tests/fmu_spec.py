"""What the FMI conformance tests need to know of an FMU, filled in by plant_spec and controller_spec.

The conformance tests (test_conformance_fmi2.py) check the same FMI 2.0 rules on both FMUs; what
differs between the two is data: the interface, which variables play which role in a refused
call, which parameter values are refused, and the runs that show whether a refused call, a
reset or a restored state changed anything.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

from fmi_host import Scenario


@dataclass(frozen=True)
class Roles:
    """Variables of the FMU by the role they play in the invalid-argument cases."""

    real_input: str
    other_real_input: str
    real_output: str
    boolean: str
    integer: str  # an Integer or Enumeration variable that may be set before initialization
    integer_type: str  # its type, as the FMU's message names it
    real_parameter: str  # a Real parameter that may be set before initialization
    fixed_parameter: str  # a fixed Real parameter


@dataclass(frozen=True)
class BadParameter:
    """A parameter value refused at fmi2ExitInitializationMode: the message holds every word,
    and matches `pattern` (a regular expression) if one is given."""

    what: str
    values: Mapping[str, object]
    words: Sequence[str]
    pattern: str | None = None


@dataclass(frozen=True)
class Busy:
    """A run that exercises the FMU's state (time events, switched inputs or modes), for the tests
    of reset, FMU state get/set/serialize and instances in threads. Each callable takes
    (slave, md) first."""

    run: Callable  # (slave, md) -> recording: a whole run from Instantiated
    check: Callable  # (recording) -> None: asserts the run is busy enough to show a difference
    other_run: Callable  # (slave, md) -> None: a run with other parameters and inputs
    saves: Mapping[str, int]  # test id -> the step after which the state test saves the state
    run_to: Callable  # (slave, md, save) -> None: from Instantiated to step `save`
    run_from: Callable  # (slave, md, save) -> recording: from step `save` to the end
    check_rest: Callable  # (recording of run_from) -> None: asserts the rest is busy enough
    steps: int  # the steps of `run`, for the report


@dataclass(frozen=True)
class Spec:
    """What the conformance tests require of one FMU."""

    name: str  # "plant" or "controller": the test ids and the instance names
    model_identifier: str
    inputs: Sequence[str]
    outputs: Sequence[str]
    parameters: Mapping[str, object]  # every parameter that has a start value of the paper's
    other_parameters: Sequence[str]  # the parameters `parameters` leaves out
    unitless: frozenset  # the Real variables declared without a unit
    h: float  # the communication step of the tests
    scenario: Scenario  # the reference run for "the refused call changed nothing"
    check_reference: Callable  # (run of `scenario`) -> None: asserts the run shows its inputs
    roles: Roles
    non_finite_inputs: Sequence[str]
    bad_parameters: Sequence[BadParameter]
    busy: Busy
    # Inputs set before the initial unknowns are read, so that they depend on all they can.
    initial_inputs: Mapping[str, float] = field(default_factory=dict)
    # Invalid-argument cases of this FMU alone: (what, state, call(slave, md), words).
    extra_invalid_arguments: Sequence[tuple] = ()

    @property
    def knowns(self) -> list[str]:
        """Every input and parameter: what the initial unknowns may depend on."""
        return [*self.inputs, *self.other_parameters, *self.parameters]
