"""The default `identify` on logs of random fingers through sensor chains the virtual rig does
not use (issue 26, item 1).

Logs from the independent generator of the tests (tests/python/independent_rig.py: scipy
LSODA on the plain numpy finger model, its own valve lag, multisine and ramp; the angle read
late from the dense output, white noise, a *digital* scipy Butterworth or Bessel filter,
optional ADC quantisation; softgrip's sensor model is not used). Per finger (drawn by
softgrip.study.uncertainty.random_finger: lengths 50-90 mm, masses 10-30 g, K 0.04-0.10, D 2-5 mN m
s, alpha 0.05-0.09, valve lags 20-80 ms) ``--chains`` chains: butter or bessel, order 1-3,
corner 15-45 Hz, delay 0-4 ms, quantum 0 or 1.5 mrad, noise seed. Each log is identified by
the default `identify(log, known=...)` (the assumed chain: rc 1 at 30 Hz, no delay; the chain
is estimated when the timing check fires).

Prints per protocol and parameter: bias (mean relative error) with its standard error, RMS
and max relative error, the share of |z| <= 2, RMS(z), and how often the chain was estimated.

    python bench/identification_chain_study.py --fingers 25 --chains 8 --ramp-fingers 6 \\
        --workers 2 --out study.json
    python bench/identification_chain_study.py --fingers 3 --chains 2 --ramp-fingers 1  # quick
    python bench/identification_chain_study.py --table study.json   # the table of a saved run
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))

import independent_rig as ir  # noqa: E402
from softgrip.finger.identification import identify  # noqa: E402
from softgrip.rig.log import RigLog  # noqa: E402
from softgrip.study.uncertainty import random_finger  # noqa: E402

NAMES = ["K_1", "K_2", "D_1", "D_2", "alpha_1", "alpha_2"]
TARGET_BIAS = {"K": 0.02, "D": 0.05, "alpha": 0.02}


def draw_finger(rng) -> ir.IndependentFinger:
    f, lags = random_finger(rng)
    return ir.IndependentFinger(tuple(f.lengths), tuple(f.masses), tuple(f.stiffness),
                                tuple(f.damping), tuple(f.alpha), tuple(lags))


def draw_chain(rng) -> ir.Chain:
    return ir.Chain(family=("butter", "bessel")[rng.integers(2)], order=int(rng.integers(1, 4)),
                    cutoff=float(np.round(rng.uniform(15.0, 45.0), 2)),
                    delay=float(np.round(rng.uniform(0.0, 4e-3), 5)),
                    quantum=(0.0, 0.0015)[rng.integers(2)])


def cases(seed: int, fingers: int, chains: int, protocol: str):
    """(finger index, finger, [(chain, noise seed)]) drawn from one generator per protocol."""
    rng = np.random.default_rng([seed, 0 if protocol == "multisine" else 1])
    for i in range(fingers):
        f = draw_finger(rng)
        yield i, f, [(draw_chain(rng), int(rng.integers(1, 2 ** 31))) for _ in range(chains)]


def run_finger(job) -> list[dict]:
    protocol, duration, i, f, chains = job
    ex = ir.Multisine(duration=duration) if protocol == "multisine" else ir.Ramp()
    t0 = time.perf_counter()
    tr = ir.true_trajectory(f, ex)
    t_gen = time.perf_counter() - t0
    rows = []
    for chain, seed in chains:
        d = ir.generate(f, chain, ex, seed=seed, trajectory=tr)
        log = RigLog.from_arrays(t=d["t"], p=d["p"], q=d["q"])
        t0 = time.perf_counter()
        res = identify(log, known=f.known())
        rows.append({
            "protocol": protocol, "finger": i, "truth": f.truth.tolist(),
            "chain": [chain.family, chain.order, chain.cutoff, chain.delay, chain.quantum],
            "seed": seed, "values": res.values.tolist(), "std_errors": res.std_errors.tolist(),
            "estimated": bool(res.sensor_estimated),
            "check_fired_last": bool(res.timing is not None and res.timing.fired),
            "sensor": res.sensor.describe(), "seconds": time.perf_counter() - t0,
            "generate_seconds": t_gen})
    return rows


def summarise(rows: list[dict]) -> list[str]:
    out = []
    for protocol in ("multisine", "ramp"):
        rs = [r for r in rows if r["protocol"] == protocol]
        if not rs:
            continue
        V = np.array([r["values"] for r in rs])
        S = np.array([r["std_errors"] for r in rs])
        T = np.array([r["truth"] for r in rs])
        E, Z = V / T - 1, (V - T) / S
        est = np.mean([r["estimated"] for r in rs])
        secs = np.median([r["seconds"] for r in rs])
        out.append(f"\n{protocol}: {len(rs)} logs of {len({r['finger'] for r in rs})} fingers; chain "
                   f"estimated on {100 * est:.0f} %; median identify {secs:.1f} s")
        out.append("| parameter | bias (mean rel. error +- SE) | RMS rel. error | max abs rel. "
                   "error | abs z <= 2 | RMS(z) | mean z |")
        out.append("|---|---|---|---|---|---|---|")
        for j, name in enumerate(NAMES):
            e, z = E[:, j], Z[:, j]
            kind = name.split("_")[0]
            bias_ok = abs(e.mean()) <= TARGET_BIAS[kind]
            cover = np.mean(np.abs(z) <= 2)
            rmsz = math.sqrt(np.mean(z ** 2))
            out.append(
                f"| {name} | {100 * e.mean():+.2f} +- {100 * e.std(ddof=1) / math.sqrt(len(e)):.2f} %"
                f"{'' if bias_ok else ' (over target)'} | {100 * math.sqrt(np.mean(e ** 2)):.2f} % | "
                f"{100 * np.abs(e).max():.1f} % | {100 * cover:.1f} %{'' if cover >= 0.9 else ' (< 90 %)'} | "
                f"{rmsz:.2f}{'' if 0.7 <= rmsz <= 1.3 else ' (outside [0.7, 1.3])'} | {z.mean():+.2f} |")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fingers", type=int, default=50, help="random fingers (multisine)")
    ap.add_argument("--chains", type=int, default=4, help="chains (logs) per finger")
    ap.add_argument("--ramp-fingers", type=int, default=15, help="random fingers (ramp)")
    ap.add_argument("--duration", type=float, default=60.0, help="multisine length [s]")
    ap.add_argument("--seed", type=int, default=26)
    ap.add_argument("--workers", type=int, default=1, help="processes (one finger each)")
    ap.add_argument("--out", type=Path, help="write every log's result as JSON")
    ap.add_argument("--table", type=Path, help="print the table of a saved --out file and exit")
    ap.add_argument("--verbose", action="store_true", help="one line per log")
    a = ap.parse_args(argv)
    if a.table:
        print("\n".join(summarise(json.loads(a.table.read_text()))))
        return 0
    ms = [("multisine", a.duration, i, f, ch) for i, f, ch in
          cases(a.seed, a.fingers, a.chains, "multisine")]
    rp = [("ramp", None, i, f, ch) for i, f, ch in cases(a.seed, a.ramp_fingers, a.chains, "ramp")]
    # Interleaved, so that a run stopped early (its --out file is written after every finger)
    # holds both protocols.
    every = max(1, len(ms) // max(len(rp), 1))
    jobs = []
    for j, job in enumerate(ms):
        jobs.append(job)
        if rp and (j + 1) % every == 0:
            jobs.append(rp.pop(0))
    jobs += rp
    rows = []
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=max(1, a.workers)) as pool:
        for out in pool.map(run_finger, jobs):
            rows.extend(out)
            for r in out if a.verbose else ():
                z = (np.array(r["values"]) - r["truth"]) / np.array(r["std_errors"])
                print(f"{r['protocol']:9s} f{r['finger']:<3d} {r['chain']} -> {r['sensor']:<40s} "
                      f"{'est' if r['estimated'] else '   '} err% "
                      f"{np.array2string(100 * (np.array(r['values']) / r['truth'] - 1), precision=2)} "
                      f"z {np.array2string(z, precision=1)} {r['seconds']:.1f} s", flush=True)
            if a.out:
                a.out.write_text(json.dumps(rows))
    print(f"{len(rows)} logs in {time.perf_counter() - t0:.0f} s "
          f"(seed {a.seed}, {a.workers} worker(s))")
    print("\n".join(summarise(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
