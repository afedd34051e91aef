#!/usr/bin/env bash
# All tests: formatting and lints, the FMUs built for every platform, the Rust tests, valgrind
# memcheck (instance life cycles, library loads and unloads) and the 1000-instance check on both
# FMUs of both FMI versions (as Co-Simulation, and as Model Exchange where an FMU declares it), a short fuzzing run, the Windows host's tests under Wine, the host
# built for aarch64 Linux, `fmpy validate`, and the pytest suite (fmpy, the libraries of every
# platform read back, the closed loop under Wine and under QEMU on aarch64), after the release
# (linux64) and its reproducibility check.
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"
ensure_libclang
step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings
# The FMUs first: the Rust tests of the native hosts load the packaged FMUs.
build_fmus
# Right after the build, while the tree has nothing but what is committed (the FMUs name the
# commit, and the clone has only that); tests/test_release.py checks the release of this checkout.
step "the release, linux64 (packaging --dist), and the same built again from a clone at another path"
RELEASE_WORK="${CARGO_TARGET_DIR:-$ROOT/target}/reproducible"
bash "$ROOT/packaging/reproducible.sh" "$RELEASE_WORK" linux64
DUALARM_RELEASE_DIR="$(ls -d "$RELEASE_WORK"/a/dual-arm-fmus-*)"
export DUALARM_RELEASE_DIR
step "cargo test"
cargo test --workspace --release

cargo build --release --quiet -p fmu-host --bins
HOST_BIN="${CARGO_TARGET_DIR:-$ROOT/target}/release"
command -v valgrind >/dev/null || { apt-get update -qq && apt-get install -y -qq valgrind >/dev/null; }
# Memcheck that fails the run on any error or on memory lost for good.
memcheck() {
    valgrind --quiet --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=1 "$@"
}
# Both FMI versions' FMUs, each in its folder of the FMU root (facts.toml's [fmi.2] and [fmi.3] dir).
FMI2_FMU_DIR="$("$PY" -c 'from dualarm import facts; print(facts.fmu_dir(2))')"
FMI3_FMU_DIR="$("$PY" -c 'from dualarm import facts; print(facts.fmu_dir(3))')"
for fmu in "$FMI2_FMU_DIR"/DualArmPlant.fmu "$FMI2_FMU_DIR"/DualArmController.fmu \
    "$FMI3_FMU_DIR"/DualArmPlant.fmu "$FMI3_FMU_DIR"/DualArmController.fmu; do
    step "valgrind memcheck: 1000 instance life cycles of ${fmu#"$DUALARM_FMU_DIR"/}"
    memcheck "$HOST_BIN/fmu-cycles" "$fmu"
    step "valgrind memcheck: 20 loads and unloads of ${fmu#"$DUALARM_FMU_DIR"/}'s library, one cycle each"
    memcheck "$HOST_BIN/fmu-cycles" "$fmu" --cycles 20 --reload
    step "1000 instances of ${fmu#"$DUALARM_FMU_DIR"/} alive in one process"
    "$HOST_BIN/fmu-instances" "$fmu"
    # The same as Model Exchange, for an FMU that declares it.
    if "$PY" -c 'import sys, zipfile; sys.exit(b"<ModelExchange" not in zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml"))' "$fmu"; then
        step "valgrind memcheck: 1000 Model Exchange life cycles of ${fmu#"$DUALARM_FMU_DIR"/}"
        memcheck "$HOST_BIN/fmu-cycles" "$fmu" --interface me
        step "1000 Model Exchange instances of ${fmu#"$DUALARM_FMU_DIR"/} alive in one process"
        "$HOST_BIN/fmu-instances" "$fmu" --interface me
    else
        echo "${fmu#"$DUALARM_FMU_DIR"/} declares no <ModelExchange>: no Model Exchange runs"
    fi
done

# Six targets at 40 s: the four minutes of fuzzing CI had with four at 60 s.
step "fuzzing (cargo-fuzz, strict, ${DUALARM_FUZZ_SECONDS:-40} s per target)"
# Strict: a model panic on a crafted FMU state fails CI too (fuzz/README.md).
FUZZ_STRICT=1 bash "$ROOT/fuzz/run.sh" "${DUALARM_FUZZ_SECONDS:-40}"
step "the Windows host under Wine: its tests against the win64 libraries"
ensure_wine
export WINEPREFIX="$DUALARM_WINEPREFIX" WINEDEBUG=-all
# cargo-zigbuild links the host for Windows (and compiles its C logger); Wine runs what it built.
ZIGBUILD="$VENV/bin/cargo-zigbuild"
PATH="$VENV/bin:$PATH" CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER=wine \
    "$ZIGBUILD" test --quiet --target x86_64-pc-windows-gnu -p fmu-host
PATH="$VENV/bin:$PATH" "$ZIGBUILD" build --quiet --target x86_64-pc-windows-gnu -p fmu-host --bins

step "the host for aarch64 Linux, for QEMU's user-mode emulator (tests/test_aarch64_qemu.py)"
ensure_qemu
PATH="$VENV/bin:$PATH" "$ZIGBUILD" build --quiet --target aarch64-unknown-linux-gnu -p fmu-host --bins

step "fmpy validate (both FMI versions)"
for fmu in "$FMI2_FMU_DIR"/*.fmu "$FMI3_FMU_DIR"/*.fmu; do
    echo "$fmu"
    "$VENV/bin/fmpy" validate "$fmu"
done
step "pytest"
"$PY" -m pytest -q tests
