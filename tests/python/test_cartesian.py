"""Fingertip control on the virtual rig (thesis chapter 6): the camera, the junction
compliance and the load cell against independent computations, the typed references from
Python, and the must-show comparison of the adaptive Jacobian controller with feedback
linearisation on fingers other than the thesis's.
"""

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.tip import control as cartesian
from softgrip.finger import control, references


def pcc_tip(q, L):
    """The PCC tip from its formula (independent of softgrip's kinematics)."""
    def chord(qi, Li):
        if abs(qi) < 1e-3:
            return np.array([Li * (qi / 2 - qi ** 3 / 24), Li * (1 - qi ** 2 / 6)])
        return np.array([Li * (1 - np.cos(qi)) / qi, Li * np.sin(qi) / qi])
    R = lambda a: np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
    return chord(q[0], L[0]), chord(q[0], L[0]) + R(q[0]) @ chord(q[1], L[1]), R


# ---- typed references --------------------------------------------------------------------------

def test_a_tip_reference_into_a_joint_controller_is_a_type_error_that_says_why():
    f = softgrip.Finger.thesis()
    rig = control.IdealRig(f)
    with pytest.raises(TypeError, match="bending-angle controller.*not a fingertip TipReference"):
        control.simulate_closed_loop(rig, control.PidController(f), cartesian.thesis_path(), 1.0)
    with pytest.raises(TypeError, match="fingertip controller.*TipReference"):
        control.simulate_closed_loop(rig, cartesian.CartesianAdaptiveController(f),
                                     references.thesis_pid(), 1.0)
    with pytest.raises(TypeError, match="fingertip controller.*TipReference"):
        cartesian.simulate(rig, cartesian.CartesianFlController(f), references.thesis_pid(), 1.0)


def test_a_fingertip_controller_is_refused_on_a_rig_without_a_camera():
    f = softgrip.Finger.thesis()
    with pytest.raises(ValueError, match="missing: tip"):
        cartesian.simulate(softgrip.VirtualRig(f), cartesian.CartesianAdaptiveController(f),
                           cartesian.thesis_path(), 0.1)


def test_unknown_gain_is_refused_by_name():
    with pytest.raises(KeyError, match="unknown key 'Kq'"):
        cartesian.CartesianAdaptiveController(softgrip.Finger.thesis(), Kq=1.0)


# ---- the camera ---------------------------------------------------------------------------------

def camera_run(cfg, T=3.0, seed=4):
    f = softgrip.Finger.thesis()
    rig = softgrip.VirtualRig(f, dict(cfg, seed=seed))
    k = int(T * 1000)
    t = np.arange(k) / 1000.0
    P = np.c_[0.8 + 0.5 * np.sin(2 * t), 0.9 + 0.5 * np.cos(3 * t)]
    return rig.run(P)


def test_camera_frames_arrive_at_their_rate_late_by_the_latency_with_their_noise():
    out = camera_run({"camera": {"enabled": True, "rate": 60.0, "latency": 0.025, "noise": 2e-4}})
    t, tc, valid = out["t"], out["tip_camera_t"], out["tip_camera_valid"].astype(bool)
    assert not valid[t < 0.025].any()           # nothing before the first frame has arrived
    age = (t - tc)[valid]
    assert age.min() >= 0.025 - 1e-9            # never earlier than the latency
    assert age.max() <= 0.025 + 1 / 60 + 1e-3 + 1e-9   # at most one frame period older
    rows = np.flatnonzero(valid)
    frames, first = np.unique(tc[rows], return_index=True)   # each frame's first row
    assert abs(len(frames) - (t[-1] - 0.025) * 60) <= 2
    # Each frame is the true tip at its capture time plus noise: std 0.2 mm within its SE.
    idx = np.searchsorted(t, frames)
    assert np.allclose(t[idx], frames)
    err = out["tip_camera"][rows[first]] - out["tip"][idx]
    n = err.size
    sd = np.sqrt(np.mean(err ** 2))
    z = (sd - 2e-4) / (2e-4 / np.sqrt(2 * n))
    assert abs(z) < 4, (sd, z)


