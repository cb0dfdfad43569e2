"""The fingertip controllers' numbers under chapter 6's setting (issue 24, docs/control.md
"Load rejection: the numbers").

For each finger: the compliance identified from the virtual rig's load-cell holds
(``chapter6.compliance_study``, what ``softgrip identify-compliance`` fits), two paths that the
finger holds at rest both without and with the load (``tip_reach.hold_under_load``): the
chapter-6 path shrunk to fit and a 12 x 10 mm ellipse, and the two plants:

- ``ideal``: the virtual rig with chapter 6's compliance, load and 60 Hz / 25 ms camera, but
  no valve lag, no slew limit, no sensor noise or filter and a noise-free camera;
- ``virtual``: chapter 6's rig as ``softgrip reproduce 6`` runs it (valve lag 30 / 50 ms, slew
  20 bar/s, flex noise, quantum and 30 Hz filter, camera noise 0.2 mm).

Each run is 20 s from the 70 % estimate; the RMSE is of the plant's true tip over t >= 2 s.
The load is 0.2 N along +x (the bending direction) from 5 to 15 s. ``offset`` is the mean tip
error over [6, 15] s (one second after the load came on), ``length_error`` the largest
|L_hat / L - 1| over [6, 15] s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .. import _core
from ..tip import control as cartesian, step as tip_step
from . import chapter6_setting as setting
from ..finger.model import Finger
from ..tip.reach import hold_under_load
from ..tip.workspace import THESIS_CHAPTER6_PATH, nearest_reachable_path

FORCE = np.array(setting.FORCE)
WINDOW = setting.FORCE_WINDOW
P_MAX = setting.P_MAX
ELLIPSE = (0.006, 0.005)   # [m] amplitudes: a 12 x 10 mm ellipse

IDEAL = {"time_constant": [0.0], "rate_limit": 1e6, "flex_noise": 0.0, "flex_quantum": 0.0,
         "flex_cutoff": 0.0, "pressure_noise": 0.0}


def rig(finger: Finger, plant: str, seed: int, force=FORCE, window=WINDOW, camera: Optional[dict] = None,
        overrides: Optional[dict] = None):
    """The plant of a run: ``ideal`` or ``virtual`` (module docstring); ``overrides``: keys of
    the virtual rig's configuration over the virtual plant's (flex_noise=0, ...)."""
    cfg = {"seed": seed, "p_max": P_MAX, "camera": dict(camera or setting.CAMERA),
           "base_compliance": setting.COMPLIANCE[0], "junction_compliance": setting.COMPLIANCE[1],
           "force": {"enabled": True, "start": window[0], "end": window[1], "force": list(force)}}
    if plant == "ideal":
        cfg.update(IDEAL)
        cfg["time_constant"] = [0.0] * finger.n
        cfg["camera"]["noise"] = 0.0
    elif plant != "virtual":
        raise ValueError(f"plant: expected 'ideal' or 'virtual', got {plant!r}")
    else:
        cfg.update(overrides or {})
    return _core.VirtualRig(finger, cfg)


def fingers(seed: int):
    """The thesis finger, docs/control.md's three random fingers (rng(3)) and three from ``seed``."""
    rng3, rngs = np.random.default_rng(3), np.random.default_rng(seed)
    return ([("thesis", Finger.thesis())] + [(f"random {i + 1}", setting.random_finger(rng3)) for i in range(3)]
            + [(f"seed {seed} #{i + 1}", setting.random_finger(rngs)) for i in range(3)])


def _samples(ref, k=48, period=2 * np.pi):
    return np.array([ref.at(t)[0] for t in np.linspace(0, period, k, endpoint=False)])


def holds(finger, points, compliance=setting.COMPLIANCE) -> bool:
    """Every point held at rest without the load and with it (the truth's compliance)."""
    return all(bool(np.all(hold_under_load(finger, points, f, compliance, P_MAX).holds))
               for f in (np.zeros(2), FORCE))


