"""The two-finger gripper plant of thesis chapter 7 (docs/virtual_rig.md, "Two-finger gripper").

>>> import softgrip
>>> from softgrip.hands.gripper import GripperRig, grasp_start
>>> f = softgrip.Finger.thesis()
>>> rig = GripperRig(f, f, {"contact": {"friction": 0.8}})
>>> q0, p0 = grasp_start(rig, [1.0, 1.5], [1.0, 1.5])
>>> rig.reset(q0, p0=p0); rig.set_command(p0); rig.advance(100)

Frame: origin midway between the finger bases, y pointing down; finger 1 (index 0) at +x,
mirrored, bending towards -x. Pressures and angles are stacked (finger 1 seg 1, seg 2,
finger 2 seg 1, seg 2).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import _core

__all__ = ["GripperRig", "grasp_start"]


class GripperRig(_core.GripperRig):
    """GripperRig(finger1, finger2, config=None).

    ``config`` keys mirror the C++ GripperRigConfig: ``finger1``, ``finger2`` (VirtualRig
    config dicts), ``base_separation`` [m], ``object_enabled``, ``object`` {side, mass,
    inertia, gravity}, ``contact`` {stiffness, damping, friction, tangential_stiffness,
    tangential_damping, tip_radius}. An unknown key raises KeyError naming it, a bad value
    ValueError naming the key (e.g. ``object.mass``).
    """

    def __init__(self, finger1: Any, finger2: Any, config: Mapping[str, Any] | None = None) -> None:
        super().__init__(finger1, finger2, None if config is None else _plain(config))

    @property
    def tips(self) -> np.ndarray:
        """True fingertips (2, 2) [m], gripper frame: row 0 finger 1, row 1 finger 2."""
        return np.array([self.tip(0), self.tip(1)])


def _plain(d: Mapping[str, Any]) -> dict[str, Any]:
    return {k: _plain(v) if isinstance(v, Mapping) else v for k, v in d.items()}


def grasp_start(
    rig: GripperRig, p_finger1: Sequence[float], p_finger2: Sequence[float], settle: float = 3.0
) -> tuple[np.ndarray, np.ndarray]:
    """A grasp already made: each finger settled alone at its pressures against a fixed wall
    where the object's side face will be (the rig's contact stiffness and damping), so that
    ``rig.reset(q0, p0=p0)`` starts with the fingers in their contact equilibrium and only
    the object's weight not yet carried. Returns (q0 (4,), p0 (4,)).
    """
    cfg = rig.config
    face = 0.5 * cfg["base_separation"] - 0.5 * cfg["object"]["side"]
    q0, p0 = [], []
    for key, p in (("finger1", p_finger1), ("finger2", p_finger2)):
        fc = dict(cfg[key])
        fc["obstacle"] = {
            "enabled": True,
            "point": [face, 0.0],
            "normal": [-1.0, 0.0],
            "stiffness": cfg["contact"]["stiffness"],
            "damping": cfg["contact"]["damping"],
        }
        fc["camera"] = {"enabled": False}
        fc["substeps"] = 0
        lone = _core.VirtualRig(rig.finger_model(0 if key == "finger1" else 1), fc)
        lone.reset([0.0, 0.0])
        periods = int(round(settle / lone.period))
        lone.run(np.tile(np.asarray(p, dtype=float), (periods, 1)))
        q0.extend(lone.q)
        p0.extend(p)
    return np.array(q0), np.array(p0, dtype=float)
