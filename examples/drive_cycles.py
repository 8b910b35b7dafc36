"""Plays every built-in cycle of the DriveCycle FMU with fmpy and prints a
table of duration, distance, mean and maximum speed.

    .venv/bin/python examples/drive_cycles.py [path/to/DriveCycle.fmu] [--step H]
"""

import argparse
import time

from fmpy import read_model_description, simulate_fmu

from powernet_fmu import FMU_DIR, builtin_cycles, drive_cycle


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("fmu", nargs="?", default=FMU_DIR / "DriveCycle.fmu")
    p.add_argument("--step", type=float, default=1.0, help="communication step [s]")
    args = p.parse_args()

    md = read_model_description(str(args.fmu))
    print(f"DriveCycle FMU {md.guid}, communication step {args.step} s\n")
    print(f"{'cycle':<10} {'duration [s]':>12} {'distance [km]':>14} {'mean [km/h]':>12} {'max [km/h]':>11} {'wall [ms]':>10}")
    for name, value in builtin_cycles(md).items():
        # The cycle's end time is a calculated parameter: ask the FMU first.
        t_end = drive_cycle(args.fmu, name).t_end
        t0 = time.perf_counter()
        r = simulate_fmu(str(args.fmu), start_values={"cycle": value}, stop_time=t_end,
                         step_size=args.step, output_interval=args.step, output=["v", "distance"])
        wall = (time.perf_counter() - t0) * 1e3
        d = r["distance"][-1]
        print(f"{name:<10} {t_end:>12.0f} {d / 1e3:>14.3f} {d / t_end * 3.6:>12.2f} {r['v'].max() * 3.6:>11.1f} {wall:>10.1f}")


if __name__ == "__main__":
    main()
