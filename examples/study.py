"""The thesis' result tables, reproduced through the FMUs, side by side with
the thesis' numbers (NEDC, h = 1 s):

    .venv/bin/python examples/study.py nedc_sp     # Table 4.5, S/P-HEV: DP, λ*, PI
    .venv/bin/python examples/study.py shev        # Table 4.2, S-HEV: BL, DP, λ*, PI
    .venv/bin/python examples/study.py phev        # Tables 4.3 and 4.4, P-HEV
    .venv/bin/python examples/study.py conv        # Table 6.2 and Fig. 6.5, conventional
    .venv/bin/python examples/study.py mountain    # Table 5.1, S-HEV on the mountain trip with the e-horizon
    .venv/bin/python examples/study.py conv_dyn    # Table 6.2 on the quasi-static and the dynamic plant
    .venv/bin/python examples/study.py all

The causal strategies run as controller FMU + plant FMU through the fmpy
master `powernet_fmu.run_system`; λ* is the bisection of
`powernet_fmu.lambda_star`; the
DP optimum comes from `powernet dp` (input grid `--dp`, default 50 W, state
grid 1 kJ; docs/dp.md) and is replayed through the FMUs (`strategy =
schedule`). Each study writes target/study/<name>.csv and a plot of SOE and
λ over the cycle, target/study/<name>.png.
"""

import argparse
import csv
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from powernet_fmu import (  # noqa: E402
    FMU_DIR, ROOT, drive_cycle, lambda_star, quiet_callbacks, release_binary, run_system, write_csv,
)

OUT = ROOT / "target" / "study"
CLASS = {"SeriesHev": "series_hev", "ParallelHev": "parallel_hev", "PowerSplitHev": "power_split_hev"}
RECORD = ["v", "SOE", "lambda_used", "m_fuel", "tau_m", "w_m", "engine_running"]
T_CITY = 780.0
CLI_CYCLE = {"NEDC": "NEDC", "mountain_trip": "mountain"}


def progress(label):
    """A progress line on a terminal (a count at the end otherwise)."""
    tty = sys.stderr.isatty()

    def show(n):
        if tty:
            print(f"\r  {label}: {n} runs", end="", file=sys.stderr, flush=True)

    return show


def dp_run(vehicle, dp_w, cycle="NEDC"):
    """The DP optimum from the CLI, replayed through the FMUs."""
    OUT.mkdir(parents=True, exist_ok=True)
    sched = OUT / f"dp_{CLASS[vehicle]}_{cycle}_{dp_w:g}W.csv"
    print(f"  DP at {dp_w:g} W …", file=sys.stderr, flush=True)
    text = subprocess.run([str(release_binary("powernet")), "dp", "--class", CLASS[vehicle],
                           "--cycle", CLI_CYCLE[cycle], "--dp", f"{dp_w:g}", "--schedule-out", str(sched)],
                          check=True, capture_output=True, text=True).stdout
    dp_fuel = float(text.strip().splitlines()[-1].split()[1])
    r, tr = run_system(vehicle, "schedule", cycle, controller_start={"schedule_file": str(sched)},
                       callbacks=quiet_callbacks(), record=RECORD)
    r["dp_fuel"] = dp_fuel
    return r, tr


def star_run(vehicle, **start):
    """λ* and the trace of its run at the upper end of the bracket."""
    star = lambda_star(vehicle, callbacks=quiet_callbacks(), progress=progress("λ* bisection"), **start)
    print(f"  λ* bisection: {star['runs']} runs" if not sys.stderr.isatty() else "", file=sys.stderr)
    lam = star["bracket"][1] if star["bracket"] else star["lambda"]
    r, tr = run_system(vehicle, "ecms", controller_start={"lambda": lam, **start},
                       callbacks=quiet_callbacks(), record=RECORD)
    r["star_fuel"] = star["fuel"]
    r["lambda_star"] = star["lambda"]
    return r, tr


def out_file(name, suffix):
    """target/study/<table>.<suffix> for a table named "Table x.y: …"."""
    return OUT / (name.split(":")[0].strip().replace(" ", "_").lower() + suffix)


