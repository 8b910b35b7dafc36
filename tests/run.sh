#!/usr/bin/env bash
# Every test of the project, from a fresh clone: set-up, the FMUs, the Rust
# tests (unit, and integration through the `fmi` crate importer and the
# project's master), the FMUs under valgrind, and the Python tests that drive
# the packaged FMUs with fmpy.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tests/setup.sh
cargo fmu
cargo test --workspace --quiet
bash tests/memcheck.sh
FMU_DIR="$PWD/target/fmu" .venv/bin/python -m pytest -q tests/python
