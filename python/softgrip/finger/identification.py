"""Identification of K, D and alpha from a rig log (thesis section 4.2.1, eqs. 3-21 to 3-24).

Masses, lengths and gravity are known (measured), as in the thesis. Two stages:

1. **Equation error** (what the thesis did): velocities and accelerations of the measured
   angles by Savitzky-Golay differentiation (zero phase), then per segment the linear least
   squares of eq. (3-21),  [q_i, dq_i, -p_i] [K_i, D_i, alpha_i]^T = -(M ddq + C dq + G)_i,
   built from the C++ stacked regressor. The flex sensor chain delays the angles; the
   pressures are passed through the same chain so that both sides see the same delay.
2. **Output error** (refinement): K, D, alpha such that the model driven by the log's
   measured pressures, seen through the sensor chain, reproduces the measured angles
   (Gauss-Newton with finite-difference Jacobians; each residual evaluation is one C++ ROS2
   simulation of the whole log). Equation error alone is biased:
   on slow ramps the scale of (K, D, alpha) rests only on the small gravity term, and the
   smoothing attenuates the accelerations of faster data.

Standard errors: residuals of such logs are strongly correlated in time (filtered noise,
slow model error), so the plain least-squares covariance is far too optimistic. We use the
sandwich covariance H^-1 (J^T Sigma J) H^-1 with Sigma from each channel's residual power
spectrum (:func:`spectral_covariance`), plus the part due to the pressure noise.

The flex sensor chain (delay, then a low-pass: :class:`softgrip.finger.sensor.SensorChain`) is part
of the model, used alike by the equation-error prefilter, the output-error simulation and
the start-state correction. It is given, or estimated (``estimate_sensor``: its corner and
delay as two more output-error parameters, its order and family by comparing fits). After
every output-error fit a timing check (:mod:`softgrip.finger.residual_checks`) asks whether the
residual still carries the signature of a timing error, and if so warns and widens the
standard errors by the bias it implies.

Why the masses are not estimated as well: eq. (3-19) is homogeneous in (mu, K, D, alpha),
so from pressures and angles alone only their ratios are identifiable; some scale must be
measured (the thesis weighed the segments).
"""

from __future__ import annotations

import json
import math
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np
from scipy import optimize, signal

from .. import _core
from .model import THESIS_PARAMETERS, Finger
from ..rig.log import RigLog, atomic_write_text
from .chain_shape import ShapeAlternative, shape_variance
from .gauss_newton import GaussNewtonFit as _FitResult, gauss_newton as _gauss_newton  # tests patch these names
from .residual_checks import TimingCheck, timing_check
from .sandwich import batch_means_covariance, spectral_covariance  # re-exported
from .sensor import FAMILIES, MAX_ORDER, SensorChain

__all__ = ["IdentificationResult", "identify", "equation_error", "output_error",
           "known_finger", "denoise_pressure", "load_parameters", "save_parameters", "spectral_covariance",
           "batch_means_covariance",
           "PARAMETER_KINDS", "ASSUMED_CHAIN_DELAY_SD"]

PARAMETER_KINDS = ("stiffness", "damping", "alpha")
_SYMBOL = {"stiffness": "K", "damping": "D", "alpha": "alpha"}
_UNITS = {"stiffness": "N m/rad", "damping": "N m s/rad", "alpha": "N m/bar"}
#: A parameter whose relative standard error exceeds this is reported as poorly excited...
POOR_EXCITATION_RSE = 0.10
#: ...and so is one whose excitation (below) is under this fraction, however small the noise.
POOR_EXCITATION_LEVEL = 0.005
#: How well the low-frequency delay of a chain that was assumed, not given, is known before
#: the log is seen [s]: flex chains of first to third order at 15-45 Hz with up to 4 ms of
#: delay span 3.5-25 ms, the default chain has 5.3 ms, so it can be 20 ms short. When the
#: timing check stays quiet the standard errors still carry what the log leaves open of it
#: (docs/identification.md; 10 ms left ramp D's RMS(z) at 1.36 over the study's 32 ramps).
ASSUMED_CHAIN_DELAY_SD = 0.015


