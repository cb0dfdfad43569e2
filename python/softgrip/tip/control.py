"""Fingertip (task-space) control, thesis chapter 6: references, controllers, closed loop.

The controllers are the C++ objects softgrip-rig runs: :class:`CartesianAdaptiveController`
(the adaptive Jacobian law of eqs. 5-15 to 5-17: effective segment lengths, dynamic
parameters and pressure-to-torque gains adapted) and :class:`CartesianFlController` (task-space
feedback linearisation with the nominal model, the thesis's baseline). They follow a
:class:`TipReference` (x_d(t) in the finger base frame [m]); a bending-angle controller
follows a bending-angle reference, and :func:`softgrip.finger.control.simulate_closed_loop` refuses
to mix the two with a TypeError that says which is which.

Examples
--------
>>> import softgrip
>>> from softgrip.tip import control as cartesian
>>> finger = softgrip.Finger.thesis()
>>> rig = softgrip.VirtualRig(finger, {"camera": {"enabled": True}})
>>> ref = cartesian.ellipse(centre=(0.085, 0.095), amplitude=(0.005, 0.005))
>>> run = cartesian.simulate(rig, cartesian.CartesianAdaptiveController(finger), ref, 2.0,
...                          q0=(0.9, 1.1))
>>> run.xd.shape
(2000, 2)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from .. import _core
from ..rig.record import Record
from ..rig.views import RecordViews, run_fields

TipReference = _core.TipReference
TipController = _core.TipController

__all__ = ["TipReference", "TipController", "CartesianAdaptiveController", "CartesianFlController",
           "ellipse", "step", "thesis_path", "spline", "TipRunResult", "simulate"]


def ellipse(centre: Sequence[float], amplitude: Sequence[float], omega: Sequence[float] = (1.0, 1.0),
            phase: Sequence[float] = (0.0, np.pi / 2)) -> TipReference:
    """x_d = centre + amplitude sin(omega t + phase), per axis [m, m, rad/s, rad]."""
    return _core.tip_ellipse_reference(np.asarray(centre, float), np.asarray(amplitude, float),
                                       np.asarray(omega, float), np.asarray(phase, float))


def thesis_path() -> TipReference:
    """The chapter-6 path as printed: x_d = 62 + 33 sin t mm, y_d = 113 + 26.5 sin(t + 1.57) mm.
    It leaves the reach of the 67 + 77 mm thesis finger (``softgrip workspace --thesis 6``)."""
    return _core.thesis_tip_reference()


def step(x0: Sequence[float], x1: Sequence[float], t0: float, duration: float = 1e-3) -> TipReference:
    """x_d from x0 to x1 [m] over [t0, t0 + duration] [s] (quintic, minimum jerk): a step when
    ``duration`` is one control period."""
    return _core.tip_step_reference(np.asarray(x0, float), np.asarray(x1, float), float(t0), float(duration))


def spline(t: Sequence[float], x: np.ndarray) -> TipReference:
    """Natural cubic spline through tip samples t (m,) [s], x (m, 2) [m]."""
    return _core.tip_spline_reference(np.asarray(t, float), np.asarray(x, float))


def CartesianAdaptiveController(estimate, preset: str = "default", **gains) -> TipController:
    """The adaptive Jacobian controller started from ``estimate`` (a Finger: its lengths are the
    initial L_hat, its masses/K/D theta_hat(0), its alpha alpha_hat(0)).

    preset: "default" (gains scaled to the finger, docs/control.md) or "thesis" (Table 5.1 as
    printed). Keyword gains override the preset: Kp [N/m], Kv [N s/m], lambda [1/s], Ld, Lk,
    La, singularity_damping [m], length_/alpha_ min/max factors, theta_max_factor,
    tip_dead_zone [m], velocity_cutoff_hz, p_max [bar], rate_limit [bar/s], and the external
    tip-force estimate: force_gain [N/m] (0: none, as eq. 5-15), force_limit [N],
    force_leakage [1/s]. The estimate is the signals ``fx_hat``, ``fy_hat``. The joint torque
    bias (default off; docs/control.md "The 5 mm step"): torque_gain [N m/rad] (d_hat' =
    -torque_gain s, tau += d_hat), torque_limit [N m]; signals ``torque_hat_<i>``. The valve
    lead (default off): valve_lag [s] (number or (n,); the valves' first-order lag T_v, 0:
    none), pressure_loop_time T_d [s]: the wanted pressure goes to the valve through
    (1 + T_v s) / (1 + T_d s)^2.

    The load observer (default on, off in "thesis"; docs/control.md "Load rejection"):
    load_observer (bool), compliance (base, junction) [rad/(N m)] as ``softgrip
    identify-compliance`` gives it, camera_noise [m], length_prior (relative), length_walk
    [m/sqrt(s)], force_prior [N], force_walk [N/sqrt(s)], force_jump [N], jump_gate (NIS).
    Its force is the signals ``fx_obs``, ``fy_obs``; ``load_jumps`` counts the camera samples
    it took as a load coming on or off.
    """
    return _core.CartesianAdaptiveController(estimate, dict(gains, preset=preset))


def CartesianFlController(nominal, **gains) -> TipController:
    """Task-space feedback linearisation with the nominal model and lengths: lambda [1/s] (the
    tip error's decay rate), singularity_damping [m], velocity_cutoff_hz, p_max [bar],
    rate_limit [bar/s]."""
    return _core.CartesianFlController(nominal, dict(gains))


@dataclass
class TipRunResult(RecordViews):
    """Every signal of a fingertip closed-loop run; row k is sample k at ``t[k]``.

    tip: the true (deflected) tip [m]; xd, dxd, ddxd: the reference; camera: the tip samples the
    controller had (tip_t capture time, tip, valid), when the rig has a camera.
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    q_meas: np.ndarray
    p_cmd: np.ndarray
    p_chamber: np.ndarray
    tip: np.ndarray
    f_tip: np.ndarray
    xd: np.ndarray
    dxd: np.ndarray
    ddxd: np.ndarray
    fault: np.ndarray
    camera: dict = field(default_factory=dict)
    signals: dict = field(default_factory=dict)
    lyapunov: Optional[np.ndarray] = None
    controller: str = ""
    record: Optional[Record] = None

    @classmethod
    def from_record(cls, rec: Record) -> "TipRunResult":
        """The result of a fingertip run from its record."""
        c = rec.columns
        camera = {nm: c[nm] for nm in ("tip_t", "tip_x", "tip_y", "tip_valid", "tip_seq") if nm in c}
        return cls(**run_fields(rec), dq=rec.flat("dq_true"), tip=rec.per_finger_xy("x_tip", "y_tip"),
                   f_tip=rec.per_finger_xy("fx", "fy"), xd=rec.stack("xd_x", "xd_y"),
                   dxd=rec.stack("dxd_x", "dxd_y"), ddxd=rec.stack("ddxd_x", "ddxd_y"), camera=camera,
                   lyapunov=c.get("lyapunov"))

    @property
    def error(self) -> np.ndarray:
        """True tip error tip - x_d (k, 2) [m]."""
        return self.tip - self.xd

    def rmse(self, transient: float = 0.0) -> np.ndarray:
        """RMSE per axis (x, y) of the true tip [m], samples with t >= transient [s]."""
        keep = self.t >= transient
        return np.sqrt(np.mean(self.error[keep] ** 2, axis=0))


def simulate(rig, controller: TipController, reference: TipReference, duration: float, *,
             q0: Optional[Sequence[float]] = None, log_lyapunov: bool = False) -> TipRunResult:
    """Run a fingertip controller on ``rig`` (a VirtualRig with its camera on, or an IdealRig)."""
    if not isinstance(controller, TipController):
        raise TypeError(f"{type(controller).__name__} is a bending-angle controller: run it with "
                        "softgrip.finger.control.simulate_closed_loop on a bending-angle reference")
    if not isinstance(reference, TipReference):
        raise TypeError(f"{controller.name} is a fingertip controller: it follows a "
                        f"softgrip.tip.control.TipReference (tip positions [m]), not a "
                        f"{type(reference).__name__} (bending angles)")
    d = _core.simulate_tip_closed_loop(rig, controller, reference, float(duration),
                                       None if q0 is None else np.asarray(q0, dtype=float),
                                       bool(log_lyapunov))
    return TipRunResult.from_record(Record.from_run(d, source=f"cartesian.simulate({d['controller']})"))
