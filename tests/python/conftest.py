"""Shared fixtures and helpers of the Python (fmpy) test suite of the FMUs.

* ``fmu_dir``: folder of the built FMUs (``$FMU_DIR``, else ``<repo>/target/fmu``).
* ``drive_cycle_fmu``: path of ``DriveCycle.fmu``; a missing build FAILS the
  tests (it never skips them), so that the suite cannot pass on no FMU.
* ``new_instance``: makes :class:`Instance` objects, a
  :class:`powernet_fmu.FmuInstance` of the unpacked FMU whose log messages
  are recorded as :class:`LogRecord` tuples ``(status, category, message,
  instance)``; instances are freed at teardown.
* ``failed_with``, ``last_error``: checks of a refused call and of the error
  it logged.

The helpers the tests share with the examples (the FMU instance, the
enumerations and cycle lengths the FMUs state, the co-simulation master, the
baseline runs) are the package ``examples/powernet_fmu``; this module puts
examples/ on ``sys.path``, so that the test modules import it as ``powernet_fmu``.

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
import sys
from ctypes import byref
from pathlib import Path
from typing import NamedTuple

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy
from fmpy.model_description import ModelDescription

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples"))
from powernet_fmu import FMU_DIR, FmuInstance, text_of  # noqa: E402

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


def _dispatch(env, instance_name, status, category, message):
    record = LogRecord(int(status), text_of(category), text_of(message), text_of(instance_name))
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


class Instance(FmuInstance):
    """A :class:`powernet_fmu.FmuInstance` whose log messages are recorded.

    ``inst.fmu`` is the fmpy object (its calls raise ``FMICallException`` on
    fmi2Error/fmi2Fatal); ``inst.log`` the recorded :class:`LogRecord` list.
    """

    def __init__(self, unzipdir: str | Path, model_description: ModelDescription, name: str,
                 guid: str | None = None) -> None:
        self.log: list[LogRecord] = []
        self.env = next(_env_ids)
        _sinks[self.env] = self.log
        super().__init__(unzipdir, model_description, name, guid=guid)
        self.callbacks = _callbacks(self.env)

    def free(self) -> None:
        super().free()
        _sinks.pop(self.env, None)

    def messages(self, status: int | None = None, category: str | None = None) -> list[str]:
        """The recorded messages, of `status` and `category` if given."""
        return [
            r.message
            for r in self.log
            if (status is None or r.status == status) and (category is None or r.category == category)
        ]

    def log_text(self) -> str:
        """The recorded log, one line per message."""
        return "\n".join(f"[{STATUS_NAMES[r.status]}|{r.category}|{r.instance}] {r.message}" for r in self.log)


def failed_with(excinfo: pytest.ExceptionInfo, function: str) -> None:
    """Checks that an fmpy call failed with fmi2Error in `function`."""
    e = excinfo.value
    assert isinstance(e, FMICallException)
    assert e.status == FMI2_ERROR, str(e)
    assert e.function == function, str(e)


def last_error(inst: Instance) -> str:
    """The last error `inst` logged (there must be one)."""
    errors = inst.messages(status=FMI2_ERROR)
    assert errors, f"no error was logged; log:\n{inst.log_text()}"
    return errors[-1]


# --------------------------------------------------------------------------
# Fixtures
# --------------------------------------------------------------------------


@pytest.fixture(scope="session")
def fmu_dir() -> Path:
    """Folder of the built FMUs: $FMU_DIR if set, else <repo>/target/fmu."""
    env = os.environ.get("FMU_DIR")
    return Path(env).resolve() if env else FMU_DIR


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


__all__ = ["FMICallException", "Instance", "LogRecord", "failed_with", "last_error"]
