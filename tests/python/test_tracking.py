"""`softgrip track` without a camera (docs/tracking.md, "Testing without a camera").

A renderer (softgrip.tracking.render) draws two PCC fingers, simulated by softgrip.finger.simulate,
with an ArUco marker on each tip, through a tilted pinhole camera, with blur, noise, changing
light and occluded markers, into a lossless FFV1 video. The tracker is calibrated from a
rendered ChArUco board (not from the renderer's homography), runs as `softgrip track` on the
video, and its tips are compared with Finger.tip, which the tracker never sees.
"""
from __future__ import annotations

import csv
import math

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from softgrip.rig import tip_stream as ts
from softgrip.cli import main
from softgrip.tracking import Calibration, CalibrationError, TipTracker
from softgrip.tracking import render
from softgrip.tracking.calibration import (BoardSpec, apply_homography, board_pose,
                                           calibrate_from_board, fit_homography)
from softgrip.tracking.tracker import tip_from_corners

FRAMES = 72
TIP_RMS_LIMIT = 0.3e-3  # m, issue requirement
BOARD_POSE = ((-0.09, -0.01), 0.0)


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    d = render.two_finger_demo(frames=FRAMES)
    root = tmp_path_factory.mktemp("track")
    video = root / "fingers.avi"
    render.write_video(video, d.frames(), fps=d.fps)
    board = root / "board.png"
    cv2.imwrite(str(board), render.render_board(BoardSpec(), board_pose(*BOARD_POSE), d.scene.homography))
    cal = root / "cal.json"
    assert main(["track", "calibrate", "--board", str(board), "--board-origin=-0.09,-0.01",
                 "--out", str(cal), "--marker-size", "0.014",
                 "--finger", "0:0:0,0.008", "--finger", "1:1:0,0.008"]) == 0
    return d, video, cal


