"""``softgrip track``: fingertip positions from a camera or a video, sent as the UDP tip
stream (docs/tracking.md, docs/protocol.md "Tip stream"); ``softgrip track calibrate``: the
pixel -> plane calibration."""
from __future__ import annotations

import csv
import math
import socket
import sys
import time
from pathlib import Path

import numpy as np

DEFAULT_CALIBRATION = "track_calibration.json"


def _user_error(msg: str):
    from . import UserError

    return UserError(msg)


def _monotonic_us() -> int:
    return time.monotonic_ns() // 1000  # CLOCK_MONOTONIC, the clock of the tip stream


# ---- frame sources ---------------------------------------------------------------------------


def frames(args):
    """(frame, capture_time_us) from the camera or the video; the timestamp is taken when the
    frame has arrived (after grab), on CLOCK_MONOTONIC."""
    import cv2

    if args.camera is not None:
        cap = cv2.VideoCapture(args.camera, cv2.CAP_V4L2)
        if cap.isOpened():
            cap.set(cv2.CAP_PROP_BUFFERSIZE, 1)  # never work on a queued, old frame
        where = f"camera {args.camera} (/dev/video{args.camera})"
    else:
        if not Path(args.video).is_file():
            raise _user_error(f"--video {args.video}: no such file")
        cap = cv2.VideoCapture(str(args.video))
        where = f"--video {args.video}"
    if not cap.isOpened():
        raise _user_error(f"{where}: cannot open")
    period = 0.0
    if args.video and args.realtime:
        fps = cap.get(cv2.CAP_PROP_FPS)
        period = 1.0 / fps if fps and fps > 0 else 1.0 / 60.0
    driver_stamps = args.camera is not None and args.stamp == "driver"
    args.implausible_stamps = 0
    next_t = time.monotonic()
    try:
        while True:
            if period:
                next_t += period
                time.sleep(max(0.0, next_t - time.monotonic()))
            ok = cap.grab()
            t_us = _monotonic_us()
            if not ok:
                return
            if driver_stamps:
                t_us = _driver_stamp(cap, t_us, args)
            ok, frame = cap.retrieve()
            if not ok:
                return
            yield frame, t_us
    finally:
        cap.release()


def _driver_stamp(cap, arrival_us: int, args) -> int:
    """The V4L2 buffer timestamp (set by the driver when the frame was captured; CLOCK_MONOTONIC
    on UVC cameras), which OpenCV's V4L2 backend returns as CAP_PROP_POS_MSEC. Used only when
    plausible: not after the frame's arrival and at most 1 s before it; else the arrival time
    (counted and reported)."""
    import cv2

    t_us = int(round(cap.get(cv2.CAP_PROP_POS_MSEC) * 1000.0))
    if arrival_us - 1_000_000 <= t_us <= arrival_us:
        return t_us
    args.implausible_stamps += 1
    return arrival_us


class Sender:
    def __init__(self, target: str):
        host, sep, port = target.rpartition(":")
        if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
            raise _user_error(f"--send {target}: expected HOST:PORT")
        try:
            self.addr = socket.getaddrinfo(host, int(port), socket.AF_INET, socket.SOCK_DGRAM)[0][4]
        except socket.gaierror as exc:
            raise _user_error(f"--send {target}: {exc.strerror}") from None
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.errors = 0

    def send(self, data: bytes) -> None:
        try:
            self.sock.sendto(data, self.addr)
        except OSError:  # e.g. ECONNREFUSED from an earlier datagram: the next one may land
            self.errors += 1


LOG_COLUMNS = ["seq", "finger", "status", "capture_time_us", "latency_us", "x", "y", "quality_um"]


def _overlay(frame, samples, cal):
    import cv2

    img = frame if frame.ndim == 3 else cv2.cvtColor(frame, cv2.COLOR_GRAY2BGR)
    img = img.copy()
    for s in samples:
        if s.valid:
            u, v = cal.plane_to_pixels(np.array([[s.x, s.y]]))[0]
            cv2.drawMarker(img, (int(round(u)), int(round(v))), (0, 255, 0), cv2.MARKER_CROSS, 16, 2)
        cv2.putText(img, f"finger {s.finger}: " + (f"{1e3 * s.x:.1f}, {1e3 * s.y:.1f} mm" if s.valid else "LOST"),
                    (10, 20 + 20 * s.finger), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 255, 0) if s.valid else (0, 0, 255), 1)
    return img


