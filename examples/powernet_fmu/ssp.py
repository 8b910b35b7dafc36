"""The packaged systems (target/fmu/<class>.ssp) in other masters: the
project's Rust master (fmu-master), and the SSP masters that pass values one
step late (Jacobi style): fmpy's simulate_ssp, libcosim (libcosimpy) and
ecos (ecospy), each run in a child process by :func:`host_final`, so that a
host that aborts fails its run only:

    python -m powernet_fmu.ssp HOST SSP STOP     (prints the end values as JSON)
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import zipfile
from collections.abc import Callable, Iterable
from pathlib import Path

from fmpy.ssp.simulation import simulate_ssp

from .model import drive_cycle
from .project import FMU_DIR, release_binary


def stop_time(fmu_dir: str | Path = FMU_DIR) -> float:
    """Where a run of a system ends: the end time of the NEDC, the cycle the
    systems play (their plant's ``cycle``), as DriveCycle.fmu in `fmu_dir`
    states it."""
    return drive_cycle(Path(fmu_dir) / "DriveCycle.fmu", "NEDC").t_end


def rust_master_final(ssp: str | Path, names: Iterable[str] = ("plant.m_fuel",)) -> dict[str, float]:
    """The values of `names` at the end of an fmu-master run of `ssp`."""
    names = list(names)
    out = subprocess.run([str(release_binary("fmu-master")), "run", str(ssp), "--record", ",".join(names)],
                         check=True, capture_output=True, text=True)
    last = dict(line.split(" = ") for line in out.stderr.splitlines() if " = " in line)
    return {n: float(last[n]) for n in names}


def libcosim_run(ssp: str | Path, stop: float) -> dict[str, float]:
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


def ecos_run(ssp: str | Path, stop: float) -> dict[str, float]:
    """The plant's fuel and SOE at `stop` [s] of the SSP in ecos (h = 1 s)."""
    from ecospy import EcosSimulation
    sim = EcosSimulation(step_size=1.0, ssp_path=str(ssp))
    sim.init()
    sim.step_until(stop)
    r = {"m_fuel": sim.get_real("plant::m_fuel"), "SOE": sim.get_real("plant::SOE")}
    sim.terminate()
    return r


def simulate_ssp_run(ssp: str | Path, stop: float) -> dict[str, float]:
    """The plant's fuel and SOE at `stop` [s] of the SSP in fmpy's
    simulate_ssp (h = 1 s)."""
    r = simulate_ssp(str(ssp), stop_time=stop, step_size=1.0)
    return {"m_fuel": float(r["plant.m_fuel"][-1]), "SOE": float(r["plant.SOE"][-1])}


#: The SSP masters :func:`host_final` runs, by name.
HOSTS: dict[str, Callable[[str | Path, float], dict[str, float]]] = {
    "simulate_ssp": simulate_ssp_run, "libcosim": libcosim_run, "ecos": ecos_run,
}


def host_final(host: str, ssp: str | Path, stop: float, timeout: float = 600) -> dict[str, float]:
    """`host`'s end values of `ssp` at `stop` [s], run in a child process;
    raises with the child's exit status (a signal when it aborted) and its
    last output."""
    out = subprocess.run([sys.executable, "-m", __name__, host, str(Path(ssp).resolve()), repr(stop)],
                         cwd=Path(__file__).resolve().parents[1], capture_output=True, text=True, timeout=timeout)
    lines = [line for line in out.stdout.splitlines() if line.startswith("{")]
    if out.returncode != 0 or not lines:
        tail = (out.stderr or out.stdout).strip().splitlines()[-3:]
        raise RuntimeError(f"{host} on {ssp}: exit status {out.returncode}: {tail}")
    return json.loads(lines[-1])


if __name__ == "__main__":
    print(json.dumps(HOSTS[sys.argv[1]](sys.argv[2], float(sys.argv[3]))))
