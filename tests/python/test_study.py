"""The study runner (examples/study.py): the S/P-HEV study of Table 4.5 on a
coarse DP grid, through the FMUs."""

import csv
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_the_nedc_sp_study_prints_and_writes_its_table(fmu_dir):
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "study.py"), "nedc_sp", "--dp", "200"],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    assert "Table 4.5" in out and "403" in out, out
    with open(ROOT / "target" / "study" / "table_4.5.csv") as f:
        rows = {r["strategy"]: r for r in csv.DictReader(f)}
    dp = float(rows["DP (200 W grid)"]["fuel_g"])
    star = float(rows["ECMS, λ* fixed"]["fuel_g"])
    pi = float(rows["ECMS, PI estimate of λ (corrected)"]["fuel_g"])
    # SPEC §4: λ* within about 1 % of DP; the DP ends charge-sustaining.
    assert abs(star / dp - 1.0) <= 0.01, (star, dp)
    assert float(rows["DP (200 W grid)"]["soe_end"]) >= 0.75 - 1e-6
    assert dp <= pi
    assert (ROOT / "target" / "study" / "table_4.5.png").stat().st_size > 10_000


def test_the_conventional_study_orders_the_strategies(fmu_dir):
    """Table 6.2 and a short Fig. 6.5: the QP over the cycle uses less fuel
    than the baseline and than MPC with a one-period horizon, which is
    nearly the baseline (the end point at each horizon's end)."""
    subprocess.run([sys.executable, str(ROOT / "examples" / "study.py"), "conv", "--horizons", "1,20"],
                   check=True, capture_output=True, text=True, cwd=ROOT)
    with open(ROOT / "target" / "study" / "table_6.2.csv") as f:
        rows = {r["strategy"]: r for r in csv.DictReader(f)}
    fuel = {k: float(r["fuel_g"]) for k, r in rows.items()}
    assert fuel["PSM MPC (QP over the cycle)"] < fuel["BL"]
    assert fuel["PDM MPC (QP over the cycle)"] < fuel["BL + 250 W"]
    assert abs(float(rows["PSM MPC (QP over the cycle)"]["soe_end"]) - 0.75) < 0.002
    with open(ROOT / "target" / "study" / "fig_6.5.csv") as f:
        fig = list(csv.DictReader(f))
    n1, n20 = (float(r["psm_fuel_g"]) for r in fig)
    assert fuel["PSM MPC (QP over the cycle)"] <= n20 <= n1 <= fuel["BL"] + 1e-6


def test_the_e_horizon_beats_the_fixed_reference_on_the_mountain_trip(fmu_dir):
    """Table 5.1: with the e-horizon's SOE_ref the PI strategy uses less
    fuel than with SOE_ref fixed, and the DP is the lowest (SPEC §4)."""
    subprocess.run([sys.executable, str(ROOT / "examples" / "study.py"), "mountain", "--dp", "200"],
                   check=True, capture_output=True, text=True, cwd=ROOT)
    with open(ROOT / "target" / "study" / "table_5.1.csv") as f:
        rows = {r["strategy"]: r for r in csv.DictReader(f)}
    fuel = {k: float(r["fuel_g"]) for k, r in rows.items()}
    bl, dp = fuel["BL (baseline)"], fuel["DP (200 W grid)"]
    fixed, eh = fuel["PI, SOE_ref = 75 % (corrected)"], fuel["PI + e-horizon (corrected)"]
    assert dp < eh < fixed < bl, fuel
    assert abs(float(rows["PI + e-horizon (corrected)"]["soe_end"]) - 0.75) < 0.02
