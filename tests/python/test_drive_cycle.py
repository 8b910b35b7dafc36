"""Tests of DriveCycle.fmu (FMI 2.0 co-simulation) through fmpy.

Interface: parameters ``cycle`` (CycleKind: 1 NEDC, 2 WLTC_3b, 3 FTP_75,
4 UDDS, 5 HWFET, 6 file, 8 mountain_trip) and ``cycle_file``; outputs ``v``,
``a``, ``alpha``, ``gear``, ``distance``; calculated parameters ``t_end``,
``distance_total``.

The tests name the cycles by their items (the FMU's model description maps
them to values; ``test_builtin_cycle`` checks the values once). The end
times and lengths they expect are the cycles' own (docs/cycles.md), not read
from the FMU under test.
"""

from __future__ import annotations

import re
import zipfile
from datetime import datetime

import fmpy
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import FMI2_ERROR, FMI2_FATAL, FMI2_OK, FMI2_WARNING, Instance, failed_with, last_error
from powernet_fmu import kinds

OUTPUTS = ["v", "a", "alpha", "gear", "distance"]
KMH = 1 / 3.6
NEDC_T_END = 1180.0
NEDC_KM = 11.01
NEDC_M = 11013.19
FMI2_LAST_SUCCESSFUL_TIME = 2


def simulate(path, stop_time, h, start_values=None, output=("v", "a", "alpha", "gear", "distance", "t_end", "distance_total")):
    return simulate_fmu(
        str(path),
        stop_time=stop_time,
        step_size=h,
        output_interval=h,
        start_values=start_values or {},
        output=list(output),
    )


def row_at(result, t):
    """The result row at time t (which must be an output point)."""
    i = int(np.argmin(np.abs(result["time"] - t)))
    assert result["time"][i] == pytest.approx(t, abs=1e-6), f"no output point at t = {t} s"
    return result[i]


def nedc(new_instance, name=None, **kw):
    inst = new_instance(name, **kw)
    inst.initialize({"cycle": "NEDC"})
    return inst


@pytest.fixture(scope="module")
def cycle_kind(drive_cycle_md) -> dict[str, int]:
    """{item: value} of DriveCycle's ``cycle``."""
    return kinds(drive_cycle_md, "cycle")


# ---------------------------------------------------------------------------
# Packaging
# ---------------------------------------------------------------------------


def test_validate_fmu_finds_no_problems(drive_cycle_fmu):
    assert validate_fmu(str(drive_cycle_fmu)) == []


def test_packaged_model_description_has_guid_and_date(drive_cycle_fmu):
    with zipfile.ZipFile(drive_cycle_fmu) as zf:
        xml = zf.read("modelDescription.xml").decode("utf-8")
    guid = re.search(r'\bguid="([^"]*)"', xml).group(1)
    date = re.search(r'\bgenerationDateAndTime="([^"]*)"', xml).group(1)
    hexd = "[0-9a-fA-F]"
    assert re.fullmatch(rf"\{{{hexd}{{8}}-{hexd}{{4}}-{hexd}{{4}}-{hexd}{{4}}-{hexd}{{12}}\}}", guid), guid
    assert "@" not in guid and "@" not in date
    # xs:dateTime, e.g. 2024-05-01T12:00:00Z
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?(Z|[+-]\d\d:\d\d)?", date), date
    datetime.fromisoformat(date.replace("Z", "+00:00"))
    assert "@GUID@" not in xml and "@GENERATION_DATE_AND_TIME@" not in xml


# ---------------------------------------------------------------------------
# Cycle values through simulate_fmu
# ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def nedc_runs(drive_cycle_fmu):
    return {h: simulate(drive_cycle_fmu, NEDC_T_END, h) for h in (1.0, 0.1)}


