"""Made, held, placed (docs/control.md): the shaped-locked controller's grasp sequence on the
gripper plants, judged by the plant's truth, which the controller never sees (object pose,
contact forces, the support). The objects are other than the thesis's (sides 17-24 mm,
5-20 g, pads 0.5-1.0); the controller is told only the bounds friction >= 0.5, mass <= 20 g."""

import numpy as np
import pytest

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control
from softgrip.experiments import chapter7
from softgrip.study.uncertainty import scaled_estimate

G = 9.81
FINGER = softgrip.Finger.thesis()
TOLD = dict(regulate_squeeze=True, friction_min=0.5, object_mass=0.020, grip_margin=1.5, disturbance_max=0.0,
            grip_force_min=0.5, p_max=3.0)
PHASES = ("close", "load", "hold", "place", "release", "open", "done")


def made_grasp(plant, side, mass, friction, hold=3.0, seed=7, estimate=FINGER, **sequence):
    cfg = {"object": {"side": side, "mass": mass}, "contact": {"friction": friction}, "support": {"enabled": True}}
    rig = grasp.thesis_gripper(FINGER, FINGER, plant=plant, force=None, seed=seed, config=cfg)
    gains = dict(chapter7.RIG_GAINS if plant == "virtual" else chapter7.GAINS, **TOLD,
                 grip_force_max=0.8 if plant == "virtual" else 2.0, use_camera_tips=plant == "virtual",
                 sequence=dict(enabled=True, hold_time=hold, **sequence))
    c = grasp_control.ShapedLockedController(estimate, estimate, **gains)
    return grasp.simulate(rig, c, grasp.thesis_reference(), hold + 5.0)


CASES = [("ideal", 0.017, 0.005, 0.5), ("ideal", 0.024, 0.020, 0.5), ("virtual", 0.017, 0.020, 1.0),
         ("virtual", 0.024, 0.005, 0.5), ("virtual", 0.020, 0.012, 0.7)]


@pytest.fixture(scope="module", params=CASES, ids=lambda c: f"{c[0]}-{c[1] * 1e3:g}mm-{c[2] * 1e3:g}g-mu{c[3]:g}")
def run(request):
    return request.param, made_grasp(*request.param)


def test_the_phases_come_in_order_and_each_comes(run):
    _, r = run
    phase = r.signals["grasp_phase"].astype(int)
    assert np.all(np.diff(phase) >= 0)
    assert set(phase) == set(range(len(PHASES)))


def test_the_tips_start_at_least_5_mm_from_the_faces_with_one_reference_for_every_side(run):
    (_, side, _, _), r = run
    faces = r.object[0, 0] + np.array([0.5, -0.5]) * side  # the object's start: square to the gripper
    gaps = np.abs(r.tip[0, [0, 2]] - faces)
    assert gaps.min() >= 0.005 - 1e-6, gaps


def test_the_support_goes_only_once_the_squeeze_carries_the_object(run):
    """At the lift each pad presses with at least the object's need m g / (2 mu) (the
    plant's normal forces and the object's true mass and friction)."""
    (_, _, mass, friction), r = run
    lift = np.argmax(r.signals["grasp_phase"] == 2)
    need = mass * G / (2 * friction)
    assert np.all(r.normal_force[lift] >= need), (r.normal_force[lift], need)
    # before it: on the support, not moved by the closing fingers by more than a millimetre
    assert np.max(np.abs(r.object[:lift, :2] - r.object[0, :2])) < 1e-3


def test_the_object_is_held_placed_and_released_at_rest_on_its_support(run):
    (plant, _, _, _), r = run
    assert not r.dropped, r.drop_time
    done = r.signals["grasp_phase"] == 6
    assert np.all(r.normal_force[done] == 0.0)  # the tips have let go
    assert np.linalg.norm(r.object_velocity[-1, :2]) < 1e-4  # at rest: not tossed
    assert abs(r.object[-1, 2] - r.object[0, 2]) < 0.05  # set down square, not tipped over
    # set down near where it was picked (the slip it took in the hold moves it)
    assert np.linalg.norm(r.object[-1, :2] - r.object[0, :2]) < 0.01
    assert r.p_cmd.max() <= 3.0 + 1e-12


def test_an_empty_hand_closes_then_opens_and_never_squeezes():
    """With the object elsewhere the fingers close to min_width, feel nothing and open."""
    cfg = {"object_enabled": False}
    rig = grasp.thesis_gripper(FINGER, FINGER, plant="ideal", force=None, config=cfg)
    gains = dict(chapter7.GAINS, **TOLD, sequence=dict(enabled=True, min_width=0.008))
    r = grasp.simulate(rig, grasp_control.ShapedLockedController(FINGER, FINGER, **gains), grasp.thesis_reference(), 4.0)
    phase = r.signals["grasp_phase"].astype(int)
    assert 2 not in phase and phase[-1] == 6  # never loaded, never lifted; open again
    assert r.signals["grip_force"].max() == 0.0  # the law never pinned a squeeze


