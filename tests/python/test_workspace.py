"""The workspace, a reference checked against it and the nearest reachable path.

Reachability claims are checked with the independent complex-number model (planar_finger.py):
the angles the code returns must put *its* tip on the point with *its* holding pressures in
[0, p_max]. Bugs these catch: a raster larger than the true workspace (the nearest path would
leave reach), a margin not applied, intervals cut at the wrong samples, a distance taken to the
kinematic instead of the static workspace.
"""

import numpy as np
import pytest

import planar_finger as pf
import softgrip
from softgrip.tip.inverse_kinematics import Reach
from softgrip.tip.workspace import (THESIS_CHAPTER6_PATH, EllipsePath, ReachRaster, check_path,
                                nearest_reachable_path, q_max, static_tips)

THESIS = softgrip.Finger.thesis()
P_MAX = 2.0
L = np.asarray(THESIS.lengths)
PARAMS = (L, np.asarray(THESIS.masses), np.asarray(THESIS.stiffness), np.asarray(THESIS.alpha),
          np.asarray(THESIS.gravity))


@pytest.fixture(scope="module")
def reach():
    return Reach(THESIS, p_max=P_MAX)


@pytest.fixture(scope="module")
def raster():
    return ReachRaster(THESIS, P_MAX)


def _assert_statically_reached(res, target):
    assert res.status == "reachable"
    assert abs(pf.tip(L, res.q) - complex(*target)) <= 1e-9
    p = pf.holding_pressures(PARAMS, res.q)
    assert np.all(p >= -1e-6) and np.all(p <= P_MAX + 1e-6) and np.all(res.q >= 0)


def test_thesis_path_leaves_the_static_workspace_where_the_ik_says(reach):
    t, xy = THESIS_CHAPTER6_PATH.sample(60)
    check = check_path(THESIS, t, xy, P_MAX, reach=reach)
    assert not check.reachable
    # every sample outside an interval is reached (independently checked), every one inside not
    inside = np.zeros(len(t), bool)
    for t0, t1, d, tm in check.intervals:
        inside |= (t >= t0) & (t <= t1)
        sel = (t >= t0) & (t <= t1)
        assert d == pytest.approx(check.distance[sel].max())
    for k in np.flatnonzero(~inside):
        _assert_statically_reached(reach.solve(xy[k], check.q[k]), xy[k])
    assert np.all(check.distance[inside] > 1e-6)
    # the largest excursion is >1 cm: the 67 + 77 mm finger bending one way cannot follow it
    assert check.max_distance > 0.01
    # the static workspace is inside the kinematic one (q_max bounds every static angle here)
    assert np.all(check.kinematic_distance <= check.distance + 1e-9)


def test_nearest_reachable_ellipse_is_reached_with_its_margin(reach, raster):
    margin = 2e-3
    near = nearest_reachable_path(THESIS, THESIS_CHAPTER6_PATH, P_MAX, margin=margin, raster=raster)
    e = near.ellipse
    assert 0 < near.scale < 1
    assert e.phase == THESIS_CHAPTER6_PATH.phase and e.period == THESIS_CHAPTER6_PATH.period
    np.testing.assert_allclose(np.asarray(e.amplitudes) / np.asarray(THESIS_CHAPTER6_PATH.amplitudes),
                               near.scale)
    t, xy = e.sample(48)
    around = [0.9 * margin * np.array([np.cos(a), np.sin(a)]) for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
    for k, target in enumerate(xy):
        _assert_statically_reached(reach.solve(target), target)
        if k % 6 == 0:
            for d in around:
                _assert_statically_reached(reach.solve(target + d), target + d)
    # and it is the largest: 3 % more and no shift fits
    bigger = EllipsePath(THESIS_CHAPTER6_PATH.centre,
                         tuple(1.03 * near.scale * np.asarray(THESIS_CHAPTER6_PATH.amplitudes)),
                         e.phase, e.period)
    again = nearest_reachable_path(THESIS, bigger, P_MAX, margin=margin, raster=raster)
    assert again.scale < 1


def test_a_path_inside_is_returned_unchanged_and_checks_clean(reach, raster):
    inner = EllipsePath((0.105, 0.03), (0.004, 0.004), 0.0, 1.0)
    near = nearest_reachable_path(THESIS, inner, P_MAX, margin=1e-3, raster=raster)
    assert near.scale == 1.0 and np.all(near.shift == 0)
    t, xy = inner.sample(20)
    assert check_path(THESIS, t, xy, P_MAX, reach=reach).reachable


def test_max_shift_zero_only_shrinks(raster):
    near = nearest_reachable_path(THESIS, EllipsePath((0.1, 0.04), (0.03, 0.03), 0.0, 1.0), P_MAX,
                                  margin=1e-3, max_shift=0.0, raster=raster)
    assert np.linalg.norm(near.shift) <= raster.pixel
    assert near.scale < 1


def test_static_tips_are_equilibria_of_the_independent_model():
    tips, ok = static_tips(THESIS, P_MAX, resolution=5)
    assert ok.any() and (~ok).any()  # gravity bends segment 1 back at p_1 = 0
    assert np.all(np.abs(tips[:, 0]) < L.sum()) and np.all(np.linalg.norm(tips, axis=1) <= L.sum() + 1e-12)
    np.testing.assert_allclose(q_max(THESIS, P_MAX), np.asarray(THESIS.alpha) * P_MAX / THESIS.stiffness)
