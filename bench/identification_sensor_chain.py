"""Identification on logs whose flex sensor chain it is not told (issue 11, part 1).

Logs from the independent generator of the tests (tests/python/independent_rig.py: scipy
LSODA on the numpy finger model, its own valve lag and multisine, digital scipy
Butterworth/Bessel filters, exact delay); the chain is drawn at random from
orders 1-4 x {butter, bessel} x corners 10-60 Hz x delays 0-5 ms, the finger from the
generator's three, the noise seed per case. Each log is identified

- with the chain estimated (``--estimate-sensor``): relative errors and z-scores, and
- with the default chain assumed (first order 30 Hz, no delay; estimation disabled):
  whether the timing check fires, and the z-scores before and after its widening.

    python bench/identification_sensor_chain.py --cases 24 --seed 1 [--duration 20]

Prints one row per case and a summary (share of |z| <= 3, max errors).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))

import independent_rig as ir  # noqa: E402
from softgrip.finger.identification import identify  # noqa: E402
from softgrip.rig.log import RigLog  # noqa: E402


def draw(rng):
    name = list(ir.FINGERS)[rng.integers(len(ir.FINGERS))]
    chain = ir.Chain(["butter", "bessel"][rng.integers(2)], int(rng.integers(1, 5)),
                     float(np.round(rng.uniform(10, 60), 1)), float(np.round(rng.uniform(0, 5e-3), 4)))
    return name, chain, int(rng.integers(1, 10_000))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=24)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--no-baseline", action="store_true", help="skip the default-chain fits")
    a = ap.parse_args(argv)
    rng = np.random.default_rng(a.seed)
    ex = ir.Multisine(duration=a.duration)
    trajectories = {}
    rows, zs, errs, base_rows = [], [], [], []
    for c in range(a.cases):
        name, chain, seed = draw(rng)
        f = ir.FINGERS[name]
        if name not in trajectories:
            trajectories[name] = ir.true_trajectory(f, ex)
        d = ir.generate(f, chain, ex, seed=seed, trajectory=trajectories[name])
        log = RigLog.from_arrays(t=d["t"], p=d["p"], q=d["q"])
        t0 = time.perf_counter()
        res = identify(log, known=f.known(), estimate_sensor=True)
        el = time.perf_counter() - t0
        e = res.values / f.truth - 1
        z = (res.values - f.truth) / res.std_errors
        zs.append(z)
        errs.append(e)
        print(f"{c:3d} {name:<12} {chain.family:<6} {chain.order} {chain.cutoff:5.1f} Hz "
              f"{1e3 * chain.delay:4.2f} ms s{seed:<5} -> {res.sensor.describe():<42} "
              f"err% K {100 * e[0]:+5.2f} {100 * e[1]:+5.2f} D {100 * e[2]:+5.1f} {100 * e[3]:+5.1f} "
              f"a {100 * e[4]:+5.2f} {100 * e[5]:+5.2f}  z {np.array2string(z, precision=1)}  "
              f"{el:.1f} s", flush=True)
        if not a.no_baseline:
            b = identify(log, known=f.known())
            zb = (b.values - f.truth) / (b.std_errors_unwidened if b.timing.fired else b.std_errors)
            zw = (b.values - f.truth) / b.std_errors
            base_rows.append((b.timing.fired, np.max(np.abs(zb)), np.max(np.abs(zw)),
                              np.max(np.abs(b.values / f.truth - 1)[[0, 1, 4, 5]])))
            print(f"      default chain: check {'FIRED' if b.timing.fired else 'quiet'} "
                  f"(timing z {np.array2string(b.timing.z, precision=1)}), max|z| "
                  f"{base_rows[-1][1]:.1f} -> {base_rows[-1][2]:.1f} after widening, max K/alpha "
                  f"error {100 * base_rows[-1][3]:.2f} %", flush=True)
    Z, E = np.array(zs), np.array(errs)
    print(f"\nestimated chain, {a.cases} cases: |z| <= 3 in {100 * np.mean(np.abs(Z) <= 3):.1f} % "
          f"of {Z.size} estimates; mean z {np.array2string(Z.mean(0), precision=2)}, std z "
          f"{np.array2string(Z.std(0), precision=2)}")
    print(f"max |error|: K {100 * np.abs(E[:, :2]).max():.2f} %, D {100 * np.abs(E[:, 2:4]).max():.2f} %, "
          f"alpha {100 * np.abs(E[:, 4:]).max():.2f} %; cases with K, alpha within 2 % and D within "
          f"10 %: {np.mean((np.abs(E[:, [0, 1, 4, 5]]) < 0.02).all(1) & (np.abs(E[:, 2:4]) < 0.1).all(1)) * 100:.0f} %")
    if base_rows:
        B = np.array(base_rows)
        biased = B[:, 1] > 3
        print(f"default chain: {int(biased.sum())} of {len(B)} fits have max|z| > 3; the check fired on "
              f"{int(B[biased, 0].sum())} of them and on {int(B[~biased, 0].sum())} of the others; "
              f"after widening max|z| <= 3 in {int((B[:, 2] <= 3).sum())} of {len(B)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
