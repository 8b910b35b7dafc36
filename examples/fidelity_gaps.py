"""The gap between each class' dynamic (forward) plant and its quasi-static
plant, split into the plant's own and what ECMS + PI adds to it (README,
"Across fidelity"; docs/dynamic.md).

Runs `fmu-master swap` for every class on both plants (NEDC, WLTC class 3b,
FTP-75; baseline and ECMS + PI, 1 s steps; `--set` options are passed on to
every swap, e.g. ``--set controller.start_penalty=0.3``) and prints per class
and cycle:

* the baseline's gap, dynamic against quasi-static fuel, each corrected to
  the initial SOE at ECMS + PI's mean λ of that class and cycle
  (``m − λ̄·ΔSOE·E_cap``; the baseline reports no λ of its own): the
  physics the quasi-static model leaves out, which no strategy escapes;
* ECMS + PI's gap on its own corrected fuel (the swap's ``corr.`` column);
* their difference: what the controller adds on the richer plant.

    .venv/bin/python examples/fidelity_gaps.py [--set controller.start_penalty=0.3]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from powernet_fmu import FMU_DIR, release_binary  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CLASSES = ("Conventional", "SeriesHev", "ParallelHev", "PowerSplitHev")
CYCLES = ("NEDC", "WLTC", "FTP-75")


def e_cap(cls: str) -> float:
    """The class' battery capacity E_cap [J] (its plant's default)."""
    text = (REPO / "modelDescription" / f"{cls}Plant.xml").read_text()
    return float(re.search(r'name="E_cap".*?start="([^"]+)"', text, re.S).group(1))


def swap(cls: str, extra: list[str]) -> dict[tuple[str, str, str], tuple[float, float | None, float]]:
    """(plant, cycle, strategy) -> (fuel [g], corrected fuel [g] or None, ΔSOE [-])."""
    fmu = Path(FMU_DIR)
    out = subprocess.run(
        [str(release_binary("fmu-master")), "swap", "--controllers", str(fmu / f"{cls}Em.fmu"),
         "--plants", f"{fmu / f'{cls}Plant.fmu'},{fmu / f'{cls}DynamicPlant.fmu'}",
         "--cycles", ",".join(CYCLES), "--strategies", "baseline,ecms_pi", *extra],
        check=True, capture_output=True, text=True).stdout
    rows = {}
    for line in out.splitlines()[1:]:
        r = line.split()
        rows[r[1], r[2], r[3]] = (float(r[4]), None if r[5] == "–" else float(r[5]),
                                  float(r[8].rstrip("%")) / 100)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--set", action="append", default=[], help="passed on to fmu-master swap")
    extra = [x for s in ap.parse_args().set for x in ("--set", s)]
    print(f"{'class':<14} {'cycle':<7} {'baseline gap':>13} {'ECMS+PI gap':>12} {'added':>7}")
    for cls in CLASSES:
        rows, cap = swap(cls, extra), e_cap(cls)
        plants = (f"{cls}Plant", f"{cls}DynamicPlant")
        for cyc in CYCLES:
            # ECMS + PI's mean λ on each plant from its correction, averaged.
            lams = []
            for p in plants:
                fuel, corr, dsoe = rows[p, cyc, "ecms_pi"]
                if corr is not None and abs(dsoe) > 1e-6:
                    lams.append((fuel - corr) / (dsoe * cap))
            lam = sum(lams) / len(lams) if lams else 0.0
            bl = [rows[p, cyc, "baseline"][0] - lam * rows[p, cyc, "baseline"][2] * cap for p in plants]
            em = [rows[p, cyc, "ecms_pi"][1] or rows[p, cyc, "ecms_pi"][0] for p in plants]
            g_bl, g_em = bl[1] / bl[0] - 1, em[1] / em[0] - 1
            print(f"{cls:<14} {cyc:<7} {100 * g_bl:>+12.1f}% {100 * g_em:>+11.1f}% {100 * (g_em - g_bl):>+6.1f}%")


if __name__ == "__main__":
    main()
