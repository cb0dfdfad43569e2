"""softgrip.hands.gripper.GripperRig: the bindings, the config dict and its errors (the physics is
tested in C++: tests/cpp/plant/test_gripper_rig.cpp, test_grasped_object.cpp)."""

import numpy as np
import pytest

import softgrip
from softgrip.hands.gripper import GripperRig, grasp_start

FINGER = softgrip.Finger.thesis()
QUIET = {"flex_noise": 0.0, "flex_quantum": 0.0, "pressure_noise": 0.0}


@pytest.mark.parametrize(
    "config, key",
    [
        ({"objekt": {}}, "objekt"),
        ({"object": {"mas": 0.02}}, "mas"),
        ({"contact": {"friction_coefficient": 1.0}}, "friction_coefficient"),
        ({"finger2": {"sample_rat": 1000.0}}, "sample_rat"),
    ],
)
def test_unknown_key_raises_key_error_naming_it(config, key):
    with pytest.raises(KeyError, match=key):
        GripperRig(FINGER, FINGER, config)


@pytest.mark.parametrize(
    "config, key",
    [
        ({"object": {"mass": -0.02}}, "object.mass"),
        ({"object": {"side": "big"}}, "object.side"),
        ({"contact": {"tangential_stiffness": 0.0}}, "contact.tangential_stiffness"),
        ({"base_separation": 0.0}, "base_separation"),
        ({"finger2": {"sample_rate": 500.0}}, "finger2.sample_rate"),
        ({"finger1": {"p_max": -1.0}}, "p_max"),
    ],
)
def test_bad_value_raises_value_error_naming_the_key(config, key):
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        GripperRig(FINGER, FINGER, config)


def test_config_round_trips_and_defaults_are_documented_values():
    rig = GripperRig(FINGER, FINGER, {"contact": {"friction": 0.7}, "object": {"mass": 0.03}})
    c = rig.config
    assert c["contact"]["friction"] == 0.7
    assert c["object"]["mass"] == 0.03
    assert c["object"]["inertia"] == pytest.approx(0.03 * 0.02**2 / 6)  # uniform square
    assert c["contact"]["stiffness"] == 2000.0
    assert c["base_separation"] == 0.2
    assert rig.substeps == 4  # 0.25 ms with the object


def test_without_object_each_finger_is_a_lone_virtual_rig():
    f1, f2 = {"seed": 3}, {"seed": 4, "obstacle": {"point": [0.05, 0.0]}}
    rig = GripperRig(FINGER, FINGER, {"object_enabled": False, "finger1": f1, "finger2": f2})
    a, b = softgrip.VirtualRig(FINGER, f1), softgrip.VirtualRig(FINGER, f2)
    q0 = np.array([0.1, 0.0, 0.2, 0.1])
    rig.reset(q0)
    a.reset(q0[:2])
    b.reset(q0[2:])
    for k in range(300):
        p = np.array([1.0 + 0.5 * np.sin(0.01 * k), 0.5, 0.8, 1.5])
        rig.set_command(p)
        a.set_command(p[:2])
        b.set_command(p[2:])
        rig.advance()
        a.advance()
        b.advance()
        t, q, pm = rig.measurement
        assert np.array_equal(q, np.concatenate([a.measurement[1], b.measurement[1]]))
        assert np.array_equal(pm, np.concatenate([a.measurement[2], b.measurement[2]]))
    # finger 1 mirrored about its base at +100 mm, finger 2 at -100 mm
    assert rig.tip(0)[0] == 0.1 - a.tip[0]
    assert rig.tip(1)[0] == -0.1 + b.tip[0]
    assert rig.object_pose.tolist() == [0.0, 0.0, 0.0]
    assert not rig.dropped


def test_grasp_holds_and_run_matches_stepping():
    cfg = {"finger1": QUIET, "finger2": QUIET}
    rig, twin = GripperRig(FINGER, FINGER, cfg), GripperRig(FINGER, FINGER, cfg)
    q0, p0 = grasp_start(rig, [1.0, 1.5], [1.0, 1.5])
    for r in (rig, twin):
        r.reset(q0, p0=p0)
    tips = rig.tips
    assert rig.object_pose[1] == pytest.approx(tips[:, 1].mean(), abs=1e-12)  # centred between the tips
    assert rig.contact(0)["in_contact"] and rig.contact(1)["in_contact"]
    P = np.tile(p0, (1000, 1))
    log = rig.run(P)
    for k in range(1000):
        twin.set_command(P[k])
        twin.advance()
    assert np.array_equal(rig.object_pose, twin.object_pose)
    assert np.array_equal(rig.q, twin.q)
    assert log["object_pose"].shape == (1000, 3) and log["normal_force"].shape == (1000, 2)
    assert not rig.dropped and rig.drop_time < 0
    # held: the contacts carry the weight, m g = 0.196 N, shared by the two tips
    ft = [rig.contact(i)["tangential_force"] for i in (0, 1)]
    assert abs(ft[0]) + abs(ft[1]) == pytest.approx(0.02 * 9.81, rel=1e-4)


def test_slippery_object_is_reported_dropped():
    rig = GripperRig(FINGER, FINGER, {"contact": {"friction": 0.05}})
    q0, p0 = grasp_start(rig, [1.0, 1.5], [1.0, 1.5])
    rig.reset(q0, p0=p0)
    rig.set_command(p0)
    rig.advance(500)
    assert rig.dropped and 0.0 < rig.drop_time < 0.5
    assert rig.contact(0)["slip_distance"] > 0.005
