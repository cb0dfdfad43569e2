"""Calibration of the identification's standard errors (not a test; takes ~0.5-1 s per log).

For each seed, run a protocol on the default virtual rig with a given true finger, identify,
and collect z = (estimate - truth) / reported standard error. Calibrated errors give z ~ N(0, 1):
the 1-sigma and 2-sigma intervals cover the truth in 68.3 % and 95.4 % of the seeds and the
sample standard deviation of z is 1 (below 1: the errors are too large, above: too small).

`--check` tests all three both ways, per parameter, and exits 1 if one fails. The bounds are
what the number of seeds n justifies at a family-wise 1 % level (Bonferroni over
3 checks x parameters): the coverage counts against the binomial(n, 0.683) and
binomial(n, 0.954) quantiles, (n - 1) s^2 against the chi-square(n - 1) quantiles.

    python bench/identification_calibration.py --protocol ramp --seeds 1 21 [--other]
    python bench/identification_calibration.py --protocol multisine --duration 10 --seeds 1 41 --check
"""

import argparse
import math
import sys
import time

import numpy as np
from scipy import stats

import softgrip
from softgrip import _core
from softgrip.finger.identification import identify
from softgrip.finger.excitation import multisine, ramp, run_on_rig

NAMES = ["K1", "K2", "D1", "D2", "alpha1", "alpha2"]
ONE_SIGMA, TWO_SIGMA = math.erf(1 / math.sqrt(2)), math.erf(2 / math.sqrt(2))


def calibration_checks(Z: np.ndarray, alpha: float = 0.01) -> list[tuple[str, str, float, float, float, bool]]:
    """(parameter, check, value, low, high, ok) for z of shape (seeds, parameters)."""
    n, m = Z.shape
    a = alpha / (3 * m)  # Bonferroni
    rows = []
    for j in range(m):
        z = Z[:, j]
        for label, p, width in (("1-sigma coverage", ONE_SIGMA, 1.0), ("2-sigma coverage", TWO_SIGMA, 2.0)):
            k = int(np.sum(np.abs(z) < width))
            lo, hi = stats.binom.ppf(a / 2, n, p), stats.binom.ppf(1 - a / 2, n, p)
            rows.append((NAMES[j], label, k / n, lo / n, hi / n, lo <= k <= hi))
        s = float(np.std(z, ddof=1))
        lo = math.sqrt(stats.chi2.ppf(a / 2, n - 1) / (n - 1))
        hi = math.sqrt(stats.chi2.ppf(1 - a / 2, n - 1) / (n - 1))
        rows.append((NAMES[j], "std z", s, lo, hi, lo <= s <= hi))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--protocol", choices=["ramp", "multisine"], default="ramp")
    ap.add_argument("--duration", type=float, default=None, help="multisine length [s] (default 30)")
    ap.add_argument("--seeds", type=int, nargs=2, default=[1, 21], metavar=("FIRST", "STOP"))
    ap.add_argument("--other", action="store_true",
                    help="true finger K=[0.09,0.05], D=[0.004,0.002], alpha=[0.06,0.08]")
    ap.add_argument("--check", action="store_true", help="test calibration both ways, exit 1 on failure")
    args = ap.parse_args()
    f = softgrip.Finger.thesis()
    if args.other:
        f = f.replace(stiffness=[0.09, 0.05], damping=[0.004, 0.002], alpha=[0.06, 0.08])
    truth = np.r_[f.stiffness, f.damping, f.alpha]
    protocol = ramp() if args.protocol == "ramp" else (
        multisine() if args.duration is None else multisine(duration=args.duration))
    Z, R = [], []
    t0 = time.perf_counter()
    for s in range(*args.seeds):
        log = run_on_rig(_core.VirtualRig(f, None, s), protocol)
        res = identify(log, known=f)
        Z.append((res.values - truth) / res.std_errors)
        R.append(res.values / truth - 1)
    Z, R = np.array(Z), np.array(R)
    np.set_printoptions(precision=2, suppress=True)
    print(f"{args.protocol}{'' if args.duration is None else f' {args.duration:g} s'}, "
          f"{'other' if args.other else 'thesis'} finger, seeds {args.seeds[0]}..{args.seeds[1] - 1} "
          f"({time.perf_counter() - t0:.0f} s); columns {' '.join(NAMES)}")
    print("mean z       ", Z.mean(0))
    print("std z        ", Z.std(0, ddof=1))
    print("|z| < 1      ", (np.abs(Z) < 1).mean(0))
    print("|z| < 2      ", (np.abs(Z) < 2).mean(0))
    print("max |z|      ", np.abs(Z).max(0))
    print("max |error| %", 100 * np.abs(R).max(0))
    if args.check:
        rows = calibration_checks(Z)
        for name, check, v, lo, hi, ok in rows:
            print(f"{name:7s} {check:17s} {v:6.3f}  in [{lo:.3f}, {hi:.3f}]  {'ok' if ok else 'FAIL'}")
        failed = [r for r in rows if not r[5]]
        print(f"{len(failed)} of {len(rows)} calibration checks fail")
        sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
