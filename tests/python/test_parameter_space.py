"""Closed loops through the FMUs (fmpy) over the parameter space: 100 random
parameter sets inside a physical envelope, the same values on the plant and
on its controller, random strategies and built-in cycles. Each run must keep
the invariants that catch wrong physics where the books still balance (the
Rust property test `fmu-src/powernet/tests/closed_loop.rs` checks the same
and more on 2000 loops in process):

* the plant's ledger closes (relative residual <= 1e-9), no NaN, fuel >= 0;
* the SOE stays within its window at every step;
* the controller's expected fuel and stored energy match the plant's within
  1 % (of the fuel, and of the battery's capacity);
* a clamped setpoint is rare (under 1 % of the steps that meet the demand);
* with ECMS + PI, no more demand is unmet than with the baseline.

And every plant and controller FMU takes β at its monotone limit
eta_minus^2 / (4 |P_b_min|) and refuses one beyond it at
fmi2ExitInitializationMode, naming the parameters.
"""

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description

from conftest import Instance
from powernet_fmu import VEHICLES, quiet_callbacks, run_system

#: The built-in cycles (items of the plants' ``cycle``) the cases drive.
CYCLES = ["NEDC", "UDDS", "HWFET", "mountain_trip"]
RUNS = 100

# (parameter, kind, low, high): "scale" multiplies the FMU's default, "value"
# sets the value itself. Parameters a class does not have are skipped.
ENVELOPE = [
    ("m", "scale", 0.6, 1.6),
    ("C_d", "value", 0.2, 0.45),
    ("E_cap", "scale", 0.25, 4.0),
    ("eta_plus", "value", 0.8, 1.0),
    ("eta_minus", "value", 0.8, 1.0),
    ("P_b_min", "scale", 0.5, 2.0),
    ("P_b_max", "scale", 0.5, 2.0),
    ("SOE_min", "value", 0.0, 0.4),
    ("SOE_max", "value", 0.6, 1.0),
    ("P_L_base", "value", 0.0, 2000.0),
    ("P_m_max", "scale", 0.5, 2.0),
    ("P_g_max", "scale", 0.5, 2.0),
    ("P_em1_min", "scale", 0.5, 2.0),
    ("P_em1_max", "scale", 0.5, 2.0),
    ("P_em2_min", "scale", 0.5, 2.0),
    ("P_em2_max", "scale", 0.5, 2.0),
    ("Z", "value", 2.0, 3.5),
]


def defaults(path):
    md = read_model_description(str(path))
    return {v.name: float(v.start) for v in md.modelVariables
            if v.causality == "parameter" and v.type == "Real" and v.start is not None}


def draw(rng, envelope, d):
    """A parameter set from `envelope` around the defaults `d`, the load's
    range widened to take its base."""
    p = {}
    for name, kind, lo, hi in envelope:
        if name in d:
            x = rng.uniform(lo, hi)
            p[name] = x * d[name] if kind == "scale" else x
    p["P_L_min"] = min(d["P_L_min"], p["P_L_base"])
    p["P_L_max"] = max(d["P_L_max"], p["P_L_base"])
    return p


def random_case(rng, fmu_dir):
    cls = VEHICLES[rng.integers(len(VEHICLES))]
    p = draw(rng, ENVELOPE, defaults(fmu_dir / f"{cls}Plant.fmu"))
    # beta up to the monotone limit eta_minus^2 / (4 |P_b,min|).
    p["beta"] = rng.uniform(0.0, 1.0) * p["eta_minus"] ** 2 / (4.0 * -p["P_b_min"])
    soe_0 = p["SOE_min"] + rng.uniform(0.0, 1.0) * (p["SOE_max"] - p["SOE_min"])
    strategy = ["baseline", "ecms", "ecms_pi"][rng.integers(3)]
    lam = rng.uniform(2e-5, 2e-4)
    cycle = CYCLES[rng.integers(len(CYCLES))]
    return cls, p, soe_0, strategy, lam, cycle


def run(cls, p, soe_0, strategy, lam, cycle, fmu_dir):
    ctl = dict(p)
    if strategy == "ecms":
        ctl["lambda"] = lam
    return run_system(
        cls, strategy, cycle, 1.0, fmu_dir=fmu_dir, plant_start={**p, "SOE_0": soe_0},
        controller_start=ctl, soe_ref=soe_0, record=["SOE", "ledger.E_unmet", "clamp_count"],
        callbacks=quiet_callbacks())


@pytest.mark.parametrize("seed", range(RUNS))
def test_closed_loop_invariants_through_the_fmus(seed, fmu_dir):
    rng = np.random.default_rng(seed)
    cls, p, soe_0, strategy, lam, cycle = random_case(rng, fmu_dir)
    case = f"{cls} {strategy} {cycle} {p} SOE_0 {soe_0}"
    r, tr = run(cls, p, soe_0, strategy, lam, cycle, fmu_dir)
    assert all(math.isfinite(x) for x in r.values()), case
    assert r["ledger.residual"] <= 1e-9, case
    assert r["m_fuel"] >= 0.0, case
    soe = np.asarray(tr["SOE"] + [r["SOE"]])
    assert soe.min() >= p["SOE_min"] - 1e-9 and soe.max() <= p["SOE_max"] + 1e-9, case
    assert abs(r["m_fuel_expected"] - r["m_fuel"]) <= 0.01 * r["m_fuel"] + 1e-3, case
    assert abs(r["dE_s_expected"] - r["ledger.dE_s"]) <= 0.01 * r["E_cap"], case
    # Steps whose clamp count rose while the demand was met.
    unmet = np.diff(np.asarray(tr["ledger.E_unmet"] + [r["ledger.E_unmet"]]))
    clamps = np.diff(np.asarray(tr["clamp_count"] + [r["clamp_count"]]))
    clamped = int(np.sum((clamps > 0) & (unmet <= 1e-6)))
    assert clamped * 100 <= len(unmet), f"{clamped} of {len(unmet)} steps clamped: {case}"
    if strategy == "ecms_pi":
        bl, _ = run(cls, p, soe_0, "baseline", lam, cycle, fmu_dir)
        assert r["ledger.E_unmet"] <= bl["ledger.E_unmet"] + 1e3, case


@pytest.mark.parametrize("kind", ["Plant", "Em"])
@pytest.mark.parametrize("cls", VEHICLES)
def test_a_beta_beyond_the_monotone_limit_is_refused_by_name(fmu_dir, cls, kind):
    path = fmu_dir / f"{cls}{kind}.fmu"
    d = defaults(path)
    limit = d["eta_minus"] ** 2 / (4.0 * -d["P_b_min"])
    md = read_model_description(str(path))
    for beta, refused in [(limit, False), (1.5 * limit, True)]:
        inst = Instance(extract(str(path)), md, "x").instantiate()
        try:
            if refused:
                with pytest.raises(Exception):
                    inst.initialize({"beta": beta})
                errors = " ".join(inst.messages())
                for name in ["p_b_min", "beta", "eta_minus"]:
                    assert name in errors, errors
            else:
                inst.initialize({"beta": beta})
        finally:
            inst.free()
