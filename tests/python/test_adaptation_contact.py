"""The composite law's contact guard (AdaptiveSlidingGains::contact_residual, docs/control.md,
"Adaptation in contact").

Against a stiff wall the free-tip prediction cannot explain the wall's torque; learnt, it
becomes stiffness and the controller pushes the wrong way. The guard skips those periods. The
campaign in free motion (test_adaptation_scaling.py) runs with the guard on, as the preset
ships it, and keeps its bars there.
"""
import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger import control, references

P_MAX = 3.0


def stiff_wall_run(controller, finger):
    """Chapter 5's constrained reference against a 2000 N/m wall through the tip at q = 0.85 rad."""
    x = float(finger.tip(np.array([0.85, 0.85]))[0])
    cfg = {"seed": 1, "time_constant": [0.03, 0.05], "p_max": P_MAX,
           "obstacle": {"point": [x, 0.0], "normal": [-1.0, 0.0], "stiffness": 2000.0, "damping": 2.0}}
    res = control.simulate_closed_loop(_core.VirtualRig(finger, cfg), controller,
                                       references.thesis_adaptive_constrained(), 20.0)
    e = res.error[res.t >= 5.0]
    k_hat = res.signals.get("stiffness_hat_1")
    return float(np.sqrt(np.mean(e ** 2))), None if k_hat is None else k_hat[-1] / finger.stiffness[0]


@pytest.mark.parametrize("scale", [0.7, 1.3])
def test_the_guard_keeps_a_wall_from_being_learnt_as_stiffness(scale):
    finger = softgrip.Finger.thesis()
    est = finger.replace(masses=list(scale * np.array(finger.masses)),
                         stiffness=list(scale * np.array(finger.stiffness)),
                         damping=list(scale * np.array(finger.damping)))
    guarded, k_guarded = stiff_wall_run(control.AdaptiveSlidingController(est, p_max=P_MAX), finger)
    bare, k_bare = stiff_wall_run(control.AdaptiveSlidingController(est, p_max=P_MAX, contact_residual=0.0), finger)
    # measured: RMSE 0.134 vs 0.31-0.38 rad, K_1 learnt 1.6x vs 1.9-2.3x the truth
    assert guarded < 0.5 * bare, (guarded, bare)
    assert k_guarded < k_bare
    # not yet PID's (0.083 rad here): the guard is a partial fix, documented as such
    pid, _ = stiff_wall_run(control.PidController(est, p_max=P_MAX), finger)
    assert pid < guarded


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_a_bad_guard_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="contact_residual"):
        control.AdaptiveSlidingController(softgrip.Finger.thesis(), contact_residual=bad)
