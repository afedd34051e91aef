"""The paper's experiment: its runs (`experiment`), its published numbers (`published`), its printed tables (`tables`) and figures (`figures`, `animation`)."""

from .experiment import (CONTROLLER_RECORD, PAPER_GAINS, PLANT_RECORD, QUIET, RUNS, STEP, STOP_TIME,
                         TABLE_RUNS, Run, simulate, write_csv)
from .published import PAPER_ISE_E, PAPER_ISE_U, TARGETS
from .tables import report, table

__all__ = ["CONTROLLER_RECORD", "PAPER_GAINS", "PAPER_ISE_E", "PAPER_ISE_U", "PLANT_RECORD", "QUIET", "RUNS",
           "STEP", "STOP_TIME", "TABLE_RUNS", "TARGETS", "Run", "report", "simulate", "table", "write_csv"]
