"""What makes the made grasp's valve commands chatter (docs/sweep.md, "Made on a support"): rows
of examples/sweep_grasp_made_virtual.toml re-run with plant or controller keys changed, each
scored over its hold (t > 3 s, up to 50 ms before a drop) by the mean command step per period,
the chambers' mean step, the largest line of finger 1's segment-1 command above 2 Hz and the
smaller pad force's 5th percentile and minimum.

    python bench/grasp_chatter.py --rows 8,51,1,20 [--set rig.flex_noise=0 --set shaped-locked.sensor_lag=0 ...]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from softgrip.study.draw import draw_inputs
from softgrip.study.grasp_run import simulate_grasp_run
from softgrip.study.spec import load_spec

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sweep_grasp_made_virtual.toml"
HOLD_FROM = 3.0  # s: the grasp is loaded and on its path


def command_line(t: np.ndarray, u: np.ndarray) -> tuple[float, float]:
    """(frequency [Hz], amplitude [bar]) of the largest spectral line of u above 2 Hz (Hann)."""
    w = np.hanning(len(u))
    spectrum = np.abs(np.fft.rfft((u - u.mean()) * w))
    freq = np.fft.rfftfreq(len(u), t[1] - t[0])
    k = np.argmax(np.where(freq > 2.0, spectrum, 0.0))
    return float(freq[k]), float(2.0 * spectrum[k] / w.sum())


def score(res) -> str:
    hold = res.t > HOLD_FROM
    if res.dropped:
        hold &= res.t < res.drop_time - 0.05
    verdict = f"dropped at {res.drop_time:.2f} s" if res.dropped else "held"
    if hold.sum() < 512:
        return f"{verdict:18s} (hold too short to score)"
    u, p = res.p_cmd[hold], res.p_chamber[hold]
    f, amp = command_line(res.t[hold], u[:, 0])
    pad = res.normal_force[hold].min(axis=1)
    return (f"{verdict:18s} command step {np.abs(np.diff(u, axis=0)).mean():.3f} bar/period, "
            f"chamber step {np.abs(np.diff(p, axis=0)).mean():.4f}, line {f:5.1f} Hz x {amp:.3f} bar, "
            f"pad force p5 {np.percentile(pad, 5):.2f} N, min {pad.min():.2f} N")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", default="8,51,1,20", help="comma-separated runs of the example")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a drawn input replaced (JSON value), e.g. rig.flex_cutoff=0 or shaped-locked.sensor_lag=0")
    a = ap.parse_args()
    study = load_spec(EXAMPLE)
    changes = {}
    for item in a.set:
        key, sep, value = item.partition("=")
        if not sep:
            ap.error(f"--set {item!r}: expected KEY=VALUE")
        changes[key] = json.loads(value)
    print(f"{EXAMPLE.name}, changed: {changes or 'nothing'}")
    for row in (int(r) for r in a.rows.split(",")):
        values = draw_inputs(study, row)
        values.update(changes)
        res, _ = simulate_grasp_run(study, values, "shaped-locked")
        print(f"run {row:3d}: {score(res)}", flush=True)


if __name__ == "__main__":
    main()
