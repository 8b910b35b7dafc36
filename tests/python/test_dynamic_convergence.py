"""Convergence in the communication step (issue 18): the four dynamic
(forward) plant FMUs, alone under fixed setpoints and in the closed loop
with their unchanged controller FMU, through the Rust master (fmu-master)
on the first ECE cycle of the NEDC (195 s) at communication steps of 1,
0.5, 0.1 and 0.01 s (docs/dynamic.md, "Convergence in the communication
step", has the measured numbers).

* Fixed setpoints (the controller's strategy ``schedule`` replaying a
  setpoint CSV that starts and stops the HEVs' engines at fixed times, so
  that every step length gets the same setpoints): the plant itself
  converges. The conventional, series and parallel plants to 2e-4 of the
  0.01 s run's fuel at every step (the series and parallel plants to the
  last digit); the series/parallel plant to first order in the step
  (1.9 % at 1 s, 0.13 % at 0.1 s): it places the engine's operating point
  on the step's demand at the step's start, the quasi-static plant's
  rule, so a shorter step follows the demand more closely.
* The closed loop (``baseline`` and ``ecms_pi``): the speed stays inside
  the regulation's band and the ledger closes at every step, and the
  controller deciding every 0.1 s burns within 1 % of what it burns
  deciding every 0.01 s, ending within 0.005 of its SOE. The S/P-HEV's
  ECMS + PI does so with a start charge (``start_penalty = 0.3`` g,
  docs/dynamic.md); without one it starts the engine on every small cost
  difference, more often the more often it decides (19, 66 and 142
  starts at 1, 0.1 and 0.01 s on this piece): a strict expected failure.
* The driver's demand ``P_d`` (the reference's acceleration, a speed gap
  closed over ``T_GAP``) stays bounded as the step shrinks.

Run as a script (``.venv/bin/python tests/python/test_dynamic_convergence.py``)
it prints the table of docs/dynamic.md.
"""

from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples"))
from powernet_fmu import FMU_DIR, release_binary  # noqa: E402

#: The communication steps [s], the finest (the reference) last.
STEPS = (1.0, 0.5, 0.1, 0.01)
#: The piece of the NEDC run: its first ECE cycle [s].
T_STOP = 195.0
CLASSES = ("Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev")
#: The controllers' StrategyKind values.
#: The controller's strategy, and more of its parameters, per case.
STRATEGY = {"baseline": (1, {}), "ecms_pi": (3, {}), "ecms_pi_start": (3, {"start_penalty": 0.3}),
            "schedule": (4, {})}
RECORD = ("plant.m_fuel", "plant.SOE", "plant.ledger.residual", "plant.v", "plant.v_ref", "plant.P_d",
          "plant.clamp_count", "controller.bad_input_count")

#: Per class, the setpoints of the fixed schedule with the engine off and
#: on, `(P_em1, P_em2)` [W]: the conventional alternator at 500 W (its
#: engine always runs); the series set at 8 kW, MG2 recovering up to
#: 50 kW; the parallel ISG charging at 2 kW, with the engine off recovering
#: up to its 6.25 kW; the S/P-HEV's MG1 at 1 kW and MG2 at 3 kW (the
#: operating point), with the engine off MG2 recovering up to 18.75 kW.
SETPOINTS = {
    "Conventional": ((500.0, 0.0), (500.0, 0.0)),
    "SeriesHev": ((0.0, 50e3), (8e3, 50e3)),
    "ParallelHev": ((6250.0, 0.0), (2e3, 0.0)),
    "PowerSplitHev": ((0.0, 18750.0), (1e3, 3e3)),
}
#: When the HEVs' engines start and stop [s]: on 2 s before each of the
#: ECE's accelerations (at 11, 49 and 117 s, and the cruise from 163 s),
#: off at its decelerations (from 23, 85, 155 and 176 s), so that
#: everywhere else the machines alone can follow the cycle (the
#: conventional engine always runs).
STARTS = (9.0, 47.0, 115.0, 161.0)
STOPS = (23.0, 85.0, 155.0, 176.0)

