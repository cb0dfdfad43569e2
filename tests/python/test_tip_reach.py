"""A reference that leaves the finger's reach, said plainly: the projected path against the
static workspace as an image (ReachRaster: a grid of angles and their holding pressures, not
the inverse-kinematics solver the projection uses), and a run's RMSE against both paths."""

from __future__ import annotations

import numpy as np
import pytest

import softgrip
from softgrip.tip import control as cartesian
from softgrip.finger import control
from softgrip.tip.inverse_kinematics import inverse_kinematics
from softgrip.tip.reach import reachable_reference, tip_rmse
from softgrip.tip.workspace import ReachRaster

P_MAX = 2.0
FINGER = softgrip.Finger.thesis()


@pytest.fixture(scope="module")
def projected():
    return reachable_reference(FINGER, cartesian.thesis_path(), 8.0, P_MAX, rate=20.0)


@pytest.fixture(scope="module")
def raster():
    return ReachRaster(FINGER, P_MAX, pixel=5e-4)


def inside(raster, xy, slack_pixels=1):
    """The pixel of xy, or one within `slack_pixels` of it, is in the static workspace."""
    i, j = raster.index(xy)
    s = slack_pixels
    return bool(raster.mask[max(i - s, 0):i + s + 1, max(j - s, 0):j + s + 1].any())


def test_the_printed_chapter6_path_is_partly_out_of_reach_and_marked_so(projected, raster):
    p = projected
    assert 0.1 < p.projected.mean() < 0.9, p.projected.mean()  # partly, as softgrip workspace --thesis 6 says
    assert p.distance.max() > 0.01  # by up to ~22 mm
    np.testing.assert_array_equal(p.reachable[~p.projected], p.printed[~p.projected])
    far = p.distance > 2e-3
    assert all(not inside(raster, xy) for xy in p.printed[far])  # the raster agrees they are out


def test_every_reachable_point_is_in_the_workspace_and_the_nearest_of_it(projected, raster):
    p = projected
    pixels = raster.xy(np.argwhere(raster.mask))  # centres of every inside pixel [m]
    for xy, target in zip(p.reachable[p.projected], p.printed[p.projected]):
        assert inside(raster, xy), xy
        nearest_pixel = np.min(np.linalg.norm(pixels - target, axis=1))
        # no inside pixel is nearer than the projection by more than a pixel's diagonal
        assert np.linalg.norm(xy - target) <= nearest_pixel + raster.pixel * np.sqrt(2), (xy, target)


def test_a_run_is_scored_against_both_paths(projected):
    rig = control.IdealRig(FINGER, tip_force=[0.0, 0.0], integrator="ros2")
    q0 = softgrip.tip.inverse_kinematics.inverse_kinematics(FINGER, projected.reachable[0], p_max=P_MAX).q
    run = cartesian.simulate(rig, cartesian.CartesianAdaptiveController(FINGER, p_max=P_MAX),
                             projected.reference, 8.0, q0=q0)
    score = tip_rmse(run, projected, transient=2.0)
    print(score)
    assert score["reachable"] < 0.5 * score["printed"], score
    assert 0.1 < score["out_of_reach"] < 0.9


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="duration and rate"):
        reachable_reference(FINGER, cartesian.thesis_path(), 0.0, P_MAX)


# ---- held at rest under a load; the projection's mark in the record ---------------------------

def test_a_held_point_is_where_the_virtual_rig_rests_under_the_load():
    """hold_under_load's angles and pressures, fed to the compliant virtual rig (no valve lag,
    no noise) with the same constant force: it comes to rest with its true tip on the point."""
    from softgrip import _core
    from softgrip.tip.reach import hold_under_load
    f = softgrip.Finger.thesis()
    c, force = (2.0, 3.0), np.array([0.2, -0.05])
    pts = np.array([f.tip(np.array([0.9, 1.1])), f.tip(np.array([1.2, 0.8]))])
    h = hold_under_load(f, pts, force, c, p_max=2.0)
    assert h.holds.all()
    for x, p in zip(pts, h.pressures):
        rig = _core.VirtualRig(f, {"seed": 1, "base_compliance": c[0], "junction_compliance": c[1],
                                   "time_constant": [0.0, 0.0], "flex_noise": 0.0, "pressure_noise": 0.0,
                                   "force": {"enabled": True, "start": 0.0, "force": list(force)}})
        out = rig.run(np.tile(p, (6000, 1)))
        assert np.linalg.norm(out["tip"][-1] - x) < 1e-6


def test_a_point_needing_negative_pressure_under_the_load_is_not_held():
    from softgrip.tip.reach import hold_under_load
    f = softgrip.Finger.thesis()
    x = f.tip(np.array([0.3, 0.3]))  # little bent: a push along +x needs venting below 0
    assert hold_under_load(f, [x], np.zeros(2), (2.0, 3.0), p_max=2.0).holds[0]
    loaded = hold_under_load(f, [x], np.array([0.2, 0.0]), (2.0, 3.0), p_max=2.0)
    assert not loaded.holds[0] and loaded.pressures[0].min() < 0


def test_the_record_marks_the_projected_samples(tmp_path):
    from softgrip.rig import record
    from softgrip.tip.reach import mark_projected, projected_rows, reachable_reference
    f = softgrip.Finger.thesis()
    proj = reachable_reference(f, cartesian.thesis_path(), 2.0, p_max=2.0, rate=25)
    run = cartesian.simulate(control.IdealRig(f), cartesian.CartesianFlController(f), proj.reference, 2.0,
                             q0=np.asarray(inverse_kinematics(f, proj.reachable[0], p_max=2.0).q))
    rec = mark_projected(run.record, proj)
    rows = projected_rows(rec)
    assert np.array_equal(rows, proj.projected_at(rec.t))
    assert rec.settings["reference_projected"]["share"] == pytest.approx(rows.mean())
    assert not projected_rows(run.record).any()
    back = record.read(rec.write(tmp_path / "run.csv"))  # the mark is in the file's header
    assert np.array_equal(projected_rows(back), rows)
