"""Runs every plant FMU over a driving cycle with baseline setpoints and
prints fuel, final SOE, unmet energy and the ledger's closure.

Baseline (thesis 3.1.2, 4.2): the engine always runs and the battery power
is zero. The setpoints are computed, as a controller would, from the plant's
own outputs at each communication point:

* ConventionalPlant: the alternator supplies the loads, P_e = P_L; its
  mechanical input is found from the efficiency P_e1/P_em1_act of the
  previous step (the alternator map is the plant's, not the controller's);
* SeriesHevPlant: the generator supplies MG2's electric demand and the loads
  (engine on its e-line), MG2 follows the traction demand;
* ParallelHevPlant: the ISG supplies the loads, the engine the traction;
* PowerSplitHevPlant (the thesis defines no baseline): MG1 supplies the
  loads, MG2 is idle; the engine alone cannot carry the ring torque of a
  launch, and the plant records that as unmet traction energy.

    .venv/bin/python examples/plant_baselines.py [--cycle NEDC] [--step 1.0]
"""

import argparse
import pathlib
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

ROOT = pathlib.Path(__file__).resolve().parent.parent
PLANTS = ["ConventionalPlant", "SeriesHevPlant", "ParallelHevPlant", "PowerSplitHevPlant"]
THESIS_BASELINE_G = {"SeriesHevPlant": 582.0, "ParallelHevPlant": 577.0}
CYCLES = {"NEDC": 1, "WLTC_3b": 2, "FTP_75": 3, "UDDS": 4, "HWFET": 5, "mountain_trip": 8}


def quiet_callbacks():
    """fmpy's callbacks without a logger: the FMU's messages are not printed."""
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE()
    cb.allocateMemory = defaultCallbacks.allocateMemory
    cb.freeMemory = defaultCallbacks.freeMemory
    return cb


class Plant:
    """One plant FMU instance driven step by step through fmpy."""

    def __init__(self, path, start_values=None, unzip_dir=None, instance_name="plant", callbacks=None):
        self.md = read_model_description(str(path))
        self.ident = self.md.coSimulation.modelIdentifier
        self.dir = unzip_dir or extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.ident, instanceName=instance_name)
        self.slave.instantiate(callbacks=callbacks)
        self.slave.setupExperiment(startTime=0.0)
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.t = 0.0

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            self.slave.setString([v.valueReference], [str(value)])

    def get(self, name):
        v = self.vars[name]
        if v.type == "Real":
            return self.slave.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.slave.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return self.slave.getBoolean([v.valueReference])[0]
        return self.slave.getString([v.valueReference])[0]

    def step(self, h):
        self.slave.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()


def baseline_setpoints(p, state):
    """Baseline setpoints (engine on, P_b = 0) from the plant's outputs.
    `state` is a dict the policy keeps between steps."""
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
    # ParallelHevPlant, PowerSplitHevPlant: machine 1 supplies the loads.
    return True, P_L / p.get("eta_gm1"), 0.0


def run(path, cycle="NEDC", h=1.0, policy=baseline_setpoints, start_values=None, callbacks=None):
    """Runs the whole cycle; returns a dict of results."""
    sv = {"cycle": CYCLES[cycle]}
    sv.update(start_values or {})
    p = Plant(path, sv, callbacks=callbacks)
    # The cycle's end: the DriveCycle convention (NEDC 1180 s, ...).
    t_end = {"NEDC": 1180.0, "WLTC_3b": 1800.0, "FTP_75": 1874.0, "UDDS": 1369.0, "HWFET": 765.0}[cycle]
    n = int(round(t_end / h))
    state = {}
    t0 = time.perf_counter()
    for _ in range(n):
        on, p1, p2 = policy(p, state)
        p.set("engine_on", on)
        p.set("P_em1", p1)
        p.set("P_em2", p2)
        p.step(h)
    wall = time.perf_counter() - t0
    names = ["m_fuel", "SOE", "distance", "ledger.residual", "ledger.E_unmet", "ledger.E_brake",
             "ledger.E_fuel", "ledger.dE_s", "clamp_count"]
    out = {name: p.get(name) for name in names}
    out["wall_s"] = wall
    out["steps"] = n
    p.free()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycle", default="NEDC", choices=list(CYCLES))
    ap.add_argument("--step", type=float, default=1.0, help="communication step [s]")
    ap.add_argument("--fmu-dir", default=ROOT / "target" / "fmu")
    args = ap.parse_args()
    print(f"Baseline (engine on, no battery power) on the {args.cycle}, communication step {args.step} s\n")
    print(f"{'plant':<20} {'fuel [g]':>9} {'thesis [g]':>10} {'SOE end':>8} {'unmet [kJ]':>10} {'brake [kJ]':>10} "
          f"{'ledger residual':>15} {'clamps':>7} {'us/step':>8}")
    for ident in PLANTS:
        r = run(pathlib.Path(args.fmu_dir) / f"{ident}.fmu", args.cycle, args.step, callbacks=quiet_callbacks())
        thesis = THESIS_BASELINE_G.get(ident) if args.cycle == "NEDC" else None
        print(f"{ident:<20} {r['m_fuel']:>9.1f} {thesis if thesis else '-':>10} {r['SOE'] * 100:>7.2f}% "
              f"{r['ledger.E_unmet'] / 1e3:>10.1f} {r['ledger.E_brake'] / 1e3:>10.1f} {r['ledger.residual']:>15.1e} "
              f"{r['clamp_count']:>7d} {r['wall_s'] / r['steps'] * 1e6:>8.1f}")


if __name__ == "__main__":
    main()
