"""A hand of K fingers through the one closed-loop simulator, against independent computations:
K single-finger runs (the fingers do not touch), numpy's rotation of each finger's own
kinematics, and the bad inputs a user will type."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import softgrip
from softgrip.finger import control, references
from softgrip.hands import hand
from softgrip.finger.model import THESIS_PARAMETERS


def other_finger(scale: float) -> softgrip.Finger:
    q = {k: np.asarray(v, dtype=float) for k, v in THESIS_PARAMETERS.items()}
    return softgrip.Finger(lengths=q["lengths"] * scale, masses=q["masses"], stiffness=q["stiffness"] * (2 - scale),
                           damping=q["damping"], alpha=q["alpha"] * scale, gravity=q["gravity"])


FINGERS = [softgrip.Finger.thesis(), other_finger(0.85), other_finger(1.1)]
OFFSET = np.array([0.6, 0.5, 0.7, 0.4, 0.5, 0.6])
AMPLITUDE = np.array([0.3, 0.2, 0.25, 0.3, 0.2, 0.1])
OMEGA = np.array([2.0, 3.0, 2.5, 2.0, 1.5, 3.5])
PHASE = np.array([0.0, 1.0, 0.5, 0.2, 0.0, 1.5])
Q0 = np.array([0.1, 0.0, 0.2, 0.1, 0.0, 0.3])


def test_three_fingers_are_three_single_finger_loops_to_the_bit():
    configs = [{"flex_noise": 0.004}, {"seed": 7}, {"pressure_noise": 0.01}]
    rig = hand.HandRig(FINGERS, placements=hand.opposed(2, 1, 0.12), configs=configs)
    c = hand.FingerwiseController([control.PidController(f) for f in FINGERS])
    res = control.simulate_closed_loop(rig, c, references.sinusoid(OFFSET, AMPLITUDE, OMEGA, PHASE), 1.0, q0=Q0)
    assert res.q.shape == (1000, 6) and res.tip.shape == (1000, 6)
    rec = res.record  # the hand's record: K = 3 fingers of n = 2, columns named per finger
    assert (rec.fingers, rec.segments) == (3, 2)
    np.testing.assert_array_equal(rec.per_segment("q_true")[:, 2, 1], res.q[:, 5])
    np.testing.assert_array_equal(rec.columns["y_tip_f2"], res.tip[:, 3])
    seeds = [1, 7, 3]  # a finger without its own seed gets i + 1
    for i, f in enumerate(FINGERS):
        s = slice(2 * i, 2 * i + 2)
        alone = softgrip.VirtualRig(f, {**configs[i], "seed": seeds[i]})
        one = control.simulate_closed_loop(alone, control.PidController(f),
                                           references.sinusoid(OFFSET[s], AMPLITUDE[s], OMEGA[s], PHASE[s]),
                                           1.0, q0=Q0[s])
        np.testing.assert_array_equal(res.q[:, s], one.q, err_msg=f"finger {i + 1}")
        np.testing.assert_array_equal(res.q_meas[:, s], one.q_meas, err_msg=f"finger {i + 1}")
        np.testing.assert_array_equal(res.p_cmd[:, s], one.p_cmd, err_msg=f"finger {i + 1}")
        for name, v in one.signals.items():
            np.testing.assert_array_equal(res.signals[f"f{i + 1}_{name}"], v, err_msg=name)


def test_a_one_finger_hand_is_the_virtual_rig_to_the_bit():
    f = FINGERS[1]
    rig = hand.HandRig([f])
    res = control.simulate_closed_loop(rig, hand.FingerwiseController([control.PidController(f)]),
                                       references.thesis_pid(), 0.5, q0=[0.1, 0.2])
    one = control.simulate_closed_loop(softgrip.VirtualRig(f), control.PidController(f),
                                       references.thesis_pid(), 0.5, q0=[0.1, 0.2])
    np.testing.assert_array_equal(res.q, one.q)
    np.testing.assert_array_equal(res.tip, one.tip)


placement = st.tuples(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1), st.floats(-math.pi, math.pi), st.booleans())


@settings(max_examples=30, deadline=None)
@given(st.lists(placement, min_size=1, max_size=4), st.lists(st.floats(-1.0, 1.5), min_size=8, max_size=8))
def test_each_tip_is_its_fingers_own_tip_placed_by_its_base_pose(placements, q):
    """hand tip = base + R(angle) diag(-1 if mirrored, 1) tip_local, computed here with numpy."""
    K = len(placements)
    fingers = [FINGERS[i % 3] for i in range(K)]
    rig = hand.HandRig(fingers, placements=placements, configs=[{"flex_noise": 0.0}] * K)
    q0 = np.asarray(q[:2 * K])
    rig.reset(q0)
    for i, ((x, y, a, m), f) in enumerate(zip(placements, fingers)):
        R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]) @ np.diag([-1.0 if m else 1.0, 1.0])
        expect = np.array([x, y]) + R @ np.asarray(f.tip(q0[2 * i:2 * i + 2]))
        np.testing.assert_allclose(rig.tip[2 * i:2 * i + 2], expect, atol=1e-14)


def test_bad_input_names_what_is_wrong():
    f = FINGERS[0]
    with pytest.raises(ValueError, match="needs its placements"):
        hand.HandRig([f, f, f])
    with pytest.raises(ValueError, match=r"placements\[1\]: expected \(x, y, angle, mirrored\)"):
        hand.HandRig([f, f], placements=[(0, 0, 0, False), (0, 0)])
    with pytest.raises(ValueError, match="2 configs for 3 fingers"):
        hand.HandRig([f, f, f], placements=hand.opposed(2, 1, 0.1), configs=[{}, {}])
    with pytest.raises(KeyError, match=r"configs\[1\]: .*flex_nois"):
        hand.HandRig([f, f], configs=[{}, {"flex_nois": 0.1}])
    with pytest.raises(ValueError, match="same controller object"):
        pid = control.PidController(f)
        hand.FingerwiseController([pid, pid])
    rig = hand.HandRig([f, f])
    with pytest.raises(ValueError, match="FingerwiseController of 4 segments"):
        control.simulate_closed_loop(rig, control.PidController(f), references.thesis_pid(), 0.1)
    with pytest.raises(ValueError, match="reference: has 2 segments, the hand 4"):
        control.simulate_closed_loop(rig, hand.FingerwiseController([control.PidController(f) for _ in range(2)]),
                                     references.thesis_pid(), 0.1)
    assert rig.channel_names() == ["f1s1", "f1s2", "f2s1", "f2s2"]
    assert hand.gripper(0.2) == [(0.1, 0.0, 0.0, True), (-0.1, 0.0, 0.0, False)]


def test_the_module_example_runs():
    import doctest

    assert doctest.testmod(hand).failed == 0
