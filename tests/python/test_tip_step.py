"""The 5 mm step of issue 24 (softgrip.tip.step): its judge against responses whose entry,
settling and overshoot are known in closed form, and the step itself on the ideal plant of
chapter 6's setting (docs/control.md, "The 5 mm step")."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from softgrip.tip import step as tip_step

DT = 1e-3
X0 = np.array([0.09, 0.07])


def trajectory(profile, d, t_step=1.0, after=3.0):
    """t and the tip X0 + d * profile(t - t_step) (0 before the step) [m]."""
    t = np.arange(0.0, t_step + after, DT)
    u = np.where(t >= t_step, profile(np.maximum(t - t_step, 0.0)), 0.0)
    return t, X0 + u[:, None] * d[None, :]


def test_the_band_is_the_larger_of_two_percent_and_a_fifth_of_a_millimetre():
    assert tip_step.band(0.005) == 2e-4 and tip_step.band(0.02) == pytest.approx(4e-4)


@settings(max_examples=40, deadline=None)
@given(tau=st.floats(0.05, 0.8), angle=st.floats(0.0, 2 * np.pi))
def test_a_first_order_approach_enters_and_stays_at_tau_ln_25(tau, angle):
    # 5 mm (1 - exp(-t / tau)) is within 0.2 mm of 5 mm from tau ln(5 / 0.2) on, never beyond it
    d = np.array([np.cos(angle), np.sin(angle)])
    t, tip = trajectory(lambda s: 0.005 * (1 - np.exp(-s / tau)), d)
    m = tip_step.judge(t, tip, X0, X0 + 0.005 * d, 1.0)
    expected = tau * np.log(25.0)
    assert abs(m.entry - expected) <= DT + 1e-9 and m.settle == m.entry
    assert m.overshoot == 0.0 and m.rest_worst == 0.0
    assert np.allclose(m.direction, d)


def test_an_overshoot_that_comes_back_is_measured_and_the_settling_waits_for_it():
    # up to 5.4 mm at 0.3 s (8 % over), back to 5 mm at 0.5 s: inside the band first at
    # 0.2 mm short (0.24 s), out past 5.2 mm (0.265 s), back inside from 5.2 mm (0.45 s)
    prof = lambda s: np.interp(s, [0.0, 0.3, 0.5, 3.0], [0.0, 0.0054, 0.005, 0.005])  # noqa: E731
    d = np.array([0.0, 1.0])
    t, tip = trajectory(prof, d)
    m = tip_step.judge(t, tip, X0, X0 + 0.005 * d, 1.0)
    assert m.overshoot == pytest.approx(0.08, abs=1e-9)
    assert m.entry == pytest.approx(0.3 * 0.0048 / 0.0054, abs=DT)
    assert m.settle == pytest.approx(0.3 + 0.2 * 0.2 / 0.4, abs=DT)
    assert m.final_offset == pytest.approx(0.0, abs=1e-12)


def test_a_tip_that_never_arrives_is_never_settled_and_wander_at_rest_is_seen():
    d = np.array([1.0, 0.0])
    t, tip = trajectory(lambda s: 0.004 + 0 * s, d)
    tip[(t > 0.5) & (t < 0.6)] += np.array([0.0, 3e-4])  # a wander before the step
    m = tip_step.judge(t, tip, X0, X0 + 0.005 * d, 1.0)
    assert m.entry == np.inf and m.settle == np.inf
    assert m.final_offset == pytest.approx(0.001) and m.rest_worst == pytest.approx(3e-4)


@pytest.fixture(scope="module")
def thesis_setting():
    from softgrip.experiments import chapter6_load as cn
    from softgrip.experiments import chapter6
    from softgrip.finger.model import Finger

    f = Finger.thesis()
    fit, *_ = chapter6.compliance_study(f)
    return cn, f, cn.ellipse_path(f)[2], fit.compliance


def test_the_5mm_step_meets_the_issue_on_the_ideal_plant_with_the_torque_bias(thesis_setting):
    # docs/control.md "The 5 mm step": the default creeps in the weak direction (1.44 s on this
    # finger); the joint torque bias with lambda 7 takes it within 0.2 mm in 0.75 s, no overshoot
    cn, f, centre, compliance = thesis_setting
    slow = cn.step_response(f, centre, "ideal", 100, compliance)
    fast = cn.step_response(f, centre, "ideal", 100, compliance, {"torque_gain": [0.05], "lambda": 7.0})
    assert slow.settle > 1.2, slow
    assert fast.entry <= fast.settle <= 1.0 and fast.overshoot <= 0.10, fast
    assert fast.final_worst < 0.05 * tip_step.band(), fast