def _track(args) -> int:
    from ..rig import tip_stream as ts
    from ..tracking import Calibration, TipTracker

    if args.track_command == "calibrate":
        return _calibrate(args)
    if (args.camera is None) == (args.video is None):
        raise _user_error("give one of --camera N or --video FILE")
    cal = Calibration.load(args.calibration)
    tracker = TipTracker(cal, roi=not args.no_roi)
    sender = Sender(args.send) if args.send else None
    log_file = open(args.log, "w", newline="") if args.log else None
    writer = csv.writer(log_file) if log_file else None
    if writer:
        writer.writerow(LOG_COLUMNS)
    show = None
    if args.show:
        import cv2

        show = cv2
    latencies, work, counts = [], [], {}
    seq = 0
    t_start = time.monotonic()
    try:
        for frame, t_us in frames(args):
            if seq == 0 and (frame.shape[1], frame.shape[0]) != tuple(cal.image_size):
                raise _user_error(f"frame size {frame.shape[1]}x{frame.shape[0]} differs from the calibration's "
                                  f"{cal.image_size[0]}x{cal.image_size[1]} ({args.calibration})")
            samples = tracker.measure(frame, seq, t_us)
            for s in samples:
                lat = _monotonic_us() - t_us
                s = ts.with_latency(s, lat)
                if sender:
                    sender.send(ts.encode(s))
                latencies.append(lat)
                counts.setdefault(s.finger, [0, 0, 0])[s.status] += 1
                if writer:
                    writer.writerow([s.seq, s.finger, s.status, s.capture_time_us, s.latency_us,
                                     repr(s.x), repr(s.y), s.quality_um])
            work.append(_monotonic_us() - t_us)
            if show is not None:
                try:
                    show.imshow("softgrip track", _overlay(frame, samples, cal))
                    if show.waitKey(1) & 0xFF in (27, ord("q")):
                        break
                except show.error:
                    raise _user_error("--show needs an OpenCV build with a GUI (pip install opencv-python; "
                                      "the headless wheel has none)") from None
            seq += 1
            if args.frames and seq >= args.frames:
                break
    except KeyboardInterrupt:
        pass
    finally:
        if log_file:
            log_file.close()
    elapsed = time.monotonic() - t_start
    _summary(seq, elapsed, counts, latencies, work, sender)
    if getattr(args, "implausible_stamps", 0):
        print(f"--stamp driver: {args.implausible_stamps} frames had an implausible driver timestamp "
              "(used the arrival time)")
    return 0


def _summary(frames_done, elapsed, counts, latencies, work, sender):
    print(f"frames: {frames_done} in {elapsed:.2f} s ({frames_done / elapsed if elapsed else math.nan:.1f} frames/s)")
    for f in sorted(counts):
        v, lost, rej = counts[f]
        print(f"finger {f}: {v} valid, {lost} lost, {rej} rejected")
    if latencies:
        lat = np.asarray(latencies) / 1e3
        print(f"latency capture -> datagram [ms]: median {np.median(lat):.2f}, "
              f"p95 {np.percentile(lat, 95):.2f}, max {lat.max():.2f}")
        print(f"processing per frame [ms]: median {np.median(work) / 1e3:.2f}, max {np.max(work) / 1e3:.2f}")
    if sender:
        print(f"datagrams sent to {sender.addr[0]}:{sender.addr[1]}: {len(latencies) - sender.errors}"
              + (f" ({sender.errors} send errors)" if sender.errors else ""))


# ---- calibrate -------------------------------------------------------------------------------


def _pair(text: str, what: str, conv=float, sep=","):
    try:
        a, b = (conv(v) for v in text.replace("x", sep).split(sep))
        return a, b
    except ValueError:
        raise _user_error(f"{what} {text}: expected two numbers A{sep}B") from None


def _finger_markers(specs):
    from ..tracking import FingerMarker

    out = []
    for spec in specs or ["0:0:0,0"]:
        parts = spec.split(":")
        try:
            finger, mid = int(parts[0]), int(parts[1])
            off = _pair(parts[2], "--finger") if len(parts) > 2 else (0.0, 0.0)
            if len(parts) > 3:
                raise ValueError
        except (ValueError, IndexError):
            raise _user_error(f"--finger {spec}: expected FINGER:ID[:DU,DV] (DU, DV in metres)") from None
        out.append(FingerMarker(finger, mid, off))
    return out


