"""Tests of the plant FMUs (FMI 2.0 co-simulation) through fmpy:
``ConventionalPlant``, ``SeriesHevPlant``, ``ParallelHevPlant`` and
``PowerSplitHevPlant``.

A plant is driven step by step like a controller would drive it: at each
communication point the measurements are read, the baseline setpoints of
``powernet_fmu.baseline_setpoints`` (engine on, zero battery power, computed
from the plant's own outputs) are set, and the plant steps. The instances
are ``conftest.Instance`` objects, so every message the FMU logs is recorded
per instance (see ``conftest.py`` on fmpy's single logger proxy). The cycles
are named by their items of the plant's ``cycle``; a run over a cycle ends
at its end time as DriveCycle.fmu states it.
"""

from __future__ import annotations

import math
import re
import zipfile
from html.parser import HTMLParser
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import FMI2_ERROR, FMI2_OK, FMI2_WARNING, REPO, FMICallException, Instance, failed_with, last_error
from powernet_fmu import PLANTS, apply_setpoints, baseline_setpoints, drive_cycle, quiet_callbacks, run_plant

HEVS = ["SeriesHevPlant", "ParallelHevPlant", "PowerSplitHevPlant"]
#: plants that meet the whole NEDC demand with the baseline policy
MEETS_DEMAND = ["ConventionalPlant", "SeriesHevPlant", "ParallelHevPlant"]
#: plants with a manual gearbox
GEARED = ["ConventionalPlant", "ParallelHevPlant"]

NEDC_M = 11013.19
H_F = 44_500.0  # J/g
MEASUREMENTS = ["v", "a", "alpha", "P_d", "w_d", "gear", "P_L", "SOE", "distance"]


# ---------------------------------------------------------------------------
# Driver
# ---------------------------------------------------------------------------


class PlantInstance(Instance):
    """A plant FMU instance with a recorded log and the status of each step."""

    def __init__(self, unzipdir, md, name):
        super().__init__(unzipdir, md, name)
        self.statuses: list[int] = []

    def real_outputs(self) -> dict[str, float]:
        return {n: self.get(n) for n, v in self.variables.items() if v.causality == "output" and v.type == "Real"}

    def do_step(self, t: float, h: float) -> int:
        status = super().do_step(t, h)
        self.statuses.append(status)
        return status


def grid(t_end: float, h: float):
    """(t, dt) of the steps from 0 to t_end: steps of h, the last one shortened
    so that the run ends at t_end exactly."""
    n = int(math.floor(t_end / h + 1e-9))
    steps = [(k * h, h) for k in range(n)]
    rest = t_end - n * h
    if rest > 1e-9 * h:
        steps.append((n * h, rest))
    return steps


def run_policy(p: PlantInstance, t_end: float, h: float, policy=baseline_setpoints, record=()):
    """Drives `p` from 0 to `t_end`; returns the steps' (t, dt) and the values of
    `record` after each step."""
    state: dict = {}
    steps = grid(t_end, h)
    rows = []
    for t, dt in steps:
        apply_setpoints(p, policy(p, state))
        p.do_step(t, dt)
        rows.append(p.get_many(record))
    return steps, rows


def integral(steps, values):
    """sum of value * dt over the steps."""
    return math.fsum(x * dt for (_, dt), x in zip(steps, values))


def rel_close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b))


# ---------------------------------------------------------------------------
# Fixtures
# ---------------------------------------------------------------------------


def plant_path(fmu_dir, ident) -> Path:
    path = Path(fmu_dir) / f"{ident}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build the FMUs first with `cargo fmu` in {REPO}", pytrace=False)
    return path


def t_end(fmu_dir, cycle: str) -> float:
    """The end time [s] of the built-in `cycle`."""
    return drive_cycle(Path(fmu_dir) / "DriveCycle.fmu", cycle).t_end