@dataclass
class IdentificationResult:
    """Identified parameters of one log.

    Attributes
    ----------
    finger : Finger         known lengths/masses/gravity with the identified K, D, alpha
    names : list of str     'K_1', ..., 'D_1', ..., 'alpha_1', ... (order of ``values``)
    values, std_errors : (3n,) SI units (pressure in bar)
    method : 'equation-error' or 'output-error'
    condition_number : of the column-normalised equation-error regressor (eq. 3-22)
    residual_rms : (n,) output-error angle residual [rad], or equation residual [N m]
    excitation : (3n,) how much the log excites each parameter: the RMS change of the
        output that doubling it causes when the other parameters re-fit (linearised,
        sqrt(1/(H^-1)_jj) theta_j / sqrt(rows)), relative to the RMS variation of the output
        (angles for output error, torques for equation error). Independent of the noise level.
    poorly_excited : names with excitation < 0.5 % or relative standard error > 10 %
    warnings : human-readable warnings (poor excitation, irregular sampling...)
    start : the equation-error result the refinement started from (or None)
    sensor : the flex sensor chain of the model (given, or estimated when
        ``sensor_estimated``); ``sensor_std_errors`` {'cutoff' [Hz], 'delay' [s]} when estimated
    sensor_fits : when estimated, (chain description, residual RMS [rad]) of every candidate
        order/family compared
    timing : the misspecification check (:func:`softgrip.finger.residual_checks.timing_check`);
        when it fires, ``std_errors`` are widened by the bias it implies and
        ``std_errors_unwidened`` keeps the sandwich errors
    timings : seconds per stage
    """

    finger: Finger
    names: list
    values: np.ndarray
    std_errors: np.ndarray
    method: str
    condition_number: float
    residual_rms: np.ndarray
    poorly_excited: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    start: Optional["IdentificationResult"] = None
    timings: dict = field(default_factory=dict)
    excitation: Optional[np.ndarray] = None
    samples: int = 0
    source: Optional[str] = None
    sensor: Optional[SensorChain] = None
    sensor_std_errors: dict = field(default_factory=dict)
    sensor_estimated: bool = False
    #: the chain was estimated because the timing check fired for the assumed one (identify's
    #: default); the assumed chain's fit is then ``assumed_fit``
    sensor_estimated_automatically: bool = False
    assumed_fit: Optional["IdentificationResult"] = None
    sensor_fits: list = field(default_factory=list)
    #: when estimated, (chain description, Vuong V, counted) of every other shape: counted
    #: ones (not significantly worse) widen the errors by their spread (softgrip.finger.chain_shape)
    sensor_shapes: list = field(default_factory=list)
    timing: Optional[TimingCheck] = None
    std_errors_unwidened: Optional[np.ndarray] = None

    def value(self, name: str) -> float:
        return float(self.values[self.names.index(name)])

    def std_error(self, name: str) -> float:
        return float(self.std_errors[self.names.index(name)])

    def to_dict(self) -> dict[str, Any]:
        """Parameter file content (docs/conventions.md section 5): model parameters in SI units with
        per-parameter standard errors and a summary of the identification."""
        n = self.finger.n
        d: dict[str, Any] = dict(self.finger.to_dict())
        d["std_errors"] = {k: self.std_errors[j * n:(j + 1) * n].tolist()
                           for j, k in enumerate(PARAMETER_KINDS)}
        d["identification"] = {
            "method": self.method,
            "log": self.source,
            "samples": self.samples,
            "condition_number": self.condition_number,
            "residual_rms": self.residual_rms.tolist(),
            "residual_units": "rad" if self.method == "output-error" else "N m",
            "excitation": None if self.excitation is None else self.excitation.tolist(),
            "poorly_excited": list(self.poorly_excited),
            "warnings": list(self.warnings),
            "sensor": None if self.sensor is None else {
                **self.sensor.to_dict(), "estimated": self.sensor_estimated,
                "estimated_because": ("the timing check fired for the assumed chain"
                                      if self.sensor_estimated_automatically else None),
                "std_errors": dict(self.sensor_std_errors)},
            "timing_check": None if self.timing is None else self.timing.to_dict(),
            "units": {"lengths": "m", "masses": "kg", **_UNITS, "gravity": "m/s^2"},
        }
        return d

    def table(self) -> list[tuple[str, str, float, float]]:
        """Rows (name, unit, value, standard error)."""
        n = self.finger.n
        return [(self.names[j * n + i], _UNITS[k], float(self.values[j * n + i]),
                 float(self.std_errors[j * n + i]))
                for j, k in enumerate(PARAMETER_KINDS) for i in range(n)]


# ---- parameter files -----------------------------------------------------------------------

_FINGER_KEYS = ("lengths", "masses", "stiffness", "damping", "alpha", "gravity")
_PARAM_FILE_KEYS = set(_FINGER_KEYS) | {"std_errors", "identification", "units", "validation"}


