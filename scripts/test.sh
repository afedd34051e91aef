#!/usr/bin/env bash
# All tests: formatting and lints, the Rust tests, the FMUs built and validated, and the
# pytest suite that drives them through fmpy.
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"
ensure_libclang
step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy --all-targets -- -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings
# The FMUs first: the Rust tests of the native hosts load the packaged FMUs.
build_fmus
step "cargo test"
cargo test --workspace --release
setup_python
step "fmpy validate"
for fmu in "$DUALARM_FMU_DIR"/*.fmu; do
    echo "$fmu"
    "$VENV/bin/fmpy" validate "$fmu"
done
step "pytest"
"$PY" -m pytest -q tests