@pytest.fixture(scope="module")
def unpacked(fmu_dir, tmp_path_factory):
    """ident -> (unzip dir, model description), each plant unpacked once."""
    cache = {}

    def get(ident):
        if ident not in cache:
            path = plant_path(fmu_dir, ident)
            d = tmp_path_factory.mktemp(f"{ident}.fmu")
            fmpy.extract(str(path), str(d))
            cache[ident] = (d, read_model_description(str(path)))
        return cache[ident]

    return get


@pytest.fixture
def new_plant(unpacked):
    """Factory of plant instances with recorded logs, freed at teardown.

    ``new_plant(ident, start_values=None, name=None, logging_on=False, initialize=True)``
    """
    made: list[PlantInstance] = []

    def make(ident, start_values=None, name=None, logging_on=False, initialize=True):
        d, md = unpacked(ident)
        inst = PlantInstance(d, md, name or f"{ident}{len(made) + 1}")
        made.append(inst)
        inst.instantiate(logging_on=logging_on)
        if initialize:
            inst.initialize(start_values)
        return inst

    yield make
    for inst in reversed(made):
        inst.free()


def baseline(new_plant, fmu_dir, ident, cycle="NEDC", h=1.0, record=(), start_values=None):
    p = new_plant(ident, {"cycle": cycle, **(start_values or {})})
    steps, rows = run_policy(p, t_end(fmu_dir, cycle), h, record=record)
    return p, steps, rows


def no_errors(p: PlantInstance):
    errors = p.messages(status=FMI2_ERROR)
    assert errors == [], p.log_text()
    assert set(p.statuses) <= {FMI2_OK, FMI2_WARNING}, p.statuses


# ---------------------------------------------------------------------------
# 1. Packaging
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ident", PLANTS)
def test_validate_fmu_finds_no_problems(fmu_dir, ident):
    assert validate_fmu(str(plant_path(fmu_dir, ident))) == []


# ---------------------------------------------------------------------------
# 2. NEDC baseline at h = 1 s
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ident", PLANTS)
def test_nedc_baseline(new_plant, fmu_dir, ident):
    p, steps, rows = baseline(new_plant, fmu_dir, ident, record=["fuel_rate", "P_unmet", "SOE"])
    no_errors(p)
    fuel_rate, p_unmet, soe = zip(*rows)
    r = {n: p.get(n) for n in ["m_fuel", "SOE", "distance", "ledger.residual", "ledger.E_unmet", "ledger.E_fuel"]}
    assert len(steps) == 1180

    # meets its demand (PowerSplit: records what it cannot meet)
    e_unmet = integral(steps, p_unmet)
    if ident in MEETS_DEMAND:
        assert r["ledger.E_unmet"] < 1.0, r
        assert max(p_unmet) < 1e-6
        assert abs(r["SOE"] - 0.75) <= 1e-4, r
        assert all(abs(s - 0.75) <= 1e-4 for s in soe)
    else:
        assert r["ledger.E_unmet"] > 0.0, r
        assert max(p_unmet) > 0.0
    # the output P_unmet and the ledger agree
    assert abs(r["ledger.E_unmet"] - e_unmet) <= 1e-6 * max(r["ledger.E_unmet"], 1.0), (r["ledger.E_unmet"], e_unmet)

    assert r["ledger.residual"] < 1e-9, r
    assert r["distance"] == pytest.approx(NEDC_M, abs=0.01)
    assert r["m_fuel"] > 0.0
    # fuel: the integral of the fuel_rate output, and its chemical energy in the ledger
    assert rel_close(r["m_fuel"], integral(steps, fuel_rate), 1e-9), (r["m_fuel"], integral(steps, fuel_rate))
    assert r["ledger.E_fuel"] == pytest.approx(H_F * r["m_fuel"], rel=1e-12)
    assert all(f >= 0.0 for f in fuel_rate)

    # run_plant gives the same run
    ex = run_plant(plant_path(fmu_dir, ident), "NEDC", 1.0, callbacks=quiet_callbacks())
    assert ex["m_fuel"] == pytest.approx(r["m_fuel"], rel=1e-12)
    assert ex["ledger.E_unmet"] == pytest.approx(r["ledger.E_unmet"], rel=1e-12, abs=1e-9)


