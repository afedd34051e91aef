"""What the FMUs log, collected per instance: so that a failed run's status can carry the FMU's own words.

fmpy's native logger proxy (it formats the FMU's printf-style message) forwards to one Python
callback per process, the one of the latest `addLoggerProxy` call. So this module holds the one
recorder of the process, for the runs and for the tests' host alike: it tells instances apart by
the componentEnvironment each was instantiated with, which the FMU hands back (FMI 2.0, 2.1.5).
FMI 3.0's logMessage gets the message as text and no instance name, and fmpy hands each instance
a callback of its own, so an FMI 3.0 instance logs through a function that knows its name.
"""

from __future__ import annotations

import itertools
import threading
from ctypes import byref
from dataclasses import dataclass, field
from typing import Callable

from fmpy import calloc, free
from fmpy.fmi2 import (
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)
from fmpy.logging import addLoggerProxy

# fmi2Discard: from this status on a message says why a call failed.
DISCARD = 2
# The FMI 2.0 log categories of those statuses, switched on in the instances whose messages are
# collected (the others, such as every call, stay off: they would slow a run down).
FAILURE_CATEGORIES = ("logStatusDiscard", "logStatusError", "logStatusFatal")

_lock = threading.Lock()
# Where each environment's messages go: sink(instance, status, category, text).
_sinks: dict[int, Callable[[str, int, str, str], None]] = {}
_environments = itertools.count(1)
# Messages whose componentEnvironment no one registered (fmpy's default callbacks pass NULL), as
# (instance, status, category, text).
STRAY: list = []


def _decode(text) -> str:
    return (text or b"").decode("utf-8", "replace")


def _record(env, instance, status, category, message):
    entry = (_decode(instance), int(status), _decode(category), _decode(message))
    with _lock:
        sink = _sinks.get(env or 0)
    if sink is None:
        STRAY.append(entry)
    else:
        sink(*entry)


_LOGGER = fmi2CallbackLoggerTYPE(_record)
_ALLOCATE = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


def callbacks(sink: Callable[[str, int, str, str], None]) -> fmi2CallbackFunctions:
    """Callbacks for fmi2Instantiate (the C library's calloc and free, no stepFinished) whose
    logger hands every message of the instances made with them to `sink(instance, status,
    category, text)`, until `forget(callbacks)`. The one recorder of the process serves all of
    them, so that whichever registered last, the proxy's callback is the same."""
    env = next(_environments)
    result = fmi2CallbackFunctions()
    result.logger = _LOGGER
    result.allocateMemory = _ALLOCATE
    result.freeMemory = _FREE
    result.stepFinished = fmi2StepFinishedTYPE()
    result.componentEnvironment = env
    with _lock:
        _sinks[env] = sink
    addLoggerProxy(byref(result))
    return result


def forget(callbacks: fmi2CallbackFunctions) -> None:
    """Stops handing the messages of `callbacks`' instances to their sink."""
    with _lock:
        _sinks.pop(callbacks.componentEnvironment, None)


def log_message(sink: Callable[[str, int, str, str], None], instance: str):
    """An FMI 3.0 logMessage callback (fmpy's FMU3Slave.instantiate takes it) that hands the
    messages of `instance` to `sink(instance, status, category, text)`."""

    def log(_environment, status, category, message):
        sink(instance, int(status), _decode(category), _decode(message))

    return log


@dataclass
class Log:
    """The callbacks to instantiate with (FMI 2.0: `callbacks`, FMI 3.0: `log_message(name)`),
    and what the instances logged through them: (status, instance name, text) in order."""

    callbacks: fmi2CallbackFunctions
    records: list = field(default_factory=list)
    sink: Callable[[str, int, str, str], None] | None = None

    def log_message(self, instance: str):
        """An FMI 3.0 logMessage callback for `instance` that records here."""
        return log_message(self.sink, instance)

    def errors(self) -> list[str]:
        return [f"{instance}: {text}" for status, instance, text in self.records if status >= DISCARD]

    def close(self):
        forget(self.callbacks)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def failure_categories(md) -> list[str]:
    """The failure categories that `md` (an instance's modelDescription) declares."""
    return [c.name for c in md.logCategories if c.name in FAILURE_CATEGORIES]


def report_failures(slave, md) -> None:
    """Switches on the failure categories that `md` (the instance's modelDescription) declares."""
    declared = failure_categories(md)
    if declared:
        slave.setDebugLogging(True, declared)


def collect() -> Log:
    """A new Log; use it as a context manager so that it stops collecting at the end."""
    records: list = []

    def sink(instance, status, _category, text):
        records.append((status, instance, text))

    return Log(callbacks(sink), records, sink)
