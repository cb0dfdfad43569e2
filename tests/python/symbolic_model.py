"""An independent model of the PCC finger: the point-mass Lagrangian derived with sympy.

Nothing here uses softgrip's C++ code. The centres of mass are written from
docs/conventions.md (sections 3, 4) in closed form, the Lagrangian is differentiated symbolically, and M, C
(Christoffel symbols), G and the tip are lambdified to numpy. The closed forms divide by q,
so evaluate away from q = 0 (the C++ tests cover q -> 0 with series and finite differences).
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp


def _rot(phi):
    return sp.Matrix([[sp.cos(phi), sp.sin(phi)], [-sp.sin(phi), sp.cos(phi)]])


@functools.lru_cache(maxsize=None)
def derive(n: int = 2):
    q = sp.symbols(f"q1:{n + 1}")
    dq = sp.symbols(f"dq1:{n + 1}")
    L = sp.symbols(f"L1:{n + 1}", positive=True)
    mu = sp.symbols(f"mu1:{n + 1}", positive=True)
    gx, gy = sp.symbols("gx gy")
    base = sp.Matrix([0, 0])
    phi = 0
    coms = []
    for i in range(n):
        qi, Li = q[i], L[i]
        chord = Li * sp.Matrix([(1 - sp.cos(qi)) / qi, sp.sin(qi) / qi])
        com = (Li / qi) * sp.Matrix([1 - sp.sin(qi) / qi, (1 - sp.cos(qi)) / qi])
        coms.append(base + _rot(phi) * com)
        base = base + _rot(phi) * chord
        phi = phi + qi
    tip = base
    qv = sp.Matrix(q)
    dqv = sp.Matrix(dq)
    # M from the kinetic energy T = 1/2 sum mu |J dq|^2.
    M = sp.zeros(n, n)
    V = 0
    for i in range(n):
        J = coms[i].jacobian(qv)
        M += mu[i] * (J.T * J)
        V += -mu[i] * (gx * coms[i][0] + gy * coms[i][1])
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = sum(
                sp.Rational(1, 2) * (sp.diff(M[i, j], q[k]) + sp.diff(M[i, k], q[j]) - sp.diff(M[j, k], q[i])) * dq[k]
                for k in range(n)
            )
    G = sp.Matrix([sp.diff(V, qi) for qi in q])
    args = (q, dq, L, mu, (gx, gy))
    exprs = {"M": M, "C": C, "G": G, "tip": tip, "Jtip": tip.jacobian(qv), "V": V}
    return {k: sp.lambdify(args, e, "numpy", cse=True) for k, e in exprs.items()}


class SymbolicFinger:
    """numpy evaluation of the sympy-derived model for given parameters."""

    def __init__(self, lengths, masses, stiffness, damping, alpha, gravity=(0.0, 9.81)):
        self.L = tuple(map(float, lengths))
        self.mu = tuple(map(float, masses))
        self.K = np.asarray(stiffness, float)
        self.D = np.asarray(damping, float)
        self.alpha = np.asarray(alpha, float)
        self.g = tuple(map(float, gravity))
        self.n = len(self.L)
        self._f = derive(self.n)

    def _call(self, name, q, dq=None):
        dq = np.zeros(self.n) if dq is None else dq
        return np.array(self._f[name](tuple(q), tuple(dq), self.L, self.mu, self.g), dtype=float)

    def mass_matrix(self, q):
        return self._call("M", q)

    def coriolis(self, q, dq):
        return self._call("C", q, dq)

    def gravity_torque(self, q):
        return self._call("G", q).ravel()

    def tip(self, q):
        return self._call("tip", q).ravel()

    def jacobian(self, q):
        return self._call("Jtip", q)

    def forward_dynamics(self, q, dq, p, f_ext=(0.0, 0.0)):
        q, dq = np.asarray(q, float), np.asarray(dq, float)
        tau = self.alpha * p + self.jacobian(q).T @ np.asarray(f_ext, float)
        rhs = tau - self.coriolis(q, dq) @ dq - self.D * dq - self.gravity_torque(q) - self.K * q
        return np.linalg.solve(self.mass_matrix(q), rhs)
