"""Gauss-Newton for a simulation residual (output error's solver, softgrip.finger.identification).

``residual(x, level)`` -> (rows, n), ``level`` the simulator's sub-steps per sample; x >= 0.
A forward-difference Jacobian costs p simulations. The iteration starts with one and
Broyden's rank-1 updates (one simulation per step) until the steps are below 0.3 standard
errors, then takes a fresh Jacobian there and finishes with chord steps: with the starting
Jacobian alone (frozen or updated) the iteration stops short along the flat valley of a
poorly excited parameter (the fixed point is J^T r = 0 for the Jacobian used, so it must be
evaluated near the optimum; test ``test_output_error_reaches_the_least_squares_optimum``
compares with scipy). A stage stops when every step is below ``precision`` times the
parameter's (white-noise) standard error, i.e. when it no longer matters statistically. Then
the residual is re-evaluated with the finer simulator; when that changes it by more than 2 %
of its RMS, Gauss-Newton continues there with the last Jacobian (accurate at this point, so
the chord steps converge).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

__all__ = ["GaussNewtonFit", "gauss_newton"]


@dataclass
class GaussNewtonFit:
    x: np.ndarray
    r: np.ndarray      # (rows, n) residuals at x
    J: np.ndarray      # (rows, n, p) Jacobian near x
    nfev: int          # simulations run
    converged: bool
    message: str
    fine: bool         # whether the finer simulator was needed


class _Solver:
    """One solve's state: the residual, the scales, the count of simulations and the normal
    matrix of the current Jacobian (chord steps reuse it)."""

    def __init__(self, residual, scale, iterations, precision, workers):
        self.residual, self.scale = residual, scale
        self.iterations, self.precision, self.workers = iterations, precision, workers
        self.count = 0
        self.normal = {}

    def res(self, xv, level):
        self.count += 1
        return self.residual(xv, level)

    def jac(self, xv, rv, level):
        # The p simulations are independent and release the GIL: run them on `workers` threads.
        hs = [1e-5 * max(abs(xv[j]), self.scale[j]) for j in range(xv.size)]

        def column(j):
            xh = xv.copy()
            xh[j] += hs[j]
            return (self.residual(xh, level) - rv) / hs[j]

        self.count += xv.size
        if self.workers > 1:
            with ThreadPoolExecutor(max_workers=self.workers) as pool:
                cols = list(pool.map(column, range(xv.size)))
        else:
            cols = [column(j) for j in range(xv.size)]
        return np.stack(cols, axis=-1)

    def gn_step(self, J, rv, lam):
        scale, normal = self.scale, self.normal
        J2 = J.reshape(-1, scale.size)
        if normal.get("id") is not J or normal.get("version") != normal.get("seen"):
            normal.update(id=J, seen=normal.get("version"), H=(J2.T @ J2) * np.outer(scale, scale))
        H = normal["H"]
        g = (J2.T @ rv.reshape(-1)) * scale
        A = H + lam * np.diag(np.diag(H))
        try:
            step = -np.linalg.solve(A, g) * scale
        except np.linalg.LinAlgError:  # a parameter without effect (e.g. held at a bound)
            step = -np.linalg.lstsq(A, g, rcond=None)[0] * scale
        sigma2 = float(np.sum(rv ** 2)) / max(rv.size - scale.size, 1)
        se = np.sqrt(np.maximum(np.diag(np.linalg.pinv(H)) * sigma2, 0.0)) * scale
        return step, se

    def damped_step(self, J, xv, rv, cost, lam, level):
        """The Gauss-Newton step, shortened (Levenberg-Marquardt) until it lowers the cost."""
        while True:
            step, se = self.gn_step(J, rv, lam)
            xn = np.maximum(xv + step, 1e-12 * self.scale)
            rn = self.res(xn, level)
            cn = float(np.sum(rn ** 2))
            if cn <= cost or lam > 1e6:
                return xn, rn, cn, se, lam
            lam = max(10.0 * lam, 1e-3)  # shorten and turn towards the gradient

    def iterate(self, xv, rv, level, mode, J=None, loose=1.0):
        """mode 'fresh': new Jacobian each step; 'broyden': rank-1 updates; 'fixed': chord."""
        cost = float(np.sum(rv ** 2))
        lam = 0.0
        for it in range(self.iterations):
            if J is None or (mode == "fresh" and it > 0):
                J = self.jac(xv, rv, level)
            xn, rn, cn, se, lam = self.damped_step(J, xv, rv, cost, lam, level)
            if cn > cost:
                return xv, rv, J, False
            sv = xn - xv
            if mode == "broyden" and sv @ sv > 0:  # J += (dr - J s) s^T / s^T s
                J2 = J.reshape(-1, xv.size)
                J2 += np.outer((rn - rv).reshape(-1) - J2 @ sv, sv / (sv @ sv))
                self.normal["version"] = self.normal.get("version", 0) + 1  # J changed in place
            done = bool(np.all(np.abs(xn - xv) <= loose * self.precision * np.maximum(se, 1e-15)))
            xv, rv, cost = xn, rn, cn
            lam = lam / 10.0 if lam > 1e-6 else 0.0
            if done:
                return xv, rv, J, True
        return xv, rv, J, False


def gauss_newton(residual, x0, scale, fine_level=2, iterations=10, precision=0.02,
                 workers=1, restarts=3) -> GaussNewtonFit:
    """x >= 0 minimising the sum of squares of ``residual(x, level)`` from ``x0`` (the stages
    are this module's doc); ``scale`` [per parameter] sets the Jacobian's steps."""
    solver = _Solver(residual, np.asarray(scale), iterations, precision, workers)
    x = np.asarray(x0, dtype=float).copy()
    r = solver.res(x, 1)
    # Broyden updates walk most of the way for one simulation per step; a fresh Jacobian at
    # the end makes the fixed point the true optimum (and serves the covariance).
    x, r, _, _ = solver.iterate(x, r, 1, "broyden", loose=15.0)
    # One fresh Jacobian near the optimum; chord steps with it converge to within a small
    # fraction of a standard error (the fixed point moves by (J(x) - J(x*))^T r).
    x, r, J, ok = solver.iterate(x, r, 1, "fixed", J=solver.jac(x, r, 1))
    # Still moving after the iteration limit (a start far down a curved valley, e.g. with the
    # sensor chain estimated): a fresh Jacobian where it got to, up to `restarts` times.
    for _ in range(restarts):
        if ok:
            break
        x, r, J, ok = solver.iterate(x, r, 1, "fixed", J=solver.jac(x, r, 1))
    fine = False
    if fine_level > 1:
        rf = solver.res(x, fine_level)
        if np.sqrt(np.mean((rf - r) ** 2)) > 0.02 * np.sqrt(np.mean(r ** 2)):
            fine = True
            x, r, J, ok = solver.iterate(x, rf, fine_level, "fixed", J=J)
    return GaussNewtonFit(x, r, J, solver.count, ok, "converged" if ok else "iteration limit", fine)