def table(name, rows, ref_label):
    """Prints and writes rows (label, ours [g], thesis [g] or None, SOE end, note)."""
    ref = next((r for r in rows if r[0] == ref_label), None)
    thesis_ref = ref[2] if ref else None
    print(f"\n{name}")
    print(f"{'strategy':<34} {'ours [g]':>9} {'thesis [g]':>10} {'ours/ref':>9} {'thesis/ref':>10} {'SOE end':>8}  note")
    out = []
    for label, ours, thesis, soe, note in rows:
        rel = f"{100 * ours / ref[1]:.1f} %" if ref else ""
        trel = f"{100 * thesis / thesis_ref:.1f} %" if thesis and thesis_ref else ""
        th = f"{thesis:.0f}" if thesis else "–"
        print(f"{label:<34} {ours:>9.1f} {th:>10} {rel:>9} {trel:>10} {100 * soe:>7.2f}%  {note}")
        out.append({"strategy": label, "fuel_g": round(ours, 3), "thesis_g": thesis or "",
                    "relative_pct": rel.replace(" %", ""), "thesis_relative_pct": trel.replace(" %", ""),
                    "soe_end": round(soe, 5), "note": note})
    path = out_file(name, ".csv")
    write_csv(path, out)
    print(f"({ref_label} = 100 %; {path.relative_to(ROOT)})")


