"""Calibration of the rig's flex and pressure sensors from its own data (docs/calibration.md).

A calibration log holds the valve commands still for a while at a staircase of levels, up and
down (:func:`softgrip.finger.excitation.calibration_staircase`). In the settled part of every hold the
flex reading r of segment i is, for the sensor model the virtual rig simulates
(``flex_offset``, ``flex_scale``, ``flex_hysteresis``, ``flex_drift``),

    r = offset + drift t + scale (q - d h / 2),

q the true angle (from the camera's tips through the inverse PCC kinematics, or from a jig),
h the width of the sensor's backlash and d = +1 or -1 the direction the angle last moved in
(the backlash lags behind a rising angle and leads a falling one). That is linear in
(offset, drift, scale, scale h / 2): one least-squares fit per channel, standard errors from
its residuals. A vented hold (command 0) gives each pressure channel's offset: the mean of its
readings, the standard error from batch means. Nothing here touches the rig: it reads a log.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

__all__ = ["Hold", "FlexFit", "PressureFit", "Calibration", "find_holds", "hold_angles_from_camera",
           "hold_angles_from_jig", "read_jig_csv", "approach_directions", "fit_flex_channel",
           "fit_pressure_offset", "calibrate", "compare", "tip_inverse"]

#: A hold's first seconds are not used: the chambers (tau <= 50 ms) and the finger settle.
DEFAULT_SETTLE = 1.0
#: A hold shorter than this (after the settling) is not a hold.
DEFAULT_MIN_HOLD = 0.5
#: A move smaller than this [rad] does not set the backlash's direction.
DEFAULT_MIN_STEP = 0.02
#: Holds whose camera angle has a larger standard error [rad] are left out (near straight the
#: tip's sideways shift cannot tell the two segments apart, docs/calibration.md).
DEFAULT_MAX_ANGLE_SE = 2e-3
#: [rad] the scatter of a hold's mean reading besides its true angle's (the flex noise over a
#: few seconds, the ADC step): the weights' floor, so a jig's exact angles weigh alike.
READING_FLOOR = 1e-4


@dataclass
class Hold:
    """A settled window [start, end) of samples (indices into the log) with constant commands."""
    start: int
    end: int
    p_cmd: np.ndarray


@dataclass
class FlexFit:
    """One flex channel: reading = offset + drift t + scale (q - d hysteresis / 2) [rad, s]."""
    offset: float
    scale: float
    hysteresis: float
    drift: float
    std_error: dict
    residual_rms: float
    holds: int

    def angle(self, reading, t, direction=0.0):
        """The true angle a reading means (direction 0: the backlash's centre, as rig.toml)."""
        y = (np.asarray(reading, float) - self.offset - self.drift * np.asarray(t, float)) / self.scale
        return y + 0.5 * self.hysteresis * np.asarray(direction, float)


@dataclass
class PressureFit:
    offset: float      #: [bar] reading of a vented chamber
    std_error: float   #: [bar]
    samples: int


@dataclass
class Calibration:
    flex: list
    pressure: list
    t_end: float       #: [s] the log's last time: the offset written to rig.toml is the one then
    source: str = ""
    angle_source: str = "camera"
    notes: list = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"source": self.source, "angle_source": self.angle_source, "t_end": self.t_end,
                "units": {"offset": "rad", "scale": "1", "hysteresis": "rad", "drift": "rad/s",
                          "pressure_offset": "bar"},
                "flex": [{"offset": f.offset, "scale": f.scale, "hysteresis": f.hysteresis, "drift": f.drift,
                          "std_error": f.std_error, "residual_rms": f.residual_rms, "holds": f.holds}
                         for f in self.flex],
                "pressure": [{"offset": p.offset, "std_error": p.std_error, "samples": p.samples}
                             for p in self.pressure],
                "notes": list(self.notes)}

    @classmethod
    def from_dict(cls, d: dict, where: str = "calibration") -> "Calibration":
        try:
            flex = [FlexFit(float(f["offset"]), float(f["scale"]), float(f["hysteresis"]), float(f["drift"]),
                            {k: float(v) for k, v in f["std_error"].items()}, float(f["residual_rms"]),
                            int(f["holds"])) for f in d["flex"]]
            pressure = [PressureFit(float(p["offset"]), float(p["std_error"]), int(p["samples"]))
                        for p in d["pressure"]]
            return cls(flex, pressure, float(d["t_end"]), str(d.get("source", "")),
                       str(d.get("angle_source", "")), list(d.get("notes", [])))
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"{where}: not a softgrip calibration result ({exc!r} missing or malformed)") from None


