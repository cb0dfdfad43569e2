"""How much of the camera-fused width's wander is the cameras' own noise (docs/control.md,
"Made, held, placed"): the chapter-7 grasp on the virtual rig, both cameras' frames from the
grasp record's tip columns against the plant's width at each capture.

    python bench/grasp_camera_width.py [--seconds 6]
"""

from __future__ import annotations

import argparse

import numpy as np

import softgrip
from softgrip.experiments import chapter7
from softgrip.hands import grasp, shaped_locked


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=6.0)
    a = ap.parse_args()
    f = softgrip.Finger.thesis()
    rig = grasp.thesis_gripper(f, f, plant="virtual", force=None)
    noise = rig.config["finger1"]["camera"]["noise"]
    gains = dict(chapter7.RIG_GAINS, p_max=3.0, gripping_stiffness=chapter7.design_stiffness(), use_camera_tips=True)
    run = grasp.simulate(rig, shaped_locked.ShapedLockedController(f, f, **gains), grasp.thesis_reference(), a.seconds)
    c, t = run.record.columns, run.t
    both = (c["tip_valid_f1"] == 1) & (c["tip_valid_f2"] == 1)
    new = both & np.r_[True, np.diff(c["tip_seq_f1"]) != 0]
    tc = c["tip_t_f1"][new]
    seen = np.hypot(c["tip_x_f1"][new] - c["tip_x_f2"][new], c["tip_y_f1"][new] - c["tip_y_f2"][new])
    true = np.hypot(run.tip[:, 0] - run.tip[:, 2], run.tip[:, 1] - run.tip[:, 3])
    err, width = seen - np.interp(tc, t, true), np.interp(tc, t, true)
    w = 30  # frames: half a second of a 60 Hz camera
    spans = [(np.ptp(err[k:k + w]), np.ptp(width[k:k + w])) for k in range(0, len(err) - w + 1, w)]
    print(f"{new.sum()} frames of both cameras over {a.seconds:g} s; camera noise {noise * 1e3:g} mm per axis")
    print(f"width error: std {err.std() * 1e3:.2f} mm (sqrt(2) x noise = {np.sqrt(2) * noise * 1e3:.2f} mm), "
          f"mean {err.mean() * 1e3:+.3f} mm")
    print(f"peak-to-peak over {w}-frame windows: error median {np.median([s[0] for s in spans]) * 1e3:.2f} mm, "
          f"max {max(s[0] for s in spans) * 1e3:.2f} mm; the plant's width median "
          f"{np.median([s[1] for s in spans]) * 1e3:.2f} mm")


if __name__ == "__main__":
    main()
