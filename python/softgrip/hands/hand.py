"""A hand of K fingers (docs/virtual_rig.md, "A hand of K fingers").

A hand is K fingers of n segments each, placed in the hand frame by the pose of their bases,
``(x, y, angle, mirrored)`` [m, rad]: a single finger is K = 1, the thesis gripper K = 2
(:func:`gripper`), a three-finger planar hand K = 3 (``opposed(2, 1, separation)``: two
fingers, stacked in depth, opposing one). Every stacked vector - angles, pressures, commands,
references - is finger-major: finger 1 segment 1..n, finger 2 segment 1..n, ... (names
``f1s1, f1s2, f2s1, ...``: :meth:`HandRig.channel_names`).

A hand runs in the one closed-loop simulator, :func:`softgrip.finger.control.simulate_closed_loop`,
with a :class:`FingerwiseController` (one bending-angle controller per finger):

>>> import softgrip
>>> from softgrip.finger import control, references
>>> from softgrip.hands import hand
>>> f = softgrip.Finger.thesis()
>>> rig = hand.HandRig([f, f, f], placements=hand.opposed(2, 1, 0.12))
>>> c = hand.FingerwiseController([control.PidController(f) for _ in range(3)])
>>> ref = references.sinusoid([0.6] * 6, [0.2] * 6, [2.0] * 6, [0.0] * 6)
>>> result = control.simulate_closed_loop(rig, c, ref, 1.0)
>>> result.q.shape, result.tip.shape
((1000, 6), (1000, 6))

The fingers do not touch each other; an object held by two fingers is
:class:`softgrip.hands.gripper.GripperRig`'s until the grasp is K-generic.
"""

from __future__ import annotations

from .._core import FingerwiseController, HandRig, hand_opposed

__all__ = ["HandRig", "FingerwiseController", "opposed", "gripper"]


def opposed(first: int, second: int, separation: float) -> list[tuple]:
    """Placements of ``first`` fingers at x = +separation/2 bending towards -x and ``second``
    at -separation/2 bending towards +x, each side stacked in depth (the +x side first)."""
    return hand_opposed(int(first), int(second), float(separation))


def gripper(separation: float = 0.2) -> list[tuple]:
    """The thesis gripper's placements: finger 1 at +x (mirrored), finger 2 at -x [m]."""
    return opposed(1, 1, separation)
