"""A study's worst runs as logs (docs/sweep.md "Results", docs/views.md): the ``n`` worst rows
of each controller - the order of summary.md's worst cases - replayed one by one
(:func:`softgrip.study.report.replay`) into ``replay-ROW/`` with the run's record as
``log.csv`` and ``log.mcap`` (for Foxglove) and its plot. A replay is the table's run only if
it gives the table's score again, so each one is checked and the rows that differ are named.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa

from .kinds import KINDS
from .report import replay
from .spec_tables import Study

__all__ = ["WorstLog", "worst_row_numbers", "write_worst_logs"]


@dataclass
class WorstLog:
    row: int
    folder: Path
    #: the replay's scores equal the table's (bit for bit, NaN equal to NaN)
    reproduced: bool


def worst_row_numbers(table: pa.Table, study: Study, n: int) -> list[int]:
    """The ``n`` worst rows per controller, controller by controller (summary.md's order)."""
    rows = table.to_pylist()
    return [k for c in study.controllers for k in KINDS[study.kind].worst_rows(rows, c)[:n]]


def _same(a, b) -> bool:
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


def write_worst_logs(out, study: Study, table: pa.Table, n: int) -> list[WorstLog]:
    """Replay the ``n`` worst rows per controller of the study in ``out`` with their MCAP logs."""
    logs = []
    for row in worst_row_numbers(table, study, n):
        folder, stored, got = replay(out, row, mcap=True)
        scores = got if isinstance(got, dict) else {"rmse": got}
        logs.append(WorstLog(row, folder, all(_same(v, stored.get(k)) for k, v in scores.items())))
    return logs