# The plant alone (measured: the conventional plant's fuel 2e-4 off the
# 0.01 s run's at 1 s, 5e-5 at 0.1 s, its end SOE 2e-5; the series and
# parallel plants' the same to the last digit; the S/P-HEV's 1.9 % and
# 0.8 % of SOE at 1 s, 0.13 % at 0.1 s): the fuel and end SOE within
# these at every step, the gap at 0.1 s at most half the one at 1 s where
# that stands above 1e-4 of the fuel.
PLANT_FUEL_TOL = {"PowerSplitHev": 0.03}
PLANT_SOE_TOL = {"PowerSplitHev": 0.012}
PLANT_DEFAULT_TOL = (1e-3, 1e-4)
# The closed loop: the controller's decisions on a 0.1 s grid within 1 %
# of the 0.01 s run's fuel and 0.005 of its SOE (measured: 0.0-0.6 %,
# table in the docs). Its on/off decisions are discrete, so the gaps need
# not shrink step by step.
LOOP_FUEL_TOL = 0.01
LOOP_SOE_TOL = 0.005

NO_START_CHARGE = (
    "ECMS + PI with no start charge starts the S/P-HEV's engine on every small cost difference, the "
    "more often the more often it decides (19, 66, 142 starts at 1, 0.1, 0.01 s on this piece), and a "
    "start on the forward plant takes MG1 a few tenths of a second: 45.98 g at 1 s, 44.88 g at 0.1 s, "
    "43.33 g at 0.01 s")


class Run(NamedTuple):
    """What one run of a system gave at its end, and along it."""

    fuel: float  # [g]
    soe: float  # [-]
    residual: float  # the largest |ledger.residual| along the run [-]
    beyond_band: float  # the largest excursion beyond the band [m/s]
    p_d_max: float  # the largest |P_d| [W]
    clamps: int  # the plant's clamped steps
    bad_inputs: int  # the controller's unusable inputs


def schedule_csv(vehicle: str) -> str:
    """The fixed setpoints of `vehicle` as the controllers' schedule CSV.
    Rows start 0.1 ms before their switch, so that a communication point
    that rounding puts just below it takes the new row as the exact ones
    do."""
    off, on = SETPOINTS[vehicle]
    switches = [(0.0, False), *((t, True) for t in STARTS), *((t, False) for t in STOPS)]
    lines = ["time_s,engine_on,P_em1,P_em2"]
    for t, running in sorted(switches):
        running |= vehicle == "Conventional"
        p1, p2 = on if running else off
        lines.append(f"{max(t - 1e-4, 0.0)},{int(running)},{p1},{p2}")
    return "\n".join(lines) + "\n"


def system(fmu_dir: Path, vehicle: str, strategy: str, folder: Path) -> Path:
    """`<vehicle>Dynamic.ssp` with the controller's `strategy` (and for
    ``schedule`` its CSV), written to `folder`."""
    src = Path(fmu_dir) / f"{vehicle}Dynamic.ssp"
    assert src.is_file(), f"{src} does not exist: build the FMUs with `cargo fmu`"
    kind, extra = STRATEGY[strategy]
    par = f'<ssv:Parameter name="strategy"><ssv:Integer value="{kind}"/></ssv:Parameter>'
    par += "".join(f'<ssv:Parameter name="{n}"><ssv:Real value="{v}"/></ssv:Parameter>' for n, v in extra.items())
    if strategy == "schedule":
        csv = folder / f"{vehicle}.csv"
        csv.write_text(schedule_csv(vehicle))
        par += f'<ssv:Parameter name="schedule_file"><ssv:String value="{csv}"/></ssv:Parameter>'
    dst = folder / f"{vehicle}_{strategy}.ssp"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if info.filename == "SystemStructure.ssd":
                ssd, n = re.subn(r'<ssv:Parameter name="strategy"><ssv:Integer value="\d+"/></ssv:Parameter>',
                                 par, data.decode())
                assert n == 1, "the SSP sets no controller strategy"
                data = ssd.encode()
            zout.writestr(info, data)
    return dst


