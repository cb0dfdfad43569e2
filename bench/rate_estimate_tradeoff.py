"""Noise against lag of the bending-rate estimate behind the flex amplifier's 30 Hz filter
(docs/sweep.md, "Made on a support"): the controllers' second-order rate filter at several
corners against a steady-state Kalman observer that knows the filter (states q, dq and the
filtered reading; white acceleration), on the virtual rig's sensor chain (3 mrad white noise per
sample before the filter, a 1.5 mrad ADC step). Printed: the rate estimate's noise [rad/s] and
its gain and phase against the true rate at the hold's oscillation frequency. Linear models
(the rate filter continuous, the observer discrete at 1 kHz), not the plant.

    python bench/rate_estimate_tradeoff.py [--frequency 22]
"""

from __future__ import annotations

import argparse

import numpy as np
import scipy.linalg as sl
import scipy.signal as ss

DT = 1e-3
T_FILTER = 1.0 / (2 * np.pi * 30.0)  # s: the flex amplifier's RC filter
FLEX_NOISE = 0.003                   # rad per sample, before the filter
QUANTUM = 0.0015                     # rad


def sensor_noise(n: int = 200_000, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    a = np.exp(-DT / T_FILTER)
    y = ss.lfilter([1 - a], [1, -a], rng.normal(0.0, FLEX_NOISE, n))
    return y + rng.uniform(-QUANTUM / 2, QUANTUM / 2, n)


def rate_filter(corner_hz: float, w0: float) -> tuple[float, complex]:
    """(noise std, dq_hat/dq at w0) of s w^2 / (s + w)^2 on the filtered reading."""
    w = 2 * np.pi * corner_hz
    b, a = ss.bilinear([w ** 2, 0], [1, 2 * w, w ** 2], 1 / DT)
    s = 1j * w0
    return float(np.std(ss.lfilter(b, a, sensor_noise())[1000:])), s * w ** 2 / (s + w) ** 2 / (1 + s * T_FILTER) / s


def observer(accel: float, w0: float) -> tuple[float, complex]:
    """(noise std, dq_hat/dq at w0) of the steady-state Kalman observer of white acceleration
    `accel` [rad/s^2/sqrt(Hz)] with the sensor noise entering before the filter."""
    A = np.array([[0, 1, 0], [0, 0, 0], [1 / T_FILTER, 0, -1 / T_FILTER]])
    C = np.array([[0.0, 0.0, 1.0]])
    Qc = np.diag([0.0, accel ** 2, FLEX_NOISE ** 2 * DT / T_FILTER ** 2])
    M = np.block([[-A, Qc], [np.zeros((3, 3)), A.T]])
    E = sl.expm(M * DT)
    Phi = E[3:, 3:].T
    P = sl.solve_discrete_are(Phi.T, C.T, Phi @ E[:3, 3:], np.array([[QUANTUM ** 2 / 12]]))
    K = P @ C.T / (C @ P @ C.T + QUANTUM ** 2 / 12)
    Acl = (np.eye(3) - K @ C) @ Phi
    rate = ss.dlti(Acl, K, np.array([[0.0, 1.0, 0.0]]), np.zeros((1, 1)), dt=DT)
    z, s = np.exp(1j * w0 * DT), 1j * w0
    H = np.linalg.solve(z * np.eye(3) - Acl, K * z)[1, 0]
    return float(np.std(ss.dlsim(rate, sensor_noise())[1][1000:, 0])), H / (1 + s * T_FILTER) / s


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frequency", type=float, default=22.0, help="Hz")
    a = ap.parse_args()
    w0 = 2 * np.pi * a.frequency
    print(f"rate estimate at {a.frequency:g} Hz: noise [rad/s], gain, phase [deg]")
    for corner in (35.0, 50.0, 70.0, 100.0):
        std, g = rate_filter(corner, w0)
        print(f"  rate filter {corner:5.0f} Hz: {std:6.3f}  {abs(g):.2f}  {np.degrees(np.angle(g)):7.1f}")
    for accel in (1.0, 3.0, 10.0, 30.0):
        std, g = observer(accel, w0)
        print(f"  observer a = {accel:4.0f}:   {std:6.3f}  {abs(g):.2f}  {np.degrees(np.angle(g)):7.1f}")


if __name__ == "__main__":
    main()
