"""One parameter off its default at a time, the same value on the plant and
on its controller, ECMS + PI on the NEDC through the FMUs (fmpy): fuel, end
SOE, unmet traction, clamped setpoints and the fuel corrected to SOE(0).

    .venv/bin/python examples/parameter_sweep.py [--param beta --values 5e-7,1e-6,3e-6]

A value beyond what a class' other parameters allow (beta above its
monotone limit eta_minus^2 / (4 |P_b_min|)) is refused by the FMUs at
fmi2ExitInitializationMode; the row says so.
"""
import argparse

from powernet_fmu import VEHICLES, quiet_callbacks, run_system


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--param", default="beta")
    ap.add_argument("--values", default="0,5e-7,1e-6,3e-6")
    ap.add_argument("--cycle", default="NEDC")
    args = ap.parse_args()
    values = [float(x) for x in args.values.split(",")]
    print(f"ECMS + PI on the {args.cycle}, {args.param} on plant and controller")
    print(f"{'class':<14} {args.param:>10} {'fuel [g]':>9} {'SOE end':>8} {'unmet [kJ]':>10} "
          f"{'clamps':>7} {'corr [g]':>9}")
    for cls in VEHICLES:
        for x in values:
            start = {args.param: x}
            try:
                r, _ = run_system(cls, "ecms_pi", args.cycle, 1.0, plant_start=start,
                                  controller_start=start, callbacks=quiet_callbacks())
            except Exception as e:  # the FMU refused the parameter set
                print(f"{cls:<14} {x:>10.3g}  refused: {str(e).splitlines()[0][:60]}")
                continue
            print(f"{cls:<14} {x:>10.3g} {r['m_fuel']:>9.1f} {r['SOE'] * 100:>7.2f}% "
                  f"{r['ledger.E_unmet'] / 1e3:>10.1f} {int(r['clamp_count']):>7d} "
                  f"{r['m_fuel_corrected']:>9.1f}")


if __name__ == "__main__":
    main()
