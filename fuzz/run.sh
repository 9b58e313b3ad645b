#!/usr/bin/env bash
# Runs every fuzz target for FUZZ_SECONDS (default 60) seconds, two at a time, from a seed corpus
# made from the repository's presets and examples; fails if any target finds a crash (its input
# is then in fuzz/artifacts/<target>/). Installs a nightly toolchain and cargo-fuzz if missing.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${FUZZ_SECONDS:-60}"
targets=(scenario urdf graph expression)
rustup toolchain install nightly --profile minimal >/dev/null 2>&1 || true
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
python3 seed-corpus.py
# -s none: no sanitizer (the targets are safe Rust; panics and aborts are what is caught).
# Without -O the build keeps debug assertions and overflow checks.
cargo +nightly fuzz build -s none
mkdir -p logs
run_target() {
    cargo +nightly fuzz run -s none "$1" -- -max_total_time="$seconds" -print_final_stats=1 \
        >"logs/$1.log" 2>&1
}
status=0
for ((i = 0; i < ${#targets[@]}; i += 2)); do
    pids=()
    for t in "${targets[@]:i:2}"; do
        run_target "$t" &
        pids+=("$!:$t")
    done
    for entry in "${pids[@]}"; do
        if ! wait "${entry%%:*}"; then
            echo "fuzz target ${entry#*:} failed: see fuzz/logs/${entry#*:}.log" >&2
            tail -n 40 "logs/${entry#*:}.log" >&2
            status=1
        fi
    done
done
for t in "${targets[@]}"; do
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "logs/$t.log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz $t: $runs executions in ${seconds} s"
done
exit "$status"