@pytest.mark.parametrize("h", [1.0, 0.1])
def test_nedc(nedc_runs, h, stray_log):
    r = nedc_runs[h]
    assert r["time"][0] == 0.0
    assert r["time"][-1] == pytest.approx(NEDC_T_END, abs=1e-9)
    assert len(r) == round(NEDC_T_END / h) + 1
    final = r[-1]
    assert final["distance"] / 1000 == pytest.approx(NEDC_KM, abs=0.01)
    assert final["distance"] == pytest.approx(NEDC_M, abs=0.01)
    assert row_at(r, 780.0)["distance"] / 1000 == pytest.approx(4.06, abs=0.01)
    assert np.all(r["t_end"] == NEDC_T_END)
    assert final["distance_total"] == pytest.approx(final["distance"], abs=1e-9)
    assert row_at(r, 10.0)["gear"] == 1
    assert r["v"].max() / KMH == pytest.approx(120.0, abs=1e-9)
    assert np.all(r["v"] >= 0)
    assert np.all(np.diff(r["distance"]) >= 0)
    assert np.all(r["alpha"] == 0.0)
    # nothing to warn about within the cycle
    assert [m for m in stray_log if m.status >= FMI2_WARNING] == []


def test_nedc_values_do_not_depend_on_step_size(nedc_runs):
    coarse, fine = nedc_runs[1.0], nedc_runs[0.1]
    fine_at_seconds = fine[::10]
    assert len(fine_at_seconds) == len(coarse)
    np.testing.assert_allclose(fine_at_seconds["time"], coarse["time"], atol=1e-9)
    np.testing.assert_allclose(fine_at_seconds["v"], coarse["v"], atol=1e-9)
    np.testing.assert_allclose(fine_at_seconds["distance"], coarse["distance"], atol=1e-6)


# CycleKind items other than NEDC and file: (name, end time [s], length [km])
BUILTIN = [("WLTC_3b", 1800.0, 23.27), ("FTP_75", 1874.0, 17.77), ("UDDS", 1369.0, 11.99), ("HWFET", 765.0, 16.51),
           ("mountain_trip", 1098.0, 7.51)]


@pytest.mark.parametrize("name,t_end,km", BUILTIN, ids=[b[0] for b in BUILTIN])
def test_builtin_cycle(drive_cycle_fmu, cycle_kind, name, t_end, km, stray_log):
    assert cycle_kind == {"NEDC": 1, "WLTC_3b": 2, "FTP_75": 3, "UDDS": 4, "HWFET": 5, "file": 6, "mountain_trip": 8}
    r = simulate(drive_cycle_fmu, t_end, 1.0, {"cycle": cycle_kind[name]})
    final = r[-1]
    assert np.all(r["t_end"] == t_end)
    assert final["time"] == pytest.approx(t_end)
    assert final["distance"] / 1000 == pytest.approx(km, abs=0.01)
    assert final["distance_total"] == pytest.approx(final["distance"], abs=1e-9)
    assert final["v"] == 0.0  # every built-in cycle ends at standstill
    assert np.all(r["v"] >= 0)
    assert [m for m in stray_log if m.status >= FMI2_WARNING] == []


# ---------------------------------------------------------------------------
# Acceleration = slope of the current segment
# ---------------------------------------------------------------------------


def test_acceleration_is_slope_of_speed(nedc_runs):
    r = nedc_runs[0.1]
    t, v, a = r["time"], r["v"], r["a"]
    dt = np.diff(t)
    dv = np.diff(v)
    # Where a(t_i) == a(t_i+1), t_i and t_i+1 lie on one straight piece of the
    # speed (one segment, or neighbours of equal slope): v is linear there.
    same = a[:-1] == a[1:]
    err = np.abs(dv - a[:-1] * dt)
    assert np.all(err[same] <= 1e-9), f"max error {err[same].max()} at t = {t[:-1][same][np.argmax(err[same])]} s"
    accelerating = same & (a[:-1] != 0)
    assert accelerating.sum() > 1000  # the check covered a good part of the ramps
    assert same.sum() > 0.9 * len(same)

    # first ramp of the NEDC: 0 -> 15 km/h from 11 s to 15 s
    ramp = (t > 11.05) & (t < 14.95)
    assert ramp.sum() == 39
    assert np.all(a[ramp] == pytest.approx(15 * KMH / 4, abs=1e-12))
    np.testing.assert_allclose(v[ramp], (t[ramp] - 11) * 15 * KMH / 4, atol=1e-9)
    i = np.flatnonzero(ramp)
    np.testing.assert_allclose(v[i + 1] - v[i], a[i] * 0.1, atol=1e-9)


