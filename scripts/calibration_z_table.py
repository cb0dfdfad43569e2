"""The calibration's z table of docs/calibration.md: `softgrip calibrate`'s fit on virtual rigs
whose sensor constants it is not told, drawn from a seed, z = (estimate - truth) / std error.

    python scripts/calibration_z_table.py [--seeds 50]

The constants are drawn as tests/python/test_calibration.py draws them (offsets within +-0.1
rad, scales 0.85-1.15, backlash 0-30 mrad, drift within +-0.3 mrad/s, pressure offsets within
+-50 mbar); every rig runs the default calibration staircase with its camera on."""

import argparse

import numpy as np

import softgrip
from softgrip import _core
from softgrip.finger.calibration import approach_directions, calibrate, find_holds
from softgrip.finger.excitation import calibration_staircase, run_on_rig

KEYS = ("offset", "scale", "hysteresis", "drift")


def draw(seed):
    g = np.random.default_rng(seed)
    return {"flex_offset": g.uniform(-0.1, 0.1, 2), "flex_scale": g.uniform(0.85, 1.15, 2),
            "flex_hysteresis": g.uniform(0.0, 0.03, 2), "flex_drift": g.uniform(-3e-4, 3e-4, 2),
            "pressure_offset": g.uniform(-0.05, 0.05, 2)}


def one(seed, finger, proto):
    """z of every constant and the largest hold-angle error [rad] (with, without the backlash)."""
    h = draw(seed)
    rig = _core.VirtualRig(finger, dict({k: list(v) for k, v in h.items()}, camera={"enabled": True}),
                           seed=100 + seed)
    rec = run_on_rig(rig, proto, truth=True).record
    cal = calibrate(rec, finger)
    z = []
    for i, f in enumerate(cal.flex):
        truth = {"offset": h["flex_offset"][i] + h["flex_drift"][i] * proto.settle, "scale": h["flex_scale"][i],
                 "hysteresis": h["flex_hysteresis"][i], "drift": h["flex_drift"][i]}
        z += [(getattr(f, k) - truth[k]) / f.std_error[k] for k in KEYS]
    z += [(p.offset - h["pressure_offset"][i]) / p.std_error for i, p in enumerate(cal.pressure)]
    holds = find_holds(rec.t, rec.flat("p_cmd"))
    q = np.array([rec.flat("q_true")[a.start:a.end].mean(0) for a in holds])
    r = np.array([rec.flat("q")[a.start:a.end].mean(0) for a in holds])
    t = np.array([rec.t[a.start:a.end].mean() for a in holds])
    side = np.nan_to_num(approach_directions(q))
    err = [max(abs(f.angle(r[:, i], t, side[:, i] * use) - q[:, i]).max() for i, f in enumerate(cal.flex))
           for use in (1.0, 0.0)]
    return z, err


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=50)
    n = ap.parse_args().seeds
    finger, proto = softgrip.Finger.thesis(), calibration_staircase()
    runs = [one(s, finger, proto) for s in range(n)]
    Z = np.array([z for z, _ in runs])
    E = np.array([e for _, e in runs])
    names = [f"flex {i} {k}" for i in (1, 2) for k in KEYS] + ["pressure 1 offset", "pressure 2 offset"]
    print(f"{n} virtual rigs, seeds 0..{n - 1}")
    print("| constant | mean z | RMS z | max abs z | abs z <= 2 |")
    print("|---|---|---|---|---|")
    for j, name in enumerate(names):
        z = Z[:, j]
        print(f"| {name} | {z.mean():+.2f} | {np.sqrt(np.mean(z ** 2)):.2f} | {np.abs(z).max():.2f} | "
              f"{100 * np.mean(np.abs(z) <= 2):.0f} % |")
    print(f"largest hold-angle error: {1e3 * E[:, 0].max():.2f} mrad with the backlash's side, "
          f"{1e3 * E[:, 1].max():.2f} mrad with rig.toml's linear map")


if __name__ == "__main__":
    main()