def read_log(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def tips_by_frame(rows, frames, fingers=2):
    xy = np.full((frames, fingers, 2), np.nan)
    status = np.full((frames, fingers), -1)
    for r in rows:
        i, k = int(r["seq"]), int(r["finger"])
        xy[i, k] = float(r["x"]), float(r["y"])
        status[i, k] = int(r["status"])
    return xy, status


# ---- calibration ---------------------------------------------------------------------------


@pytest.mark.parametrize("origin,angle", [((-0.09, -0.01), 0.0), ((-0.05, 0.0), math.radians(8))])
def test_board_calibration_recovers_the_camera_homography(origin, angle):
    H_true = render.camera_homography()  # plane -> pixel, known only to the renderer
    spec = BoardSpec()
    pose = board_pose(origin, angle)
    cal = calibrate_from_board(render.render_board(spec, pose, H_true), spec, pose)
    assert cal.reprojection_error_px < 0.5
    assert cal.points >= 30
    # independent check: the fitted mapping against the true one over the board's area
    g = np.stack(np.meshgrid(np.linspace(0, 0.18, 10), np.linspace(0, 0.14, 8)), -1).reshape(-1, 2)
    plane = g @ pose[:2, :2].T + pose[:2, 2]
    err_px = np.linalg.norm(cal.plane_to_pixels(plane) - apply_homography(H_true, plane), axis=1)
    print(f"board calibration: reprojection {cal.reprojection_error_px:.3f} px, "
          f"max error vs truth {err_px.max():.3f} px, RMS {np.sqrt(np.mean(err_px ** 2)):.3f} px")
    assert err_px.max() < 0.5


def test_four_points_give_the_exact_homography():
    H_true = render.camera_homography()
    plane = np.array([[-0.1, 0.0], [0.1, 0.0], [0.1, 0.15], [-0.1, 0.15]])
    H, err = fit_homography(apply_homography(H_true, plane), plane)
    assert err < 1e-4  # px: float round-off of the fit only
    probe = np.array([[0.03, 0.07], [-0.06, 0.12]])
    np.testing.assert_allclose(apply_homography(np.linalg.inv(H), probe), apply_homography(H_true, probe),
                               atol=1e-4)


def test_calibration_file_errors_name_the_key(tmp_path):
    good = Calibration(np.eye(3), (640, 480), 0.1, 4).to_json()
    Calibration.from_json(good)
    bad = dict(good, homography=[[1, 0], [0, 1]])
    with pytest.raises(CalibrationError, match="'homography' must be 3x3"):
        Calibration.from_json(bad)
    bad = dict(good, markers={"size": 0.014, "fingers": [{"finger": 3, "id": 0}]})
    with pytest.raises(CalibrationError, match=r"markers.fingers\[0\].finger"):
        Calibration.from_json(bad)
    bad = {k: v for k, v in good.items() if k != "markers"}
    with pytest.raises(CalibrationError, match="missing key 'markers'"):
        Calibration.from_json(bad)
    p = tmp_path / "cal.json"
    p.write_text('{"format": "softgrip-track-calibration",\n "version": 1,,}')
    with pytest.raises(CalibrationError, match=r"cal.json:2:15"):
        Calibration.load(p)


# ---- geometry of one marker ----------------------------------------------------------------


@settings(max_examples=200)
@given(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.floats(-math.pi, math.pi),
       st.floats(0.005, 0.05), st.floats(-0.02, 0.02), st.floats(-0.02, 0.02))
def test_tip_from_an_exact_square_is_exact(cx, cy, angle, size, du, dv):
    eu = np.array([math.cos(angle), math.sin(angle)])
    ev = np.array([-eu[1], eu[0]])
    signs = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    corners = np.array([cx, cy]) + 0.5 * size * (signs[:, :1] * eu + signs[:, 1:] * ev)
    tip, misfit = tip_from_corners(corners, size, (du, dv))
    np.testing.assert_allclose(tip, np.array([cx, cy]) + du * eu + dv * ev, atol=1e-12)
    assert misfit < 1e-12


# ---- the tracker on the rendered video -----------------------------------------------------


def test_track_recovers_the_tips_and_flags_every_occlusion(demo, tmp_path):
    d, video, cal = demo
    log = tmp_path / "tips.csv"
    assert main(["track", "--video", str(video), "--calibration", str(cal), "--log", str(log)]) == 0
    rows = read_log(log)
    assert len(rows) == 2 * FRAMES
    xy, status = tips_by_frame(rows, FRAMES)
    occluded = d.occluded()
    assert occluded.sum() == 8 + 6  # both kinds of occlusion are in the video
    # occluded -> invalid with NaN, never a filled-in or stale position
    assert np.all(status[occluded] != ts.VALID)
    assert np.all(np.isnan(xy[occluded]))
    # every clear frame measured
    assert np.all(status[~occluded] == ts.VALID)
    err = xy[~occluded] - d.tips[~occluded]
    rms = np.sqrt(np.mean(np.sum(err ** 2, axis=1)))
    bias = err.mean(axis=0)
    se = err.std(axis=0, ddof=1) / math.sqrt(len(err))
    print(f"tip RMS {1e3 * rms:.3f} mm over {len(err)} tips; bias x {1e6 * bias[0]:.1f} +- {1e6 * se[0]:.1f} um, "
          f"y {1e6 * bias[1]:.1f} +- {1e6 * se[1]:.1f} um; max {1e3 * np.abs(err).max():.3f} mm")
    assert rms <= TIP_RMS_LIMIT
    for k in range(2):
        fk = np.sqrt(np.mean(np.sum((xy[~occluded[:, k], k] - d.tips[~occluded[:, k], k]) ** 2, axis=1)))
        assert fk <= TIP_RMS_LIMIT, f"finger {k}: {fk}"


def test_a_marker_of_the_wrong_size_is_rejected_not_measured(demo):
    d, video, cal_path = demo
    cal = Calibration.load(cal_path)
    cal.marker_size *= 1.3  # the calibration says 18 mm, the fingers wear 14 mm markers
    tracker = TipTracker(cal)
    cap = cv2.VideoCapture(str(video))
    for i in range(5):
        ok, frame = cap.read()
        assert ok
        for s in tracker.measure(frame, i, 0):
            assert s.status == ts.REJECTED and math.isnan(s.x)
    cap.release()


def test_full_frame_search_gives_the_same_tips_as_the_roi_search(demo):
    d, video, cal_path = demo
    cal = Calibration.load(cal_path)
    roi, full = TipTracker(cal, roi=True), TipTracker(cal, roi=False)
    cap = cv2.VideoCapture(str(video))
    for i in range(12):
        ok, frame = cap.read()
        assert ok
        a, b = roi.measure(frame, i, 0), full.measure(frame, i, 0)
        for sa, sb in zip(a, b):
            assert sa.status == sb.status
            assert abs(sa.x - sb.x) < 2e-5 and abs(sa.y - sb.y) < 2e-5
    cap.release()


def test_track_refuses_bad_input(demo, tmp_path, capsys):
    d, video, cal = demo
    assert main(["track", "--video", str(tmp_path / "none.avi"), "--calibration", str(cal)]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["track", "--video", str(video), "--calibration", str(tmp_path / "none.json")]) == 2
    assert "none.json" in capsys.readouterr().err
    assert main(["track", "--calibration", str(cal)]) == 2
    assert "--camera N or --video FILE" in capsys.readouterr().err
    assert main(["track", "--video", str(video), "--calibration", str(cal), "--send", "localhost"]) == 2
    assert "HOST:PORT" in capsys.readouterr().err
    assert main(["track", "--camera", "57", "--calibration", str(cal)]) == 2
    assert "camera 57 (/dev/video57): cannot open" in capsys.readouterr().err
    # the headless OpenCV has no windows: a clear refusal, not a traceback
    assert main(["track", "--video", str(video), "--calibration", str(cal), "--show", "--frames", "1"]) == 2
    assert "--show needs an OpenCV build with a GUI" in capsys.readouterr().err
    assert main(["track", "calibrate", "--out", str(tmp_path / "c.json")]) == 2
    assert "--board IMAGE or four or more --point" in capsys.readouterr().err
    assert main(["track", "calibrate", "--board", str(tmp_path / "none.png"), "--out", str(tmp_path / "c.json")]) == 2
    assert "cannot read image" in capsys.readouterr().err
    assert not (tmp_path / "c.json").exists()


# ---- lens distortion -----------------------------------------------------------------------

K_TRUE = np.array([[800.0, 0, 319.5], [0, 800.0, 239.5], [0, 0, 1]])
DIST_TRUE = np.array([-0.25, 0.08, 0.0, 0.0, 0.0])  # a cheap wide webcam lens
VIEWS = [(0, 0), (0.35, 0), (-0.35, 0), (0, 0.35), (0, -0.35), (0.25, 0.25), (-0.25, 0.3)]


@pytest.fixture(scope="module")
def checkerboards(tmp_path_factory):
    root = tmp_path_factory.mktemp("lens")
    paths = []
    for i, (rx, ry) in enumerate(VIEWS):
        img = render.render_checkerboard(K_TRUE, DIST_TRUE, [rx, ry, 0.02 * i], [-0.11, -0.07, 0.45], seed=i)
        paths.append(str(root / f"cb{i}.png"))
        cv2.imwrite(paths[-1], img)
    return paths


def test_lens_calibration_and_known_points_map_distorted_pixels_to_the_plane(checkerboards, tmp_path):
    # the plane 0.35 m in front of the camera, seen straight on; true pixels by cv2.projectPoints
    rvec, tvec = np.array([0.2, -0.1, 0.0]), np.array([-0.1, -0.06, 0.35])

    def seen(plane_xy):
        obj = np.column_stack([plane_xy, np.zeros(len(plane_xy))])
        return cv2.projectPoints(obj, rvec, tvec, K_TRUE, DIST_TRUE)[0].reshape(-1, 2)

    corners = np.array([[0.0, 0.0], [0.2, 0.0], [0.2, 0.12], [0.0, 0.12], [0.1, 0.0], [0.1, 0.12],
                        [0.0, 0.06], [0.2, 0.06]])
    args = ["track", "calibrate", "--image-size", "640x480", "--out", str(tmp_path / "cal.json"),
            "--checkerboard", *checkerboards, "--pattern", "9x6", "--square", "0.025"]
    for (u, v), (x, y) in zip(seen(corners), corners):
        args += ["--point", str(u), str(v), str(x), str(y)]
    assert main(args) == 0
    cal = Calibration.load(tmp_path / "cal.json")
    assert cal.intrinsics_rms_px < 0.2
    g = np.stack(np.meshgrid(np.linspace(0.01, 0.19, 7), np.linspace(0.01, 0.11, 5)), -1).reshape(-1, 2)
    px = seen(g)
    assert np.all((px > 40) & (px < [600, 440]))  # inside the area the checkerboards covered
    err = np.linalg.norm(cal.pixels_to_plane(px) - g, axis=1)
    mm_per_px = 0.35 / 800 * 1e3
    print(f"lens model: max error {1e3 * err.max():.3f} mm ({1e3 * err.max() / mm_per_px:.2f} px) "
          f"over the plane")
    assert err.max() < 0.5 * mm_per_px * 1e-3  # half a pixel
    # the same points without the lens model are off by pixels: the test can see distortion
    flat = Calibration.from_json(dict(cal.to_json(), camera_matrix=None, dist_coeffs=None))
    from softgrip.tracking.calibration import fit_homography as fit
    H, _ = fit(seen(corners), corners)
    flat.homography = H
    assert np.linalg.norm(flat.pixels_to_plane(px) - g, axis=1).max() > 4 * err.max()


@settings(max_examples=100)
@given(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-0.2, 0.2), st.floats(-math.pi, math.pi),
       st.floats(0.01, 0.03))
