"""A log generator that shares no code with softgrip's virtual rig or simulators.

Identification tests that only use softgrip's own virtual rig share its assumptions (its
integrator, its pneumatic lag, its first-order sensor filter) and can pass by construction.
This one is written independently:

- finger dynamics: the plain numpy model of ``numpy_model.py`` (closed-form M, C, G),
  integrated by scipy's ``solve_ivp`` (LSODA, tight tolerances) with dense output;
- excitation and pneumatics: its own smooth multisine command and the exact response of a
  first-order valve lag per chamber to it (closed form), so the ODE has no kinks;
- flex sensor chain: the angle read ``delay`` seconds late (exact, from the dense output),
  plus white noise, through a *digital* scipy Butterworth or Bessel filter of any order
  (``signal.butter``/``signal.bessel`` with ``fs``: bilinear transform, prewarped), then
  ADC quantisation;
- pressure sensor: chamber pressure + white noise.

The finger starts at rest in static equilibrium under the first command (the settled state
a rig log starts from).
"""

from __future__ import annotations

import math

from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize, signal

import numpy_model


@dataclass(frozen=True)
class IndependentFinger:
    lengths: tuple
    masses: tuple
    stiffness: tuple
    damping: tuple
    alpha: tuple
    valve_lag: tuple                   # chamber time constants [s]
    gravity: tuple = (0.0, 9.81)

    @property
    def truth(self) -> np.ndarray:
        return np.r_[self.stiffness, self.damping, self.alpha]

    def known(self) -> dict:
        return {"lengths": list(self.lengths), "masses": list(self.masses),
                "gravity": list(self.gravity)}


@dataclass(frozen=True)
class Chain:
    family: str = "butter"             # 'butter' or 'bessel' (digital, scipy)
    order: int = 1
    cutoff: float = 30.0               # [Hz]
    delay: float = 0.0                 # [s]
    noise: float = 0.003               # [rad] white, before the filter
    quantum: float = 0.0015            # [rad]


def _params(f: IndependentFinger):
    return (np.array(f.lengths), np.array(f.masses), np.array(f.stiffness),
            np.array(f.damping), np.array(f.alpha), np.array(f.gravity))


def _shape(q):
    """Tip and centre-of-mass functions of one PCC segment and their q-derivatives (unit
    length), as in numpy_model._funcs, in plain floats."""
    s, c = math.sin(q), math.cos(q)
    q2, q3, q4 = q * q, q ** 3, q ** 4
    tip = ((1 - c) / q, s / q)
    dtip = ((q * s - (1 - c)) / q2, (q * c - s) / q2)
    ddtip = ((q2 * c - 2 * q * s + 2 * (1 - c)) / q3, (-q2 * s - 2 * q * c + 2 * s) / q3)
    com = ((q - s) / q2, (1 - c) / q2)
    dcom = ((1 - c) / q2 - 2 * (q - s) / q3, s / q2 - 2 * (1 - c) / q3)
    ddcom = (s / q2 - 4 * (1 - c) / q3 + 6 * (q - s) / q4, c / q2 - 4 * s / q3 + 6 * (1 - c) / q4)
    return tip, dtip, ddtip, com, dcom, ddcom


def forward_dynamics(f: IndependentFinger, q, dq, p):
    """ddq of eq. (3-19), M ddq + C dq + D dq + K q + G = alpha p, in plain floats (the ODE
    right-hand side is called ~10^5 times per log: numpy's per-call overhead would dominate).
    Same formulas as numpy_model.dynamics (checked against it in the tests)."""
    L0, L1 = f.lengths
    m0, m1 = f.masses
    gx, gy = f.gravity
    (_, a1, a2, _, b1, b2) = _shape(q[0])
    (t2, t2d, _, c2, c2d, c2dd) = _shape(q[1])
    cs, sn = math.cos(q[0]), math.sin(q[0])

    def rot(v, L):  # L R(q_1) v
        return (L * (cs * v[0] + sn * v[1]), L * (-sn * v[0] + cs * v[1]))

    t1d, t1dd = (L0 * a1[0], L0 * a1[1]), (L0 * a2[0], L0 * a2[1])
    c1d, c1dd = (L0 * b1[0], L0 * b1[1]), (L0 * b2[0], L0 * b2[1])
    C2, C2d, C2dd = rot(c2, L1), rot(c2d, L1), rot(c2dd, L1)
    w0, w1 = dq
    # columns of the centre-of-mass Jacobians and their time derivatives (E v = (v1, -v0))
    j20 = (t1d[0] + C2[1], t1d[1] - C2[0])
    j21 = C2d
    d10 = (c1dd[0] * w0, c1dd[1] * w0)
    d20 = (t1dd[0] * w0 - w0 * C2[0] + w1 * C2d[1], t1dd[1] * w0 - w0 * C2[1] - w1 * C2d[0])
    d21 = (C2dd[0] * w1 + w0 * C2d[1], C2dd[1] * w1 - w0 * C2d[0])
    dot = lambda u, v: u[0] * v[0] + u[1] * v[1]  # noqa: E731
    M00 = m0 * dot(c1d, c1d) + m1 * dot(j20, j20)
    M01 = m1 * dot(j20, j21)
    M11 = m1 * dot(j21, j21)
    Cd0 = m0 * dot(c1d, d10) * w0 + m1 * (dot(j20, d20) * w0 + dot(j20, d21) * w1)
    Cd1 = m1 * (dot(j21, d20) * w0 + dot(j21, d21) * w1)
    g = (gx, gy)
    G0 = -(m0 * dot(c1d, g) + m1 * dot(j20, g))
    G1 = -m1 * dot(j21, g)
    K, D, A = f.stiffness, f.damping, f.alpha
    r0 = A[0] * p[0] - Cd0 - D[0] * w0 - G0 - K[0] * q[0]
    r1 = A[1] * p[1] - Cd1 - D[1] * w1 - G1 - K[1] * q[1]
    det = M00 * M11 - M01 * M01
    return ((M11 * r0 - M01 * r1) / det, (M00 * r1 - M01 * r0) / det)


