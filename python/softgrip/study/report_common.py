"""What the reports of every kind of study share: a rate with its binomial standard error,
what a study ran, its rows per controller, the drawn input columns, a number as the tables
print it, the worst-cases section, and a replay's folder and logs.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Callable

import pyarrow as pa

from . import distributions as D
from .spec_tables import Study

__all__ = ["rate", "design", "by_controller", "drawn_columns", "fmt", "worst_cases", "write_logs", "write_replay",
           "WORST"]

WORST = 5  # worst cases listed per controller


def rate(k: int, n: int) -> str:
    if n == 0:
        return "-"
    p = k / n
    return f"{100 * p:.1f} % ± {100 * math.sqrt(p * (1 - p) / n):.1f}"


def design(study: Study, plant: str = "") -> str:
    """What a study ran, as its summary opens: runs, controllers, (``plant``,) seed, duration,
    reference."""
    return (f"{study.total_runs} runs x {len(study.controllers)} controller(s) ({', '.join(study.controllers)}), "
            f"{plant}seed {study.seed}, {study.duration:g} s each, reference {study.reference}")


def by_controller(rows: list[dict], study: Study) -> dict:
    """The table's rows per controller, in the study's order of controllers."""
    return {c: [r for r in rows if r["controller"] == c] for c in study.controllers}


def drawn_columns(t: pa.Table, study: Study) -> list[str]:
    """The table's columns of the inputs that vary (distributions and grids), not constants."""
    drawn = {p.column for p in study.parameters if isinstance(p.value, D.Distribution)}
    return [c for c in t.column_names if c in drawn or c.rsplit("_", 1)[0] in drawn]


def fmt(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def worst_cases(t: pa.Table, study: Study, out: str, inputs: list[str], order: Callable,
                ordered_by: str, describe: Callable) -> list[str]:
    """The summary's worst cases: per controller its first ``WORST`` rows in
    ``order(rows, controller)`` (the kind's ``worst_rows``, described as ``ordered_by``), each
    as ``describe(row)`` and its drawn ``inputs``, and how to replay one."""
    rows = t.to_pylist()
    lines = ["", f"## Worst cases ({WORST} per controller, {ordered_by})", "",
             f"Re-run one with `softgrip sweep --replay {out} ROW` (its log and plot; with `--mcap` "
             "the log as MCAP too).", ""]
    for c in study.controllers:
        for k in order(rows, c)[:WORST]:
            r = rows[k]
            shown = ", ".join(f"{n}={fmt(r[n])}" for n in inputs if r.get(n) is not None)
            lines.append(f"- row {k}: {c}, run {r['run']}, {describe(r)}: {shown}")
    return lines


def write_replay(rec, out, row: int, run: int, mcap: bool) -> Path:
    """A replayed row's folder ``out/replay-ROW`` with its record (:func:`write_logs`), whose
    settings name the study folder, the row and the run."""
    folder = Path(out) / f"replay-{row}"
    folder.mkdir(exist_ok=True)
    rec.settings.update({"study": str(out), "row": row, "run": run})
    write_logs(rec, folder, mcap)
    return folder


def write_logs(rec, folder: Path, mcap: bool) -> None:
    """The run's record as ``log.csv`` (docs/conventions.md section 5) and, with ``mcap``,
    ``log.mcap`` (softgrip.rig.mcap_log: needs the mcap package, softgrip[views])."""
    rec.write(folder / "log.csv")
    if mcap:
        rec.write_mcap(folder / "log.mcap")
