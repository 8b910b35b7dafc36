"""One FMU instance driven through fmpy's ``FMU2Slave``, its variables by name."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    defaultCallbacks,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2True,
)
from fmpy.model_description import ModelDescription, ScalarVariable

#: A value of an FMI 2.0 variable as Python sees it.
Value = float | int | bool | str


def quiet_callbacks() -> fmi2CallbackFunctions:
    """fmpy's callbacks without a logger: the FMU's messages are not printed."""
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE()
    cb.allocateMemory = defaultCallbacks.allocateMemory
    cb.freeMemory = defaultCallbacks.freeMemory
    return cb


def text_of(b: bytes | None) -> str:
    """A C string of the FMU (NULL: empty) as text."""
    return "" if b is None else b.decode("utf-8", errors="replace")


def enumeration(variable: ScalarVariable) -> dict[str, int]:
    """{item name: value} of the declared type of an Enumeration variable."""
    return {item.name: int(item.value) for item in variable.declaredType.items}


def enumeration_value(variable: ScalarVariable, value: Value) -> int:
    """The integer of an Enumeration `variable`'s `value`: an item name of its
    declared type, or the integer itself."""
    if not isinstance(value, str):
        return int(value)
    items = enumeration(variable)
    if value not in items:
        raise KeyError(f"{variable.name}: {value!r} is no item of {variable.declaredType.name} ({', '.join(items)})")
    return items[value]


class FmuInstance:
    """An ``FMU2Slave`` of an unpacked FMU with its variables by name.

    ``fmu`` is the fmpy object (its calls raise ``FMICallException`` on
    fmi2Error and fmi2Fatal), ``md`` the model description, ``variables``
    its variables by name, ``ident`` the model identifier and ``time`` the
    communication point the next :meth:`step` starts from. ``callbacks``
    are passed to fmi2Instantiate (``None``: fmpy's, which print the FMU's
    messages).
    """

    def __init__(self, unzipdir: str | Path, model_description: ModelDescription, name: str,
                 guid: str | None = None) -> None:
        self.md = model_description
        self.ident: str = model_description.coSimulation.modelIdentifier
        self.name = name
        self.variables: dict[str, ScalarVariable] = {v.name: v for v in model_description.modelVariables}
        self.fmu = FMU2Slave(
            guid=model_description.guid if guid is None else guid,
            modelIdentifier=self.ident,
            unzipDirectory=str(unzipdir),
            instanceName=name,
        )
        self.callbacks: fmi2CallbackFunctions | None = None
        self.time = 0.0
        self._freed = False

    @classmethod
    def open(cls, path: str | Path, start_values: Mapping[str, Value] | None = None, name: str = "instance",
             callbacks: fmi2CallbackFunctions | None = None) -> FmuInstance:
        """The FMU at `path` unpacked, instantiated and initialized from time
        0 with `start_values` (see :meth:`initialize`)."""
        inst = cls(extract(str(path)), read_model_description(str(path)), name)
        inst.callbacks = callbacks
        return inst.instantiate().initialize(start_values)

    # -- life cycle -------------------------------------------------------------

    def instantiate(self, logging_on: bool = False) -> FmuInstance:
        """fmi2Instantiate with :attr:`callbacks`."""
        self.fmu.instantiate(visible=False, callbacks=self.callbacks, loggingOn=logging_on)
        return self

    def initialize(self, start_values: Mapping[str, Value] | None = None, start_time: float = 0.0,
                   stop_time: float | None = None) -> FmuInstance:
        """fmi2SetupExperiment, the start values set by name (an Enumeration's
        by item name or integer), fmi2EnterInitializationMode and
        fmi2ExitInitializationMode."""
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start_time
        return self

    def terminate(self) -> None:
        """fmi2Terminate: the values can still be read."""
        self.fmu.terminate()

    def free(self) -> None:
        """fmi2FreeInstance (or only the library's unloading when the
        instantiation failed); a second call does nothing."""
        if self._freed:
            return
        self._freed = True
        if self.fmu.component is not None:
            self.fmu.freeInstance()  # also unloads the library (one reference)
        else:
            self.fmu.freeLibrary()

    # -- variables by name ------------------------------------------------------

    def vr(self, name: str) -> int:
        """The value reference of the variable `name`."""
        return self.variables[name].valueReference

    def get(self, name: str) -> Value:
        """The value of the variable `name` (an Enumeration's as its integer)."""
        v = self.variables[name]
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return bool(self.fmu.getBoolean([v.valueReference])[0])
        if v.type == "String":
            return text_of(self.fmu.getString([v.valueReference])[0])
        raise TypeError(v.type)

    def get_many(self, names: Iterable[str]) -> tuple[Value, ...]:
        """The values of the variables `names`, in their order."""
        return tuple(self.get(n) for n in names)

    def set(self, name: str, value: Value) -> None:
        """Sets the variable `name`; an Enumeration takes an item name of its
        declared type or the integer."""
        v = self.variables[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type == "Integer":
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Enumeration":
            self.fmu.setInteger([v.valueReference], [enumeration_value(v, value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "String":
            self.fmu.setString([v.valueReference], [str(value)])
        else:
            raise TypeError(v.type)

    # -- stepping ---------------------------------------------------------------

    def do_step(self, t: float, h: float) -> int:
        """fmi2DoStep over [t, t + h]; returns the status (fmpy's doStep drops
        it), raises on fmi2Error and fmi2Fatal."""
        status = self.fmu.fmi2DoStep(self.fmu.component, t, h, fmi2True)
        self.time = t + h
        return status

    def step(self, h: float) -> int:
        """One step of size `h` from :attr:`time`; returns the status."""
        return self.do_step(self.time, h)

    def run(self, t0: float, n_steps: int, h: float, names: Iterable[str]) -> list[tuple[Value, ...]]:
        """`n_steps` steps of size `h` from `t0`; the values of `names` after each step."""
        names = list(names)
        rows = []
        for k in range(n_steps):
            self.do_step(t0 + k * h, h)
            rows.append(self.get_many(names))
        return rows
