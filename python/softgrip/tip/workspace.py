"""The finger's workspace and Cartesian references against it (docs/kinematics.md).

- *Kinematic workspace*: tips of all q in [0, q_max]^n with q_max_i = alpha_i p_max / K_i, the
  angle p_max holds against the segment's own stiffness (no gravity, no load).
- *Static workspace*: tips of the equilibrium angles :func:`static_angles` (p) for
  p in [0, p_max]^n whose angles are >= 0, the same set :class:`Reach` solves in: the q >= 0
  with holding pressures in [0, p_max]. (The equilibria with a negative angle, gravity bending
  an unpressurised segment backwards, are drawn apart and are not used.)

:func:`check_path` measures the distance of every reference sample to the static workspace
with the inverse kinematics and lists the intervals where the reference leaves it;
:func:`nearest_reachable_path` scales and shifts a path into it (with a margin).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import numpy as np
from scipy import ndimage

from .inverse_kinematics import Reach, holding_pressures, static_angles

__all__ = ["EllipsePath", "THESIS_CHAPTER6_PATH", "PathCheck", "check_path", "q_max",
           "kinematic_tips", "static_tips", "ReachRaster", "nearest_reachable_path",
           "LEAVE_TOLERANCE"]

#: A reference sample farther than this from the workspace counts as out of reach [m].
LEAVE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class EllipsePath:
    """x = cx + ax sin(2 pi t / T), y = cy + ay sin(2 pi t / T + phase) [m, s, rad]."""

    centre: tuple
    amplitudes: tuple
    phase: float
    period: float

    def sample(self, samples: int = 629):
        t = np.linspace(0.0, self.period, samples)
        w = 2 * np.pi * t / self.period
        xy = np.column_stack([self.centre[0] + self.amplitudes[0] * np.sin(w),
                              self.centre[1] + self.amplitudes[1] * np.sin(w + self.phase)])
        return t, xy

    def to_dict(self) -> dict:
        return {"centre_m": list(map(float, self.centre)),
                "amplitudes_m": list(map(float, self.amplitudes)),
                "phase_rad": float(self.phase), "period_s": float(self.period)}


#: Thesis chapter 6: x_d = 62 + 33 sin t mm, y_d = 113 + 26.5 sin(t + 1.57) mm, period 2 pi s.
THESIS_CHAPTER6_PATH = EllipsePath((0.062, 0.113), (0.033, 0.0265), 1.57, 2 * np.pi)


def q_max(finger, p_max: float) -> np.ndarray:
    """alpha p_max / K [rad]: the kinematic workspace's angle limit."""
    return np.asarray(finger.alpha) * p_max / np.asarray(finger.stiffness)


def kinematic_tips(finger, p_max: float, resolution: int = 41) -> np.ndarray:
    """Tips [m] of a grid over [0, q_max]^n, shape (k, 2)."""
    axes = [np.linspace(0.0, u, resolution) for u in q_max(finger, p_max)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, finger.n)
    return np.array([finger.tip(q) for q in grid])


def static_tips(finger, p_max: float, resolution: int = 31):
    """Tips [m] of static_angles(p) over a grid of p in [0, p_max]^n; returns (tips, q >= 0 mask)."""
    axes = [np.linspace(0.0, p_max, resolution)] * finger.n
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, finger.n)
    tips, ok, q = [], [], None
    for p in grid:
        q = static_angles(finger, p)
        tips.append(finger.tip(q))
        ok.append(bool(np.all(q >= -1e-12)))
    return np.array(tips), np.array(ok)


# ---- a reference against the workspace --------------------------------------------------


@dataclass
class PathCheck:
    """Distance [m] of each reference sample to the static (and kinematic) workspace, and the
    intervals [t_start, t_end] where it exceeds LEAVE_TOLERANCE, each with its largest distance."""

    t: np.ndarray
    xy: np.ndarray
    distance: np.ndarray
    kinematic_distance: np.ndarray
    q: np.ndarray
    intervals: list = field(default_factory=list)  # (t_start, t_end, max distance, t at max)

    @property
    def max_distance(self) -> float:
        return float(self.distance.max()) if self.distance.size else 0.0

    @property
    def reachable(self) -> bool:
        return not self.intervals