def test_a_camera_dropout_is_flagged_invalid_never_filled_in():
    out = camera_run({"camera": {"enabled": True, "dropout_start": 1.0, "dropout_end": 1.5}})
    t, tc, valid = out["t"], out["tip_camera_t"], out["tip_camera_valid"].astype(bool)
    captured_inside = (tc >= 1.0) & (tc < 1.5)
    assert captured_inside.any()
    assert not valid[captured_inside].any()
    assert np.isnan(out["tip_camera"][captured_inside]).all()
    assert valid[(tc >= 1.5) & (t > 1.6)].all()


def test_camera_does_not_change_the_flex_noise_of_a_seed():
    a = camera_run({})
    b = camera_run({"camera": {"enabled": True, "drop_probability": 0.3}})
    np.testing.assert_array_equal(a["q"], b["q"])
    np.testing.assert_array_equal(a["p"], b["p"])


def test_drop_probability_is_honoured():
    out = camera_run({"camera": {"enabled": True, "drop_probability": 0.25}}, T=10.0)
    tc, valid = out["tip_camera_t"], out["tip_camera_valid"].astype(bool)
    _, first = np.unique(tc, return_index=True)
    lost = ~valid[first]
    n = lost.size
    z = (lost.mean() - 0.25) / np.sqrt(0.25 * 0.75 / n)
    assert abs(z) < 4, z


@pytest.mark.parametrize("key, value, match", [
    ("rate", 2000.0, "camera.rate"), ("latency", 2.0, "camera.latency"),
    ("drop_probability", 1.0, "camera.drop_probability"), ("noise", -1.0, "camera.noise")])
def test_bad_camera_config_names_the_key(key, value, match):
    with pytest.raises(ValueError, match=match):
        softgrip.VirtualRig(softgrip.Finger.thesis(), {"camera": {"enabled": True, key: value}})


# ---- compliance and the load cell ---------------------------------------------------------------

def test_junction_and_base_deflection_follow_the_moments_of_the_tip_force():
    f = softgrip.Finger.thesis()
    c0, c1, F = 2.0, 3.0, np.array([0.2, -0.05])
    rig = softgrip.VirtualRig(f, {"base_compliance": c0, "junction_compliance": c1,
                                  "flex_noise": 0.0, "pressure_noise": 0.0,
                                  "force": {"enabled": True, "start": 0.0, "force": list(F)}})
    rig.set_command([0.8, 0.8])
    rig.advance(3000)                              # settled
    q = rig.q
    e1, tip_pcc, R = pcc_tip(q, f.lengths)
    b0, b1 = rig.base_deflection, rig.junction_deflection
    tip = R(b0) @ (e1 + R(b1) @ (tip_pcc - e1))    # the deflected tip, written independently
    np.testing.assert_allclose(rig.tip, tip, atol=1e-12)
    cross = lambda r: r[1] * F[0] - r[0] * F[1]
    assert b0 == pytest.approx(c0 * cross(tip), rel=1e-3)
    assert b1 == pytest.approx(c1 * cross(tip - R(b0) @ e1), rel=1e-3)
    assert abs(b1) > 0.01                          # a deflection that matters (> 1 mm at the tip)


def test_load_cell_reads_the_penetration_times_its_stiffness():
    f = softgrip.Finger.thesis()
    rig = softgrip.VirtualRig(f, {"load_cell": {"enabled": True, "point": [0.07, 0.0],
                                                "normal": [-1.0, 0.0], "stiffness": 2000.0,
                                                "noise": 0.0}})
    rig.set_command([1.2, 1.2])
    rig.advance(3000)
    depth = rig.tip[0] - 0.07
    assert depth > 0
    assert rig.load_cell_force == pytest.approx(2000.0 * depth, rel=1e-3)
    assert rig.tip_force[0] == pytest.approx(-rig.load_cell_force, rel=1e-9)


@pytest.mark.parametrize("table, on", [({"point": [0.07, 0.0]}, True), ({"enabled": False, "point": [0.07, 0.0]}, False)])
def test_a_load_cell_table_enables_the_face_as_an_obstacle_table_does(table, on):
    # a table given without `enabled` was silently no face at all, where an obstacle's is one
    rig = softgrip.VirtualRig(softgrip.Finger.thesis(), {"load_cell": dict(table, noise=0.0)})
    assert rig.config["load_cell"]["enabled"] is on
    rig.set_command([1.2, 1.2])
    rig.advance(3000)
    assert bool(rig.load_cell_force > 0.0) is on and bool(rig.tip[0] < 0.0705) is on


# ---- must show: the adaptive Jacobian controller against feedback linearisation ---------------

