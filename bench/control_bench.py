"""Python benchmark of the control layer (not a test): a 20 s closed-loop run at 1 kHz in one
call from Python, on the default virtual rig (free and with the chapter-5 obstacle) and on the
ideal rig, for both controllers. Prints the median wall time of 5 runs and x real time.

Run: python bench/control_bench.py
"""

from __future__ import annotations

import statistics
import time

import softgrip
from softgrip import _core
from softgrip.finger import control, references
from softgrip.experiments import chapter5


def median_ms(fn, repeats=5):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    finger = softgrip.Finger.thesis()
    est = chapter5.controller_estimate(finger)
    ref = references.thesis_adaptive_free()
    rigs = {
        "virtual rig, free": lambda: _core.VirtualRig(finger),
        "virtual rig, obstacle": lambda: _core.VirtualRig(finger, chapter5.rig_config("constrained")),
        "ideal rig": lambda: control.IdealRig(finger),
        "ideal rig, ROS2": lambda: control.IdealRig(finger, integrator="ros2"),
    }
    ctrls = {
        "pid": lambda: control.PidController(est),
        "adaptive_sliding": lambda: control.AdaptiveSlidingController(est),
    }
    print("20 s closed loop at 1 kHz from Python (median of 5; target <= 50 ms):")
    for cname, make_c in ctrls.items():
        for rname, make_r in rigs.items():
            rig, c = make_r(), make_c()
            ms = median_ms(lambda: control.simulate_closed_loop(rig, c, ref, 20.0))
            print(f"  {cname:17s} {rname:22s} {ms:7.1f} ms  {20000.0 / ms:6.0f}x real time")
    # The plant alone: the same rig driven open loop by a constant command.
    rig = _core.VirtualRig(finger)
    import numpy as np
    P = np.full((20000, 2), 0.8)
    ms = median_ms(lambda: (rig.reset([0.0, 0.0]), rig.run(P)))
    print(f"  plant only (VirtualRig.run, 20 s open loop)            {ms:7.1f} ms")


if __name__ == "__main__":
    main()
