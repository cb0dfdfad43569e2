"""The pixel -> plane mapping of `softgrip track`, saved as JSON (docs/tracking.md).

A homography H maps an (undistorted) pixel to metres in the plane the fingertip markers
move in: the finger base frame for one finger, the gripper frame for two. It is fitted by
least squares to point pairs from a ChArUco board lying in that plane (its sub-pixel
chessboard corners), or to four or more points whose plane coordinates are known. Lens
distortion, when a set of checkerboard images is given, comes from ``cv2.calibrateCamera``;
pixels are then undistorted before H is applied. The JSON also says which ArUco id sits on
which finger, the marker size and where the tip is relative to the marker.
"""
from __future__ import annotations

import glob
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence

import cv2
import numpy as np

from .markers import BOARD_DICTIONARY, FINGER_DICTIONARY, dictionary, to_grey

FORMAT = "softgrip-track-calibration"
VERSION = 1


class CalibrationError(ValueError):
    """A calibration that cannot be made or read; the message names the file, key or image."""


@dataclass(frozen=True)
class FingerMarker:
    """ArUco `marker_id` on finger `finger`; the tip is at `tip_offset` [m] from the marker's
    centre along the marker's own axes (u: the printed marker's right, v: its down)."""

    finger: int
    marker_id: int
    tip_offset: tuple = (0.0, 0.0)


@dataclass(frozen=True)
class BoardSpec:
    """A ChArUco board: `squares` (columns, rows), square and marker side [m]."""

    squares: tuple = (9, 7)
    square: float = 0.020
    marker: float = 0.015
    dictionary: str = BOARD_DICTIONARY

    def board(self):
        return cv2.aruco.CharucoBoard(tuple(int(v) for v in self.squares), self.square,
                                      self.marker, dictionary(self.dictionary))


