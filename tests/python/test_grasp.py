"""softgrip.hands.grasp and softgrip.hands.workspace: the chapter-7 references against both fingers'
workspaces, the grasp's start state, the closed loop's log and its verdicts.

Independent computations: the tips of the start state come from each finger's own forward
kinematics (Finger.tip) mirrored into the gripper frame by hand; reachability found on the
workspace raster is re-checked with the inverse kinematics (another method); the drop verdict
is the plant's, checked against the object's own fall below the tips.
"""

import numpy as np
import pytest

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control
from softgrip.hands.workspace import (THESIS_CHAPTER7_LOCKED, THESIS_CHAPTER7_SHAPED, check_grasp,
                                      nearest_reachable_grasp, tip_paths, to_finger, to_gripper)

FINGER = softgrip.Finger.thesis()


def test_frames_mirror_finger_1_and_round_trip():
    # finger 1's base at (+100, 0) mm bending towards -x: a tip 30 mm along its own x is at
    # x = 70 mm; finger 2's at (-100, 0) bending towards +x: at x = -70 mm
    local = np.array([[0.030, 0.050]])
    np.testing.assert_allclose(to_gripper(0, local), [[0.070, 0.050]], atol=1e-15)
    np.testing.assert_allclose(to_gripper(1, local), [[-0.070, 0.050]], atol=1e-15)
    w = np.random.default_rng(1).uniform(-0.1, 0.1, (20, 2))
    for i in (0, 1):
        np.testing.assert_allclose(to_gripper(i, to_finger(i, w)), w, atol=1e-15)


def test_tips_from_locked_and_shaped():
    tip_f1, tip_f2 = tip_paths([[0.010, 0.081]], [0.020, 0.004])
    np.testing.assert_allclose(tip_f1, [[0.020, 0.083]])
    np.testing.assert_allclose(tip_f2, [[0.000, 0.079]])
    np.testing.assert_allclose((tip_f1 + tip_f2) / 2, [[0.010, 0.081]])  # locked = midpoint
    np.testing.assert_allclose(tip_f1 - tip_f2, [[0.020, 0.004]])        # shaped = difference


def test_thesis_reference_leaves_finger_1_at_2_bar_and_fits_at_3_bar():
    t, locked = THESIS_CHAPTER7_LOCKED.sample(31)
    at2 = check_grasp(FINGER, FINGER, t, locked, THESIS_CHAPTER7_SHAPED, p_max=2.0)
    at3 = check_grasp(FINGER, FINGER, t, locked, THESIS_CHAPTER7_SHAPED, p_max=3.0)
    assert not at2.reachable and at2.max_distance[0] > 0.010  # finger 1: ~18 mm out
    assert at3.reachable, at3.max_distance


def test_nearest_reachable_grasp_is_reachable_by_another_method():
    near = nearest_reachable_grasp(FINGER, FINGER, THESIS_CHAPTER7_LOCKED, THESIS_CHAPTER7_SHAPED,
                                   p_max=2.0, margin=1e-3, samples=64)
    assert 0.0 < near.scale < 1.0
    t, locked = near.ellipse.sample(31)
    check = check_grasp(FINGER, FINGER, t, locked, THESIS_CHAPTER7_SHAPED, p_max=2.0)
    assert check.reachable, check.max_distance  # the raster's answer, re-checked with the IK


def test_grasp_reference_values_and_type():
    ref = grasp.thesis_reference()
    r = ref.at(np.pi / 6)  # sin 3t = 1
    np.testing.assert_allclose(r["xL"], [0.020, 0.064], atol=1e-12)
    np.testing.assert_allclose(r["xE"], [0.020, 0.0])
    L, E = ref.sample(np.array([0.0, np.pi / 6]))
    np.testing.assert_allclose(L[1], r["xL"])
    with pytest.raises(ValueError, match="locked_centre"):
        grasp.sinusoid_reference([0.0, np.nan], [0, 0])


def test_start_state_puts_both_tips_on_the_reference_and_holds_them():
    ref = grasp.thesis_reference()
    q0, p0 = grasp.start_state(FINGER, FINGER, ref, p_max=3.0)
    r = ref.at(0.0)
    want = (np.asarray(r["xL"]) + np.asarray(r["xE"]) / 2, np.asarray(r["xL"]) - np.asarray(r["xE"]) / 2)
    for i, base_x, sign in ((0, 0.1, -1.0), (1, -0.1, 1.0)):
        local = np.asarray(FINGER.tip(q0[2 * i:2 * i + 2]))
        np.testing.assert_allclose([base_x + sign * local[0], local[1]], want[i], atol=1e-7)
        # the holding pressures balance gravity and stiffness: alpha p = G(q) + K q
        q = q0[2 * i:2 * i + 2]
        tau = np.asarray(FINGER.gravity_torque(q)) + np.asarray(FINGER.stiffness) * q
        np.testing.assert_allclose(np.asarray(FINGER.alpha) * p0[2 * i:2 * i + 2], tau, rtol=1e-6, atol=1e-9)