def test_acceleration_is_right_continuous_at_breakpoints(nedc_runs):
    r = nedc_runs[1.0]
    assert row_at(r, 10.0)["a"] == 0.0
    assert row_at(r, 11.0)["a"] == pytest.approx(15 * KMH / 4, abs=1e-12)  # segment starting at 11 s
    assert row_at(r, 11.0)["v"] == 0.0
    assert row_at(r, 15.0)["a"] == 0.0  # constant 15 km/h from 15 s
    assert row_at(r, 15.0)["v"] == pytest.approx(15 * KMH, abs=1e-12)


def test_past_the_end_holds_last_speed_and_warns_once(new_instance):
    inst = nedc(new_instance)
    statuses = {inst.do_step(float(k), 1.0) for k in range(int(NEDC_T_END))}
    assert statuses == {FMI2_OK}
    assert inst.messages(status=FMI2_WARNING) == []
    v_end, d_end = inst.get("v"), inst.get("distance")
    assert inst.do_step(NEDC_T_END, 1.0) == FMI2_WARNING
    for k in range(1, 10):
        inst.do_step(NEDC_T_END + k, 1.0)
    assert inst.get("v") == v_end == 0.0
    assert inst.get("a") == 0.0
    assert inst.get("distance") == d_end
    warnings = inst.messages(status=FMI2_WARNING)
    assert len(warnings) == 1, inst.log_text()
    assert "past the end" in warnings[0] and "1180" in warnings[0]


def test_last_successful_time(new_instance):
    inst = nedc(new_instance)
    inst.run(0.0, 10, 1.0, [])
    assert inst.fmu.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME) == 10.0


# ---------------------------------------------------------------------------
# FMU state
# ---------------------------------------------------------------------------


@pytest.fixture
def nedc_state_at_500(new_instance):
    """An NEDC instance run to 500 s and its serialized state taken there."""
    inst = nedc(new_instance, "original")
    inst.run(0.0, 500, 1.0, [])
    at_500 = inst.get_many(OUTPUTS)
    state = inst.fmu.getFMUstate()
    data = inst.fmu.serializeFMUstate(state)
    inst.fmu.freeFMUstate(state)
    assert state.value is None  # fmi2FreeFMUstate sets the pointer to NULL
    return inst, data, at_500


@pytest.mark.parametrize("second_cycle", ["NEDC", "WLTC_3b"], ids=["second_NEDC", "second_WLTC"])
def test_fmu_state_round_trip(nedc_state_at_500, new_instance, cycle_kind, second_cycle):
    inst, data, at_500 = nedc_state_at_500
    assert isinstance(data, bytes) and len(data) > 0
    continued = inst.run(500.0, 680, 1.0, OUTPUTS)
    assert continued[-1][4] == pytest.approx(NEDC_M, abs=0.01)

    # back to 500 s in the same instance
    state = inst.fmu.deSerializeFMUstate(data)
    inst.fmu.setFMUstate(state)
    inst.fmu.freeFMUstate(state)
    assert inst.get_many(OUTPUTS) == at_500
    with pytest.raises(FMICallException) as e:  # the FMU's time is 500 s again
        inst.do_step(NEDC_T_END, 1.0)
    failed_with(e, "fmi2DoStep")
    assert inst.run(500.0, 680, 1.0, OUTPUTS) == continued

    # into a second instance, initialized on its own (possibly for another cycle)
    other = new_instance("restored")
    other.initialize({"cycle": second_cycle})
    state = other.fmu.deSerializeFMUstate(data)
    other.fmu.setFMUstate(state)
    other.fmu.freeFMUstate(state)
    assert other.get("cycle") == cycle_kind["NEDC"]
    assert other.get("t_end") == NEDC_T_END
    assert other.get_many(OUTPUTS) == at_500
    assert other.run(500.0, 680, 1.0, OUTPUTS) == continued

    assert inst.messages(status=FMI2_ERROR) == [last_error(inst)]  # only the refused doStep
    assert other.messages(status=FMI2_ERROR) == []