def random_finger(rng):
    from softgrip.experiments.chapter6 import random_finger as chapter6_finger
    return chapter6_finger(rng)


def test_adaptive_beats_feedback_linearisation_and_learns_the_bent_finger():
    """Estimates at 70 % (lengths, masses, K, D, alpha), base and junction compliance (told to
    the load observer), 0.2 N from 5 to 15 s, camera latency and noise; the thesis finger and
    three others, other seeds. A reachable 8 mm ellipse around the tip at q = (0.9, 1.1) of
    each true finger."""
    from softgrip.experiments import chapter6
    rng = np.random.default_rng(3)
    fingers = [softgrip.Finger.thesis()] + [random_finger(rng) for _ in range(3)]
    rows = []
    for i, f in enumerate(fingers):
        qc = np.array([0.9, 1.1])
        ref = cartesian.ellipse(np.asarray(f.tip(qc)), (0.008, 0.008))
        est = chapter6.scaled_estimate(f)
        c = chapter6.compare(f, ref, seed=10 + i, q0=qc, estimate=est, compliance=chapter6.COMPLIANCE)
        rows.append((c.rmse_adaptive, c.rmse_fl, c.kin_error_start, c.kin_error_end,
                     c.adaptive.signals["length_hat_1"][-1] / f.lengths[0]))
        assert c.adaptive.p_cmd.min() >= 0 and c.adaptive.p_cmd.max() <= chapter6.P_MAX
    for ada, fl, k0, k1, ratio in rows:
        assert ada < fl, rows
        # Y_k(q) L_hat converges to the measured tip, to the camera noise's scale (the load
        # observer is there within the first second, whose mean k0 is already small), and the
        # first length to within 1 % of the truth.
        assert k1 < 0.1 * k0 and k1 < 2e-4, rows
        assert abs(ratio - 1) < 0.01, rows


def test_without_the_prediction_term_the_lengths_do_not_learn_the_tip():
    """The mutant the composite term exists for (the gradient length law, load_observer off):
    gamma_p = 0 tracks, but Y_k(q) L_hat stays far from the measured tip."""
    from softgrip.experiments import chapter6
    f = softgrip.Finger.thesis()
    qc = np.array([0.9, 1.1])
    ref = cartesian.ellipse(np.asarray(f.tip(qc)), (0.008, 0.008))
    est = chapter6.scaled_estimate(f)
    run = cartesian.simulate(chapter6.chapter6_rig(f, 10),
                             cartesian.CartesianAdaptiveController(est, p_max=2.0, prediction_gain=0.0,
                                                                   load_observer=False),
                             ref, 20.0, q0=qc)
    kin = np.c_[run.signals["xk_hat"], run.signals["yk_hat"]]
    assert np.linalg.norm(kin[-1] - run.tip[-1]) > 5e-3


def test_compliance_against_a_stiff_load_cell_settles_in_balance():
    """A stiff face and a compliant finger: beta, the face's force and the tip agree (the plain
    fixed-point iteration of beta chattered here: its gain is c k r^2 ~ 70)."""
    f = softgrip.Finger.thesis()
    c0, c1, k = 2.0, 3.0, 2000.0
    n = np.array([-0.88, 0.48]) / np.hypot(-0.88, 0.48)
    point = np.array([0.0502, 0.1318])
    rig = softgrip.VirtualRig(f, {"base_compliance": c0, "junction_compliance": c1,
                                  "flex_noise": 0.0, "pressure_noise": 0.0,
                                  "load_cell": {"enabled": True, "point": list(point),
                                                "normal": list(n), "stiffness": k, "noise": 0.0}})
    rig.set_command([0.8, 0.8])
    rig.advance(3000)
    e1, tip_pcc, R = pcc_tip(rig.q, f.lengths)
    b0, b1 = rig.base_deflection, rig.junction_deflection
    tip = R(b0) @ (e1 + R(b1) @ (tip_pcc - e1))
    np.testing.assert_allclose(rig.tip, tip, atol=1e-12)
    depth = -n @ (tip - point)
    assert depth > 0
    F = rig.load_cell_force
    assert F == pytest.approx(k * depth, rel=1e-3)
    cross = lambda r: r[1] * F * n[0] - r[0] * F * n[1]
    assert b0 == pytest.approx(c0 * cross(tip), rel=1e-3)
    assert b1 == pytest.approx(c1 * cross(tip - R(b0) @ e1), rel=1e-3)