def plot(name, traces):
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    first = next(iter(traces.values()))
    ax[0].plot(first["t"], [x * 3.6 for x in first["v"]], color="k")
    ax[0].set_ylabel("speed [km/h]")
    for k, (label, tr) in enumerate(traces.items()):
        ax[1].plot(tr["t"], [x * 100 for x in tr["SOE"]], label=label, color=f"C{k}")
        if "SOE_ref" in tr:
            ax[1].plot(tr["t"], [x * 100 for x in tr["SOE_ref"]], "--", label="SOE_ref (e-horizon)", color=f"C{k}")
        if any(tr["lambda_used"]):
            ax[2].plot(tr["t"], [x * 1e6 for x in tr["lambda_used"]], label=label, color=f"C{k}")
    ax[1].set_ylabel("SOE [%]")
    ax[1].legend()
    ax[2].set_ylabel("λ [g/MJ]")
    ax[2].legend()
    ax[-1].set_xlabel("time [s]")
    for a in ax:
        a.grid(True)
    fig.suptitle(name)
    fig.tight_layout()
    path = out_file(name, ".png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print(f"plot: {path.relative_to(ROOT)}")


def hev_study(vehicle, name, thesis, dp_w, extra=()):
    """Baseline (unless thesis has none), DP, λ*, PI; `thesis` maps row labels to grams."""
    rows, traces = [], {}
    if "BL" in thesis:
        bl, _ = run_system(vehicle, "baseline", callbacks=quiet_callbacks())
        rows.append(("BL (baseline)", bl["m_fuel"], thesis["BL"], bl["SOE"], ""))
    dp, traces["DP"] = dp_run(vehicle, dp_w)
    rows.append((f"DP ({dp_w:g} W grid)", dp["m_fuel"], thesis["DP"], dp["SOE"],
                 f"powernet dp: {dp['dp_fuel']:.2f} g"))
    st, traces["λ*"] = star_run(vehicle)
    rows.append(("ECMS, λ* fixed", st["star_fuel"], thesis["λ*"], 0.75,
                 f"λ* = {st['lambda_star']:.4e} g/J, interpolated to ΔE_s = 0"))
    pi, traces["PI"] = run_system(vehicle, "ecms_pi", callbacks=quiet_callbacks(), record=RECORD)
    rows.append(("ECMS, PI estimate of λ (corrected)", pi["m_fuel_corrected"], thesis["PI"], pi["SOE"],
                 f"uncorrected {pi['m_fuel']:.1f} g, mean λ {pi['lambda_mean']:.3e} g/J"))
    for label, start, key in extra:
        r, _ = star_run(vehicle, **start)
        rows.append((label, r["star_fuel"], thesis[key], 0.75, "λ* fixed"))
    table(name, rows, "BL (baseline)" if "BL" in thesis else f"DP ({dp_w:g} W grid)")
    plot(name, traces)
    return rows, traces


def plot_operating_points(vehicle, name, trace):
    """Engine operating points of a run over the efficiency map with the
    e-line (thesis Fig. 4.4); the map from `powernet map`."""
    d = OUT / f"map_{CLASS[vehicle]}"
    subprocess.run([str(release_binary("powernet")), "map", "--class", CLASS[vehicle], "--out", str(d)], check=True,
                   capture_output=True)
    with open(d / "engine_map.csv") as f:
        grid = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    with open(d / "eline.csv") as f:
        eline = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    pts = [r for r in grid if r["tau_nm"] <= r["tau_max_nm"] + 1e-9 and r["tau_nm"] > 0]
    rpm = 30 / 3.141592653589793
    fig, ax = plt.subplots(figsize=(8, 5))
    cs = ax.tricontour([r["omega_rad_s"] * rpm for r in pts], [r["tau_nm"] for r in pts],
                       [100 * r["efficiency"] for r in pts], levels=[10, 15, 20, 25, 28, 30, 32, 34, 35, 36],
                       cmap="viridis", linewidths=0.8)
    ax.clabel(cs, fmt="%g %%", fontsize=7)
    speeds = sorted({r["omega_rad_s"] for r in grid})
    tmax = {r["omega_rad_s"]: r["tau_max_nm"] for r in grid}
    ax.plot([w * rpm for w in speeds], [tmax[w] for w in speeds], "k-", label="maximum torque")
    ax.plot([r["omega_rad_s"] * rpm for r in eline], [r["tau_nm"] for r in eline], "r-", lw=1.5, label="e-line")
    on = [i for i, x in enumerate(trace["engine_running"]) if x]
    ax.plot([trace["w_m"][i] * rpm for i in on], [trace["tau_m"][i] for i in on], "b.", ms=3,
            label="operating points")
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("engine torque [N·m]")
    ax.legend(loc="lower right")
    ax.grid(True)
    fig.suptitle(name)
    fig.tight_layout()
    path = OUT / "fig_4.4.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print(f"plot: {path.relative_to(ROOT)}")


def city_extra(trace, total):
    """Fuel [g] and distance [km] of the city (0–780 s) and extra-urban parts
    (the trace holds each step's start; `total` is the run's fuel)."""
    t, fuel, v = trace["t"], trace["m_fuel"], trace["v"]
    k = next(i for i, x in enumerate(t) if x >= T_CITY)
    d_city = sum(v[:k]) / 1000.0
    d_extra = sum(v[k:]) / 1000.0
    return fuel[k], total - fuel[k], d_city, d_extra


def phev_table_4_4(dp_w):
    bl, bl_tr = run_system("ParallelHev", "baseline", callbacks=quiet_callbacks(), record=RECORD)
    dp, dp_tr = dp_run("ParallelHev", dp_w)
    thesis = {"S1 (BL)": (279, 69.3, 298, 42.9), "S2 (DP)": (119, 29.5, 318, 45.7)}
    print("\nTable 4.4: P-HEV fuel on the city (0–780 s) and extra-urban (780–1180 s) parts")
    print(f"{'':<10} {'city [g]':>9} {'thesis':>7} {'[g/km]':>7} {'thesis':>7} {'extra [g]':>10} {'thesis':>7} {'[g/km]':>7} {'thesis':>7}")
    for label, r, tr in [("S1 (BL)", bl, bl_tr), ("S2 (DP)", dp, dp_tr)]:
        fc, fe, dc, de = city_extra(tr, r["m_fuel"])
        th = thesis[label]
        print(f"{label:<10} {fc:>9.1f} {th[0]:>7} {fc / dc:>7.1f} {th[1]:>7} {fe:>10.1f} {th[2]:>7} {fe / de:>7.1f} {th[3]:>7}")


def qp_cli(*args):
    """`powernet qp …`: rows (N_p or "cycle", fuel [g], SOE end)."""
    text = subprocess.run([str(release_binary("powernet")), "qp", *args], check=True, capture_output=True,
                          text=True).stdout
    rows = []
    for line in text.strip().splitlines()[2:]:
        f = line.split()
        rows.append((f[0], float(f[1]), float(f[3].rstrip("%")) / 100.0))
    return rows


def conv_study(horizons):
    """Table 6.2 (simulation, hot start) and Fig. 6.5 (fuel against the MPC horizon)."""
    pdm_plant = {"P_L_base": 470.0}
    rows = []
    bl, _ = run_system("Conventional", "baseline", callbacks=quiet_callbacks())
    rows.append(("BL", bl["m_fuel"], 59.61, bl["SOE"], ""))
    (_, qp_fuel, qp_soe), = qp_cli()
    rows.append(("PSM MPC (QP over the cycle)", qp_fuel, 58.70, qp_soe, "powernet qp"))
    pi, _ = run_system("Conventional", "ecms_pi", callbacks=quiet_callbacks())
    rows.append(("PSM on-line (ECMS, PI)", pi["m_fuel"], 58.73, pi["SOE"],
                 f"corrected {pi['m_fuel_corrected']:.1f} g"))
    bl250, _ = run_system("Conventional", "baseline", plant_start=pdm_plant, controller_start=pdm_plant,
                          callbacks=quiet_callbacks())
    rows.append(("BL + 250 W", bl250["m_fuel"], 61.09, bl250["SOE"], ""))
    (_, pdm_fuel, pdm_soe), = qp_cli("--pdm", "250")
    rows.append(("PDM MPC (QP over the cycle)", pdm_fuel, 60.42, pdm_soe, "powernet qp --pdm 250"))
    pdm, _ = run_system("Conventional", "ecms_pi", plant_start={**pdm_plant, "flexible_loads": True},
                        controller_start={**pdm_plant, "pdm_extra_load": 250.0}, callbacks=quiet_callbacks())
    rows.append(("PDM on-line (ECMS, PI)", pdm["m_fuel"], 60.42, pdm["SOE"],
                 f"corrected {pdm['m_fuel_corrected']:.1f} g"))
    km = drive_cycle(FMU_DIR / "DriveCycle.fmu", "NEDC").distance / 1e3
    print("\nTable 6.2: conventional vehicle on the NEDC (thesis in g/km; saving against BL, PDM against BL + 250 W)")
    print(f"{'strategy':<30} {'ours [g]':>9} {'[g/km]':>7} {'thesis':>7} {'saving':>7} {'thesis':>7} {'SOE end':>8}  note")
    out = []
    for label, fuel, thesis, soe, note in rows:
        ref, tref = (bl250["m_fuel"], 61.09) if "250" in label or "PDM" in label else (bl["m_fuel"], 59.61)
        saving = 100 * (1 - fuel / ref)
        tsaving = 100 * (1 - thesis / tref)
        print(f"{label:<30} {fuel:>9.1f} {fuel / km:>7.2f} {thesis:>7.2f} {saving:>6.2f}% {tsaving:>6.1f}% {100 * soe:>7.2f}%  {note}")
        out.append({"strategy": label, "fuel_g": round(fuel, 3), "fuel_g_per_km": round(fuel / km, 3),
                    "thesis_g_per_km": thesis, "saving_pct": round(saving, 3), "thesis_saving_pct": round(tsaving, 2),
                    "soe_end": round(soe, 5), "note": note})
    write_csv(OUT / "table_6.2.csv", out)
    print(f"({(OUT / 'table_6.2.csv').relative_to(ROOT)})")
    # Fig. 6.5: MPC horizons.
    psm, pdm_h = [], []
    hs = horizons.split(",")
    for k, n in enumerate(hs):
        end = "" if sys.stderr.isatty() else "\n"
        print(f"\r  Fig. 6.5, MPC: horizon {k + 1}/{len(hs)} (N_p = {n})   ", end=end, file=sys.stderr, flush=True)
        psm += qp_cli("--horizon", n)
        pdm_h += qp_cli("--horizon", n, "--pdm", "250")
    print(file=sys.stderr)
    print("\nFig. 6.5: fuel saving of MPC against the prediction horizon")
    print(f"{'N_p':>6} {'PSM [g]':>9} {'saving':>7} {'PDM [g]':>9} {'saving':>7}")
    with open(OUT / "fig_6.5.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["N_p", "psm_fuel_g", "psm_saving_pct", "pdm_fuel_g", "pdm_saving_pct"])
        for (n, fa, _), (_, fb, _) in zip(psm, pdm_h):
            sa, sb = 100 * (1 - fa / bl["m_fuel"]), 100 * (1 - fb / bl250["m_fuel"])
            print(f"{n:>6} {fa:>9.2f} {sa:>6.2f}% {fb:>9.2f} {sb:>6.2f}%")
            w.writerow([n, fa, round(sa, 4), fb, round(sb, 4)])
    fig, ax = plt.subplots(figsize=(7, 4))
    ns = [int(r[0]) for r in psm]
    ax.semilogx(ns, [100 * (1 - r[1] / bl["m_fuel"]) for r in psm], "o-", label="PSM")
    ax.semilogx(ns, [100 * (1 - r[1] / bl250["m_fuel"]) for r in pdm_h], "s-", label="PDM")
    ax.set_xlabel("prediction horizon N_p [periods of 1 s]")
    ax.set_ylabel("fuel saving [%]")
    ax.grid(True, which="both")
    ax.legend()
    fig.suptitle("Fig. 6.5: MPC on the NEDC, conventional vehicle")
    fig.tight_layout()
    fig.savefig(OUT / "fig_6.5.png", dpi=90)
    plt.close(fig)
    print(f"plot: {(OUT / 'fig_6.5.png').relative_to(ROOT)}")


def conv_dynamic_study():
    """Table 6.2's strategies on ConventionalPlant and on ConventionalDynamicPlant
    (the forward plant with its VRLA battery), the QP schedules of `powernet qp`
    replayed on both, beside the thesis' CarSim savings (6.3: PSM 1.5 %, PDM 1.1 %)."""
    psm_csv, pdm_csv = OUT / "qp_psm.csv", OUT / "qp_pdm.csv"
    for path, args in [(psm_csv, []), (pdm_csv, ["--pdm", "250"])]:
        subprocess.run([str(release_binary("powernet")), "qp", *args, "--schedule-out", str(path)], check=True,
                       capture_output=True)
    pdm_plant = {"P_L_base": 470.0}
    flex = {**pdm_plant, "flexible_loads": True}
    cases = [  # label, strategy, plant start, controller start, reference row
        ("BL", "baseline", {}, {}, None),
        ("PSM on-line (ECMS, PI)", "ecms_pi", {}, {}, "BL"),
        ("PSM, QP schedule replayed", "schedule", {}, {"schedule_file": str(psm_csv.resolve())}, "BL"),
        ("BL + 250 W", "baseline", pdm_plant, pdm_plant, None),
        ("PDM on-line (ECMS, PI)", "ecms_pi", flex, {**pdm_plant, "pdm_extra_load": 250.0}, "BL + 250 W"),
        ("PDM, QP schedule replayed", "schedule", flex, {"schedule_file": str(pdm_csv.resolve())}, "BL + 250 W"),
    ]
    thesis = {"PSM on-line (ECMS, PI)": 1.5, "PDM on-line (ECMS, PI)": 1.1}
    res = {}
    for plant in ["ConventionalPlant", "ConventionalDynamicPlant"]:
        for label, strategy, ps, cs, _ in cases:
            r, _ = run_system("Conventional", strategy, plant=plant, plant_start=ps, controller_start=cs,
                              callbacks=quiet_callbacks())
            res[plant, label] = r
    print("\nTable 6.2 on both plants: conventional vehicle, NEDC, h = 1 s (saving against BL, PDM against "
          "BL + 250 W; fuel corrected to SOE(0) with the mean λ where the controller has one)")
    print(f"{'strategy':<28} {'quasi-static [g]':>16} {'saving':>7} {'dynamic [g]':>12} {'saving':>7} "
          f"{'CarSim':>7} {'SOE end (qs / dyn)':>19} {'clamps':>6}")
    out = []
    for label, _, _, _, ref in cases:
        row = {"strategy": label}
        cells = []
        for plant, tag in [("ConventionalPlant", "qs"), ("ConventionalDynamicPlant", "dyn")]:
            r = res[plant, label]
            fuel = r["m_fuel_corrected"]
            saving = 100 * (1 - fuel / res[plant, ref]["m_fuel_corrected"]) if ref else 0.0
            cells.append((fuel, saving, r["SOE"], r["clamp_count"]))
            row.update({f"{tag}_fuel_g": round(fuel, 3), f"{tag}_saving_pct": round(saving, 3),
                        f"{tag}_soe_end": round(r["SOE"], 5), f"{tag}_clamps": r["clamp_count"]})
        (fq, sq, eq, _), (fd, sd, ed, cd) = cells
        carsim = f"{thesis[label]:.1f}%" if label in thesis else ""
        print(f"{label:<28} {fq:>16.1f} {sq:>6.2f}% {fd:>12.1f} {sd:>6.2f}% {carsim:>7} "
              f"{100 * eq:>8.2f}% / {100 * ed:.2f}% {cd:>6}")
        out.append(row)
    write_csv(OUT / "table_6.2_dynamic.csv", out)
    print(f"({(OUT / 'table_6.2_dynamic.csv').relative_to(ROOT)})")


def mountain_study(dp_w):
    """Table 5.1: the S-HEV on the mountain trip, with and without the e-horizon."""
    vehicle, cycle = "SeriesHev", "mountain_trip"
    rows, traces = [], {}
    bl, _ = run_system(vehicle, "baseline", cycle, callbacks=quiet_callbacks())
    rows.append(("BL (baseline)", bl["m_fuel"], 352, bl["SOE"], ""))
    dp, traces["DP"] = dp_run(vehicle, dp_w, cycle)
    rows.append((f"DP ({dp_w:g} W grid)", dp["m_fuel"], 272, dp["SOE"], f"powernet dp: {dp['dp_fuel']:.2f} g"))
    pi, traces["PI, SOE_ref fixed"] = run_system(vehicle, "ecms_pi", cycle, callbacks=quiet_callbacks(),
                                                  record=RECORD)
    rows.append(("PI, SOE_ref = 75 % (corrected)", pi["m_fuel_corrected"], 276, pi["SOE"],
                 f"uncorrected {pi['m_fuel']:.1f} g"))
    ref_file = OUT / "ehorizon_series_hev_mountain.csv"
    print("  e-horizon …", file=sys.stderr, flush=True)
    plan = subprocess.run([str(release_binary("powernet")), "ehorizon", "--class", "series_hev", "--cycle", "mountain",
                           "--out", str(ref_file)], check=True, capture_output=True, text=True).stdout
    with open(ref_file) as f:
        knots = [(float(r["time_s"]), float(r["SOE_ref"])) for r in csv.DictReader(f)]

    def soe_ref(t):
        for (t0, a), (t1, b) in zip(knots, knots[1:]):
            if t <= t1:
                return a + (b - a) * max(0.0, t - t0) / (t1 - t0)
        return knots[-1][1]

    eh, tr = run_system(vehicle, "ecms_pi", cycle, soe_ref=soe_ref, callbacks=quiet_callbacks(), record=RECORD)
    tr["SOE_ref"] = [soe_ref(t) for t in tr["t"]]
    traces["PI + e-horizon"] = tr
    rows.append(("PI + e-horizon (corrected)", eh["m_fuel_corrected"], 271, eh["SOE"],
                 f"uncorrected {eh['m_fuel']:.1f} g"))
    table("Table 5.1: S-HEV on the mountain trip", rows, "BL (baseline)")
    print("e-horizon plan (powernet ehorizon):")
    print(plan.rstrip())
    plot("Table 5.1: S-HEV on the mountain trip", traces)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study", choices=["nedc_sp", "shev", "phev", "conv", "mountain", "conv_dyn", "all"])
    ap.add_argument("--horizons", default="1,2,5,10,20,50,100,200,500,1181",
                    help="MPC horizons of Fig. 6.5 (study conv)")
    ap.add_argument("--dp", type=float, default=50.0, help="DP input grid [W] (default 50)")
    args = ap.parse_args()
    todo = ["nedc_sp", "shev", "phev", "mountain", "conv", "conv_dyn"] if args.study == "all" else [args.study]
    for s in todo:
        if s == "nedc_sp":
            _, traces = hev_study("PowerSplitHev", "Table 4.5: S/P-HEV on the NEDC",
                                  {"DP": 405, "λ*": 403, "PI": 405}, args.dp)
            plot_operating_points("PowerSplitHev", "Fig. 4.4: S/P-HEV engine operating points, ECMS with λ*",
                                  traces["λ*"])
        elif s == "shev":
            hev_study("SeriesHev", "Table 4.2: S-HEV on the NEDC", {"BL": 582, "DP": 476, "λ*": 472, "PI": 474}, args.dp)
        elif s == "phev":
            hev_study("ParallelHev", "Table 4.3: P-HEV on the NEDC",
                      {"BL": 577, "DP": 436, "λ*": 435, "PI": 441, "BL+R+MO": 486}, args.dp,
                      extra=[("ECMS, only BL+R+MO, λ* fixed", {"bl_r_mo_only": True}, "BL+R+MO")])
            phev_table_4_4(args.dp)
        elif s == "mountain":
            mountain_study(args.dp)
        elif s == "conv":
            conv_study(args.horizons)
        elif s == "conv_dyn":
            conv_dynamic_study()


if __name__ == "__main__":
    main()
