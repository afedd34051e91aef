#!/usr/bin/env bash
# The main job: builds the FMUs, sets up Python, and runs the scenario through fmpy.
# Results go to ./results; the arguments go to the `dualarm` command (say `--out DIR`, or
# `sweep studies/robustness.toml`).
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
build_fmus
setup_python
step "running the scenario through fmpy"
cd "$ROOT"
"$VENV/bin/dualarm" "$@"
