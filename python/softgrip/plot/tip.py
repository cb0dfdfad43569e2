"""Figures of the Cartesian tools: the workspace with a reference (``softgrip workspace``) and
the tip error against force (``softgrip identify-compliance``, like thesis Fig 3-15).
Positions are shown in mm in the finger base frame with y down (the rig's fingers hang).
``plot_tip_runs``: the fingertip controllers on one path under a load window (reproduce 6)."""

from __future__ import annotations

from typing import Optional

import numpy as np
from matplotlib.figure import Figure

from .figure import PathLike, save_figure

__all__ = ["plot_workspace", "plot_compliance", "plot_tip_runs"]


def plot_workspace(kinematic, static, static_ok, path: PathLike, check=None, nearest=None,
                   title: Optional[str] = None):
    """kinematic, static: tips [m] (k, 2); static_ok: q >= 0 mask; check: a PathCheck;
    nearest: (t, xy [m]) of the nearest reachable path."""
    fig = Figure(figsize=(7.0, 7.0), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    mm = 1e3
    ax.plot(kinematic[:, 0] * mm, kinematic[:, 1] * mm, ".", ms=1.5, color="0.75",
            label="kinematic: q in [0, q_max]")
    ax.plot(static[static_ok, 0] * mm, static[static_ok, 1] * mm, ".", ms=2.5, color="C0",
            label="static: p in [0, p_max], q >= 0")
    if (~static_ok).any():
        ax.plot(static[~static_ok, 0] * mm, static[~static_ok, 1] * mm, "x", ms=2.5, color="C1",
                label="static equilibria with q < 0 (not used)")
    if check is not None:
        ax.plot(check.xy[:, 0] * mm, check.xy[:, 1] * mm, "-", color="k", lw=1.2, label="reference")
        out = check.distance > 1e-6
        ax.plot(check.xy[out, 0] * mm, check.xy[out, 1] * mm, ".", color="C3", ms=4,
                label=f"out of static reach (max {check.max_distance * mm:.1f} mm)")
    if nearest is not None:
        ax.plot(nearest[1][:, 0] * mm, nearest[1][:, 1] * mm, "-", color="C2", lw=1.5,
                label="nearest reachable path")
    ax.plot([0], [0], "ks", ms=5)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm] (down along the unbent finger)")
    ax.invert_yaxis()
    ax.set_aspect("equal")
    ax.legend(loc="upper left", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return save_figure(fig, path)


def plot_compliance(result, path: PathLike):
    """Tip error (measured - model) [mm] of the rigid PCC model and of the compliant one against the force
    magnitude [N], horizontal (x) and vertical (y) apart."""
    fig = Figure(figsize=(8.0, 6.0), layout="constrained")
    f = np.linalg.norm(result.force, axis=1)
    for r, (axis, name) in enumerate([(0, "horizontal (x)"), (1, "vertical (y)")]):
        ax = fig.add_subplot(2, 1, r + 1)
        ax.plot(f, (result.tip - result.rigid_tip)[:, axis] * 1e3, "o", ms=3, color="C3",
                label="rigid PCC model")
        ax.plot(f, (result.tip - result.predicted_tip)[:, axis] * 1e3, "o", ms=3, color="C0",
                label="with base and junction compliance")
        ax.axhline(0, color="0.6", lw=0.8)
        ax.set_ylabel(f"{name} error [mm]")
        ax.legend(fontsize=8)
    ax.set_xlabel("tip force |F| [N]")
    return save_figure(fig, path)


def plot_tip_runs(runs: dict, window, path: PathLike, title: str = "", transient: float = 2.0):
    """The path, each controller's true tip (t >= transient) and its error against time, with
    the load window shaded and each run's RMSE in its label. runs: label -> (TipRunResult,
    RMSE [m]), the first run's reference drawn as the path; window: (start, end) [s] of the load."""
    fig = Figure(figsize=(11.0, 5.5), layout="constrained")
    ax_xy, ax_e = fig.add_subplot(1, 2, 1), fig.add_subplot(2, 2, 2)
    ax_f = fig.add_subplot(2, 2, 4, sharex=ax_e)
    first = next(iter(runs.values()))[0]
    ax_xy.plot(first.xd[:, 0] * 1e3, first.xd[:, 1] * 1e3, "k--", lw=1, label="path (reference)")
    for i, (label, (r, rmse)) in enumerate(runs.items()):
        lab = f"{label}: RMSE {rmse * 1e3:.2f} mm"
        on = (r.t >= window[0]) & (r.t < window[1])
        late = r.t >= transient
        ax_xy.plot(r.tip[late, 0] * 1e3, r.tip[late, 1] * 1e3, lw=0.8, color=f"C{i}", label=lab)
        ax_xy.plot(r.tip[on, 0] * 1e3, r.tip[on, 1] * 1e3, ".", ms=1, color=f"C{i}", alpha=0.3)
        ax_e.plot(r.t, np.linalg.norm(r.error, axis=1) * 1e3, lw=0.8, color=f"C{i}", label=lab)
        if "fx_obs" in r.signals:
            ax_f.plot(r.t, r.signals["fx_obs"], lw=0.8, color=f"C{i}", label=f"{label}: observed x")
            ax_f.plot(r.t, r.signals["fy_obs"], lw=0.8, ls=":", color=f"C{i}", label=f"{label}: observed y")
    ax_f.plot(first.t, first.f_tip[:, 0], "k", lw=1, label="applied x")
    ax_f.plot(first.t, first.f_tip[:, 1], "k:", lw=1, label="applied y")
    ax_xy.set_aspect("equal")
    ax_xy.invert_yaxis()  # y down: the finger hangs
    ax_xy.set_xlabel("x [mm]")
    ax_xy.set_ylabel("y [mm]")
    ax_xy.legend(fontsize=7, loc="best")
    ax_xy.set_title(f"path and true tips, t >= {transient:g} s (dots: under the load)", fontsize=9)
    ax_e.set_yscale("log")
    ax_e.set_ylim(bottom=1e-3)  # [mm]: the start's exact 0 is off the scale
    ax_e.set_ylabel("|tip - x_d| [mm]")
    ax_e.legend(fontsize=7)
    ax_f.set_ylabel("tip force [N]")
    ax_f.set_xlabel("t [s]")
    ax_f.legend(fontsize=6, ncol=2)
    for ax in (ax_e, ax_f):
        ax.axvspan(window[0], window[1], color="0.85", zorder=0)
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)
