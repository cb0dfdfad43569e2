"""Excitation protocols the lab can run, and running them on the virtual rig.

- :func:`ramp`: the thesis identification ramp (section 4.2.1): 0.3 -> 1.8 bar at 0.1 bar/s on
  each actuator (both together), after the finger has settled at 0.3 bar.
- :func:`multisine`: a richer protocol of ours that also identifies the damping D: a sum of
  sines per actuator with interleaved frequencies (uncorrelated inputs) from 0.1 to 6 Hz,
  Schroeder phases (low crest factor), over the same pressure range.
- :func:`validation_sine`: the thesis validation input, p1 = 0.8 + 0.4 sin(3t),
  p2 = 0.8 + 0.4 sin(3t + 1.57) bar.
- :func:`calibration_staircase`: the sensors' calibration (docs/calibration.md): pressure levels
  held still, up and down, between vented holds.

A :class:`Protocol` is a command table (one row per sample period) plus a settling time
spent at its first command before logging starts (on the real rig: hold until still, then
start the log). :func:`run_on_rig` runs one on a :class:`softgrip._core.VirtualRig` and
returns a :class:`~softgrip.rig.log.RigLog`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from .. import _core
from ..rig.record import Record
from ..rig.log import RigLog

__all__ = ["Protocol", "ramp", "multisine", "validation_sine", "calibration_staircase", "PROTOCOLS",
           "run_on_rig", "make_protocol"]


@dataclass
class Protocol:
    """Open-loop pressure commands.

    Attributes
    ----------
    name : str
    p_cmd : ndarray, shape (k, n)   valve commands [bar], row j sent at t = j / rate
    rate : float                    sample rate [Hz]
    settle : float                  time held at ``p_cmd[0]`` before logging [s]
    """

    name: str
    p_cmd: np.ndarray
    rate: float = 1000.0
    settle: float = 3.0

    @property
    def duration(self) -> float:
        return self.p_cmd.shape[0] / self.rate

    @property
    def t(self) -> np.ndarray:
        return np.arange(self.p_cmd.shape[0]) / self.rate


def _grid(duration: float, rate: float) -> np.ndarray:
    if not (duration > 0 and rate > 0):
        raise ValueError(f"duration and rate must be > 0, got {duration}, {rate}")
    return np.arange(int(round(duration * rate))) / rate


def ramp(n: int = 2, rate: float = 1000.0, p_start: float = 0.3, p_end: float = 1.8,
         slope: float = 0.1, hold: float = 1.0, settle: float = 3.0) -> Protocol:
    """Thesis ramp: every actuator from ``p_start`` to ``p_end`` [bar] at ``slope`` [bar/s],
    then ``hold`` [s] at ``p_end``. Default 16 s at 1 kHz."""
    if not slope > 0:
        raise ValueError(f"slope: expected > 0 bar/s, got {slope}")
    t = _grid((p_end - p_start) / slope + hold, rate)
    p = np.minimum(p_start + slope * t, p_end)
    return Protocol("ramp", np.repeat(p[:, None], n, axis=1), rate, settle)


def multisine(n: int = 2, rate: float = 1000.0, duration: float = 30.0, p_mean: float = 1.0,
              p_amplitude: float = 0.7, f_min: float = 0.1, f_max: float = 6.0,
              lines: int = 24, settle: float = 3.0, seed: int = 0) -> Protocol:
    """Multisine on each actuator, for identifying K, D and alpha together.

    ``lines`` frequencies log-spaced in [f_min, f_max] Hz (snapped to multiples of 1/duration
    so the signal is periodic) are dealt round-robin to the n actuators, so no two actuators
    share a frequency. Schroeder phases; each signal is scaled to ``p_mean +- p_amplitude``
    [bar]. Amplitudes fall as 1/sqrt(f) so the slow lines that fix the static gain (and the
    nonlinear gravity term that sets the scale of K, D, alpha) keep most of the power, while
    the fast ones (D omega ~ K near 4 Hz) identify the damping.
    """
    t = _grid(duration, rate)
    df = 1.0 / duration
    f = np.unique(np.maximum(np.round(np.geomspace(f_min, f_max, lines) / df), 1) * df)
    rng = np.random.default_rng(seed)
    p = np.empty((t.size, n))
    for i in range(n):
        fi = f[i::n]
        amp = 1.0 / np.sqrt(fi)
        m = np.arange(1, fi.size + 1)
        phase = -np.pi * m * (m - 1) / fi.size + rng.uniform(0, 0.1)  # Schroeder
        s = (amp[None, :] * np.sin(2 * np.pi * t[:, None] * fi[None, :] + phase[None, :])).sum(1)
        s = s / np.abs(s).max()
        p[:, i] = p_mean + p_amplitude * s
    return Protocol("multisine", p, rate, settle)


def validation_sine(n: int = 2, rate: float = 1000.0, duration: float = 20.0,
                    settle: float = 3.0) -> Protocol:
    """Thesis validation (section 4.2.1): p_i = 0.8 + 0.4 sin(3t + 1.57 (i-1)) bar."""
    t = _grid(duration, rate)
    p = np.column_stack([0.8 + 0.4 * np.sin(3.0 * t + 1.57 * i) for i in range(n)])
    return Protocol("validation", p, rate, settle)


def calibration_staircase(n: int = 2, rate: float = 1000.0, levels=(0.3, 0.6, 0.9, 1.2, 1.5, 1.8),
                          cycles: int = 2, hold: float = 4.0, move: float = 3.0, vent: float = 3.0,
                          settle: float = 3.0) -> Protocol:
    """The sensors' calibration protocol (docs/calibration.md): every actuator together, vented
    for ``vent`` s, then ``cycles`` times up the pressure ``levels`` [bar] and down again to
    vented, each level held ``hold`` s and reached by a smooth ``move`` s ramp (so that the
    finger does not overshoot and turn its sensors' backlash). Default 169 s at 1 kHz."""
    if not (hold > 0 and move > 0 and vent > 0 and cycles >= 1 and len(levels) >= 2):
        raise ValueError("calibration_staircase: hold, move, vent > 0 s, cycles >= 1, two levels or more")
    one = list(levels) + list(levels[-2::-1]) + [0.0]
    targets = one * cycles
    k_move, k_hold = int(round(move * rate)), int(round(hold * rate))
    parts, last = [np.zeros(int(round(vent * rate)))], 0.0
    for level in targets:
        # a move whose first three derivatives start and end at 0: the lightly damped finger
        # (zeta ~ 0.6) behind the chambers' lags then barely turns back at its end (< 0.05 mrad
        # at 3 s, 1.3 mrad for a 1 s raised cosine), which would eat into the backlash it measures
        u = np.arange(1, k_move + 1) / k_move
        parts.append(last + (level - last) * u ** 4 * (35.0 - 84.0 * u + 70.0 * u ** 2 - 20.0 * u ** 3))
        parts.append(np.full(k_hold if level else int(round(vent * rate)), float(level)))
        last = level
    p = np.concatenate(parts)
    return Protocol("calibration", np.repeat(p[:, None], n, axis=1), rate, settle)


PROTOCOLS: dict[str, Callable[..., Protocol]] = {
    "ramp": ramp,
    "multisine": multisine,
    "validation": validation_sine,
    "calibration": calibration_staircase,
}


def make_protocol(name: str, n: int = 2, rate: float = 1000.0, **kwargs) -> Protocol:
    """A protocol by name ('ramp', 'multisine', 'validation')."""
    try:
        fn = PROTOCOLS[name]
    except KeyError:
        raise ValueError(f"protocol '{name}': unknown; expected one of {sorted(PROTOCOLS)}") from None
    return fn(n=n, rate=rate, **kwargs)


def run_on_rig(rig: "_core.VirtualRig", protocol: Protocol, q0: Optional[np.ndarray] = None,
               truth: bool = False) -> RigLog:
    """Run a protocol open loop on a virtual rig and return its log (a record of space ``none``,
    docs/conventions.md section 5).

    The rig is reset at ``q0`` (default straight), held at the first command for
    ``protocol.settle`` seconds (not logged), then driven through the table. The log's time
    starts at 0. With ``truth=True`` the log also holds the rig's true angles
    (``q_true_i``) and rates (``dq_true_i``), chamber pressures (``p_chamber_i``), tip (``x_tip``, ``y_tip``) and tip
    force (``fx``, ``fy``), for analysis.
    """
    n = rig.n
    if protocol.p_cmd.shape[1] != n:
        raise ValueError(f"protocol has {protocol.p_cmd.shape[1]} actuators, the rig {n}")
    rate = 1.0 / rig.period
    if abs(rate - protocol.rate) > 1e-9 * rate:
        raise ValueError(f"protocol rate {protocol.rate} Hz differs from the rig's {rate} Hz")
    rig.reset(np.zeros(n) if q0 is None else np.asarray(q0, dtype=float))
    settle = int(round(protocol.settle * rate))
    if settle:
        rig.run(np.repeat(protocol.p_cmd[:1], settle, axis=0))
    out = rig.run(protocol.p_cmd)
    t = out["t"] - out["t"][0]
    values = {"t": t, "fault": np.zeros(t.size)}
    for base in ("q", "p", "p_cmd") + (("q_true", "dq_true", "p_chamber") if truth else ()):
        values.update({f"{base}_{i + 1}": out[base][:, i] for i in range(n)})
    if truth:
        values.update(x_tip=out["tip"][:, 0], y_tip=out["tip"][:, 1], fx=out["f_tip"][:, 0], fy=out["f_tip"][:, 1])
    camera = bool(rig.config.get("camera", {}).get("enabled", False))
    if camera:
        values.update(_camera_columns(out, out["t"][0]))
    groups = (("tip_sample",) if camera else ()) + (("truth", "tip_force") if truth else ())
    # an open-loop run's record (docs/conventions.md section 5): no reference, no controller
    rec = Record.from_columns(1, n, "none", groups, values,
                              settings={"runner": "excitation.run_on_rig", "protocol": protocol.name},
                              source=f"run_on_rig({protocol.name})")
    log = RigLog.from_record(rec)
    log.meta["protocol"] = protocol.name
    return log


def _camera_columns(out: dict, t0: float) -> dict:
    """The record's tip_sample group from a run's camera samples: the latest released frame of
    each period, its capture time on the log's clock, 0 where it is not valid (the record has no
    NaN), its frame count as seq (0 before the first frame)."""
    valid = out["tip_camera_valid"] != 0
    ct = out["tip_camera_t"]
    fresh = np.concatenate(([ct[0] > 0 or valid[0]], np.diff(ct) != 0))
    seq = np.cumsum(fresh)
    some = seq > 0
    return {"tip_t": np.where(some, ct - t0, 0.0), "tip_valid": valid.astype(float),
            "tip_x": np.where(valid, out["tip_camera"][:, 0], 0.0),
            "tip_y": np.where(valid, out["tip_camera"][:, 1], 0.0), "tip_seq": seq.astype(float)}