def load_parameters(path: Union[str, Path], require_dynamics: bool = True) -> tuple[Finger, dict]:
    """Read a parameter JSON file; returns (Finger, the whole dict).

    With ``require_dynamics=False`` only lengths and masses are needed (a file of *known*
    parameters for :func:`identify`); missing K, D, alpha are set to 0 there, because
    :func:`identify` estimates them and reads only lengths, masses and gravity from the file.
    Unknown keys are refused with their name.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as exc:
        raise ValueError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object of parameters")
    unknown = sorted(set(data) - _PARAM_FILE_KEYS)
    if unknown:
        raise ValueError(f"{path}: unknown key(s) {unknown}; expected some of {sorted(_PARAM_FILE_KEYS)}")
    for key in ("lengths", "masses") + (("stiffness", "damping", "alpha") if require_dynamics else ()):
        if key not in data:
            raise ValueError(f"{path}: missing key '{key}'")
    params = {k: data[k] for k in _FINGER_KEYS if k in data}
    n = len(params["lengths"])
    for k in ("stiffness", "damping", "alpha"):
        params.setdefault(k, [0.0] * n)
    try:
        return Finger.from_dict(params), data
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


def save_parameters(result: IdentificationResult, path: Union[str, Path]) -> Path:
    """Write the parameter file atomically (nothing is left half-written)."""
    return atomic_write_text(path, json.dumps(result.to_dict(), indent=2) + "\n")


def known_finger(n: int, known: Union[None, Finger, dict] = None) -> Finger:
    """The measured part of the model: a Finger, a dict, or None (the thesis finger's
    lengths, masses and gravity, Table 3.2; n must be 2 then)."""
    if known is None:
        if n != 2:
            raise ValueError(f"a {n}-segment log needs the known lengths and masses (--params)")
        return Finger(**THESIS_PARAMETERS)
    if isinstance(known, dict):
        d = dict(known)
        m = len(d.get("lengths", []))
        for k in ("stiffness", "damping", "alpha"):
            d.setdefault(k, [0.0] * m)
        known = Finger.from_dict({k: d[k] for k in _FINGER_KEYS if k in d})
    if known.n != n:
        raise ValueError(f"the log has {n} segments, the known parameters {known.n}")
    return known


# ---- equation error ------------------------------------------------------------------------


def _smooth(log: RigLog, window: float, cutoff: Optional[float],
            sensor: Optional[SensorChain] = None):
    dt = log.dt
    w = max(5, int(round(window / dt)) | 1)
    if w >= len(log):
        raise ValueError(f"{log.source or 'log'}: {len(log)} samples are too few for a "
                         f"{window} s smoothing window")
    y = log.q
    chain = sensor if sensor is not None else SensorChain(cutoff=cutoff or None)
    p = chain.apply(log.p, dt)  # the same delay and filter as the flex channel
    kw = dict(window_length=w, polyorder=3, axis=0, mode="interp")
    q = signal.savgol_filter(y, deriv=0, **kw)
    dq = signal.savgol_filter(y, deriv=1, delta=dt, **kw)
    ddq = signal.savgol_filter(y, deriv=2, delta=dt, **kw)
    ps = signal.savgol_filter(p, deriv=0, **kw)
    cut = slice(w, len(log) - w)  # edges of a Savitzky-Golay fit are poor
    return q[cut], dq[cut], ddq[cut], ps[cut], w


def equation_error(log: RigLog, known=None, window: float = 0.05,
                   cutoff: Optional[float] = 30.0, blocks: int = 20,
                   sensor: Optional[SensorChain] = None) -> IdentificationResult:
    """Linear least squares of eqs. (3-21)-(3-24) per segment.

    Parameters
    ----------
    log : RigLog (t, p_i, q_i)
    known : Finger/dict with the measured lengths, masses, gravity (None: thesis finger)
    window : Savitzky-Golay window [s] (cubic) for angles, rates and accelerations
    cutoff : flex sensor low-pass [Hz] the pressures are filtered with (None: none)
    sensor : the whole sensor chain instead of ``cutoff`` (:class:`softgrip.finger.sensor.SensorChain`)
    """
    t0 = time.perf_counter()
    n = log.n
    base = known_finger(n, known)
    chain = sensor if sensor is not None else SensorChain(cutoff=cutoff or None)
    q, dq, ddq, ps, _ = _smooth(log, window, None, chain)
    Y = _core.stacked_regressor(base, q, dq, ddq)  # (k*n, 3n)
    k = q.shape[0]
    known_part = (Y[:, :n] @ base.masses).reshape(k, n)  # M ddq + C dq + G
    theta = np.zeros((3, n))
    se = np.zeros((3, n))
    exc = np.zeros((3, n))
    rms = np.zeros(n)
    sv = []
    for i in range(n):
        A = np.column_stack([q[:, i], dq[:, i], -ps[:, i]])
        b = -known_part[:, i]
        scale = np.linalg.norm(A, axis=0)
        scale[scale == 0] = 1.0
        x, *_ = np.linalg.lstsq(A / scale, b, rcond=None)
        x /= scale
        e = A @ x - b
        cov = spectral_covariance(A[:, None, :], e[:, None], dt=log.dt)
        theta[:, i] = x
        se[:, i] = np.sqrt(np.maximum(np.diag(cov), 0.0))
        exc[:, i] = excitation_levels(A, x, b)
        rms[i] = math.sqrt(float(np.mean(e ** 2)))
        sv.extend(np.linalg.svd(A / scale, compute_uv=False))
    cond = float(max(sv) / max(min(sv), 1e-300))
    res = _result(base, theta.reshape(-1), se.reshape(-1), "equation-error", cond, rms, k, log,
                  exc.reshape(-1))
    res.sensor = chain
    res.timings["equation_error"] = time.perf_counter() - t0
    return res


def excitation_levels(J: np.ndarray, values: np.ndarray, output: np.ndarray) -> np.ndarray:
    """See :attr:`IdentificationResult.excitation`; J (rows, p), output (rows,)."""
    Hi = np.linalg.pinv(J.T @ J)
    spread = float(np.sqrt(np.mean((output - output.mean()) ** 2))) or 1.0
    d = np.sqrt(np.maximum(np.diag(Hi), 1e-300))
    return np.abs(values) / d / math.sqrt(J.shape[0]) / spread


def _result(base: Finger, values, se, method, cond, rms, samples, log,
            excitation=None) -> IdentificationResult:
    n = base.n
    names = [f"{_SYMBOL[k]}_{i + 1}" for k in PARAMETER_KINDS for i in range(n)]
    v = np.asarray(values, dtype=float)
    finger = base.replace(stiffness=np.maximum(v[:n], 0.0).tolist(),
                          damping=np.maximum(v[n:2 * n], 0.0).tolist(),
                          alpha=np.maximum(v[2 * n:], 0.0).tolist())
    res = IdentificationResult(finger, names, v, np.asarray(se, dtype=float), method, cond,
                               np.asarray(rms, dtype=float), samples=samples, source=log.source,
                               excitation=None if excitation is None else np.asarray(excitation))
    for j, name in enumerate(names):
        rse = se[j] / abs(v[j]) if v[j] != 0 else math.inf
        level = math.inf if excitation is None else float(excitation[j])
        if not (rse <= POOR_EXCITATION_RSE and level >= POOR_EXCITATION_LEVEL):
            res.poorly_excited.append(name)
            res.warnings.append(
                f"{name} is poorly excited by this log (relative standard error {100 * rse:.1f} %,"
                f" excitation {100 * level:.2f} % of the output variation); its value is not "
                f"reliable: use a richer protocol (e.g. softgrip rig-sim --protocol multisine)")
    if cond > 1e4:
        res.warnings.append(f"the regressor is ill-conditioned (condition number {cond:.3g})")
    return res


# ---- output error ----------------------------------------------------------------------------


def denoise_pressure(p: np.ndarray, threshold: float = 6.0) -> np.ndarray:
    """Zero-phase spectral denoising of measured pressures (k, n) [bar].

    Output error driven by *noisy* inputs is biased: the noise's path through the model
    depends on the parameters (more damping filters it more), so D, K and alpha come out too
    large, by several standard errors on long logs. The noise that matters lies inside the
    finger's own bandwidth (a few Hz), so a plain low-pass cannot remove it. The chamber
    pressure, however, is a smooth, low-dimensional signal (a ramp, a few sines) while the
    sensor noise is white: per FFT bin of the whole record (after removing the straight line
    between the end points, so the record is periodic), keep the Wiener gain 1 - N/P where the
    power P exceeds c times the white-noise floor N (estimated from the median power in the
    top fifth of the band), and zero elsewhere, with c = max(threshold, ln(bins)): a
    noise-only bin passes with probability exp(-c), about one in the whole record, so almost
    all of the noise goes while every component of the signal that stands out of it stays.
    """
    return _denoise(p, threshold)[0]


def _denoise(p: np.ndarray, threshold: float = 6.0):
    """(denoised p, per-bin gain (bins, n), white-noise std per channel [bar])."""
    p = np.asarray(p, dtype=float)
    k = p.shape[0]
    if k < 64:
        return p.copy(), None, np.zeros(p.shape[1])
    # The straight line between the ends (each end from a local linear fit over 50 samples,
    # not the single noisy sample) makes the record periodic without leakage.
    m = min(50, k // 8)
    s = np.arange(m)
    c0 = np.polyfit(s, p[:m], 1)
    c1 = np.polyfit(s, p[-m:], 1)
    start, end = c0[1], c1[0] * (m - 1) + c1[1]
    u = np.linspace(0.0, 1.0, k)[:, None]
    line = start[None, :] + u * (end - start)[None, :]
    X = np.fft.rfft(p - line, axis=0)
    P = np.abs(X) ** 2
    # Mean noise power per bin: the median of an exponential distribution is ln 2 its mean.
    floor = np.median(P[int(0.8 * P.shape[0]):], axis=0) / np.log(2.0)
    # A noise-only bin passes with probability exp(-c): c = ln(bins) lets ~1 through in all.
    c = max(threshold, math.log(P.shape[0]))
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.where(P > c * floor, 1.0 - floor / P, 0.0)
    gain[0] = 1.0  # the mean
    sigma = np.sqrt(floor / k)  # E|X_j|^2 = k sigma^2 for white noise
    return np.fft.irfft(X * gain, n=k, axis=0) + line, gain, sigma


def _input_noise_covariance(simulate, theta, p, gain, sigma, J, mask, draws=5, seed=0):
    """Covariance of the parameters due to the pressure noise the denoising keeps.

    The noise left in the denoised pressures lies where the signal is (low frequencies), so
    its effect on the fit is slow and correlated over the whole log; the residual-based
    estimate misses most of it. Linearised Monte Carlo: synthetic white noise of the measured
    level through the same spectral gain, its effect on the simulated angles, mapped to the
    parameters by the Gauss-Newton step -H^-1 J^T dy.
    """
    if gain is None or not np.any(sigma > 0):
        return np.zeros((theta.size, theta.size))
    rng = np.random.default_rng(seed)
    k, n = p.shape
    J2 = J.reshape(-1, theta.size)
    Hi = np.linalg.pinv(J2.T @ J2)
    base = simulate(theta, p)[mask]
    steps = []
    for _ in range(draws):
        w = rng.normal(size=(k, n)) * sigma[None, :]
        r = np.fft.irfft(np.fft.rfft(w, axis=0) * gain, n=k, axis=0)
        dy = (simulate(theta, p + r)[mask] - base).reshape(-1)
        steps.append(-Hi @ (J2.T @ dy))
    D = np.array(steps)
    return D.T @ D / draws


def sensor_candidates(family: Optional[str] = None, order: Optional[int] = None) -> list:
    """Chain shapes compared when the sensor chain is estimated: first order, and each family
    at orders 2..4 (their amplitude and phase differ beyond the common low-frequency delay),
    restricted to a ``family`` and/or ``order`` when given."""
    shapes = [("rc", 1)] + [(f, k) for k in range(2, MAX_ORDER + 1) for f in FAMILIES]
    out = [SensorChain(order=k, family=f) for f, k in shapes
           if (family is None or f == family or k == 1) and (order is None or k == order)]
    if family is not None and order == 1:
        out = [SensorChain(order=1, family="rc")]
    return out


def _physical_start(values: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """x >= 0 and its scales from a start's K, D, alpha; a poorly excited or negative damping
    becomes a physical guess."""
    x = values.copy()
    sc = np.abs(x).copy()
    for i in range(n):
        if not x[n + i] > 0:
            x[n + i] = 0.04 * max(x[i], 1e-6)  # D/K of 40 ms
        sc[n + i] = max(sc[n + i], x[n + i])
    sc[sc == 0] = 1.0
    return np.maximum(x, 1e-9), sc


def _rms(fit) -> float:
    return float(np.sqrt(np.mean(fit.r ** 2)))


class _OutputErrorFit:
    """What the steps of one output-error identification share: the log's (denoised)
    pressures and readings, the model's known part, the simulations (cached for the log's
    pressures, so a chain parameter's Jacobian column costs only the filtering) and one
    Gauss-Newton fit. x = [K, D, alpha] (+ [tau, delay] when the chain is estimated)."""

    def __init__(self, log: RigLog, base: Finger, skip: float, denoise: bool, workers: Optional[int],
                 fine_substeps: int, max_iterations: int, estimate_sensor: bool):
        self.log, self.base, self.n, self.m, self.dt = log, base, log.n, 3 * log.n, log.dt
        if denoise:
            p, self.gain, self.sigma = _denoise(log.p)
            self.p = np.ascontiguousarray(p)
        else:
            self.p, self.gain, self.sigma = np.ascontiguousarray(log.p), None, np.zeros(log.n)
        self.y = log.q
        # Initial state from a local cubic fit (zero phase) of the first readings.
        w = max(5, int(round(0.05 / self.dt)) | 1)
        self.ys = signal.savgol_filter(self.y[: 4 * w], w, 3, axis=0, mode="interp")
        self.dys = signal.savgol_filter(self.y[: 4 * w], w, 3, deriv=1, delta=self.dt, axis=0, mode="interp")
        self.mask = (log.t - log.t[0]) >= skip
        self.lengths, self.masses, self.gravity = base.lengths, base.masses, base.gravity
        self.workers = max(1, min(4, os.cpu_count() or 1)) if workers is None else workers
        self.fine_substeps, self.max_iterations = fine_substeps, max_iterations
        self.estimate_sensor = estimate_sensor
        self.full_scale: Optional[np.ndarray] = None
        self._cache: dict = {}
        self._lock = threading.Lock()

    def start_state(self, chain):
        # The reading lags the angle by the chain's delay: undo it (first order in the rate).
        return self.ys[0] + chain.group_delay(self.dt) * self.dys[0], self.dys[0].copy()

    def model(self, theta):
        n, m = self.n, self.m
        return _core.Finger(self.lengths, self.masses, theta[:n], theta[n:2 * n], theta[2 * n:m], self.gravity)

    def angles(self, theta, q0, dq0, pressure, substeps):
        """Simulated angles; cached for the log's pressures."""
        key = None if pressure is not None else (theta[:self.m].tobytes(), q0.tobytes(), substeps)
        with self._lock:
            q = self._cache.get(key) if key else None
        if q is None:
            q = _core.simulate_sampled(self.model(theta), q0, dq0, self.p if pressure is None else pressure,
                                       self.dt, substeps)
            if key:
                with self._lock:
                    self._cache[key] = q
                    # A Jacobian needs its p simulations and the base one: more entries
                    # only hold memory
                    while len(self._cache) > 12:
                        self._cache.pop(next(iter(self._cache)))
        return q

    def problem(self, shape, q0, dq0):
        """(chain of x, reading of x) for a chain shape."""
        m = self.m

        def chain_of(x):
            return shape.with_time_constant(x[m], x[m + 1]) if self.estimate_sensor else shape

        def reading(x, pressure=None, substeps=1):
            return chain_of(x).apply(self.angles(x, q0, dq0, pressure, substeps), self.dt, q0, dq0)

        return chain_of, reading

    def filtered(self, shape, x, q0, dq0):
        """The residual of shape's chain at x (corner and delay from x) on the cached simulation."""
        m = self.m
        return shape.with_time_constant(x[m], x[m + 1]).apply(
            self.angles(x, q0, dq0, None, 1), self.dt, q0, dq0)[self.mask] - self.y[self.mask]

    def fit(self, shape, x_start, q0, dq0, free=slice(None), project=None):
        """Gauss-Newton over the parameters ``free`` of x (the others held; with ``project``,
        the residual's part they would explain to first order removed)."""
        _, reading = self.problem(shape, q0, dq0)
        held = x_start.copy()

        def residual(xv, level):
            full = held.copy()
            full[free] = xv
            r = (reading(full, substeps=level) - self.y)[self.mask]
            return r if project is None else project(r)

        lm = _gauss_newton(residual, x_start[free], self.full_scale[free], fine_level=self.fine_substeps,
                           iterations=self.max_iterations * (2 if self.estimate_sensor else 1),
                           workers=self.workers)
        full = held.copy()
        full[free] = lm.x
        lm.x = full
        return lm