def test_simulate_refuses_a_single_finger_reference():
    rig = grasp.thesis_gripper(FINGER, FINGER, plant="ideal")
    ctrl = grasp_control.ShapedLockedController(FINGER, FINGER, p_max=3.0)
    with pytest.raises(TypeError, match="GraspReference"):
        grasp.simulate(rig, ctrl, softgrip.tip.control.thesis_path(), 0.1)


def test_no_squeeze_drops_the_object_and_the_run_says_so():
    # without the gripping spring nothing presses the object: it slides out and falls at once
    rig = grasp.thesis_gripper(FINGER, FINGER, plant="ideal", force=None)
    ctrl = grasp_control.ShapedLockedController(FINGER, FINGER, p_max=3.0, gripping_stiffness=0.0)
    run = grasp.simulate(rig, ctrl, grasp.thesis_reference(), 1.0)
    assert run.dropped and 0.0 < run.drop_time < 0.2
    after = run.t > run.drop_time + 0.05
    # independent of the verdict: the object ends well below the tips' midpoint
    assert run.object[after][-1, 1] - run.locked[after][-1, 1] > 0.02


def test_the_record_carries_both_cameras_tips_where_the_tips_were_at_capture():
    # The virtual plant's cameras (60 Hz, 25 ms late, 0.2 mm noise per axis) in the record's
    # tip_sample columns, per finger in the gripper frame: each new sample is the true tip at its
    # capture time within 5 noise sigmas (interpolated from the 1 kHz truth), first seen one
    # latency after capture, at the camera's rate. Finger 1's camera logged for both, a tip in a
    # finger's own frame, or the reading's time in place of the capture's, fails.
    from softgrip.experiments import chapter7

    rig = grasp.thesis_gripper(FINGER, FINGER, plant="virtual", force=None)
    gains = dict(chapter7.RIG_GAINS, p_max=3.0, gripping_stiffness=chapter7.design_stiffness(), use_camera_tips=True)
    run = grasp.simulate(rig, grasp_control.ShapedLockedController(FINGER, FINGER, **gains),
                         grasp.thesis_reference(), 1.0)
    c, t = run.record.columns, run.t
    for i in (1, 2):
        valid = c[f"tip_valid_f{i}"] == 1
        seq = c[f"tip_seq_f{i}"]
        new = valid & np.r_[True, np.diff(seq) != 0]
        assert 58 <= new.sum() <= 60  # 0.975 s of a 60 Hz camera, from its first frame at 25 ms
        tc = c[f"tip_t_f{i}"][new]
        assert np.all(np.abs(t[new] - tc - 0.025) <= 0.001 + 1e-9)  # within a period of the latency
        for axis, truth in (("x", run.tip[:, 2 * i - 2]), ("y", run.tip[:, 2 * i - 1])):
            seen = c[f"tip_{axis}_f{i}"][new]
            assert np.max(np.abs(seen - np.interp(tc, t, truth))) < 5 * 2e-4
        assert np.all(c[f"tip_x_f{i}"][~valid] == 0.0)


def test_the_record_carries_each_tips_contact_force_in_the_gripper_frame():
    # The grasp record shares the finger record's tip-force columns (fx_f*, fy_f*). With no
    # field on the tips, a tip feels only the object: nothing out of contact, and in contact a
    # push away from the object's centre (a finger-frame force not mirrored for finger 1, or a
    # tip column in place of the force, fails one of the two).
    rig = grasp.thesis_gripper(FINGER, FINGER, plant="ideal", force=None)
    run = grasp.simulate(rig, grasp_control.ShapedLockedController(FINGER, FINGER, p_max=3.0),
                         grasp.thesis_reference(), 0.1)
    c = run.record.columns
    for i in (1, 2):
        f = np.column_stack([c[f"fx_f{i}"], c[f"fy_f{i}"]])
        away = run.tip[:, 2 * i - 2:2 * i] - run.object[:, :2]
        touching = run.in_contact[:, i - 1]
        assert touching.sum() > 20 and (~touching).sum() > 0
        assert np.all(f[~touching] == 0.0)
        push = np.sum(f * away, axis=1)[touching]
        assert np.all(push >= 0.0) and np.mean(push > 0.0) > 0.8

