"""The package as installed: the `dualarm` console script and `python -m dualarm` with the same commands, and
facts.toml found by $DUALARM_FACTS, as a wheel's package data, or in the checkout."""

from __future__ import annotations

import importlib.metadata
import os
import shutil
import subprocess
import sys
from pathlib import Path

import dualarm
from dualarm import cli, facts

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]
# The folder the package this test imports lives in, for the processes it starts.
SITE = str(Path(dualarm.__file__).resolve().parents[1])
COMMANDS = ("paper", "run", "sweep", "linearize")


def python(*args, cwd=None, **env):
    return subprocess.run([sys.executable, *args], cwd=cwd, text=True, capture_output=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": SITE, **env})


def listed(help_text: str) -> list[str]:
    commands = help_text.split("Commands:", 1)[1].splitlines()
    return [line.split()[0] for line in commands if line.strip()]


def test_the_console_script_is_the_cli_and_python_m_dualarm_has_the_same_commands(tmp_path):
    scripts = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"dualarm": "dualarm.cli:main"}
    assert set(cli.cli.commands) == set(COMMANDS)
    done = python("-m", "dualarm", "--help", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert listed(done.stdout) == sorted(COMMANDS) and "Usage: python -m dualarm" in done.stdout
    try:
        installed = importlib.metadata.entry_points(group="console_scripts", name="dualarm")
    except importlib.metadata.PackageNotFoundError:
        installed = ()
    for entry in installed:  # when the package is installed (scripts/env.sh: pip install -e .)
        assert entry.value == "dualarm.cli:main"
        script = Path(sys.executable).parent / "dualarm"
        if script.is_file():
            done = subprocess.run([str(script), "--help"], cwd=tmp_path, text=True, capture_output=True, timeout=120)
            assert done.returncode == 0 and listed(done.stdout) == sorted(COMMANDS), done.stderr


def test_facts_toml_is_found_by_the_environment_as_package_data_and_in_the_checkout(tmp_path):
    where = "from dualarm import facts; print(facts.FILE); print(facts.REPO)"
    # The checkout's own, from any working directory.
    done = python("-c", where, cwd=tmp_path)
    assert done.stdout.split() == [str(facts.FILE), str(facts.REPO)], done.stderr
    assert facts.FILE == REPO / "facts.toml" or facts.FILE == Path(dualarm.__file__).parent / "facts.toml"
    # $DUALARM_FACTS first.
    other = tmp_path / "other.toml"
    shutil.copy(facts.FILE, other)
    done = python("-c", where, cwd=tmp_path, DUALARM_FACTS=str(other))
    assert done.stdout.split()[0] == str(other), done.stderr
    # A wheel's layout: the package with facts.toml beside its modules, no checkout around; its
    # builds are the working directory's.
    site = tmp_path / "site"
    shutil.copytree(Path(dualarm.__file__).parent, site / "dualarm", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(facts.FILE, site / "dualarm" / "facts.toml")
    done = python("-c", where, cwd=tmp_path, PYTHONPATH=str(site))
    assert done.stdout.split() == [str(site / "dualarm" / "facts.toml"), str(tmp_path)], done.stderr