def test_fmu_state_get_set_without_serializing(new_instance):
    inst = nedc(new_instance)
    inst.run(0.0, 300, 1.0, [])
    state = inst.fmu.getFMUstate()
    first = inst.run(300.0, 100, 1.0, OUTPUTS)
    inst.fmu.setFMUstate(state)
    assert inst.run(300.0, 100, 1.0, OUTPUTS) == first
    # a state can be set several times
    inst.fmu.setFMUstate(state)
    assert inst.run(300.0, 100, 1.0, OUTPUTS) == first
    inst.fmu.freeFMUstate(state)


BAD_BYTES = {
    "truncated": (lambda data: data[:-5], "truncated"),
    "foreign": (lambda data: np.random.default_rng(20240501).bytes(64), "not an FMU state"),
}


@pytest.mark.parametrize("kind", BAD_BYTES)
def test_deserialize_refuses_bad_bytes(nedc_state_at_500, kind):
    inst, data, at_500 = nedc_state_at_500
    mangle, word = BAD_BYTES[kind]
    bad = mangle(data)
    assert bad != data
    with pytest.raises(FMICallException) as e:
        inst.fmu.deSerializeFMUstate(bad)
    failed_with(e, "fmi2DeSerializeFMUstate")
    message = last_error(inst)
    assert "fmi2DeSerializeFMUstate" in message and word in message, message
    # the instance is untouched and still works
    assert inst.get_many(OUTPUTS) == at_500
    assert inst.do_step(500.0, 1.0) == FMI2_OK
    assert inst.fmu.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME) == 501.0
    # and the good bytes are still accepted
    state = inst.fmu.deSerializeFMUstate(data)
    inst.fmu.setFMUstate(state)
    inst.fmu.freeFMUstate(state)
    assert inst.get_many(OUTPUTS) == at_500


def test_deserialize_refuses_every_prefix_and_every_byte_flip(nedc_state_at_500):
    """No damaged state is accepted, none crashes the instance (fmi2Fatal)."""
    inst, data, at_500 = nedc_state_at_500
    for cut in range(len(data)):
        with pytest.raises(FMICallException) as e:
            inst.fmu.deSerializeFMUstate(data[:cut])
        failed_with(e, "fmi2DeSerializeFMUstate")
        message = last_error(inst)
        assert "truncated" in message or "too short" in message, (cut, message)
    for i in range(len(data)):
        bad = bytearray(data)
        bad[i] ^= 0xFF
        with pytest.raises(FMICallException) as e:
            inst.fmu.deSerializeFMUstate(bytes(bad))
        failed_with(e, "fmi2DeSerializeFMUstate")
    with pytest.raises(FMICallException) as e:
        inst.fmu.deSerializeFMUstate(data + b"\0")
    failed_with(e, "fmi2DeSerializeFMUstate")
    assert "trailing" in last_error(inst)
    assert inst.messages(status=FMI2_FATAL) == []
    assert inst.get_many(OUTPUTS) == at_500
    assert inst.do_step(500.0, 1.0) == FMI2_OK


def test_set_null_fmu_state_is_an_error(new_instance):
    from fmpy.fmi2 import fmi2FMUstate

    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        inst.fmu.setFMUstate(fmi2FMUstate())
    failed_with(e, "fmi2SetFMUstate")
    assert "fmi2SetFMUstate" in last_error(inst)
    assert inst.do_step(0.0, 1.0) == FMI2_OK


# ---------------------------------------------------------------------------
# Illegal call sequences and bad arguments
# ---------------------------------------------------------------------------


