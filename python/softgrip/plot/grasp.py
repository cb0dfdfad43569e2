"""Figures of the two-finger grasp (thesis chapter 7): the locked and shaped systems against
their references (Figs 6-6 to 6-10), both fingers' pressures (Figs 6-12, 6-13), the object's
pose, an animation of the fingers and the object (GIF), the map of where the grasp holds
over gripping-spring stiffness and friction, and a grasp study's drops over the capacity."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..hands.workspace import to_gripper
from .figure import save_figure

__all__ = ["plot_systems", "plot_pressures", "plot_object", "animate", "plot_grasp_map", "plot_capacity_map"]


def plot_systems(runs: dict, path) -> Path:
    """Locked x, y and shaped x, y against their references (Figs 6-6, 6-7, 6-9, 6-10), one
    line per run (name -> GraspResult)."""
    fig = Figure(figsize=(11, 6.5), layout="tight")
    axes = fig.subplots(2, 2, sharex=True)
    first = next(iter(runs.values()))
    for (row, system, ref_key), label in zip(((0, "locked", "xL"), (1, "shaped", "xE")),
                                              ("locked X_L", "shaped X_E")):
        for j, axis in enumerate("xy"):
            ax = axes[row, j]
            ax.plot(first.t, first.reference[ref_key][:, j] * 1e3, "k--", lw=1, label="reference")
            for name, r in runs.items():
                ax.plot(r.t, getattr(r, system)[:, j] * 1e3, lw=1, label=name)
            ax.set_ylabel(f"{label} {axis} [mm]")
            ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    return save_figure(fig, path, dpi=100)


def plot_pressures(run, path, title: str = "") -> Path:
    """Commanded and chamber pressures of both fingers (Figs 6-12, 6-13)."""
    fig = Figure(figsize=(11, 3.5), layout="tight")
    axes = fig.subplots(1, 2, sharey=True)
    for f, ax in enumerate(axes):
        for s in range(2):
            c = 2 * f + s
            ax.plot(run.t, run.p_cmd[:, c], lw=1, label=f"segment {s + 1} command")
            ax.plot(run.t, run.p_chamber[:, c], lw=1, ls=":", label=f"segment {s + 1} chamber")
        ax.set_title(f"finger {f + 1} {title}".strip(), fontsize=9)
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("pressure [bar]")
    axes[0].legend(fontsize=7)
    return save_figure(fig, path, dpi=100)


def plot_object(runs: dict, path) -> Path:
    """The object's pose error (centre - x_L, angle) and the contact normal forces."""
    fig = Figure(figsize=(12, 3.5), layout="tight")
    axes = fig.subplots(1, 3)
    for name, r in runs.items():
        e = r.object_error
        axes[0].plot(r.t, e[:, 0] * 1e3, lw=1, label=f"{name} x")
        axes[0].plot(r.t, e[:, 1] * 1e3, lw=1, ls="--", label=f"{name} y")
        axes[1].plot(r.t, np.degrees(e[:, 2]), lw=1, label=name)
        axes[2].plot(r.t, r.normal_force.sum(axis=1), lw=1, label=name)
    axes[0].set_ylabel("object centre - x_L [mm]")
    axes[1].set_ylabel("object angle error [deg]")
    axes[2].set_ylabel("normal force, both tips [N]")
    for ax in axes:
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return save_figure(fig, path, dpi=100)


def _finger_lines(finger, q, i, base_separation, points: int = 12):
    """Centre line of finger i at angles q (2,), gripper frame (k, 2) [m]."""
    return to_gripper(i, finger.centre_line(np.asarray(q, dtype=float), points), base_separation)


def _square(pose, side):
    c, s = np.cos(pose[2]), np.sin(pose[2])
    R = np.array([[c, -s], [s, c]])
    corners = 0.5 * side * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]])
    return pose[:2] + corners @ R.T


