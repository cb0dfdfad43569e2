"""The shaped-locked gripper controller from Python (chapter 7): gains and presets, the gripping
spring rule, and the controller's torque on the reference against each finger's inverse
dynamics computed here through the Finger API (mirror, midpoint/difference, Jacobians)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import softgrip
from softgrip.hands import shaped_locked as grasp_control

BASES = (np.array([0.1, 0.0]), np.array([-0.1, 0.0]))
MIRROR = (np.diag([-1.0, 1.0]), np.eye(2))  # finger 1 (index 0) bends towards -x


def test_thesis_preset_is_tables_6_1_and_6_2():
    g = grasp_control.preset_gains("thesis")
    table = dict(kp_L=200, kv_L=3, Gamma_Lk=0.0325, Gamma_Ld=0.4, P_L=1, lambda_1=20,
                 k_E=100, kd_E=5, Gamma_Ed=0.4, P_E=1, lambda_2=20)
    for k, v in table.items():
        assert g[k] == v, k
    f = softgrip.Finger.thesis()
    c = grasp_control.ShapedLockedController(f, f)  # preset="thesis" by default
    assert c.gains["kp_L"] == 200 and c.name == "shaped-locked"
    assert c.reads == "angles"
    assert grasp_control.ShapedLockedController(f, f, use_camera_tips=True).reads == "angles, tip"


def test_bad_gains_are_named():
    f = softgrip.Finger.thesis()
    with pytest.raises(KeyError, match="unknown key 'kp'.*kp_L"):
        grasp_control.ShapedLockedController(f, f, kp=3.0)
    with pytest.raises(ValueError, match="preset.*'slope_limited'.*'tesis'"):
        grasp_control.ShapedLockedController(f, f, preset="tesis")
    with pytest.raises(ValueError, match="lambda_1"):
        grasp_control.ShapedLockedController(f, f, lambda_1=0.0)
    with pytest.raises(ValueError, match="estimate2.*two-segment"):
        three = softgrip.Finger(lengths=[0.05] * 3, masses=[0.02] * 3, stiffness=[0.07] * 3,
                                damping=[0.003] * 3, alpha=[0.07] * 3)
        grasp_control.ShapedLockedController(f, three)


@settings(max_examples=200, deadline=None)
@given(m=st.floats(0.0, 2.0), mu=st.floats(0.05, 2.0), w=st.floats(0.001, 0.2), s=st.floats(1.0, 5.0))
def test_gripping_spring_holds_the_object_by_friction(m, mu, w, s):
    ks = grasp_control.gripping_spring_stiffness(m, mu, w, s)
    normal = ks * w  # the squeeze on each face
    assert 2 * mu * normal == pytest.approx(s * m * 9.81, rel=1e-12, abs=1e-15)


def test_gripping_spring_bad_input_is_named():
    with pytest.raises(ValueError, match="friction_coefficient"):
        grasp_control.gripping_spring_stiffness(0.02, 0.0, 0.02)
    with pytest.raises(ValueError, match="grasp_width"):
        grasp_control.gripping_spring_stiffness(0.02, 0.5, -0.01)


def tip_state(f, i, q, dq, ddq):
    """Tip i's position, rate and acceleration in the gripper frame, from the Finger API."""
    R = MIRROR[i]
    J, dJ = f.jacobian(q), f.jacobian_dot(q, dq)
    return BASES[i] + R @ f.tip(q), R @ J @ dq, R @ (J @ ddq + dJ @ dq)


@settings(max_examples=30, deadline=None)
@given(q=st.lists(st.floats(0.3, 1.5), min_size=4, max_size=4),
       dq=st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4),
       ddq=st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4))
def test_torque_on_the_reference_is_each_fingers_inverse_dynamics(q, dq, ddq):
    f = softgrip.Finger.thesis()
    q, dq, ddq = (np.asarray(v, float) for v in (q, dq, ddq))
    x1, v1, a1 = tip_state(f, 0, q[:2], dq[:2], ddq[:2])
    x2, v2, a2 = tip_state(f, 1, q[2:], dq[2:], ddq[2:])
    c = grasp_control.ShapedLockedController(f, f, preset="default", p_max=1e6, singularity_damping=1e-9)
    c.reset(0.0, q, dq=dq)
    p = c.step(1e-3, 0.0, q, xL=(x1 + x2) / 2, xE=x1 - x2, dxL=(v1 + v2) / 2, ddxL=(a1 + a2) / 2,
               dxE=v1 - v2, ddxE=a1 - a2, dq=dq)
    assert c.fault == "ok"
    tau = np.concatenate([f.inverse_dynamics(q[:2], dq[:2], ddq[:2]), f.inverse_dynamics(q[2:], dq[2:], ddq[2:])])
    alpha = np.concatenate([f.alpha, f.alpha])
    expected = np.clip(tau / alpha, 0.0, None)  # unidirectional chambers
    np.testing.assert_allclose(p, expected, rtol=1e-7, atol=1e-9)