# ---- holds ---------------------------------------------------------------------------------


def find_holds(t: np.ndarray, p_cmd: np.ndarray, settle: float = DEFAULT_SETTLE,
               min_hold: float = DEFAULT_MIN_HOLD) -> list:
    """The settled windows of every run of constant commands (all channels) in the log."""
    change = np.any(np.diff(p_cmd, axis=0) != 0.0, axis=1)
    edges = np.concatenate(([0], np.flatnonzero(change) + 1, [t.size]))
    holds = []
    for a, b in zip(edges[:-1], edges[1:]):
        start = int(np.searchsorted(t, t[a] + settle))
        if start < b and t[b - 1] - t[start] >= min_hold:
            holds.append(Hold(start, int(b), p_cmd[a].copy()))
    return holds


def tip_inverse(finger, tip: np.ndarray, q_guess: np.ndarray) -> tuple:
    """Angles whose PCC tip is ``tip`` [m] (Levenberg-Marquardt on the model's forward
    kinematics, q of any sign, from ``q_guess`` and a few bends, the best fit kept) and the tip
    Jacobian there. With two segments the tip fixes both angles away from straight."""
    from scipy.optimize import least_squares

    def residual(q):
        return np.asarray(finger.tip(q)) - tip

    def jac(q):
        return np.asarray(finger.jacobian(q))

    best = None
    for start in [np.asarray(q_guess, float)] + [np.full(finger.n, b) for b in (0.4, 0.9, 1.5)]:
        r = least_squares(residual, start, jac=jac, method="lm", xtol=1e-14, ftol=1e-14)
        if best is None or r.cost < best.cost - 1e-20:
            best = r
    return best.x, jac(best.x), float(np.sqrt(2.0 * best.cost))


def hold_angles_from_camera(finger, rec, holds: Sequence[Hold]) -> tuple:
    """Per hold, the true angles (K, n) from the mean of the camera frames captured in it, and
    their standard errors (K, n) from the frames' scatter through the inverse kinematics."""
    if rec.per_finger("tip_t") is None:
        raise ValueError(f"{rec.source}: the log has no camera tips (group tip_sample); give --jig ANGLES.csv")
    if finger.n > 2:
        raise ValueError(f"{rec.source}: the tip's two coordinates do not determine the angles of "
                         f"{finger.n} segments; give --jig ANGLES.csv")
    tt, valid = rec.per_finger("tip_t")[:, 0], rec.per_finger("tip_valid")[:, 0] != 0
    xy = np.column_stack([rec.per_finger("tip_x")[:, 0], rec.per_finger("tip_y")[:, 0]])
    _, first = np.unique(tt[valid], return_index=True)   # one row per frame, by capture time
    ft, fxy = tt[valid][first], xy[valid][first]
    t = rec.t
    n = finger.n
    q = np.full((len(holds), n), np.nan)
    se = np.full((len(holds), n), np.inf)
    guess = np.full(n, 0.3)
    for k, h in enumerate(holds):
        sel = (ft >= t[h.start]) & (ft <= t[h.end - 1])
        if sel.sum() < 3:
            continue
        qk, J, miss = tip_inverse(finger, fxy[sel].mean(axis=0), guess)
        if miss > 1e-4 or np.linalg.cond(J) > 1e8:   # 0.1 mm out of the model's reach, or straight
            continue
        cov_tip = np.cov(fxy[sel].T) / sel.sum()
        Jinv = np.linalg.inv(J) if J.shape[0] == J.shape[1] else np.linalg.pinv(J)
        q[k], se[k] = qk, np.sqrt(np.diag(Jinv @ cov_tip @ Jinv.T))
        guess = qk
    return q, se


def read_jig_csv(path) -> np.ndarray:
    """A jig's angles: a CSV with the header ``t,segment,angle`` (s, 1-based segment, rad), one
    row per reading. Returns (rows, 3); a bad cell is refused naming the file and line."""
    with open(path, encoding="utf-8") as fh:
        lines = fh.read().splitlines()
    if not lines or [c.strip() for c in lines[0].split(",")] != ["t", "segment", "angle"]:
        raise ValueError(f"{path}:1: expected the header 't,segment,angle'")
    rows = []
    for no, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            if len(cells) != 3:
                raise ValueError(f"expected 3 cells, got {len(cells)}")
            t, seg, angle = (float(c) for c in cells)
            if not (np.isfinite(t) and np.isfinite(angle) and seg >= 1 and seg == int(seg)):
                raise ValueError("t and angle must be finite, segment an integer >= 1")
        except ValueError as exc:
            raise ValueError(f"{path}:{no}: {exc}") from None
        rows.append((t, seg, angle))
    if not rows:
        raise ValueError(f"{path}: no jig readings")
    return np.array(rows)


