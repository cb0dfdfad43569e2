"""An independent planar model of the PCC finger for tests, in complex numbers.

A point (x, y) of the base frame is z = x + i y. A direction at angle phi from +y towards +x
is i e^{-i phi}, so a segment of length L and bending angle q starting at z0 with heading phi0
ends at z0 + e^{-i phi0} L (1 - e^{-i q}) / q, and its arc's centre of mass is at
z0 + e^{-i phi0} (L / q) (1 - (1 - e^{-i q}) / (i q)). Nothing here calls softgrip: it is the
second implementation the inverse kinematics, workspace and compliance tests compare with.
Closed forms away from 0, power series below |q| = 0.05 (where they would lose digits).
Everything is vectorised over leading axes of q (shape (..., n)).
"""

from __future__ import annotations

import warnings

import numpy as np


def _e1(q):
    """(1 - e^{-iq}) / (iq), by its power series sum (-iq)^k / (k+1)! below |q| = 0.05."""
    q = np.asarray(q, dtype=float)
    small = np.abs(q) < 0.05
    qs = np.where(small, 1.0, q)
    series = sum((-1j * q) ** k / _FACT[k + 1] for k in range(12))
    closed = (1 - np.exp(-1j * qs)) / (1j * qs)
    return np.where(small, series, closed)


_FACT = [float(np.prod(np.arange(1, k + 1))) for k in range(20)]


def _chord(L, q):
    return L * 1j * _e1(q)


def _com(L, q):
    # (L/q)(1 - E1(q)) = L * sum_{k>=1} -(-i)^k q^(k-1) / (k+1)! ; closed form away from 0
    q = np.asarray(q, dtype=float)
    small = np.abs(q) < 0.05
    qs = np.where(small, 1.0, q)
    series = -sum((-1j) ** k * q ** (k - 1) / _FACT[k + 1] for k in range(1, 13))
    closed = (1 - _e1(qs)) / qs
    return L * np.where(small, series, closed)


def tip(L, q, beta=None):
    """Tip [m] as complex x + i y. ``beta`` (shape (..., n)): extra turn at the base of each
    segment (beta_0 at the finger's base, beta_j at the junction before segment j+1)."""
    q = np.asarray(q, dtype=float)
    beta = np.zeros_like(q) if beta is None else np.asarray(beta, dtype=float)
    z = np.zeros(q.shape[:-1], dtype=complex)
    phi = np.zeros(q.shape[:-1])
    for i in range(q.shape[-1]):
        phi = phi + beta[..., i]
        z = z + np.exp(-1j * phi) * _chord(L[i], q[..., i])
        phi = phi + q[..., i]
    return z


def joints(L, q, beta):
    """Positions (complex, shape (..., n)) of the segment bases on the deflected finger."""
    q, beta = np.asarray(q, dtype=float), np.asarray(beta, dtype=float)
    out = []
    z = np.zeros(q.shape[:-1], dtype=complex)
    phi = np.zeros(q.shape[:-1])
    for i in range(q.shape[-1]):
        out.append(z)
        phi = phi + beta[..., i]
        z = z + np.exp(-1j * phi) * _chord(L[i], q[..., i])
        phi = phi + q[..., i]
    return np.stack(out, axis=-1)


def potential(L, m, g, q):
    """Gravitational potential -sum m_k g . c_k [J] (g a 2-vector in the base frame)."""
    q = np.asarray(q, dtype=float)
    gc = complex(g[0], g[1])
    z = np.zeros(q.shape[:-1], dtype=complex)
    phi = np.zeros(q.shape[:-1])
    V = np.zeros(q.shape[:-1])
    for i in range(q.shape[-1]):
        c = z + np.exp(-1j * phi) * _com(L[i], q[..., i])
        V = V - m[i] * np.real(np.conj(gc) * c)
        z = z + np.exp(-1j * phi) * _chord(L[i], q[..., i])
        phi = phi + q[..., i]
    return V


def gravity_torque(L, m, g, q, h=1e-6):
    """G(q) = dV/dq by central differences, shape (..., n)."""
    q = np.asarray(q, dtype=float)
    cols = []
    for j in range(q.shape[-1]):
        e = np.zeros(q.shape[-1])
        e[j] = h
        cols.append((potential(L, m, g, q + e) - potential(L, m, g, q - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def holding_pressures(params, q):
    """(K q + G(q)) / alpha for params = (L, m, K, alpha, g)."""
    L, m, K, alpha, g = params
    return (K * np.asarray(q) + gravity_torque(L, m, g, q)) / alpha


def deflected_tip(L, q, c, force, iterations=None):
    """Tip of the finger whose joint j (0 = base, 1 = junction, ...) turns by beta_j = c_j M_j,
    M_j = (tip - joint_j) x F in the sense of increasing angle (Im-part algebra below), solved
    with scipy's fsolve for beta. Returns (tip complex, beta)."""
    from scipy.optimize import fsolve

    L, q, c = np.asarray(L, float), np.asarray(q, float), np.asarray(c, float)
    F = complex(force[0], force[1])
    n = q.size
    nb = c.size

    def moments(beta_short):
        beta = np.zeros(n)
        beta[:nb] = beta_short
        z = tip(L, q, beta)
        J = joints(L, q, beta)[:nb]
        r = z - J
        # moment turning the finger from +y towards +x (clockwise in x-right, y-up):
        # r_y F_x - r_x F_y = Im(conj(r) F)... with r = rx + i ry: conj(r) F = (rx Fx + ry Fy)
        # + i (rx Fy - ry Fx), so the moment is -Im(conj(r) F).
        return -np.imag(np.conj(r) * F)

    with warnings.catch_warnings():  # "xtol too small" at a root exact to rounding: checked below
        warnings.simplefilter("ignore", RuntimeWarning)
        beta = fsolve(lambda b: b - c * moments(b), np.zeros(nb), xtol=1e-14)
    assert np.max(np.abs(beta - c * moments(beta))) < 1e-13, "deflection not solved"
    full = np.zeros(n)
    full[:nb] = beta
    return tip(L, q, full), beta


def deflected_tips(L, q, c, force):
    """:func:`deflected_tip` for many samples at once: q (k, n), force (k, 2); one fsolve on
    all the deflections stacked. Returns (tips complex (k,), beta (k, len(c)))."""
    from scipy.optimize import fsolve

    L, q, c = np.asarray(L, float), np.asarray(q, float), np.asarray(c, float)
    F = np.asarray(force, float) @ np.array([1.0, 1j])
    k, n = q.shape
    nb = c.size

    def moments(flat):
        beta = np.zeros((k, n))
        beta[:, :nb] = flat.reshape(k, nb)
        r = tip(L, q, beta)[:, None] - joints(L, q, beta)[:, :nb]
        return -np.imag(np.conj(r) * F[:, None])

    with warnings.catch_warnings():  # as above
        warnings.simplefilter("ignore", RuntimeWarning)
        flat = fsolve(lambda b: b - (c * moments(b)).ravel(), np.zeros(k * nb), xtol=1e-14)
    assert np.max(np.abs(flat - (c * moments(flat)).ravel())) < 1e-13, "deflection not solved"
    beta = np.zeros((k, n))
    beta[:, :nb] = flat.reshape(k, nb)
    return tip(L, q, beta), beta[:, :nb]
