#!/usr/bin/env bash
# Runs each fuzz target for SECONDS (default 60) and prints the executions it reached; exits
# non-zero if a target finds a crash, a hang (an input running over 10 s) or a leak. Installs
# cargo-fuzz if it is missing. Needs the nightly toolchain (libFuzzer and AddressSanitizer).
#
#   fuzz/run.sh 60
#
# The corpus grows in fuzz/corpus/<target>, crashing inputs land in fuzz/artifacts/<target>;
# inputs that once failed are kept in fuzz/regressions/<target> and run first.
#
# Strict: a model panic on a crafted FMU state fails the run like any other panic (the harness's
# default; FUZZ_STRICT=0 only notes it, for exploring by hand).
set -euo pipefail
export FUZZ_STRICT="${FUZZ_STRICT:-1}"

duration="${1:-60}"
case "$duration" in
    '' | *[!0-9]*) echo "usage: $0 SECONDS" >&2; exit 2 ;;
esac
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
# libFuzzer needs unstable compiler flags: the nightly toolchain where there is one, else the
# installed toolchain with RUSTC_BOOTSTRAP=1.
toolchain=("+${FUZZ_TOOLCHAIN:-nightly}")
if ! cargo "${toolchain[@]}" --version >/dev/null 2>&1; then
    echo "==> no ${toolchain[0]#+} toolchain: using $(rustc --version) with RUSTC_BOOTSTRAP=1"
    toolchain=()
    export RUSTC_BOOTSTRAP=1
fi

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "==> installing cargo-fuzz"
    cargo install cargo-fuzz --locked
fi

# Beside the main build when CARGO_TARGET_DIR is set, else in fuzz/target.
target_dir=()
if [ -n "${CARGO_TARGET_DIR:-}" ]; then
    target_dir=(--target-dir "$CARGO_TARGET_DIR/fuzz")
fi

echo "==> building the fuzz targets (FUZZ_STRICT=$FUZZ_STRICT)"
cargo "${toolchain[@]}" fuzz build "${target_dir[@]}"

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
failed=0
for target in fmi2_call_sequence fmi2_me_call_sequence fmi2_deserialize fmi3_call_sequence fmi3_me_call_sequence fmi3_deserialize; do
    # Inputs that once failed, kept in regressions/<target>: each is run once first, with a
    # minute for each (a hang is still one: the plant's refused step of a million internal steps
    # takes seconds under AddressSanitizer, over 10 s on a loaded machine).
    regressions=(regressions/"$target"/*)
    if [ -e "${regressions[0]}" ]; then
        echo "==> $target on its ${#regressions[@]} regression input(s)"
        if ! cargo "${toolchain[@]}" fuzz run "${target_dir[@]}" "$target" "${regressions[@]}" -- \
            -timeout=60 >"$log" 2>&1; then
            echo "$target: a regression input FAILED"
            grep -v '^#[0-9]' "$log" | tail -n 60
            failed=1
        fi
    fi
    echo "==> fuzzing $target for $duration s"
    if cargo "${toolchain[@]}" fuzz run "${target_dir[@]}" "$target" -- \
        -max_total_time="$duration" -timeout=10 -print_final_stats=1 >"$log" 2>&1; then
        result="no crash"
    else
        result="FAILED"
        failed=1
    fi
    runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
    echo "$target: ${runs:-?} executions in $duration s, $result"
    # With FUZZ_STRICT=0: the layer's guard catching a model panic on a crafted state (see
    # src/model_panic.rs).
    grep '^note: ' "$log" || true
    if [ "$result" = FAILED ]; then
        grep -v '^#[0-9]' "$log" | tail -n 60
    fi
done
exit "$failed"