def hold_angles_from_jig(jig: np.ndarray, t: np.ndarray, holds: Sequence[Hold], n: int,
                         where: str = "jig") -> tuple:
    """Per hold, the mean jig angle of each segment (NaN where the jig has none) and its
    standard error (0: a jig's angle is taken as the truth, its error in the residuals)."""
    q = np.full((len(holds), n), np.nan)
    sums, counts = np.zeros_like(q), np.zeros_like(q)
    for tj, seg, angle in jig:
        i = int(seg) - 1
        if i >= n:
            raise ValueError(f"{where}: segment {int(seg)}, but the log has {n}")
        k = next((k for k, h in enumerate(holds) if t[h.start] <= tj <= t[h.end - 1]), None)
        if k is None:
            raise ValueError(f"{where}: the reading at t = {tj:g} s is not in the settled part of a hold")
        sums[k, i] += angle
        counts[k, i] += 1
    have = counts > 0
    q[have] = sums[have] / counts[have]
    return q, np.where(have, 0.0, np.inf)


def approach_directions(q: np.ndarray, min_step: float = DEFAULT_MIN_STEP) -> np.ndarray:
    """+1 / -1: the direction each segment's angle last moved in by more than ``min_step``
    before each hold (the backlash's side); NaN before its first such move."""
    d = np.full(q.shape, np.nan)
    for i in range(q.shape[1]):
        last, side = np.nan, np.nan
        for k in range(q.shape[0]):
            if np.isnan(q[k, i]):
                continue
            if not np.isnan(last) and abs(q[k, i] - last) > min_step:
                side = np.sign(q[k, i] - last)
            d[k, i], last = side, q[k, i]
    return d


# ---- fits ----------------------------------------------------------------------------------


def fit_flex_channel(reading: np.ndarray, q: np.ndarray, t: np.ndarray, direction: np.ndarray,
                     q_se: Optional[np.ndarray] = None, where: str = "flex") -> FlexFit:
    """Weighted least squares of reading = offset + drift t + scale q - direction (scale h / 2)
    over the holds, each weighted by 1 / (q_se^2 + READING_FLOOR^2) (``q_se``: the standard
    error of its true angle, None: all equal); the covariance scaled by the residuals' reduced
    chi-square, so the standard errors follow the scatter actually seen (h's through the delta
    method)."""
    q_se = np.zeros_like(q) if q_se is None else q_se
    use = np.isfinite(reading) & np.isfinite(q) & np.isfinite(direction) & np.isfinite(q_se)
    if use.sum() < 7 or not (np.any(direction[use] > 0) and np.any(direction[use] < 0)):
        raise ValueError(f"{where}: {int(use.sum())} usable holds; the fit needs at least 7, approached "
                         "from both sides (a staircase up and down, softgrip rig-sim --protocol calibration)")
    X = np.column_stack([np.ones(use.sum()), t[use], q[use], -direction[use]])
    y = reading[use]
    w = 1.0 / np.sqrt(q_se[use] ** 2 + READING_FLOOR ** 2)
    beta, *_ = np.linalg.lstsq(X * w[:, None], y * w, rcond=None)
    res = y - X @ beta
    dof = y.size - X.shape[1]
    cov = (np.sum((w * res) ** 2) / dof) * np.linalg.inv((X * w[:, None]).T @ (X * w[:, None]))
    o, d, s, c = beta
    g = np.array([0.0, 0.0, -2.0 * c / s ** 2, 2.0 / s])   # d(2c/s)
    se = {"offset": float(np.sqrt(cov[0, 0])), "drift": float(np.sqrt(cov[1, 1])),
          "scale": float(np.sqrt(cov[2, 2])), "hysteresis": float(np.sqrt(g @ cov @ g))}
    return FlexFit(float(o), float(s), float(2.0 * c / s), float(d), se,
                   float(np.sqrt(np.mean(res ** 2))), int(y.size))


