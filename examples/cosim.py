"""A small co-simulation master (fmpy FMU2Slave): an energy-management
controller FMU driving a plant FMU over a driving cycle, in the order with no
one-step delay: read the plant's measurements at t, set them as the
controller's inputs, read the controller's setpoints (they depend directly on
its inputs), set them on the plant, step both over [t, t + h]. Prints the
fuel, the end SOE and the fuel corrected to SOE(0) of one run.

    .venv/bin/python examples/cosim.py SeriesHev --strategy ecms_pi

The master is `powernet_fmu.run_system`; the strategies and cycles are the
items of the controller's `strategy` and of the plant's `cycle`.
"""

import argparse
import pathlib

from powernet_fmu import (
    FMU_DIR, VEHICLES, builtin_cycles, check_choice, drive_cycle, kinds, quiet_callbacks, run_system,
)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("vehicle", choices=VEHICLES)
    ap.add_argument("--strategy", default="ecms_pi", help="an item of the controller's strategy enumeration (default ecms_pi)")
    ap.add_argument("--lambda", dest="lam", type=float, help="lambda for --strategy ecms [g/J]")
    ap.add_argument("--cycle", default="NEDC", help="a built-in item of the plant's cycle enumeration (default NEDC)")
    ap.add_argument("--step", type=float, default=1.0)
    ap.add_argument("--schedule-file", help="setpoint CSV for --strategy schedule (e.g. from `powernet dp --schedule-out`)")
    args = ap.parse_args()
    check_choice(ap, "--strategy", args.strategy, kinds(FMU_DIR / f"{args.vehicle}Em.fmu", "strategy"))
    check_choice(ap, "--cycle", args.cycle, builtin_cycles(FMU_DIR / f"{args.vehicle}Plant.fmu"))
    cs = {"lambda": args.lam} if args.lam is not None else {}
    if args.schedule_file:
        cs["schedule_file"] = str(pathlib.Path(args.schedule_file).resolve())
    r, _ = run_system(args.vehicle, args.strategy, args.cycle, args.step, controller_start=cs,
                      callbacks=quiet_callbacks())
    t_end = drive_cycle(FMU_DIR / "DriveCycle.fmu", args.cycle).t_end
    print(f"{args.vehicle} {args.strategy} on the {args.cycle}: fuel {r['m_fuel']:.1f} g, SOE end {r['SOE'] * 100:.2f} %, "
          f"corrected {r['m_fuel_corrected']:.1f} g (mean lambda {r['lambda_mean']:.3e} g/J), "
          f"controller expected {r['m_fuel_expected']:.1f} g, unmet {r['ledger.E_unmet']:.0f} J, "
          f"{r['wall_s'] / (t_end / args.step) * 1e6:.1f} us/step")


if __name__ == "__main__":
    main()
