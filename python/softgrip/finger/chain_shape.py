"""The sensor chain's shape (family and order) as a discrete nuisance of output error.

When identification estimates the chain it fits the corner and delay of several shapes and
keeps the best. A 0.1-6 Hz protocol pins the chain's low-frequency delay but hardly its shape
(docs/identification.md), and the shapes still move K, D, alpha a little: on 60 s logs by
more than their standard errors, which are conditional on the shape kept. So the errors must
also carry the spread over the shapes the log cannot tell apart from the kept one:

- each other shape's fit (its corner and delay fitted, K, D, alpha as found for its start)
  is refitted in all parameters by one Gauss-Newton step with the kept fit's Jacobian
  (linearised joint refit), giving its parameter values and residual;
- Vuong's test for non-nested models on the rows' loss differences d_t = |r_c,t|^2 -
  |r_t|^2: V = sum d / sqrt(long-run variance of the sum) (batch means: the residuals are
  correlated in time); a shape with V < ``VUONG_LIMIT`` is not significantly worse;
- the variance added is the mean of (x_c - x)^2 over those shapes and the kept one (whose
  difference is 0): the spread of the estimate over the shapes the data allow.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ShapeAlternative", "shape_variance", "VUONG_LIMIT"]

#: One-sided 5 % point of N(0, 1): shapes not significantly worse than the kept one count.
VUONG_LIMIT = 1.645


@dataclass
class ShapeAlternative:
    """Another shape's fit: ``x`` (p,) its parameters, ``r`` (k, n) its residual at x."""

    description: str
    x: np.ndarray
    r: np.ndarray


def vuong_statistic(r_alt: np.ndarray, r: np.ndarray, blocks: int = 20) -> float:
    """V of the loss differences (positive: the alternative fits worse), batch-means variance."""
    d = np.sum(r_alt ** 2, axis=1) - np.sum(r ** 2, axis=1)
    k = d.size
    blocks = max(2, min(blocks, k // 2))
    edges = np.linspace(0, k, blocks + 1).astype(int)
    sums = np.add.reduceat(d, edges[:-1])
    spread = float(np.var(sums, ddof=1)) * blocks
    return float(d.sum() / np.sqrt(spread)) if spread > 0 else 0.0


def shape_variance(J: np.ndarray, r: np.ndarray, x: np.ndarray,
                   alternatives: list[ShapeAlternative]) -> tuple[np.ndarray, list]:
    """(p,) variance to add to the parameters (x, Jacobian J (k, n, p) and residual r (k, n)
    of the kept shape), and per alternative (description, V, counted, x_refit)."""
    k, n, p = J.shape
    J2 = J.reshape(k * n, p)
    s = np.linalg.norm(J2, axis=0)
    s[s == 0] = 1.0
    pinv = np.linalg.pinv(J2 / s)
    squares, report = [np.zeros(p)], []
    for alt in alternatives:
        step = -(pinv @ alt.r.reshape(-1)) / s
        x_refit = alt.x + step
        r_refit = alt.r + (J2 @ step).reshape(k, n)
        v = vuong_statistic(r_refit, r)
        counted = v < VUONG_LIMIT
        if counted:
            squares.append((x_refit - x) ** 2)
        report.append((alt.description, v, counted, x_refit))
    return np.mean(squares, axis=0), report