def animate(run, finger1, finger2, path, side: float = 0.02, base_separation: float = 0.2,
            fps: int = 10, speed: float = 1.0) -> Path:
    """GIF of both fingers' centre lines, the object and the locked reference, ``fps`` frames
    per second of simulated time / ``speed``."""
    step = max(1, int(round(speed / (fps * (run.t[1] - run.t[0])))))
    frames = range(0, len(run.t), step)
    fig = Figure(figsize=(5, 5))
    FigureCanvasAgg(fig)  # the frames are drawn off screen, whatever pyplot's backend
    ax = fig.subplots()
    ax.set_xlim(-110, 110)
    ax.set_ylim(160, -10)  # y down, as in the gripper
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm] (down)")
    ax.plot(run.reference["xL"][:, 0] * 1e3, run.reference["xL"][:, 1] * 1e3, "k:", lw=0.8)
    l1, = ax.plot([], [], "C0", lw=3)
    l2, = ax.plot([], [], "C1", lw=3)
    box, = ax.plot([], [], "C2", lw=2)
    label = ax.text(-100, 150, "")

    def draw(k):
        q = run.q[k]
        for line, f, i in ((l1, finger1, 0), (l2, finger2, 1)):
            xy = _finger_lines(f, q[2 * i:2 * i + 2], i, base_separation) * 1e3
            line.set_data(xy[:, 0], xy[:, 1])
        if run.object_enabled:
            sq = _square(run.object[k], side) * 1e3
            box.set_data(sq[:, 0], sq[:, 1])
        label.set_text(f"t = {run.t[k]:.2f} s" + ("  dropped" if run.dropped and run.t[k] >= run.drop_time else ""))
        return l1, l2, box, label

    anim = FuncAnimation(fig, draw, frames=frames, blit=True)
    anim.save(path, writer=PillowWriter(fps=fps))
    return Path(path)


def plot_grasp_map(stiffness: Sequence[float], friction: Sequence[float], held: np.ndarray,
                   drop_time: np.ndarray, path, rule=None) -> Path:
    """Where the grasp holds: held[i, j] for stiffness[i] [N/m], friction[j]; dropped cells show
    their drop time. ``rule`` (friction -> K_s) draws the gripping-spring rule's curve."""
    fig = Figure(figsize=(6, 4.5), layout="tight")
    ax = fig.subplots()
    K, mu = np.asarray(stiffness), np.asarray(friction)
    for i, k in enumerate(K):
        for j, m in enumerate(mu):
            ok = bool(held[i, j])
            ax.scatter(m, k, marker="o" if ok else "x", c="C2" if ok else "C3", s=60)
            if not ok and drop_time[i, j] >= 0:
                ax.annotate(f"{drop_time[i, j]:.1f}s", (m, k), fontsize=7, xytext=(4, 2),
                            textcoords="offset points")
    if rule is not None:
        m = np.linspace(mu.min(), mu.max(), 100)
        ax.plot(m, [rule(v) for v in m], "k--", lw=1, label="rule K_s(mu), safety 1")
        ax.legend(fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("friction coefficient mu")
    ax.set_ylabel("gripping spring K_s [N/m]")
    ax.set_title("o held, x dropped (at t)", fontsize=9)
    ax.grid(alpha=0.3)
    return save_figure(fig, path, dpi=100)


def plot_capacity_map(points: dict, curves: dict, share: float, path, title: str = "") -> Path:
    """A grasp study's runs over (friction, mass [kg]) against what the hand carries.

    points: {"friction", "mass", "dropped"} arrays, one entry per run; curves: label ->
    (friction, capacity [kg]) arrays, each drawn with its ``share`` line (dashed). Masses are
    shown in g."""
    fig = Figure(figsize=(6.4, 4.8), layout="tight")
    ax = fig.subplots()
    mu, mass, dropped = (np.asarray(points[k]) for k in ("friction", "mass", "dropped"))
    dropped = dropped.astype(bool)
    ax.scatter(mu[~dropped], 1e3 * mass[~dropped], marker="o", s=14, c="C2", label=f"held ({int((~dropped).sum())})")
    ax.scatter(mu[dropped], 1e3 * mass[dropped], marker="x", s=18, c="C3", label=f"dropped ({int(dropped.sum())})")
    for i, (label, (m, cap)) in enumerate(curves.items()):
        dot = "o" if len(m) < 2 else None  # a study at one friction: the curve is one point
        line, = ax.plot(m, 1e3 * np.asarray(cap), "-", marker=dot, c="k" if i == 0 else f"C{i + 4}", lw=1.2,
                        label=f"capacity{label}")
        ax.plot(m, 1e3 * share * np.asarray(cap), "--", marker=dot, mfc="none", c=line.get_color(), lw=1.0,
                label=f"{100 * share:.0f} % of capacity{label}")
    ax.set_xlabel("pad friction coefficient")
    ax.set_ylabel("object mass [g]")
    if title:
        ax.set_title(title, fontsize=9)
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    return save_figure(fig, path, dpi=100)
