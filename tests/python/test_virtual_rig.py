"""Virtual rig from Python: config dict checking, reproducibility, protocol runs, and the
sampled-input ROS2 simulator against finely sub-stepped RK4 (an independent integrator)."""

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger.excitation import multisine, ramp, run_on_rig, validation_sine


@pytest.fixture(scope="module")
def finger():
    return softgrip.Finger.thesis()


def test_unknown_config_key_is_refused_with_its_name(finger):
    with pytest.raises(KeyError, match="unknown key 'flex_nosie'"):
        _core.VirtualRig(finger, {"flex_nosie": 0.1})
    with pytest.raises(KeyError, match="'obstacle': unknown key 'stifness'"):
        _core.VirtualRig(finger, {"obstacle": {"stifness": 1.0}})


def test_bad_config_value_is_refused_naming_the_key(finger):
    with pytest.raises(ValueError, match="p_max"):
        _core.VirtualRig(finger, {"p_max": -1})
    with pytest.raises(ValueError, match="rate_limit: expected a number"):
        _core.VirtualRig(finger, {"rate_limit": "fast"})
    with pytest.raises(ValueError, match="force.forces"):
        _core.VirtualRig(finger, {"force": {"times": [0, 1], "forces": [[0, 0]]}})


def test_default_config_round_trips_through_the_rig(finger):
    d = _core.default_rig_config()
    assert d["sample_rate"] == 1000.0 and d["flex_cutoff"] == 30.0
    rig = _core.VirtualRig(finger, d)
    assert rig.config == d


def test_same_seed_gives_the_same_log_and_another_seed_another(finger):
    proto = validation_sine(duration=0.5, settle=0.1)
    a = run_on_rig(_core.VirtualRig(finger, None, 5), proto)
    b = run_on_rig(_core.VirtualRig(finger, None, 5), proto)
    c = run_on_rig(_core.VirtualRig(finger, None, 6), proto)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.p, b.p)
    assert np.abs(a.q - c.q).max() > 0


def test_run_log_rows_are_readings_at_each_period_and_the_command_sent_then(finger):
    rig = _core.VirtualRig(finger, None, 1)
    rig.reset([0.0, 0.0])
    P = np.column_stack([np.linspace(0, 1, 100), np.full(100, 0.5)])
    out = rig.run(P)
    np.testing.assert_allclose(out["t"], np.arange(100) * 1e-3, atol=1e-12)
    np.testing.assert_array_equal(out["p_cmd"], P)
    assert out["q"].shape == (100, 2) and out["tip"].shape == (100, 2)
    assert rig.time == pytest.approx(0.1)


def test_protocols_cover_the_thesis_ranges():
    r = ramp()
    assert r.p_cmd[0, 0] == pytest.approx(0.3) and r.p_cmd.max() == pytest.approx(1.8)
    assert np.diff(r.p_cmd[:15000, 0]).max() * 1000 == pytest.approx(0.1)
    m = multisine(duration=10)
    assert m.p_cmd.min() >= 0.29 and m.p_cmd.max() <= 1.71
    # the two actuators share no frequency: their inputs are uncorrelated
    assert abs(np.corrcoef(m.p_cmd[:, 0], m.p_cmd[:, 1])[0, 1]) < 0.1


def test_ros2_simulator_converges_at_second_order_to_finely_substepped_rk4(finger):
    t = np.arange(3000) * 1e-3
    P = np.column_stack([0.8 + 0.4 * np.sin(3 * t), 0.8 + 0.4 * np.sin(3 * t + 1.57)])
    q_ros = _core.simulate_sampled(finger, [0.3, 0.3], [0.0, 0.0], P, 1e-3, 1)
    # RK4 on a 0.25 ms grid with the pressure interpolated the same way (linearly).
    t4 = np.arange(12000) * 2.5e-4
    P4 = np.column_stack([np.interp(t4, t, P[:, i]) for i in range(2)])
    _, q4, _ = _core.simulate_open_loop(finger, [0.3, 0.3], [0.0, 0.0],
                                        0.5 * (P4 + np.vstack([P4[1:], P4[-1:]])), None, 2.5e-4, 0,
                                        "rk4")
    ref = q4[::4][: len(q_ros)]
    err1 = np.abs(q_ros - ref)[100:].max()
    q_ros2 = _core.simulate_sampled(finger, [0.3, 0.3], [0.0, 0.0], P, 1e-3, 2)
    err2 = np.abs(q_ros2 - ref)[100:].max()
    print("ROS2 - RK4 after the initial transient: 1 step/ms", err1, "2 steps/ms", err2)
    assert err1 < 5e-4  # vs the flex noise of ~1e-3 rad after the sensor filter
    assert err2 < err1 / 3  # second order: halving h divides the error by ~4


def test_fault_injection_shows_in_the_log(finger):
    rig = _core.VirtualRig(finger, None, 1)
    rig.reset([0.0, 0.0])
    rig.override_flex(1, float("nan"))
    rig.advance()
    _, q, _ = rig.measurement
    assert np.isnan(q[1]) and np.isfinite(q[0])


def test_integrator_choice_is_a_config_key(finger):
    rig = _core.VirtualRig(finger, {"integrator": "ros2"})
    assert rig.substeps == 2 and rig.config["integrator"] == "ros2"  # steps of <= 0.5 ms
    assert _core.VirtualRig(finger, {"integrator": "rk4"}).substeps >= 20  # stiffness
    with pytest.raises(ValueError, match="integrator: expected 'rk4' or 'ros2'"):
        _core.VirtualRig(finger, {"integrator": "euler"})
