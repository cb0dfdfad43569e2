"""Chapter 5 of the thesis: bending-angle control of the soft finger on the virtual rig.

Protocols (thesis section 5.2/5.3), each run for 20 s at 1 kHz on the default virtual rig
(flex noise, ADC, 30 Hz low-pass, pneumatic lag and slew limit, p_max 2 bar) with the
controllers' parameter estimates 30 % low (masses, stiffness and damping x 0.7):

- adaptive-sliding, free motion:        q_d = 0.8 + 0.4 sin 2t (both segments)
- adaptive-sliding, constrained motion: q_d = 0.7 + 0.3 sin 2t against the compliant obstacle
- PID, free and constrained:            q_d1 = 0.8 + 0.4 sin 3t, q_d2 = 0.8 + 0.4 sin(3t + 1.57)

and, for a fair comparison, each controller also on the other's reference. RMSE of the true
bending angle excludes the transient: only samples with t >= 5 s count (the thesis says it
excluded transients but not how; 5 s covers the start-up and the fastest adaptation).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from .. import _core
from ..finger.control import AdaptiveSlidingController, ClosedLoopResult, PidController, simulate_closed_loop
from ..finger.model import Finger
from ..finger import references
from .report import ChapterReport

TITLE = "Bending angle control of the soft finger"

#: Thesis Table 4.3 (real rig), RMSE [rad] of segment 1 (upper) and 2 (lower).
THESIS_RMSE = {
    ("adaptive_sliding", "free"): (0.0323, 0.0303),
    ("adaptive_sliding", "constrained"): (0.0328, 0.0226),
    ("pid", "free"): (0.0342, 0.0181),
    ("pid", "constrained"): (0.0747, 0.0303),
}

#: The compliant obstacle of the constrained experiments: a soft foam wall at x = 85 mm (base
#: frame, normal -x). The tip's x ranges 56..104 mm over q = 0.4..1.0 rad, so the wall is met
#: in the upper half of every cycle with up to ~0.4 N; the thesis gives no numbers for its
#: "resilient obstacle".
OBSTACLE = {"point": [0.085, 0.0], "normal": [-1.0, 0.0], "stiffness": 20.0, "damping": 0.1}
ESTIMATE_SCALE = 0.7
DURATION = 20.0
TRANSIENT = 5.0
SEED = 5


@dataclass
class Run:
    controller: str
    mode: str          # "free" or "constrained"
    reference: str     # "adaptive" or "pid" protocol
    result: ClosedLoopResult

    @property
    def thesis_protocol(self) -> bool:
        return (self.controller == "adaptive_sliding") == (self.reference == "adaptive")


def controller_estimate(truth: Finger, scale: float = ESTIMATE_SCALE) -> Finger:
    """The controllers' model: masses, stiffness and damping scaled by `scale`."""
    return truth.replace(masses=list(scale * np.asarray(truth.masses)),
                         stiffness=list(scale * np.asarray(truth.stiffness)),
                         damping=list(scale * np.asarray(truth.damping)))


def rig_config(mode: str, seed: int = SEED) -> dict:
    cfg = {"seed": seed}
    if mode == "constrained":
        cfg["obstacle"] = dict(OBSTACLE)
    return cfg


def make_controller(kind: str, estimate: Finger):
    if kind == "pid":
        return PidController(estimate)
    return AdaptiveSlidingController(estimate, preset="thesis")  # Table 4.1, as the thesis ran


def make_reference(protocol: str, mode: str):
    if protocol == "pid":
        return references.thesis_pid()
    return references.thesis_adaptive_free() if mode == "free" else references.thesis_adaptive_constrained()


def run_one(kind: str, mode: str, protocol: str, *, duration: float = DURATION,
            truth: Optional[Finger] = None, seed: int = SEED) -> Run:
    truth = truth or Finger.thesis()
    rig = _core.VirtualRig(truth, rig_config(mode, seed))
    ctrl = make_controller(kind, controller_estimate(truth))
    res = simulate_closed_loop(rig, ctrl, make_reference(protocol, mode), duration)
    return Run(kind, mode, protocol, res)