def _start_from_assumed_fit(of: _OutputErrorFit, shape, x0, q0, dq0, from_fit, tau0, d0):
    """A start from the assumed chain's fit: K, D, alpha moved by what its timing check says
    modelling the extra delay would do, the chain lengthened by it."""
    m = of.m
    extra = float(np.mean(from_fit.timing.delay))
    x0[:m] = np.maximum(from_fit.values + from_fit.timing.parameter_shift[:m], 1e-9)
    x0[m + 1] = max(d0 + extra, 1e-6)
    x0[m] = max(tau0 + min(d0 + extra, 0.0), 1e-4)  # a faster chain: less filter
    pre = of.fit(shape, x0, q0, dq0, free=slice(m, m + 2))
    return pre, shape.with_time_constant(pre.x[m], pre.x[m + 1])


def _start_near_the_chain(of: _OutputErrorFit, shape, x0, q0, dq0):
    """A start near the chain: its corner and delay from a few corners with the
    equation-error K, D, alpha held (cheap: one simulation, cached), then equation error
    again through that chain (its bias follows the chain's delay)."""
    m = of.m
    pre = None
    for fc in (10.0, 25.0, 60.0):
        xs = x0.copy()
        xs[m], xs[m + 1] = 1.0 / (2 * math.pi * fc), 1e-6
        c = of.fit(shape, xs, q0, dq0, free=slice(m, m + 2))
        pre = c if pre is None or _rms(c) < _rms(pre) else pre
    chain1 = shape.with_time_constant(pre.x[m], pre.x[m + 1])
    ee1 = equation_error(of.log, of.base, sensor=chain1)
    pre.x = np.r_[_physical_start(ee1.values, of.n)[0], pre.x[m:m + 2]]
    return pre, chain1


