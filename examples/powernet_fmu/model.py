"""What the FMUs state about themselves: the items of their enumerations
(driving cycles, strategies, operating modes) from the model description,
and the end time and length of the built-in driving cycles from
DriveCycle.fmu."""

from __future__ import annotations

import functools
from pathlib import Path
from typing import NamedTuple

from fmpy import read_model_description
from fmpy.model_description import ModelDescription

from .instance import FmuInstance, enumeration, quiet_callbacks

#: Items of the ``cycle`` enumeration that need more than the item: the CSV
#: file ``cycle_file``, or the inputs ``v_ext``, ``a_ext``, ``alpha_ext``,
#: ``gear_ext``.
NOT_BUILT_IN = ("file", "external")


def _model_description(md: ModelDescription | str | Path) -> ModelDescription:
    return md if isinstance(md, ModelDescription) else read_model_description(str(md))


def kinds(md: ModelDescription | str | Path, variable: str) -> dict[str, int]:
    """{item name: value} of the enumeration of `variable` in `md` (a model
    description, or the path of an FMU), in the order of the model
    description: ``cycle`` of a plant or of DriveCycle, ``strategy`` and
    ``mode`` of a controller."""
    md = _model_description(md)
    v = next((v for v in md.modelVariables if v.name == variable), None)
    if v is None or v.type != "Enumeration":
        raise KeyError(f"{md.modelName} has no Enumeration variable {variable!r}")
    return enumeration(v)


def builtin_cycles(md: ModelDescription | str | Path) -> dict[str, int]:
    """The items of ``cycle`` in `md` (a model description, or the path of an
    FMU) that are built-in driving cycles."""
    return {name: value for name, value in kinds(md, "cycle").items() if name not in NOT_BUILT_IN}


class Cycle(NamedTuple):
    """A built-in driving cycle as DriveCycle.fmu states it."""

    name: str
    #: its item of the ``cycle`` enumeration
    kind: int
    #: end time [s], the stop time of a run over the cycle (``t_end``)
    t_end: float
    #: length [m] (``distance_total``)
    distance: float


@functools.cache
def drive_cycle(path: str | Path, name: str) -> Cycle:
    """The built-in cycle `name` of the DriveCycle FMU at `path`. The plants
    play the same cycles but state neither end time nor length; DriveCycle
    computes both when it is initialized."""
    kind = builtin_cycles(path)[name]
    dc = FmuInstance.open(path, {"cycle": kind}, name="drive_cycle", callbacks=quiet_callbacks())
    try:
        t_end, distance = dc.get_many(["t_end", "distance_total"])
        dc.terminate()
    finally:
        dc.free()
    return Cycle(name, kind, t_end, distance)
