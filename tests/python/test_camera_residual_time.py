"""The Cartesian adaptive controller's camera_residual_time on chapter 6's virtual rig
(docs/control.md, "The camera's residual time"): held at a point, the true tip's jitter that the
camera's 0.2 mm frame noise adds is mostly taken out, and the tip stays where the camera puts it.

The comparison is a controlled one: the same finger, plant seed and reference with the residual
time 0 and 0.3 s, and with an exact camera (noise 0) as the floor the flex chain leaves. The
camera's part of the jitter is the variance above that floor; a first-order low-pass over
tau = 0.3 s at 60 Hz keeps a / (2 - a) = 2.8 % of the camera's noise in the estimate (measured
on the plant's true tip: 7-8 % of the camera's part on the thesis finger)."""

from __future__ import annotations

import numpy as np
import pytest

from softgrip.experiments import chapter6
from softgrip.experiments import chapter6_load as cn
from softgrip.experiments import chapter6_setting as setting
from softgrip.finger.model import Finger
from softgrip.tip import control as cartesian
from softgrip.tip import step as tip_step

HOLD = 8.0     # [s] at the point
JUDGED = 5.0   # [s] from when the jitter is judged (the adaptation's start is over)


@pytest.fixture(scope="module")
def thesis():
    f = Finger.thesis()
    fit, *_ = chapter6.compliance_study(f)
    return f, fit.compliance, cn.ellipse_path(f)[2]


def held_tip(f, compliance, centre, tau, seed, camera_noise=None):
    """The true tip over [JUDGED, HOLD) s of a hold at centre on the virtual rig [m]."""
    ctrl = cn.controller("adaptive", f, compliance, "virtual", {"camera_residual_time": tau})
    camera = None if camera_noise is None else dict(chapter6.CAMERA, noise=camera_noise)
    ref = cartesian.step(centre, centre, HOLD)
    r = cartesian.simulate(cn.rig(f, "virtual", seed, np.zeros(2), camera=camera), ctrl, ref, HOLD,
                           q0=setting.start_angles(f, ref))
    return r.tip[r.t >= JUDGED]


def jitter_variance(tip) -> float:
    """Mean squared distance from the mean position [m^2]."""
    return float(np.mean(np.sum((tip - tip.mean(axis=0)) ** 2, axis=1)))


@pytest.mark.parametrize("seed", [100, 101])
def test_the_residual_time_takes_most_of_the_cameras_noise_out_of_a_hold(thesis, seed):
    f, compliance, centre = thesis
    raw, smooth, exact = (held_tip(f, compliance, centre, tau, seed, noise)
                          for tau, noise in ((0.0, None), (0.3, None), (0.0, 0.0)))
    camera_part = jitter_variance(raw) - jitter_variance(exact)
    left = jitter_variance(smooth) - jitter_variance(exact)
    assert camera_part > 0.5 * jitter_variance(exact), "the camera's noise should matter here at all"
    assert left <= 0.3 * camera_part, (left, camera_part)
    # the low-pass keeps the camera's position (unit gain at rest): on the point within half the band
    assert np.linalg.norm(smooth.mean(axis=0) - centre) <= 0.5 * tip_step.band()
