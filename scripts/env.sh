# Shared set-up for the project's scripts: sourced, not run.
# Creates the Python virtual environment in .venv (once), installs requirements.txt into it and
# the package `dualarm` (pyproject.toml) on top, editable: `.venv/bin/dualarm`.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${DUALARM_VENV:-$ROOT/.venv}"
PY="$VENV/bin/python"
# The FMU root: each FMI version's FMUs are in its folder below it (fmi2/, fmi3/; facts.toml).
export DUALARM_FMU_DIR="${DUALARM_FMU_DIR:-${CARGO_TARGET_DIR:-$ROOT/target}/fmu}"

step() { printf '\n==> [%s] %s\n' "$(date +%T)" "$*"; }

setup_python() {
    if [ ! -x "$PY" ]; then
        step "creating the Python environment in $VENV"
        python3 -m venv "$VENV"
    fi
    # Reinstall only when requirements.txt or pyproject.toml changed since the last install (or
    # the package is missing). The pins are requirements.txt's: the package goes in without its
    # dependencies, editable, so the checkout's sources are what runs.
    local stamp="$VENV/.requirements.sha256"
    local want
    want="$(cat "$ROOT/requirements.txt" "$ROOT/pyproject.toml" | sha256sum | cut -d' ' -f1)"
    if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ] || [ ! -x "$VENV/bin/dualarm" ]; then
        step "installing Python packages (requirements.txt) and the package dualarm (pyproject.toml)"
        "$PY" -m pip install --quiet --upgrade pip
        "$PY" -m pip install --quiet -r "$ROOT/requirements.txt"
        "$PY" -m pip install --quiet --no-deps -e "$ROOT"
        echo "$want" > "$stamp"
    fi
    setup_native
}

