"""A plant FMU alone over a driving cycle, its setpoints computed step by
step from its own outputs by a policy, by default the baseline (thesis
3.1.2, 4.2): the engine always runs and the battery power is zero."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from fmpy.fmi2 import fmi2CallbackFunctions

from .instance import FmuInstance, Value
from .master import VEHICLES
from .model import drive_cycle

#: The plant FMUs, one per vehicle class.
PLANTS = tuple(f"{vehicle}Plant" for vehicle in VEHICLES)
#: The setpoints a policy returns, in its order.
PLANT_SETPOINTS = ("engine_on", "P_em1", "P_em2")

#: A policy: (plant, state it keeps between steps) -> (engine_on, P_em1, P_em2).
Policy = Callable[[FmuInstance, dict], tuple[bool, float, float]]


def baseline_setpoints(p: FmuInstance, state: dict) -> tuple[bool, float, float]:
    """Baseline setpoints (engine on, P_b = 0) from the plant's outputs, as
    a controller would compute them:

    * ConventionalPlant: the alternator supplies the loads, P_e = P_L; its
      mechanical input is found from the efficiency P_e1/P_em1_act of the
      previous step (the alternator map is the plant's, not the controller's);
    * SeriesHevPlant: the generator supplies MG2's electric demand and the
      loads (engine on its e-line), MG2 follows the traction demand;
    * ParallelHevPlant, PowerSplitHevPlant: machine 1 supplies the loads.
    """
    P_d, P_L = p.get("P_d"), p.get("P_L")
    if p.ident == "ConventionalPlant":
        eta = state.get("eta_alt", 0.6)
        p_em1_act, p_e1 = p.get("P_em1_act"), p.get("P_e1")
        if p_em1_act > 1.0 and p_e1 > 0.0:
            eta = p_e1 / p_em1_act
        state["eta_alt"] = eta
        return True, P_L / eta, 0.0
    if p.ident == "SeriesHevPlant":
        p_e2 = -max(P_d, 0.0) / p.get("eta_mm2")
        return True, max(P_L - p_e2, 0.0) / p.get("eta_g"), 0.0
    return True, P_L / p.get("eta_gm1"), 0.0


def apply_setpoints(p: FmuInstance, setpoints: Sequence[Value]) -> None:
    """Sets a policy's (engine_on, P_em1, P_em2) on the plant."""
    for name, value in zip(PLANT_SETPOINTS, setpoints):
        p.set(name, value)


def run_plant(path: str | Path, cycle: str = "NEDC", h: float = 1.0, policy: Policy = baseline_setpoints,
              start_values: Mapping[str, Value] | None = None,
              callbacks: fmi2CallbackFunctions | None = None) -> dict[str, Any]:
    """Runs the plant FMU at `path` over the whole built-in `cycle` (its end
    from the DriveCycle.fmu beside it) with the setpoints of `policy`;
    returns a dict of results."""
    path = Path(path)
    p = FmuInstance.open(path, {"cycle": cycle, **(start_values or {})}, name="plant", callbacks=callbacks)
    n = int(round(drive_cycle(path.parent / "DriveCycle.fmu", cycle).t_end / h))
    state: dict = {}
    t0 = time.perf_counter()
    for _ in range(n):
        apply_setpoints(p, policy(p, state))
        p.step(h)
    wall = time.perf_counter() - t0
    names = ["m_fuel", "SOE", "distance", "ledger.residual", "ledger.E_unmet", "ledger.E_brake",
             "ledger.E_fuel", "ledger.dE_s", "clamp_count"]
    out = {name: p.get(name) for name in names}
    out["wall_s"] = wall
    out["steps"] = n
    p.terminate()
    p.free()
    return out
