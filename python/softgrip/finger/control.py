"""Bending-angle controllers (thesis chapter 5) and the closed-loop simulator.

The controllers are the C++ objects the rig loop runs (``step`` allocates nothing, runs in
well under a microsecond); this module adds construction from a :class:`~softgrip.Finger`,
and :func:`simulate_closed_loop`, which runs a controller at the rig's sample rate against
the virtual rig (or the ideal, exact-model rig) in one C++ call and returns every signal.

Examples
--------
>>> import numpy as np, softgrip
>>> from softgrip.finger import control, references
>>> finger = softgrip.Finger.thesis()
>>> pid = control.PidController(finger)
>>> result = control.simulate_closed_loop(control.IdealRig(finger), pid,
...                                       references.thesis_pid(), duration=2.0)
>>> result.q.shape, bool(np.all(result.p_cmd >= 0))
((2000, 2), True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from .. import _core
from ..rig.record import Record
from ..rig.views import RecordViews, run_fields
from ..rig.log import RigLog

Controller = _core.Controller
IdealRig = _core.IdealRig
#: One bending-angle controller per finger of a hand, run as one (softgrip.hands.hand).
FingerwiseController = _core.FingerwiseController

__all__ = [
    "Controller", "PidController", "AdaptiveSlidingController", "PythonController", "IdealRig",
    "FingerwiseController",
    "ClosedLoopResult", "simulate_closed_loop", "rmse", "PID_GAINS", "ADAPTIVE_GAINS",
    "ADAPTIVE_PRESETS", "theta_std_from_parameters", "CONTROLLER_NAMES", "controller_entry",
]

_DEFAULTS = _core.default_gains()  # defined once, in the C++ gain structs

#: The control layer's one table of controller names (control/controller_factory.hpp):
#: canonical name (a controller's ``.name``), softgrip-rig's alias, reference space.
CONTROLLER_NAMES: tuple[dict, ...] = tuple(_core.controller_names())


def controller_entry(name: str) -> Optional[dict]:
    """The name table's entry whose canonical name or alias is ``name``, or None."""
    return next((c for c in CONTROLLER_NAMES if name in (c["name"], c["alias"])), None)

#: Thesis Table 4.2. kd is per segment: kd1 (upper) and kd2 (lower), see docs/control.md.
PID_GAINS = _DEFAULTS["pid"]
#: Thesis Table 4.1 (Kv, Kp, Ld, Lambda) plus the force-adaptation gain P^-1 the thesis omits:
#: the "thesis" preset of :func:`AdaptiveSlidingController`.
ADAPTIVE_GAINS = _DEFAULTS["adaptive_thesis"]


def PidController(finger, **gains) -> Controller:
    """Per-segment PID on the bending angle, torque -> pressure through alpha_hat.

    Parameters
    ----------
    finger : Finger or array_like (n,)
        The controller's model (only alpha [N m/bar] is used) or alpha_hat itself.
    kp, ki, kd : float or array_like (n,)
        Gains on torque: [N m/rad], [N m/(rad s)], [N m s/rad]. Defaults: Table 4.2.
    velocity_cutoff_hz : float
        Corner of the filter whose derivative of q the D term uses [Hz].
    p_max : float
        Upper pressure limit [bar]; commands are clipped to [0, p_max], the integrator holds
        while clipped.
    rate_limit : float
        Slope limit of the command [bar/s] (the rig supervisor's); the integrator also holds
        while it binds. Default: none.

    The keys are the PidGains table's (``softgrip.settings.controller_settings()["pid"]``,
    declared once in C++); an unknown key is a KeyError naming the known ones.
    """
    alpha = np.asarray(getattr(finger, "alpha", finger), dtype=float)
    return _core.PidController(alpha, dict(gains))


def PythonController(impl, n: int = 2, name: str = "python") -> Controller:
    """A controller written in Python, run by :func:`simulate_closed_loop` like the C++ ones.

    For prototyping a control law before writing it in C++: each step calls into Python
    (about 100x slower than a C++ step), and ``softgrip-rig`` runs C++ controllers only.

    ``impl`` needs two methods, called with numpy arrays (SI units, bar):
    ``reset(t, q, p)`` at the start of a run, and ``step(dt, t, q, p, qd, dqd, ddqd)``, which
    returns the n chamber pressures [bar]. As for every controller, a non-finite input or dt
    is a fault with zero pressure and ``impl.step`` is not called; an exception in ``impl``
    ends the simulation with that exception; a result of the wrong shape is a ValueError.

    Examples
    --------
    >>> import numpy as np, softgrip
    >>> from softgrip.finger import control, references
    >>> class P:
    ...     def reset(self, t, q, p): pass
    ...     def step(self, dt, t, q, p, qd, dqd, ddqd):
    ...         return np.clip(0.03 * (qd - q) / np.array([0.076, 0.062]), 0.0, 2.0)
    >>> res = control.simulate_closed_loop(control.IdealRig(softgrip.Finger.thesis()),
    ...                                    control.PythonController(P()), references.thesis_pid(), 1.0)
    >>> res.p_cmd.shape
    (1000, 2)
    """
    return _core.PythonController(impl, int(n), str(name))


