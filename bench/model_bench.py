"""Python-side model benchmark: softgrip's C++ core against a plain numpy implementation.

Run:  python bench/model_bench.py
Prints medians (these machines are shared and noisy) and the ratio numpy / softgrip.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
import numpy_model  # noqa: E402

import softgrip  # noqa: E402


def median_time(fn, repeats=15, number=1):
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - t0) / number)
    return statistics.median(samples)


def main() -> None:
    f = softgrip.Finger.thesis()
    params = (f.lengths, f.masses, f.stiffness, f.damping, f.alpha, f.gravity)
    q, dq, p = np.array([0.6, 0.9]), np.array([0.5, -0.3]), np.array([1.0, 0.8])
    rows = []

    t_np = median_time(lambda: numpy_model.dynamics(f.lengths, f.masses, f.gravity, q, dq), number=200)
    t_sg = median_time(lambda: (f.mass_matrix(q), f.coriolis(q, dq), f.gravity_torque(q), f.jacobian(q), f.jacobian_dot(q, dq)), number=200)
    rows.append(("M, C, G, J, dJ from Python (5 calls vs 1 numpy fn)", t_sg, t_np))

    t_np = median_time(lambda: numpy_model.forward_dynamics(params, q, dq, p), number=200)
    t_sg = median_time(lambda: f.forward_dynamics(q, dq, p), number=200)
    rows.append(("forward dynamics, one call from Python", t_sg, t_np))

    # 10 s at 1 kHz. numpy RK4 needs the same 20 sub-steps per ms as C++ RK4 (stiffness):
    # time 0.05 s of it and scale, which is exact for a fixed-step loop.
    sub = softgrip._core.rk4_substeps(f, q, 1e-3)
    h = 1e-3 / sub

    def numpy_rk4_50ms():
        x, v = q.copy(), dq.copy()
        for _ in range(50 * sub):
            x, v = numpy_model.rk4_step(params, x, v, p, h)

    t_np = median_time(numpy_rk4_50ms, repeats=3) * (10.0 / 0.05)
    t_ros2 = median_time(lambda: softgrip.simulate(f, q, dq, p, dt=1e-3, duration=10.0))
    t_rk4 = median_time(lambda: softgrip.simulate(f, q, dq, p, dt=1e-3, duration=10.0, method="rk4"), repeats=5)
    rows.append(("simulate 10 s at 1 kHz, ROS2 (vs numpy RK4)", t_ros2, t_np))
    rows.append(("simulate 10 s at 1 kHz, RK4 (vs numpy RK4)", t_rk4, t_np))

    print(f"{'quantity':58s} {'softgrip':>12s} {'numpy':>12s} {'ratio':>8s}")
    for name, sg, ref in rows:
        print(f"{name:58s} {sg * 1e6:10.1f}us {ref * 1e6:10.1f}us {ref / sg:7.0f}x")
    print(f"simulate 10 s ROS2: {t_ros2 * 1e3:.2f} ms = x{10.0 / t_ros2:.0f} real time (target <= 10 ms)")
    print(f"RK4 sub-steps per 1 ms: {sub}")


if __name__ == "__main__":
    main()
