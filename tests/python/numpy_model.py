"""A plain numpy implementation of the 2-segment PCC finger model.

Written the way a researcher would in numpy (closed forms, no series near q = 0, so keep
|q| > 1e-3): the reference the benchmark compares softgrip's C++ core with, and a second
implementation for tests.
"""

from __future__ import annotations

import numpy as np

E = np.array([[0.0, 1.0], [-1.0, 0.0]])  # d/dphi of R(phi) v is R(phi) E v


def rot(phi):
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, s], [-s, c]])


def _funcs(q):
    s, c = np.sin(q), np.cos(q)
    tip = np.array([(1 - c) / q, s / q])
    dtip = np.array([(q * s - (1 - c)) / q**2, (q * c - s) / q**2])
    ddtip = np.array([(q * q * c - 2 * q * s + 2 * (1 - c)) / q**3, (-q * q * s - 2 * q * c + 2 * s) / q**3])
    com = np.array([(q - s) / q**2, (1 - c) / q**2])
    dcom = np.array([(1 - c) / q**2 - 2 * (q - s) / q**3, s / q**2 - 2 * (1 - c) / q**3])
    ddcom = np.array([s / q**2 - 4 * (1 - c) / q**3 + 6 * (q - s) / q**4,
                     c / q**2 - 4 * s / q**3 + 6 * (1 - c) / q**4])
    return tip, dtip, ddtip, com, dcom, ddcom


def dynamics(L, mu, g, q, dq):
    """M, C, G, J_tip, dJ_tip of a 2-segment finger."""
    f1, f2 = _funcs(q[0]), _funcs(q[1])
    R1 = rot(q[0])
    t1, t1d, t1dd = L[0] * f1[0], L[0] * f1[1], L[0] * f1[2]
    c1, c1d, c1dd = L[0] * f1[3], L[0] * f1[4], L[0] * f1[5]
    t2, t2d, t2dd = L[1] * R1 @ f2[0], L[1] * R1 @ f2[1], L[1] * R1 @ f2[2]
    c2, c2d, c2dd = L[1] * R1 @ f2[3], L[1] * R1 @ f2[4], L[1] * R1 @ f2[5]
    Jc1 = np.column_stack([c1d, np.zeros(2)])
    Jc2 = np.column_stack([t1d + E @ c2, c2d])
    J = np.column_stack([t1d + E @ t2, t2d])
    w = dq[0]
    dJc1 = np.column_stack([c1dd * dq[0], np.zeros(2)])
    dJc2 = np.column_stack([t1dd * dq[0] - w * c2 + dq[1] * E @ c2d, c2dd * dq[1] + w * E @ c2d])
    dJ = np.column_stack([t1dd * dq[0] - w * t2 + dq[1] * E @ t2d, t2dd * dq[1] + w * E @ t2d])
    M = mu[0] * Jc1.T @ Jc1 + mu[1] * Jc2.T @ Jc2
    C = mu[0] * Jc1.T @ dJc1 + mu[1] * Jc2.T @ dJc2
    G = -(mu[0] * Jc1.T @ g + mu[1] * Jc2.T @ g)
    return M, C, G, J, dJ


def forward_dynamics(params, q, dq, p):
    L, mu, K, D, alpha, g = params
    M, C, G, J, dJ = dynamics(L, mu, g, q, dq)
    return np.linalg.solve(M, alpha * p - C @ dq - D * dq - G - K * q)


def rk4_step(params, q, dq, p, h):
    def f(q, dq):
        return dq, forward_dynamics(params, q, dq, p)

    k1 = f(q, dq)
    k2 = f(q + 0.5 * h * k1[0], dq + 0.5 * h * k1[1])
    k3 = f(q + 0.5 * h * k2[0], dq + 0.5 * h * k2[1])
    k4 = f(q + h * k3[0], dq + h * k3[1])
    return (q + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
            dq + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))
