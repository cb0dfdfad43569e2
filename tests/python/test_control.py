"""Controllers seen from Python: formulas, faults, signals, argument errors."""

import numpy as np
import pytest

import softgrip
from softgrip.finger import control


@pytest.fixture
def finger():
    return softgrip.Finger.thesis()


def test_pid_first_step_is_kp_e_plus_kd_de_over_alpha(finger):
    pid = control.PidController(finger)
    q, dq, qd = np.array([0.5, 0.4]), np.array([0.1, -0.2]), np.array([0.6, 0.45])
    pid.reset(q, dq=dq)
    p = pid.step(1e-3, q, qd, dq=dq)
    tau = 0.03 * (qd - q) + np.array([0.004, 0.0005]) * (0.0 - dq)
    np.testing.assert_allclose(p, np.clip(tau / finger.alpha, 0.0, 2.0), rtol=1e-12)


@pytest.mark.parametrize("make", [
    lambda f: control.PidController(f),
    lambda f: control.AdaptiveSlidingController(f),
])
def test_non_finite_measurement_commands_zero_and_reports_the_fault(finger, make):
    c = make(finger)
    c.reset([0.3, 0.3])
    assert np.all(c.step(1e-3, [0.3, 0.3], [0.8, 0.8]) >= 0)
    p = c.step(1e-3, [np.nan, 0.3], [0.8, 0.8])
    assert np.array_equal(p, [0.0, 0.0])
    assert c.fault == "non-finite measurement"
    p = c.step(1e-3, [0.3, 0.3], [0.8, 0.8], p=[np.inf, 0.0])
    assert np.array_equal(p, [0.0, 0.0])
    c.step(1e-3, [0.3, 0.3], [0.8, 0.8])
    assert c.fault == "ok"
    assert all(np.isfinite(v) for v in c.signals.values())


def test_adaptive_signals_expose_estimates_sliding_variable_and_lyapunov(finger):
    c = control.AdaptiveSlidingController(finger)
    names = c.signal_names
    for key in ("s_1", "s_2", "mass_hat_1", "stiffness_hat_2", "damping_hat_1", "fx_hat",
                "fy_hat", "V_hat"):
        assert key in names
    c.reset([0.5, 0.5])
    c.step(1e-3, [0.5, 0.5], [0.6, 0.6])
    # s = dq_hat - dq_d + Lambda (q - q_d) with dq_hat = 0 on the first sample
    np.testing.assert_allclose(c.sliding_variable, 10.0 * np.array([-0.1, -0.1]), atol=1e-12)
    np.testing.assert_allclose(c.theta_hat[:2], finger.masses, rtol=1e-3)


def test_adaptive_refuses_an_unknown_gain_naming_it(finger):
    with pytest.raises(KeyError, match="Kq"):
        control.AdaptiveSlidingController(finger, Kq=1.0)


def test_pid_refuses_a_gain_vector_of_the_wrong_length(finger):
    with pytest.raises(ValueError, match="pid kd"):
        control.PidController(finger, kd=[0.1, 0.2, 0.3])


def test_measurement_of_the_wrong_shape_is_refused_with_its_name(finger):
    c = control.PidController(finger)
    with pytest.raises(ValueError, match=r"q: expected shape \(2,\)"):
        c.step(1e-3, [0.1, 0.2, 0.3], [0.8, 0.8])


from hypothesis import given, settings, strategies as st

_angles = st.lists(st.floats(-10, 10), min_size=2, max_size=2)


@given(q=_angles, qd=_angles, dq=_angles, dqd=_angles, ddqd=_angles,
       kind=st.sampled_from(["pid", "adaptive_sliding"]))
@settings(max_examples=60, deadline=None)
def test_commands_are_always_finite_and_within_zero_and_p_max(q, qd, dq, dqd, ddqd, kind):
    finger = softgrip.Finger.thesis()
    c = control.PidController(finger) if kind == "pid" else control.AdaptiveSlidingController(finger)
    c.reset(q)
    for k in range(20):
        p = c.step(1e-3, q, qd, dqd, ddqd, dq=dq if k % 2 else None)
        assert np.all(np.isfinite(p)) and np.all(p >= 0.0) and np.all(p <= 2.0)