@dataclass
class Calibration:
    homography: np.ndarray  # 3x3, undistorted pixel -> plane [m]
    image_size: tuple
    reprojection_error_px: float
    points: int
    marker_size: float = 0.014
    fingers: List[FingerMarker] = field(default_factory=lambda: [FingerMarker(0, 0)])
    dictionary: str = FINGER_DICTIONARY
    camera_matrix: Optional[np.ndarray] = None
    dist_coeffs: Optional[np.ndarray] = None
    intrinsics_rms_px: Optional[float] = None
    method: str = ""

    def undistort(self, pixels: np.ndarray) -> np.ndarray:
        px = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
        if self.camera_matrix is None:
            return px
        return undistort_exact(px.reshape(-1, 1, 2), self.camera_matrix, self.dist_coeffs).reshape(-1, 2)

    def pixels_to_plane(self, pixels: np.ndarray) -> np.ndarray:
        """(k, 2) pixels -> (k, 2) plane coordinates [m]."""
        return apply_homography(self.homography, self.undistort(pixels))

    def plane_to_pixels(self, plane: np.ndarray) -> np.ndarray:
        """(k, 2) plane points -> undistorted pixels (for drawing and reprojection)."""
        return apply_homography(np.linalg.inv(self.homography), plane)

    # ---- JSON --------------------------------------------------------------------------
    def to_json(self) -> dict:
        def arr(a):
            return None if a is None else np.asarray(a, dtype=float).tolist()

        return {
            "format": FORMAT, "version": VERSION, "method": self.method,
            "image_size": list(self.image_size),
            "homography": arr(self.homography),
            "reprojection_error_px": self.reprojection_error_px, "points": self.points,
            "camera_matrix": arr(self.camera_matrix), "dist_coeffs": arr(self.dist_coeffs),
            "intrinsics_rms_px": self.intrinsics_rms_px,
            "markers": {"dictionary": self.dictionary, "size": self.marker_size,
                        "fingers": [{"finger": f.finger, "id": f.marker_id,
                                     "tip_offset": list(f.tip_offset)} for f in self.fingers]},
        }

    def save(self, path) -> None:
        Path(path).write_text(json.dumps(self.to_json(), indent=2) + "\n")

    @classmethod
    def load(cls, path) -> "Calibration":
        try:
            data = json.loads(Path(path).read_text())
        except json.JSONDecodeError as exc:
            raise CalibrationError(f"{path}:{exc.lineno}:{exc.colno}: {exc.msg}") from None
        except OSError as exc:
            raise CalibrationError(f"{path}: {exc.strerror}") from None
        return cls.from_json(data, str(path))

    @classmethod
    def from_json(cls, d: dict, where: str = "calibration") -> "Calibration":
        def need(obj, key, ctx):
            if not isinstance(obj, dict) or key not in obj:
                raise CalibrationError(f"{where}: missing key '{ctx}{key}'")
            return obj[key]

        def matrix(v, shape, key):
            try:
                a = np.asarray(v, dtype=float)
            except (TypeError, ValueError):
                a = None
            if a is None or a.shape != shape or not np.all(np.isfinite(a)):
                raise CalibrationError(f"{where}: '{key}' must be {shape[0]}x{shape[1]} finite numbers" if len(shape) == 2
                                       else f"{where}: '{key}' must be {shape[0]} finite numbers")
            return a

        if d.get("format") != FORMAT:
            raise CalibrationError(f"{where}: not a softgrip track calibration ('format' != '{FORMAT}')")
        if d.get("version") != VERSION:
            raise CalibrationError(f"{where}: 'version' {d.get('version')} not supported (expected {VERSION})")
        H = matrix(need(d, "homography", ""), (3, 3), "homography")
        if abs(np.linalg.det(H)) < 1e-300:
            raise CalibrationError(f"{where}: 'homography' is singular")
        size = matrix(need(d, "image_size", ""), (2,), "image_size")
        m = need(d, "markers", "")
        msize = float(need(m, "size", "markers."))
        if not (math.isfinite(msize) and msize > 0):
            raise CalibrationError(f"{where}: 'markers.size' must be a positive length in metres")
        fingers = []
        for k, f in enumerate(need(m, "fingers", "markers.")):
            ctx = f"markers.fingers[{k}]."
            fid, mid = int(need(f, "finger", ctx)), int(need(f, "id", ctx))
            if not 0 <= fid <= 1:
                raise CalibrationError(f"{where}: '{ctx}finger' must be 0 or 1")
            off = matrix(f.get("tip_offset", [0.0, 0.0]), (2,), ctx + "tip_offset")
            fingers.append(FingerMarker(fid, mid, tuple(off)))
        if not fingers or len({f.finger for f in fingers}) != len(fingers) or \
                len({f.marker_id for f in fingers}) != len(fingers):
            raise CalibrationError(f"{where}: 'markers.fingers' needs 1 or 2 entries with distinct finger and id")
        K = d.get("camera_matrix")
        dist = d.get("dist_coeffs")
        if (K is None) != (dist is None):
            raise CalibrationError(f"{where}: 'camera_matrix' and 'dist_coeffs' go together")
        if K is not None:
            K = matrix(K, (3, 3), "camera_matrix")
            dist = np.asarray(dist, dtype=float).ravel()
            if dist.size not in (4, 5, 8, 12, 14) or not np.all(np.isfinite(dist)):
                raise CalibrationError(f"{where}: 'dist_coeffs' must be 4, 5, 8, 12 or 14 finite numbers")
        dictionary(m.get("dictionary", FINGER_DICTIONARY))
        return cls(H, (int(size[0]), int(size[1])), float(d.get("reprojection_error_px", math.nan)),
                   int(d.get("points", 0)), msize, fingers, m.get("dictionary", FINGER_DICTIONARY),
                   K, dist, d.get("intrinsics_rms_px"), str(d.get("method", "")))


def undistort_exact(pixels: np.ndarray, K: np.ndarray, dist: np.ndarray) -> np.ndarray:
    """Distorted -> undistorted pixels (same camera matrix), iterated to 1e-10: OpenCV's
    default of 5 iterations leaves tenths of a pixel at the image corners of a wide lens."""
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-10)
    src = np.asarray(pixels, dtype=np.float64)
    if hasattr(cv2, "undistortPointsIter"):  # OpenCV 4.x
        return cv2.undistortPointsIter(src, K, dist, None, K, crit)
    return cv2.undistortPoints(src, K, dist, R=None, P=K, criteria=crit)  # 5.x


def apply_homography(H: np.ndarray, pts: np.ndarray) -> np.ndarray:
    p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
    h = p @ H[:, :2].T + H[:, 2]
    return h[:, :2] / h[:, 2:3]


