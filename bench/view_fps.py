#!/usr/bin/env python3
"""Frame rate of `softgrip view` (not a test): the time to redraw its four panels (RunView.show
and an Agg draw) for the last --window seconds of a 1 kHz record, and the feed receiver's
decode rate, printed as medians over --frames frames.

    python bench/view_fps.py [--window 10] [--frames 30] [--seconds 20]

The record is a simulated closed-loop run of the thesis finger (adaptive controller), laid out
as the rig's; a rig log has 6 more columns (the timing), which the view draws in one panel.
"""
from __future__ import annotations

import argparse
import struct
import time

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg

import softgrip
from softgrip.finger import control, references
from softgrip.rig.live_feed import FeedReceiver
from softgrip.rig.live_view import RunView


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--window", type=float, default=10.0)
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--seconds", type=float, default=20.0)
    args = ap.parse_args()
    f = softgrip.Finger.thesis()
    rec = control.simulate_closed_loop(softgrip.VirtualRig(f), control.AdaptiveSlidingController(f),
                                       references.thesis_pid(), args.seconds).to_record()
    view = RunView()
    FigureCanvasAgg(view.figure)
    times = []
    for _ in range(args.frames):
        t0 = time.perf_counter()
        view.show(rec, window=args.window)
        view.figure.canvas.draw()
        times.append(time.perf_counter() - t0)
    med = float(np.median(times))
    print(f"record {len(rec)} rows x {len(rec.columns)} columns; window {args.window:.0f} s "
          f"({int(args.window * 1000)} rows per line)")
    print(f"frame (show + Agg draw) median {1e3 * med:.1f} ms, p90 {1e3 * np.percentile(times, 90):.1f} ms "
          f"-> {1 / med:.1f} frames/s")
    # the receiver: decode one rig-sized datagram per row, then build the window's record
    rx = FeedReceiver("127.0.0.1:0")
    rx.feed(struct.pack("<4sBBHI", b"SGRL", 1, 1, 0, 7) + rec.header().encode())
    data = np.column_stack(list(rec.columns.values()))
    grams = [struct.pack("<4sBBHI", b"SGRL", 1, 2, 0, 7) + struct.pack("<QII", i, 1, data.shape[1]) +
             data[i].astype("<f8").tobytes() for i in range(len(data))]
    t0 = time.perf_counter()
    for g in grams:
        rx.feed(g)
    dt = time.perf_counter() - t0
    t0 = time.perf_counter()
    rx.to_record(last_seconds=args.window)
    dw = time.perf_counter() - t0
    print(f"receiver: {len(grams) / dt / 1e3:.0f} k datagrams/s decoded (1 row each; the rig packs several); "
          f"the window's record built in {1e3 * dw:.1f} ms")
    rx.close()


if __name__ == "__main__":
    main()