def test_the_spring_pulls_the_tips_together():
    f = softgrip.Finger.thesis()
    c = grasp_control.ShapedLockedController(f, f, preset="default", gripping_stiffness=20.0)
    q = np.array([0.9, 1.1, 0.7, 1.3])
    c.reset(0.0, q)
    c.step(1e-3, 0.0, q, xL=(0.0, 0.08), xE=(0.02, 0.0))
    x1 = BASES[0] + MIRROR[0] @ f.tip(q[:2])
    x2 = BASES[1] + MIRROR[1] @ f.tip(q[2:])
    s = c.signals
    f1 = np.array([s["grip_force_x"], s["grip_force_y"]])
    np.testing.assert_allclose(f1, 20.0 * (x2 - x1), rtol=1e-12)  # eq. 6-63, i = 1
    assert f1 @ (x2 - x1) > 0
    assert s["grip_force"] == pytest.approx(20.0 * math.dist(x1, x2), rel=1e-12)


def test_non_finite_input_commands_zero_and_faults():
    f = softgrip.Finger.thesis()
    c = grasp_control.ShapedLockedController(f, f, preset="default")
    q = np.array([0.9, 1.1, 0.9, 1.1])
    c.reset(0.0, q)
    c.step(1e-3, 0.0, q, xL=(0.0, 0.08), xE=(0.02, 0.0))
    theta = c.theta_locked_hat.copy()
    p = c.step(1e-3, 0.001, np.array([0.9, np.nan, 0.9, 1.1]), xL=(0.0, 0.08), xE=(0.02, 0.0))
    assert c.fault == "non-finite measurement"
    np.testing.assert_array_equal(p, np.zeros(4))
    np.testing.assert_array_equal(c.theta_locked_hat, theta)
    with pytest.raises(ValueError, match="xE"):
        c.step(1e-3, 0.0, q, xL=(0.0, 0.08), xE=(0.02,))


def test_camera_tips_as_a_sequence_are_the_tip_and_tip2_keywords():
    # The same camera tips given as tips=[...] and as tip=, tip2= drive two controllers to the
    # same command, bit for bit; without tips a third commands otherwise (it reads them).
    f = softgrip.Finger.thesis()
    q = np.array([0.9, 1.1, 0.7, 1.3])
    x1 = BASES[0] + MIRROR[0] @ f.tip(q[:2]) + [0.002, 0.0]  # the cameras see the tips 2 mm off
    x2 = BASES[1] + MIRROR[1] @ f.tip(q[2:]) - [0.002, 0.0]
    c = [grasp_control.ShapedLockedController(f, f, preset="default", use_camera_tips=True) for _ in range(3)]
    for ck in c:
        ck.reset(0.0, q)
    ref = dict(xL=(0.0, 0.08), xE=(0.02, 0.0))
    for k in range(1, 40):
        t = 1e-3 * k
        cam = ((t - 0.02, *x1), (t - 0.02, *x2)) if k % 10 == 1 else (None, None)
        a = c[0].step(1e-3, t, q, tips=list(cam), **ref)
        b = c[1].step(1e-3, t, q, tip=cam[0], tip2=cam[1], **ref)
        blind = c[2].step(1e-3, t, q, **ref)
        np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(a - blind)) > 1e-9
    with pytest.raises(ValueError, match="not both"):
        c[0].step(1e-3, 0.05, q, tips=[None, None], tip=(0.0, 0.0, 0.0), **ref)
    with pytest.raises(ValueError, match="2 fingers, got 3"):
        c[0].step(1e-3, 0.05, q, tips=[None, None, None], **ref)
    with pytest.raises(ValueError, match=r"tips\[1\]"):
        c[0].step(1e-3, 0.05, q, tips=[None, (0.0, 1.0)], **ref)
