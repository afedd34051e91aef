#!/usr/bin/env bash
# Writes the FMUs' licence notices (packaging/licenses/*.txt) with cargo-about, installing it
# first if needed. Run it after a dependency changes; tests/test_licenses.py says when.
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
ensure_cargo_about
cd "$ROOT"
cargo run --quiet -p packaging -- --write-licenses
