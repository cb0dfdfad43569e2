"""Misspecification checks of an output-error fit: is what is left over only noise?

A sensor chain that delays the reading by delta more than the model assumes leaves the
residual r(t) ~ -delta * dy/dt of the simulated reading: the *timing-error signature*. K, D
and alpha can absorb part of it (K moves about 3 % per ms on a multisine), so the fit still
looks excellent and its standard errors, computed as if the model were right, are far too
small. The check asks whether adding one more parameter per channel, an extra delay of that
channel's reading, would explain a significant part of the residual:

- augmented Jacobian [J, G] with G[:, i, i] = -d y_sim_i / dt (the derivative of reading i
  with respect to its delay);
- the Gauss-Newton step of the augmented problem from the optimum (J^T r = 0 there), whose
  delay part is the least-squares extra delay (Frisch-Waugh: the part of the rate not already
  explained by K, D, alpha) and whose parameter part is the change modelling it would cause;
- its covariance from the same correlation-aware sandwich as the parameters
  (:func:`softgrip.finger.sandwich.spectral_covariance`), so that the coloured noise of a
  correct model is not taken for structure;
- fired when some channel's |z| = |delay / standard error| exceeds ``threshold`` (3: a
  matched model trips it on 2 channels with probability ~0.5 %).

When the chain was assumed rather than known, a quiet check does not make it right: it only
bounds the extra delay by what the log can see. On a ramp it sees almost nothing (a delay
delta reads as damping K delta: both are proportional to the rate), so D can be 20 % off
with the check quiet. ``prior`` [s] is the uncertainty of the assumed chain's delay before
the log is seen; :attr:`TimingCheck.prior_variance` is then what the parameters' variances
gain when that extra delay is a nuisance known only through the log and this prior (its
posterior variance through the parameter change per unit delay): about shift-per-ms^2 x
(check's error)^2 where the log determines the delay, the prior's full effect where not.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .sandwich import spectral_score_covariance  # the one sandwich estimate

__all__ = ["TimingCheck", "timing_check", "TIMING_Z_THRESHOLD"]

TIMING_Z_THRESHOLD = 3.0


@dataclass
class TimingCheck:
    """delay, std_error, z : (n,) extra delay per channel that would fit better [s];
    parameter_shift : (p,) change of the fitted parameters if it were modelled (its size is
    the bias the mismatch implies); fired : any |z| > threshold; prior : the delay prior [s]
    (None: none); prior_variance : (p,) what each parameter's variance gains from it."""

    delay: np.ndarray
    std_error: np.ndarray
    z: np.ndarray
    parameter_shift: np.ndarray
    threshold: float
    fired: bool
    prior: Optional[float] = None
    prior_variance: Optional[np.ndarray] = None

    def to_dict(self) -> dict:
        return {"extra_delay_s": self.delay.tolist(), "std_error_s": self.std_error.tolist(),
                "z": self.z.tolist(), "threshold": self.threshold, "fired": self.fired,
                "delay_prior_s": self.prior}


def timing_check(J: np.ndarray, r: np.ndarray, rate: np.ndarray, dt: float,
                 threshold: float = TIMING_Z_THRESHOLD,
                 prior: Optional[float] = None) -> TimingCheck:
    """J (k, n, p) Jacobian of the residual at the optimum, r (k, n) residual, rate (k, n)
    time derivative of the simulated reading on the same rows; dt [s]; ``prior`` [s] the
    uncertainty of the assumed chain's delay (module docstring)."""

    k, n, p = J.shape
    G = np.zeros((k, n, n))
    for i in range(n):
        G[:, i, i] = -rate[:, i]
    Ja = np.concatenate([J, G], axis=2)
    A = Ja.reshape(k * n, p + n)
    # Column scaling: the delay columns are in rad/s, the parameters' in rad per unit.
    s = np.linalg.norm(A, axis=0)
    s[s == 0] = 1.0
    H = (A.T @ A) / np.outer(s, s)  # not (A / s): a copy of A is ~100 B per sample
    # lstsq: a parameter held at a bound (e.g. no filter) has a zero column
    step = -np.linalg.lstsq(H, (A.T @ r.reshape(-1)) / s, rcond=None)[0] / s
    S = spectral_score_covariance(Ja, r, dt=dt) / np.outer(s, s)
    Hi = np.linalg.pinv(H)
    cov = Hi @ S @ Hi / np.outer(s, s)
    se = np.sqrt(np.maximum(np.diag(cov)[p:], 1e-300))
    delay = step[p:]
    z = delay / se
    check = TimingCheck(delay, se, z, step[:p], threshold, bool(np.any(np.abs(z) > threshold)))
    if prior is not None and prior > 0:
        check.prior = float(prior)
        check.prior_variance = _prior_variance(H, cov, s, p, prior)
    return check


def _prior_variance(H, cov, s, p, prior):
    """What the parameters' variances gain from extra delays of prior sd ``prior`` [s]: the
    delays' posterior covariance V (the log's estimate, covariance cov[p:, p:] from the
    sandwich, combined with the prior N(0, prior^2)) through the parameter change per unit
    delay g = -H_pp^-1 H_pd (the partitioned regression, H scaled by s): diag(g V g^T). Where
    the log pins the delays V is their sandwich covariance; where it cannot (D on a ramp) V
    tends to prior^2 and the parameters carry the prior's whole effect."""
    C = cov[p:, p:]
    n = C.shape[0]
    V = prior ** 2 * np.linalg.solve(C + prior ** 2 * np.eye(n), C)  # (C^-1 + I/prior^2)^-1
    g = -np.linalg.pinv(H[:p, :p]) @ H[:p, p:] * s[None, p:] / s[:p, None]
    return np.maximum(np.einsum("ij,jk,ik->i", g, 0.5 * (V + V.T), g), 0.0)
