"""Figures of identification and validation (thesis Figs 3-10 to 3-13), drawn apart from the
computations (``identify`` returns a result, ``plot_identification`` draws it).

Matplotlib's object API with the Agg canvas is used (no pyplot state), so the functions work
headless and from threads. Angles are shown in rad, pressures in bar, time in s.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Sequence, Union

import numpy as np
from matplotlib.figure import Figure

from ..rig.log import RigLog
from .figure import PathLike, save_figure

__all__ = ["plot_validation", "plot_identification", "plot_pressures", "save_figure"]

def _new(rows: int, height: float = 2.4) -> tuple[Figure, list]:
    fig = Figure(figsize=(8.0, height * rows), layout="constrained")
    axes = [fig.add_subplot(rows, 1, r + 1) for r in range(rows)]
    return fig, axes


def plot_pressures(t: np.ndarray, p: np.ndarray, path: PathLike,
                   title: str = "Input pressure (cf. thesis Fig. 3-10)") -> Path:
    fig, (ax,) = _new(1, 3.0)
    for i in range(p.shape[1]):
        ax.plot(t, p[:, i], lw=1, label=f"segment {i + 1}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("p [bar]")
    ax.set_title(title)
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def plot_validation(result, path: PathLike, title: Optional[str] = None,
                    labels: Sequence[str] = ("measured (flex sensor)", "model")) -> Path:
    """Pressures, measured vs simulated angle per segment, and the errors (Figs 3-10..3-13)."""
    n = result.q_measured.shape[1]
    fig, axes = _new(n + 2)
    t = result.t
    for i in range(n):
        axes[0].plot(t, result.p[:, i], lw=1, label=f"p_{i + 1}")
    axes[0].set_ylabel("p [bar]")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(title or "Model validation driven by the measured pressures")
    for i in range(n):
        ax = axes[i + 1]
        ax.plot(t, result.q_measured[:, i], lw=1, label=labels[0])
        ax.plot(t, result.q_simulated[:, i], lw=1, ls="--", label=labels[1])
        ax.set_ylabel(f"q_{i + 1} [rad]")
        ax.legend(loc="upper right", fontsize=8)
        ax.text(0.01, 0.9, f"RMSE {result.rmse[i]:.4f} rad", transform=ax.transAxes, fontsize=8)
    for i in range(n):
        axes[-1].plot(t, result.error[:, i], lw=1, label=f"segment {i + 1}")
    axes[-1].set_ylabel("model - measured [rad]")
    axes[-1].set_xlabel("t [s]")
    axes[-1].legend(loc="upper right", fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    return save_figure(fig, path)


def plot_identification(result, log: RigLog, path: PathLike, cutoff: Optional[float] = 30.0) -> Path:
    """Measured angles and the identified model's simulated sensor angles, with residuals and
    the parameter table in the title block."""
    from ..finger.validation import validate

    v = validate(log, result.finger, cutoff=cutoff, chain=getattr(result, "sensor", None))
    rows = result.table()
    n = result.finger.n
    lines = ["   ".join(f"{name} = {val:.4g} ± {se:.2g} {unit}" for name, unit, val, se in
                        rows[k * n:(k + 1) * n]) for k in range(len(rows) // n)]
    title = (f"{result.method} identification of {Path(log.source).name if log.source else 'log'}"
             f" (condition number {result.condition_number:.3g})\n" + "\n".join(lines))
    return plot_validation(v, path, title=title, labels=("measured", "identified model"))
