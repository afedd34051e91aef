"""A study's metric columns summed up per group: mean, standard deviation and the 5 % and 95 % quantiles."""

from __future__ import annotations

import pandas as pd

from ..metrics import COLUMNS, OK


def numeric(table: pd.DataFrame) -> list[str]:
    """The metric columns of `table` in COLUMNS order (without the status)."""
    return [c for c in COLUMNS[1:] if c in table.columns]


def quantiles(values: pd.Series) -> dict:
    return {"n": int(values.count()), "mean": values.mean(), "std": values.std(),
            "q05": values.quantile(0.05), "q95": values.quantile(0.95)}


def summary(table: pd.DataFrame, by: str = "case", columns=None) -> pd.DataFrame:
    """Mean, standard deviation and the 5 % and 95 % quantiles of each metric per `by`, over the
    runs whose status is ok; one row per (group, metric)."""
    ok = table[table["status"] == OK]
    rows = []
    for group, runs in ok.groupby(by, sort=False):
        for column in columns or numeric(table):
            rows.append({by: group, "metric": column, **quantiles(runs[column].astype(float))})
    return pd.DataFrame(rows, columns=[by, "metric", "n", "mean", "std", "q05", "q95"])
