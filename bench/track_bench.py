"""Speed of `softgrip track`'s per-frame work on one core: BGR 640x480 frame -> grey ->
ArUco search -> plane mapping -> two tip datagrams encoded (what runs between a camera
frame's arrival and its datagrams; reading/decoding a video file is not included, a camera
delivers raw frames).

Frames come from the test renderer (two fingers, blur, noise, changing light, occlusions).
Prints frames/s from the median time over repeated passes, for the default
region-of-interest search, for frames where a marker is lost (the full frame is searched),
and with the ROI search switched off (--no-roi).

    python bench/track_bench.py [--frames 72] [--repeat 5] [--pin]
"""
from __future__ import annotations

import argparse
import os
import time

import cv2
import numpy as np

from softgrip.rig import tip_stream as ts
from softgrip.tracking import TipTracker
from softgrip.tracking import render
from softgrip.tracking.calibration import BoardSpec, FingerMarker, board_pose, calibrate_from_board


def per_frame_seconds(tracker, frames, repeat):
    times = []
    for _ in range(repeat):
        tracker.detector.reset()
        for i, f in enumerate(frames):
            t0 = time.perf_counter()
            for s in tracker.measure(f, i, 0):
                ts.encode(s)
            times.append(time.perf_counter() - t0)
    return np.array(times)


def report(name, t, repeat):
    """t: (repeat * frames,) seconds. Median over all, and the median over frames of each
    frame's best pass (what the work costs when no other process takes the core)."""
    best = t.reshape(repeat, -1).min(axis=0)
    print(f"{name:<32} median {1 / np.median(t):6.0f} frames/s ({1e3 * np.median(t):.2f} ms), "
          f"p90 {1e3 * np.percentile(t, 90):.2f} ms; best-of-{repeat} median {1 / np.median(best):6.0f} frames/s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=72)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--pin", action="store_true", help="pin the process to the first CPU")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    if args.pin and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    d = render.two_finger_demo(frames=args.frames)
    bgr = [cv2.cvtColor(f, cv2.COLOR_GRAY2BGR) for f in d.frames()]
    spec = BoardSpec()
    pose = board_pose((-0.09, -0.01), 0.0)
    cal = calibrate_from_board(render.render_board(spec, pose, d.scene.homography), spec, pose,
                               fingers=[FingerMarker(0, 0, (0, 0.008)), FingerMarker(1, 1, (0, 0.008))])
    occluded = d.occluded().any(axis=1)
    print(f"{len(bgr)} frames 640x480 BGR, {int(occluded.sum())} with a covered marker; one OpenCV thread")
    t_all = per_frame_seconds(TipTracker(cal, roi=True), bgr, args.repeat)
    report("ROI search, all frames", t_all, args.repeat)
    r = args.repeat
    report("  both markers seen", t_all.reshape(r, -1)[:, ~occluded].ravel(), r)
    report("  a marker lost (full frame)", t_all.reshape(r, -1)[:, occluded].ravel(), r)
    report("full-frame search (--no-roi)", per_frame_seconds(TipTracker(cal, roi=False), bgr, r), r)


if __name__ == "__main__":
    main()