#: Names of the adaptive-sliding gain presets (docs/control.md).
ADAPTIVE_PRESETS = ("normalised", "thesis")


def theta_std_from_parameters(params: dict, n: int) -> np.ndarray:
    """Standard errors in the order of theta_hat (masses, K, D), NaN where unknown, from a
    parameter file's dict (``softgrip identify --out``: ``std_errors.stiffness`` and
    ``std_errors.damping``; the masses are measured, so they have none)."""
    out = np.full(3 * n, np.nan)
    se = params.get("std_errors") or {}
    for j, key in ((1, "stiffness"), (2, "damping")):
        if key in se and se[key] is not None:
            v = np.asarray(se[key], dtype=float)
            if v.shape != (n,):
                raise ValueError(f"std_errors.{key}: expected {n} values, got shape {v.shape}")
            out[j * n:(j + 1) * n] = v
    return out


def AdaptiveSlidingController(estimate, preset: str = "normalised", theta_std=None,
                              **gains) -> Controller:
    """Adaptive-sliding controller with external-force estimation (eqs. 4-2 to 4-9).

    Parameters
    ----------
    estimate : Finger
        The controller's model: lengths, gravity and alpha are taken as known, its masses,
        stiffness and damping are the initial estimate theta_hat(0).
    preset : {"normalised", "thesis"}
        "normalised" (default): per-parameter gains Ld_j = gamma u_j^2 from the uncertainty
        u_j of each estimate (30 % of it, or 3 standard errors from ``theta_std``, at least
        10 %) as the prior of a composite law that also learns from the applied torque
        alpha p (measured chamber pressure), a dead zone on s, and the valve lag led out of
        the command with T_v estimated online from 50 ms (docs/control.md, "Composite
        adaptation and the valve-lag lead"). Assumes a free tip: in contact use "thesis" or
        ``composite_weight=0``.
        "thesis": Table 4.1 (one scalar Ld = 0.001, no robust modification), what
        chapter 5 of ``softgrip reproduce`` runs.
    theta_std : array_like (3n,), optional
        Standard errors of the initial estimate (masses, K, D; NaN = unknown), e.g.
        :func:`theta_std_from_parameters` of an identification result. Sets the
        normalised gains; ignored by "thesis".
    **gains
        Kv [N m s/rad], Kp [N m/rad], Lambda [1/s] (number or (n,)), Ld (number or (3n,)),
        force_gain P^-1 [N/m] (number or (2,)), adapt_parameters, estimate_force (bool),
        force_limit [N], theta_min, theta_max (3n,), theta_max_factor, velocity_cutoff_hz
        [Hz], p_max [bar], rate_limit [bar/s] (slope limit of the command, default none: set
        it to the rig supervisor's so that adaptation holds while it binds). Defaults:
        the preset's; ``s_dead_zone`` [rad/s] (number or (n,)) and ``leakage`` [1/s]
        override its robust modification. Composite law: ``composite_weight`` R
        [rad/(N m s)] (0: off), ``forgetting`` [1/s], ``prediction_cutoff_hz`` [Hz],
        ``sensor_lag`` [s] (the flex chain's lag, matched on the pressure). Valve-lag lead:
        ``valve_lag`` [s] (number or (n,); 0: off; the start value when estimated),
        ``estimate_valve_lag`` (bool), ``pressure_loop_time`` T_d [s], ``valve_slew_limit``
        [bar/s].
    """
    if preset not in ADAPTIVE_PRESETS:
        raise ValueError(f"preset {preset!r}: unknown; expected one of {ADAPTIVE_PRESETS}")
    gains = dict(gains, preset=preset)
    if theta_std is not None:
        gains["theta_std"] = np.asarray(theta_std, dtype=float)
    return _core.AdaptiveSlidingController(estimate, gains)


def rmse(error: np.ndarray, t: np.ndarray, transient: float) -> np.ndarray:
    """Root-mean-square of ``error`` (k, n) over the samples with t >= transient [s]."""
    keep = np.asarray(t) >= transient
    if not np.any(keep):
        raise ValueError(f"transient = {transient} s leaves no samples (run ends at {t[-1]} s)")
    e = np.asarray(error)[keep]
    return np.sqrt(np.mean(e ** 2, axis=0))