def test_do_step_before_initialization(new_instance):
    inst = new_instance()
    with pytest.raises(FMICallException) as e:
        inst.fmu.doStep(0.0, 1.0)
    failed_with(e, "fmi2DoStep")
    message = last_error(inst)
    assert "fmi2DoStep" in message and "Instantiated" in message, message

    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        inst.fmu.doStep(0.0, 1.0)
    failed_with(e, "fmi2DoStep")
    message = last_error(inst)
    assert "fmi2DoStep" in message and "InitializationMode" in message, message

    # the instance is still usable
    inst.fmu.exitInitializationMode()
    assert inst.do_step(0.0, 1.0) == FMI2_OK
    assert inst.get("t_end") == NEDC_T_END


def test_get_before_initialization(new_instance):
    inst = new_instance()
    with pytest.raises(FMICallException) as e:
        inst.get("v")
    failed_with(e, "fmi2GetReal")
    message = last_error(inst)
    assert "fmi2GetReal" in message and "Instantiated" in message, message
    inst.initialize()
    assert inst.get("v") == 0.0


def test_exit_initialization_twice(new_instance):
    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        inst.fmu.exitInitializationMode()
    failed_with(e, "fmi2ExitInitializationMode")
    message = last_error(inst)
    assert "fmi2ExitInitializationMode" in message and "StepComplete" in message, message
    assert inst.do_step(0.0, 1.0) == FMI2_OK


@pytest.mark.parametrize(
    "call,function",
    [
        (lambda f: f.setupExperiment(startTime=0.0), "fmi2SetupExperiment"),
        (lambda f: f.enterInitializationMode(), "fmi2EnterInitializationMode"),
    ],
    ids=["setupExperiment", "enterInitializationMode"],
)
def test_initialization_calls_after_initialization(new_instance, call, function):
    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        call(inst.fmu)
    failed_with(e, function)
    message = last_error(inst)
    assert function in message and "StepComplete" in message, message
    assert inst.do_step(0.0, 1.0) == FMI2_OK


def test_set_output_after_initialization(new_instance):
    inst = nedc(new_instance)
    inst.run(0.0, 20, 1.0, [])
    v = inst.get("v")
    with pytest.raises(FMICallException) as e:
        inst.set("v", 99.0)
    failed_with(e, "fmi2SetReal")
    message = last_error(inst)
    assert "fmi2SetReal" in message and "`v`" in message and "StepComplete" in message, message
    assert inst.get("v") == v
    assert inst.do_step(20.0, 1.0) == FMI2_OK


def test_set_fixed_parameter_after_initialization(new_instance, cycle_kind):
    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        inst.set("cycle", "WLTC_3b")
    failed_with(e, "fmi2SetInteger")
    message = last_error(inst)
    assert "fmi2SetInteger" in message and "`cycle`" in message and "StepComplete" in message, message
    assert inst.get("cycle") == cycle_kind["NEDC"]
    rows = inst.run(0.0, int(NEDC_T_END), 1.0, ["distance"])
    assert rows[-1][0] == pytest.approx(NEDC_M, abs=0.01)  # still the NEDC
    assert inst.get("t_end") == NEDC_T_END


@pytest.mark.parametrize("h", [0.0, -1.0, float("nan")])
def test_do_step_with_bad_step_size(new_instance, h):
    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        inst.do_step(0.0, h)
    failed_with(e, "fmi2DoStep")
    message = last_error(inst)
    assert "fmi2DoStep" in message and "communicationStepSize" in message, message
    assert inst.do_step(0.0, 1.0) == FMI2_OK
    assert inst.fmu.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME) == 1.0


def test_do_step_at_wrong_time(new_instance):
    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        inst.do_step(5.0, 1.0)
    failed_with(e, "fmi2DoStep")
    assert "currentCommunicationPoint" in last_error(inst)
    assert inst.do_step(0.0, 1.0) == FMI2_OK


