"""The S/P-HEV on the NEDC through fmpy: PowerSplitHevEm (ECMS with the PI
estimate of lambda) driving PowerSplitHevPlant, with a plot of speed, SOE,
lambda and engine power (target/power_split_nedc.png).

    .venv/bin/python examples/power_split_nedc.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from powernet_fmu import ROOT, quiet_callbacks, run_system  # noqa: E402

r, tr = run_system("PowerSplitHev", "ecms_pi", "NEDC", 1.0, callbacks=quiet_callbacks(),
                   record=["v", "SOE", "lambda_used", "P_m"])
print(f"fuel {r['m_fuel']:.1f} g, SOE end {r['SOE'] * 100:.1f} %, corrected {r['m_fuel_corrected']:.1f} g")

fig, ax = plt.subplots(4, 1, sharex=True, figsize=(9, 8))
for a, key, scale, label in zip(ax, ["v", "SOE", "lambda_used", "P_m"], [3.6, 100, 1e6, 1e-3],
                                ["speed [km/h]", "SOE [%]", "λ [g/MJ]", "engine power [kW]"]):
    a.plot(tr["t"], [x * scale for x in tr[key]])
    a.set_ylabel(label)
    a.grid(True)
ax[-1].set_xlabel("time [s]")
fig.tight_layout()
out = ROOT / "target" / "power_split_nedc.png"
fig.savefig(out, dpi=90)
print(f"plot: {out}")
