"""A controller written in Python runs in the closed-loop simulator behind the C++ controller
interface (softgrip.finger.control.PythonController) and gives what the same law written in C++
gives: a P law (the C++ PID with ki = kd = 0) against the exact-model rig and against the
noisy virtual rig, command for command."""
from __future__ import annotations

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger import control, references

KP, P_MAX = 0.03, 2.0


class PLaw:
    """tau = kp (qd - q), p = tau / alpha clipped to [0, p_max]: PidController with ki = kd = 0."""

    def __init__(self, alpha):
        self.alpha = np.asarray(alpha, dtype=float)
        self.steps = 0

    def reset(self, t, q, p):
        self.steps = 0

    def step(self, dt, t, q, p, qd, dqd, ddqd):
        self.steps += 1
        return np.clip(KP * (qd - q) / self.alpha, 0.0, P_MAX)


@pytest.mark.parametrize("rig_kind", ["ideal", "virtual"])
def test_python_law_matches_the_same_law_in_cpp_command_for_command(rig_kind):
    finger = softgrip.Finger.thesis()

    def rig():
        return control.IdealRig(finger) if rig_kind == "ideal" else _core.VirtualRig(finger, {"seed": 3})

    law = PLaw(finger.alpha)
    py_res = control.simulate_closed_loop(rig(), control.PythonController(law, name="p-law"),
                                          references.thesis_pid(), 3.0, q0=[0.2, 0.1])
    cpp_res = control.simulate_closed_loop(rig(), control.PidController(finger, kp=KP, ki=0.0, kd=0.0, p_max=P_MAX),
                                           references.thesis_pid(), 3.0, q0=[0.2, 0.1])
    assert law.steps == 3000
    np.testing.assert_array_equal(py_res.p_cmd, cpp_res.p_cmd)
    np.testing.assert_array_equal(py_res.q, cpp_res.q)
    assert np.ptp(py_res.p_cmd[:, 0]) > 0.1  # not a trivial run


def test_inputs_are_checked_before_python_is_called():
    law = PLaw([0.076, 0.062])
    c = control.PythonController(law)
    c.reset([0.0, 0.0])
    u = c.step(1e-3, [np.nan, 0.1], [0.8, 0.8])
    assert np.array_equal(u, [0.0, 0.0]) and c.fault == "non-finite measurement"
    assert law.steps == 0
    assert np.all(c.step(1e-3, [0.1, 0.1], [0.8, 0.8]) > 0) and law.steps == 1


def test_a_python_error_ends_the_simulation_with_that_error():
    class Broken(PLaw):
        def step(self, *args):
            if self.steps == 10:
                raise RuntimeError("the law failed at step 10")
            return super().step(*args)

    finger = softgrip.Finger.thesis()
    with pytest.raises(RuntimeError, match="the law failed at step 10"):
        control.simulate_closed_loop(control.IdealRig(finger), control.PythonController(Broken(finger.alpha)),
                                     references.thesis_pid(), 1.0)


def test_a_wrong_result_or_object_is_refused_with_a_reason():
    class WrongShape(PLaw):
        def step(self, *args):
            return [1.0, 2.0, 3.0]

    finger = softgrip.Finger.thesis()
    with pytest.raises(ValueError, match="wrong.step\\(\\) result"):
        control.simulate_closed_loop(control.IdealRig(finger), control.PythonController(WrongShape(finger.alpha), name="wrong"),
                                     references.thesis_pid(), 0.1)
    with pytest.raises(TypeError, match="needs a reset\\(\\) method"):
        control.PythonController(object())