# ---------------------------------------------------------------------------
# 3. Convergence in the communication step
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ident", PLANTS)
def test_nedc_baseline_converges_in_the_step_size(new_plant, fmu_dir, ident):
    names = ["m_fuel", "ledger.residual", "ledger.E_unmet", "distance", "SOE"]
    results = {}
    for h in (1.0, 0.1, 0.37):
        p, steps, _ = baseline(new_plant, fmu_dir, ident, h=h)
        no_errors(p)
        assert steps[-1][0] + steps[-1][1] == pytest.approx(1180.0, abs=1e-9)
        results[h] = dict(zip(names, p.get_many(names)))
    for h, r in results.items():
        assert r["ledger.residual"] < 1e-9, (h, r)
        assert r["distance"] == pytest.approx(NEDC_M, abs=0.01), (h, r)
        if ident in MEETS_DEMAND:
            assert r["ledger.E_unmet"] < 1.0, (h, r)
    coarse = results[1.0]["m_fuel"]
    for h in (0.1, 0.37):
        assert results[h]["m_fuel"] == pytest.approx(coarse, rel=0.01), (h, results[h]["m_fuel"], coarse)


# ---------------------------------------------------------------------------
# 4. The ledger closes on every built-in cycle
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("cycle", ["NEDC", "WLTC_3b", "FTP_75"])
@pytest.mark.parametrize("ident", PLANTS)
def test_ledger_closes_on_cycle(new_plant, new_instance, fmu_dir, ident, cycle):
    p, steps, rows = baseline(new_plant, fmu_dir, ident, cycle=cycle, record=["gear"])
    no_errors(p)
    r = dict(zip(["ledger.residual", "ledger.E_unmet", "distance", "m_fuel"],
                 p.get_many(["ledger.residual", "ledger.E_unmet", "distance", "m_fuel"])))
    assert r["ledger.residual"] < 1e-9, r
    assert r["m_fuel"] > 0.0
    # the plant drives the cycle the DriveCycle FMU describes
    dc = new_instance()
    dc.initialize({"cycle": cycle})
    assert r["distance"] == pytest.approx(dc.get("distance_total"), abs=0.01)
    if ident in GEARED:
        # gears are the plant's own choice on WLTC and FTP: it still meets the demand
        assert r["ledger.E_unmet"] < 1.0, r
        gears = {g for (g,) in rows}
        assert len(gears - {0}) >= 3, gears
        assert max(gears) == 5, gears


# ---------------------------------------------------------------------------
# 5. External mode fed by DriveCycle.fmu equals the built-in cycle
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ident", ["ParallelHevPlant", "SeriesHevPlant"])
def test_external_mode_equals_builtin_cycle(new_plant, new_instance, fmu_dir, ident):
    names = ["m_fuel", "distance", "SOE", "ledger.E_unmet", "ledger.residual"]
    seen = ["gear", "P_d", "w_d", "v", "a"]  # what the controller reads before each step

    def drive(p, feed=None):
        state: dict = {}
        measured = []
        for t, dt in grid(t_end(fmu_dir, "NEDC"), 1.0):
            if feed is not None:
                feed(t, dt)
            measured.append(p.get_many(seen))
            apply_setpoints(p, baseline_setpoints(p, state))
            p.do_step(t, dt)
            if feed is not None:
                dc.do_step(t, dt)
        no_errors(p)
        return measured, dict(zip(names, p.get_many(names)))

    builtin = new_plant(ident, {"cycle": "NEDC"}, name="builtin")
    b_measured, b = drive(builtin)

    dc = new_instance("nedc_source")
    dc.initialize({"cycle": "NEDC"})
    ext = new_plant(ident, {"cycle": "external"}, name="external")

    def feed(t, dt):
        v, a, alpha, gear = dc.get_many(["v", "a", "alpha", "gear"])
        ext.set("v_ext", v)
        ext.set("a_ext", a)
        ext.set("alpha_ext", alpha)
        ext.set("gear_ext", gear)

    e_measured, e = drive(ext, feed)

    assert rel_close(e["m_fuel"], b["m_fuel"], 1e-9), (e, b)
    assert rel_close(e["distance"], b["distance"], 1e-9), (e, b)
    assert e["SOE"] == pytest.approx(b["SOE"], rel=1e-9)
    assert e["ledger.E_unmet"] == pytest.approx(b["ledger.E_unmet"], rel=1e-9, abs=1e-9)
    assert e["ledger.residual"] < 1e-9
    # the controller sees the same measurements in both modes
    assert [m[0] for m in e_measured] == [m[0] for m in b_measured]
    for k, (x, y) in enumerate(zip(e_measured, b_measured)):
        assert x[1:] == pytest.approx(y[1:], rel=1e-9, abs=1e-9), (k, dict(zip(seen, x)), dict(zip(seen, y)))


