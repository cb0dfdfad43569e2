"""Figures of the Cartesian tools: the workspace with a reference (``softgrip workspace``) and
the tip error against force (``softgrip identify-compliance``, like thesis Fig 3-15).
Positions are shown in mm in the finger base frame with y down (the rig's fingers hang)."""

from __future__ import annotations

from typing import Optional

import numpy as np
from matplotlib.figure import Figure

from .plotting import PathLike, save_figure

__all__ = ["plot_workspace", "plot_compliance"]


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
