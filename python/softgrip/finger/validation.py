"""Model validation (thesis section 4.2.1, Table 3.4, Figs 3-10 to 3-13).

The model is driven by the log's *measured* chamber pressures (as the thesis drove its
Simulink model by the Festo sensors' output), its angles are passed through the flex sensor's
sensor chain (default the 30 Hz low-pass; the measured angles went through it too), and the per-segment RMSE against
the measured angles is reported.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .. import _core
from ..rig.log import RigLog
from .sensor import SensorChain

__all__ = ["ValidationResult", "validate", "simulate_sensor", "sensor_filter",
           "THESIS_VALIDATION_RMSE"]

#: Table 3.4: model vs real rig, segment 1 / segment 2 [rad].
THESIS_VALIDATION_RMSE = (0.0474, 0.1278)


def _chain(cutoff: Optional[float], chain) -> SensorChain:
    return chain if chain is not None else SensorChain(cutoff=cutoff or None)


def sensor_filter(q: np.ndarray, dt: float, cutoff: Optional[float] = 30.0,
                  chain: Optional[SensorChain] = None) -> np.ndarray:
    """Readings of q (k,) or (k, n) through the flex sensor chain (``chain``, default the
    first-order ``cutoff`` [Hz] low-pass as the virtual rig samples it; None or 0: none),
    settled on q[0] before the first sample."""
    return _chain(cutoff, chain).apply(q, dt)


def simulate_sensor(finger, p: np.ndarray, dt: float, q0, dq0=None,
                    cutoff: Optional[float] = 30.0, substeps: int = 1,
                    chain: Optional[SensorChain] = None) -> np.ndarray:
    """Angles the flex sensors would read when the model is driven by pressures p (k, n) [bar]
    sampled every dt [s], from state (q0, dq0) at sample 0, through the sensor ``chain``
    (default: first-order ``cutoff`` low-pass). Before sample 0 the chain saw the angle
    q0 + dq0 (t - t_0). Fast: the L-stable ROS2 simulator, one step per sample."""
    q0 = np.asarray(q0, dtype=float)
    dq0 = np.zeros_like(q0) if dq0 is None else np.asarray(dq0, dtype=float)
    q = _core.simulate_sampled(finger, q0, dq0, np.ascontiguousarray(p, dtype=float), dt, substeps)
    return _chain(cutoff, chain).apply(q, dt, q0, dq0)


@dataclass
class ValidationResult:
    """Measured vs simulated angles of one log.

    Attributes
    ----------
    t : (k,) [s];  p : (k, n) measured pressures [bar]
    q_measured, q_simulated : (k, n) [rad] (simulated as the flex sensor would read it)
    rmse : (n,) per-segment RMSE [rad] over the samples from ``skip`` seconds on
    max_error : (n,) [rad]
    """

    t: np.ndarray
    p: np.ndarray
    q_measured: np.ndarray
    q_simulated: np.ndarray
    rmse: np.ndarray
    max_error: np.ndarray
    skip: float
    source: Optional[str] = None

    @property
    def error(self) -> np.ndarray:
        return self.q_simulated - self.q_measured

    def to_dataframe(self):
        """The comparison as a DataFrame laid out as ``softgrip.read_log``'s (docs/views.md):
        index ``t`` [s], per segment the log's ``p_i`` [bar] and ``q_i`` [rad] (the record's
        names) and the model's ``q_sim_i`` [rad]; ``attrs`` has the units, ``rmse``,
        ``max_error`` [rad], ``skip`` [s] and the log's ``source``."""
        from ..rig.dataframe import series_frame

        n = self.q_measured.shape[1]
        cols = {}
        for base, arr in (("p", self.p), ("q", self.q_measured), ("q_sim", self.q_simulated)):
            cols.update({f"{base}_{i + 1}": arr[:, i] for i in range(n)})
        units = {nm: "bar" if nm.startswith("p_") else "rad" for nm in cols}
        return series_frame(self.t, cols, units, segments=n, rmse=self.rmse.tolist(),
                            max_error=self.max_error.tolist(), skip=self.skip, source=self.source)

    def to_dict(self) -> dict:
        return {"rmse": self.rmse.tolist(), "max_error": self.max_error.tolist(),
                "samples": int(self.t.size), "skip_s": self.skip, "log": self.source}


def validate(log: RigLog, finger, cutoff: Optional[float] = 30.0, skip: float = 0.0,
             chain: Optional[SensorChain] = None) -> ValidationResult:
    """Simulate ``finger`` driven by the log's measured pressures, starting from the first
    measured angles at rest, and compare with the measured angles.

    Parameters
    ----------
    log : RigLog with t, p_i, q_i
    finger : Finger (the model to validate)
    cutoff : flex sensor low-pass [Hz] applied to the simulation (None: compare raw)
    chain : the whole sensor chain instead (e.g. an identification result's ``sensor``)
    skip : seconds excluded from the RMSE at the start (initial transient)
    """
    if log.n != finger.n:
        raise ValueError(f"{log.source or 'log'} has {log.n} segments, the model {finger.n}")
    t, p, y = log.t, log.p, log.q
    dt = log.dt
    ys = simulate_sensor(finger, p, dt, y[0], cutoff=cutoff, chain=chain)
    mask = t - t[0] >= skip
    e = (ys - y)[mask]
    return ValidationResult(t, p, y, ys, np.sqrt((e ** 2).mean(axis=0)), np.abs(e).max(axis=0),
                            skip, log.source)
