"""The project's shared facts, read from facts.toml (Rust reads the same file), found by `_locate`."""

from __future__ import annotations

import os
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

# The environment variable that names another facts.toml.
FACTS_ENV = "DUALARM_FACTS"


def _locate() -> tuple[Path, Path]:
    """(the facts.toml to read, the checkout whose target/ holds the builds): $DUALARM_FACTS, else
    the copy beside this module (the package data of a wheel, or a dask worker's bundle), else
    the checkout's own (the package imported from a source tree or an editable install). An
    installed package outside a checkout takes the working directory's target/ (or, better,
    $DUALARM_FMU_DIR)."""
    here = Path(__file__).resolve().parent
    checkout = here.parents[1]
    in_checkout = (checkout / "facts.toml").is_file() and (checkout / "python" / here.name).is_dir()
    root = checkout if in_checkout else Path.cwd()
    if os.environ.get(FACTS_ENV):
        return Path(os.environ[FACTS_ENV]), root
    for path in (here / "facts.toml", checkout / "facts.toml" if in_checkout else None):
        if path is not None and path.is_file():
            return path, root
    raise FileNotFoundError(f"facts.toml: neither ${FACTS_ENV}, nor {here / 'facts.toml'} (a wheel's "
                            f"package data), nor a checkout around {here}")


# The facts.toml read, and the repository: the checkout the package lives in, else the working directory.
FILE, REPO = _locate()

with open(FILE, "rb") as _f:
    _FACTS = tomllib.load(_f)

SAME_INSTANT: float = _FACTS["time"]["same_instant"]
# The paper's scenario: stop_time, step, and per law the gain its runs set.
PAPER: dict = _FACTS["paper"]
# The Rust targets the libraries are built for, by triple: {"triple", and "glibc" or "macos", the
# oldest system each loads on, where the build sets one}.
TARGETS: dict = {t["triple"]: t for t in _FACTS["targets"]}


def _platforms(key: str) -> list:
    """facts.toml's list `key` with each platform's targets as the records of TARGETS."""
    return [{**p, "targets": [TARGETS[t] for t in p["targets"]]} for p in _FACTS[key]]


# The platforms each FMI 2.0 FMU carries a library for: folder, extension, targets (as TARGETS').
PLATFORMS: list = _platforms("platforms")
# The same for the FMI 3.0 FMUs, each folder an FMI 3.0 platform tuple with one target.
FMI3_PLATFORMS: list = _platforms("fmi3_platforms")
_PATHS = _FACTS["paths"]
# The environment variable that names another folder of packaged FMUs.
FMU_DIR_ENV: str = _PATHS["fmu_dir_env"]
# The subfolder of the FMU folder that holds the FMI 3.0 FMUs and their SSP.
FMI3_DIR: str = _PATHS["fmi3_dir"]


def same_instant(a: float, b: float) -> bool:
    """Whether two times are the same instant (facts.toml, [time] same_instant)."""
    return abs(a - b) <= SAME_INSTANT * max(1.0, abs(b))


def target_dir() -> Path:
    """Cargo's target directory: $CARGO_TARGET_DIR, else the repository's target/."""
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


def fmu_dir() -> Path:
    """The folder of the packaged FMUs: $DUALARM_FMU_DIR, else fmu/ in cargo's target directory."""
    return Path(os.environ.get(FMU_DIR_ENV, target_dir() / _PATHS["fmu_dir"]))


def fmi3_fmu_dir() -> Path:
    """The folder of the packaged FMI 3.0 FMUs and their SSP: fmi3/ in fmu_dir()."""
    return fmu_dir() / FMI3_DIR


def fmu_idle_dir() -> Path:
    """The folder of the benchmarks' idle FMUs: $DUALARM_IDLE_FMU_DIR, else fmu-idle/ beside fmu/."""
    return Path(os.environ.get(_PATHS["fmu_idle_dir_env"], target_dir() / _PATHS["fmu_idle_dir"]))
