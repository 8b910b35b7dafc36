"""Shared fixtures and helpers of the Python (fmpy) test suite of the FMUs.

* ``fmu_dir``: folder of the built FMUs (``$FMU_DIR``, else ``<repo>/target/fmu``).
* ``drive_cycle_fmu``: path of ``DriveCycle.fmu``; a missing build FAILS the
  tests (it never skips them), so that the suite cannot pass on no FMU.
* ``new_instance``: makes :class:`Instance` objects, an ``FMU2Slave`` of the
  unpacked FMU whose log messages are recorded as :class:`LogRecord` tuples
  ``(status, category, message, instance)``; instances are freed at teardown.

How log messages reach Python: the FMU calls ``fmi2CallbackLogger`` with the
format ``"%s"`` and the message as the single variadic argument. ctypes cannot
receive variadic arguments, so fmpy installs a native proxy
(``fmpy.logging.addLoggerProxy``) that formats the message with
``vsnprintf`` and passes the finished text on to the Python logger. The proxy
keeps that Python logger in ONE process-wide variable (the last one
installed wins), so this module installs one dispatcher for the whole
session and routes each message to its instance by the
``componentEnvironment`` pointer the host passed to ``fmi2Instantiate``
(FMI 2.0 requires the FMU to hand it back unchanged). Messages of instances
made by ``fmpy.simulate_fmu`` (whose environment is NULL) land in
``stray_log``. Do not pass ``logger=`` to ``simulate_fmu`` in these tests: it
would replace the dispatcher with a callback that is freed when the
simulation returns.
"""

from __future__ import annotations

import itertools
import os
from ctypes import byref
from pathlib import Path
from typing import Iterable, NamedTuple

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    defaultCallbacks,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2True,
)
from fmpy.logging import addLoggerProxy

REPO = Path(__file__).resolve().parents[2]

STATUS_NAMES = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
FMI2_OK, FMI2_WARNING, FMI2_DISCARD, FMI2_ERROR, FMI2_FATAL = range(5)


class LogRecord(NamedTuple):
    """One message the FMU sent to the host's logger."""

    status: int
    category: str
    message: str
    instance: str


# --------------------------------------------------------------------------
# The one logger callback of the session, routed by componentEnvironment.
# --------------------------------------------------------------------------

_sinks: dict[int, list[LogRecord]] = {}
_stray: list[LogRecord] = []
_env_ids = itertools.count(1)


def _text(b: bytes | None) -> str:
    return "" if b is None else b.decode("utf-8", errors="replace")


def _dispatch(env, instance_name, status, category, message):
    record = LogRecord(int(status), _text(category), _text(message), _text(instance_name))
    _sinks.get(env, _stray).append(record)


# kept alive for the whole process: the FMUs and fmpy's proxy point at it
_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)

# Install the dispatcher behind fmpy's proxy right away, so that messages of
# instances that use fmpy's default callbacks (simulate_fmu) reach it too.
_session_callbacks = fmi2CallbackFunctions()
_session_callbacks.logger = _LOGGER
_session_callbacks.allocateMemory = defaultCallbacks.allocateMemory
_session_callbacks.freeMemory = defaultCallbacks.freeMemory
addLoggerProxy(byref(_session_callbacks))


def _callbacks(env: int) -> fmi2CallbackFunctions:
    """fmi2CallbackFunctions for one instance: the proxy, then our dispatcher."""
    cb = fmi2CallbackFunctions()
    cb.logger = _LOGGER
    cb.allocateMemory = defaultCallbacks.allocateMemory
    cb.freeMemory = defaultCallbacks.freeMemory
    cb.componentEnvironment = env
    # replaces cb.logger by the native formatting proxy, which forwards to _LOGGER
    addLoggerProxy(byref(cb))
    return cb


# --------------------------------------------------------------------------
# One FMU instance with a recorded log.
# --------------------------------------------------------------------------


