"""What the hand can carry, from the model alone, against the gripper plant: the statics
against an independent time simulation, the carried mass against the plant's own drop
threshold at a constant squeeze (fingers, widths and frictions the model was not built on),
and the command's errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import softgrip
from softgrip.experiments.chapter6 import random_finger
from softgrip.hands.capacity import capacity, carried_mass, pad_squeeze
from softgrip.hands.gripper import GripperRig, grasp_start

THESIS = softgrip.Finger.thesis()
OTHER = random_finger(np.random.default_rng(5))  # 82 + 82 mm, K and alpha unlike the thesis's


def plant_drops(finger, p, friction, mass, side, seconds=2.0):
    """The gripper plant at a constant squeeze p, started from the fingers' rest at the faces."""
    rig = GripperRig(finger, finger, {"contact": {"friction": friction},
                                      "object": {"mass": mass, "side": side, "inertia": mass * side ** 2 / 6}})
    q0, p0 = grasp_start(rig, p, p)
    rig.reset(q0, p0=p0)
    rig.set_command(p0)
    rig.advance(int(seconds * 1000))
    return rig.dropped


def settled_against_wall(p, q_start, seconds):
    """A lone virtual rig against the wall where the object's face is (grasp_start's), started
    at rest at q_start under pressures p (no valve lag), after `seconds`: its angles."""
    cfg = GripperRig(THESIS, THESIS, {"object": {"side": 0.02}}).config
    # no valve lag: the chambers are at p from the first step (a vented start would move the
    # finger off q_start, and near a fold onto the other rest)
    fc = dict(cfg["finger1"], camera={"enabled": False}, substeps=0, time_constant=[0.0], rate_limit=1e6,
              obstacle={"enabled": True, "point": [0.09, 0.0], "normal": [-1.0, 0.0],
                        "stiffness": cfg["contact"]["stiffness"], "damping": cfg["contact"]["damping"]})
    lone = softgrip._core.VirtualRig(THESIS, fc)
    lone.reset(list(q_start))
    lone.run(np.tile(np.asarray(p, dtype=float), (int(round(seconds / lone.period)), 1)))
    return np.asarray(lone.q)


@settings(max_examples=12, deadline=None)
@given(st.floats(0.6, 1.6), st.floats(0.9, 1.9))
def test_the_statics_are_a_rest_of_the_time_simulation(p1, p2):
    """pad_squeeze minimises the potential; the virtual rig (ROS2 integrator, penalty contact)
    started there under the same pressures settles there again: two algorithms, one rest.
    (Its first period moves it by up to 5e-3 rad, and the finger's slow mode takes seconds to
    bring it back: at p = (1.47, 1.70) bar it is 2.7e-4 rad off after 1 s, 1e-8 after 3 s.)"""
    s = pad_squeeze(THESIS, [p1, p2], face=0.09)
    np.testing.assert_allclose(settled_against_wall([p1, p2], s.q, 3.0), s.q, atol=2e-5)


@pytest.mark.parametrize("p", [(0.9, 1.8), (1.13, 1.9), (1.3, 1.7), (1.6, 1.85)])
def test_the_statics_follow_the_loading_path_the_time_simulation_takes(p):
    """From vented, the time simulation settles where the statics' loading path ends."""
    rig = GripperRig(THESIS, THESIS, {"object": {"side": 0.02}})
    q_sim, _ = grasp_start(rig, p, p)
    np.testing.assert_allclose(pad_squeeze(THESIS, p, face=0.09).q, q_sim[:2], atol=2e-5)


def test_near_a_fold_the_time_simulation_creeps_and_the_statics_give_its_rest():
    """At p = (1.13, 1.8984) bar the finger against the wall is near a fold of its statics:
    grasp_start's 3 s settle from vented is still 0.37 rad away (q = 0.80, 1.88, creeping past
    the fold's ghost), and the rig started there goes on to the statics' rest (1.17, 1.93)."""
    p = (1.13, 1.8984)
    rig = GripperRig(THESIS, THESIS, {"object": {"side": 0.02}})
    q_sim, _ = grasp_start(rig, p, p)
    s = pad_squeeze(THESIS, p, face=0.09)
    assert np.abs(s.q - q_sim[:2]).max() > 0.1
    np.testing.assert_allclose(settled_against_wall(p, q_sim[:2], 3.0), s.q, atol=2e-5)


