"""The command line `dualarm` (or `python -m dualarm`): `paper` (the default), `run` (one scenario), `sweep` (a study).

    dualarm [paper] [--out results] [--jobs N] [--fmi 2|3] [--interface cs|me]
    dualarm run [SCENARIO.toml] [--set NAME=VALUE ...] [--stop-time S] [--step H] [--out DIR] [--fmi 2|3]
    dualarm sweep STUDY.toml [--out DIR] [--workers N | --scheduler tcp://HOST:PORT] [--resume] [--fmi 2|3]
    dualarm linearize [--time T] [--state NAME=VALUE ...] [--input NAME=VALUE ...] [--out DIR] [--fmi 2|3]

Each module of `commands` is the command of its name. Every command takes `--fmu-dir DIR`, the
folder of the packaged FMUs (default: $DUALARM_FMU_DIR, else target/fmu of the checkout).

Bad input (a malformed file, an unknown parameter, a value of the wrong type) is answered before
any run starts, with the file's line and key and the closest real names; a value the FMU refuses
becomes that run's status. An interrupted sweep keeps every finished run; `--resume` runs the rest.
`--fmi 3` runs the FMI 3.0 FMUs instead of the FMI 2.0 ones: the same model, the same results.
`--master native|fmpy` chooses what steps the FMUs: the Rust host (the extension module
dualarm_native, `cosim.native`) or fmpy (`cosim.master`), the same calls and the same results bit
for bit; `sweep` defaults to native, `paper` and `run` to fmpy.
`--interface me` (paper, run, sweep) runs them as Model Exchange: the plant integrated by CVODE
(`--solver cvode`, `--rtol`; `--jacobian exact` gives its Newton iteration the plant's Jacobian
from the FMU's directional derivatives instead of CVODE's finite differences) or fixed-step RK4 / Euler (`--solver rk4|euler`,
`--solver-step`) between the sampled controller's events.
The native master runs Co-Simulation only: `--interface me` runs on fmpy (`sweep --interface me`
defaults to it; `--master native --interface me` is refused).
"""

from __future__ import annotations

import os
import sys
import time
from types import SimpleNamespace

import click

from . import facts, paper
from .studies.params import ParameterError
from .studies.store import StoreError
from .studies.tomlfile import FileError

# What the command line answers with a message and exit status 2, never a traceback.
BAD_INPUT = (FileError, ParameterError, StoreError, FileNotFoundError)
INTERRUPTED = 130  # the shell's status for SIGINT
# The FMI version of the FMUs a command runs: the pair packaged for FMI 2.0 (the default) or 3.0.
FMI_OPTION = click.option("--fmi", type=click.Choice(["2", "3"]), default="2", show_default=True,
                          callback=lambda _ctx, _param, value: int(value),
                          help="the FMI version of the FMUs to run")


def master_option(default: str):
    """`--master`: what steps the FMUs, the native host or fmpy (the same results), `default` for
    Co-Simulation; Model Exchange runs on fmpy (see `master_for`)."""
    return click.option("--master", type=click.Choice(["native", "fmpy"]), default=None,
                        help=f"what steps the FMUs: the native host (dualarm_native) or fmpy, the same results "
                             f"[default: {default}; fmpy with --interface me]")


def master_for(master: str | None, interface: str, default: str) -> str:
    """The master a command runs on: the one asked for, else `default` for Co-Simulation and fmpy
    for Model Exchange, which the native master does not run."""
    if interface == "me":
        if master == "native":
            raise click.UsageError("--master native runs Co-Simulation only: --interface me runs on fmpy")
        return "fmpy"
    return master or default


