"""The adaptive Jacobian controller under a tip load, with and without its force estimate.

Chapter 6's setting (estimates of lengths, masses, K, D, alpha at 70 %, base and junction
compliance 2 and 3 rad/(N m), the camera at 60 Hz / 25 ms / 0.2 mm, 0.2 N from 5 to 15 s) on
the thesis finger and three random fingers (chapter6.random_finger, rng(3), as in
tests/python/test_cartesian.py), each
following an 8 mm ellipse around its tip at q = (0.9, 1.1), the load along +x (the bending
direction) and -x. Printed per run: the RMSE of the true tip over t >= 2 s, its mean offset
before the load (3-5 s), one second after it came on (6-15 s) and after it went (17-20 s), and
the share of loaded periods in which a segment's command sat at 0 or p_max (a path the
finger cannot hold under that load: no controller can, and the offset says so).

    python bench/cartesian_load.py [--gains 0,2,4] [--seed 10]
"""

from __future__ import annotations

import argparse

import numpy as np

import softgrip
from softgrip.tip import control as cartesian
from softgrip.experiments import chapter6

P_MAX = chapter6.P_MAX


def fingers():
    rng = np.random.default_rng(3)
    return [("thesis", softgrip.Finger.thesis())] + [(f"random {i + 1}", chapter6.random_finger(rng))
                                                       for i in range(3)]


def run(finger, force, gain, seed, extra=None):
    qc = np.array([0.9, 1.1])
    ref = cartesian.ellipse(np.asarray(finger.tip(qc)), (0.008, 0.008))
    rig = chapter6.chapter6_rig(finger, seed, force=force)
    c = cartesian.CartesianAdaptiveController(chapter6.scaled_estimate(finger), p_max=P_MAX, force_gain=gain,
                                                 **(extra or {}))
    r = cartesian.simulate(rig, c, ref, chapter6.DURATION, q0=qc)
    t, e = r.t, r.error
    def offset(a, b):
        k = (t >= a) & (t < b)
        return 1e3 * float(np.linalg.norm(e[k].mean(axis=0)))
    loaded = (t >= 5.0) & (t < 15.0)
    pinned = float(np.mean(np.any((r.p_cmd[loaded] <= 1e-9) | (r.p_cmd[loaded] >= P_MAX - 1e-9), axis=1)))
    keep = t >= chapter6.TRANSIENT
    rmse = 1e3 * float(np.sqrt(np.mean(np.sum(e[keep] ** 2, axis=1))))
    return rmse, offset(3, 5), offset(6, 15), offset(17, 20), pinned


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gains", default="0,2,4", help="force_gain values [N/m], comma-separated")
    ap.add_argument("--seed", type=int, default=10)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="another controller gain for every run (e.g. force_leakage=0.5)")
    a = ap.parse_args()
    gains = [float(g) for g in a.gains.split(",")]
    extra = {k: float(v) for k, v in (kv.split("=", 1) for kv in a.set)}
    print("| finger | load | force_gain [N/m] | RMSE [mm] | offset 3-5 s | 6-15 s | 17-20 s [mm] | pinned |")
    print("|---|---|---|---|---|---|---|---|")
    for i, (name, f) in enumerate(fingers()):
        for force in ((0.2, 0.0), (-0.2, 0.0)):
            for g in gains:
                rmse, o0, o1, o2, pinned = run(f, force, g, a.seed + i, extra)
                print(f"| {name} | {force[0]:+.1f} N x | {g:g} | {rmse:.2f} | {o0:.2f} | {o1:.2f} | {o2:.2f} | {pinned:.0%} |",
                      flush=True)


if __name__ == "__main__":
    main()
