"""End to end over a real socket: `softgrip track --video ... --send 127.0.0.1:PORT` as its
own process, received by a UDP socket here and decoded by the C++ codec (through the
bindings) and by the Python one. Checks what a controller relies on: one datagram per finger
per frame, consecutive sequence numbers, capture timestamps on this host's CLOCK_MONOTONIC
that precede their arrival, the stated latency, invalid tips exactly where the marker was
covered, and positions within the tracker's accuracy.

The Cartesian controller that will consume this stream (softgrip-rig --controller
cartesian-adaptive) does not exist yet; this test stands in for its receiving side."""
from __future__ import annotations

import math
import select
import socket
import subprocess
import sys
import time

import cv2
import numpy as np
import pytest

from softgrip import _core
from softgrip.rig import tip_stream as ts
from softgrip.tracking import render
from softgrip.tracking.calibration import BoardSpec, board_pose, calibrate_from_board, FingerMarker

FRAMES = 48


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    d = render.two_finger_demo(frames=FRAMES)
    root = tmp_path_factory.mktemp("track_e2e")
    video = root / "fingers.avi"
    render.write_video(video, d.frames(), fps=d.fps)
    spec = BoardSpec()
    pose = board_pose((-0.09, -0.01), 0.0)
    cal = calibrate_from_board(render.render_board(spec, pose, d.scene.homography), spec, pose,
                               marker_size=0.014,
                               fingers=[FingerMarker(0, 0, (0.0, 0.008)), FingerMarker(1, 1, (0.0, 0.008))])
    cal.save(root / "cal.json")
    return d, video, root / "cal.json"


def test_tip_stream_over_udp_from_a_real_process(scene):
    d, video, cal = scene
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
    port = rx.getsockname()[1]
    t_start_us = time.monotonic_ns() // 1000
    proc = subprocess.Popen([sys.executable, "-m", "softgrip.cli", "track", "--video", str(video),
                             "--calibration", str(cal), "--send", f"127.0.0.1:{port}", "--realtime"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    received = []  # (arrival_us, bytes)
    deadline = time.monotonic() + 60
    while len(received) < 2 * FRAMES and time.monotonic() < deadline:
        ready, _, _ = select.select([rx], [], [], 0.5)
        if ready:
            data = rx.recv(2048)
            received.append((time.monotonic_ns() // 1000, data))
        elif proc.poll() is not None:
            break
    out, err = proc.communicate(timeout=30)
    rx.close()
    assert proc.returncode == 0, err
    assert len(received) == 2 * FRAMES, out

    by_finger = {0: [], 1: []}
    for arrival, data in received:
        c = _core.io.decode_tip_datagram(data)
        assert isinstance(c, dict), c  # not a reject reason
        s = ts.decode(data)
        assert ts.TipSample(**c) == s
        assert t_start_us <= s.capture_time_us
        assert s.capture_time_us + s.latency_us <= arrival  # stamped before it was sent
        by_finger[s.finger].append(s)
    occluded = d.occluded()
    for k, tips in by_finger.items():
        assert [s.seq for s in tips] == list(range(FRAMES))  # one per frame, in order
        t = np.array([s.capture_time_us for s in tips])
        assert np.all(np.diff(t) > 0)
        # --realtime plays the 60 Hz file at its rate: frame j is grabbed no sooner than j + 1
        # frame periods after the tracker started (its deadlines are absolute). A late host
        # only makes the stamps later; how regular they are is bench/track_bench.py's number.
        assert np.all(t - t_start_us >= (np.arange(FRAMES) + 1) * 1e6 / d.fps - 50), t - t_start_us
        for s in tips:
            assert s.valid == (not occluded[s.seq, k])
            if s.valid:
                assert math.hypot(s.x - d.tips[s.seq, k, 0], s.y - d.tips[s.seq, k, 1]) < 1.5e-3
            else:
                assert math.isnan(s.x) and math.isnan(s.y)
    lat = np.array([s.latency_us for tips in by_finger.values() for s in tips])
    print(f"latency capture -> datagram: median {np.median(lat) / 1e3:.2f} ms, max {lat.max() / 1e3:.2f} ms")
    assert "latency capture -> datagram" in out