def beyond_band(h: float, v: np.ndarray, v_ref: np.ndarray) -> float:
    """The largest excursion of `v` beyond the regulation's band (±2 km/h
    around any reference speed within ±1 s) [m/s], on samples `h` [s]
    apart (1/h whole) of a reference piecewise linear between whole
    seconds."""
    n = round(1 / h)
    pad = np.pad(v_ref, n, mode="edge")
    window = np.lib.stride_tricks.sliding_window_view(pad, 2 * n + 1)
    return float(max(np.max(window.min(axis=1) - 2 / 3.6 - v), np.max(v - window.max(axis=1) - 2 / 3.6)))


def run(ssp: Path, h: float) -> Run:
    """The system `ssp` through the Rust master at step `h` [s] to T_STOP."""
    out = ssp.with_suffix(f".{h}.csv")
    subprocess.run([str(release_binary("fmu-master")), "run", str(ssp), "--step", str(h), "--stop", str(T_STOP),
                    "--record", ",".join(RECORD), "--out", str(out)], check=True, capture_output=True, text=True)
    with open(out) as f:
        header = f.readline().strip().split(",")
    x = np.loadtxt(out, delimiter=",", skiprows=1)
    col = {name: x[:, header.index(name)] for name in RECORD}
    assert x[-1, 0] == pytest.approx(T_STOP), "the run ended early"
    return Run(fuel=float(col["plant.m_fuel"][-1]), soe=float(col["plant.SOE"][-1]),
               residual=float(np.max(np.abs(col["plant.ledger.residual"]))),
               beyond_band=beyond_band(h, col["plant.v"], col["plant.v_ref"]),
               p_d_max=float(np.max(np.abs(col["plant.P_d"]))), clamps=int(col["plant.clamp_count"][-1]),
               bad_inputs=int(col["controller.bad_input_count"][-1]))


def runs_of(fmu_dir: Path, vehicle: str, strategy: str, folder: Path) -> dict[float, Run]:
    """The system's run at every step of STEPS."""
    ssp = system(fmu_dir, vehicle, strategy, folder)
    return {h: run(ssp, h) for h in STEPS}


@pytest.fixture(scope="module")
def runs(fmu_dir, tmp_path_factory):
    """`runs(vehicle, strategy)`: the runs at every step, made once."""
    folder = tmp_path_factory.mktemp("convergence")
    made: dict[tuple[str, str], dict[float, Run]] = {}

    def get(vehicle: str, strategy: str) -> dict[float, Run]:
        if (vehicle, strategy) not in made:
            made[vehicle, strategy] = runs_of(fmu_dir, vehicle, strategy, folder)
        return made[vehicle, strategy]

    return get


def gaps(r: dict[float, Run], what: str) -> dict[float, float]:
    """|x(h) − x(0.01 s)| of the runs' `what` at every coarser step."""
    ref = getattr(r[STEPS[-1]], what)
    return {h: abs(getattr(r[h], what) - ref) for h in STEPS[:-1]}


def in_band_and_ledger_closed(r: dict[float, Run]) -> None:
    for h, x in r.items():
        assert x.beyond_band <= 0.0, (h, x)
        assert x.residual < 1e-6, (h, x)


