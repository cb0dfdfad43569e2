"""Chapter 7 (in-hand manipulation): the claims docs/control.md and the report make, on the
thesis protocol (X_Ed = (20, 0) mm, X_Ld = (10 + 10 sin 3t, 81 - 17 sin 3t) mm, 0.3 N down on
both tips from 1 s, 10 s), scored against the object's truth that the blind controller never
reads. Bounds are Table 6.4's numbers as printed (not loosened)."""

import numpy as np
import pytest

from softgrip import Finger
from softgrip.experiments import chapter7 as c7

FINGER = Finger.thesis()


@pytest.fixture(scope="module")
def thesis_plant():
    return c7.run_protocol(FINGER, "ideal")


def test_thesis_plant_meets_table_6_4(thesis_plant):
    r = thesis_plant
    assert not r.dropped
    lx, ly = r.rmse_locked()
    sx, sy = r.rmse_shaped()
    assert lx <= 0.56e-3 and ly <= 4.7e-3, (lx, ly)
    assert sx <= 3.9e-3 and sy <= 0.66e-3, (sx, sy)


def test_object_pose_is_tracked_on_the_thesis_plant(thesis_plant):
    # the object's own centre follows X_L (the controller only knows the fingers), within
    # 2 mm RMS, and it neither slides far on the tips nor tilts much
    r = thesis_plant
    ex, ey, ea = r.rmse_object()
    assert ex <= 2e-3 and ey <= 2e-3, (ex, ey)
    assert np.degrees(ea) < 5.0
    assert r.slip[-1].max() < 3e-3
    assert np.all(r.in_contact[r.t > 0.05])  # both tips touch it throughout


def test_commands_stay_within_the_pressure_bound(thesis_plant):
    assert thesis_plant.p_cmd.min() >= 0.0 and thesis_plant.p_cmd.max() <= c7.grasp.P_MAX_THESIS


@pytest.mark.parametrize("kind", ["no spring", "slippery"])
def test_too_little_grip_or_friction_drops_the_object(kind):
    if kind == "no spring":
        r = c7.run_protocol(FINGER, "ideal", 2.0, gripping_stiffness=0.0)
    else:
        r = c7.run_protocol(FINGER, "ideal", 2.0, config={"contact": {"friction": 0.1}})
    assert r.dropped, kind
    # the verdict agrees with the object's own fall below the tips
    after = r.t > r.drop_time + 0.05
    assert r.object[after][-1, 1] - r.locked[after][-1, 1] > 0.02
