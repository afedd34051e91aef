"""The project's shared facts, read from the repository's facts.toml (Rust reads the same file)."""

from __future__ import annotations

import os
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[2]

with open(REPO / "facts.toml", "rb") as _f:
    _FACTS = tomllib.load(_f)

SAME_INSTANT: float = _FACTS["time"]["same_instant"]
# The paper's scenario: stop_time, step, and per law the gain its runs set.
PAPER: dict = _FACTS["paper"]
# The platforms each FMU carries a library for: folder, extension, targets (Rust triples, with the
# oldest glibc or macOS each loads on).
PLATFORMS: list = _FACTS["platforms"]
_PATHS = _FACTS["paths"]
# The environment variable that names another folder of packaged FMUs.
FMU_DIR_ENV: str = _PATHS["fmu_dir_env"]


def same_instant(a: float, b: float) -> bool:
    """Whether two times are the same instant (facts.toml, [time] same_instant)."""
    return abs(a - b) <= SAME_INSTANT * max(1.0, abs(b))


def target_dir() -> Path:
    """Cargo's target directory: $CARGO_TARGET_DIR, else the repository's target/."""
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


def fmu_dir() -> Path:
    """The folder of the packaged FMUs: $DUALARM_FMU_DIR, else fmu/ in cargo's target directory."""
    return Path(os.environ.get(FMU_DIR_ENV, target_dir() / _PATHS["fmu_dir"]))


def fmi3_dir() -> Path:
    """The folder of the packaged FMI 3.0 FMUs: fmi3_dir ([paths]) inside `fmu_dir()`."""
    return fmu_dir() / _PATHS["fmi3_dir"]


def fmu_idle_dir() -> Path:
    """The folder of the benchmarks' idle FMUs: $DUALARM_IDLE_FMU_DIR, else fmu-idle/ beside fmu/."""
    return Path(os.environ.get(_PATHS["fmu_idle_dir_env"], target_dir() / _PATHS["fmu_idle_dir"]))
