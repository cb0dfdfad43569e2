"""A study's summary (``summary.md`` and its figure) and the replay of one of its rows, each
the study kind's own (:data:`softgrip.study.kinds.KINDS`).

Rates are reported with their binomial standard error sqrt(p (1 - p) / n).
"""

from __future__ import annotations

from pathlib import Path

import pyarrow as pa

from .kinds import KINDS
from .report_common import WORST, write_logs
from .results import ResultStore
from .spec import Study, parse_spec

__all__ = ["summary", "write_report", "replay", "worst_rows", "write_logs", "WORST"]


def summary(t: pa.Table, study: Study, out: str = "DIR") -> str:
    return KINDS[study.kind].summary(t, study, out)


def write_report(out, study: Study, t: pa.Table) -> Path:
    return KINDS[study.kind].write_report(out, study, t)


def worst_rows(rows: list[dict], controller: str, kind: str = "finger") -> list[int]:
    """Row numbers of ``controller``'s runs, worst first, as the ``kind``'s summary orders them."""
    return KINDS[kind].worst_rows(rows, controller)


def replay(out, row: int, mcap: bool = False) -> tuple[Path, dict, object]:
    """Re-run row ``row`` of a study folder: writes ``replay-ROW/log.csv`` (the rig log), with
    ``mcap`` also ``replay-ROW/log.mcap`` (the same record for Foxglove, docs/views.md), and
    ``replay-ROW/run.png``; returns (folder, the stored row, the replayed RMSE). A grasp
    study's row: the replayed scores (a dict of its metric columns) in place of the RMSE
    (grasp_report.replay_grasp)."""
    out = Path(out)
    t = ResultStore.read(out)
    if not 0 <= row < t.num_rows:
        raise ValueError(f"row {row}: {out}/results.parquet has rows 0..{t.num_rows - 1}")
    stored = t.slice(row, 1).to_pylist()[0]
    study = parse_spec((out / ResultStore.SPEC).read_text(), str(out / ResultStore.SPEC))
    folder, score = KINDS[study.kind].replay(out, row, stored, study, mcap)
    return folder, stored, score