def _screen_shape(of: _OutputErrorFit, cand, lm, q0, dq0, project, total):
    """Another shape's corner and delay with K, D, alpha held but the part of the residual
    their refit would explain removed; (fit with K, D, alpha refitted to first order, the
    shape as a nuisance alternative)."""
    m, dt = of.m, of.dt
    # The log pins the low-frequency delay, not how it splits between the filter and the
    # pure delay: start from the best of a few splits (each one filtering of the cached
    # simulation), then fit corner and delay.
    unit = cand.with_time_constant(1e-3, 0.0).group_delay(dt) / 1e-3  # delay per tau
    starts = []
    for share in (1.0, 0.8, 0.6, 0.4, 0.2):
        xc = lm.x.copy()
        xc[m] = max(share * total / unit, 1e-4) if unit > 0 else lm.x[m]
        xc[m + 1] = max(total - cand.with_time_constant(xc[m], 0.0).group_delay(dt), 1e-6)
        rc = project(of.filtered(cand, xc, q0, dq0))
        starts.append((float(np.sum(rc ** 2)), share, xc))
    xc = min(starts, key=lambda e: e[0])[2]
    c_fit = of.fit(cand, xc, q0, dq0, free=slice(m, m + 2), project=project)
    raw = of.filtered(cand, c_fit.x, q0, dq0)
    held_x = c_fit.x.copy()
    # its K, D, alpha refitted to first order: the joint refit's start
    c_fit.x[:m] -= np.linalg.lstsq(lm.J[..., :m].reshape(-1, m), raw.reshape(-1), rcond=None)[0]
    desc = cand.with_time_constant(c_fit.x[m], c_fit.x[m + 1]).describe()
    return c_fit, ShapeAlternative(desc, held_x, raw)


