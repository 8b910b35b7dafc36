"""The agreement table of docs/master.md: NEDC fuel (h = 1 s, ECMS with the
PI estimate) of every packaged system (target/fmu/<Class>.ssp) through the
Rust master (fmu-master), the fmpy master of examples/cosim.py, and fmpy's
simulate_ssp, which passes values one step late.

    .venv/bin/python examples/master_agreement.py   (after `cargo fmu`)
"""

import pathlib
import subprocess
import sys

from fmpy.ssp.simulation import simulate_ssp

import cosim
import plant_baselines

ROOT = pathlib.Path(__file__).resolve().parents[1]
NAMES = {
    "Conventional": "Conventional",
    "SeriesHev": "Series HEV",
    "ParallelHev": "Parallel HEV",
    "PowerSplitHev": "Series/parallel HEV",
}


def fmu_master():
    """The Rust master's executable, built if missing."""
    exe = ROOT / "target" / "release" / "fmu-master"
    if not exe.is_file():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "fmu-master"], cwd=ROOT, check=True)
    return exe


def rust_master_final(ssp, names=("plant.m_fuel",)):
    """The values of `names` at the end of an fmu-master run of `ssp`."""
    out = subprocess.run([str(fmu_master()), "run", str(ssp), "--record", ",".join(names)],
                         check=True, capture_output=True, text=True)
    last = dict(line.split(" = ") for line in out.stderr.splitlines() if " = " in line)
    return {n: float(last[n]) for n in names}


def main():
    """Prints the table after the runs (simulate_ssp passes no logger to the
    FMUs: their warnings come out on the way)."""
    fmu_dir = ROOT / "target" / "fmu"
    rows = ["| class | fmu-master | fmpy master (examples/cosim.py) | fmpy `simulate_ssp` "
            "| difference of `simulate_ssp` |", "|---|---|---|---|---|"]
    for vehicle, name in NAMES.items():
        ssp = fmu_dir / f"{vehicle}.ssp"
        rust = rust_master_final(ssp)["plant.m_fuel"]
        py, _ = cosim.run_system(vehicle, "ecms_pi", fmu_dir=fmu_dir,
                                 callbacks=plant_baselines.quiet_callbacks())
        delayed = simulate_ssp(str(ssp), stop_time=1180.0, step_size=1.0)["plant.m_fuel"][-1]
        diff = 100.0 * (delayed / py["m_fuel"] - 1.0)
        rows.append(f"| {name} | {rust:.3f} | {py['m_fuel']:.3f} | {delayed:.3f} | {diff:+.2f} % |")
    print("\n" + "\n".join(rows))
    sys.stdout.flush()


if __name__ == "__main__":
    main()
