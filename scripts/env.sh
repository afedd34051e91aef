# Shared set-up for the project's scripts: sourced, not run.
# Creates the Python virtual environment in .venv (once) and installs requirements.txt into it.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${DUALARM_VENV:-$ROOT/.venv}"
PY="$VENV/bin/python"
export DUALARM_FMU_DIR="${DUALARM_FMU_DIR:-${CARGO_TARGET_DIR:-$ROOT/target}/fmu}"
export PYTHONPATH="$ROOT/python${PYTHONPATH:+:$PYTHONPATH}"

step() { printf '\n==> %s\n' "$*"; }

setup_python() {
    if [ ! -x "$PY" ]; then
        step "creating the Python environment in $VENV"
        python3 -m venv "$VENV"
    fi
    # Reinstall only when requirements.txt changed since the last install.
    local stamp="$VENV/.requirements.sha256"
    local want
    want="$(sha256sum "$ROOT/requirements.txt" | cut -d' ' -f1)"
    if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
        step "installing Python packages (requirements.txt)"
        "$PY" -m pip install --quiet --upgrade pip
        "$PY" -m pip install --quiet -r "$ROOT/requirements.txt"
        echo "$want" > "$stamp"
    fi
}

# The fmi crate (the second, independent FMI master of the tests) generates its C bindings with
# bindgen, which needs libclang at build time.
ensure_libclang() {
    if compgen -G "/usr/lib/llvm-*/lib/libclang.so*" >/dev/null \
        || compgen -G "/usr/lib/*/libclang-[0-9]*.so*" >/dev/null; then
        return
    fi
    step "installing libclang (apt) for bindgen"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq libclang1-14 libclang-common-14-dev >/dev/null \
        || $sudo apt-get install -y -qq libclang-dev >/dev/null
}

# cargo-about writes the licence notices of the FMUs (scripts/licenses.sh; packaging/src/licenses.rs
# names the same version). Installing it compiles it, once: 7.9 min of CPU time, 18 min on a
# 2-core machine busy with other builds.
CARGO_ABOUT_VERSION=0.9.3
ensure_cargo_about() {
    local about
    about="$(command -v cargo-about || echo "${CARGO_HOME:-$HOME/.cargo}/bin/cargo-about")"
    if [ -x "$about" ] && [ "$("$about" --version)" = "cargo-about $CARGO_ABOUT_VERSION" ]; then
        return
    fi
    step "installing cargo-about $CARGO_ABOUT_VERSION (cargo install, compiles it: some minutes)"
    cargo install --locked --features cli "cargo-about@$CARGO_ABOUT_VERSION"
}

# Packaging links the libraries with cargo-zigbuild from the virtual environment, so Python
# comes first.
build_fmus() {
    setup_python
    step "building the FMUs (cargo run --release -p packaging)"
    (cd "$ROOT" && cargo run --release --quiet -p packaging)
}
