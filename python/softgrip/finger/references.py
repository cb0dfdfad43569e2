"""Reference generators for bending-angle control: q_d(t) with analytic dq_d and ddq_d.

The generators are C++ objects (the same ones a closed-loop run or the rig loop evaluates
every period); this module builds them from numbers, scalars broadcasting to every segment.

Examples
--------
>>> import numpy as np
>>> from softgrip.finger import references
>>> r = references.sinusoid(offset=0.8, amplitude=0.4, omega=2.0, n=2)
>>> q, dq, ddq = r.at(0.0)
>>> np.round(q, 3), np.round(dq, 3)
(array([0.8, 0.8]), array([0.8, 0.8]))
"""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Union

import numpy as np

from .. import _core

Reference = _core.Reference

__all__ = [
    "Reference", "sinusoid", "smooth_step", "spline", "spline_from_file", "stacked",
    "thesis_adaptive_free", "thesis_adaptive_constrained", "thesis_pid",
]


def _per_segment(value, n: int, name: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        return np.full(n, float(a))
    if a.shape != (n,):
        raise ValueError(f"{name}: expected a number or shape ({n},), got shape {a.shape}")
    return a


def _segments(*values, n=None) -> int:
    if n is not None:
        return int(n)
    sizes = {np.size(v) for v in values if np.ndim(v) > 0}
    if len(sizes) > 1:
        raise ValueError(f"per-segment arguments disagree in length: {sorted(sizes)}")
    return sizes.pop() if sizes else 2


def sinusoid(offset, amplitude, omega, phase=0.0, *, n=None) -> Reference:
    """q_d,i = offset_i + amplitude_i sin(omega_i t + phase_i) [rad]; omega in rad/s.

    Scalars apply to every segment; ``n`` (default: from the vector arguments, else 2) is the
    number of segments.
    """
    n = _segments(offset, amplitude, omega, phase, n=n)
    return _core.sinusoid_reference(_per_segment(offset, n, "offset"),
                                    _per_segment(amplitude, n, "amplitude"),
                                    _per_segment(omega, n, "omega"),
                                    _per_segment(phase, n, "phase"))


def smooth_step(q0, q1, t0: float, duration: float, *, n=None) -> Reference:
    """Minimum-jerk (quintic) step from q0 to q1 [rad] over [t0, t0 + duration] [s]."""
    n = _segments(q0, q1, n=n)
    return _core.smooth_step_reference(_per_segment(q0, n, "q0"), _per_segment(q1, n, "q1"),
                                       float(t0), float(duration))


def spline(t, q) -> Reference:
    """Natural cubic spline through samples t (m,) [s] and q (m, n) [rad].

    C2 in time (continuous ddq_d); before the first and after the last sample it holds the end
    value with zero rate.
    """
    q = np.asarray(q, dtype=float)
    if q.ndim == 1:
        q = q[:, None]
    return _core.spline_reference(np.asarray(t, dtype=float), q)


def spline_from_file(path: Union[str, os.PathLike]) -> Reference:
    """A spline through the samples of a CSV file with a header row: ``t`` [s] and one column
    per segment, ``qd_1 .. qd_n`` (or ``q_1 .. q_n``) [rad]. Other columns are ignored.

    Raises
    ------
    ValueError
        naming the file, line and column of a missing column or a bad number.
    """
    path = Path(path)
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{path}: empty file, expected a header row with t and qd_1..qd_n")
    header = [h.strip() for h in rows[0]]
    if "t" not in header:
        raise ValueError(f"{path}:1: no column 't' in header {header}")
    for prefix in ("qd_", "q_"):
        cols = []
        i = 1
        while f"{prefix}{i}" in header:
            cols.append(header.index(f"{prefix}{i}"))
            i += 1
        if cols:
            break
    else:
        raise ValueError(f"{path}:1: no columns qd_1.. or q_1.. in header {header}")
    ti = header.index("t")
    data = np.empty((len(rows) - 1, 1 + len(cols)))
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{line}: {len(row)} fields, header has {len(header)}")
        for j, c in enumerate([ti] + cols):
            try:
                data[line - 2, j] = float(row[c])
            except ValueError:
                raise ValueError(f"{path}:{line}:{c + 1}: '{row[c]}' is not a number "
                                 f"(column '{header[c]}')") from None
    try:
        return spline(data[:, 0], data[:, 1:])
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


def stacked(reference: Reference, fingers: int) -> Reference:
    """A hand's reference (softgrip.hands.hand): every one of ``fingers`` fingers follows
    ``reference``, stacked finger-major."""
    return _core.stacked_reference(reference, int(fingers))


# ---- the thesis protocols (chapter 5) ------------------------------------------------------

def thesis_adaptive_free() -> Reference:
    """q_d = 0.8 + 0.4 sin 2t on both segments (adaptive-sliding, free motion)."""
    return sinusoid(0.8, 0.4, 2.0, 0.0, n=2)


def thesis_adaptive_constrained() -> Reference:
    """q_d = 0.7 + 0.3 sin 2t on both segments (adaptive-sliding, against the obstacle)."""
    return sinusoid(0.7, 0.3, 2.0, 0.0, n=2)


def thesis_pid() -> Reference:
    """q_d1 = 0.8 + 0.4 sin 3t, q_d2 = 0.8 + 0.4 sin(3t + 1.57) (PID, free and constrained)."""
    return sinusoid(0.8, 0.4, 3.0, [0.0, 1.57])
