#!/usr/bin/env bash
# Fuzzes the cycle CSV reader, the FMU-state format and the SSP
# system-description reader with cargo fuzz (libFuzzer, nightly toolchain),
# each for SECONDS (default 60). Installs cargo-fuzz where it is missing.
# The corpora grow in tests/fuzz/corpus/ (not versioned); a crash leaves its
# input in tests/fuzz/artifacts/ and fails the script.
#   bash tests/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-60}"

if ! cargo +nightly --version >/dev/null 2>&1; then
    echo "fuzz: cargo fuzz needs the nightly toolchain (rustup toolchain install nightly)" >&2
    exit 1
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz: installing cargo-fuzz" >&2
    cargo install --locked --quiet cargo-fuzz
fi
for target in cycle_csv fmu_state system_description; do
    mkdir -p "tests/fuzz/corpus/$target"
    echo "fuzz: $target for ${SECONDS_EACH} s" >&2
    log="tests/fuzz/$target.log"
    if ! cargo +nightly fuzz run --fuzz-dir tests/fuzz "$target" "tests/fuzz/corpus/$target" \
        -- -max_total_time="$SECONDS_EACH" -max_len=4096 -print_final_stats=1 >"$log" 2>&1; then
        tail -40 "$log" >&2
        echo "fuzz: $target failed; crashing inputs in tests/fuzz/artifacts/$target/" >&2
        exit 1
    fi
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb|Done" "$log" | sed "s/^/  $target: /" >&2
done
echo "fuzz: no crash"
