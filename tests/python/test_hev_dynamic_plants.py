"""The dynamic (forward) plant FMUs ParallelHevDynamicPlant and
PowerSplitHevDynamicPlant (thesis 2.2, 2.1.3 and 3.3.3): they validate, the
unchanged ParallelHevEm and PowerSplitHevEm controllers drive them through
the fmpy master on the NEDC, the WLTC and the FTP-75 inside the
regulation's band with the ledger closed, and an FMU state restores the
run bit for bit."""

import math

import pytest
from fmpy.validation import validate_fmu

import powernet_fmu
from powernet_fmu import FmuInstance, quiet_callbacks
from test_dynamic_plant import beyond_band, path, restores_bit_for_bit


def isg_setpoints(p, t):
    """The engine stopped and restarted, the ISG charging at a varying power."""
    p.set("engine_on", (t // 40) % 2 == 1)
    p.set("P_em1", 2e3 + 1.5e3 * math.sin(0.05 * t))


def mg1_setpoints(p, t):
    """The engine started and stopped, MG1 generating at a varying power."""
    p.set("engine_on", (t // 40) % 2 == 1)
    p.set("P_em1", -5e3 - 3e3 * math.sin(0.05 * t))
    p.set("P_em2", 0.0)


#: Per class: the fuel gap against the quasi-static plant's per strategy, the
#: end SOE's tolerance against the quasi-static run's with ECMS + PI, the
#: setpoints of the state round trip, and the setpoint a NaN test sends.
#: Parallel HEV (docs/dynamic.md): the baseline 2-6 % more, its extra
#: losses also out of the battery; ECMS + PI 7-12 % more (the gearbox's
#: losses, which (2.6) leaves out, and recovery only through a locked
#: clutch). S/P-HEV: the baseline within 2 %; ECMS + PI 9-14 % more (the
#: engine's starts, which the quasi-static plant makes for free and the
#: controller's default charges nothing for), bounded so that a change
#: shows.
CLASSES = {
    "ParallelHev": ({"baseline": (0.0, 0.08), "ecms_pi": (0.03, 0.15)}, 0.03, isg_setpoints, "P_em1"),
    "PowerSplitHev": ({"baseline": (-0.02, 0.02), "ecms_pi": (0.05, 0.20)}, 0.02, mg1_setpoints, "P_em2"),
}


@pytest.mark.parametrize("vehicle", CLASSES)
def test_the_dynamic_plant_validates(fmu_dir, vehicle):
    assert validate_fmu(str(path(fmu_dir, f"{vehicle}DynamicPlant"))) == []


@pytest.mark.parametrize("cycle", ["NEDC", "WLTC_3b", "FTP_75"])
@pytest.mark.parametrize("strategy", ["baseline", "ecms_pi"])
@pytest.mark.parametrize("vehicle", CLASSES)
def test_the_controller_drives_the_dynamic_plant(fmu_dir, vehicle, strategy, cycle):
    plant = f"{vehicle}DynamicPlant"
    path(fmu_dir, plant)
    gaps, soe_tol, _, _ = CLASSES[vehicle]
    dyn, trace = powernet_fmu.run_system(vehicle, strategy, cycle, 1.0, fmu_dir=fmu_dir, plant=plant,
                                         record=["v_error", "v_ref", "v"], callbacks=quiet_callbacks())
    qs, _ = powernet_fmu.run_system(vehicle, strategy, cycle, 1.0, fmu_dir=fmu_dir, callbacks=quiet_callbacks())
    assert beyond_band(trace["t"], trace["v"], trace["v_ref"]) <= 0.0
    assert abs(dyn["ledger.residual"]) < 1e-6, dyn["ledger.residual"]
    lo, hi = gaps[strategy]
    gap = dyn["m_fuel"] / qs["m_fuel"] - 1
    assert lo < gap < hi, (dyn["m_fuel"], qs["m_fuel"])
    if strategy == "ecms_pi":
        assert abs(dyn["SOE"] - qs["SOE"]) < soe_tol, (dyn["SOE"], qs["SOE"])
    assert dyn["bad_input_count"] == 0


@pytest.mark.parametrize("vehicle", CLASSES)
def test_an_fmu_state_restores_the_run_bit_for_bit(fmu_dir, vehicle):
    restores_bit_for_bit(fmu_dir, f"{vehicle}DynamicPlant", CLASSES[vehicle][2])


@pytest.mark.parametrize("vehicle", CLASSES)
def test_a_nan_setpoint_is_held_and_counted(fmu_dir, vehicle):
    name = CLASSES[vehicle][3]
    p = FmuInstance.open(path(fmu_dir, f"{vehicle}DynamicPlant"), {"cycle": "NEDC"}, name="nan",
                         callbacks=quiet_callbacks())
    for k in range(30):
        p.set(name, float("nan"))
        p.do_step(float(k), 1.0)
    assert p.get("clamp_count") == 30
    assert all(math.isfinite(p.get(n)) for n in ["m_fuel", "SOE", "v", f"{name}_act", "ledger.residual"])
    assert abs(p.get("ledger.residual")) < 1e-6
    p.terminate()
    p.free()
