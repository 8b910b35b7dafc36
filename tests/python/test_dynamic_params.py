"""The dynamics' parameters of the dynamic plant FMUs (docs/dynamic.md,
Parameters): set off their defaults they change the run the way the physics
says, and a value that makes no physical sense is refused at
fmi2ExitInitializationMode with an error that names it (NaN already at
fmi2SetReal), the instance freed without a crash. (That each start value is
the forward plant's default: tests/plant_defaults.rs.)"""

import math

import pytest
from fmpy import extract, read_model_description

from conftest import FMI2_ERROR, FMICallException, Instance, failed_with, last_error
from powernet_fmu import FmuInstance, quiet_callbacks
from test_dynamic_plant import path

#: Setpoints held over a whole run, per plant: the engine on, the machines
#: at a constant power (the same for every run that is compared).
SETPOINTS = {
    "ConventionalDynamicPlant": {"engine_on": True, "P_em1": 600.0, "P_em2": 0.0},
    "SeriesHevDynamicPlant": {"engine_on": True, "P_em1": 20e3, "P_em2": 30e3},
    "ParallelHevDynamicPlant": {"engine_on": True, "P_em1": 1e3, "P_em2": 0.0},
    "PowerSplitHevDynamicPlant": {"engine_on": True, "P_em1": -5e3, "P_em2": 0.0},
}


def run(fmu_dir, plant, params=None, steps=1180):
    """`steps` 1 s steps of the NEDC on `plant` with its parameters
    `params`: the fuel, the RMS and the largest |v_error| and the ledger."""
    p = FmuInstance.open(path(fmu_dir, plant), {"cycle": "NEDC", **(params or {})}, name="params",
                         callbacks=quiet_callbacks())
    squares, worst = 0.0, 0.0
    for _ in range(steps):
        for name, value in SETPOINTS[plant].items():
            p.set(name, value)
        p.step(1.0)
        e = p.get("v_error")
        squares += e * e
        worst = max(worst, abs(e))
    out = {n: p.get(n) for n in ["m_fuel", "ledger.residual", "ledger.E_gear_loss", "ledger.E_shaft_loss",
                                 "ledger.E_tire_loss", "ledger.E_inertia", "ledger.W_m"]}
    out["rms_error"] = math.sqrt(squares / steps)
    out["worst_error"] = worst
    p.terminate()
    p.free()
    assert abs(out["ledger.residual"]) < 1e-6, out
    return out


@pytest.fixture(scope="module")
def defaults(fmu_dir):
    """The default run of each plant, once."""
    cache = {}

    def get(plant):
        if plant not in cache:
            cache[plant] = run(fmu_dir, plant)
        return cache[plant]

    return get


def test_a_slower_engine_tracks_the_cycle_worse(fmu_dir, defaults):
    # The engine's torque builds up over T_e: ten times slower, the driver
    # falls further behind the reference in each acceleration (measured:
    # an RMS error of 0.141 m/s against 0.088 m/s).
    base = defaults("ConventionalDynamicPlant")
    slow = run(fmu_dir, "ConventionalDynamicPlant", {"engine.T_e": 1.0})
    assert slow["rms_error"] > 1.3 * base["rms_error"], (slow, base)
    assert slow["worst_error"] > base["worst_error"], (slow, base)


def test_heavier_wheels_burn_more_fuel(fmu_dir, defaults):
    # Each acceleration spins the wheels up, and the brakes take the energy
    # back: three times the wheels' inertia is about 2 × 3.7/0.09 = 82 kg more
    # at the wheels (measured: 668.4 g against 663.8 g).
    base = defaults("ConventionalDynamicPlant")
    heavy = run(fmu_dir, "ConventionalDynamicPlant", {"chassis.J_w": 5.55, "chassis.J_r": 5.55})
    assert heavy["m_fuel"] > base["m_fuel"] + 1.0, (heavy["m_fuel"], base["m_fuel"])


def test_worse_gears_lose_more_and_burn_more(fmu_dir, defaults):
    # 0.90 in every gear against 0.95-0.98 (measured: 855 kJ of gear loss
    # against 407 kJ, 687.1 g against 663.8 g).
    base = defaults("ConventionalDynamicPlant")
    worse = run(fmu_dir, "ConventionalDynamicPlant", {f"gearbox.eta_g{k}": 0.9 for k in range(1, 6)})
    assert worse["ledger.E_gear_loss"] > 1.5 * base["ledger.E_gear_loss"], (worse, base)
    assert worse["m_fuel"] > base["m_fuel"] + 10.0, (worse["m_fuel"], base["m_fuel"])


def test_a_softer_shaft_rings_more_in_its_damper(fmu_dir, defaults):
    # Each torque step twists the shaft by τ/k_s and lets it ring at
    # sqrt(k_s/J): its twist rate, and so the damper's loss d_s·(ω_t − ω_w)²,
    # grows as the shaft gets softer (measured, a fifth of k_s: 3.8 kJ
    # against 0.9 kJ).
    base = defaults("ConventionalDynamicPlant")
    soft = run(fmu_dir, "ConventionalDynamicPlant", {"chassis.k_s": 3000.0})
    assert soft["ledger.E_shaft_loss"] > 2.0 * base["ledger.E_shaft_loss"], (soft, base)


