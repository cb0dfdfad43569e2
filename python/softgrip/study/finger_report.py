"""A finger study's summary (``summary.md``, ``rmse.png``) and the replay of one of its rows.

Rates are reported with their binomial standard error sqrt(p (1 - p) / n); the paired
comparison of two controllers counts, run by run on the same inputs, how often the first
tracks better.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa

from .finger_run import simulate_run
from .report_common import by_controller, design, drawn_columns, rate, worst_cases, write_replay
from .spec_tables import Study

__all__ = ["finger_summary", "write_finger_report", "replay_finger", "worst_rows"]


def finger_summary(t: pa.Table, study: Study, out: str = "DIR") -> str:
    rows = t.to_pylist()
    lines = [f"# Study {study.source}", "",
             f"{design(study)}; RMSE of the true angle over t >= {study.transient:g} s, "
             + ("both segments" if study.fingers == 1 else
                f"every segment of a hand of {study.fingers} fingers (each finger drawn on its own; "
                f"rmse_f1 .. rmse_f{study.fingers} per finger in the table)")
             + f". A run fails on a controller fault, a non-finite RMSE or RMSE > "
             f"{study.fail_rmse:g} rad. Rows present: {len(rows)}.", "",
             "| controller | runs | failed | with faults | RMSE median | p90 | p99 | max | max p_cmd [bar] | run time median [ms] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    by = by_controller(rows, study)
    for c, rs in by.items():
        if not rs:
            continue
        e = np.array([r["rmse"] for r in rs], dtype=float)
        q = np.nanquantile(e, [0.5, 0.9, 0.99])
        lines.append(f"| {c} | {len(rs)} | {rate(sum(r['failed'] for r in rs), len(rs))} | "
                     f"{rate(sum(r['fault_samples'] > 0 for r in rs), len(rs))} | {q[0]:.4f} | {q[1]:.4f} | "
                     f"{q[2]:.4f} | {np.nanmax(e):.4f} | {max(r['max_p_cmd'] for r in rs):.2f} | "
                     f"{1e3 * np.median([r['run_time_s'] for r in rs]):.1f} |")
    lines += _paired(by, study.controllers)
    lines += _cells(by, study)
    lines += _worst(t, study, out)
    return "\n".join(lines) + "\n"


def _paired(by: dict, controllers: list[str]) -> list[str]:
    if len(controllers) < 2:
        return []
    a, b = controllers[:2]
    ea = {r["run"]: r["rmse"] for r in by[a]}
    eb = {r["run"]: r["rmse"] for r in by[b]}
    common = sorted(set(ea) & set(eb))
    if not common:
        return []
    wins = sum(ea[i] < eb[i] for i in common)
    ratio = np.median([ea[i] / eb[i] for i in common])
    return ["", f"Paired, same inputs: {a} tracks better than {b} in {rate(wins, len(common))} of "
                f"{len(common)} runs; median RMSE ratio {a}/{b} {ratio:.2f}."]


def _cells(by: dict, study: Study) -> list[str]:
    if not study.grids:
        return []
    names = [p.column for p in study.grids]
    out = ["", "Per grid cell (RMSE median / p90 [rad], failed):", "",
           "| " + " | ".join(names) + " | controller | median | p90 | failed |",
           "|" + "---|" * (len(names) + 4)]
    for c, rs in by.items():
        for cell in sorted({r["cell"] for r in rs}):
            cr = [r for r in rs if r["cell"] == cell]
            e = np.array([r["rmse"] for r in cr], dtype=float)
            vals = " | ".join(str(cr[0].get(n, cr[0].get(n + "_1"))) for n in names)
            out.append(f"| {vals} | {c} | {np.nanmedian(e):.4f} | {np.nanquantile(e, 0.9):.4f} | "
                       f"{rate(sum(r['failed'] for r in cr), len(cr))} |")
    return out


def worst_rows(rows: list[dict], controller: str) -> list[int]:
    """Row numbers of ``controller``'s runs, worst first: by RMSE, a non-finite one first."""
    idx = [k for k, r in enumerate(rows) if r["controller"] == controller]
    return sorted(idx, key=lambda k: -(rows[k]["rmse"] if np.isfinite(rows[k]["rmse"]) else np.inf))


def _worst(t: pa.Table, study: Study, out: str) -> list[str]:
    return worst_cases(t, study, out, drawn_columns(t, study), worst_rows, "by RMSE",
                       lambda r: f"RMSE {r['rmse']:.4f} rad, faults {r['fault_samples']}")


def write_finger_report(out, study: Study, t: pa.Table) -> Path:
    out = Path(out)
    path = out / "summary.md"
    path.write_text(finger_summary(t, study, str(out)))
    _histogram(t, study, out / "rmse.png")
    return path


def _histogram(t: pa.Table, study: Study, path: Path) -> None:
    from matplotlib.figure import Figure

    from ..plot.figure import save_figure

    rows = t.to_pylist()
    e = [r["rmse"] for r in rows if np.isfinite(r["rmse"]) and r["rmse"] > 0]
    if not e:
        return
    fig = Figure(figsize=(7.0, 3.5), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    bins = np.geomspace(min(e), max(e) * 1.0001, 40)
    for c in study.controllers:
        ax.hist([r["rmse"] for r in rows if r["controller"] == c and np.isfinite(r["rmse"])],
                bins=bins, alpha=0.6, label=c)
    ax.set_xscale("log")
    ax.set_xlabel(f"RMSE over t >= {study.transient:g} s [rad]")
    ax.set_ylabel("runs")
    ax.legend()
    ax.grid(alpha=0.3)
    save_figure(fig, path)


def replay_finger(out: Path, row: int, stored: dict, study: Study, mcap: bool = False) -> tuple[Path, float]:
    """Re-run a finger row: ``replay-ROW/log.csv`` (with ``mcap`` also ``log.mcap``) and
    ``replay-ROW/run.png``; returns (folder, the replayed RMSE)."""
    res, _, _ = simulate_run(study, int(stored["run"]), stored["controller"])
    late = res.t >= study.transient
    rmse = float(np.sqrt(np.mean(res.error[late] ** 2)))
    folder = write_replay(res.record, out, row, int(stored["run"]), mcap)
    _plot_run(res, folder / "run.png", f"row {row}: {stored['controller']}, run {stored['run']}")
    return folder, rmse


def _plot_run(res, path: Path, title: str) -> None:
    from matplotlib.figure import Figure

    from ..plot.figure import save_figure

    fig = Figure(figsize=(8.0, 6.0), layout="constrained")
    ax_q, ax_p = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    for i in range(res.q.shape[1]):
        ax_q.plot(res.t, res.qd[:, i], "k--", lw=0.8)
        ax_q.plot(res.t, res.q[:, i], lw=1, label=f"q{i + 1} (true)")
        ax_p.plot(res.t, res.p_cmd[:, i], lw=1, label=f"p_cmd{i + 1}")
    ax_q.set_ylabel("q [rad] (dashed: q_d)")
    ax_q.set_title(title)
    ax_p.set_ylabel("p [bar]")
    ax_p.set_xlabel("t [s]")
    for ax in (ax_q, ax_p):
        ax.legend(loc="upper right")
        ax.grid(alpha=0.3)
    save_figure(fig, path)
