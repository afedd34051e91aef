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


def _platforms(listed: list) -> list:
    """A platform list of facts.toml with each platform's targets as the records of TARGETS."""
    return [{**p, "targets": [TARGETS[t] for t in p["targets"]]} for p in listed]


# Per FMI version (2, 3), facts.toml's [fmi.N]: "dir", the folder of the FMU root holding its FMUs
# and SSP, and "platforms", those its FMUs carry a library for (folder, extension, targets as
# TARGETS'; FMI 2.0's folders are platform names, FMI 3.0's platform tuples).
FMI: dict = {int(major): {"dir": v["dir"], "platforms": _platforms(v["platforms"])}
             for major, v in _FACTS["fmi"].items()}
_PATHS = _FACTS["paths"]
# The environment variable that names another FMU root.
FMU_DIR_ENV: str = _PATHS["fmu_dir_env"]


def _version(fmi: int) -> dict:
    if fmi not in FMI:
        raise ValueError(f"FMI {fmi}: the FMUs are packaged for FMI {' and '.join(map(str, FMI))}")
    return FMI[fmi]


def platforms(fmi: int) -> list:
    """The platforms the FMUs of FMI version `fmi` (2 or 3) carry a library for."""
    return _version(fmi)["platforms"]


def fmi_dir(fmi: int) -> str:
    """The folder of FMI version `fmi`'s FMUs below the FMU root (and the idle root): "fmi2", "fmi3"."""
    return _version(fmi)["dir"]


def same_instant(a: float, b: float) -> bool:
    """Whether two times are the same instant (facts.toml, [time] same_instant)."""
    return abs(a - b) <= SAME_INSTANT * max(1.0, abs(b))


def target_dir() -> Path:
    """Cargo's target directory: $CARGO_TARGET_DIR, else the repository's target/."""
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


def fmu_root() -> Path:
    """The FMU root, below which each version's FMUs are: $DUALARM_FMU_DIR, else fmu/ in cargo's
    target directory."""
    return Path(os.environ.get(FMU_DIR_ENV, target_dir() / _PATHS["fmu_dir"]))


def fmu_dir(fmi: int) -> Path:
    """The folder of the packaged FMUs of FMI version `fmi` and their SSP: fmi2/ or fmi3/ of fmu_root()."""
    return fmu_root() / fmi_dir(fmi)


def fmu_idle_root() -> Path:
    """The root of the benchmarks' idle FMUs: $DUALARM_IDLE_FMU_DIR, else fmu-idle/ beside fmu/."""
    return Path(os.environ.get(_PATHS["fmu_idle_dir_env"], target_dir() / _PATHS["fmu_idle_dir"]))


def fmu_idle_dir(fmi: int) -> Path:
    """The folder of the idle FMUs of FMI version `fmi`: fmi2/ or fmi3/ of fmu_idle_root()."""
    return fmu_idle_root() / fmi_dir(fmi)
