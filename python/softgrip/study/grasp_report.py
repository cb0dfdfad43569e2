"""A grasp study's summary (``summary.md``, ``drops.png``, the drop map over the capacity
``capacity_map.png`` and ``capacity_map.csv``) and the replay of one of its rows.

Rates carry their binomial standard error sqrt(p (1 - p) / n). The drop rate is also given
against each drawn input, in four equal-width bins of its drawn range.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa

from .draw import draw_inputs
from .grasp_capacity_view import capacity_section
from .grasp_run import grasp_metrics, simulate_grasp_run
from .report_common import WORST, by_controller, design, drawn_columns, rate, worst_cases, write_replay
from .spec_tables import Study

__all__ = ["grasp_summary", "write_grasp_report", "replay_grasp", "worst_rows", "WORST", "BINS"]

BINS = 4


def _drawn(t: pa.Table, study: Study) -> list[str]:
    return [c for c in drawn_columns(t, study) if t.schema.field(c).type != pa.string()]


def _q(rows, key, q) -> float:
    v = np.array([r[key] for r in rows], dtype=float)
    v = v[np.isfinite(v)]
    return float(np.quantile(v, q)) if v.size else float("nan")


def grasp_summary(t: pa.Table, study: Study, out: str = "DIR") -> str:
    rows = t.to_pylist()
    lines = [f"# Grasp study {study.source}", "",
             f"{design(study, plant=f'{study.plant} plant, ')}; "
             f"RMSE over t >= {study.transient:g} s (a dropped object's run up to its drop). A run fails when the "
             f"object drops, on a controller fault, or a non-finite score. Rows present: {len(rows)}.", "",
             "| controller | runs | dropped | failed | with faults | start unreachable | drop time median [s] | "
             "locked x / y RMSE median [mm] | object x / y RMSE median [mm] | max slip median / max [mm] | "
             "max p_cmd [bar] | run time median [ms] |",
             "|" + "---|" * 12]
    by = by_controller(rows, study)
    for c, rs in by.items():
        if not rs:
            continue
        n = len(rs)
        mm = lambda key: 1e3 * _q(rs, key, 0.5)  # noqa: E731
        lines.append(
            f"| {c} | {n} | {rate(sum(bool(r['dropped']) for r in rs), n)} | {rate(sum(r['failed'] for r in rs), n)} | "
            f"{rate(sum(r['fault_samples'] > 0 for r in rs), n)} | {sum(bool(r['error']) for r in rs)} | "
            f"{_q(rs, 'drop_time', 0.5):.2f} | {mm('rmse_locked_x'):.2f} / {mm('rmse_locked_y'):.2f} | "
            f"{mm('rmse_object_x'):.2f} / {mm('rmse_object_y'):.2f} | {mm('max_slip'):.2f} / "
            f"{1e3 * _q(rs, 'max_slip', 1.0):.2f} | {_q(rs, 'max_p_cmd', 1.0):.2f} | "
            f"{1e3 * _q(rs, 'run_time_s', 0.5):.0f} |")
    lines += _by_input(t, study, by)
    lines += _worst(t, study, out)
    return "\n".join(lines) + "\n"


def _by_input(t: pa.Table, study: Study, by: dict) -> list[str]:
    out = []
    for col in _drawn(t, study):
        for c, rs in by.items():
            x = np.array([r[col] for r in rs], dtype=float)
            if not rs or not np.isfinite(x).any() or np.nanmin(x) == np.nanmax(x):
                continue
            edges = np.linspace(np.nanmin(x), np.nanmax(x), BINS + 1)
            k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, BINS - 1)
            cells = []
            for b in range(BINS):
                sel = [r for r, kk in zip(rs, k) if kk == b]
                cells.append(rate(sum(bool(r["dropped"]) for r in sel), len(sel)) + f" (n={len(sel)})")
            if not out:
                out = ["", f"Drop rate against each drawn input ({BINS} equal bins of its drawn range):", ""]
            out += [f"| {col} ({c}) | " + " | ".join(f"{edges[b]:.4g}-{edges[b + 1]:.4g}" for b in range(BINS)) + " |",
                    "|" + "---|" * (BINS + 1),
                    "| dropped | " + " | ".join(cells) + " |", ""]
    return out


def worst_rows(rows: list[dict], controller: str) -> list[int]:
    """Row numbers of ``controller``'s runs, worst first: unstarted, then dropped (earliest
    first), then by the locked system's RMSE (x and y together)."""
    def badness(k):
        r = rows[k]
        e = float(np.hypot(r["rmse_locked_x"], r["rmse_locked_y"]))
        return (not r["error"], not r["dropped"], r["drop_time"] if r["dropped"] else 0.0,
                -(e if np.isfinite(e) else np.inf))
    return sorted((k for k, r in enumerate(rows) if r["controller"] == controller), key=badness)


def _worst(t: pa.Table, study: Study, out: str) -> list[str]:
    return worst_cases(t, study, out, _drawn(t, study), worst_rows,
                       "drops first, earliest first, then by locked RMSE", _worst_case)


def _worst_case(r: dict) -> str:
    what = (f"not started ({r['error']})" if r["error"] else
            f"dropped at {r['drop_time']:.3f} s" if r["dropped"] else "held")
    return (f"{what}, locked RMSE x/y {1e3 * r['rmse_locked_x']:.2f}/{1e3 * r['rmse_locked_y']:.2f} mm, "
            f"max slip {1e3 * r['max_slip']:.2f} mm, faults {r['fault_samples']}")


def write_grasp_report(out, study: Study, t: pa.Table) -> Path:
    out = Path(out)
    path = out / "summary.md"
    text = grasp_summary(t, study, str(out))
    if t.num_rows:
        text += "\n".join(capacity_section(t, study, out)) + "\n"
    path.write_text(text)
    _drops(t, study, out / "drops.png")
    return path


def _drops(t: pa.Table, study: Study, path: Path) -> None:
    """Held and dropped runs over the first two drawn inputs."""
    from matplotlib.figure import Figure

    from ..plot.figure import save_figure

    cols = _drawn(t, study)
    rows = t.to_pylist()
    if len(cols) < 2 or not rows:
        return
    x, y = cols[:2]
    fig = Figure(figsize=(5.5, 4.5), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    for dropped, style, label in ((False, dict(marker="o", color="tab:green"), "held"),
                                  (True, dict(marker="x", color="tab:red"), "dropped")):
        sel = [r for r in rows if bool(r["dropped"]) == dropped]
        ax.scatter([r[x] for r in sel], [r[y] for r in sel], s=14, label=f"{label} ({len(sel)})", **style)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.legend()
    ax.grid(alpha=0.3)
    save_figure(fig, path)


def replay_grasp(out: Path, row: int, stored: dict, study: Study, mcap: bool = False) -> tuple[Path, dict]:
    """Re-run a grasp row: ``replay-ROW/log.csv`` (with ``mcap`` also ``log.mcap``) and
    ``replay-ROW/run.png`` (locked and shaped systems against their references); returns
    (folder, the replayed scores)."""
    from ..plot.grasp import plot_systems

    values = draw_inputs(study, int(stored["run"]))
    res, _ = simulate_grasp_run(study, values, stored["controller"])
    folder = write_replay(res.record, out, row, int(stored["run"]), mcap)
    what = f"dropped at {res.drop_time:.2f} s" if res.dropped else "held"
    plot_systems({f"row {row}: {stored['controller']}, run {stored['run']} ({what})": res}, folder / "run.png")
    return folder, grasp_metrics(study, res)
