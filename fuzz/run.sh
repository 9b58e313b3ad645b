#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ and runs each for FUZZ_SECONDS (default 60) seconds, two
# at a time, from a seed corpus made of the repository's presets and examples; exits 1 if any
# target finds a crash (its input is then in fuzz/artifacts/<target>/, the log in fuzz/logs/).
# See docs/fuzzing.md.
#
# This is what `cargo fuzz build -s none` and `cargo fuzz run -s none` do, without installing
# cargo-fuzz: the coverage instrumentation is a set of rustc flags, libfuzzer-sys (a dependency
# of fuzz/) builds libFuzzer and links it with each target, and the targets are plain binaries
# that take libFuzzer's options. No sanitizer: the code under test is safe Rust, and what the
# targets look for is a panic, an abort, a stack overflow or a run-away allocation, which
# libFuzzer catches on its own.
#
# Environment: FUZZ_SECONDS (time per target), FUZZ_RUNS (if set, executions per target instead
# of a time), FUZZ_JOBS (targets at a time, default 2), FUZZ_TARGETS (default all four),
# FUZZ_ARGS (more libFuzzer options, after the script's own, which they override).
set -euo pipefail
cd "$(dirname "$0")"
seconds="${FUZZ_SECONDS:-60}"
jobs="${FUZZ_JOBS:-2}"
read -r -a targets <<<"${FUZZ_TARGETS:-scenario urdf graph expression}"

# The nightly toolchain, as cargo-fuzz uses; installed if missing (about 12 s), stable if it
# cannot be (none of the flags below needs nightly).
toolchain=nightly
if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    rustup toolchain install nightly --profile minimal >/dev/null 2>&1 || toolchain=stable
fi
triple="$(rustup run "$toolchain" rustc -vV | sed -n 's/^host: //p')"
echo "fuzz: $(rustup run "$toolchain" rustc --version)"

python3 seed-corpus.py

# cargo-fuzz's flags for `-s none` (release build with debug assertions and overflow checks).
# `--target` keeps them away from build scripts, which are not linked with libFuzzer.
RUSTFLAGS="-Cpasses=sancov-module \
-Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
-Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares \
-Cllvm-args=-sanitizer-coverage-stack-depth \
-Cllvm-args=-simplifycfg-branch-fold-threshold=0 \
--cfg fuzzing -Cdebug-assertions" \
    cargo "+$toolchain" build --release --manifest-path Cargo.toml --target "$triple" \
    --target-dir target --bins
bin="target/$triple/release"

mkdir -p logs
run_target() {
    local t="$1" budget
    if [[ -n "${FUZZ_RUNS:-}" ]]; then
        budget="-runs=$FUZZ_RUNS"
    else
        budget="-max_total_time=$seconds"
    fi
    mkdir -p "artifacts/$t" "corpus/$t"
    # -rss_limit_mb: an input that makes a reader allocate past 2 GB is a finding too.
    "$bin/$t" "corpus/$t" "$budget" -rss_limit_mb=2048 -timeout=30 \
        -artifact_prefix="artifacts/$t/" -print_final_stats=1 ${FUZZ_ARGS:-} >"logs/$t.log" 2>&1
}
status=0
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
    pids=()
    for t in "${targets[@]:i:jobs}"; do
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
    runs=$(grep -oE 'number_of_executed_units: *[0-9]+' "logs/$t.log" | grep -oE '[0-9]+$' || echo "?")
    secs=$(grep -oE 'average_exec_per_sec: *[0-9]+' "logs/$t.log" | grep -oE '[0-9]+$' || echo "?")
    echo "fuzz $t: $runs executions ($secs per second)"
done
exit "$status"
