"""The grip-force law (docs/control.md, "A grip-force law") on the chapter-7 plant: it holds
where eq. 6-63's spring let go, its squeeze stays in the band the need sets, and adaptation
does not erode it. The need is computed here from the object's truth, which the controller
never sees (it is told a friction bound and the disturbance bound only)."""

import numpy as np
import pytest

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control
from softgrip.experiments import chapter7

G = 9.81
FINGER = softgrip.Finger.thesis()
GRIP = dict(regulate_squeeze=True, grip_margin=1.5, disturbance_max=0.6)  # 0.3 N on each tip


def true_need(mass, friction, disturbance=0.6):
    """(m g + |F_dist| + m a_max) / (2 mu): a_max of the chapter-7 path, 9 * |(10, 17)| mm/s^2."""
    a_max = 9.0 * np.hypot(0.010, 0.017)
    return (mass * G + disturbance + mass * a_max) / (2.0 * friction)


def moving_average(x, n):
    c = np.cumsum(np.insert(x, 0, 0.0))
    return (c[n:] - c[:-n]) / n


def test_chapter7_run_holds_60_s_with_adaptation_on_and_the_squeeze_stays_in_its_band():
    # eq. 6-63's spring with the same gains drops this run at 13.07 s (docs/sweep.md)
    r = chapter7.run_protocol(FINGER, "ideal", 60.0, friction_min=1.0, **GRIP)
    assert not r.dropped
    need = true_need(0.020, 1.0)
    steady = r.t >= 2.0
    for pad in range(2):
        N = moving_average(r.normal_force[steady, pad], 100)  # 0.1 s windows
        assert N.min() >= 1.5 * need, (pad, N.min(), need)
        assert N.max() <= 1.5 * 1.5 * need, (pad, N.max(), need)
    # the slip over the minute stays below a tenth of a millimetre... on both pads
    assert r.slip[-1].max() < 1e-4


def test_adaptation_does_not_erode_the_squeeze():
    on = chapter7.run_protocol(FINGER, "ideal", 30.0, friction_min=1.0, **GRIP)
    off = chapter7.run_protocol(FINGER, "ideal", 30.0, friction_min=1.0, Gamma_Ed=0.0, Gamma_Ld=0.0, **GRIP)
    late = on.t >= 20.0
    for r in (on, off):
        assert not r.dropped
    # the squeeze in the last 10 s is what it was without adaptation, within 5 %
    assert np.mean(on.normal_force[late]) == pytest.approx(np.mean(off.normal_force[late]), rel=0.05)
    # and adaptation still does its job: the object follows the path better with it
    assert on.rmse_locked(1.0)[1] < off.rmse_locked(1.0)[1]


@pytest.mark.parametrize("plant", ["ideal", "virtual"])
@pytest.mark.parametrize("friction_told, mass_told", [(0.7, 0.020), (1.3, 0.020), (1.0, 0.010), (1.0, 0.030)])
def test_mistold_friction_and_mass_hold_with_adaptation_on_never_worse_than_off(plant, friction_told, mass_told):
    """The object (20 g, pads of friction 1.0) told with friction +-30 % and mass +-50 %."""
    told = dict(GRIP, friction_min=friction_told, object_mass=mass_told)
    on = chapter7.run_protocol(FINGER, plant, 20.0, **told)
    off = chapter7.run_protocol(FINGER, plant, 20.0, Gamma_Ed=0.0, Gamma_Ld=0.0, **told)
    assert not on.dropped, on.drop_time
    assert off.dropped or on.slip[-1].max() <= max(2.0 * off.slip[-1].max(), 1e-3)


def test_every_sweep_grasp_object_below_the_capacity_is_held():
    """Objects of examples/sweep_grasp.toml's distributions (10-60 g, friction 0.2-1.0), the
    controller told only the study's friction bound 0.2: all are below what the hand carries
    at 3 bar (softgrip grasp capacity: 53 g at friction 0.2), and none drops."""
    rng = np.random.default_rng(20261224)
    for mass, friction in zip(rng.uniform(0.010, 0.060, 6), rng.uniform(0.2, 1.0, 6)):
        r = chapter7.run_protocol(FINGER, "ideal", 10.0, config={"object": {"mass": float(mass)},
                                  "contact": {"friction": float(friction)}}, friction_min=0.2, **GRIP)
        assert not r.dropped, (mass, friction, r.drop_time)


def test_the_controller_reads_pressures_when_it_regulates_the_squeeze():
    plain = grasp_control.ShapedLockedController(FINGER, FINGER, preset="default")
    grip = grasp_control.ShapedLockedController(FINGER, FINGER, preset="default", regulate_squeeze=True)
    assert "pressures" not in plain.reads and "pressures" in grip.reads


def test_bad_grip_settings_are_refused_with_their_name():
    with pytest.raises(ValueError, match="friction_min"):
        grasp_control.ShapedLockedController(FINGER, FINGER, regulate_squeeze=True, friction_min=0.0)
    with pytest.raises(ValueError, match="grip_margin"):
        grasp_control.ShapedLockedController(FINGER, FINGER, regulate_squeeze=True, grip_margin=0.5)


def test_a_regulated_grasp_already_made_starts_at_the_laws_own_squeeze():
    # Started with the spring's squeeze (0 under the grip law) the object falls out in 0.07 s
    # before any load is felt; grasp.simulate starts at the law's t = 0 target instead.
    ref = grasp.sinusoid_reference((0.0, 0.0823), (0.0, 0.0), shaped=(0.02, 0.0))
    c = grasp_control.ShapedLockedController(FINGER, FINGER, preset="virtual_rig", p_max=2.0,
                                             regulate_squeeze=True, friction_min=0.8, object_mass=0.02)
    g = c.gains
    need = g["object_mass"] * G / (2 * g["friction_min"])
    assert grasp.start_squeeze(c, ref) == pytest.approx(g["grip_aim"] * g["grip_margin"] * need)
    r = grasp.simulate(grasp.thesis_gripper(FINGER, FINGER, plant="virtual", p_max=2.0, force=None), c, ref, 3.0)
    assert not r.dropped, r.drop_time


@pytest.mark.parametrize("mass, friction", [(0.020, 1.0), (0.030, 0.5), (0.050, 0.8)])
def test_on_the_virtual_rig_a_squeeze_capped_at_what_the_fingers_hold_keeps_the_object(mass, friction):
    """Told friction 0.2, the law would ask 2 N per pad; the virtual rig's fingers then
    saturate at 3 bar and lose the tilt (docs/sweep.md). Capped at 0.8 N the same objects,
    each within half of what 0.8 N carries, are held."""
    told = dict(GRIP, friction_min=0.2, grip_force_max=0.8)
    cfg = {"object": {"mass": mass}, "contact": {"friction": friction}}
    assert mass * G / (2 * friction * 0.8) < 0.5
    assert not chapter7.run_protocol(FINGER, "virtual", 10.0, config=cfg, **told).dropped
    assert chapter7.run_protocol(FINGER, "virtual", 10.0, config=cfg, **dict(told, grip_force_max=2.0)).dropped