# ---------------------------------------------------------------------------
# 6. Measurements depend on time only, not on setpoints
# ---------------------------------------------------------------------------

WILD = [
    (False, 1e9, -1e9, 1e6),
    (True, -1e9, 1e9, -1e6),
    (True, float("nan"), float("nan"), float("nan")),
    (False, float("inf"), float("-inf"), float("inf")),
]


@pytest.mark.parametrize("ident", PLANTS)
def test_measurements_do_not_depend_on_setpoints(new_plant, fmu_dir, ident):
    p = new_plant(ident, {"cycle": "NEDC"})
    state: dict = {}
    checked = 0
    for t, dt in grid(t_end(fmu_dir, "NEDC"), 1.0):
        if t in (0.0, 15.0, 23.0, 50.0, 200.0, 800.0, 1100.0):
            before = p.get_many(MEASUREMENTS)
            for on, p1, p2, pl in WILD:
                apply_setpoints(p, (on, p1, p2))
                p.set("P_L_set", pl)
                after = p.get_many(MEASUREMENTS)
                assert after == before, (t, dict(zip(MEASUREMENTS, before)), dict(zip(MEASUREMENTS, after)))
            checked += 1
        apply_setpoints(p, baseline_setpoints(p, state))
        p.do_step(t, dt)
    assert checked == 7
    no_errors(p)


# ---------------------------------------------------------------------------
# 7. Bad setpoints: clamped, counted, logged sparingly
# ---------------------------------------------------------------------------

BAD = [
    (True, float("nan"), float("nan")),
    (True, float("inf"), float("-inf")),
    (False, float("-inf"), float("inf")),
    (True, 1e9, -1e9),
    (True, -1e9, 1e9),
]


@pytest.mark.parametrize("ident", PLANTS)
def test_bad_setpoints_are_clamped(new_plant, fmu_dir, ident):
    soe_min, soe_max = 0.4, 0.8
    p = new_plant(ident, {"cycle": "NEDC", "SOE_min": soe_min, "SOE_max": soe_max})

    def bad(p, state):
        k = state["k"] = state.get("k", -1) + 1
        return BAD[k % len(BAD)]

    names = ["clamp_count", "SOE", "ledger.residual"]
    steps, rows = run_policy(p, t_end(fmu_dir, "NEDC"), 1.0, policy=bad, record=names)
    no_errors(p)
    counts, soe, residual = zip(*rows)

    outputs = p.real_outputs()
    not_finite = {n: x for n, x in outputs.items() if not math.isfinite(x)}
    assert not_finite == {}
    assert counts[0] > 0
    assert all(b >= a for a, b in zip(counts, counts[1:])), "clamp_count decreased"
    # every step has a non-finite or out-of-range setpoint: each one is counted
    assert all(b > a for a, b in zip(counts, counts[1:])), "a step with a bad setpoint was not counted"
    assert max(residual) < 1e-9
    assert all(soe_min <= s <= soe_max for s in soe), (min(soe), max(soe))

    warnings = [r for r in p.log if r.status == FMI2_WARNING]
    assert any("clamp" in r.message for r in warnings), p.log_text()
    assert len(warnings) < 40, f"{len(warnings)} warnings in {len(steps)} steps:\n{p.log_text()}"