def _fit_with_sensor(of: _OutputErrorFit, chain0, x0, scale, from_fit, candidates):
    """K, D, alpha with the chain's corner and delay, its order and family chosen by
    comparing fits: (shape, fit, start state, fits compared, the shapes as alternatives)."""
    m = of.m
    tau0, d0 = chain0.time_constant, chain0.delay
    x0 = np.r_[x0, max(tau0, 1e-4), max(d0, 1e-6)]
    of.full_scale = np.r_[scale, max(tau0, 1e-3), 1e-3]
    q0, dq0 = of.start_state(chain0)
    shape = chain0 if chain0.b is None else SensorChain()
    if from_fit is not None and from_fit.timing is not None:
        pre, chain1 = _start_from_assumed_fit(of, shape, x0, q0, dq0, from_fit, tau0, d0)
    else:
        pre, chain1 = _start_near_the_chain(of, shape, x0, q0, dq0)
    q0, dq0 = of.start_state(chain1)
    lm = of.fit(shape, pre.x, q0, dq0)
    fits = [(shape.with_time_constant(lm.x[m], lm.x[m + 1]).describe(), _rms(lm))]
    # Order and family: fit each other shape's corner and delay with K, D, alpha held (cheap:
    # the simulations are cached) but the residual's part that refitting them would explain
    # removed (to first order, with this fit's Jacobian: without it the held K, D, alpha of
    # this shape pull the others' corner and delay off), then refit all jointly for the best.
    Q = np.linalg.qr(lm.J[..., :m].reshape(-1, m))[0]

    def project(r):
        flat = r.reshape(-1)
        return (flat - Q @ (Q.T @ flat)).reshape(r.shape)

    total = shape.with_time_constant(lm.x[m], lm.x[m + 1]).group_delay(of.dt)
    screened, alternatives = [], []
    for cand in (candidates if candidates is not None else sensor_candidates()):
        if (cand.family, cand.order) == (shape.family, shape.order):
            continue
        c_fit, alternative = _screen_shape(of, cand, lm, q0, dq0, project, total)
        screened.append((_rms(c_fit), cand, c_fit))
        fits.append((alternative.description + " (corner and delay; K, D, alpha to first order)", _rms(c_fit)))
        alternatives.append((cand, alternative))
    screened.sort(key=lambda e: e[0])
    if screened and screened[0][0] < _rms(lm):
        cand, c_fit = screened[0][1], screened[0][2]
        q0c, dq0c = of.start_state(cand.with_time_constant(c_fit.x[m], c_fit.x[m + 1]))
        lm_c = of.fit(cand, c_fit.x, q0c, dq0c)
        fits.append((cand.with_time_constant(lm_c.x[m], lm_c.x[m + 1]).describe(), _rms(lm_c)))
        if _rms(lm_c) < _rms(lm):
            alternatives = [a for a in alternatives if a[0] != cand] + [(shape, ShapeAlternative(
                shape.with_time_constant(lm.x[m], lm.x[m + 1]).describe(), lm.x, lm.r))]
            shape, lm, q0, dq0 = cand, lm_c, q0c, dq0c
    return shape, lm, q0, dq0, fits, alternatives


