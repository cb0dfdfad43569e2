"""Speed of fingertip control from Python: a 20 s Cartesian closed loop (1 kHz, the virtual
rig with its camera, compliance and a tip force) for each Cartesian controller, median of
repeats, and the same for the bending-angle adaptive controller on the same rig for the
ratio. Prints milliseconds and x real time. Usage: python bench/cartesian_bench.py [repeats]
"""

import sys
import time

import numpy as np

import softgrip
from softgrip.tip import control as cartesian
from softgrip.finger import control, references
from softgrip.experiments import chapter6


def median_ms(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(1e3 * (time.perf_counter() - t0))
    return float(np.median(times))


def main(repeats: int = 7) -> None:
    f = softgrip.Finger.thesis()
    est = chapter6.scaled_estimate(f)
    qc = np.array([0.9, 1.1])
    ref = cartesian.ellipse(np.asarray(f.tip(qc)), (0.008, 0.008))
    rows = []
    camera_only = lambda: softgrip.VirtualRig(f, {"seed": 1, "camera": {"enabled": True}})
    ms = median_ms(lambda: cartesian.simulate(camera_only(), cartesian.CartesianAdaptiveController(est), ref, 20.0,
                                              q0=qc), repeats)
    rows.append(("cartesian_adaptive, camera only (no compliance, no force)", ms))
    for name, make in (("cartesian_adaptive", lambda: cartesian.CartesianAdaptiveController(est)),
                       ("cartesian_fl", lambda: cartesian.CartesianFlController(est))):
        ms = median_ms(lambda: cartesian.simulate(chapter6.chapter6_rig(f, 1), make(), ref, 20.0, q0=qc), repeats)
        rows.append((name, ms))
    joint = median_ms(lambda: control.simulate_closed_loop(
        chapter6.chapter6_rig(f, 1), control.AdaptiveSlidingController(f), references.thesis_adaptive_free(), 20.0),
        repeats)
    print(f"20 s closed loop from Python, virtual rig with camera and compliance (median of {repeats}):")
    for name, ms in rows:
        print(f"  {name:20s} {ms:7.1f} ms  ({20000.0 / ms:5.0f}x real time, {ms / joint:.2f}x the joint adaptive run)")
    print(f"  {'adaptive_sliding':20s} {joint:7.1f} ms  (bending angles, same rig)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
