"""Calibration of the identification's standard errors (not a test; takes ~1 s per log).

For each seed, run a protocol on the default virtual rig with a given true finger, identify,
and collect z = (estimate - truth) / reported standard error. Well-calibrated errors give
mean z ~ 0 and std z ~ 1 (below 1: conservative).

    python bench/identification_calibration.py --protocol ramp --seeds 1 21 [--other]
"""

import argparse

import numpy as np

import softgrip
from softgrip import _core
from softgrip.identification import identify
from softgrip.protocols import multisine, ramp, run_on_rig


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--protocol", choices=["ramp", "multisine"], default="ramp")
    ap.add_argument("--seeds", type=int, nargs=2, default=[1, 21], metavar=("FIRST", "STOP"))
    ap.add_argument("--other", action="store_true",
                    help="true finger K=[0.09,0.05], D=[0.004,0.002], alpha=[0.06,0.08]")
    args = ap.parse_args()
    f = softgrip.Finger.thesis()
    if args.other:
        f = f.replace(stiffness=[0.09, 0.05], damping=[0.004, 0.002], alpha=[0.06, 0.08])
    truth = np.r_[f.stiffness, f.damping, f.alpha]
    Z, R = [], []
    for s in range(*args.seeds):
        log = run_on_rig(_core.VirtualRig(f, None, s),
                         ramp() if args.protocol == "ramp" else multisine())
        res = identify(log, known=f)
        Z.append((res.values - truth) / res.std_errors)
        R.append(res.values / truth - 1)
    Z, R = np.array(Z), np.array(R)
    np.set_printoptions(precision=2, suppress=True)
    print(f"{args.protocol}, {'other' if args.other else 'thesis'} finger, seeds "
          f"{args.seeds[0]}..{args.seeds[1] - 1}; columns K1 K2 D1 D2 alpha1 alpha2")
    print("mean z       ", Z.mean(0))
    print("std z        ", Z.std(0))
    print("max |z|      ", np.abs(Z).max(0))
    print("max |error| %", 100 * np.abs(R).max(0))


if __name__ == "__main__":
    main()