def run_all(duration: float = DURATION, progress: Optional[Callable] = None) -> list[Run]:
    combos = [(k, m, p) for m in ("free", "constrained") for p in ("adaptive", "pid")
              for k in ("adaptive_sliding", "pid")]
    runs = []
    for i, (k, m, p) in enumerate(combos):
        if progress:
            progress(i, len(combos), f"{k} {m} ({p} reference)")
        runs.append(run_one(k, m, p, duration=duration))
    if progress:
        progress(len(combos), len(combos), "done")
    return runs


# ---- output ----------------------------------------------------------------------------------

def _table(runs: list[Run], transient: float) -> list[dict]:
    rows = []
    for r in runs:
        e = r.result.rmse(transient)
        th = THESIS_RMSE.get((r.controller, r.mode)) if r.thesis_protocol else None
        rows.append({
            "controller": r.controller, "mode": r.mode, "reference": r.reference,
            "thesis_protocol": r.thesis_protocol,
            "rmse_seg1": float(e[0]), "rmse_seg2": float(e[1]),
            "thesis_seg1": th[0] if th else float("nan"), "thesis_seg2": th[1] if th else float("nan"),
            "p_cmd_max": float(r.result.p_cmd.max()), "p_cmd_min": float(r.result.p_cmd.min()),
            "max_tip_force": float(np.abs(r.result.f_tip).max()),
            "faults": int(np.count_nonzero(r.result.fault)),
        })
    return rows


def _write_csv(rows: list[dict], path: Path) -> Path:
    keys = list(rows[0])
    with path.open("w") as fh:
        fh.write(",".join(keys) + "\n")
        for row in rows:
            fh.write(",".join(f"{row[k]:.6g}" if isinstance(row[k], float) else str(row[k])
                              for k in keys) + "\n")
    return path


