#!/usr/bin/env bash
# The main job: builds the FMUs, sets up Python, and runs the scenario through fmpy.
# Results go to ./results (or the folder given as first argument).
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
build_fmus
setup_python
step "running the scenario through fmpy"
cd "$ROOT"
"$PY" -m dualarm "$@"
