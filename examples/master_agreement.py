"""The agreement table of docs/master.md: NEDC fuel (h = 1 s, ECMS with the
PI estimate) of every packaged system (target/fmu/<Class>.ssp) through the
Rust master (fmu-master), the fmpy master of examples/cosim.py, and the SSP
masters that pass values one step late (Jacobi style): fmpy's simulate_ssp,
libcosim (libcosimpy) and ecos (ecospy).

    .venv/bin/python examples/master_agreement.py          (after `cargo fmu`)
    .venv/bin/python examples/master_agreement.py --hosts  (the README's table)

The SSP masters run in a child process each (`--host NAME SSP` prints the
end values as JSON), so that a host that aborts fails its run only.
"""

import json
import pathlib
import subprocess
import sys
import tempfile
import zipfile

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


def libcosim_run(ssp, stop=1180.0):
    """The plant's fuel and SOE at `stop` [s] of the SSP in libcosim
    (h = 1 s). libcosim ignores Enumeration parameters (the SSP's `cycle`
    and `strategy`); the FMUs' defaults are the same values."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    d = tempfile.mkdtemp()
    zipfile.ZipFile(ssp).extractall(d)
    ex = CosimExecution.from_ssp_file(d, step_size=10**9)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    ex.simulate_until(int(round(stop * 1e9)))
    plant = next(i.index for i in ex.slave_infos() if i.name.decode() == "plant")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
    fuel, soe = obs.last_real_values(plant, [refs["m_fuel"], refs["SOE"]])
    return {"m_fuel": fuel, "SOE": soe}


def ecos_run(ssp, stop=1180.0):
    """The plant's fuel and SOE at `stop` [s] of the SSP in ecos (h = 1 s)."""
    from ecospy import EcosSimulation
    sim = EcosSimulation(step_size=1.0, ssp_path=str(ssp))
    sim.init()
    sim.step_until(stop)
    r = {"m_fuel": sim.get_real("plant::m_fuel"), "SOE": sim.get_real("plant::SOE")}
    sim.terminate()
    return r


def simulate_ssp_run(ssp, stop=1180.0):
    """The plant's fuel and SOE at `stop` [s] of the SSP in fmpy's
    simulate_ssp (h = 1 s)."""
    r = simulate_ssp(str(ssp), stop_time=stop, step_size=1.0)
    return {"m_fuel": float(r["plant.m_fuel"][-1]), "SOE": float(r["plant.SOE"][-1])}


HOSTS = {"simulate_ssp": simulate_ssp_run, "libcosim": libcosim_run, "ecos": ecos_run}


def host_final(host, ssp, timeout=600):
    """`host`'s end values of `ssp`, run in a child process; raises with the
    child's exit status (a signal when it aborted) and its last output."""
    out = subprocess.run([sys.executable, __file__, "--host", host, str(ssp)],
                         capture_output=True, text=True, timeout=timeout)
    lines = [l for l in out.stdout.splitlines() if l.startswith("{")]
    if out.returncode != 0 or not lines:
        tail = (out.stderr or out.stdout).strip().splitlines()[-3:]
        raise RuntimeError(f"{host} on {ssp}: exit status {out.returncode}: {tail}")
    return json.loads(lines[-1])


def main():
    """Prints the table after the runs (simulate_ssp passes no logger to the
    FMUs: their warnings come out on the way)."""
    fmu_dir = ROOT / "target" / "fmu"
    rows = ["| class | fmu-master | fmpy master (examples/cosim.py) | fmpy `simulate_ssp` "
            "| libcosim | ecos | spread of the three |", "|---|---|---|---|---|---|---|"]
    for vehicle, name in NAMES.items():
        ssp = fmu_dir / f"{vehicle}.ssp"
        rust = rust_master_final(ssp)["plant.m_fuel"]
        py, _ = cosim.run_system(vehicle, "ecms_pi", fmu_dir=fmu_dir,
                                 callbacks=plant_baselines.quiet_callbacks())
        delayed = simulate_ssp(str(ssp), stop_time=1180.0, step_size=1.0)["plant.m_fuel"][-1]
        lc = host_final("libcosim", ssp)["m_fuel"]
        ec = host_final("ecos", ssp)["m_fuel"]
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
    fmu_dir = ROOT / "target" / "fmu"
    rows = {name: {} for name in ["fmu-master", "fmpy FMU2Slave", "fmi crate", "fmpy simulate_ssp",
                                  "libcosim", "ecos"]}
    fmi = fmi_crate_fuels()
    for vehicle in NAMES:
        ssp = fmu_dir / f"{vehicle}.ssp"
        rows["fmu-master"][vehicle] = rust_master_final(ssp)["plant.m_fuel"]
        py, _ = cosim.run_system(vehicle, "ecms_pi", fmu_dir=fmu_dir,
                                 callbacks=plant_baselines.quiet_callbacks())
        rows["fmpy FMU2Slave"][vehicle] = py["m_fuel"]
        rows["fmi crate"][vehicle] = fmi[vehicle]
        rows["fmpy simulate_ssp"][vehicle] = simulate_ssp(
            str(ssp), stop_time=1180.0, step_size=1.0)["plant.m_fuel"][-1]
        rows["libcosim"][vehicle] = host_final("libcosim", ssp)["m_fuel"]
        rows["ecos"][vehicle] = host_final("ecos", ssp)["m_fuel"]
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
    if len(sys.argv) == 4 and sys.argv[1] == "--host":
        print(json.dumps(HOSTS[sys.argv[2]](sys.argv[3])))
    elif sys.argv[1:] == ["--hosts"]:
        hosts()
    else:
        main()