def fit_homography(pixels: np.ndarray, plane: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares H (pixel -> plane) and the RMS reprojection error [px] of the plane
    points mapped back into the image."""
    pixels = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
    plane = np.asarray(plane, dtype=np.float64).reshape(-1, 2)
    if len(pixels) < 4:
        raise CalibrationError(f"a homography needs at least 4 points, got {len(pixels)}")
    # Fit plane -> pixel (the direction the error is measured in), then invert.
    G, _ = cv2.findHomography(plane, pixels, 0)
    if G is None:
        raise CalibrationError("the points do not determine a homography (collinear?)")
    err = apply_homography(G, plane) - pixels
    H = np.linalg.inv(G)
    return H / H[2, 2], float(np.sqrt(np.mean(np.sum(err ** 2, axis=1))))


def board_pose(origin: Sequence[float] = (0.0, 0.0), angle: float = 0.0) -> np.ndarray:
    """3x3 board -> plane transform: the board's x axis turned by `angle` [rad], its origin at
    `origin` [m] in the plane frame."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, origin[0]], [s, c, origin[1]], [0.0, 0.0, 1.0]])


def detect_board(image: np.ndarray, spec: BoardSpec) -> tuple[np.ndarray, np.ndarray]:
    """Sub-pixel ChArUco corners of `image`: (pixels (k, 2), board coordinates (k, 2) [m])."""
    board = spec.board()
    detector = cv2.aruco.CharucoDetector(board)
    corners, ids, _, _ = detector.detectBoard(to_grey(image))
    if ids is None or len(ids) < 4:
        raise CalibrationError(f"board: found {0 if ids is None else len(ids)} ChArUco corners, need >= 4 "
                               f"(squares {spec.squares[0]}x{spec.squares[1]}, {spec.dictionary})")
    obj = np.asarray(board.getChessboardCorners())[ids.ravel(), :2]
    return corners.reshape(-1, 2).astype(np.float64), obj.astype(np.float64)


def intrinsics_from_checkerboards(paths: Sequence[str], pattern: tuple, square: float):
    """Camera matrix, distortion and RMS [px] from checkerboard images (cv2.calibrateCamera)."""
    files = sorted(p for g in paths for p in (glob.glob(g) or [g]))
    obj = np.zeros((pattern[0] * pattern[1], 3), np.float32)
    obj[:, :2] = np.mgrid[0:pattern[0], 0:pattern[1]].T.reshape(-1, 2) * square
    objs, imgs, size = [], [], None
    for f in files:
        img = cv2.imread(f, cv2.IMREAD_GRAYSCALE)
        if img is None:
            raise CalibrationError(f"{f}: cannot read image")
        if size is not None and img.shape[::-1] != size:
            raise CalibrationError(f"{f}: size {img.shape[::-1]} differs from {size}")
        size = img.shape[::-1]
        ok, c = cv2.findChessboardCorners(img, pattern)
        if not ok:
            raise CalibrationError(f"{f}: no {pattern[0]}x{pattern[1]} checkerboard found")
        c = cv2.cornerSubPix(img, c, (5, 5), (-1, -1),
                             (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-3))
        objs.append(obj)
        imgs.append(c)
    if len(objs) < 3:
        raise CalibrationError(f"lens calibration needs >= 3 checkerboard images, got {len(objs)}")
    # k3 fixed at 0: with a few views it trades off against k1, k2 and extrapolates badly
    # towards the image corners; two radial terms suit the usual webcam lens.
    rms, K, dist, _, _ = cv2.calibrateCamera(objs, imgs, size, None, None, flags=cv2.CALIB_FIX_K3)
    return K, dist.ravel(), float(rms)


def calibrate_from_board(image: np.ndarray, spec: BoardSpec, pose: np.ndarray, **kw) -> Calibration:
    pixels, board_xy = detect_board(image, spec)
    K, dist = kw.pop("camera_matrix", None), kw.pop("dist_coeffs", None)
    if K is not None:
        pixels = undistort_exact(pixels.reshape(-1, 1, 2), K, dist).reshape(-1, 2)
    plane = (board_xy @ pose[:2, :2].T) + pose[:2, 2]
    H, err = fit_homography(pixels, plane)
    h, w = to_grey(image).shape
    return Calibration(H, (w, h), err, len(pixels), camera_matrix=K, dist_coeffs=dist,
                       method=f"ChArUco board {spec.squares[0]}x{spec.squares[1]}", **kw)


def calibrate_from_points(pixels, plane, image_size, **kw) -> Calibration:
    H, err = fit_homography(pixels, plane)
    return Calibration(H, tuple(image_size), err, len(np.asarray(pixels).reshape(-1, 2)),
                       method="known points", **kw)