def interface_options(command):
    """--interface cs|me and the Model Exchange solver's options, passed on as `interface` and
    `solver` (a dict of ModelExchangeLoop's keywords)."""
    from .cosim import model_exchange, solvers

    options = [
        click.option("--interface", type=click.Choice(list(model_exchange.INTERFACES)), default="cs",
                     show_default=True, help="run the FMUs as Co-Simulation or as Model Exchange"),
        click.option("--solver", type=click.Choice(list(solvers.SOLVERS)), default="cvode", show_default=True,
                     help="--interface me: the plant's integrator"),
        click.option("--rtol", type=float, default=1e-10, show_default=True,
                     help="--interface me, CVODE: relative tolerance (absolute: rtol x each state's nominal)"),
        click.option("--solver-step", type=float, default=1e-4, show_default=True,
                     help="--interface me, rk4 or euler: the largest step, s"),
        click.option("--jacobian", type=click.Choice(list(solvers.JACOBIANS)), default=solvers.JACOBIAN,
                     show_default=True,
                     help="--interface me, CVODE: the Newton Jacobian by CVODE's finite differences (fd, as "
                          "fmpy's CVODE) or from the plant's directional derivatives (exact)"),
    ]
    for option in reversed(options):
        command = option(command)
    return command


def solver_options(solver, rtol, solver_step, jacobian) -> dict:
    return {"solver": solver, "rtol": rtol, "solver_step": solver_step, "jacobian": jacobian}


def _fmu_dir(_ctx, _param, value):
    # Through the environment, so that the processes a command starts find the same folder.
    if value is not None:
        os.environ[facts.FMU_DIR_ENV] = os.path.abspath(value)
    return value


FMU_DIR_OPTION = click.option("--fmu-dir", type=click.Path(file_okay=False), default=None, expose_value=False,
                              callback=_fmu_dir, is_eager=True,
                              help=f"the folder of the packaged FMUs (default: ${facts.FMU_DIR_ENV}, else "
                                   "target/fmu of the checkout, or of the working directory outside one)")


class DefaultGroup(click.Group):
    """A group whose command defaults to `paper`: `dualarm --out DIR` is the paper job."""

    def parse_args(self, ctx, args):
        if not args or (args[0] not in self.commands and args[0] not in ("--help", "-h")):
            args = ["paper", *args]
        return super().parse_args(ctx, args)


@click.group(cls=DefaultGroup, context_settings={"help_option_names": ["-h", "--help"]})
def cli():
    """Co-simulation of the dual-arm FMUs: the paper's scenario, one scenario, or a study."""


@cli.command("paper")
@click.option("--out", default="results", show_default=True, help="folder for CSV files and figures")
@click.option("--jobs", type=int, default=os.cpu_count() or 1,
              help="parallel processes (default: one per core; 0: one after another in this process)")
@click.option("--stop-time", type=float, default=paper.STOP_TIME, show_default=True)
@click.option("--step", type=float, default=paper.STEP, show_default=True)
@click.option("--no-csv", is_flag=True, help="skip the CSV files")
@FMI_OPTION
@master_option("fmpy")
@interface_options
@FMU_DIR_OPTION
def paper_command(out, jobs, stop_time, step, no_csv, fmi, master, interface, solver, rtol, solver_step, jacobian):
    """The paper's eight runs: Tables 1-2, the largest errors, the residual squeeze, Figs. 5-11."""
    from .commands import paper as command

    with _answers():
        sys.exit(command.main(SimpleNamespace(out=out, jobs=jobs, stop_time=stop_time, step=step, no_csv=no_csv,
                                               fmi=fmi, master=master_for(master, interface, "fmpy"),
                                               interface=interface,
                                               solver=solver_options(solver, rtol, solver_step, jacobian))))


@cli.command("run")
@click.argument("scenario_file", required=False, type=click.Path(exists=True, dir_okay=False))
@click.option("--set", "sets", multiple=True, metavar="NAME=VALUE",
              help="a parameter of either FMU by its modelDescription name (law by its item name); repeatable")