def test_calibration_and_tip_invert_any_camera(tilt_x, tilt_y, roll, angle, du):
    """Square marker corners seen through any tilted camera, mapped back by a calibration that
    holds that camera's inverse, give the tip exactly: no perspective bias in the centre."""
    H = render.camera_homography(tilt=(tilt_x, tilt_y), roll=roll)
    cal = Calibration(np.linalg.inv(H), (640, 480), 0.0, 4)
    eu = np.array([math.cos(angle), math.sin(angle)])
    ev = np.array([-eu[1], eu[0]])
    c = np.array([0.02, 0.09])
    signs = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
    corners = c + 0.007 * (signs[:, :1] * eu + signs[:, 1:] * ev)
    tip, misfit = tip_from_corners(cal.pixels_to_plane(apply_homography(H, corners)), 0.014, (du, 0.0))
    np.testing.assert_allclose(tip, c + du * eu, atol=1e-9)
    assert misfit < 1e-9


@pytest.mark.parametrize("fraction", [0.01, 0.02, 0.04])
def test_a_marker_with_a_covered_corner_is_never_a_tip_more_than_1_mm_off(demo, fraction):
    """A patch over one corner of finger 0's marker (1-4 % of its area) for every frame: the
    tracker either rejects the marker (its corners no longer fit the calibrated square) or
    measures a tip within 1 mm of the renderer's true tip."""
    d, _, cal = demo
    scene = render.Scene(d.scene.fingers, d.scene.homography,
                         occlusions=[render.Occlusion(0, range(FRAMES), corner=fraction)], seed=3)
    tracker = TipTracker(Calibration.load(cal))
    valid, worst = 0, 0.0
    for i in range(0, FRAMES, 4):
        s = tracker.measure(scene.render(d.q[i], i, i / d.fps), i, 0)[0]
        if s.status == ts.VALID:
            valid += 1
            worst = max(worst, float(np.hypot(s.x - d.tips[i, 0, 0], s.y - d.tips[i, 0, 1])))
        else:
            assert math.isnan(s.x)
    print(f"corner {fraction:.0%}: {valid} of {len(range(0, FRAMES, 4))} valid, worst {1e3 * worst:.2f} mm")
    assert worst <= 1e-3
