"""The packaged systems (target/fmu/<Class>.ssp, and <Class>Dynamic.ssp with
the forward plant): fmpy's simulate_ssp runs them, and the Rust master
(fmu-master) gives the fuel of the fmpy master powernet_fmu.run_system."""

import pathlib

import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from powernet_fmu import VEHICLES, quiet_callbacks, run_system
from powernet_fmu.ssp import host_final, rust_master_final, stop_time


#: Each system: (SSP name, vehicle class, plant FMU or None for <Class>Plant).
DYNAMIC = ("Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev")
SYSTEMS = [(v, v, None) for v in VEHICLES] + [(f"{v}Dynamic", v, f"{v}DynamicPlant") for v in DYNAMIC]


@pytest.mark.parametrize("name,vehicle,plant", SYSTEMS)
def test_the_ssp_is_valid_and_the_rust_master_agrees_with_fmpy(fmu_dir, name, vehicle, plant):
    ssp = pathlib.Path(fmu_dir) / f"{name}.ssp"
    ssd = read_ssd(str(ssp))  # validates against the SSP 1.0 schema
    assert {c.name for c in ssd.system.elements} == {"plant", "controller"}
    last = rust_master_final(ssp, ("plant.m_fuel", "plant.SOE"))
    py, _ = run_system(vehicle, "ecms_pi", fmu_dir=fmu_dir, plant=plant, callbacks=quiet_callbacks())
    assert abs(last["plant.m_fuel"] - py["m_fuel"]) <= 1e-3 * py["m_fuel"], (last, py["m_fuel"])
    assert abs(last["plant.SOE"] - py["SOE"]) < 1e-9


def test_simulate_ssp_runs_the_system_with_its_one_step_delay(fmu_dir):
    """fmpy's simulate_ssp steps every FMU before it passes values on, so the
    controller's setpoints reach the plant one step late: the fuel differs
    from the no-delay master by a few per cent (docs/master.md)."""
    ssp = pathlib.Path(fmu_dir) / "PowerSplitHev.ssp"
    r = simulate_ssp(str(ssp), stop_time=stop_time(fmu_dir), step_size=1.0)
    delayed = r["plant.m_fuel"][-1]
    py, _ = run_system("PowerSplitHev", "ecms_pi", fmu_dir=fmu_dir, callbacks=quiet_callbacks())
    diff = delayed / py["m_fuel"] - 1.0
    assert 0.0 < abs(diff) < 0.05, (delayed, py["m_fuel"])


# The S/P-HEV's ECMS on its forward plant starts and stops the engine on
# small differences of the demand: simulate_ssp and libcosim/ecos, which
# pass values in other orders within a step, end 3 % apart there
# (592.0 / 574.9 g), so that system is checked against the Rust master only.
@pytest.mark.parametrize("vehicle", [*VEHICLES, *(f"{v}Dynamic" for v in DYNAMIC if v != "PowerSplitHev")])
def test_every_ssp_master_runs_every_system_to_the_end(fmu_dir, vehicle):
    """fmpy's simulate_ssp, libcosim and ecos (each in a child process, so
    that a host that aborts fails this test only) run the packaged system to
    the end of the NEDC; the three pass values one step late (Jacobi style)
    and give the same fuel within 0.5 %, and a plausible end SOE."""
    ssp = pathlib.Path(fmu_dir) / f"{vehicle}.ssp"
    fuels = {}
    for host in ["simulate_ssp", "libcosim", "ecos"]:
        end = host_final(host, ssp, stop_time(fmu_dir))
        assert 0.6 < end["SOE"] < 0.9, (host, end)
        fuels[host] = end["m_fuel"]
    assert min(fuels.values()) > 300.0, fuels
    assert max(fuels.values()) <= 1.005 * min(fuels.values()), fuels