def equilibrium(f: IndependentFinger, p) -> np.ndarray:
    L, mu, K, D, alpha, g = _params(f)

    def static(q):
        _, _, G, _, _ = numpy_model.dynamics(L, mu, g, q, np.zeros(2))
        return K * q + G - alpha * p

    q0 = alpha * np.asarray(p) / K
    return optimize.fsolve(static, q0, xtol=1e-13)


@dataclass(frozen=True)
class Multisine:
    """Our own excitation: per actuator a sum of sines (frequencies interleaved between the
    actuators, log-spaced over [f_min, f_max] and snapped to multiples of 1/duration,
    amplitudes ~ 1/sqrt(f), Schroeder phases), scaled to mean +- amplitude [bar]. A smooth
    function of time, so that the chamber pressure behind a first-order valve lag has a
    closed form and the ODE sees no kinks."""

    duration: float = 20.0
    mean: float = 1.0
    amplitude: float = 0.7
    f_min: float = 0.1
    f_max: float = 6.0
    lines: int = 24

    def lines_of(self, i: int):
        df = 1.0 / self.duration
        f = np.unique(np.maximum(np.round(np.geomspace(self.f_min, self.f_max, self.lines) / df),
                                 1) * df)[i::2]
        m = np.arange(1, f.size + 1)
        phase = -np.pi * m * (m - 1) / f.size + 0.7 * i
        amp = 1.0 / np.sqrt(f)
        grid = np.arange(0, self.duration, 1e-3)
        peak = np.abs(np.sin(2 * np.pi * np.outer(grid, f) + phase) @ amp).max()
        return f, amp * self.amplitude / peak, phase

    def chamber_function(self, tau):
        """The chamber pressures at one time t [s] as floats (the closed form of
        :meth:`chamber`; the ODE right-hand side calls it ~10^5 times per log)."""
        terms, offsets = [], []
        for i in range(2):
            fr, amp, ph = self.lines_of(i)
            w = 2 * np.pi * fr
            gain = 1.0 / np.sqrt(1.0 + (w * tau[i]) ** 2)
            lag = np.arctan(w * tau[i])
            terms.append(list(zip(w.tolist(), (ph - lag).tolist(), (amp * gain).tolist())))
            u0 = self.mean + float(np.sin(ph) @ amp)
            s0 = self.mean + float(np.sin(ph - lag) @ (amp * gain))
            offsets.append(u0 - s0)
        mean, sin, exp = self.mean, math.sin, math.exp

        def chamber(ti):
            return [mean + sum(A * sin(w * ti + ph) for w, ph, A in terms[i])
                    + offsets[i] * exp(-ti / tau[i]) for i in range(2)]

        return chamber

    def chamber(self, t, tau):
        """(command, chamber pressure) (k, 2) at times t: the chamber held at the first
        command before t = 0, then behind a first-order lag tau_i (exact)."""
        u = np.empty((t.size, 2))
        pc = np.empty((t.size, 2))
        for i in range(2):
            f, amp, ph = self.lines_of(i)
            w = 2 * np.pi * f
            u[:, i] = self.mean + np.sin(np.outer(t, w) + ph) @ amp
            gain = 1.0 / np.sqrt(1.0 + (w * tau[i]) ** 2)
            lag = np.arctan(w * tau[i])
            steady = self.mean + np.sin(np.outer(t, w) + ph - lag) @ (amp * gain)
            u0 = self.mean + np.sin(ph) @ amp
            s0 = self.mean + np.sin(ph - lag) @ (amp * gain)
            pc[:, i] = steady + (u0 - s0) * np.exp(-t / tau[i])
        return u, pc


