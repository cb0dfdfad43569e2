"""Speed of the two-finger grasp from Python (docs/benchmarks.md, "Two-finger grasp"): the
chapter-7 protocol, 10 s at 1 kHz (the gripper plant with the object: two fingers, contact and
friction at 4 sub-steps per period; the shaped-locked controller each period), on the thesis's
plant and on the virtual rig (lags, noise, cameras), median of repeats, with the plant alone
(the same commands replayed open loop) for the ratio. Prints seconds and x real time.
Usage: python bench/grasp_bench.py [repeats]
"""

import sys
import time

import numpy as np

import softgrip
from softgrip.hands import grasp
from softgrip.experiments import chapter7

DURATION = 10.0


def median_s(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def main(repeats: int = 5) -> None:
    f = softgrip.Finger.thesis()
    ref = grasp.thesis_reference()
    q0, p0 = grasp.start_state(f, f, ref, p_max=grasp.P_MAX_THESIS, squeeze=chapter7.design_stiffness() * 0.02)
    # the run itself (simulate); the start state's inverse kinematics is timed apart
    t0 = time.perf_counter()
    grasp.start_state(f, f, ref, p_max=grasp.P_MAX_THESIS)
    print(f"start state (inverse kinematics of both fingers, once per run): {time.perf_counter() - t0:.3f} s")
    for plant in ("ideal", "virtual"):
        def run():
            rig = grasp.thesis_gripper(f, f, plant=plant)
            return grasp.simulate(rig, chapter7.controller(f, plant=plant, use_camera_tips=plant == "virtual"), ref,
                                  DURATION, q0=q0, p0=p0)
        s = median_s(run, repeats)
        r = run()

        def open_loop():
            rig = grasp.thesis_gripper(f, f, plant=plant)
            rig.reset(q0, p0=p0)
            rig.run(r.p_cmd)

        s_plant = median_s(open_loop, repeats)
        print(f"{plant:8s} closed loop {DURATION:g} s: {s:.3f} s ({DURATION / s:.0f}x real time); "
              f"plant alone {s_plant:.3f} s ({s_plant / s:.2f} of it)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
