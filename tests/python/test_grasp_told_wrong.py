"""Told wrong (docs/control.md, "Made, held, placed", "Told the object wrong, adaptation on and
off"): objects whose mass the shaped-locked controller is told 50 % off and whose pad friction
30 % off, the grasp made on the support and held on the chapter-7 path, with the dynamic adaptation on and off
(Gamma_Ed = Gamma_Ld = 0) on the same object and rig seed. Judged by the plant's truth (the
object's ``dropped``), never by a number the controller computes. The cases are the study's
(bench/grasp_told_wrong_study.py) least squeeze: the friction told 30 % high and the mass
50 % low, the narrowest and the widest objects, on both plants, at the made grasp's squeeze
floor of 0.5 N. (With the floor at 0.1 N the study's pairs go both ways: adaptation on drops
objects that off holds, and the reverse, as often; docs/control.md.)"""

import pytest

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control
from softgrip.experiments import chapter7

FINGER = softgrip.Finger.thesis()
TOLD = dict(regulate_squeeze=True, grip_margin=1.5, disturbance_max=0.0, grip_force_min=0.5, p_max=3.0)
OFF = dict(Gamma_Ed=0.0, Gamma_Ld=0.0)
HOLD = 3.0


def made_grasp(plant, side, mass, friction, mass_told, friction_told, adapt, seed=7):
    cfg = {"object": {"side": side, "mass": mass}, "contact": {"friction": friction}, "support": {"enabled": True}}
    rig = grasp.thesis_gripper(FINGER, FINGER, plant=plant, force=None, seed=seed, config=cfg)
    gains = dict(chapter7.RIG_GAINS if plant == "virtual" else chapter7.GAINS, **TOLD,
                 object_mass=mass_told * mass, friction_min=friction_told * friction,
                 grip_force_max=0.8 if plant == "virtual" else 2.0, use_camera_tips=plant == "virtual",
                 sequence=dict(enabled=True, hold_time=HOLD), **({} if adapt else OFF))
    c = grasp_control.ShapedLockedController(FINGER, FINGER, **gains)
    return grasp.simulate(rig, c, grasp.thesis_reference(), HOLD + 5.0)


#: (plant, side [m], mass [kg], pad friction, told mass x, told friction x)
CASES = [("virtual", 0.017, 0.020, 0.5, 0.5, 1.3), ("virtual", 0.024, 0.020, 0.5, 0.5, 1.3),
         ("virtual", 0.017, 0.005, 1.0, 1.5, 0.7), ("ideal", 0.017, 0.020, 0.5, 0.5, 1.3)]


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1] * 1e3:g}mm-{c[2] * 1e3:g}g-mu{c[3]:g}"
                                                      f"-m{c[4]:g}-f{c[5]:g}")
def test_adaptation_on_holds_the_object_told_wrong_and_never_drops_where_off_holds(case):
    on = made_grasp(*case, adapt=True)
    off = made_grasp(*case, adapt=False)
    assert not (on.dropped and not off.dropped), (on.drop_time, "held with adaptation off")
    assert not on.dropped, on.drop_time
    # the switch is real: the same object and seeds, the grasp moved otherwise with it off
    assert abs(on.object[:, :2] - off.object[:, :2]).max() > 1e-5
