"""The dynamic (forward) plant FMU ParallelHevDynamicPlant (thesis 2.2 and
2.1.3): it validates, the unchanged ParallelHevEm controller drives it
through the fmpy master on the NEDC, the WLTC and the FTP-75 inside the
regulation's band with the ledger closed, and an FMU state restores the
run bit for bit."""

import math

import pytest
from fmpy.validation import validate_fmu

import powernet_fmu
from powernet_fmu import FmuInstance, quiet_callbacks
from test_dynamic_plant import beyond_band, path, restores_bit_for_bit

PLANT = "ParallelHevDynamicPlant"

# The fuel against ParallelHevPlant's (docs/dynamic.md): the baseline 2-6 %
# more, its extra losses also out of the battery; ECMS + PI 7-12 % more
# (the gearbox's losses, which (2.6) leaves out, and recovery only through
# a locked clutch), with the end SOE within 0.03 of the quasi-static run's.
GAP = {"baseline": (0.0, 0.08), "ecms_pi": (0.03, 0.15)}


def test_the_parallel_dynamic_plant_validates(fmu_dir):
    assert validate_fmu(str(path(fmu_dir, PLANT))) == []


@pytest.mark.parametrize("cycle", ["NEDC", "WLTC_3b", "FTP_75"])
@pytest.mark.parametrize("strategy", ["baseline", "ecms_pi"])
def test_the_parallel_controller_drives_the_dynamic_plant(fmu_dir, strategy, cycle):
    path(fmu_dir, PLANT)
    dyn, trace = powernet_fmu.run_system("ParallelHev", strategy, cycle, 1.0, fmu_dir=fmu_dir, plant=PLANT,
                                         record=["v_error", "v_ref", "v"], callbacks=quiet_callbacks())
    qs, _ = powernet_fmu.run_system("ParallelHev", strategy, cycle, 1.0, fmu_dir=fmu_dir,
                                    callbacks=quiet_callbacks())
    assert beyond_band(trace["t"], trace["v"], trace["v_ref"]) <= 0.0
    assert abs(dyn["ledger.residual"]) < 1e-6, dyn["ledger.residual"]
    lo, hi = GAP[strategy]
    gap = dyn["m_fuel"] / qs["m_fuel"] - 1
    assert lo < gap < hi, (dyn["m_fuel"], qs["m_fuel"])
    if strategy == "ecms_pi":
        assert abs(dyn["SOE"] - qs["SOE"]) < 0.03, (dyn["SOE"], qs["SOE"])
    assert dyn["bad_input_count"] == 0


def isg_setpoints(p, t):
    """The engine stopped and restarted, the ISG charging at a varying power."""
    p.set("engine_on", (t // 40) % 2 == 1)
    p.set("P_em1", 2e3 + 1.5e3 * math.sin(0.05 * t))


def test_an_fmu_state_restores_the_parallel_run_bit_for_bit(fmu_dir):
    restores_bit_for_bit(fmu_dir, PLANT, isg_setpoints)


def test_a_nan_setpoint_is_held_and_counted(fmu_dir):
    p = FmuInstance.open(path(fmu_dir, PLANT), {"cycle": "NEDC"}, name="nan", callbacks=quiet_callbacks())
    for k in range(30):
        p.set("P_em1", float("nan"))
        p.do_step(float(k), 1.0)
    assert p.get("clamp_count") == 30
    assert all(math.isfinite(p.get(n)) for n in ["m_fuel", "SOE", "v", "P_em1_act", "ledger.residual"])
    assert abs(p.get("ledger.residual")) < 1e-6
    p.terminate()
    p.free()
