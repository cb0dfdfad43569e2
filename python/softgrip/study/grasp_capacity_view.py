"""The drop map over the capacity in a grasp study's report: ``capacity_map.csv`` (one row per
result row, with its capacity), ``capacity_map.png`` (held and dropped runs in (friction,
mass) under the capacity curve and its 80 % line) and the counts summary.md gives
(grasp_capacity_map has the computation and what it takes from each run)."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np
import pyarrow as pa

from .grasp_capacity_map import CSV_COLUMNS, SHARE, capacity_counts, capacity_rows
from .spec_tables import Study

__all__ = ["capacity_section", "write_capacity_csv", "CSV_NAME", "PNG_NAME"]

CSV_NAME, PNG_NAME = "capacity_map.csv", "capacity_map.png"


def write_capacity_csv(path: Path, rows: list[dict]) -> None:
    from ..rig.log import atomic_write_text

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow([int(r[c]) if isinstance(r[c], bool) else (repr(r[c]) if isinstance(r[c], float) else r[c])
                    for c in CSV_COLUMNS])
    atomic_write_text(path, buf.getvalue())


def _labelled(curves: dict) -> dict:
    many = len(curves) > 1
    return {(f" (side {1e3 * c.side:.1f} mm, p_max {c.p_max:g} bar)" if many else ""): v for c, v in curves.items()}


def _counts_lines(rows: list[dict], study: Study) -> list[str]:
    pct = f"{100 * SHARE:.0f} %"
    lines = [f"| controller | runs started | below {pct} of capacity | of those dropped | {pct}-100 % (dropped) | "
             f"beyond capacity | of those held |", "|" + "---|" * 7]
    for c in study.controllers:
        n = capacity_counts(rows, c)
        if n["runs"]:
            lines.append(f"| {c} | {n['runs']} | {n['below']} | {n['below_dropped']} | {n['middle']} "
                         f"({n['middle_dropped']}) | {n['beyond']} | {n['beyond_held']} |")
    return lines


def capacity_section(t: pa.Table, study: Study, out: Path) -> list[str]:
    """summary.md's section on the capacity; writes the CSV and PNG into ``out``. A study the
    capacity cannot be applied to gets the reason in the section and no files."""
    from ..plot.grasp import plot_capacity_map

    head = ["", "## Drops over the capacity", ""]
    try:
        rows, curves = capacity_rows(t, study)
    except ValueError as exc:
        return head + [f"No capacity map: {exc}."]
    write_capacity_csv(out / CSV_NAME, rows)
    started = [r for r in rows if not r["error"]]
    if started:
        pts = {k: np.array([r[src] for r in started]) for k, src in
               (("friction", "friction"), ("mass", "mass_kg"), ("dropped", "dropped"))}
        plot_capacity_map(pts, _labelled(curves), SHARE, out / PNG_NAME,
                          title=f"{Path(study.source).name}: {study.plant} plant, o held, x dropped")
    c0, (mu, _) = next(iter(curves.items()))
    exact = sum(r["capacity_exact"] for r in rows)
    return head + [
        f"Each run's capacity: the heaviest object two of its fingers carry at any constant squeeze within p_max "
        f"(softgrip.hands.capacity){_cap_note(c0)}, at its width, against a disturbance of {c0.disturbance:g} N (the tip forces' "
        f"sum) and the path's {c0.acceleration:.3f} m/s^2, on a curve computed at {mu.size} friction(s) "
        f"({mu.min():.3g}-{mu.max():.3g}) and read at the run's friction ({exact} of {len(rows)} rows exactly at "
        f"a curve point, the rest linear between). `{CSV_NAME}` has every row, `{PNG_NAME}` the map.", ""] + \
        _counts_lines(rows, study)


def _cap_note(ctx) -> str:
    if np.isinf(ctx.squeeze_max):
        return ""
    return f", the pads pressing at most the grip law's {ctx.squeeze_max:g} N (grip_force_max)"
