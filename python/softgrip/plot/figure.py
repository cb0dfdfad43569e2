"""Saving a figure: the one way every figure of softgrip reaches a file."""

from __future__ import annotations

from pathlib import Path
from typing import Union

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["save_figure", "PathLike"]

PathLike = Union[str, Path]


def save_figure(fig: Figure, path: PathLike, dpi: float = 110) -> Path:
    """Save as PNG via a temporary file, so a failed save leaves nothing half-written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    FigureCanvasAgg(fig)
    fig.savefig(tmp, dpi=dpi)
    tmp.replace(path)
    return path