def _intervals(t, d, tol):
    out = []
    bad = d > tol
    k = 0
    while k < len(t):
        if not bad[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(t) and bad[j + 1]:
            j += 1
        m = k + int(np.argmax(d[k:j + 1]))
        out.append((float(t[k]), float(t[j]), float(d[m]), float(t[m])))
        k = j + 1
    return out


def check_path(finger, t, xy, p_max: float, reach: Optional[Reach] = None) -> PathCheck:
    """Distances of a reference (t [s], xy [m] shape (k, 2)) to the static workspace under
    [0, p_max] and to the kinematic one (q in [0, q_max]); each sample's IK starts from the
    previous sample's angles (continuity) and the nearest grid seeds."""
    t, xy = np.asarray(t, dtype=float), np.asarray(xy, dtype=float)
    static = reach or Reach(finger, p_max=p_max)
    kinematic = Reach(finger, q_upper=q_max(finger, p_max))
    d, dk, qs = np.empty(len(t)), np.empty(len(t)), np.empty((len(t), finger.n))
    guess = guess_k = None
    for k, target in enumerate(xy):
        r = static.solve(target, guess)
        rk = kinematic.solve(target, guess_k)
        d[k], dk[k], qs[k] = r.distance, rk.distance, r.q
        guess, guess_k = r.q, rk.q
    return PathCheck(t, xy, d, dk, qs, _intervals(t, d, LEAVE_TOLERANCE))


# ---- the nearest reachable path -----------------------------------------------------------


class ReachRaster:
    """The static workspace as an image: pixel (i, j) covers x0 + i h, y0 + j h.

    Built from the tips of a (resolution)^2 grid of angles in :class:`Reach`'s box, each cell
    subdivided by bilinear interpolation of tip and holding pressures until neighbouring tips
    are < 0.7 pixel apart (the interpolation error, ~ (cell size)^2 |d^2 tip/dq^2| ~ 1e-5 m,
    is far below a pixel); a pixel is in when a feasible tip falls in it;
    ``inside_distance`` is the Euclidean distance transform: how far [m] inside a pixel lies.
    n = 2 only.
    """

    def __init__(self, finger, p_max: float, pixel: float = 5e-4, resolution: int = 121):
        if finger.n != 2:
            raise ValueError("ReachRaster: 2-segment fingers only")
        reach = Reach(finger, p_max=p_max, resolution=2)
        axes = [np.linspace(0.0, u, resolution) for u in reach.q_upper]
        Q = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
        tips = np.array([[finger.tip(q) for q in row] for row in Q])
        pres = np.array([[holding_pressures(finger, q) for q in row] for row in Q])
        # sub-cells small enough that neighbouring tips are < 0.7 pixel apart: no pinholes
        step = max(np.abs(np.diff(tips, axis=0)).max(), np.abs(np.diff(tips, axis=1)).max())
        k = int(np.ceil(step * np.sqrt(2) / (0.7 * pixel)))
        self.pixel = pixel
        self.origin = tips.reshape(-1, 2).min(axis=0) - 4 * pixel
        shape = np.floor((tips.reshape(-1, 2).max(axis=0) - self.origin) / pixel).astype(int) + 5
        mask = np.zeros(shape, dtype=bool)
        for i in range(resolution - 1):  # one row of cells at a time (memory)
            t = _upsample(tips[i:i + 2], k)
            pr = _upsample(pres[i:i + 2], k)
            ok = np.all((pr >= 0) & (pr <= p_max), axis=-1)
            idx = np.floor((t[ok] - self.origin) / pixel).astype(int)
            mask[idx[:, 0], idx[:, 1]] = True
        self.mask = mask
        self.inside_distance = ndimage.distance_transform_edt(mask) * pixel

    def index(self, xy):
        return np.floor((np.asarray(xy) - self.origin) / self.pixel).astype(int)

    def xy(self, ij):
        return self.origin + (np.asarray(ij) + 0.5) * self.pixel


def _upsample(a, k):
    """Bilinear subdivision of a grid of values a[i, j, :] into k x k sub-cells."""
    n1, n2 = a.shape[:2]
    s1 = np.linspace(0, n1 - 1, (n1 - 1) * k + 1)
    s2 = np.linspace(0, n2 - 1, (n2 - 1) * k + 1)
    i = np.minimum(np.floor(s1).astype(int), n1 - 2)
    j = np.minimum(np.floor(s2).astype(int), n2 - 2)
    u, v = (s1 - i)[:, None, None], (s2 - j)[None, :, None]
    a00, a10 = a[i][:, j], a[i + 1][:, j]
    a01, a11 = a[i][:, j + 1], a[i + 1][:, j + 1]
    return (1 - u) * (1 - v) * a00 + u * (1 - v) * a10 + (1 - u) * v * a01 + u * v * a11


def _feasible_centres(raster: ReachRaster, offsets, margin):
    """Pixels c such that every c + offset lies at least ``margin`` inside the workspace."""
    # two pixels of slack: rounding the offsets, the pixel of each point and of the centre
    ok = raster.inside_distance >= margin + 2 * raster.pixel
    shifts = np.unique(np.round(offsets / raster.pixel).astype(int), axis=0)
    out = np.ones_like(ok)
    n1, n2 = ok.shape
    for di, dj in shifts:
        shifted = np.zeros_like(ok)
        a1, b1 = max(0, -di), min(n1, n1 - di)
        a2, b2 = max(0, -dj), min(n2, n2 - dj)
        if a1 < b1 and a2 < b2:
            shifted[a1:b1, a2:b2] = ok[a1 + di:b1 + di, a2 + dj:b2 + dj]
        out &= shifted
        if not out.any():
            break
    return out


@dataclass
class ReachablePath:
    """The path c + s (path - c0): ``scale`` s in (0, 1], ``centre`` c [m] (c0 the original
    centre), and for an ellipse the ellipse itself."""

    scale: float
    centre: np.ndarray
    shift: np.ndarray
    ellipse: Optional[EllipsePath]
    margin: float


def nearest_reachable_path(finger, path, p_max: float, margin: float = 2e-3,
                           max_shift: Optional[float] = None, raster: Optional[ReachRaster] = None,
                           samples: int = 256) -> ReachablePath:
    """The nearest reachable path of the same shape and period: the path scaled about its
    centre by the largest s in (0, 1] (to 1e-3) for which some shift puts every point at least
    ``margin`` [m] inside the static workspace, with the smallest such shift.

    ``path`` is an :class:`EllipsePath` (centre = its centre; the result keeps its phase and
    period, the amplitudes scale by s) or an array of points (k, 2) (centre = their mean).
    ``max_shift`` [m] limits the shift (0: keep the centre, only shrink). Resolution: the
    workspace raster's pixel (0.5 mm by default), rounded to the safe side.
    Raises ``ValueError`` when not even a tiny path fits (margin too large).
    """
    if isinstance(path, EllipsePath):
        pts = path.sample(samples)[1]
        c0 = np.asarray(path.centre, dtype=float)
    else:
        pts = np.asarray(path, dtype=float)
        c0 = pts.mean(axis=0)
    raster = raster or ReachRaster(finger, p_max)
    rel = pts - c0

    def best_centre(s):
        ok = _feasible_centres(raster, s * rel, margin)
        if not ok.any():
            return None
        c = raster.xy(np.argwhere(ok))
        d2 = np.sum((c - c0) ** 2, axis=1)
        k = int(np.argmin(d2))
        if max_shift is not None and d2[k] > (max_shift + raster.pixel) ** 2:  # to a pixel
            return None
        return c[k]

    if _fits_as_is(raster, pts, margin):
        s, c = 1.0, c0
    else:
        s, c = _largest_fitting_scale(best_centre, f"no point within the allowed shift lies "
                                      f"{margin * 1e3:.2f} mm inside the static workspace")
    ellipse = None
    if isinstance(path, EllipsePath):
        ellipse = EllipsePath(tuple(c), tuple(s * np.asarray(path.amplitudes)), path.phase, path.period)
    return ReachablePath(s, np.asarray(c), np.asarray(c) - c0, ellipse, margin)


def _largest_fitting_scale(best_centre, nothing_fits: str):
    """(s, centre): the largest scale s in (0, 1] (to 1e-3, by bisection after trying 1) for
    which ``best_centre(s)`` finds a centre (it returns None when none fits). Raises
    ``ValueError(nothing_fits)`` when not even a vanishing path (s = 0) fits."""
    c = best_centre(1.0)
    if c is not None:
        return 1.0, c
    lo, hi = 0.0, 1.0
    c = best_centre(lo)
    if c is None:
        raise ValueError(nothing_fits)
    while hi - lo > 1e-3:
        mid = 0.5 * (lo + hi)
        cm = best_centre(mid)
        if cm is None:
            hi = mid
        else:
            lo, c = mid, cm
    return lo, c


def _fits_as_is(raster, pts, margin):
    ij = raster.index(pts)
    inside = np.all((ij >= 0) & (ij < raster.mask.shape), axis=1)
    if not inside.all():
        return False
    return bool(np.all(raster.inside_distance[ij[:, 0], ij[:, 1]] >= margin + 2 * raster.pixel))
