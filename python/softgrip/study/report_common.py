"""What the reports of every kind of study share: a rate with its binomial standard error,
the drawn input columns, a number as the tables print it, and a replay's logs.
"""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow as pa

from . import distributions as D
from .spec_tables import Study

__all__ = ["rate", "drawn_columns", "fmt", "write_logs", "WORST"]

WORST = 5  # worst cases listed per controller


def rate(k: int, n: int) -> str:
    if n == 0:
        return "-"
    p = k / n
    return f"{100 * p:.1f} % ± {100 * math.sqrt(p * (1 - p) / n):.1f}"


def drawn_columns(t: pa.Table, study: Study) -> list[str]:
    """The table's columns of the inputs that vary (distributions and grids), not constants."""
    drawn = {p.column for p in study.parameters if isinstance(p.value, D.Distribution)}
    return [c for c in t.column_names if c in drawn or c.rsplit("_", 1)[0] in drawn]


def fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def write_logs(rec, folder: Path, mcap: bool) -> None:
    """The run's record as ``log.csv`` (docs/conventions.md section 5) and, with ``mcap``,
    ``log.mcap`` (softgrip.rig.mcap_log: needs the mcap package, softgrip[views])."""
    rec.write(folder / "log.csv")
    if mcap:
        rec.write_mcap(folder / "log.mcap")