def test_a_slower_or_weaker_traction_machine_tracks_the_cycle_worse(fmu_dir, defaults):
    # MG2 alone drives the series HEV: with its torque lagging by 2 s (an RMS
    # error of 0.166 m/s against 0.064 m/s measured), or held to a fifth of
    # its torque, 80 N·m, below what the NEDC's accelerations need (0.320 m/s).
    base = defaults("SeriesHevDynamicPlant")
    slow = run(fmu_dir, "SeriesHevDynamicPlant", {"mg2.T": 2.0})
    assert slow["rms_error"] > 1.5 * base["rms_error"], (slow, base)
    weak = run(fmu_dir, "SeriesHevDynamicPlant", {"mg2.tau_max": 80.0})
    assert weak["rms_error"] > 2.0 * base["rms_error"], (weak, base)
    assert weak["worst_error"] > 2.0 * base["worst_error"], (weak, base)


def test_a_weaker_driver_tracks_the_cycle_worse(fmu_dir, defaults):
    # A quarter of the proportional and a tenth of the integral gain
    # (measured: an RMS error of 0.109 m/s against 0.069 m/s; the
    # feed-forward does most of the tracking).
    base = defaults("PowerSplitHevDynamicPlant")
    weak = run(fmu_dir, "PowerSplitHevDynamicPlant", {"driver.k_p": 0.5, "driver.k_i": 0.05})
    assert weak["rms_error"] > 1.3 * base["rms_error"], (weak, base)


def test_a_slippery_road_slips_the_tires_more(fmu_dir, defaults):
    # A third of the friction's peak: the same force takes more slip
    # (measured: 85 kJ of slip against 28 kJ).
    base = defaults("ParallelHevDynamicPlant")
    wet = run(fmu_dir, "ParallelHevDynamicPlant", {"tire.D": 0.365})
    assert wet["ledger.E_tire_loss"] > 2.0 * base["ledger.E_tire_loss"], (wet, base)


# --------------------------------------------------------------------------
# Values that make no physical sense.
# --------------------------------------------------------------------------

#: (plant, parameter, value): refused at fmi2ExitInitializationMode.
NONSENSE = [
    ("ConventionalDynamicPlant", "chassis.J_w", 0.0),
    ("ConventionalDynamicPlant", "gearbox.eta_g3", 1.2),
    ("ConventionalDynamicPlant", "engine.T_e", -0.1),
    ("SeriesHevDynamicPlant", "mg2.T", 0.0),
    ("SeriesHevDynamicPlant", "tire.E", 1.5),
    ("ParallelHevDynamicPlant", "isg.J", -0.03),
    ("ParallelHevDynamicPlant", "driver.k_reserve", 0.5),
    ("PowerSplitHevDynamicPlant", "pg.J_c", math.inf),
    ("PowerSplitHevDynamicPlant", "chassis.k_s", -1e300),
]


def instance(fmu_dir, plant, tmp_path_factory):
    p = path(fmu_dir, plant)
    unzipdir = extract(str(p), str(tmp_path_factory.mktemp(plant)))
    inst = Instance(unzipdir, read_model_description(str(p)), plant)
    inst.instantiate()
    inst.fmu.setupExperiment(startTime=0.0)
    return inst


@pytest.mark.parametrize("plant,name,value", NONSENSE, ids=[f"{n}={v}" for _, n, v in NONSENSE])
def test_a_value_that_makes_no_sense_is_refused_naming_it(fmu_dir, tmp_path_factory, plant, name, value):
    inst = instance(fmu_dir, plant, tmp_path_factory)
    try:
        inst.set(name, value)
        inst.fmu.enterInitializationMode()
        with pytest.raises(FMICallException) as e:
            inst.fmu.exitInitializationMode()
        failed_with(e, "fmi2ExitInitializationMode")
        message = last_error(inst)
        assert "parameters make no physical sense" in message, message
        assert f"{name} = " in message and ("is outside" in message), message
        # Nothing else went wrong, and the instance starts over from its reset.
        assert len(inst.messages(status=FMI2_ERROR)) == 1, inst.log_text()
        inst.fmu.reset()
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        inst.fmu.exitInitializationMode()
        inst.do_step(0.0, 1.0)
        assert math.isfinite(inst.get("v"))
    finally:
        inst.free()


@pytest.mark.parametrize("plant", SETPOINTS)
def test_nan_is_refused_when_set(fmu_dir, tmp_path_factory, plant):
    inst = instance(fmu_dir, plant, tmp_path_factory)
    try:
        with pytest.raises(FMICallException) as e:
            inst.set("chassis.k_s", math.nan)
        failed_with(e, "fmi2SetReal")
        assert "chassis.k_s" in last_error(inst)
        # The value is kept: the plant initializes with the default.
        inst.fmu.enterInitializationMode()
        assert inst.get("chassis.k_s") == 15000.0
        inst.fmu.exitInitializationMode()
    finally:
        inst.free()
