"""Identification benchmark (issue 3 targets): on a 60 s, 1 kHz, 2-segment log, equation
error < 0.2 s and equation error + output-error refinement < 3 s. Prints medians.

    python bench/identification_bench.py [--repeats 5]
"""

import argparse
import statistics
import time

import softgrip
from softgrip import _core
from softgrip.finger.identification import equation_error, identify
from softgrip.finger.excitation import multisine, run_on_rig
from softgrip.rig.log import RigLog


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--duration", type=float, default=60.0)
    args = ap.parse_args()
    finger = softgrip.Finger.thesis()
    rig = _core.VirtualRig(finger, None, 1)
    t_rig, log = median_time(lambda: run_on_rig(rig, multisine(duration=args.duration)), 1)
    print(f"log: {len(log)} samples, {log.n} segments, {args.duration:.0f} s "
          f"(virtual rig: {t_rig:.2f} s, {args.duration / t_rig:.0f}x real time)")
    import tempfile, os
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "log.csv")
        log.write_csv(path)
        t_read, _ = median_time(lambda: RigLog.read_csv(path), args.repeats)
    print(f"read CSV:                            {t_read:.3f} s (median of {args.repeats})")
    t_ee, ee = median_time(lambda: equation_error(log), args.repeats)
    print(f"equation error:                      {t_ee:.3f} s (target < 0.2 s)")
    t_oe, res = median_time(lambda: identify(log), args.repeats)
    print(f"equation error + output error:       {t_oe:.3f} s (target < 3 s), "
          f"{res.timings['output_error_simulations']} simulations, "
          f"fine simulator: {res.timings['output_error_fine_simulator']}")
    truth = [*finger.stiffness, *finger.damping, *finger.alpha]
    worst = max(abs(v / t - 1) for v, t in zip(res.values, truth))
    print(f"largest relative parameter error:    {100 * worst:.2f} %")


if __name__ == "__main__":
    main()