def _output_error_result(of: _OutputErrorFit, start, shape, lm, q0, dq0, fits, alternatives,
                         check: bool, delay_prior: Optional[float]) -> IdentificationResult:
    """The fit's result: standard errors (correlated residuals, input noise, and the spread
    over the chain shapes the log cannot tell apart), the timing check, the warnings."""
    m, dt, mask = of.m, of.dt, of.mask
    chain_of, reading = of.problem(shape, q0, dq0)
    x, r, J = lm.x, lm.r, lm.J
    chain = chain_of(x)
    cov = spectral_covariance(J, r, dt=dt)
    cov += _input_noise_covariance(
        lambda th, pr: reading(th, np.ascontiguousarray(pr)), x, of.p, of.gain, of.sigma, J, mask)
    shapes = []
    if of.estimate_sensor and alternatives:
        # The errors so far are conditional on the shape kept: add the spread over the
        # shapes the log cannot tell apart from it (softgrip.finger.chain_shape).
        spread, shapes = shape_variance(J, r, x, [a for _, a in alternatives])
        cov[np.diag_indices_from(cov)] += spread
    se_all = np.sqrt(np.maximum(np.diag(cov), 0.0))
    rms_ch = np.sqrt((r ** 2).mean(axis=0))
    exc = excitation_levels(J.reshape(-1, x.size), x, of.y[mask].reshape(-1))
    res = _result(of.base, x[:m], se_all[:m], "output-error", start.condition_number, rms_ch,
                  r.shape[0], of.log, exc[:m])
    res.start = start
    res.sensor = chain
    res.sensor_estimated = bool(of.estimate_sensor)
    res.sensor_fits = fits
    res.sensor_shapes = [(d, v, c) for d, v, c, _ in shapes]
    if of.estimate_sensor:
        tau, se_tau = x[m], se_all[m]
        res.sensor_std_errors = {
            "cutoff": float(se_tau / (2 * math.pi * tau ** 2)) if chain.cutoff else None,
            "delay": float(se_all[m + 1])}
    if check:
        rate = np.gradient(reading(x, substeps=2 if lm.fine else 1), dt, axis=0)[mask]
        res.timing = timing_check(J, r, rate, dt, prior=None if of.estimate_sensor else delay_prior)
        _apply_timing_check(res, m)
    if not lm.converged:
        res.warnings.append(f"output-error refinement did not converge: {lm.message}")
    return res


def output_error(log: RigLog, start: IdentificationResult, cutoff: Optional[float] = 30.0,
                 skip: float = 0.2, blocks: int = 20, max_iterations: int = 10,
                 fine_substeps: int = 2, denoise: bool = True,
                 workers: Optional[int] = None, sensor: Optional[SensorChain] = None,
                 estimate_sensor: bool = False, candidates: Optional[list] = None,
                 check: bool = True, delay_prior: Optional[float] = None,
                 from_fit: Optional[IdentificationResult] = None) -> IdentificationResult:
    """Refine K, D, alpha so that the simulated sensor angles match the measured ones.

    Parameters
    ----------
    start : an equation-error result (its known part is kept)
    cutoff : flex sensor low-pass [Hz] applied to the simulated angles (when ``sensor`` and
        ``start.sensor`` are None)
    sensor : the sensor chain of the model (:class:`softgrip.finger.sensor.SensorChain`); with
        ``estimate_sensor`` the starting guess of the estimated one
    estimate_sensor : also estimate the chain's corner and delay (two more output-error
        parameters, shared by all flex channels) and choose its order and family among
        ``candidates`` (default :func:`sensor_candidates`) by comparing fits
    check : run the timing misspecification check (:func:`softgrip.finger.residual_checks.timing_check`)
        and widen the standard errors when it fires
    from_fit : with ``estimate_sensor``, the assumed chain's output-error fit to start from
        (its values corrected by its timing check) instead of equation error
    delay_prior : the uncertainty [s] of the chain's delay when it is assumed, not known (see
        :data:`ASSUMED_CHAIN_DELAY_SD`): when the check stays quiet the standard errors are
        widened by what the log leaves open of that delay (None: the chain is known)
    skip : seconds excluded at the start (the simulation starts from the first reading)
    denoise : drive the model by spectrally denoised pressures (:func:`denoise_pressure`)
    workers : threads for the Jacobian's simulations (default: the CPU count, at most 4)
    """
    t0 = time.perf_counter()
    of = _OutputErrorFit(log, start.finger, skip, denoise, workers, fine_substeps, max_iterations,
                         estimate_sensor)
    chain0 = sensor or start.sensor or SensorChain(cutoff=cutoff or None)
    x0, scale = _physical_start(start.values, log.n)
    if estimate_sensor:
        shape, lm, q0, dq0, fits, alternatives = _fit_with_sensor(of, chain0, x0, scale, from_fit, candidates)
    else:
        of.full_scale, shape, fits, alternatives = scale, chain0, [], []
        q0, dq0 = of.start_state(chain0)
        # Coarse iterations with one ROS2 step per sample, then polish with two: the
        # integrator's own error (~4e-5 rad on fast data, second order) would otherwise bias
        # D by ~0.1 %.
        lm = of.fit(shape, x0, q0, dq0)
    res = _output_error_result(of, start, shape, lm, q0, dq0, fits, alternatives, check, delay_prior)
    res.timings = dict(start.timings)
    res.timings["output_error"] = time.perf_counter() - t0
    res.timings["output_error_simulations"] = int(lm.nfev)
    res.timings["output_error_fine_simulator"] = bool(lm.fine)
    return res


