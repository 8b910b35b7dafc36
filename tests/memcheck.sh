#!/usr/bin/env bash
# The FMUs under valgrind memcheck, as a host uses them: 10 000
# instantiate/free cycles of the drive cycle, of each S/P-HEV FMU and of the
# dynamic plant (every 100th one initialised and stepped), then the NEDC
# S/P-HEV system twice,
# compared bit for bit. Fails on any invalid access or on memory lost.
# Needs the FMUs (`cargo fmu`) and valgrind (tests/setup.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --release --quiet -p fmu-master --example memcheck
valgrind --quiet --leak-check=full --show-leak-kinds=definite,indirect \
  --errors-for-leak-kinds=definite,indirect --error-exitcode=3 \
  target/release/examples/memcheck 10000 \
  target/fmu/DriveCycle.fmu target/fmu/PowerSplitHevPlant.fmu target/fmu/PowerSplitHevEm.fmu \
  target/fmu/ConventionalDynamicPlant.fmu \
  target/fmu/PowerSplitHev.ssp
echo "memcheck: no invalid access, no memory lost"