class Instance:
    """An ``FMU2Slave`` of an unpacked FMU plus the log of its messages.

    ``inst.fmu`` is the fmpy object (its calls raise ``FMICallException`` on
    fmi2Error/fmi2Fatal); ``inst.log`` the recorded :class:`LogRecord` list.
    """

    def __init__(self, unzipdir, model_description, name: str, guid: str | None = None):
        self.md = model_description
        self.name = name
        self.log: list[LogRecord] = []
        self.env = next(_env_ids)
        _sinks[self.env] = self.log
        self.variables = {v.name: v for v in model_description.modelVariables}
        self.fmu = FMU2Slave(
            guid=model_description.guid if guid is None else guid,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            unzipDirectory=str(unzipdir),
            instanceName=name,
        )
        self.callbacks = _callbacks(self.env)
        self._freed = False

    # -- life cycle ---------------------------------------------------------

    def instantiate(self, logging_on: bool = False) -> "Instance":
        self.fmu.instantiate(visible=False, callbacks=self.callbacks, loggingOn=logging_on)
        return self

    def initialize(self, start_values: dict | None = None, start_time: float = 0.0, stop_time=None):
        """setupExperiment, set parameters (in Instantiated), enter and exit initialization."""
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        return self

    def free(self):
        if self._freed:
            return
        self._freed = True
        if self.fmu.component is not None:
            self.fmu.freeInstance()  # also unloads the library (one reference)
        else:
            self.fmu.freeLibrary()
        _sinks.pop(self.env, None)

    # -- variables by name ----------------------------------------------------

    def vr(self, name: str) -> int:
        return self.variables[name].valueReference

    def get(self, name: str):
        v = self.variables[name]
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return bool(self.fmu.getBoolean([v.valueReference])[0])
        if v.type == "String":
            return _text(self.fmu.getString([v.valueReference])[0])
        raise TypeError(v.type)

    def get_many(self, names: Iterable[str]) -> tuple:
        return tuple(self.get(n) for n in names)

    def set(self, name: str, value):
        v = self.variables[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "String":
            self.fmu.setString([v.valueReference], [str(value)])
        else:
            raise TypeError(v.type)

    # -- stepping ---------------------------------------------------------------

    def do_step(self, t: float, h: float) -> int:
        """fmi2DoStep; returns the status (fmpy's doStep drops it), raises on error."""
        return self.fmu.fmi2DoStep(self.fmu.component, t, h, fmi2True)

    def run(self, t0: float, n_steps: int, h: float, names: Iterable[str]) -> list[tuple]:
        """``n_steps`` steps of size ``h`` from ``t0``; the outputs after each step."""
        names = list(names)
        rows = []
        for k in range(n_steps):
            self.do_step(t0 + k * h, h)
            rows.append(self.get_many(names))
        return rows

    # -- log ------------------------------------------------------------------

    def messages(self, status: int | None = None, category: str | None = None) -> list[str]:
        return [
            r.message
            for r in self.log
            if (status is None or r.status == status) and (category is None or r.category == category)
        ]

    def log_text(self) -> str:
        return "\n".join(f"[{STATUS_NAMES[r.status]}|{r.category}|{r.instance}] {r.message}" for r in self.log)


# --------------------------------------------------------------------------
# Fixtures
# --------------------------------------------------------------------------


@pytest.fixture(scope="session")
def fmu_dir() -> Path:
    """Folder of the built FMUs: $FMU_DIR if set, else <repo>/target/fmu."""
    env = os.environ.get("FMU_DIR")
    return Path(env).resolve() if env else REPO / "target" / "fmu"


@pytest.fixture(scope="session")
def drive_cycle_fmu(fmu_dir) -> Path:
    """Path of DriveCycle.fmu. Fails (never skips) when it was not built."""
    path = fmu_dir / "DriveCycle.fmu"
    if not path.is_file():
        pytest.fail(
            f"{path} does not exist: build the FMUs first with `cargo fmu` in {REPO} "
            "(or point FMU_DIR at the folder that holds DriveCycle.fmu)",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def drive_cycle_md(drive_cycle_fmu):
    return read_model_description(str(drive_cycle_fmu))


@pytest.fixture(scope="session")
def drive_cycle_dir(drive_cycle_fmu, tmp_path_factory) -> Path:
    """DriveCycle.fmu unpacked once for the session."""
    unzipdir = tmp_path_factory.mktemp("DriveCycle.fmu")
    fmpy.extract(str(drive_cycle_fmu), str(unzipdir))
    return unzipdir


@pytest.fixture
def new_instance(drive_cycle_dir, drive_cycle_md):
    """Factory of DriveCycle instances with recorded logs, freed at teardown.

    ``new_instance(name="a", guid=None, logging_on=False, instantiate=True)``
    """
    made: list[Instance] = []
    names = itertools.count(1)

    def make(name: str | None = None, guid: str | None = None, logging_on: bool = False,
             instantiate: bool = True) -> Instance:
        inst = Instance(drive_cycle_dir, drive_cycle_md, name or f"dc{next(names)}", guid=guid)
        made.append(inst)
        if instantiate:
            inst.instantiate(logging_on=logging_on)
        return inst

    yield make
    for inst in reversed(made):
        inst.free()


@pytest.fixture
def stray_log() -> list[LogRecord]:
    """Messages of instances without a routed environment (e.g. simulate_fmu's),
    recorded during the test."""
    _stray.clear()
    yield _stray
    _stray.clear()


__all__ = ["FMICallException", "Instance", "LogRecord"]
