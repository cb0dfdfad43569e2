"""Open-loop simulation of a bare finger, one C++ call per trajectory."""

from __future__ import annotations

from typing import Callable, NamedTuple, Optional, Union

import numpy as np

from .. import _core

PressureInput = Union[float, np.ndarray, Callable[[float], np.ndarray]]


class Trajectory(NamedTuple):
    """Result of :func:`simulate`; unpacks as ``t, q, dq``.

    Attributes
    ----------
    t : ndarray, shape (k+1,)   time [s]
    q : ndarray, shape (k+1, n) bending angles [rad]
    dq : ndarray, shape (k+1, n) their rates [rad/s]
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray

    def to_dataframe(self):
        """The trajectory as a DataFrame laid out as ``softgrip.read_log``'s (docs/views.md):
        index ``t`` [s], columns ``q_1 .. q_n`` [rad] and ``dq_1 .. dq_n`` [rad/s] (an open-loop
        run has no record: no commands, no reference), units in ``attrs["units"]``."""
        from ..rig.dataframe import series_frame

        n = self.q.shape[1]
        cols = {f"q_{i + 1}": self.q[:, i] for i in range(n)}
        cols.update({f"dq_{i + 1}": self.dq[:, i] for i in range(n)})
        units = {nm: "rad" if nm.startswith("q_") else "rad/s" for nm in cols}
        return series_frame(self.t, cols, units, fingers=1, segments=n, source="softgrip.simulate")


def _per_step(value, steps: int, width: int, name: str, dt: float) -> np.ndarray:
    """Turn a constant, an array per step or a callable of t into a (steps, width) array."""
    if callable(value):
        t = np.arange(steps) * dt
        rows = [np.asarray(value(tk), dtype=float) for tk in t]
        arr = np.array(rows, dtype=float).reshape(steps, -1)
    else:
        arr = np.asarray(value, dtype=float)
        if arr.ndim == 0:
            arr = np.full((steps, width), float(arr))
        elif arr.ndim == 1:
            if arr.shape != (width,):
                raise ValueError(f"{name}: expected shape ({width},) or ({steps}, {width}), got {arr.shape}")
            arr = np.broadcast_to(arr, (steps, width))
    if arr.shape != (steps, width):
        raise ValueError(f"{name}: expected shape ({steps}, {width}) (one row per step), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise ValueError(f"{name}: non-finite value at step {bad[0]}, column {bad[1]}")
    return np.ascontiguousarray(arr)


def simulate(
    finger: _core.Finger,
    q0,
    dq0,
    pressure: PressureInput,
    dt: float,
    duration: float,
    f_ext=None,
    substeps: Optional[int] = None,
    method: str = "ros2",
) -> Trajectory:
    """Simulate the finger under chamber pressures held over each step (ROS2 by default, or RK4).

    Parameters
    ----------
    finger : Finger
    q0, dq0 : array_like, shape (n,)
        Initial bending angles [rad] and rates [rad/s].
    pressure : float, array_like (n,) or (k, n), or callable t -> (n,)
        Chamber pressures [bar]; a callable is sampled on the step grid t = i*dt.
    dt : float
        Output (and input-hold) step [s].
    duration : float
        Simulated time [s]; k = round(duration/dt) steps.
    f_ext : None, array_like (2,) or (k, 2), or callable t -> (2,)
        Tip force [N] in the base frame.
    substeps : int, optional
        Integrator steps per dt. Default: ``ros2`` steps of at most 1 ms; ``rk4`` as many as
        the stiffness of the model needs (the point-mass PCC model has a fast damped mode,
        ~4e4 1/s for the thesis finger: about 20 RK4 steps per millisecond; see docs/model.md).
    method : {"ros2", "rk4"}
        ``ros2``: linearly implicit Rosenbrock W-method, 2nd order, L-stable (fast: one step per
        millisecond whatever the stiffness). ``rk4``: classical explicit Runge-Kutta, 4th
        order (the reference; slow on this stiff model).

    Returns
    -------
    Trajectory
        Named tuple (t, q, dq).

    Examples
    --------
    >>> import softgrip
    >>> f = softgrip.Finger.thesis()
    >>> t, q, dq = softgrip.simulate(f, [0, 0], [0, 0], [1.0, 1.0], dt=1e-3, duration=1.0)
    >>> q.shape
    (1001, 2)
    """
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt: expected a positive step in seconds, got {dt}")
    if not (np.isfinite(duration) and duration >= 0):
        raise ValueError(f"duration: expected a non-negative time in seconds, got {duration}")
    steps = int(round(duration / dt))
    n = finger.n
    P = _per_step(pressure, steps, n, "pressure", dt)
    F = None if f_ext is None else _per_step(f_ext, steps, 2, "f_ext", dt)
    if substeps is not None and (int(substeps) != substeps or substeps < 1):
        raise ValueError(f"substeps: expected a positive integer, got {substeps}")
    t, q, dq = _core.simulate_open_loop(finger, q0, dq0, P, F, dt, int(substeps or 0), method)
    return Trajectory(t, q, dq)
