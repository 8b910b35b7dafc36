#!/usr/bin/env bash
# Every test of the project, from a fresh clone: set-up, the FMUs, the Rust
# tests (unit, and integration through the `fmi` crate importer and the
# project's master), the FMUs under valgrind, a short fuzzing run, and the
# Python tests that drive the packaged FMUs with fmpy.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tests/setup.sh
cargo fmu
cargo test --workspace --quiet
# In release: the closed loops over the parameter space (2000 of them) and
# the battery's quadratic losses through every tool.
cargo test --release --quiet -p powernet --test closed_loop --test beta -- --include-ignored --nocapture
bash tests/memcheck.sh
# A short fuzzing run of the three readers (cargo fuzz needs the nightly
# toolchain; `bash tests/fuzz.sh 600` fuzzes longer).
if cargo +nightly --version >/dev/null 2>&1; then
    bash tests/fuzz.sh 10
else
    echo "fuzz: SKIPPED, no nightly toolchain on this machine" >&2
fi
FMU_DIR="$PWD/target/fmu" .venv/bin/python -m pytest -q tests/python
