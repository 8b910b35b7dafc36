"""Random vehicles through a controller FMU and its dynamic (forward) plant
FMU (thesis 2.2), off the defaults: the same random parameter set on the
plant and on its controller (inside an envelope where the drive train can
still follow the cycle), a random strategy and built-in cycle, and the
quasi-static plant of the class under the same controller beside it.
Each run must keep the invariants that catch wrong physics where the books
still balance:

* the forward plant's ledger closes (relative residual below 1e-6), no
  NaN, fuel > 0;
* the SOE stays within its window at every communication point;
* the driver follows the cycle inside the regulation's band (±2 km/h,
  ±1 s) at every communication point;
* the forward plant burns between 5 % less and 20 % more than the
  quasi-static plant under the same controller, parameters and cycle (the
  forward model's extra physics: gear losses, rotating masses, starts,
  the impedance battery; a wrong sign or a lost flow leaves the band) —
  30 % for the S/P-HEV under ECMS + PI, whose starts at speed take MG1
  more than a step (docs/dynamic.md);
* ECMS + PI stays charge-sustaining on it (end SOE within 5 % of SOE_0).
"""

import math

import numpy as np
import pytest
from powernet_fmu import VEHICLES, quiet_callbacks, run_system
from test_dynamic_plant import beyond_band
from test_parameter_space import defaults, draw

#: Cases per class (seeded).
RUNS = 5
CYCLES = ["NEDC", "UDDS", "HWFET"]

# (parameter, kind, low, high): "scale" multiplies the FMU's default,
# "value" sets the value itself; parameters a class lacks are skipped. The
# envelope keeps power to follow the cycles: a heavier car gets no weaker
# engine than the default.
ENVELOPE = [
    ("m", "scale", 0.8, 1.3),
    ("C_d", "value", 0.25, 0.4),
    ("E_cap", "scale", 0.5, 2.0),
    ("SOE_min", "value", 0.1, 0.4),
    ("SOE_max", "value", 0.8, 1.0),
    ("P_L_base", "value", 100.0, 1500.0),
    ("P_m_max", "scale", 1.0, 1.5),
    ("P_em1_min", "scale", 0.8, 1.5),
    ("P_em1_max", "scale", 0.8, 1.5),
    ("P_em2_min", "scale", 1.0, 1.5),
    ("P_em2_max", "scale", 1.0, 1.5),
]


def random_case(rng, cls, fmu_dir):
    p = draw(rng, ENVELOPE, defaults(fmu_dir / f"{cls}DynamicPlant.fmu"))
    soe_0 = p["SOE_min"] + rng.uniform(0.3, 0.7) * (p["SOE_max"] - p["SOE_min"])
    strategy = ["baseline", "ecms_pi"][rng.integers(2)]
    cycle = CYCLES[rng.integers(len(CYCLES))]
    return p, soe_0, strategy, cycle


def run(cls, p, soe_0, strategy, cycle, fmu_dir, plant=None):
    return run_system(
        cls, strategy, cycle, 1.0, fmu_dir=fmu_dir, plant=plant, plant_start={**p, "SOE_0": soe_0},
        controller_start=dict(p), soe_ref=soe_0, record=["SOE", "v", "v_ref"] if plant else [],
        callbacks=quiet_callbacks())


@pytest.mark.parametrize("seed", range(RUNS))
@pytest.mark.parametrize("cls", VEHICLES)
def test_random_vehicles_keep_the_invariants_on_the_dynamic_plant(fmu_dir, cls, seed):
    rng = np.random.default_rng(1000 + 17 * seed + VEHICLES.index(cls))
    p, soe_0, strategy, cycle = random_case(rng, cls, fmu_dir)
    case = f"{cls} {strategy} {cycle} {p} SOE_0 {soe_0}"
    dyn, tr = run(cls, p, soe_0, strategy, cycle, fmu_dir, plant=f"{cls}DynamicPlant")
    qs, _ = run(cls, p, soe_0, strategy, cycle, fmu_dir)
    assert all(math.isfinite(x) for x in dyn.values() if isinstance(x, float)), case
    assert abs(dyn["ledger.residual"]) < 1e-6, case
    assert dyn["m_fuel"] > 0.0, case
    soe = np.asarray(tr["SOE"] + [dyn["SOE"]])
    assert soe.min() >= p["SOE_min"] - 1e-9 and soe.max() <= p["SOE_max"] + 1e-9, case
    assert beyond_band(tr["t"], tr["v"], tr["v_ref"]) <= 0.0, case
    gap = dyn["m_fuel"] / qs["m_fuel"] - 1
    top = 0.30 if (cls, strategy) == ("PowerSplitHev", "ecms_pi") else 0.20
    assert -0.05 < gap < top, f"{dyn['m_fuel']} g vs {qs['m_fuel']} g: {case}"
    if strategy == "ecms_pi":
        assert abs(dyn["SOE"] - soe_0) < 0.05, case
