#!/usr/bin/env bash
# The main job: set-up, build every FMU into target/fmu/, play the built-in
# driving cycles, the plant baselines and the strategies, and run the NEDC
# S/P-HEV study with its table.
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
echo "The S/P-HEV study on the NEDC (thesis Table 4.5): DP, ECMS with lambda*, ECMS with the PI estimate, through the FMUs:"
.venv/bin/python examples/study.py nedc_sp
