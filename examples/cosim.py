"""A small co-simulation master (fmpy FMU2Slave): an energy-management
controller FMU driving a plant FMU over a driving cycle, in the order with no
one-step delay: read the plant's measurements at t, set them as the
controller's inputs, read the controller's setpoints (they depend directly on
its inputs), set them on the plant, step both over [t, t + h].

    .venv/bin/python examples/cosim.py SeriesHev --strategy ecms_pi
"""

import argparse
import csv
import pathlib
import time

from plant_baselines import CYCLES, ROOT, Plant, quiet_callbacks

MEASUREMENTS = ["v", "a", "P_d", "w_d", "gear", "P_L", "SOE"]
SETPOINTS = ["engine_on", "P_em1", "P_em2", "P_L_set"]
STRATEGIES = {"baseline": 1, "ecms": 2, "ecms_pi": 3, "schedule": 4}
T_END = {"NEDC": 1180.0, "WLTC_3b": 1800.0, "FTP_75": 1874.0, "UDDS": 1369.0, "HWFET": 765.0, "mountain_trip": 1098.0}


def write_csv(path, rows):
    """Writes `rows` (dicts with the same keys) to the CSV file `path`, its
    directory created if needed."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def run_system(vehicle, strategy="ecms_pi", cycle="NEDC", h=1.0, fmu_dir=None, plant_start=None,
               controller_start=None, soe_ref=0.75, record=(), callbacks=None):
    """Runs `<vehicle>Em` on `<vehicle>Plant`; returns (results, trace).

    `vehicle` is one of Conventional, SeriesHev, ParallelHev, PowerSplitHev;
    `soe_ref` is a number or a function of time (e.g. the e-horizon's
    reference); `record` names controller and plant outputs to trace per step."""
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
        ctl.set("SOE_ref", soe_ref(plant.t) if callable(soe_ref) else soe_ref)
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


def lambda_star(vehicle, cycle="NEDC", h=1.0, fmu_dir=None, callbacks=None, progress=None, **controller_start):
    """Bisection on λ of ECMS runs through the FMUs (thesis 4.2.1): the run
    that ends at SOE(0) = 0.75 within 0.1 %, or the bracketing pair across
    which SOE(T) jumps (width ≤ 1e-6 relative), with the fuel interpolated
    to ΔE_s = 0. Returns {"lambda", "fuel", "bracket", "runs"}; `progress`
    is called with the number of runs so far."""
    runs = 0

    def run(lam):
        nonlocal runs
        r, _ = run_system(vehicle, "ecms", cycle, h, fmu_dir=fmu_dir, callbacks=callbacks,
                          controller_start={"lambda": lam, **controller_start})
        runs += 1
        if progress:
            progress(runs)
        return r

    lo, hi = 5.0e-5, 1.2e-4
    r_lo, r_hi = run(lo), run(hi)
    for _ in range(6):
        if r_hi["SOE"] > 0.75:
            break
        lo, r_lo = hi, r_hi
        hi *= 2.0
        r_hi = run(hi)
    if not r_lo["SOE"] < 0.75 < r_hi["SOE"]:
        raise RuntimeError(f"lambda in [{lo}, {hi}] g/J does not bracket SOE(0) = 0.75")
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        r = run(mid)
        if abs(r["SOE"] - 0.75) <= 0.001:
            return {"lambda": mid, "fuel": r["m_fuel"], "bracket": None, "runs": runs}
        if r["SOE"] < 0.75:
            lo, r_lo = mid, r
        else:
            hi, r_hi = mid, r
        if hi - lo <= 1e-6 * hi:
            break
    d_lo, d_hi = r_lo["ledger.dE_s"], r_hi["ledger.dE_s"]
    w = -d_lo / (d_hi - d_lo)
    fuel = r_lo["m_fuel"] + w * (r_hi["m_fuel"] - r_lo["m_fuel"])
    return {"lambda": 0.5 * (lo + hi), "fuel": fuel, "bracket": (lo, hi, r_lo, r_hi), "runs": runs}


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
          f"{r['wall_s'] / (T_END[args.cycle] / args.step) * 1e6:.1f} us/step")


if __name__ == "__main__":
    main()