def test_a_sequence_needs_a_support_and_the_grip_law():
    rig = grasp.thesis_gripper(FINGER, FINGER, plant="ideal", force=None)
    c = grasp_control.ShapedLockedController(FINGER, FINGER, **dict(chapter7.GAINS, **TOLD, sequence={"enabled": True}))
    with pytest.raises(ValueError, match="support"):
        grasp.simulate(rig, c, grasp.thesis_reference(), 1.0)
    with pytest.raises(ValueError, match="regulate_squeeze"):
        grasp_control.ShapedLockedController(FINGER, FINGER, sequence={"enabled": True})
    with pytest.raises(ValueError, match="close_speed"):
        grasp_control.ShapedLockedController(FINGER, FINGER, **dict(TOLD, sequence={"enabled": True, "close_speed": -1}))
    with pytest.raises(KeyError, match="closing_speed"):
        grasp_control.ShapedLockedController(FINGER, FINGER, **dict(TOLD, sequence={"closing_speed": 1}))


@pytest.mark.parametrize("plant", ["ideal", "virtual"])
@pytest.mark.parametrize("scale, alpha", [(1.1, 1.0), (0.9, 1.0), (1.0, 0.9)])
def test_a_told_model_that_is_off_still_closes_on_its_reference_and_makes_the_grasp(plant, scale, alpha):
    """Masses, K and D told 10 % off, or the pressure gains 10 % off: the felt force each
    finger has while it touches nothing is the model's error (the free-motion baseline), fed
    forward, so the true width (the plant's tips) follows the closing reference, and the
    contact is felt at the object, not at the start. Without the baseline the tips ran 18 mm
    open in 0.2 s at 5 % and slammed shut."""
    est = scaled_estimate(FINGER, scale, alpha=alpha)
    side = 0.020
    r = made_grasp(plant, side, 0.012, 0.7, hold=2.0, estimate=est)
    phase = r.signals["grasp_phase"].astype(int)
    width = np.linalg.norm(r.tip[:, :2] - r.tip[:, 2:], axis=1)
    closing = (phase == 0) & (r.signals["width_ref"] >= side + 0.002)  # free: 2 mm before the faces
    follow = np.abs(width[closing] - r.signals["width_ref"][closing])
    bound = 0.5e-3 if plant == "ideal" else 1.5e-3  # the virtual rig: noise, valve lags and the camera
    assert np.percentile(follow, 95) <= bound, np.percentile(follow, 95)
    # contact where the faces are (point tips: the width is the side), not before the closing
    # reference could have reached them from 34 mm at 10 mm/s
    load = np.argmax(phase == 1)
    assert abs(width[load] - side) <= 0.5e-3 and r.t[load] >= (0.034 - side) / 0.01 - 0.05, (r.t[load], width[load])
    assert not r.dropped, r.drop_time
    assert set(phase) == set(range(len(PHASES)))


@pytest.mark.parametrize("plant, tolerance", [("ideal", 0.01), ("virtual", 0.10)])
def test_the_stiffness_error_is_fitted_from_the_free_closing(plant, tolerance):
    """Told K 20 % stiff (masses and D right): the slope the controller fits in free motion
    (alpha p - K_0 q - G_0 - D_0 dq against q, per segment) is the true K - K_0 of the two
    models the test built. Finger 1's segments (the record carries finger 1's only). On the
    virtual rig the pressures and angles are noisy and filtered: 10 %."""
    est = scaled_estimate(FINGER, 1.0, stiffness=1.2)
    r = made_grasp(plant, 0.020, 0.012, 0.7, hold=1.0, estimate=est)
    hold = np.argmax(r.signals["grasp_phase"] == 2)
    fitted = np.array([r.signals["stiffness_error_f1s1"][hold], r.signals["stiffness_error_f1s2"][hold]])
    true = np.asarray(FINGER.stiffness) - np.asarray(est.stiffness)
    assert np.all(np.abs(fitted - true) <= tolerance * np.abs(true)), (fitted, true)