# ---------------------------------------------------------------------------
# 8. Empty battery, engine off
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ident", HEVS)
def test_empty_battery_with_engine_off(new_plant, fmu_dir, ident):
    p = new_plant(ident, {"cycle": "NEDC", "SOE_0": 0.0})
    names = ["P_unmet", "SOE", "E_s", "fuel_rate", "engine_running"]
    steps, rows = run_policy(p, t_end(fmu_dir, "NEDC"), 1.0, policy=lambda p, s: (False, 0.0, 0.0), record=names)
    no_errors(p)
    p_unmet, soe, e_s, fuel_rate, running = zip(*rows)
    r = dict(zip(["ledger.E_unmet", "ledger.residual", "m_fuel"], p.get_many(["ledger.E_unmet", "ledger.residual", "m_fuel"])))
    assert r["ledger.E_unmet"] > 1e5, r
    assert max(p_unmet) > 0.0
    assert r["ledger.E_unmet"] == pytest.approx(integral(steps, p_unmet), rel=1e-6)
    assert min(soe) >= 0.0 and min(e_s) >= 0.0, (min(soe), min(e_s))
    assert r["m_fuel"] == 0.0
    assert max(fuel_rate) == 0.0
    assert not any(running)
    assert r["ledger.residual"] < 1e-9, r
    assert any("not met" in m for m in p.messages(status=FMI2_WARNING)), p.log_text()


# ---------------------------------------------------------------------------
# 9. Parameters that make no physical sense
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("ident", PLANTS)
@pytest.mark.parametrize("name,value", [("m", -1.0), ("eta_plus", 1.5)])
def test_out_of_range_parameter_is_refused_by_set_real(new_plant, ident, name, value):
    p = new_plant(ident, initialize=False)
    p.fmu.setupExperiment(startTime=0.0)
    default = float(p.variables[name].start)
    with pytest.raises(FMICallException) as excinfo:
        p.set(name, value)
    failed_with(excinfo, "fmi2SetReal")
    message = last_error(p)
    assert re.search(rf"`{re.escape(name)}`|\b{re.escape(name)}\b\s*[=(:]", message), message
    # the refused value was not taken: the instance initializes with the default
    p.fmu.enterInitializationMode()
    assert p.get(name) == default


@pytest.mark.parametrize("ident", PLANTS)
@pytest.mark.parametrize(
    "start_values,pattern",
    [
        ({"SOE_min": 0.9, "SOE_max": 0.1}, r"soe"),
        ({"P_L_min": 1000.0, "P_L_base": 645.0}, r"load|p_l"),
        # only the base load is out of the flexible range
        ({"P_L_min": 1000.0, "P_L_max": 2000.0, "P_L_base": 645.0}, r"load|p_l"),
    ],
    ids=["SOE_limits", "loads", "base_load_only"],
)
def test_inconsistent_parameters_fail_initialization(new_plant, ident, start_values, pattern):
    p = new_plant(ident, initialize=False)
    with pytest.raises(FMICallException) as excinfo:
        p.initialize({"cycle": "NEDC", **start_values})
    failed_with(excinfo, "fmi2ExitInitializationMode")
    message = last_error(p)
    assert re.search(pattern, message, re.IGNORECASE), message


# ---------------------------------------------------------------------------
# 10. FMU state round trip
# ---------------------------------------------------------------------------