@pytest.mark.parametrize("finger, p, side, friction", [
    (THESIS, (1.0, 1.5), 0.020, 0.5),
    (THESIS, (1.5, 1.0), 0.024, 0.3),
    (OTHER, (1.3, 1.2), 0.017, 0.8),
    (OTHER, (1.5, 1.2), 0.022, 1.0),
    (OTHER, (0.8, 1.5), 0.022, 0.6),
])
def test_the_carried_mass_is_the_plants_drop_threshold_within_10_percent(finger, p, side, friction):
    m = carried_mass(finger, p, 0.5 * (0.2 - side), friction)
    assert m > 0.002
    assert not plant_drops(finger, p, friction, 0.9 * m, side), f"dropped {0.9 * m:.4f} kg"
    assert plant_drops(finger, p, friction, 1.1 * m, side), f"held {1.1 * m:.4f} kg"


@pytest.mark.parametrize("finger, side, friction", [(THESIS, 0.024, 0.3), (OTHER, 0.017, 0.8)])
def test_the_capacity_is_held_below_and_dropped_above_at_its_own_squeeze(finger, side, friction):
    c = capacity(finger, 2.0, side, friction, resolution=5)
    assert c.mass > 0.01 and (c.pressures <= 2.0).all()
    assert not plant_drops(finger, c.pressures, friction, 0.9 * c.mass, side)
    assert plant_drops(finger, c.pressures, friction, 1.1 * c.mass, side)


@pytest.mark.parametrize("finger, side, friction, disturbance", [(THESIS, 0.020, 0.3, 0.0), (OTHER, 0.017, 0.8, 0.3)])
def test_a_squeeze_cap_caps_the_capacity_at_what_friction_carries_on_the_capped_force(finger, side, friction,
                                                                                      disturbance):
    """A grip law capped at N_max carries (2 mu N_max - |F|) / (g + a) when the cap binds (the
    closed form, not the bisection), at pressures whose statics press at least N_max; a cap above
    the uncapped squeeze changes nothing."""
    a = 0.178
    free = capacity(finger, 2.0, side, friction, disturbance=disturbance, acceleration=a, resolution=5)
    cap = 0.5 * free.normal_force
    capped = capacity(finger, 2.0, side, friction, disturbance=disturbance, acceleration=a, resolution=5,
                      squeeze_max=cap)
    assert capped.mass == pytest.approx((2.0 * friction * cap - disturbance) / (9.81 + a), abs=2e-7)
    assert capped.normal_force == cap
    T = 0.5 * (capped.mass * (9.81 + a) + disturbance)
    assert pad_squeeze(finger, capped.pressures, 0.5 * (0.2 - side), T).normal_force >= cap
    loose = capacity(finger, 2.0, side, friction, disturbance=disturbance, acceleration=a, resolution=5,
                     squeeze_max=2.0 * free.normal_force)
    assert loose.mass == pytest.approx(free.mass, abs=1e-7) and np.array_equal(loose.pressures, free.pressures)


def test_a_squeeze_whose_tips_miss_the_faces_carries_nothing():
    """At 2 bar in both chambers the thesis finger curls past the face without pressing it:
    the model says 0, and the plant drops even a 1 g object."""
    assert carried_mass(THESIS, (2.0, 2.0), 0.09, 1.0) == 0.0
    assert plant_drops(THESIS, (2.0, 2.0), 1.0, 0.001, 0.02)


def test_bad_input_names_what_is_wrong():
    with pytest.raises(ValueError, match="p: expected 2 finite pressures"):
        pad_squeeze(THESIS, [1.0, np.nan], 0.09)
    with pytest.raises(ValueError, match="face"):
        pad_squeeze(THESIS, [1.0, 1.0], -0.01)
    with pytest.raises(ValueError, match="friction"):
        carried_mass(THESIS, [1.0, 1.5], 0.09, 0.0)
    with pytest.raises(ValueError, match="squeeze_max: expected a force > 0 N"):
        carried_mass(THESIS, [1.0, 1.5], 0.09, 0.5, squeeze_max=0.0)


def test_the_command_writes_the_map_and_refuses_an_object_wider_than_the_hand(tmp_path, capsys):
    from softgrip.cli import main

    out = tmp_path / "cap"
    assert main(["grasp", "capacity", "--friction", "0.5", "--masses", "10,200", "--resolution", "3",
                 "--out", str(out)]) == 0
    rows = (out / "capacity.csv").read_text().splitlines()
    assert rows[0] == "mass_g,friction,need_per_pad_N,capacity_g,within_capacity"
    assert [r.split(",")[-1] for r in rows[1:]] == ["1", "0"]
    assert (out / "capacity.png").stat().st_size > 0
    assert main(["grasp", "capacity", "--side", "250", "--out", str(tmp_path / "x")]) == 2
    assert "--side 250.0 mm must be below --base-separation 200.0 mm" in capsys.readouterr().err
