"""Standard errors of least-squares estimates whose residuals are correlated in time: the
sandwich covariance H^-1 (J^T Sigma J) H^-1, with Sigma from the residuals' smoothed power
spectrum (:func:`spectral_covariance`, the one identification and its timing check use) or,
for comparison, from time-block means (:func:`batch_means_covariance`)."""
from __future__ import annotations

import numpy as np

__all__ = ["spectral_covariance", "spectral_score_covariance", "batch_means_covariance"]


def spectral_covariance(J: np.ndarray, r: np.ndarray, smooth_hz: float = 1.0,
                        dt: float = 1e-3) -> np.ndarray:
    """Sandwich covariance H^-1 (J^T Sigma J) H^-1 of least-squares parameters whose residuals
    are correlated in time (a correlation-aware estimate).

    J : (k, m, p) Jacobian of the residual of sample t, channel j; r : (k, m) residuals at the
    optimum. Each channel's residual is taken as a stationary process; its power spectrum is
    the periodogram smoothed over ``smooth_hz`` [Hz], and J^T Sigma J = sum_f X(f)^H Phi(f)
    X(f) over the FFT X of the Jacobian's columns (Parseval: a flat Phi = sigma^2 gives the
    ordinary sigma^2 J^T J). Unlike averaging the scores J_t r_t over time blocks, this stays
    right when the information about a parameter comes from a short stretch of the log (the
    end of a ramp holds most of what a ramp says about D).
    """
    k, m, p = J.shape
    H = J.reshape(k * m, p).T @ J.reshape(k * m, p)
    Hi = np.linalg.pinv(H)
    return Hi @ spectral_score_covariance(J, r, smooth_hz, dt) @ Hi


def spectral_score_covariance(J: np.ndarray, r: np.ndarray, smooth_hz: float = 1.0,
                              dt: float = 1e-3) -> np.ndarray:
    """The middle of the sandwich, J^T Sigma J (p, p), of :func:`spectral_covariance` (with its
    small-sample factor k / (k - p)); for callers that combine it with another bread."""
    k, m, p = J.shape
    S = np.zeros((p, p))
    nfft = int(2 ** np.ceil(np.log2(2 * k)))  # zero padding: no wrap-around between ends
    weights = np.full(nfft // 2 + 1, 2.0)
    weights[0] = weights[-1] = 1.0
    width = max(1, int(round(smooth_hz * nfft * dt)))
    kernel = np.ones(2 * width + 1) / (2 * width + 1)
    for j in range(m):
        R = np.fft.rfft(r[:, j], n=nfft)
        P = np.abs(R) ** 2 / k  # periodogram: the PSD per bin of the stationary residual
        P = np.convolve(np.pad(P, width, mode="reflect"), kernel, mode="valid")
        X = np.fft.rfft(J[:, j, :], n=nfft, axis=0)
        Xw = X * (weights * P)[:, None]
        S += np.real(X.conj().T @ Xw) / nfft
    return S * (k / max(k - p, 1))


def batch_means_covariance(J: np.ndarray, r: np.ndarray, blocks: int = 20) -> np.ndarray:
    """Sandwich covariance with the score's long-run covariance from ``blocks`` contiguous
    time blocks (batch means). Kept for comparison: it fails when a parameter's information
    sits in a short stretch of the log (see :func:`spectral_covariance`).
    """
    k = r.shape[0]
    J2 = J.reshape(k * r.shape[1], -1)
    H = J2.T @ J2
    scores = np.einsum("tmp,tm->tp", J, r)  # (k, p)
    blocks = max(2, min(blocks, k // 2))
    edges = np.linspace(0, k, blocks + 1).astype(int)
    B = np.array([scores[a:b].sum(axis=0) for a, b in zip(edges[:-1], edges[1:])])
    B -= B.mean(axis=0)
    S = B.T @ B * blocks / (blocks - 1)
    Hi = np.linalg.pinv(H)
    return Hi @ S @ Hi