def _plots(runs: list[Run], out: Path, transient: float) -> list[Path]:
    from matplotlib.figure import Figure

    from ..plot.figure import save_figure

    figs = []
    thesis_runs = [r for r in runs if r.thesis_protocol]
    for r in thesis_runs:
        res = r.result
        fig = Figure(figsize=(9, 8), layout="tight")
        ax = fig.subplots(3, 1, sharex=True)
        for i, c in enumerate(("C0", "C1")):
            ax[0].plot(res.t, res.qd[:, i], "--", color=c, lw=1, label=f"q_d{i + 1}")
            ax[0].plot(res.t, res.q[:, i], color=c, lw=1.2, label=f"q_{i + 1}")
            ax[1].plot(res.t, res.error[:, i], color=c, lw=1, label=f"segment {i + 1}")
            ax[2].plot(res.t, res.p_cmd[:, i], color=c, lw=1, label=f"p_cmd{i + 1}")
            ax[2].plot(res.t, res.p_chamber[:, i], ":", color=c, lw=1, label=f"chamber {i + 1}")
        ax[0].set_ylabel("bending angle [rad]")
        ax[1].set_ylabel("error q - q_d [rad]")
        ax[2].set_ylabel("pressure [bar]")
        ax[2].set_xlabel("t [s]")
        for a in ax:
            a.axvline(transient, color="0.7", lw=0.8)
            a.grid(alpha=0.3)
            a.legend(loc="upper right", fontsize=7, ncol=4)
        ax[0].set_title(f"{r.controller}, {r.mode} motion (thesis protocol); grey line: end of "
                        f"the excluded transient")
        figs.append(save_figure(fig, out / f"ch5_{r.controller}_{r.mode}.png"))
    # Figs 4-20/4-21: both controllers on the same reference.
    for mode in ("free", "constrained"):
        for protocol in ("adaptive", "pid"):
            pair = [r for r in runs if r.mode == mode and r.reference == protocol]
            fig = Figure(figsize=(9, 6), layout="tight")
            ax = fig.subplots(2, 1, sharex=True)
            for r in pair:
                for i in range(2):
                    ax[i].plot(r.result.t, r.result.error[:, i], lw=1,
                               label=f"{r.controller} (RMSE {r.result.rmse(transient)[i]:.4f} rad)")
            for i in range(2):
                ax[i].set_ylabel(f"error seg {i + 1} [rad]")
                ax[i].grid(alpha=0.3)
                ax[i].legend(fontsize=8)
                ax[i].axvline(transient, color="0.7", lw=0.8)
            ax[1].set_xlabel("t [s]")
            ax[0].set_title(f"PID vs adaptive-sliding, {mode} motion, {protocol} reference")
            figs.append(save_figure(fig, out / f"ch5_compare_{mode}_{protocol}_reference.png"))
    # Force estimate and contact force of the adaptive constrained run.
    r = next(r for r in runs if r.controller == "adaptive_sliding" and r.mode == "constrained"
             and r.reference == "adaptive")
    fig = Figure(figsize=(9, 3.5), layout="tight")
    ax = fig.subplots()
    ax.plot(r.result.t, r.result.f_tip[:, 0], label="true contact force f_x")
    ax.plot(r.result.t, r.result.signals["fx_hat"], label="F_hat x")
    ax.plot(r.result.t, r.result.signals["fy_hat"], label="F_hat y")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("force [N]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("adaptive-sliding, constrained: external-force estimate (absorbs model error too)")
    figs.append(save_figure(fig, out / "ch5_force_estimate.png"))
    return figs


def run(out: Path, *, quick: bool = False, progress=None) -> ChapterReport:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # The eight 20 s runs take a few seconds in all, so `quick` keeps them (a shorter run would
    # compare the adaptive controller before it has adapted: it overtakes PID on its own slow
    # reference only after ~10 s, see docs/control.md); it only skips writing the rig logs.
    duration, transient = DURATION, TRANSIENT
    runs = run_all(duration, progress)
    rows = _table(runs, transient)
    table = _write_csv(rows, out / "ch5_rmse.csv")
    figs = _plots(runs, out, transient)
    tables = {"rmse": table}
    if not quick:  # the thesis-protocol runs as rig logs (~8 MB each)
        for r in runs:
            if r.thesis_protocol:
                name = f"riglog_{r.controller}_{r.mode}"
                tables[name] = r.result.to_riglog().write_csv(out / f"ch5_{name}.csv")

    def find(k, m, p):
        return next(r for r in rows if r["controller"] == k and r["mode"] == m and r["reference"] == p)

    checks = {}
    for m in ("free", "constrained"):
        for p in ("adaptive", "pid"):
            a, b = find("adaptive_sliding", m, p), find("pid", m, p)
            ok = a["rmse_seg1"] + a["rmse_seg2"] < b["rmse_seg1"] + b["rmse_seg2"]
            checks[f"adaptive beats PID, {m}, {p} reference"] = bool(ok)
    checks["commands within [0, p_max] and finite"] = all(
        0.0 <= r["p_cmd_min"] and r["p_cmd_max"] <= 2.0 for r in rows)
    checks["no controller faults"] = all(r["faults"] == 0 for r in rows)

    lines = [f"Virtual rig defaults (noise, 30 Hz filter, ADC, pneumatic lag 30/50 ms, 20 bar/s, "
             f"p_max 2 bar), controller estimates x{ESTIMATE_SCALE} of the true masses, "
             f"stiffness and damping, {duration:g} s at 1 kHz. Constrained: foam wall at "
             f"x = {OBSTACLE['point'][0] * 1e3:g} mm, {OBSTACLE['stiffness']:g} N/m. "
             f"RMSE of the true angle over t >= {transient:g} s (transient excluded).", "",
             "| controller | mode | reference | RMSE seg1 [rad] | RMSE seg2 [rad] | thesis seg1 | thesis seg2 |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        th1 = f"{r['thesis_seg1']:.4f}" if r["thesis_protocol"] else "–"
        th2 = f"{r['thesis_seg2']:.4f}" if r["thesis_protocol"] else "–"
        lines.append(f"| {r['controller']} | {r['mode']} | {r['reference']} | "
                     f"{r['rmse_seg1']:.4f} | {r['rmse_seg2']:.4f} | {th1} | {th2} |")
    lines += ["", "Thesis values are the real rig's (Table 4.3); rows without them are the fair "
              "comparison on the other controller's reference.", ""]
    better = [k for k, v in checks.items() if k.startswith("adaptive beats") and v]
    lines.append(f"Adaptive-sliding has the lower summed RMSE in {len(better)} of 4 "
                 f"same-reference comparisons.")
    lines += ["", *[f"![{p.stem}]({p.name})" for p in figs]]
    return ChapterReport(chapter=5, title=TITLE, markdown="\n".join(lines),
                         tables=tables, figures=figs, checks=checks)