def fit_pressure_offset(p: np.ndarray, windows: Sequence[tuple], batch: int = 100,
                        where: str = "pressure") -> PressureFit:
    """Mean reading over the vented windows (index ranges); standard error from the means of
    batches of ``batch`` samples (honest for noise correlated over less than a batch)."""
    means = [p[a + j:a + j + batch].mean() for a, b in windows for j in range(0, b - a - batch + 1, batch)]
    if len(means) < 5:
        raise ValueError(f"{where}: {len(means)} batches of vented samples; hold the valves vented "
                         f"(command 0) for at least {5 * batch} samples after settling")
    samples = np.concatenate([p[a:b] for a, b in windows])
    return PressureFit(float(samples.mean()), float(np.std(means, ddof=1) / np.sqrt(len(means))),
                       int(samples.size))


def calibrate(rec, finger, jig: Optional[np.ndarray] = None, settle: float = DEFAULT_SETTLE,
              min_hold: float = DEFAULT_MIN_HOLD, min_step: float = DEFAULT_MIN_STEP,
              max_angle_se: float = DEFAULT_MAX_ANGLE_SE) -> Calibration:
    """Every flex channel's offset, scale, hysteresis and drift and every pressure channel's
    offset from a one-finger record ``rec`` (:class:`softgrip.rig.record.Record`) whose commands
    hold still at a staircase of levels; the true angles from the camera tips through the
    inverse kinematics of ``finger`` (its lengths), or from ``jig`` (:func:`read_jig_csv`)."""
    if rec.fingers != 1:
        raise ValueError(f"{rec.source}: a record of {rec.fingers} fingers; calibrate one finger's log")
    t, q_read, p_read, p_cmd = rec.t, rec.flat("q"), rec.flat("p"), rec.flat("p_cmd")
    n = q_read.shape[1]
    if finger.n != n:
        raise ValueError(f"{rec.source}: {n} segments, the finger model {finger.n}")
    holds = find_holds(t, p_cmd, settle, min_hold)
    if jig is not None:
        q_true, q_se = hold_angles_from_jig(jig, t, holds, n)
    else:
        q_true, q_se = hold_angles_from_camera(finger, rec, holds)
    notes = []
    loose = q_se > max_angle_se
    if np.any(loose & np.isfinite(q_true)):
        notes.append(f"{int(np.sum(loose & np.isfinite(q_true)))} hold angles left out: their camera angle's "
                     f"standard error exceeds {max_angle_se:g} rad (tip near straight)")
    q_true = np.where(loose, np.nan, q_true)
    reading = np.array([q_read[h.start:h.end].mean(axis=0) for h in holds]).reshape(len(holds), n)
    # the side of the backlash from the readings, which every hold has (straight ones too)
    direction = approach_directions(reading, min_step)
    t_mid = np.array([t[h.start:h.end].mean() for h in holds])
    flex = [fit_flex_channel(reading[:, i], q_true[:, i], t_mid, direction[:, i], q_se[:, i],
                             f"{rec.source}: flex {i + 1}") for i in range(n)]
    pressure = []
    for i in range(n):
        vented = [(h.start, h.end) for h in holds if h.p_cmd[i] == 0.0]
        pressure.append(fit_pressure_offset(p_read[:, i], vented, where=f"{rec.source}: pressure {i + 1}"))
    return Calibration(flex, pressure, float(t[-1]), str(rec.source), "jig" if jig is not None else "camera", notes)


def compare(old: Calibration, new: Calibration) -> list:
    """Drift between two sessions: per constant (name, old, new, new - old, its standard error,
    z = difference / standard error)."""
    if len(old.flex) != len(new.flex) or len(old.pressure) != len(new.pressure):
        raise ValueError("the two calibrations have different numbers of channels")
    rows = []
    for i, (a, b) in enumerate(zip(old.flex, new.flex)):
        for key in ("offset", "scale", "hysteresis", "drift"):
            rows.append(_difference(f"flex {i + 1} {key}", getattr(a, key), getattr(b, key),
                                    a.std_error[key], b.std_error[key]))
    for i, (a, b) in enumerate(zip(old.pressure, new.pressure)):
        rows.append(_difference(f"pressure {i + 1} offset", a.offset, b.offset, a.std_error, b.std_error))
    return rows


def _difference(name, a, b, se_a, se_b) -> tuple:
    se = float(np.hypot(se_a, se_b))
    return name, a, b, b - a, se, (b - a) / se if se > 0 else np.inf
