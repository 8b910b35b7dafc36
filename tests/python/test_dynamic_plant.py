"""The dynamic (forward) plant FMUs ConventionalDynamicPlant and
SeriesHevDynamicPlant (thesis 2.2): they validate, the unchanged
ConventionalEm and SeriesHevEm controllers drive them through the fmpy
master on the NEDC, the WLTC and the FTP-75, the driver follows the cycle
inside the regulation's band, the ledger closes, and an FMU state restores
the run bit for bit."""

import math
import subprocess

import pytest
from fmpy.validation import validate_fmu

import powernet_fmu
from powernet_fmu import FmuInstance, quiet_callbacks, release_binary

PLANT = "ConventionalDynamicPlant"
SERIES = "SeriesHevDynamicPlant"


def path(fmu_dir, plant=PLANT):
    p = fmu_dir / f"{plant}.fmu"
    assert p.is_file(), f"{p} does not exist: build the FMUs with `cargo fmu`"
    return p


@pytest.mark.parametrize("plant", [PLANT, SERIES])
def test_the_dynamic_plant_validates(fmu_dir, plant):
    assert validate_fmu(str(path(fmu_dir, plant))) == []


def beyond_band(t, v, v_ref):
    """The largest excursion of `v` beyond the regulation's band (±2 km/h
    around any reference speed within ±1 s) [m/s], on 1 s samples of a
    piecewise-linear reference."""
    worst = 0.0
    for k in range(len(t)):
        window = v_ref[max(k - 1, 0):k + 2]
        worst = max(worst, min(window) - 2 / 3.6 - v[k], v[k] - max(window) - 2 / 3.6)
    return worst


# The fuel the forward model burns more than the quasi-static one (rotating
# masses, gearbox losses, the driver's corrections; off the NEDC the
# driver's shift rule keeps a torque reserve): a band per cycle.
GAP = {"NEDC": (0.0, 0.08), "WLTC_3b": (0.0, 0.12), "FTP_75": (0.0, 0.15)}


@pytest.mark.parametrize("cycle", ["NEDC", "WLTC_3b", "FTP_75"])
@pytest.mark.parametrize("strategy", ["baseline", "ecms_pi"])
def test_the_conventional_controller_drives_the_dynamic_plant(fmu_dir, strategy, cycle):
    path(fmu_dir)
    dyn, trace = powernet_fmu.run_system("Conventional", strategy, cycle, 1.0, fmu_dir=fmu_dir, plant=PLANT,
                                         record=["v_error", "v_ref", "v"], callbacks=quiet_callbacks())
    qs, _ = powernet_fmu.run_system("Conventional", strategy, cycle, 1.0, fmu_dir=fmu_dir,
                                    callbacks=quiet_callbacks())
    # Inside the regulation's band (±2 km/h, ±1 s) at every communication point.
    worst = beyond_band(trace["t"], trace["v"], trace["v_ref"])
    assert worst <= 0.0, worst
    assert max(abs(e) for e in trace["v_error"]) > 0.0
    if cycle == "NEDC":
        assert max(trace["v_ref"]) == pytest.approx(120 / 3.6, abs=1e-9)
    # Every joule booked.
    assert abs(dyn["ledger.residual"]) < 1e-6, dyn["ledger.residual"]
    lo, hi = GAP[cycle]
    gap = dyn["m_fuel"] / qs["m_fuel"] - 1
    assert lo < gap < hi, (dyn["m_fuel"], qs["m_fuel"])
    # The controller keeps the 12 V battery where it keeps it on its own model.
    assert abs(dyn["SOE"] - qs["SOE"]) < 0.02, (dyn["SOE"], qs["SOE"])
    assert dyn["bad_input_count"] == 0


# The fuel the series HEV's forward plant burns more than the quasi-static
# one under the same controller (measured, docs/dynamic.md: −0.1 % to
# +2.9 %; the baseline's setpoints come from the controller's model, so
# its extra losses come out of the battery: −0.1 % on the WLTC with 6.5 %
# less SOE): the set's starts and speed changes, MG2's extra work for the
# tire's slip and the driver's corrections, the NiMH circuit's losses.
SERIES_GAP = (-0.01, 0.04)


@pytest.mark.parametrize("cycle", ["NEDC", "WLTC_3b", "FTP_75"])
@pytest.mark.parametrize("strategy", ["baseline", "ecms_pi"])
def test_the_series_controller_drives_the_dynamic_plant(fmu_dir, strategy, cycle):
    path(fmu_dir, SERIES)
    dyn, trace = powernet_fmu.run_system("SeriesHev", strategy, cycle, 1.0, fmu_dir=fmu_dir, plant=SERIES,
                                         record=["v_error", "v_ref", "v"], callbacks=quiet_callbacks())
    qs, _ = powernet_fmu.run_system("SeriesHev", strategy, cycle, 1.0, fmu_dir=fmu_dir,
                                    callbacks=quiet_callbacks())
    worst = beyond_band(trace["t"], trace["v"], trace["v_ref"])
    assert worst <= 0.0, worst
    assert abs(dyn["ledger.residual"]) < 1e-6, dyn["ledger.residual"]
    lo, hi = SERIES_GAP
    gap = dyn["m_fuel"] / qs["m_fuel"] - 1
    assert lo < gap < hi, (dyn["m_fuel"], qs["m_fuel"])
    # ECMS + PI keeps SOE where it keeps it on its own model; the baseline
    # (no battery power on the controller's model) has no SOE feedback.
    if strategy == "ecms_pi":
        assert abs(dyn["SOE"] - qs["SOE"]) < 0.02, (dyn["SOE"], qs["SOE"])
    assert dyn["bad_input_count"] == 0