def shrunk_path(finger: Finger):
    """The chapter-6 path shrunk to fit (``nearest_reachable_path``: first about its own
    centre, as reproduce 6 runs it; where that is not held under the load, moved to where the
    finger's reach is widest), then shrunk on about its centre until it is held with and
    without the load. Returns (reference, amplitudes [m], centre [m]) or (None, ...)."""
    for shift in (0.0, None):
        try:
            near = nearest_reachable_path(finger, THESIS_CHAPTER6_PATH, P_MAX, max_shift=shift)
        except ValueError:  # its centre is outside this finger's reach: move it
            continue
        e = near.ellipse
        w = 2 * np.pi / e.period
        amp = np.asarray(e.amplitudes, float)
        while amp.max() > 1e-3:
            ref = cartesian.ellipse(e.centre, amp, (w, w), (0.0, e.phase))
            if holds(finger, _samples(ref, period=e.period)):
                return ref, amp, np.asarray(e.centre, float)
            amp = 0.8 * amp
    return None, amp, None


def ellipse_path(finger: Finger, amplitude=ELLIPSE):
    """A 12 x 10 mm ellipse about the tip of the angles nearest (0.9, 1.1) where it is held
    with and without the load: (reference, amplitudes [m], centre [m]) or (None, ...)."""
    grid = [np.array([a, b]) for a in np.linspace(0.3, 1.5, 9) for b in np.linspace(0.3, 1.5, 9)]
    grid.sort(key=lambda q: np.linalg.norm(q - np.array([0.9, 1.1])))
    for q in grid:
        ref = cartesian.ellipse(np.asarray(finger.tip(q)), amplitude)
        if holds(finger, _samples(ref)):
            return ref, np.asarray(amplitude, float), np.asarray(finger.tip(q))
    return None, np.asarray(amplitude, float), None


@dataclass
class Run:
    rmse: float          # [m], t >= 2 s
    offset: float        # [m], |mean error| over [6, 15] s
    length_error: float  # max |L_hat / L - 1| over [6, 15] s (nan for FL)
    result: cartesian.TipRunResult


#: The flex chain's delay the controller is told of: the virtual rig's 30 Hz first-order
#: low-pass delays by 1 / (2 pi 30 Hz); the ideal plant has none.
ANGLE_LAG = {"ideal": 0.0, "virtual": setting.FLEX_DELAY}


#: Gains over the adaptive controller's defaults (lambda 5, force_gain 2) for every run here.
#: None: {"lambda": 10, "force_gain": 1} (the same integral gain) settles the 5 mm step on the
#: ideal plant in 0.74-0.85 s instead of 1.26-1.6 s, but on the virtual rig's valve lag it
#: doubles some RMSEs (thesis shrunk path 0.35 -> 0.72 mm, random finger 1's 0.20 -> 3.6 mm).
GAINS: dict = {}

#: The valves' first-order lags the adaptive controller's lead is told of when VALVE_LEAD is
#: set (``valve_lag``; docs/control.md "The 5 mm step"): the virtual rig's own time constants
#: (seg 1, seg 2), none on the ideal plant.
VALVE_LAG = {"ideal": [0.0], "virtual": [0.03, 0.05]}
VALVE_LEAD = False


def controller(name: str, finger: Finger, compliance, plant: str = "ideal", gains=None):
    est = setting.scaled_estimate(finger)
    if name == "adaptive":
        lead = {"valve_lag": VALVE_LAG[plant]} if VALVE_LEAD else {}
        return cartesian.CartesianAdaptiveController(est, p_max=P_MAX, compliance=list(compliance),
                                                     angle_lag=ANGLE_LAG[plant], **dict(lead, **GAINS, **(gains or {})))
    if name == "fl":
        return cartesian.CartesianFlController(est, p_max=P_MAX)
    raise ValueError(f"controller: expected 'adaptive' or 'fl', got {name!r}")


def run(finger, ref, ctrl: str, plant: str, seed: int, compliance, load: bool) -> Run:
    r = cartesian.simulate(rig(finger, plant, seed, FORCE if load else np.zeros(2)),
                           controller(ctrl, finger, compliance, plant), ref, setting.DURATION,
                           q0=setting.start_angles(finger, ref))
    t, e = r.t, r.error
    keep = t >= setting.TRANSIENT
    win = (t >= WINDOW[0] + 1.0) & (t < WINDOW[1])
    rmse = float(np.sqrt(np.mean(np.sum(e[keep] ** 2, axis=1))))
    offset = float(np.linalg.norm(e[win].mean(axis=0)))
    if "length_hat_1" in r.signals:
        L = np.column_stack([r.signals[f"length_hat_{i + 1}"] for i in range(finger.n)])
        lerr = float(np.max(np.abs(L[win] / np.asarray(finger.lengths) - 1)))
    else:
        lerr = float("nan")
    return Run(rmse, offset, lerr, r)