def test_step_past_stop_time_is_refused(new_instance):
    inst = new_instance()
    inst.initialize({"cycle": "NEDC"}, stop_time=100.0)
    assert {inst.do_step(float(k), 1.0) for k in range(100)} == {FMI2_OK}
    with pytest.raises(FMICallException) as e:
        inst.do_step(100.0, 1.0)
    failed_with(e, "fmi2DoStep")
    message = last_error(inst)
    assert "fmi2DoStep" in message and "stopTime" in message, message
    assert inst.fmu.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME) == 100.0
    assert inst.get("t_end") == NEDC_T_END


def test_calls_after_terminate(new_instance):
    inst = nedc(new_instance)
    inst.run(0.0, 10, 1.0, [])
    inst.fmu.terminate()
    assert inst.get("t_end") == NEDC_T_END  # values can still be read
    with pytest.raises(FMICallException) as e:
        inst.do_step(10.0, 1.0)
    failed_with(e, "fmi2DoStep")
    message = last_error(inst)
    assert "fmi2DoStep" in message and "Terminated" in message, message


UNSUPPORTED = [
    ("fmi2GetDirectionalDerivative", lambda f, vr: f.getDirectionalDerivative([vr["v"]], [vr["distance"]], [1.0])),
    ("fmi2SetRealInputDerivatives", lambda f, vr: f.setRealInputDerivatives([vr["v"]], [1], [0.0])),
    ("fmi2GetRealOutputDerivatives", lambda f, vr: f.getRealOutputDerivatives([vr["v"]], [1])),
    ("fmi2CancelStep", lambda f, vr: f.cancelStep()),
]


@pytest.mark.parametrize("function,call", UNSUPPORTED, ids=[u[0] for u in UNSUPPORTED])
def test_unsupported_functions(new_instance, function, call):
    inst = nedc(new_instance)
    vr = {name: inst.vr(name) for name in OUTPUTS}
    with pytest.raises(FMICallException) as e:
        call(inst.fmu, vr)
    failed_with(e, function)
    message = last_error(inst)
    assert function in message, message
    if function != "fmi2CancelStep":  # cancelStep is only legal while a step is in progress
        assert "not supported" in message, message
    assert inst.do_step(0.0, 1.0) == FMI2_OK


# ---------------------------------------------------------------------------
# Several instances
# ---------------------------------------------------------------------------


def test_two_instances_do_not_disturb_each_other(new_instance):
    # reference runs, one instance at a time
    ref = {}
    for cycle in ("NEDC", "WLTC_3b"):
        solo = new_instance(f"solo_{cycle}")
        solo.initialize({"cycle": cycle})
        ref[cycle] = solo.run(0.0, int(solo.get("t_end")), 1.0, OUTPUTS)
        solo.free()

    a = new_instance("nedc", logging_on=True)
    b = new_instance("wltc", logging_on=True)
    a.initialize({"cycle": "NEDC"})
    b.initialize({"cycle": "WLTC_3b"})
    rows_a, rows_b = [], []
    for k in range(len(ref["WLTC_3b"])):
        if k < len(ref["NEDC"]):
            a.do_step(float(k), 1.0)
            rows_a.append(a.get_many(OUTPUTS))
        b.do_step(float(k), 1.0)
        rows_b.append(b.get_many(OUTPUTS))

    assert rows_a == ref["NEDC"]
    assert rows_b == ref["WLTC_3b"]
    assert rows_a[-1][4] / 1000 == pytest.approx(11.01, abs=0.01)
    assert rows_b[-1][4] / 1000 == pytest.approx(23.27, abs=0.01)
    assert (a.get("t_end"), b.get("t_end")) == (1180.0, 1800.0)
    # each instance's messages came back with its own environment and name
    assert a.log and b.log
    assert {r.instance for r in a.log} == {"nedc"}
    assert {r.instance for r in b.log} == {"wltc"}


# ---------------------------------------------------------------------------
# User cycles from CSV files
# ---------------------------------------------------------------------------

