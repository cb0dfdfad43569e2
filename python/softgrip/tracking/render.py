"""Synthetic camera frames of the fingers with known truth, for testing the tracker without a
camera (docs/tracking.md, "Testing without a camera").

The fingers are drawn from the PCC model (``Finger.centre_line``) on a plane seen by a pinhole
camera: plane point (x, y, 0) -> pixel by K [r1 r2 t], a homography. Each fingertip carries
an ArUco marker on a white sticker, placed from the model's tip position and tip angle; the
truth is ``Finger.tip`` itself, computed here and never by the tracker's code. Frames are
drawn at 2x resolution and averaged down (so edges are anti-aliased like a real sensor's
pixels), then blurred, lit by a changing gain and gradient, and given sensor noise; chosen
frames have an occluder over a marker (fully, or half of it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import cv2
import numpy as np

from .calibration import undistort_exact
from .markers import FINGER_DICTIONARY, dictionary

SUPERSAMPLE = 2


def camera_homography(size=(640, 480), focal_px=800.0, centre=(0.0, 0.08), distance=0.33,
                      tilt=(0.25, -0.15), roll=0.05) -> np.ndarray:
    """Plane [m] -> pixel homography of a pinhole camera `distance` from the plane point
    `centre`, turned by `tilt` (about the camera's x and y axes, rad) and `roll`."""
    ax, ay = tilt
    Rx = np.array([[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]])
    Ry = np.array([[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]])
    Rz = np.array([[math.cos(roll), -math.sin(roll), 0], [math.sin(roll), math.cos(roll), 0], [0, 0, 1]])
    R = Rx @ Ry @ Rz
    t = np.array([0.0, 0.0, distance]) - R @ np.array([centre[0], centre[1], 0.0])
    K = np.array([[focal_px, 0, (size[0] - 1) / 2], [0, focal_px, (size[1] - 1) / 2], [0, 0, 1]])
    H = K @ np.column_stack([R[:, 0], R[:, 1], t])
    return H / H[2, 2]


def _unit2(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _supersampled(H: np.ndarray, s: int = SUPERSAMPLE) -> np.ndarray:
    # pixel centres: final pixel i is the mean of supersampled pixels s*i .. s*i+s-1
    return np.array([[s, 0, (s - 1) / 2], [0, s, (s - 1) / 2], [0, 0, 1]]) @ H


def _project(H: np.ndarray, pts: np.ndarray) -> np.ndarray:
    p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
    h = p @ H[:, :2].T + H[:, 2]
    return h[:, :2] / h[:, 2:3]


@dataclass
class FingerInScene:
    """One finger of the scene: base position [m] in the plane frame, mirrored (bending
    towards -x) or not, its marker id, and the marker's centre `tip_back` [m] behind the tip
    along the tip tangent."""

    finger: object
    base: tuple = (0.0, 0.0)
    mirror: bool = False
    marker_id: int = 0
    tip_back: float = 0.008
    width: float = 0.018

    def _m(self) -> np.ndarray:
        return np.diag([-1.0, 1.0]) if self.mirror else np.eye(2)

    def tip(self, q) -> np.ndarray:
        return np.asarray(self.base) + self._m() @ np.asarray(self.finger.tip(q))

    def tangent(self, q) -> np.ndarray:
        phi = float(self.finger.tip_angle(q))
        return self._m() @ np.array([math.sin(phi), math.cos(phi)])

    def centre_line(self, q) -> np.ndarray:
        return np.asarray(self.base) + np.asarray(self.finger.centre_line(q, 12)) @ self._m().T

    def marker_corners(self, q, size: float) -> np.ndarray:
        """Printed corners 0..3 (ArUco order) in the plane: the print's down (v) along the
        tangent towards the tip, its right (u) = v turned by -90 degrees."""
        ev = self.tangent(q)
        eu = np.array([ev[1], -ev[0]])
        c = self.tip(q) - self.tip_back * ev
        signs = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)
        return c + 0.5 * size * (signs[:, :1] * eu + signs[:, 1:] * ev)

    @property
    def tip_offset(self) -> tuple:
        return (0.0, self.tip_back)  # in the marker's (u, v) axes


@dataclass
class Occlusion:
    finger: int
    frames: Sequence[int]
    partial: bool = False  # cover half of the marker (else all of it)
    corner: float = 0.0    # > 0: cover only this fraction of the marker's area at its corner 0


@dataclass
class Scene:
    fingers: List[FingerInScene]
    homography: np.ndarray = field(default_factory=camera_homography)
    size: tuple = (640, 480)
    marker_size: float = 0.014
    blur_sigma: float = 0.7
    noise_sigma: float = 2.5
    occlusions: List[Occlusion] = field(default_factory=list)
    seed: int = 0

    def __post_init__(self):
        rng = np.random.default_rng(self.seed)
        w, h = self.size
        low = cv2.resize(rng.uniform(-1, 1, (6, 8)).astype(np.float32), (w * SUPERSAMPLE, h * SUPERSAMPLE),
                         interpolation=cv2.INTER_CUBIC)
        self._background = np.clip(150 + 25 * low, 0, 255).astype(np.float32)
        self._markers: Dict[int, np.ndarray] = {}
        self._rng = np.random.default_rng(self.seed + 1)

    def occluded(self, finger: int, frame: int) -> Optional[Occlusion]:
        for o in self.occlusions:
            if o.finger == finger and frame in o.frames:
                return o
        return None

    def _marker_image(self, marker_id: int) -> np.ndarray:
        if marker_id not in self._markers:
            img = cv2.aruco.generateImageMarker(dictionary(FINGER_DICTIONARY), marker_id, 6 * 20)
            self._markers[marker_id] = img.astype(np.float32)
        return self._markers[marker_id]

    def _warp_into(self, canvas, src, src_to_canvas, value_mask=True):
        """Composites image `src` into `canvas` through homography `src_to_canvas` (ROI only)."""
        h, w = src.shape
        quad = _project(src_to_canvas, np.array([[-0.5, -0.5], [w - 0.5, -0.5], [w - 0.5, h - 0.5], [-0.5, h - 0.5]]))
        x0, y0 = np.maximum(np.floor(quad.min(axis=0)).astype(int) - 2, 0)
        x1, y1 = np.minimum(np.ceil(quad.max(axis=0)).astype(int) + 3, canvas.shape[::-1])
        if x1 <= x0 or y1 <= y0:
            return
        T = np.array([[1, 0, -x0], [0, 1, -y0], [0, 0, 1.0]]) @ src_to_canvas
        out = cv2.warpPerspective(src, T, (x1 - x0, y1 - y0), flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        mask = cv2.warpPerspective(np.ones_like(src), T, (x1 - x0, y1 - y0), flags=cv2.INTER_LINEAR,
                                   borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        roi = canvas[y0:y1, x0:x1]
        roi[:] = mask * out + (1 - mask) * roi

    def _fill(self, canvas, Hs, plane_poly, value):
        pts = np.round(_project(Hs, plane_poly) * 16).astype(np.int32)
        cv2.fillPoly(canvas, [pts], float(value), lineType=cv2.LINE_AA, shift=4)

    def render(self, qs: Sequence, frame: int, t: float) -> np.ndarray:
        """The grey uint8 frame with finger i at angles qs[i]."""
        Hs = _supersampled(self.homography)
        canvas = self._background.copy()
        s = self.marker_size
        for k, f in enumerate(self.fingers):
            q = qs[k]
            line = _project(Hs, f.centre_line(q))
            px_per_m = np.linalg.norm(_project(Hs, [[0.01, 0.08]]) - _project(Hs, [[0.0, 0.08]])) / 0.01
            cv2.polylines(canvas, [np.round(line * 16).astype(np.int32)], False, 85.0,
                          thickness=max(1, int(f.width * px_per_m)), lineType=cv2.LINE_AA, shift=4)
            corners = f.marker_corners(q, s)
            c = corners.mean(axis=0)
            self._fill(canvas, Hs, c + (corners - c) * (8 / 6), 235)  # white sticker, 1 cell margin
            img = self._marker_image(f.marker_id)
            n = img.shape[0]
            # marker image pixel (a, b) -> plane: pixel edges -0.5 and n-0.5 are the printed corners
            A = np.column_stack([(corners[1] - corners[0]) / n, (corners[3] - corners[0]) / n,
                                 corners[0] + 0.5 * ((corners[1] - corners[0]) + (corners[3] - corners[0])) / n])
            self._warp_into(canvas, img, Hs @ np.vstack([A, [0, 0, 1]]))
            occ = self.occluded(k, frame)
            if occ is not None:
                ev = f.tangent(q)
                eu = np.array([ev[1], -ev[0]])
                if occ.corner > 0:  # a right triangle over corner 0 (and the sticker beyond it)
                    leg = s * math.sqrt(2.0 * occ.corner)
                    k0 = corners[0]
                    du, dv = _unit2(corners[1] - corners[0]), _unit2(corners[3] - corners[0])
                    poly = [k0 - 0.5 * leg * (du + dv), k0 + leg * du - 0.5 * leg * dv, k0 - 0.5 * leg * du + leg * dv]
                elif occ.partial:  # a bar over the marker's right half
                    poly = [c - 0.05 * s * eu - 0.9 * s * ev, c + 0.9 * s * eu - 0.9 * s * ev,
                            c + 0.9 * s * eu + 0.9 * s * ev, c - 0.05 * s * eu + 0.9 * s * ev]
                else:
                    poly = [c + 0.9 * s * (a * eu + b * ev) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
                self._fill(canvas, Hs, np.array(poly), 40)
        w, h = self.size
        img = cv2.resize(canvas, (w, h), interpolation=cv2.INTER_AREA)
        if self.blur_sigma > 0:
            img = cv2.GaussianBlur(img, (0, 0), self.blur_sigma)
        x = np.linspace(-0.5, 0.5, w, dtype=np.float32)[None, :]
        gain = 1.0 + 0.25 * math.sin(2 * math.pi * t / 1.1)
        img = gain * img + 30.0 * math.sin(2 * math.pi * t / 0.7) * x
        img += self.noise_sigma * self._rng.standard_normal(img.shape, dtype=np.float32)
        return np.clip(np.round(img), 0, 255).astype(np.uint8)


def render_board(spec, pose: np.ndarray, homography: np.ndarray, size=(640, 480),
                 px_per_square: int = 60, blur_sigma: float = 0.7, noise_sigma: float = 2.5,
                 seed: int = 0) -> np.ndarray:
    """A ChArUco board lying in the plane (board -> plane transform `pose`) seen by the camera."""
    board = spec.board()
    cols, rows = spec.squares
    img = board.generateImage((cols * px_per_square, rows * px_per_square), marginSize=0,
                              borderBits=1).astype(np.float32)
    # board image pixel (a, b) -> board [m]: the pixel edge -0.5 is the board's edge
    k = spec.square / px_per_square
    B = np.array([[k, 0, 0.5 * k], [0, k, 0.5 * k], [0, 0, 1.0]])
    Hs = _supersampled(homography) @ pose @ B
    w, h = size
    canvas = np.full((h * SUPERSAMPLE, w * SUPERSAMPLE), 120, np.float32)
    out = cv2.warpPerspective(img, Hs, canvas.shape[::-1], flags=cv2.INTER_LINEAR)
    mask = cv2.warpPerspective(np.ones_like(img), Hs, canvas.shape[::-1], flags=cv2.INTER_LINEAR)
    canvas = mask * out + (1 - mask) * canvas
    frame = cv2.resize(canvas, (w, h), interpolation=cv2.INTER_AREA)
    if blur_sigma > 0:
        frame = cv2.GaussianBlur(frame, (0, 0), blur_sigma)
    frame += np.random.default_rng(seed).normal(0, noise_sigma, frame.shape).astype(np.float32)
    return np.clip(np.round(frame), 0, 255).astype(np.uint8)


def write_video(path, frames, fps: float = 60.0, codec: str = "FFV1") -> None:
    """Frames (grey uint8) to a video file; FFV1 is lossless, so the test sees what was drawn."""
    frames = list(frames)
    h, w = frames[0].shape[:2]
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*codec), fps, (w, h), False)
    if not out.isOpened():
        raise RuntimeError(f"{path}: OpenCV cannot write codec {codec}")
    for f in frames:
        out.write(f)
    out.release()


@dataclass
class Demo:
    """A rendered test scene: angles per frame and finger, true tips, the occluded frames."""

    scene: Scene
    q: np.ndarray        # (frames, fingers, n) bending angles
    tips: np.ndarray     # (frames, fingers, 2) true tips [m], Finger.tip in the plane frame
    fps: float

    def occluded(self) -> np.ndarray:
        """(frames, fingers) bool: the marker of that finger is covered in that frame."""
        f, k = self.tips.shape[:2]
        return np.array([[self.scene.occluded(j, i) is not None for j in range(k)] for i in range(f)])

    def frames(self):
        for i in range(len(self.q)):
            yield self.scene.render(self.q[i], i, i / self.fps)


def two_finger_demo(frames: int = 90, fps: float = 60.0, seed: int = 0, finger=None,
                    homography: Optional[np.ndarray] = None) -> Demo:
    """Two thesis fingers facing each other (bases at x = -/+0.095 m), driven by sinusoidal
    pressures through ``softgrip.finger.simulate``; finger 0's marker fully covered for frames
    30-37, finger 1's half covered for frames 60-65."""
    from ..finger.model import Finger
    from ..finger.simulate import simulate

    f = finger or Finger.thesis()
    dt, T = 1.0 / fps, (frames - 1) / fps
    qs = []
    for k, phase in enumerate((0.0, 1.3)):
        p = (lambda t, ph=phase: np.array([0.45 + 0.35 * math.sin(2 * math.pi * 0.8 * t + ph),
                                           0.45 + 0.35 * math.sin(2 * math.pi * 1.1 * t + 1 + ph)]))
        q0 = [0.45 * f.alpha[0] / f.stiffness[0], 0.45 * f.alpha[1] / f.stiffness[1]]
        qs.append(simulate(f, q0, [0.0, 0.0], p, dt=dt, duration=T).q)
    q = np.stack(qs, axis=1)
    fingers = [FingerInScene(f, base=(-0.095, 0.0), mirror=False, marker_id=0),
               FingerInScene(f, base=(0.095, 0.0), mirror=True, marker_id=1)]
    occ = [Occlusion(0, range(30, 38)), Occlusion(1, range(60, 66), partial=True)]
    scene = Scene(fingers, homography if homography is not None else camera_homography(),
                  occlusions=occ, seed=seed)
    tips = np.array([[fs.tip(q[i, j]) for j, fs in enumerate(fingers)] for i in range(frames)])
    return Demo(scene, q, tips, fps)


def render_checkerboard(K: np.ndarray, dist: np.ndarray, rvec, tvec, pattern=(9, 6), square=0.025,
                        size=(640, 480), px_per_square: int = 40, noise_sigma: float = 2.0,
                        seed: int = 0) -> np.ndarray:
    """A checkerboard (`pattern` inner corners, first inner corner at the board origin) seen by
    a camera with matrix K and lens distortion `dist` (OpenCV's model) from pose rvec, tvec:
    drawn through the pinhole homography, then distorted by looking up, for every distorted
    pixel, its undistorted position (iterated to convergence) in the pinhole image."""
    cols, rows = pattern[0] + 1, pattern[1] + 1
    m = 1  # white margin, in squares
    img = np.full(((rows + 2 * m) * px_per_square, (cols + 2 * m) * px_per_square), 230, np.float32)
    for j in range(rows):
        for i in range(cols):
            if (i + j) % 2 == 0:
                y0, x0 = (j + m) * px_per_square, (i + m) * px_per_square
                img[y0:y0 + px_per_square, x0:x0 + px_per_square] = 25
    k = square / px_per_square
    o = (m + 1) * px_per_square - 0.5  # pixel-edge position of the first inner corner
    B = np.array([[k, 0, -o * k], [0, k, -o * k], [0, 0, 1.0]])
    R, _ = cv2.Rodrigues(np.asarray(rvec, dtype=np.float64))
    H = K @ np.column_stack([R[:, 0], R[:, 1], np.asarray(tvec, dtype=np.float64).ravel()]) @ B
    w, h = size
    pinhole = cv2.warpPerspective(img, H, (w, h), flags=cv2.INTER_LINEAR, borderValue=120)
    grid = np.stack(np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64)), -1)
    und = undistort_exact(grid.reshape(-1, 1, 2), K, dist).reshape(h, w, 2).astype(np.float32)
    frame = cv2.remap(pinhole, und[..., 0], und[..., 1], cv2.INTER_LINEAR, borderValue=120)
    frame = cv2.GaussianBlur(frame, (0, 0), 0.6)
    frame += noise_sigma * np.random.default_rng(seed).standard_normal(frame.shape, dtype=np.float32)
    return np.clip(np.round(frame), 0, 255).astype(np.uint8)