def _calibrate(args) -> int:
    import cv2

    from ..tracking.calibration import (BoardSpec, Calibration, board_pose, calibrate_from_board,
                                        calibrate_from_points, intrinsics_from_checkerboards,
                                        undistort_exact)

    common = dict(marker_size=args.marker_size, fingers=_finger_markers(args.finger))
    K = dist = rms = None
    if args.checkerboard:
        pattern = tuple(int(v) for v in _pair(args.pattern, "--pattern", int, "x"))
        K, dist, rms = intrinsics_from_checkerboards(args.checkerboard, pattern, args.square)
    if (args.board is None) == (not args.point):
        raise _user_error("give --board IMAGE or four or more --point U V X Y")
    if args.board:
        img = cv2.imread(args.board, cv2.IMREAD_GRAYSCALE)
        if img is None:
            raise _user_error(f"--board {args.board}: cannot read image")
        cols, rows = (int(v) for v in _pair(args.board_squares, "--board-squares", int, "x"))
        spec = BoardSpec((cols, rows), args.board_square, args.board_marker)
        pose = board_pose(_pair(args.board_origin, "--board-origin"), math.radians(args.board_angle))
        cal = calibrate_from_board(img, spec, pose, camera_matrix=K, dist_coeffs=dist, **common)
    else:
        if len(args.point) < 4:
            raise _user_error(f"--point: need at least 4, got {len(args.point)}")
        if not args.image_size:
            raise _user_error("--point needs --image-size WxH")
        size = _pair(args.image_size, "--image-size", int, "x")
        px = np.array([[p[0], p[1]] for p in args.point])
        plane = np.array([[p[2], p[3]] for p in args.point])
        if K is not None:
            px = undistort_exact(px.reshape(-1, 1, 2), K, dist).reshape(-1, 2)
        cal = calibrate_from_points(px, plane, size, camera_matrix=K, dist_coeffs=dist, **common)
    cal.intrinsics_rms_px = rms
    cal.save(args.out)
    print(f"{args.out}: {cal.method}, {cal.points} points, reprojection error {cal.reprojection_error_px:.3f} px"
          + (f", lens RMS {rms:.3f} px" if rms is not None else ""))
    return 0


def register(sub) -> None:
    p = sub.add_parser("track", help="fingertip tracking by camera: UDP tip stream (docs/tracking.md)",
                       description="Finds the ArUco marker on each fingertip, maps it to metres in the "
                                   "calibrated plane and sends/logs one tip datagram per finger per frame "
                                   "(an unseen marker: an invalid tip, never a stale one). "
                                   "'softgrip track calibrate -h' for the calibration.")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--camera", type=int, metavar="N", help="V4L2 camera /dev/videoN")
    src.add_argument("--video", metavar="FILE", help="video file")
    p.add_argument("--calibration", default=DEFAULT_CALIBRATION, metavar="CAL.json",
                   help=f"from 'softgrip track calibrate' (default {DEFAULT_CALIBRATION})")
    p.add_argument("--send", metavar="HOST:PORT", help="send the tip datagrams (UDP) there")
    p.add_argument("--log", metavar="tips.csv", help="write every tip to this CSV")
    p.add_argument("--show", action="store_true", help="show the frames with the tips (needs a GUI OpenCV)")
    p.add_argument("--realtime", action="store_true", help="--video: play at the file's frame rate")
    p.add_argument("--frames", type=int, default=0, help="stop after N frames (0: until the end)")
    p.add_argument("--no-roi", action="store_true", help="search the full frame every time (slower)")
    p.add_argument("--stamp", choices=["arrival", "driver"], default="arrival",
                   help="capture timestamp: when the frame arrived (default), or the V4L2 driver's "
                        "buffer time (--camera; falls back to arrival when implausible)")
    p.set_defaults(func=_track, track_command=None)

    tsub = p.add_subparsers(dest="track_command", metavar="calibrate")
    c = tsub.add_parser("calibrate", help="pixel -> plane homography from a board image or known points",
                        description="Fits the pixel -> plane homography (least squares) and saves it with "
                                    "its reprojection error, plus which marker is on which finger.")
    c.add_argument("--out", default=DEFAULT_CALIBRATION, help=f"calibration JSON (default {DEFAULT_CALIBRATION})")
    c.add_argument("--board", metavar="IMAGE", help="image of a ChArUco board lying in the marker plane")
    c.add_argument("--board-squares", default="9x7", help="board squares COLSxROWS (default 9x7)")
    c.add_argument("--board-square", type=float, default=0.020, help="square side [m] (default 0.020)")
    c.add_argument("--board-marker", type=float, default=0.015, help="board marker side [m] (default 0.015)")
    c.add_argument("--board-origin", default="0,0", help="board origin X,Y [m] in the plane frame (write --board-origin=-0.09,0 for negatives)")
    c.add_argument("--board-angle", type=float, default=0.0, help="board x axis angle [deg] in the plane frame")
    c.add_argument("--point", nargs=4, type=float, action="append", metavar=("U", "V", "X", "Y"),
                   help="pixel U V at plane point X Y [m]; four or more instead of --board")
    c.add_argument("--image-size", metavar="WxH", help="with --point: the camera's frame size")
    c.add_argument("--checkerboard", nargs="+", metavar="IMAGE", help="checkerboard images (globs) for lens distortion")
    c.add_argument("--pattern", default="9x6", help="checkerboard inner corners COLSxROWS (default 9x6)")
    c.add_argument("--square", type=float, default=0.025, help="checkerboard square [m] (default 0.025)")
    c.add_argument("--marker-size", type=float, default=0.014, help="fingertip marker side [m] (default 0.014)")
    c.add_argument("--finger", action="append", metavar="FINGER:ID[:DU,DV]",
                   help="finger 0/1 wears ArUco DICT_4X4_50 id ID; tip at DU,DV [m] from the marker centre "
                        "along its right/down axes (default 0:0:0,0; repeat for two fingers)")
    c.set_defaults(func=_track, track_command="calibrate")
