"""The control layer's one table of controller names (control/controller_factory.hpp, exported
as softgrip.finger.control.CONTROLLER_NAMES): every controller name the sweep and softgrip tune accept
is in it, in the right reference space, and the controller the sweep builds reports the
table's canonical name (what logs and results show)."""

import pytest

import softgrip
from softgrip.finger.control import CONTROLLER_NAMES, controller_entry
from softgrip.study.grasp_spec import GRASP_CONTROLLERS
from softgrip.study.finger_run import build_controller
from softgrip.study.spec import CONTROLLER_KEYS, TUNABLE


def test_the_table_names_each_controller_once():
    spellings = [s for c in CONTROLLER_NAMES for s in {c["name"], c["alias"]}]
    assert len(spellings) == len(set(spellings))
    assert {c["space"] for c in CONTROLLER_NAMES} == {"joint", "fingertip", "gripper"}


@pytest.mark.parametrize("name", sorted(CONTROLLER_KEYS))
def test_every_sweep_controller_is_a_bending_angle_controller_of_the_table(name):
    entry = controller_entry(name)
    assert entry is not None and entry["space"] == "joint", name
    built = build_controller(name, {}, softgrip.Finger.thesis())
    assert built.name == entry["name"]


@pytest.mark.parametrize("name", sorted(GRASP_CONTROLLERS))
def test_every_grasp_sweep_controller_is_a_gripper_controller_of_the_table(name):
    entry = controller_entry(name)
    assert entry is not None and entry["space"] == "gripper", name


def test_tunable_controllers_are_sweep_controllers():
    assert set(TUNABLE) <= set(CONTROLLER_KEYS)
    for name, gains in TUNABLE.items():
        assert set(gains) <= set(CONTROLLER_KEYS[name]), name
