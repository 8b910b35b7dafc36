#!/usr/bin/env bash
# The main job: set-up, build every FMU into target/fmu/, then play the
# built-in driving cycles through the DriveCycle FMU with fmpy.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tests/setup.sh
cargo fmu
.venv/bin/python examples/drive_cycles.py "$@"
echo
.venv/bin/python examples/plant_baselines.py
echo
echo "Strategies on the NEDC (baseline, ECMS with lambda*, ECMS with the PI estimate), h = 1 s:"
cargo run --quiet --release -p powernet --example nedc_strategies
echo
echo "Dynamic programming, S/P-HEV on the NEDC (input grid 10 W, state grid 1 kJ, all cores):"
cargo run --quiet --release -p powernet --bin powernet -- dp --class power_split_hev --dp 10
