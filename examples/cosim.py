"""A small co-simulation master (fmpy FMU2Slave): an energy-management
controller FMU driving a plant FMU over a driving cycle, in the order with no
one-step delay: read the plant's measurements at t, set them as the
controller's inputs, read the controller's setpoints (they depend directly on
its inputs), set them on the plant, step both over [t, t + h].

    .venv/bin/python examples/cosim.py SeriesHev --strategy ecms_pi
"""

import argparse
import pathlib
import time

from plant_baselines import CYCLES, ROOT, Plant, quiet_callbacks

MEASUREMENTS = ["v", "a", "P_d", "w_d", "gear", "P_L", "SOE"]
SETPOINTS = ["engine_on", "P_em1", "P_em2", "P_L_set"]
STRATEGIES = {"baseline": 1, "ecms": 2, "ecms_pi": 3, "schedule": 4}
T_END = {"NEDC": 1180.0, "WLTC_3b": 1800.0, "FTP_75": 1874.0, "UDDS": 1369.0, "HWFET": 765.0}


def run_system(vehicle, strategy="ecms_pi", cycle="NEDC", h=1.0, fmu_dir=None, plant_start=None,
               controller_start=None, soe_ref=0.75, record=(), callbacks=None):
    """Runs `<vehicle>Em` on `<vehicle>Plant`; returns (results, trace).

    `vehicle` is one of Conventional, SeriesHev, ParallelHev, PowerSplitHev;
    `record` names controller and plant outputs to trace per step."""
    fmu_dir = pathlib.Path(fmu_dir or ROOT / "target" / "fmu")
    sv = {"cycle": CYCLES[cycle]}
    sv.update(plant_start or {})
    plant = Plant(fmu_dir / f"{vehicle}Plant.fmu", sv, instance_name="plant", callbacks=callbacks)
    cs = {"strategy": STRATEGIES[strategy]}
    cs.update(controller_start or {})
    ctl = Plant(fmu_dir / f"{vehicle}Em.fmu", cs, instance_name="controller", callbacks=callbacks)
    n = int(round(T_END[cycle] / h))
    trace = {name: [] for name in ["t", *record]}
    lam_sum = fuel_exp = e_s_exp = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        for name in MEASUREMENTS:
            ctl.set(name, plant.get(name))
        ctl.set("SOE_ref", soe_ref)
        sp = {name: ctl.get(name) for name in SETPOINTS}
        for name, value in sp.items():
            plant.set(name, value)
        lam = ctl.get("lambda_used")
        lam_sum += lam * h
        fuel_exp += ctl.get("fuel_rate_exp") * h
        e_s_exp += ctl.get("P_s_exp") * h
        trace["t"].append(plant.t)
        for name in record:
            trace[name].append(ctl.get(name) if name in ctl.vars and ctl.vars[name].causality == "output" else plant.get(name))
        plant.step(h)
        ctl.step(h)
    wall = time.perf_counter() - t0
    e_cap = plant.get("E_cap")
    res = {name: plant.get(name) for name in ["m_fuel", "SOE", "ledger.dE_s", "ledger.E_unmet", "ledger.residual", "clamp_count"]}
    res["lambda_mean"] = lam_sum / (n * h)
    res["m_fuel_corrected"] = res["m_fuel"] - res["lambda_mean"] * res["ledger.dE_s"]
    res["m_fuel_expected"] = fuel_exp
    res["dE_s_expected"] = e_s_exp
    res["E_cap"] = e_cap
    res["bad_input_count"] = ctl.get("bad_input_count")
    res["wall_s"] = wall
    plant.free()
    ctl.free()
    return res, trace


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("vehicle", choices=["Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev"])
    ap.add_argument("--strategy", default="ecms_pi", choices=list(STRATEGIES))
    ap.add_argument("--lambda", dest="lam", type=float, help="lambda for --strategy ecms [g/J]")
    ap.add_argument("--cycle", default="NEDC", choices=list(CYCLES))
    ap.add_argument("--step", type=float, default=1.0)
    ap.add_argument("--schedule-file", help="setpoint CSV for --strategy schedule (e.g. from `powernet dp --schedule-out`)")
    args = ap.parse_args()
    cs = {"lambda": args.lam} if args.lam is not None else {}
    if args.schedule_file:
        cs["schedule_file"] = str(pathlib.Path(args.schedule_file).resolve())
    r, _ = run_system(args.vehicle, args.strategy, args.cycle, args.step, controller_start=cs,
                      callbacks=quiet_callbacks())
    print(f"{args.vehicle} {args.strategy} on the {args.cycle}: fuel {r['m_fuel']:.1f} g, SOE end {r['SOE'] * 100:.2f} %, "
          f"corrected {r['m_fuel_corrected']:.1f} g (mean lambda {r['lambda_mean']:.3e} g/J), "
          f"controller expected {r['m_fuel_expected']:.1f} g, unmet {r['ledger.E_unmet']:.0f} J, "
          f"{r['wall_s'] / (T_END[args.cycle] / args.step) * 1e6:.0f} us/step")


if __name__ == "__main__":
    main()
