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

The policy is `powernet_fmu.baseline_setpoints`, the run `powernet_fmu.run_plant`.

    .venv/bin/python examples/plant_baselines.py [--cycle NEDC] [--step 1.0]
"""

import argparse
import pathlib

from powernet_fmu import FMU_DIR, PLANTS, builtin_cycles, check_choice, quiet_callbacks, run_plant

THESIS_BASELINE_G = {"SeriesHevPlant": 582.0, "ParallelHevPlant": 577.0}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycle", default="NEDC", help="a built-in item of the plants' cycle enumeration (default NEDC)")
    ap.add_argument("--step", type=float, default=1.0, help="communication step [s]")
    ap.add_argument("--fmu-dir", default=FMU_DIR)
    args = ap.parse_args()
    paths = [pathlib.Path(args.fmu_dir) / f"{ident}.fmu" for ident in PLANTS]
    for path in paths:
        check_choice(ap, "--cycle", args.cycle, builtin_cycles(path))
    print(f"Baseline (engine on, no battery power) on the {args.cycle}, communication step {args.step} s\n")
    print(f"{'plant':<20} {'fuel [g]':>9} {'thesis [g]':>10} {'SOE end':>8} {'unmet [kJ]':>10} {'brake [kJ]':>10} "
          f"{'ledger residual':>15} {'clamps':>7} {'us/step':>8}")
    for ident, path in zip(PLANTS, paths):
        r = run_plant(path, args.cycle, args.step, callbacks=quiet_callbacks())
        thesis = THESIS_BASELINE_G.get(ident) if args.cycle == "NEDC" else None
        print(f"{ident:<20} {r['m_fuel']:>9.1f} {thesis if thesis else '-':>10} {r['SOE'] * 100:>7.2f}% "
              f"{r['ledger.E_unmet'] / 1e3:>10.1f} {r['ledger.E_brake'] / 1e3:>10.1f} {r['ledger.residual']:>15.1e} "
              f"{r['clamp_count']:>7d} {r['wall_s'] / r['steps'] * 1e6:>8.1f}")


if __name__ == "__main__":
    main()