def alternator_setpoints(p, t):
    """A varying alternator setpoint: the state must carry the battery and
    the drive train, not only the cycle's time."""
    p.set("P_em1", 400.0 + 300.0 * math.sin(0.05 * t))


def genset_setpoints(p, t):
    """The set started and stopped, at a varying power, MG2 recovering:
    the state must carry the set's start, the battery and the drive train."""
    p.set("engine_on", (t // 40) % 2 == 1)
    p.set("P_em1", 15e3 + 10e3 * math.sin(0.05 * t))
    p.set("P_em2", 30e3)


def restores_bit_for_bit(fmu_dir, plant, setpoints):
    """Runs 120 s, saves a serialized FMU state, runs 80 s more; a second
    instance restored from the state runs the same 80 s bit for bit."""
    names = ["m_fuel", "SOE", "v", "v_error", "distance", "ledger.residual", "U_b", "SOC", "w_m"]

    def drive(p, t0, n):
        rows = []
        for k in range(n):
            setpoints(p, t0 + k)
            p.do_step(t0 + k, 1.0)
            rows.append(p.get_many(names))
        return rows

    first = FmuInstance.open(path(fmu_dir, plant), {"cycle": "NEDC"}, name="first", callbacks=quiet_callbacks())
    drive(first, 0.0, 120)
    state = first.fmu.getFMUstate()
    serialized = first.fmu.serializeFMUstate(state)
    first.fmu.freeFMUstate(state)
    original = drive(first, 120.0, 80)
    second = FmuInstance.open(path(fmu_dir, plant), {"cycle": "NEDC"}, name="second", callbacks=quiet_callbacks())
    restored = second.fmu.deSerializeFMUstate(serialized)
    second.fmu.setFMUstate(restored)
    second.fmu.freeFMUstate(restored)
    again = drive(second, 120.0, 80)
    assert again == original
    for inst in (first, second):
        inst.terminate()
        inst.free()


def test_an_fmu_state_restores_the_run_bit_for_bit(fmu_dir):
    restores_bit_for_bit(fmu_dir, PLANT, alternator_setpoints)


def test_an_fmu_state_restores_the_series_run_bit_for_bit(fmu_dir):
    restores_bit_for_bit(fmu_dir, SERIES, genset_setpoints)


@pytest.mark.parametrize("plant", [PLANT, SERIES])
def test_a_nan_setpoint_is_held_and_counted(fmu_dir, plant):
    p = FmuInstance.open(path(fmu_dir, plant), {"cycle": "NEDC"}, name="nan", callbacks=quiet_callbacks())
    for k in range(30):
        p.set("P_em1", float("nan"))
        p.do_step(float(k), 1.0)
    assert p.get("clamp_count") == 30
    assert all(math.isfinite(p.get(n)) for n in ["m_fuel", "SOE", "v", "P_em1_act", "ledger.residual"])
    assert abs(p.get("ledger.residual")) < 1e-6
    p.terminate()
    p.free()


def test_a_step_longer_than_the_plant_takes_is_discarded_and_changes_nothing(fmu_dir):
    from fmpy.fmi1 import FMICallException
    p = FmuInstance.open(path(fmu_dir), {"cycle": "NEDC"}, name="long", callbacks=quiet_callbacks())
    assert p.do_step(0.0, 60.0) in (0, 1)  # a clamped setpoint warns
    before = p.get_many(["distance", "m_fuel", "SOE"])
    with pytest.raises(FMICallException, match="discard"):
        p.do_step(60.0, 601.0)
    # A discarded step leaves the instance where it was (FMI 2.0: the
    # master may read it, restore a state, reset or terminate).
    assert p.get_many(["distance", "m_fuel", "SOE"]) == before
    assert before[0] > 100.0
    p.terminate()
    p.free()


@pytest.mark.parametrize("pdm", [0, 250])
def test_the_qp_schedule_replays_on_both_plants(fmu_dir, tmp_path, pdm):
    """`powernet qp --schedule-out` replayed by the controller (`strategy =
    schedule`): on the quasi-static plant the QP's own fuel, on the dynamic
    plant charge-sustaining within 1 % of SOE and within 8 % of that fuel."""
    path(fmu_dir)
    csv = tmp_path / "qp.csv"
    args = ["--pdm", str(pdm)] if pdm else []
    out = subprocess.run([str(release_binary("powernet")), "qp", *args, "--schedule-out", str(csv)], check=True,
                         capture_output=True, text=True).stdout
    qp_fuel = float(next(line for line in out.splitlines() if line.split()[:1] == ["cycle"]).split()[1])
    plant_start = {"P_L_base": 470.0, "flexible_loads": True} if pdm else {}
    runs = {}
    for plant in [None, PLANT]:
        runs[plant], _ = powernet_fmu.run_system("Conventional", "schedule", "NEDC", 1.0, fmu_dir=fmu_dir, plant=plant,
                                                 plant_start=plant_start,
                                                 controller_start={"schedule_file": str(csv)},
                                                 callbacks=quiet_callbacks())
    assert runs[None]["m_fuel"] == pytest.approx(qp_fuel, abs=0.01)
    assert runs[None]["clamp_count"] == 0
    dyn = runs[PLANT]
    assert abs(dyn["SOE"] - 0.75) < 0.01, dyn["SOE"]
    assert 0.0 < dyn["m_fuel"] / qp_fuel - 1 < 0.08, (dyn["m_fuel"], qp_fuel)
    assert abs(dyn["ledger.residual"]) < 1e-6