def generate(f: IndependentFinger, chain: Chain, excitation: Multisine = Multisine(),
             rate: float = 1000.0, pressure_noise: float = 0.005, seed: int = 0,
             trajectory=None) -> dict:
    """Log dict t, p (measured bar), q (measured rad), q_true. ``trajectory`` (from
    :func:`true_trajectory`) reuses the finger's solution for another chain or seed."""
    tr = trajectory if trajectory is not None else true_trajectory(f, excitation, rate)
    t, q_eq = tr["t"], tr["q_eq"]
    # The sensor reads the angle `delay` late; before t = 0 the finger rested at q_eq.
    td = t - chain.delay
    seen = np.where(td[:, None] >= 0, tr["sol"](np.maximum(td, 0.0))[:2].T, q_eq[None, :])
    rng = np.random.default_rng(seed)
    raw = seen + chain.noise * rng.normal(size=seen.shape)
    design = signal.butter if chain.family == "butter" else signal.bessel
    b, a = design(chain.order, chain.cutoff, fs=rate)
    zi = signal.lfilter_zi(b, a)[:, None] * q_eq[None, :]  # settled on the rest angle
    y, _ = signal.lfilter(b, a, raw, axis=0, zi=zi)
    if chain.quantum > 0:
        y = chain.quantum * np.round(y / chain.quantum)
    p_meas = tr["p_true"] + pressure_noise * rng.normal(size=tr["p_true"].shape)
    return {"t": t, "p": p_meas, "q": y, "q_true": tr["q_true"], "p_true": tr["p_true"]}


def true_trajectory(f: IndependentFinger, excitation=Multisine(),
                    rate: float = 1000.0) -> dict:
    """The finger's true motion under the excitation (the expensive part, chain-independent).
    ``excitation`` is a :class:`Multisine` or a :class:`Ramp` (anything with ``duration``,
    ``chamber(t, tau)`` and the float closed form ``chamber_function(tau)``)."""
    tau = np.array(f.valve_lag)
    t = np.arange(int(round(excitation.duration * rate))) / rate
    p_true = excitation.chamber(t, tau)[1]
    q_eq = equilibrium(f, p_true[0])
    if np.any(np.abs(q_eq) < 1e-3):
        raise ValueError("the closed forms need |q| > 1e-3")
    chamber = excitation.chamber_function(tau)

    def rhs(ti, z):
        a0, a1 = forward_dynamics(f, (z[0], z[1]), (z[2], z[3]), chamber(ti))
        return (z[2], z[3], a0, a1)

    sol = integrate.solve_ivp(rhs, (0.0, t[-1]), np.r_[q_eq, 0.0, 0.0], method="LSODA",
                              rtol=1e-7, atol=1e-9, dense_output=True)
    if not sol.success:
        raise RuntimeError(sol.message)
    return {"t": t, "q_eq": q_eq, "sol": sol.sol, "q_true": sol.sol(t)[:2].T, "p_true": p_true}


@dataclass(frozen=True)
class Ramp:
    """The thesis ramp written independently: every command from ``start`` to ``end`` [bar]
    at ``slope`` [bar/s], then held for ``hold`` [s], after the chamber and the finger have
    settled at ``start``. Behind a first-order lag tau the chamber pressure is, during the
    ramp, start + slope (t - tau (1 - e^(-t/tau))), and after it relaxes exponentially to
    ``end`` (exact; continuous with its rate at the corner, so the ODE sees no kink in p)."""

    start: float = 0.3
    end: float = 1.8
    slope: float = 0.1
    hold: float = 1.0

    @property
    def duration(self) -> float:
        return (self.end - self.start) / self.slope + self.hold

    def chamber_function(self, tau):
        T1 = (self.end - self.start) / self.slope
        p0, s, p1 = self.start, self.slope, self.end
        exp = math.exp
        tail = [p0 + s * (T1 - ti * (1 - exp(-T1 / ti))) - p1 for ti in tau]

        def chamber(t):
            if t <= T1:
                return [p0 + s * (t - ti * (1 - exp(-t / ti))) for ti in tau]
            return [p1 + tail[i] * exp(-(t - T1) / tau[i]) for i in range(len(tau))]

        return chamber

    def chamber(self, t, tau):
        """(command, chamber pressure) (k, 2) at times t."""
        u = np.repeat(np.minimum(self.start + self.slope * t, self.end)[:, None], 2, axis=1)
        f = self.chamber_function(tau)
        return u, np.array([f(float(ti)) for ti in t])


#: Fingers other than the thesis's (lengths, masses, K, D, alpha, valve lags all differ).
FINGERS = {
    "thesis-like": IndependentFinger((0.07, 0.07), (0.02, 0.015), (0.068, 0.07),
                                     (0.0025, 0.0015), (0.07, 0.07), (0.03, 0.05)),
    "long-light": IndependentFinger((0.085, 0.065), (0.012, 0.01), (0.05, 0.08),
                                    (0.002, 0.003), (0.06, 0.085), (0.025, 0.06)),
    "short-heavy": IndependentFinger((0.055, 0.06), (0.028, 0.022), (0.095, 0.06),
                                     (0.004, 0.002), (0.08, 0.055), (0.07, 0.04)),
}