@click.option("--stop-time", type=float, help="s (default: the file's, else the paper's)")
@click.option("--step", type=float, help="communication step, s (default: the file's, else the paper's)")
@click.option("--out", default="results/run", show_default=True, help="folder for the outputs")
@click.option("--name", default=None, help="the run's label in the figures (default: its law)")
@click.option("--no-animation", is_flag=True, help="skip the GIF")
@FMI_OPTION
@master_option("fmpy")
@interface_options
@FMU_DIR_OPTION
def run_command(scenario_file, sets, stop_time, step, out, name, no_animation, fmi, master, interface, solver, rtol,
                solver_step, jacobian):
    """One scenario: every output as CSV and Parquet, its metrics, the figures and an animation."""
    from .commands import run

    with _answers():
        sys.exit(run.main(scenario_file, sets, stop_time, step, out, name, not no_animation, fmi,
                          master_for(master, interface, "fmpy"), interface,
                          solver_options(solver, rtol, solver_step, jacobian)))


@cli.command("sweep")
@click.argument("study_file", type=click.Path(exists=True, dir_okay=False))
@click.option("--out", default=None, help="folder for the results (default: results/<study name>)")
@click.option("--scheduler", default=None, metavar="tcp://HOST:PORT", help="an existing dask cluster")
@click.option("--workers", type=int, default=None,
              help="local worker processes (default: one per core; 0: one after another in this process)")
@click.option("--resume", is_flag=True, help="run only the runs missing in --out")
@click.option("--no-progress", is_flag=True, help="no progress bar")
@FMI_OPTION
@master_option("native")
@interface_options
@FMU_DIR_OPTION
def sweep_command(study_file, out, scheduler, workers, resume, no_progress, fmi, master, interface, solver, rtol,
                  solver_step, jacobian):
    """A study: cases times grids, random draws and disturbance seeds, one run per combination."""
    from .commands import sweep

    if scheduler and workers is not None:
        raise click.UsageError("--workers starts a local cluster, --scheduler uses another: give one of them")

    with _answers():
        sys.exit(sweep.main(study_file, out, scheduler, workers, resume, not no_progress, fmi,
                            master_for(master, interface, "native"), interface,
                            solver_options(solver, rtol, solver_step, jacobian)))


@cli.command("linearize")
@click.option("--time", "time_", type=float, default=5.0, show_default=True, help="s: the operating point's time")
@click.option("--state", "states", multiple=True, metavar="NAME=VALUE",
              help="a continuous state of the plant by name (default: the grasped pose at rest); repeatable")
@click.option("--input", "inputs", multiple=True, metavar="NAME=VALUE",
              help="a plant input by name (default: grasp true, the torques that hold the rest); repeatable")
@click.option("--set", "sets", multiple=True, metavar="NAME=VALUE", help="a plant parameter by name; repeatable")
@click.option("--out", default="results/linearize", show_default=True, help="folder for the matrices and the figure")
@FMI_OPTION
@FMU_DIR_OPTION
def linearize_command(time_, states, inputs, sets, out, fmi):
    """A, B, C, D of the plant from its directional derivatives, A's eigenvalues, a Bode plot."""
    from .commands import linearize

    with _answers():
        sys.exit(linearize.main(time_, states, inputs, sets, out, fmi))


class _answers:
    """Bad input as a one-line message (exit 2); an interrupt as a note of what was kept."""

    def __enter__(self):
        self.started = time.perf_counter()

    def __exit__(self, kind, error, tb):
        if kind is not None and issubclass(kind, BAD_INPUT):
            click.echo(f"error: {error}", err=True)
            sys.exit(2)
        if kind is KeyboardInterrupt:
            click.echo(f"\ninterrupted after {time.perf_counter() - self.started:.1f} s: the finished runs "
                       "are on disk (--resume runs the rest)", err=True)
            sys.exit(INTERRUPTED)
        return False


def main(argv=None, prog_name: str = "dualarm") -> int:
    """The `dualarm` console script (and `python -m dualarm`)."""
    return cli.main(args=argv, prog_name=prog_name, standalone_mode=True)