# The extension module dualarm_native (host/python: the native master of the studies), built by
# maturin (pinned in requirements.txt) with the workspace's light `extension` profile and
# installed into the environment; cargo rebuilds only what changed, and the wheel is reinstalled
# only when it did.
setup_native() {
    local wheels="${CARGO_TARGET_DIR:-$ROOT/target}/wheels"
    step "building the extension dualarm_native (host/python, maturin)"
    rm -f "$wheels"/dualarm_native-*.whl
    (cd "$ROOT" && "$VENV/bin/maturin" build --quiet -i "$PY" -m host/python/Cargo.toml -o "$wheels" >/dev/null)
    local wheel stamp="$VENV/.dualarm_native.sha256"
    wheel="$(ls "$wheels"/dualarm_native-*.whl)"
    if [ ! -f "$stamp" ] || [ "$(sha256sum "$wheel" | cut -d' ' -f1)" != "$(cat "$stamp")" ]; then
        "$PY" -m pip install --quiet --no-deps --force-reinstall "$wheel"
        sha256sum "$wheel" | cut -d' ' -f1 > "$stamp"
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

# diffoscope (requirements.txt), which packaging/reproducible.sh runs on two builds that differ,
# opens archives through libarchive (Python's libarchive-c loads the C library): without it every
# comparison stops with an error instead of showing what differs. Debian's libarchive13, through apt.
ensure_libarchive() {
    if "$PY" -c 'import libarchive' 2>/dev/null; then
        return
    fi
    step "installing libarchive (apt: libarchive13) for diffoscope"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq libarchive13 >/dev/null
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

# cargo-cyclonedx writes the release's SBOMs (packaging --dist; packaging/src/dist/sbom.rs names
# the same version). Installing it compiles it, once (about 4 min on a 2-core machine).
CARGO_CYCLONEDX_VERSION=0.5.10
ensure_cargo_cyclonedx() {
    local tool
    tool="$(command -v cargo-cyclonedx || echo "${CARGO_HOME:-$HOME/.cargo}/bin/cargo-cyclonedx")"
    if [ -x "$tool" ] && [ "$("$tool" cyclonedx --version)" = "cargo-cyclonedx $CARGO_CYCLONEDX_VERSION" ]; then
        return
    fi
    step "installing cargo-cyclonedx $CARGO_CYCLONEDX_VERSION (cargo install, compiles it: some minutes)"
    cargo install --locked "cargo-cyclonedx@$CARGO_CYCLONEDX_VERSION"
}

# The Rust targets of every platform the FMUs carry, FMI 2.0 and FMI 3.0 (facts.toml's
# [[targets]], as packaging prints them), through rustup.
ensure_targets() {
    local targets
    targets="$(cd "$ROOT" && cargo run --release --quiet -p packaging -- --print-targets)"
    local installed
    installed="$(rustup target list --installed)"
    local missing=()
    for t in $targets; do
        grep -qx "$t" <<<"$installed" || missing+=("$t")
    done
    if [ "${#missing[@]}" -gt 0 ]; then
        step "installing the Rust targets ${missing[*]} (rustup)"
        rustup target add "${missing[@]}"
    fi
}

# Packaging links the libraries with cargo-zigbuild from the virtual environment, so Python
# comes first.
build_fmus() {
    setup_python
    ensure_targets
    step "building the FMI 2.0 and FMI 3.0 FMUs for every platform (cargo run --release -p packaging)"
    (cd "$ROOT" && cargo run --release --quiet -p packaging)
}

# Wine (Debian's wine64) and a Wine prefix of the project's own in the target directory, with the
# stand-in for the bcryptprimitives.dll that Wine 8 lacks (tests/wine/), built with the virtual
# environment's zig. Exports DUALARM_WINEPREFIX for the tests.
ensure_wine() {
    if ! command -v wine >/dev/null; then
        step "installing Wine (apt: wine64)"
        local sudo=""
        [ "$(id -u)" -eq 0 ] || sudo="sudo"
        $sudo apt-get update -qq
        $sudo apt-get install -y -qq wine64 >/dev/null
    fi
    export DUALARM_WINEPREFIX="${CARGO_TARGET_DIR:-$ROOT/target}/wine"
    if [ ! -d "$DUALARM_WINEPREFIX/drive_c/windows/system32" ]; then
        step "creating the Wine prefix $DUALARM_WINEPREFIX"
        WINEPREFIX="$DUALARM_WINEPREFIX" WINEDEBUG=-all wineboot --init
        WINEPREFIX="$DUALARM_WINEPREFIX" wineserver --wait
    fi
    local dll="$DUALARM_WINEPREFIX/drive_c/windows/system32/bcryptprimitives.dll"
    if [ ! -f "$dll" ] || [ "$ROOT/tests/wine/bcryptprimitives.c" -nt "$dll" ]; then
        "$PY" -m ziglang cc -target x86_64-windows-gnu -shared -O2 -o "$dll" \
            "$ROOT/tests/wine/bcryptprimitives.c" -ladvapi32
    fi
}

# QEMU's user-mode emulator (Debian's qemu-user gives qemu-aarch64) and the aarch64 C library and
# libgcc_s that a glibc aarch64 program loads (Debian's cross packages, under
# /usr/aarch64-linux-gnu). Exports QEMU_LD_PREFIX, where qemu-aarch64 finds them.
ensure_qemu() {
    if ! command -v qemu-aarch64 >/dev/null || [ ! -e /usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1 ] \
        || [ ! -e /usr/aarch64-linux-gnu/lib/libgcc_s.so.1 ]; then
        step "installing QEMU user mode and the aarch64 C library (apt: qemu-user, libc6-arm64-cross, libgcc-s1-arm64-cross)"
        local sudo=""
        [ "$(id -u)" -eq 0 ] || sudo="sudo"
        $sudo apt-get update -qq
        $sudo apt-get install -y -qq qemu-user libc6-arm64-cross libgcc-s1-arm64-cross >/dev/null
    fi
    export QEMU_LD_PREFIX=/usr/aarch64-linux-gnu
}
