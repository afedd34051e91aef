"""What the FMUs log during a run, collected so that a failed run's status can carry the FMU's own words.

fmpy's native logger proxy (it formats the FMU's printf-style message) forwards to one Python
callback per process, the one of the latest `addLoggerProxy` call; the callback tells runs apart
by the componentEnvironment each instance was instantiated with, which the FMU hands back.
"""

from __future__ import annotations

import itertools
import threading
from ctypes import byref
from dataclasses import dataclass, field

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
_open: dict[int, list] = {}
_environments = itertools.count(1)


def _record(env, instance, status, category, message):
    text = (message or b"").decode("utf-8", "replace")
    with _lock:
        log = _open.get(env or 0)
        if log is not None:
            log.append((int(status), (instance or b"").decode("utf-8", "replace"), text))


_LOGGER = fmi2CallbackLoggerTYPE(_record)
_ALLOCATE = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


@dataclass
class Log:
    """The callbacks to instantiate with, and what the instances logged through them:
    (status, instance name, text) in order."""

    callbacks: fmi2CallbackFunctions
    records: list = field(default_factory=list)

    def errors(self) -> list[str]:
        return [f"{instance}: {text}" for status, instance, text in self.records if status >= DISCARD]

    def close(self):
        with _lock:
            _open.pop(self.callbacks.componentEnvironment, None)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def report_failures(slave, md) -> None:
    """Switches on the failure categories that `md` (the instance's modelDescription) declares."""
    declared = [c.name for c in md.logCategories if c.name in FAILURE_CATEGORIES]
    if declared:
        slave.setDebugLogging(True, declared)


def collect() -> Log:
    """A new Log; use it as a context manager so that it stops collecting at the end."""
    env = next(_environments)
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = _ALLOCATE
    callbacks.freeMemory = _FREE
    callbacks.stepFinished = fmi2StepFinishedTYPE()
    callbacks.componentEnvironment = env
    log = Log(callbacks)
    with _lock:
        _open[env] = log.records
    addLoggerProxy(byref(callbacks))
    return log
