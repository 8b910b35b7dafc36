"""The agreement table of docs/master.md: NEDC fuel (h = 1 s, ECMS with the
PI estimate) of every packaged system (target/fmu/<Class>.ssp) through the
Rust master (fmu-master), the fmpy master of examples/cosim.py
(powernet_fmu.run_system), and the SSP masters that pass values one step
late (Jacobi style): fmpy's simulate_ssp, libcosim (libcosimpy) and ecos
(ecospy).

    .venv/bin/python examples/master_agreement.py          (after `cargo fmu`)
    .venv/bin/python examples/master_agreement.py --hosts  (the README's table)

The SSP masters run in a child process each (powernet_fmu.ssp), so that a
host that aborts fails its run only.
"""

import subprocess
import sys

from fmpy.ssp.simulation import simulate_ssp

from powernet_fmu import FMU_DIR, ROOT, quiet_callbacks, run_system
from powernet_fmu.ssp import host_final, rust_master_final, stop_time

NAMES = {
    "Conventional": "Conventional",
    "SeriesHev": "Series HEV",
    "ParallelHev": "Parallel HEV",
    "PowerSplitHev": "Series/parallel HEV",
}


def main():
    """Prints the table after the runs (simulate_ssp passes no logger to the
    FMUs: their warnings come out on the way)."""
    stop = stop_time()
    rows = ["| class | fmu-master | fmpy master (examples/cosim.py) | fmpy `simulate_ssp` "
            "| libcosim | ecos | spread of the three |", "|---|---|---|---|---|---|---|"]
    for vehicle, name in NAMES.items():
        ssp = FMU_DIR / f"{vehicle}.ssp"
        rust = rust_master_final(ssp)["plant.m_fuel"]
        py, _ = run_system(vehicle, "ecms_pi", callbacks=quiet_callbacks())
        delayed = simulate_ssp(str(ssp), stop_time=stop, step_size=1.0)["plant.m_fuel"][-1]
        lc = host_final("libcosim", ssp, stop)["m_fuel"]
        ec = host_final("ecos", ssp, stop)["m_fuel"]
        jacobi = [delayed, lc, ec]
        spread = 100.0 * (max(jacobi) / min(jacobi) - 1.0)
        rows.append(f"| {name} | {rust:.3f} | {py['m_fuel']:.3f} | {delayed:.3f} | {lc:.3f} "
                    f"| {ec:.3f} | {spread:.2f} % |")
    print("\n" + "\n".join(rows))
    sys.stdout.flush()


def cargo_lock_version(package):
    """The version of `package` in the workspace's Cargo.lock."""
    lines = (ROOT / "Cargo.lock").read_text().splitlines()
    for k, line in enumerate(lines):
        if line == f'name = "{package}"':
            return lines[k + 1].split('"')[1]
    return "?"


def fmi_crate_fuels():
    """{class: fuel} of every system through the `fmi` crate's importer
    (examples/fmi_crate.rs)."""
    out = subprocess.run(["cargo", "run", "-q", "--release", "--example", "fmi_crate"], cwd=ROOT,
                         check=True, capture_output=True, text=True).stdout
    return {c: float(f) for c, f in (line.split() for line in out.splitlines() if line.strip())}


def hosts():
    """The README's table of tested hosts: each host with its version and the
    NEDC fuel it gives for every class' system."""
    from importlib.metadata import version
    stop = stop_time()
    rows = {name: {} for name in ["fmu-master", "fmpy FMU2Slave", "fmi crate", "fmpy simulate_ssp",
                                  "libcosim", "ecos"]}
    fmi = fmi_crate_fuels()
    for vehicle in NAMES:
        ssp = FMU_DIR / f"{vehicle}.ssp"
        rows["fmu-master"][vehicle] = rust_master_final(ssp)["plant.m_fuel"]
        py, _ = run_system(vehicle, "ecms_pi", callbacks=quiet_callbacks())
        rows["fmpy FMU2Slave"][vehicle] = py["m_fuel"]
        rows["fmi crate"][vehicle] = fmi[vehicle]
        rows["fmpy simulate_ssp"][vehicle] = simulate_ssp(
            str(ssp), stop_time=stop, step_size=1.0)["plant.m_fuel"][-1]
        rows["libcosim"][vehicle] = host_final("libcosim", ssp, stop)["m_fuel"]
        rows["ecos"][vehicle] = host_final("ecos", ssp, stop)["m_fuel"]
    about = {
        "fmu-master": (cargo_lock_version("fmu-master"), "the SSP, no delay"),
        "fmpy FMU2Slave": (version("FMPy"), "examples/cosim.py, no delay"),
        "fmi crate": (cargo_lock_version("fmi"), "examples/fmi_crate.rs, no delay"),
        "fmpy simulate_ssp": (version("FMPy"), "the SSP, one step late"),
        "libcosim": (f"libcosimpy {version('libcosimpy')}", "the SSP, one step late"),
        "ecos": (f"ecospy {version('ecospy')}", "the SSP, one step late"),
    }
    print("| host | version | how | " + " | ".join(NAMES.values()) + " |")
    print("|---|---|---|" + "---|" * len(NAMES))
    for host, fuels in rows.items():
        v, how = about[host]
        print(f"| {host} | {v} | {how} | " + " | ".join(f"{fuels[c]:.3f}" for c in NAMES) + " |")


if __name__ == "__main__":
    if sys.argv[1:] == ["--hosts"]:
        hosts()
    else:
        main()
