"""The flex sensor chain as part of the model: what turns the finger's bending angle into the
logged reading.

A chain is a pure delay (ADC timing, transport) followed by a low-pass of some order, as a
discrete filter at the log's sample period:

- ``family="rc"``: ``order`` identical first-order sections at ``cutoff``, each discretised
  exactly like the virtual rig samples them, y_k = y_{k-1} + a (x_k - y_{k-1}),
  a = 1 - exp(-2 pi f_c dt) (``_core.lowpass_coefficient``, the C++ definition). Order 1 at 30 Hz is the thesis amplifier's RC filter (default).
- ``family="butter"`` / ``"bessel"``: the analog Butterworth / Bessel (phase-normalised)
  low-pass of that order and corner, discretised with a first-order (triangle) hold, i.e.
  exactly for a linearly interpolated input, so that the corner moves the phase continuously
  and a very high corner tends to no filter at all.
- ``b``, ``a``: a known discrete filter given by its coefficients at the log's rate.

The delay is fractional: the chain sees x(t - delay), interpolated between samples by a
cubic (Catmull-Rom) spline, so that the simulated reading is a smooth function of the delay
(output-error estimation differentiates it).

The same chain serves every place the identification needs a sensor model: the simulated
reading of output error (:meth:`SensorChain.apply`), the equation-error prefilter of the
pressures, and the start-state correction (:meth:`SensorChain.group_delay`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace
from typing import Optional

import numpy as np
from scipy import signal

from .. import _core

__all__ = ["SensorChain", "FAMILIES", "MAX_ORDER", "MAX_DELAY", "MIN_CUTOFF", "THESIS_CHAIN"]

FAMILIES = ("rc", "butter", "bessel")
MAX_ORDER = 4
#: Lowest corner accepted [Hz] (besides 0 = no filter): a flex filter below the slowest
#: protocol line would hide the motion it measures; it also bounds the settling pre-roll.
MIN_CUTOFF = 0.5
#: Longest delay accepted [s]: beyond it the reading would lag by more than the thesis
#: protocols' fastest period (0.17 s), a wiring problem rather than a sensor chain.
MAX_DELAY = 0.1


@dataclass(frozen=True)
class SensorChain:
    """Delay [s] then a low-pass (``family``, ``order``, ``cutoff`` [Hz]; cutoff None or 0: no
    filter), or a discrete filter ``b``, ``a`` at the log rate. Validated on construction."""

    order: int = 1
    cutoff: Optional[float] = 30.0
    delay: float = 0.0
    family: str = "rc"
    b: Optional[tuple] = None
    a: Optional[tuple] = None

    def __post_init__(self):
        if self.b is not None or self.a is not None:
            if self.b is None or self.a is None:
                raise ValueError("sensor chain: coefficients need both b and a")
            b = tuple(float(v) for v in np.atleast_1d(self.b))
            a = tuple(float(v) for v in np.atleast_1d(self.a))
            if not (b and a and all(map(math.isfinite, b + a)) and a[0] != 0.0):
                raise ValueError("sensor chain: b, a must be finite with a[0] != 0")
            if len(a) > 1 and not np.all(np.abs(np.roots(a)) < 1.0):
                raise ValueError(f"sensor chain: a = {list(a)} is not a stable filter")
            if abs(sum(b) / sum(a) - 1.0) > 1e-6:
                raise ValueError(f"sensor chain: the filter b/a has DC gain {sum(b) / sum(a):.6g}, "
                                 "expected 1 (the reading is an angle)")
            object.__setattr__(self, "b", b)
            object.__setattr__(self, "a", a)
        else:
            if self.family not in FAMILIES:
                raise ValueError(f"sensor chain: family '{self.family}' unknown; expected one of "
                                 f"{list(FAMILIES)}")
            if isinstance(self.order, bool) or int(self.order) != self.order or not (
                    1 <= self.order <= MAX_ORDER):
                raise ValueError(f"sensor chain: order = {self.order} must be an integer in "
                                 f"[1, {MAX_ORDER}]")
            object.__setattr__(self, "order", int(self.order))
            if self.cutoff is not None and not (math.isfinite(self.cutoff) and (
                    self.cutoff == 0 or self.cutoff >= MIN_CUTOFF)):
                raise ValueError(f"sensor chain: cutoff = {self.cutoff} Hz must be 0 (no filter) "
                                 f"or finite and >= {MIN_CUTOFF} Hz")
            if self.cutoff == 0:
                object.__setattr__(self, "cutoff", None)
        if not (math.isfinite(self.delay) and 0.0 <= self.delay <= MAX_DELAY):
            raise ValueError(f"sensor chain: delay = {self.delay} s must be in [0, {MAX_DELAY}]")

    # ---- description -----------------------------------------------------------------------

    @property
    def filtered(self) -> bool:
        return self.b is not None or bool(self.cutoff)

    def describe(self) -> str:
        if self.b is not None:
            f = f"discrete filter b={list(self.b)}, a={list(self.a)}"
        elif not self.cutoff:
            f = "no filter"
        else:
            f = f"{self.family} order {self.order} at {self.cutoff:.4g} Hz"
        return f"{f}, delay {1e3 * self.delay:.3g} ms"

    def to_dict(self) -> dict:
        if self.b is not None:
            return {"b": list(self.b), "a": list(self.a), "delay": self.delay}
        return {"family": self.family, "order": self.order, "cutoff": self.cutoff,
                "delay": self.delay}

    def with_time_constant(self, tau: float, delay: float) -> "SensorChain":
        """This family and order with corner 1/(2 pi tau) (tau <= 0: no filter) and a delay;
        the parametrisation output error estimates (continuous at tau = 0)."""
        tau = min(tau, 1.0 / (2.0 * math.pi * MIN_CUTOFF))
        cutoff = 1.0 / (2.0 * math.pi * tau) if tau > 1e-9 else None
        return replace(self, cutoff=cutoff, delay=min(max(delay, 0.0), MAX_DELAY))

    @property
    def time_constant(self) -> float:
        """1/(2 pi cutoff) [s]; 0 without a filter."""
        return 1.0 / (2.0 * math.pi * self.cutoff) if self.cutoff else 0.0

    # ---- the discrete filter ------------------------------------------------------------------

    def coefficients(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(b, a) of the filter part at sample period dt [s] (DC gain 1)."""
        b, a = _coefficients(self, float(dt))  # cached: output error asks ~100 times per fit
        return b.copy(), a.copy()

    def _design(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        if self.b is not None:
            return np.asarray(self.b), np.asarray(self.a)
        if not self.cutoff:
            return np.array([1.0]), np.array([1.0])
        wc = 2.0 * math.pi * self.cutoff
        if self.family == "rc":
            g = _core.lowpass_coefficient(self.cutoff, dt)  # the C++ rig's own coefficient
            b, a = np.array([1.0]), np.array([1.0])
            for _ in range(self.order):
                b, a = np.convolve(b, [g]), np.convolve(a, [1.0, -(1.0 - g)])
            return b, a
        if self.family == "butter":
            z, p, k = signal.butter(self.order, wc, analog=True, output="zpk")
        else:
            z, p, k = signal.bessel(self.order, wc, analog=True, norm="phase", output="zpk")
        num, den = signal.zpk2tf(z, p, k)
        bd, ad, _ = signal.cont2discrete((num, den), dt, method="foh")
        bd = np.atleast_1d(np.squeeze(bd))
        ad = np.atleast_1d(np.squeeze(ad))
        bd = bd * (ad.sum() / bd.sum())  # exactly unit DC gain (round-off only)
        return bd, ad

    def group_delay(self, dt: float) -> float:
        """Low-frequency delay of the whole chain [s]: the pure delay plus the filter's group
        delay at DC (first moment of its impulse response). A slowly moving angle q(t) is
        read as about q(t - group_delay)."""
        b, a = self.coefficients(dt)
        # tau_g(0) = sum(k b_k)/sum(b_k) - sum(k a_k)/sum(a_k) samples.
        kb, ka = np.arange(b.size), np.arange(a.size)
        return self.delay + dt * (kb @ b / b.sum() - ka @ a / a.sum())

    def settling_time(self, dt: float) -> float:
        """Time [s] after which the filter's response to its start has decayed to round-off
        (36 time constants of its slowest pole: e^-36 ~ 2e-16, with room for the polynomial
        factor of repeated poles)."""
        return _settling_time(self, float(dt))

    def _settling(self, dt: float) -> float:
        b, a = _coefficients(self, dt)
        if a.size <= 1:
            return 0.0
        r = np.max(np.abs(np.roots(a)))
        return 36.0 * dt / max(-math.log(max(r, 1e-300)), 1e-12)

    # ---- applying it -------------------------------------------------------------------------

    def apply(self, x: np.ndarray, dt: float, x0=None, dx0=None) -> np.ndarray:
        """Readings of a signal x (k,) or (k, n) sampled every dt.

        Before the first sample the signal is taken as the straight line x0 + dx0 (t - t_0)
        (default: x[0], at rest); the chain has been running on it long enough to have
        settled. This is how a log that starts in motion is simulated consistently: the model
        state at t_0 and its rate define what the chain saw before."""
        x = np.asarray(x, dtype=float)
        one = x.ndim == 1
        X = x[:, None] if one else x
        k, n = X.shape
        x0 = X[0] if x0 is None else np.broadcast_to(np.asarray(x0, dtype=float), (n,))
        dx0 = np.zeros(n) if dx0 is None else np.broadcast_to(np.asarray(dx0, dtype=float), (n,))
        b, a = self.coefficients(dt)
        pre = int(math.ceil(self.delay / dt)) + 3 + int(math.ceil(self.settling_time(dt) / dt))
        s = np.arange(-pre, 0)[:, None] * dt
        ext = np.vstack([x0[None, :] + dx0[None, :] * s, X,
                         2 * X[-1:] - X[-2:-1] if k > 1 else X[-1:]])  # one sample beyond
        seen = _fractional_delay(ext, self.delay / dt)
        if a.size > 1 or b.size > 1:
            zi = signal.lfilter_zi(b, a)[:, None] * seen[0][None, :]
            seen, _ = signal.lfilter(b, a, seen, axis=0, zi=zi)
        y = seen[pre:pre + k]
        return y[:, 0] if one else y


@functools.lru_cache(maxsize=256)
def _coefficients(chain: SensorChain, dt: float) -> tuple[np.ndarray, np.ndarray]:
    return chain._design(dt)


@functools.lru_cache(maxsize=256)
def _settling_time(chain: SensorChain, dt: float) -> float:
    return chain._settling(dt)


def _fractional_delay(x: np.ndarray, D: float) -> np.ndarray:
    """x delayed by D >= 0 samples along axis 0 (Catmull-Rom spline; C1 in D). Samples before
    the start repeat x[0] (callers pad the history)."""
    if D == 0.0:
        return x.copy()  # what the spline gives at D = 0 (u = 1 below), without the padding
    m = int(math.floor(D))
    u = 1.0 - (D - m)  # read at position j - D = (j - m - 1) + u
    k = x.shape[0]
    pad = m + 3
    xp = np.vstack([np.repeat(x[:1], pad, axis=0), x, x[-1:]])
    j = np.arange(k) + pad - m - 1  # index of P0 in xp
    p_1, p0, p1, p2 = xp[j - 1], xp[j], xp[j + 1], xp[j + 2]
    if u == 1.0:
        return p1.copy()
    return p0 + u * (0.5 * (p1 - p_1) + u * ((p_1 - 2.5 * p0 + 2 * p1 - 0.5 * p2)
                                             + u * (-0.5 * p_1 + 1.5 * p0 - 1.5 * p1 + 0.5 * p2)))


#: The thesis amplifier: one RC section at 30 Hz, no delay (the virtual rig's default).
THESIS_CHAIN = SensorChain()
