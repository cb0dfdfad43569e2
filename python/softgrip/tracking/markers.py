"""ArUco marker detection with a region-of-interest search.

The fingertip markers come from the 4x4 dictionary (50 ids), the calibration board from
the 5x5 one, so a board left in view is never taken for a fingertip. Corners are refined to
sub-pixel precision (OpenCV's corner refinement), which is what the 0.3 mm accuracy rests on.

Speed: the full-frame detector looks at every contour of the image; after a marker has been
seen, the next frame is searched first in a window around its last corners (a few times the
marker's size), and the full frame only for the markers not found there.
"""
from __future__ import annotations

from typing import Dict, Iterable

import cv2
import numpy as np

FINGER_DICTIONARY = "DICT_4X4_50"
BOARD_DICTIONARY = "DICT_5X5_100"


def dictionary(name: str):
    code = getattr(cv2.aruco, name, None)
    if not name.startswith("DICT_") or code is None:
        raise ValueError(f"unknown ArUco dictionary '{name}' (e.g. {FINGER_DICTIONARY})")
    return cv2.aruco.getPredefinedDictionary(code)


def detector_parameters() -> "cv2.aruco.DetectorParameters":
    p = cv2.aruco.DetectorParameters()
    # Two adaptive-threshold windows (7 and 23 px) instead of OpenCV's three (3, 13, 23):
    # ~27 % less time per full-frame search (docs/benchmarks.md), still a small window for
    # markers of ~6 px cells and a large one for close-up markers. Contours shorter than 5 %
    # of the frame (a marker under ~8 px a side, too small to decode) are not even tried.
    p.adaptiveThreshWinSizeMin = 7
    p.adaptiveThreshWinSizeMax = 23
    p.adaptiveThreshWinSizeStep = 16
    p.minMarkerPerimeterRate = 0.05
    p.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    p.cornerRefinementWinSize = 4
    p.cornerRefinementMaxIterations = 40
    p.cornerRefinementMinAccuracy = 0.01
    return p


class MarkerDetector:
    """Finds the markers `ids` in grey frames; returns {id: corners (4, 2) float64, pixels}."""

    def __init__(self, ids: Iterable[int], dictionary_name: str = FINGER_DICTIONARY,
                 roi_margin: float = 1.5):
        self.ids = [int(i) for i in ids]
        self._detector = cv2.aruco.ArucoDetector(dictionary(dictionary_name), detector_parameters())
        self._last: Dict[int, np.ndarray] = {}
        self.roi_margin = roi_margin  # window half-size beyond the marker, in marker sizes
        self.full_frame_searches = 0

    def reset(self) -> None:
        self._last.clear()

    def _detect(self, grey: np.ndarray, x0: int = 0, y0: int = 0) -> Dict[int, np.ndarray]:
        corners, ids, _ = self._detector.detectMarkers(grey)
        found: Dict[int, np.ndarray] = {}
        if ids is None:
            return found
        for c, i in zip(corners, ids.ravel()):
            i = int(i)
            if i in self.ids:
                if i in found:  # the same id twice: ambiguous, trust neither
                    found[i] = None
                else:
                    found[i] = c.reshape(4, 2).astype(np.float64) + (x0, y0)
        return {i: c for i, c in found.items() if c is not None}

    def _window(self, corners: np.ndarray, shape) -> tuple[int, int, int, int]:
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        pad = self.roi_margin * float(np.max(hi - lo))
        x0, y0 = (np.floor(lo - pad)).astype(int)
        x1, y1 = (np.ceil(hi + pad)).astype(int)
        h, w = shape[:2]
        return max(x0, 0), max(y0, 0), min(x1, w), min(y1, h)

    def detect(self, grey: np.ndarray) -> Dict[int, np.ndarray]:
        found: Dict[int, np.ndarray] = {}
        for i, last in self._last.items():
            x0, y0, x1, y1 = self._window(last, grey.shape)
            if x1 - x0 < 8 or y1 - y0 < 8:
                continue
            hit = self._detect(grey[y0:y1, x0:x1], x0, y0).get(i)
            if hit is not None:
                found[i] = hit
        if len(found) < len(self.ids):
            self.full_frame_searches += 1
            for i, c in self._detect(grey).items():
                found.setdefault(i, c)
        self._last = dict(found)  # a lost marker is searched in the full frame next time
        return found


def to_grey(frame: np.ndarray) -> np.ndarray:
    if frame.ndim == 2:
        return frame
    if frame.ndim == 3 and frame.shape[2] == 3:
        return cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
    if frame.ndim == 3 and frame.shape[2] == 1:
        return frame[:, :, 0]
    raise ValueError(f"frame: expected a grey or BGR image, got shape {frame.shape}")