def test_fmu_state_round_trip(new_plant):
    ident = "SeriesHevPlant"
    first = new_plant(ident, {"cycle": "NEDC"}, name="first")
    names = sorted(n for n, v in first.variables.items() if v.causality == "output")
    state: dict = {}
    for t, dt in grid(600.0, 1.0):
        apply_setpoints(first, baseline_setpoints(first, state))
        first.do_step(t, dt)
    at_600 = first.get_many(names)
    fmu_state = first.fmu.getFMUstate()
    serialized = first.fmu.serializeFMUstate(fmu_state)
    first.fmu.freeFMUstate(fmu_state)

    def continue_run(p):
        state: dict = {}
        rows = []
        for k in range(580):
            apply_setpoints(p, baseline_setpoints(p, state))
            p.do_step(600.0 + k, 1.0)
            rows.append(p.get_many(names))
        return rows

    original = continue_run(first)
    second = new_plant(ident, {"cycle": "NEDC"}, name="second")
    restored_state = second.fmu.deSerializeFMUstate(serialized)
    second.fmu.setFMUstate(restored_state)
    second.fmu.freeFMUstate(restored_state)
    assert second.get_many(names) == at_600
    restored = continue_run(second)
    assert len(restored) == len(original) == 580
    i_fuel, i_soe = names.index("m_fuel"), names.index("SOE")
    assert [r[i_fuel] for r in restored] == [r[i_fuel] for r in original]
    assert [r[i_soe] for r in restored] == [r[i_soe] for r in original]
    for k, (a, b) in enumerate(zip(original, restored)):
        assert a == b, (600 + k, {n: (x, y) for n, x, y in zip(names, a, b) if x != y})
    assert original[-1][names.index("distance")] == pytest.approx(NEDC_M, abs=0.01)
    no_errors(first)
    no_errors(second)


# ---------------------------------------------------------------------------
# 11. Documentation
# ---------------------------------------------------------------------------


class _Tables(HTMLParser):
    """The rows of the tables of an HTML page, by the heading before each table."""

    def __init__(self):
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self._heading = None
        self._in_heading = False
        self._rows = None
        self._cell = None

    def handle_starttag(self, tag, attrs):
        if tag in ("h1", "h2", "h3"):
            self._in_heading = True
            self._heading = ""
        elif tag == "table":
            self._rows = self.tables.setdefault(self._heading or "", [])
        elif tag == "tr" and self._rows is not None:
            self._rows.append([])
        elif tag in ("td", "th") and self._rows is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag in ("h1", "h2", "h3"):
            self._in_heading = False
            self._heading = self._heading.strip()
        elif tag == "table":
            self._rows = None
        elif tag in ("td", "th") and self._cell is not None:
            self._rows[-1].append(self._cell.strip())
            self._cell = None

    def handle_data(self, data):
        if self._in_heading:
            self._heading += data
        if self._cell is not None:
            self._cell += data


def default_shown(var, cell: str) -> bool:
    start = var.start
    if var.type == "Real":
        try:
            return float(cell) == float(start)
        except ValueError:
            return False
    if var.type in ("Integer", "Enumeration"):
        if re.search(rf"(?<![\d.]){re.escape(str(start))}(?![\d.])", cell):
            return True
        items = {str(i.value): i.name for i in var.declaredType.items} if var.declaredType else {}
        return items.get(str(start), "\0") in cell
    if var.type == "Boolean":
        return cell.lower() == str(start).lower()
    return cell.strip('"') == (start or "")


@pytest.mark.parametrize("ident", PLANTS)
def test_documentation_lists_parameters_with_defaults(fmu_dir, ident):
    path = plant_path(fmu_dir, ident)
    with zipfile.ZipFile(path) as zf:
        assert "documentation/index.html" in zf.namelist()
        page = zf.read("documentation/index.html").decode("utf-8")
    md = read_model_description(str(path))
    parameters = [v for v in md.modelVariables if v.causality == "parameter"]
    assert len(parameters) > 20
    parser = _Tables()
    parser.feed(page)
    assert "Parameters" in parser.tables, list(parser.tables)
    rows = parser.tables["Parameters"]
    header = rows[0]
    assert "name" in header and "start" in header, header
    i_name, i_start = header.index("name"), header.index("start")
    shown = {r[i_name]: r[i_start] for r in rows[1:] if len(r) > max(i_name, i_start)}
    missing = [v.name for v in parameters if v.name not in shown]
    assert missing == [], f"{ident}: parameters missing from the documentation: {missing}"
    wrong = {v.name: (v.start, shown[v.name]) for v in parameters if not default_shown(v, shown[v.name])}
    assert wrong == {}, f"{ident}: (model description start, documented) differ: {wrong}"
