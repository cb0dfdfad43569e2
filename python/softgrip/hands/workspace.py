"""The two-finger gripper's references against both fingers' workspaces (chapter 7).

A gripper reference is a locked path x_L(t) (the tips' midpoint: where the held object is) and a
shaped x_E (tip 1 minus tip 2: the grasp width and tilt), in the gripper frame: origin midway
between the finger bases, bases ``base_separation`` apart on x, y down; finger 1 sits at +x and is
mirrored (it bends towards -x). The tips follow

    tip_1 = x_L + x_E / 2,   tip_2 = x_L - x_E / 2,

and each must stay in its own finger's static workspace (:mod:`softgrip.tip.workspace`: the q >= 0
with holding pressures in [0, p_max]). :func:`check_grasp` measures how far each tip's path
leaves it; :func:`nearest_reachable_grasp` shifts (and, if no shift is enough, shrinks) the locked
path, shape and period kept, until both tips' paths lie ``margin`` inside.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tip.workspace import EllipsePath, ReachRaster, _feasible_centres, _largest_fitting_scale, check_path

__all__ = ["THESIS_CHAPTER7_LOCKED", "THESIS_CHAPTER7_SHAPED", "finger_base", "to_finger",
           "to_gripper", "tip_paths", "GraspCheck", "check_grasp", "ReachableGrasp",
           "nearest_reachable_grasp"]

#: Thesis eq. (6-65): x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm (period 2 pi / 3 s).
THESIS_CHAPTER7_LOCKED = EllipsePath((0.010, 0.081), (0.010, -0.017), 0.0, 2 * np.pi / 3)
#: Thesis eq. (6-64): x_E = (20, 0) mm, the 20 mm object's width, tips level.
THESIS_CHAPTER7_SHAPED = np.array([0.020, 0.0])


def finger_base(i: int, base_separation: float = 0.2) -> np.ndarray:
    """Base of finger i (0: finger 1 at +x, 1: finger 2 at -x) in the gripper frame [m]."""
    return np.array([0.5 * base_separation if i == 0 else -0.5 * base_separation, 0.0])


def _mirror(i: int) -> np.ndarray:
    return np.array([-1.0 if i == 0 else 1.0, 1.0])


def to_finger(i: int, xy, base_separation: float = 0.2) -> np.ndarray:
    """Gripper-frame points (k, 2) [m] in finger i's base frame (x its bending direction)."""
    return (np.asarray(xy, dtype=float) - finger_base(i, base_separation)) * _mirror(i)


def to_gripper(i: int, xy, base_separation: float = 0.2) -> np.ndarray:
    """Finger i's base-frame points (k, 2) [m] in the gripper frame."""
    return finger_base(i, base_separation) + np.asarray(xy, dtype=float) * _mirror(i)


def tip_paths(locked, shaped):
    """(tip 1, tip 2) [m, gripper frame] for locked points (k, 2) and a shaped x_E (2,) or (k, 2)."""
    locked, shaped = np.asarray(locked, dtype=float), np.asarray(shaped, dtype=float)
    return locked + 0.5 * shaped, locked - 0.5 * shaped


@dataclass
class GraspCheck:
    """Each finger's :class:`~softgrip.tip.workspace.PathCheck` (distances in its own base frame)."""

    fingers: tuple

    @property
    def reachable(self) -> bool:
        return all(c.reachable for c in self.fingers)

    @property
    def max_distance(self) -> tuple:
        return tuple(c.max_distance for c in self.fingers)


def check_grasp(finger1, finger2, t, locked, shaped, p_max: float,
                base_separation: float = 0.2) -> GraspCheck:
    """Distance of both tips' paths to their fingers' static workspaces (see
    :func:`softgrip.tip.workspace.check_path`), for a locked path (t [s], points (k, 2) [m])."""
    tips = tip_paths(locked, shaped)
    return GraspCheck(tuple(check_path(f, t, to_finger(i, tips[i], base_separation), p_max)
                            for i, f in enumerate((finger1, finger2))))


@dataclass
class ReachableGrasp:
    """The locked path c + s (path - c0) that both fingers reach: scale s in (0, 1], centre c and
    shift c - c0 [m, gripper frame]; for an ellipse the ellipse itself."""

    scale: float
    centre: np.ndarray
    shift: np.ndarray
    ellipse: EllipsePath | None
    margin: float


def _feasible_world_centres(rasters, rel_tips, margin, base_separation, pixel):
    """Set of gripper-frame pixel indices (of size ``pixel``) of the locked centres c for which
    every tip point c + rel lies ``margin`` inside its finger's workspace."""
    sets = []
    for i, (raster, rel) in enumerate(zip(rasters, rel_tips)):
        ok = _feasible_centres(raster, rel * _mirror(i), margin)
        local = raster.xy(np.argwhere(ok))
        world = to_gripper(i, local, base_separation)
        # rounded down to the grid: a centre counts only if both fingers allow its pixel
        sets.append({tuple(ij) for ij in np.floor(world / pixel).astype(int)})
    return sets[0] & sets[1]


def nearest_reachable_grasp(finger1, finger2, path: EllipsePath, shaped, p_max: float,
                            margin: float = 2e-3, base_separation: float = 0.2,
                            samples: int = 256) -> ReachableGrasp:
    """The nearest locked path of the same shape and period that keeps both tips ``margin`` [m]
    inside their static workspaces with the shaped x_E held: scaled about its centre by the
    largest s in (0, 1] (to 1e-3) for which some shift fits, with the smallest such shift.
    Resolution: the workspace raster's pixel (0.5 mm). Raises ``ValueError`` when nothing fits."""
    first = ReachRaster(finger1, p_max)
    same = finger2 is finger1 or finger2.to_dict() == finger1.to_dict()
    rasters = [first, first if same else ReachRaster(finger2, p_max)]  # one raster for twin fingers
    pixel = rasters[0].pixel
    pts = path.sample(samples)[1]
    c0 = np.asarray(path.centre, dtype=float)
    shaped = np.asarray(shaped, dtype=float)

    def best_centre(s):
        rel = s * (pts - c0)
        cells = _feasible_world_centres(rasters, (rel + 0.5 * shaped, rel - 0.5 * shaped),
                                        margin, base_separation, pixel)
        if not cells:
            return None
        c = (np.array(sorted(cells)) + 0.5) * pixel
        return c[int(np.argmin(np.sum((c - c0) ** 2, axis=1)))]

    if check_grasp(finger1, finger2, *path.sample(samples), shaped, p_max, base_separation).reachable \
            and margin <= 0:
        s, c = 1.0, c0
    else:
        s, c = _largest_fitting_scale(best_centre, f"no locked centre keeps both tips {margin * 1e3:.2f} mm "
                                      "inside their workspaces with this shaped reference")
    ellipse = EllipsePath(tuple(c), tuple(s * np.asarray(path.amplitudes)), path.phase, path.period)
    return ReachableGrasp(s, np.asarray(c), np.asarray(c) - c0, ellipse, margin)