BAD_CSV = {
    # name: (file content, 1-based line of the error, word in the message)
    "non_monotone_time": ("# test cycle\ntime_s,speed_mps\n0,0\n10,5\n10,6\n20,0\n", 5, "increasing"),
    "negative_speed": ("time_s,speed_mps\n0,0\n\n10,-1\n20,0\n", 4, "negative speed"),
    "nan": ("time_s,speed_mps\n0,0\n10,NaN\n20,0\n", 3, "finite"),
    "short_row": ("time_s,speed_mps,gear\n0,0,0\n10,5,1\n20,5\n30,0,0\n", 4, "short row"),
}


def load_csv_cycle(new_instance, path):
    inst = new_instance()
    inst.fmu.setupExperiment(startTime=0.0)
    inst.set("cycle", "file")
    inst.set("cycle_file", str(path))
    inst.fmu.enterInitializationMode()
    return inst


@pytest.mark.parametrize("kind", BAD_CSV)
def test_bad_csv_fails_initialization(new_instance, tmp_path, kind):
    content, line, word = BAD_CSV[kind]
    path = tmp_path / f"{kind}.csv"
    path.write_text(content)
    inst = load_csv_cycle(new_instance, path)
    with pytest.raises(FMICallException) as e:
        inst.fmu.exitInitializationMode()
    failed_with(e, "fmi2ExitInitializationMode")
    message = last_error(inst)
    assert f"{path}:{line}: " in message, message
    assert word in message, message


@pytest.mark.parametrize("file_name", ["no_such_cycle.csv", "100%% and %d %s.csv", "Zyklus ä.csv"],
                         ids=["plain", "percent", "non_ascii"])
def test_missing_csv_fails_initialization(new_instance, tmp_path, file_name):
    # '%' in the path must reach the log literally (the FMU formats with "%s")
    path = tmp_path / file_name
    inst = load_csv_cycle(new_instance, path)
    with pytest.raises(FMICallException) as e:
        inst.fmu.exitInitializationMode()
    failed_with(e, "fmi2ExitInitializationMode")
    message = last_error(inst)
    assert str(path) in message, message


def test_empty_cycle_file_fails_initialization(new_instance):
    inst = new_instance()
    inst.fmu.setupExperiment(startTime=0.0)
    inst.set("cycle", "file")
    inst.fmu.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        inst.fmu.exitInitializationMode()
    failed_with(e, "fmi2ExitInitializationMode")
    assert "cycle_file" in last_error(inst)


def test_a_cycle_value_in_the_gap_of_cycle_kind_fails_initialization(new_instance):
    # 7 is within the range of DriveCycle's CycleKind but names no item
    # (the plants' `external`): the model, not fmi2SetInteger, refuses it.
    inst = new_instance()
    inst.fmu.setupExperiment(startTime=0.0)
    inst.set("cycle", 7)
    inst.fmu.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        inst.fmu.exitInitializationMode()
    failed_with(e, "fmi2ExitInitializationMode")
    assert "cycle = 7 is not a CycleKind" in last_error(inst)


def trapezoid_distance(T, V, t):
    """Integral of the piecewise-linear speed (T, V) from T[0] to t."""
    grid = sorted({x for x in T if x < t} | {t})
    return float(np.trapezoid(np.interp(grid, T, V), grid))