@pytest.mark.parametrize("vehicle", CLASSES)
def test_the_plant_converges_under_fixed_setpoints(runs, vehicle):
    r = runs(vehicle, "schedule")
    in_band_and_ledger_closed(r)
    ref = r[STEPS[-1]]
    fuel, soe = gaps(r, "fuel"), gaps(r, "soe")
    fuel_tol = PLANT_FUEL_TOL.get(vehicle, PLANT_DEFAULT_TOL[0])
    soe_tol = PLANT_SOE_TOL.get(vehicle, PLANT_DEFAULT_TOL[1])
    assert all(fuel[h] <= fuel_tol * ref.fuel for h in fuel), (fuel, ref)
    assert all(soe[h] <= soe_tol for h in soe), (soe, ref)
    # Halving where the 1 s gap stands above the noise of the sub-steps'
    # placement (1e-4 of the fuel: the conventional plant's 0.5 s run is
    # 6e-5 off, its 1 s run 6e-6).
    assert fuel[0.1] <= max(0.5 * fuel[1.0], 1e-4 * ref.fuel), fuel
    # The engine ran: the schedule reached the plant.
    assert ref.fuel > 20.0, ref


@pytest.mark.parametrize("strategy", ["baseline", "ecms_pi"])
@pytest.mark.parametrize("vehicle", CLASSES)
def test_the_closed_loop_holds_the_band_and_closes_the_ledger_at_every_step(runs, vehicle, strategy):
    r = runs(vehicle, strategy)
    in_band_and_ledger_closed(r)
    assert all(x.bad_inputs == 0 for x in r.values()), r


LOOPS = [(v, s) for v in CLASSES[:3] for s in ("baseline", "ecms_pi")] + [
    ("PowerSplitHev", "baseline"), ("PowerSplitHev", "ecms_pi_start"),
    pytest.param("PowerSplitHev", "ecms_pi",
                 marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason=NO_START_CHARGE))]


@pytest.mark.parametrize(("vehicle", "strategy"), LOOPS)
def test_the_closed_loop_converges(runs, vehicle, strategy):
    r = runs(vehicle, strategy)
    in_band_and_ledger_closed(r)
    ref = r[STEPS[-1]]
    fuel, soe = gaps(r, "fuel"), gaps(r, "soe")
    assert fuel[0.1] <= LOOP_FUEL_TOL * ref.fuel, (fuel, ref)
    assert soe[0.1] <= LOOP_SOE_TOL, (soe, ref)


@pytest.mark.parametrize("vehicle", CLASSES)
def test_the_demand_stays_bounded_as_the_step_shrinks(runs, vehicle):
    """The driver's demand under the fixed setpoints: the largest |P_d| at
    0.01 s within twice the one at 1 s (measured: the same to 1 kW; with a
    demand closing the speed gap within the step it was 24-27 times it)."""
    r = runs(vehicle, "schedule")
    assert r[0.01].p_d_max <= 2.0 * r[1.0].p_d_max, (r[0.01].p_d_max, r[1.0].p_d_max)


def table(fmu_dir: Path = FMU_DIR) -> None:
    """Prints the table of docs/dynamic.md."""
    import tempfile
    folder = Path(tempfile.mkdtemp())
    print("| class | strategy | " + " | ".join(f"fuel, {h:g} s" for h in STEPS)
          + " | end SOE, 1 s / 0.01 s | max abs P_d, 1 s / 0.01 s | band | residual |")
    print("|---|---|" + "---|" * (len(STEPS) + 4))
    for vehicle in CLASSES:
        for strategy in ["schedule", "baseline", "ecms_pi"] + ["ecms_pi_start"] * (vehicle == "PowerSplitHev"):
            r = runs_of(fmu_dir, vehicle, strategy, folder)
            a, b = r[STEPS[0]], r[STEPS[-1]]
            band = max(x.beyond_band for x in r.values())
            print(f"| {vehicle} | {strategy} | " + " | ".join(f"{r[h].fuel:.3f} g" for h in STEPS)
                  + f" | {100 * a.soe:.2f} % / {100 * b.soe:.2f} % | {a.p_d_max / 1e3:.0f} / {b.p_d_max / 1e3:.0f} kW"
                  + f" | {band:+.2f} m/s | {max(x.residual for x in r.values()):.0e} |", flush=True)


if __name__ == "__main__":
    table()