@dataclass
class ClosedLoopResult(RecordViews):
    """Every signal of a closed-loop run; row k is sample k at ``t[k]``.

    Attributes
    ----------
    t : (k,) [s]
    q, dq : (k, n) true bending angles [rad] and rates [rad/s]
    q_meas, p_meas : (k, n) what the controller saw (flex angle [rad], pressure [bar])
    p_cmd, p_chamber : (k, n) commanded and true chamber pressure [bar]
    qd, dqd, ddqd : (k, n) the reference
    tip, f_tip : (k, 2) true fingertip [m] and external tip force [N], base frame
    fault : (k,) int, 0 = ok (see ``softgrip._core.Controller.fault``)
    signals : dict name -> (k,) the controller's internal signals
    lyapunov : (k,) the true Lyapunov function (4-11), or None
    controller : str
    record : the run's :class:`softgrip.rig.record.Record` (the columns softgrip-rig writes, with
        the simulator's truth); every attribute above is a view of it
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    q_meas: np.ndarray
    p_meas: np.ndarray
    p_cmd: np.ndarray
    p_chamber: np.ndarray
    qd: np.ndarray
    dqd: np.ndarray
    ddqd: np.ndarray
    tip: np.ndarray
    f_tip: np.ndarray
    fault: np.ndarray
    signals: dict = field(default_factory=dict)
    lyapunov: Optional[np.ndarray] = None
    controller: str = ""
    record: Optional[Record] = None

    @classmethod
    def from_record(cls, rec: Record) -> "ClosedLoopResult":
        """The result of a joint-space run from its record (one finger, or a hand: tip and
        f_tip are then (k, 2K), x1, y1, x2, y2, ...)."""
        return cls(**run_fields(rec), dq=rec.flat("dq_true"), p_meas=rec.flat("p"),
                   qd=rec.flat("qd"), dqd=rec.flat("dqd"), ddqd=rec.flat("ddqd"),
                   tip=rec.per_finger_xy("x_tip", "y_tip"), f_tip=rec.per_finger_xy("fx", "fy"),
                   lyapunov=rec.columns.get("lyapunov"))

    @property
    def error(self) -> np.ndarray:
        """True tracking error q - q_d (k, n) [rad]."""
        return self.q - self.qd

    def rmse(self, transient: float = 5.0) -> np.ndarray:
        """RMSE of the true bending angle per segment [rad], samples with t >= transient [s]."""
        return rmse(self.error, self.t, transient)

    def to_riglog(self) -> RigLog:
        """The run as a rig log over its record (docs/conventions.md section 5): the columns
        softgrip-rig writes for the same controller, with the simulator's truth (``q_true_i``,
        ``x_tip``, ``fx``, ...); ``write_csv`` writes the record."""
        return RigLog.from_record(self.record)


def simulate_closed_loop(rig, controller: Controller, reference, duration: float, *,
                         q0: Optional[Sequence[float]] = None,
                         log_lyapunov: bool = False) -> ClosedLoopResult:
    """Run ``controller`` on ``rig`` for ``duration`` [s] from rest at ``q0`` [rad] (default 0).

    Parameters
    ----------
    rig : softgrip.VirtualRig, IdealRig or softgrip.hands.hand.HandRig
        The plant; its sample rate is the controller's rate. It is reset to q0. A hand of K
        fingers of n segments runs a :class:`FingerwiseController` on a reference of K n
        segments (finger-major); its tips are (k, 2K) in the hand frame.
    controller : Controller
        Reset from the rig's first reading.
    reference : softgrip.finger.references.Reference
    log_lyapunov : bool
        For an adaptive-sliding controller, also log the true V of eq. (4-11) (uses the rig's
        true model and tip force).
    """
    if isinstance(controller, _core.TipController) or isinstance(reference, _core.TipReference):
        if isinstance(controller, _core.TipController) and isinstance(reference, _core.TipReference):
            raise TypeError(f"{controller.name} is a fingertip controller: run it with "
                            "softgrip.tip.control.simulate, whose result has the tip reference")
        if isinstance(reference, _core.TipReference):
            raise TypeError(f"{getattr(controller, 'name', type(controller).__name__)} is a "
                            "bending-angle controller: it follows a bending-angle reference "
                            "(softgrip.finger.references), not a fingertip TipReference")
        raise TypeError(f"{controller.name} is a fingertip controller: it follows a "
                        f"softgrip.tip.control.TipReference, not a {type(reference).__name__} "
                        "(bending angles)")
    d = _core.simulate_closed_loop(rig, controller, reference, float(duration),
                                   None if q0 is None else np.asarray(q0, dtype=float),
                                   bool(log_lyapunov))
    rec = Record.from_run(d, source=f"simulate_closed_loop({d['controller']})")
    return ClosedLoopResult.from_record(rec)
