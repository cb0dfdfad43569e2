"""Rotational compliance at the finger's base and junctions (thesis section 6.1; docs/identification.md).

With a tip force F the finger also turns at the joints that carry no pressure: joint 0, the
base (at the origin), and joint j, the junction at the end of segment j. Joint j turns by

    beta_j = c_j M_j,   M_j = E (tip - r_j) . F,   E v = (v_y, -v_x),

the moment of F about the joint in the sense of increasing angle (from +y towards +x, like q:
it is the generalised force of a rotation about r_j, as J^T f is for q), c_j >= 0 [rad/(N m)].
Kinematics with deflection: the whole finger turns about the base by beta_0; segment j+1 turns
about the junction by beta_j relative to the tangent at the end of segment j. The segments
keep their PCC shape with the bending angles q the flex sensors measure. The moments are taken
on the deflected geometry, so beta solves beta = c .* M(beta): a fixed point, found by
iteration (a contraction while c |F| sum(L) < 1; for the thesis finger and 5 rad/(N m) at
0.5 N that factor is 0.36).

:func:`identify_compliance` fits c to steady-state samples (measured q, tip force, camera tip)
by nonlinear least squares on the tip error; one fit over all forces (the source the thesis
follows re-identified the deflection per force; this does not).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Union

import numpy as np
from scipy import optimize

__all__ = ["ComplianceData", "ComplianceResult", "deflected_tips", "identify_compliance",
           "read_compliance_csv", "joint_names"]

#: Columns of a compliance experiment (one row per steady-state sample).
REQUIRED_COLUMNS = ("t", "q", "fx", "fy", "x_tip", "y_tip")


def joint_names(n: int) -> list[str]:
    return ["base"] + [f"junction {j}" for j in range(1, n)]


@dataclass
class ComplianceData:
    """Steady-state samples: q (k, n) [rad], force (k, 2) [N], tip (k, 2) [m], base frame;
    optional p (k, n) [bar] and cell (k, 2) [m] (load-cell position), not used by the fit."""

    q: np.ndarray
    force: np.ndarray
    tip: np.ndarray
    t: Optional[np.ndarray] = None
    p: Optional[np.ndarray] = None
    cell: Optional[np.ndarray] = None
    source: Optional[str] = None

    def __post_init__(self):
        self.q = np.atleast_2d(np.asarray(self.q, dtype=float))
        self.force = np.atleast_2d(np.asarray(self.force, dtype=float))
        self.tip = np.atleast_2d(np.asarray(self.tip, dtype=float))
        k = len(self.q)
        for name in ("force", "tip"):
            if getattr(self, name).shape != (k, 2):
                raise ValueError(f"{name}: expected shape ({k}, 2), got {getattr(self, name).shape}")
        for name in ("q", "force", "tip"):
            if not np.isfinite(getattr(self, name)).all():
                raise ValueError(f"{name}: non-finite values")

    def __len__(self) -> int:
        return len(self.q)

    def subset(self, mask) -> "ComplianceData":
        pick = lambda a: None if a is None else a[mask]
        return ComplianceData(self.q[mask], self.force[mask], self.tip[mask], pick(self.t),
                              pick(self.p), pick(self.cell), self.source)


def read_compliance_csv(path: Union[str, Path]) -> ComplianceData:
    """Read an experiment CSV: t, q_1..q_n [rad], fx, fy [N], x_tip, y_tip [m]; optional
    p_1..p_n [bar], cell_x, cell_y [m]. Errors name the file, line and column."""
    from ..rig.log import RigLog

    log = RigLog.read_csv(path, require=REQUIRED_COLUMNS)
    c = log.columns
    p = log.segments("p")
    cell = np.column_stack([c["cell_x"], c["cell_y"]]) if "cell_x" in c and "cell_y" in c else None
    return ComplianceData(q=log.q, force=np.column_stack([c["fx"], c["fy"]]),
                          tip=np.column_stack([c["x_tip"], c["y_tip"]]), t=log.t, p=p, cell=cell,
                          source=str(path))


# ---- kinematics with deflection ---------------------------------------------------------


def _rot(phi):
    """R(phi) applied to vectors: [[cos, sin], [-sin, cos]] (docs/conventions.md), shape (..., 2, 2)."""
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], -2)


def _chords(finger, q):
    """Each segment's base-to-end vector in its own frame, shape (k, n, 2), from the rigid PCC
    frames (it depends on q_i only, so the deflection leaves it unchanged)."""
    out = np.empty(q.shape + (2,))
    for k, qk in enumerate(q):
        F = finger.segment_frames(qk)  # rows: segment bases and the tip, (x, y, angle)
        for i in range(finger.n):
            d = F[i + 1, :2] - F[i, :2]
            out[k, i] = _rot(F[i, 2]).T @ d  # back into the segment's frame
    return out


def _chain(chords, q, beta):
    """Joint positions (k, n, 2) and tips (k, 2) of the deflected finger."""
    k, n = q.shape
    z = np.zeros((k, 2))
    phi = np.zeros(k)
    joints = np.empty((k, n, 2))
    for i in range(n):
        joints[:, i] = z
        phi = phi + beta[:, i]
        z = z + np.einsum("kab,kb->ka", _rot(phi), chords[:, i])
        phi = phi + q[:, i]
    return joints, z


def _moments(joints, tip, force):
    r = tip[:, None, :] - joints  # (k, n, 2)
    return r[..., 1] * force[:, None, 0] - r[..., 0] * force[:, None, 1]


def _deflect(chords, q, force, c, tol=1e-14, max_iter=200):
    beta = np.zeros_like(q)
    for _ in range(max_iter):
        joints, tip = _chain(chords, q, beta)
        new = c[None, :] * _moments(joints, tip, force)
        if np.max(np.abs(new - beta), initial=0.0) <= tol:
            return _chain(chords, q, new)[1], new
        beta = new
    raise ValueError(f"deflection does not converge for c = {c} rad/(N m): c |F| L too large")


def deflected_tips(finger, q, force, compliance):
    """Tips (k, 2) [m] and deflections beta (k, n) [rad] of the finger at measured angles q
    (k, n) under tip forces (k, 2) [N] with joint compliances c (n,) [rad/(N m)]."""
    q = np.atleast_2d(np.asarray(q, dtype=float))
    force = np.atleast_2d(np.asarray(force, dtype=float))
    c = np.asarray(compliance, dtype=float)
    if c.shape != (finger.n,):
        raise ValueError(f"compliance: expected {finger.n} values (base and junctions), got {c.shape}")
    return _deflect(_chords(finger, q), q, force, c)


# ---- identification -----------------------------------------------------------------------


@dataclass
class ComplianceResult:
    """c (n,) [rad/(N m)] with standard errors and covariance; residual RMS and the estimated
    camera noise std [m] (per coordinate); per sample the measured, compliant and rigid tips."""

    compliance: np.ndarray
    std_error: np.ndarray
    covariance: np.ndarray
    residual_rms: float
    noise_std: float
    tip: np.ndarray
    force: np.ndarray
    predicted_tip: np.ndarray
    rigid_tip: np.ndarray
    beta: np.ndarray
    source: Optional[str] = None
    warnings: list = field(default_factory=list)

    @property
    def rigid_rms(self) -> float:
        return float(np.sqrt(np.mean((self.tip - self.rigid_tip) ** 2)))

    def to_dict(self) -> dict:
        n = len(self.compliance)
        return {"compliance": self.compliance.tolist(), "std_error": self.std_error.tolist(),
                "joints": joint_names(n), "unit": "rad/(N m)",
                "covariance": self.covariance.tolist(),
                "residual_rms_m": self.residual_rms, "rigid_residual_rms_m": self.rigid_rms,
                "noise_std_m": self.noise_std, "samples": int(len(self.tip)),
                "source": self.source, "warnings": list(self.warnings)}


def identify_compliance(finger, data: ComplianceData, c0: Optional[np.ndarray] = None) -> ComplianceResult:
    """Least-squares c >= 0 of the tip error over all samples.

    Standard errors: s^2 (J^T J)^-1 with J the Jacobian of the predicted tips in c (central
    differences) and s^2 = RSS / (2k - n), the residual variance per coordinate, which is the
    estimate of the camera noise. The angle noise is not modelled apart: it reaches the tip
    through the PCC Jacobian (J_q dq, ~0.14 mm per mrad for the thesis finger), independent of
    the force, so it adds variance to the residuals (and s^2 takes it in) but no first-order
    bias; when it is comparable to the camera noise the residuals are no longer uniform across
    poses and these standard errors are approximate.
    """
    if data.q.shape[1] != finger.n:
        raise ValueError(f"the data has {data.q.shape[1]} angles per sample, the finger {finger.n} segments")
    k, n = len(data), finger.n
    if 2 * k <= n:
        raise ValueError(f"{k} samples cannot determine {n} compliances")
    chords = _chords(finger, data.q)
    rigid = _chain(chords, data.q, np.zeros_like(data.q))[1]

    def residual(c):
        return (_deflect(chords, data.q, data.force, c)[0] - data.tip).ravel()

    start = np.ones(n) if c0 is None else np.asarray(c0, dtype=float)
    sol = optimize.least_squares(residual, start, bounds=(0.0, np.inf), jac="3-point",
                                 x_scale=1.0, xtol=1e-12, ftol=1e-14, gtol=1e-14)
    c = sol.x
    pred, beta = _deflect(chords, data.q, data.force, c)
    r = (pred - data.tip).ravel()
    dof = 2 * k - n
    s2 = float(r @ r) / dof
    J = sol.jac
    warnings = []
    try:
        cov = s2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        cov = np.full((n, n), np.inf)
        warnings.append("the compliances are not identifiable from these samples (no force?)")
    se = np.sqrt(np.diag(cov))
    for j in np.flatnonzero(c <= 1e-12):
        warnings.append(f"c_{j} ({joint_names(n)[j]}) at its bound 0: the standard error does not apply")
    return ComplianceResult(c, se, cov, float(np.sqrt(np.mean(r ** 2))), float(np.sqrt(s2)),
                            data.tip.copy(), data.force.copy(), pred, rigid, beta,
                            source=data.source, warnings=warnings)