def _apply_timing_check(res: IdentificationResult, m: int) -> None:
    """When the residuals carry the timing-error signature, warn and widen every standard
    error by the parameter change that modelling the extra delay would cause (the bias the
    mismatch implies), so that the truth stays within the reported errors."""
    tc = res.timing
    if tc is not None and not tc.fired and tc.prior_variance is not None:
        # Quiet, but the chain was only assumed: what the log leaves open of its delay.
        res.std_errors_unwidened = res.std_errors.copy()
        res.std_errors = np.sqrt(res.std_errors ** 2 + tc.prior_variance[:m])
        return
    if tc is None or not tc.fired:
        return
    shift = tc.parameter_shift[:m]
    res.std_errors_unwidened = res.std_errors.copy()
    res.std_errors = np.sqrt(res.std_errors ** 2 + shift ** 2)
    worst = int(np.argmax(np.abs(tc.z)))
    res.warnings.append(
        "the residuals correlate with the rate of the simulated angle (the signature of a "
        f"timing error): segment {worst + 1}'s reading looks {1e3 * tc.delay[worst]:+.2f} "
        f"± {1e3 * tc.std_error[worst]:.2f} ms later than the sensor model says (z = "
        f"{tc.z[worst]:.1f}); K, D, alpha may be biased, their standard errors are widened "
        "by that bias (up to "
        f"{np.max(res.std_errors / np.maximum(res.std_errors_unwidened, 1e-300)):.1f}x); "
        "give the right chain (--sensor-order/--sensor-cutoff/--sensor-delay) or estimate it "
        "(--estimate-sensor)")


def identify(log: Union[RigLog, str, Path], known=None, refine: bool = True,
             cutoff: Optional[float] = 30.0, window: float = 0.05,
             sensor: Optional[SensorChain] = None, estimate_sensor: Optional[bool] = None,
             candidates: Optional[list] = None, check: bool = True) -> IdentificationResult:
    """Identify K, D, alpha per segment from a rig log: equation error, then (``refine``)
    output error. See the module docstring.

    ``sensor`` is the flex sensor chain of the model (default: first-order ``cutoff`` [Hz]
    low-pass, no delay). ``estimate_sensor``: True estimates its corner and delay and chooses
    its order among ``candidates`` (output error only); False keeps it; None (the default)
    keeps it unless the timing check fires on that fit, and then estimates it and fits again
    (``sensor_estimated_automatically``, a warning that says so, the first fit in
    ``assumed_fit``). ``check`` runs the timing misspecification check. With no ``sensor``
    and ``estimate_sensor`` None the chain is only assumed: if the check stays quiet, the
    standard errors also carry the part of its delay (prior :data:`ASSUMED_CHAIN_DELAY_SD`)
    the log cannot pin down (on a ramp, D's); a ``sensor`` given, or estimate_sensor=False,
    counts as known.

    Examples
    --------
    >>> import softgrip
    >>> from softgrip.finger.excitation import multisine, run_on_rig
    >>> rig = softgrip._core.VirtualRig(softgrip.Finger.thesis(), None, 1)
    >>> log = run_on_rig(rig, multisine(duration=10.0))
    >>> res = identify(log)
    >>> abs(res.value("K_1") / 0.068 - 1) < 0.02
    True
    """
    if not isinstance(log, RigLog):
        log = RigLog.read_csv(log)
    _check_sampling(log)
    chain = sensor if sensor is not None else SensorChain(cutoff=cutoff or None)
    if estimate_sensor and not refine:
        raise ValueError("estimating the sensor chain needs the output-error refinement "
                         "(drop --no-refine)")
    ee = equation_error(log, known, window=window, sensor=chain)
    if not refine:
        return ee
    res = output_error(log, ee, sensor=chain, estimate_sensor=bool(estimate_sensor),
                       candidates=candidates, check=check,
                       delay_prior=(ASSUMED_CHAIN_DELAY_SD if estimate_sensor is None and sensor is None
                                    else None))
    if estimate_sensor is not None or not (check and res.timing is not None and res.timing.fired):
        return res
    # The assumed chain does not fit the log's timing: a wide interval around a biased value.
    again = output_error(log, ee, sensor=chain, estimate_sensor=True, candidates=candidates,
                         check=check, from_fit=res)
    again.sensor_estimated_automatically = True
    again.assumed_fit = res
    again.warnings.insert(0, f"the timing check fired for the assumed sensor chain ({chain.describe()}): "
                             "the chain was estimated and the fit redone (--no-estimate-sensor keeps it)")
    return again


def _check_sampling(log: RigLog) -> None:
    if len(log) < 100:
        raise ValueError(f"{log.source or 'log'}: only {len(log)} samples; identification needs "
                         "at least 100")
    d = np.diff(log.t)
    if d.max() > 1.5 * np.median(d) or d.min() < 0.5 * np.median(d):
        raise ValueError(f"{log.source or 'log'}: irregular sampling (periods {d.min():.3g} to "
                         f"{d.max():.3g} s); identification needs a fixed period")