def test_good_csv_with_absolute_path(drive_cycle_fmu, cycle_kind, tmp_path, stray_log):
    T = [0.0, 10.0, 20.0, 30.0, 35.0]
    V = [0.0, 10.0, 10.0, 4.0, 0.0]
    alpha = [0.01, 0.02, 0.0, -0.03, 0.0]
    gear = [1, 2, 3, 2, 0]
    path = tmp_path / "my_cycle.csv"
    path.write_text(
        "# a user cycle\ntime_s,speed_mps,slope_rad,gear\n"
        + "".join(f"{t},{v},{s},{g}\n" for t, v, s, g in zip(T, V, alpha, gear))
    )
    r = simulate(drive_cycle_fmu, 35.0, 0.5, {"cycle": cycle_kind["file"], "cycle_file": str(path)})
    total = trapezoid_distance(T, V, 35.0)
    assert total == 50 + 100 + 70 + 10
    assert np.all(r["t_end"] == 35.0)
    assert np.all(r["distance_total"] == pytest.approx(total, abs=1e-9))
    assert r[-1]["distance"] == pytest.approx(total, abs=1e-9)
    for row in r:
        t = row["time"]
        assert row["distance"] == pytest.approx(trapezoid_distance(T, V, t), abs=1e-9), t
        assert row["v"] == pytest.approx(np.interp(t, T, V), abs=1e-9), t
    k_of = lambda t: int(np.searchsorted(T, t, side="right")) - 1  # segment starting at or before t
    for t in (0.0, 5.0, 10.0, 12.5, 25.0, 32.0):
        row = row_at(r, t)
        k = k_of(t)
        assert row["a"] == pytest.approx((V[k + 1] - V[k]) / (T[k + 1] - T[k]), abs=1e-12), t
        assert row["alpha"] == alpha[k], t
        assert row["gear"] == gear[k], t
    assert [m for m in stray_log if m.status >= FMI2_WARNING] == []


# ---------------------------------------------------------------------------
# Instantiation and logging
# ---------------------------------------------------------------------------


def test_wrong_guid_is_refused(new_instance):
    wrong = "{00000000-1111-2222-3333-444444444444}"
    inst = new_instance(guid=wrong, instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        inst.instantiate()
    assert inst.fmu.component is None
    message = last_error(inst)
    assert "GUID" in message and wrong in message, message


def test_resources_in_a_folder_with_space_and_non_ascii_name(drive_cycle_fmu, drive_cycle_md, tmp_path):
    # fmpy passes fmuResourceLocation as a percent-encoded file URI
    unzipdir = tmp_path / "unpacked FMU ä"
    fmpy.extract(str(drive_cycle_fmu), str(unzipdir))
    inst = Instance(unzipdir, drive_cycle_md, "spaced")
    try:
        inst.instantiate()
        inst.initialize({"cycle": "NEDC"})
        rows = inst.run(0.0, int(NEDC_T_END), 1.0, ["distance"])
        assert rows[-1][0] == pytest.approx(NEDC_M, abs=0.01)
        assert inst.messages(status=FMI2_ERROR) == []
    finally:
        inst.free()


def test_no_call_logging_by_default(new_instance):
    inst = nedc(new_instance)
    inst.run(0.0, 5, 1.0, OUTPUTS)
    assert inst.messages(category="logCalls") == []
    assert [r for r in inst.log if r.status == FMI2_OK] == []


def test_call_logging_switched_on_and_off(new_instance):
    inst = nedc(new_instance)
    inst.fmu.setDebugLogging(True, ["logCalls"])
    inst.run(0.0, 3, 1.0, ["v"])
    calls = inst.messages(category="logCalls")
    assert sum("fmi2DoStep" in m for m in calls) == 3, inst.log_text()
    assert any("fmi2GetReal" in m for m in calls)
    assert all(r.instance == inst.name for r in inst.log)

    inst.fmu.setDebugLogging(False, [])
    n = len(inst.log)
    inst.run(3.0, 3, 1.0, ["v"])
    assert inst.log[n:] == []


def test_call_logging_from_instantiation(new_instance):
    inst = new_instance(logging_on=True)
    inst.initialize({"cycle": "NEDC"})
    calls = inst.messages(category="logCalls")
    for function in ("fmi2SetupExperiment", "fmi2SetInteger", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode"):
        assert any(function in m for m in calls), f"{function} not logged:\n{inst.log_text()}"


def test_unknown_log_category_is_an_error(new_instance):
    inst = nedc(new_instance)
    with pytest.raises(FMICallException) as e:
        inst.fmu.setDebugLogging(True, ["logNoSuchCategory"])
    failed_with(e, "fmi2SetDebugLogging")
    message = last_error(inst)
    assert "fmi2SetDebugLogging" in message and "logNoSuchCategory" in message, message
    # logging unchanged, instance usable
    assert inst.do_step(0.0, 1.0) == FMI2_OK
    assert inst.messages(category="logCalls") == []