def test_a_model_told_too_stiff_holds_with_the_baseline_that_follows_the_pose():
    """Masses, K and D told 20 % high, on the virtual rig, an object of the study (seed 47,
    the first). With the baseline frozen at the touch, the model's error along the path is
    read as load: the felt need per pad swings up to about twice what it does with the
    baseline that follows the pose, the target sits at the 0.8 N cap, and the plant's pads are
    squeezed about 1.5 times as hard. With the baseline following the pose the object is held
    and placed, by the plant's drop flag. (Whether the frozen run then drops is chaotic: it
    dropped 3.8 s into the hold before the kinematics' frames were chained by products, and
    is held after; the squeeze it makes is what the baseline decides.)"""
    est = scaled_estimate(FINGER, 1.2)
    rng = np.random.default_rng(47)  # bench/grasp_sequence_study.py's draw, its first object
    side, mass, friction = (rng.uniform(lo, hi, 60)[0] for lo, hi in ((0.017, 0.024), (0.005, 0.020), (0.5, 1.0)))
    frozen = made_grasp("virtual", side, mass, friction, hold=4.0, seed=47000, estimate=est, pose_baseline=False)
    r = made_grasp("virtual", side, mass, friction, hold=4.0, seed=47000, estimate=est)
    assert not r.dropped, r.drop_time
    assert r.signals["grasp_phase"][-1] == 6

    def held(run, values):
        return values[run.signals["grasp_phase"] == 2]

    need_frozen, need = (np.max(held(x, x.signals["squeeze_need"])) for x in (frozen, r))
    assert need_frozen >= 1.5 * need, (need_frozen, need)  # measured 0.71 against 0.36 N
    assert np.max(held(frozen, frozen.signals["squeeze_target"])) >= 0.8 - 1e-9  # the cap
    normal_frozen, normal = (np.max(np.abs(held(x, x.normal_force))) for x in (frozen, r))
    assert normal_frozen >= 1.3 * normal, (normal_frozen, normal)  # the plant's: 1.39 against 0.89 N


def seed_83_object(**sequence):
    """bench/grasp_sequence_study.py's object 28 of seed 83, its rig seed, the model told right."""
    rng = np.random.default_rng(83)
    i = 28
    side, mass, friction = (rng.uniform(lo, hi, 60)[i] for lo, hi in ((0.017, 0.024), (0.005, 0.020), (0.5, 1.0)))
    return made_grasp("virtual", side, mass, friction, hold=4.0, seed=83000 + 7 * i, **sequence)


def touch_and_declared(r):
    """The pads' first touch (the plant's normal force) and the contact the sequence declared [s]."""
    return r.t[np.argmax(np.any(r.normal_force > 0.0, axis=1))], r.t[np.argmax(r.signals["grasp_phase"] == 1)]


def test_the_fit_takes_no_samples_while_the_pads_press_before_the_contact_is_declared():
    """The model told right, on the virtual rig, seed 83's object 28 of the study (20.8 mm,
    14.3 g, mu 0.61; bench/grasp_sequence_study.py's draw and rig seed). Read through the
    camera, the width's rate swings with the frames' noise, the contact cue's "stands still"
    comes and goes, and the contact is declared long after the pads touch (the plant's normal
    force; measured 1.29 s and 2.01 s), beyond the fit's 0.24 s hold-back. The fit stops taking
    samples when the pads feel the object (GraspSequence::pressing()), so segment 1's slope is
    the model's true error, 0, within 3 % of K (measured 0.1 %; 20 % when the pressing was
    fitted as a stiffness error, and the object was then dropped in the hold)."""
    r = seed_83_object(still_from_angles=False)
    phase = r.signals["grasp_phase"]
    touch, declared = touch_and_declared(r)
    assert declared - touch > 0.24, (touch, declared)  # the case: the hold-back alone leaves the pressing in
    hold = np.argmax(phase == 2)
    fitted = np.array([r.signals["stiffness_error_f1s1"][hold], r.signals["stiffness_error_f1s2"][hold]])
    K = np.asarray(FINGER.stiffness)  # the rig's and the told model's: K - K_0 = 0
    assert np.all(np.abs(fitted) <= 0.03 * K), fitted / K
    assert not r.dropped, r.drop_time
    assert phase[-1] == 6


def test_standing_still_read_from_the_angles_declares_the_contact_before_the_pads_press_hard():
    """The same object with sequence.still_from_angles: the width's rate by the angles is not
    the camera-fused width's wander, so the contact is declared within the fit's 0.24 s
    hold-back of the first touch (measured 0.17 s; 0.72 s from the width's change), and the
    free-motion baseline frozen there holds little of the pressing: through the hold the
    plant's pads press with about the target the law asks (measured 1.0 x; 2.0 x with the
    late contact)."""
    late, r = seed_83_object(still_from_angles=False), seed_83_object(still_from_angles=True)
    touch, declared = touch_and_declared(r)
    assert declared - touch < 0.24, (touch, declared)

    def pressed_over_target(x):
        held = (x.signals["grasp_phase"] == 2) & np.all(x.normal_force > 0.0, axis=1)
        return np.mean(x.normal_force[held]) / np.mean(x.signals["squeeze_target"][held])

    assert pressed_over_target(r) < 1.3 < 1.6 < pressed_over_target(late), (pressed_over_target(r), pressed_over_target(late))
    assert not r.dropped and r.signals["grasp_phase"][-1] == 6