def step_response(finger, centre, plant: str, seed: int, compliance, gains=None, camera=None, overrides=None):
    """The 5 mm step (``softgrip.tip.step``) from rest at ``centre`` on ``plant`` with the
    adaptive controller (``gains`` over GAINS): its StepMetrics, judged by the true tip."""
    ctrl = controller("adaptive", finger, compliance, plant, gains)
    start = cartesian.step(centre, centre, tip_step.T_STEP)
    m, _ = tip_step.run_step(rig(finger, plant, seed, np.zeros(2), camera=camera, overrides=overrides), ctrl,
                             finger, centre, holds,
                             setting.start_angles(finger, start))
    return m


def finger_rows(name: str, finger: Finger, compliance, plants=("ideal", "virtual"), seed: int = 100,
                step: bool = True) -> tuple[list, list]:
    """The table's rows of one finger: per path and plant the adaptive and FL runs without and
    with the load (dicts, lengths in m), and per plant the 5 mm step (settle [s], overshoot)."""
    rows, steps = [], []
    paths = (("ch6 shrunk", shrunk_path(finger)), ("12x10 ellipse", ellipse_path(finger)))
    for pname, (ref, amp, centre) in paths:
        if ref is None:
            rows.append({"finger": name, "path": pname, "plant": "-", "held": False})
            continue
        for plant in plants:
            a0, a1 = (run(finger, ref, "adaptive", plant, seed, compliance, ld) for ld in (False, True))
            f0, f1 = (run(finger, ref, "fl", plant, seed, compliance, ld) for ld in (False, True))
            rows.append({"finger": name, "path": pname, "plant": plant, "held": True,
                         "amplitude": amp, "centre": centre, "adaptive": a0.rmse, "adaptive_load": a1.rmse,
                         "offset": a1.offset, "length_error": a1.length_error, "fl": f0.rmse, "fl_load": f1.rmse,
                         "runs": {"adaptive": a0, "adaptive_load": a1, "fl": f0, "fl_load": f1}})
    centre = paths[1][1][2]
    if step and centre is not None:
        for plant in plants:
            m = step_response(finger, centre, plant, seed, compliance)
            steps.append({"finger": name, "plant": plant, "entry": m.entry, "settle": m.settle,
                          "overshoot": m.overshoot, "final_offset": m.final_offset,
                          "final_worst": m.final_worst, "rest_worst": m.rest_worst})
    return rows, steps


TABLE_HEADER = ["| finger | path (size [mm]) | plant | adaptive, no load [mm] | with 0.2 N [mm] | offset 6-15 s [mm] "
                "| max L error 6-15 s | FL, no load [mm] | FL, with 0.2 N [mm] |",
                "|---|---|---|---|---|---|---|---|---|"]
STEP_HEADER = ["| finger | plant | 5 mm step: first within max(2 %, 0.2 mm) [s] | stays within from [s] "
               "| overshoot | last second: mean offset, largest error [mm] | at rest before: largest [mm] |",
               "|---|---|---|---|---|---|---|"]


def row_line(r: dict) -> str:
    if not r["held"]:
        why = "at any size tried" if r["path"].startswith("ch6") else "at any centre tried"
        return f"| {r['finger']} | {r['path']} | - | not held with and without the load {why} | | | | | |"
    size = " x ".join(f"{2e3 * a:.1f}" for a in r["amplitude"])
    return (f"| {r['finger']} | {r['path']} ({size}) | {r['plant']} | {r['adaptive'] * 1e3:.2f} | {r['adaptive_load'] * 1e3:.2f} "
            f"| {r['offset'] * 1e3:.3f} | {r['length_error']:.2%} | {r['fl'] * 1e3:.2f} | {r['fl_load'] * 1e3:.2f} |")


def step_line(s: dict) -> str:
    when = lambda v: f"not by {tip_step.AFTER:g} s" if not np.isfinite(v) else f"{v:.2f}"  # noqa: E731
    return (f"| {s['finger']} | {s['plant']} | {when(s['entry'])} | {when(s['settle'])} | {s['overshoot']:.1%} "
            f"| {s['final_offset'] * 1e3:.3f}, {s['final_worst'] * 1e3:.2f} | {s['rest_worst'] * 1e3:.2f} |")
