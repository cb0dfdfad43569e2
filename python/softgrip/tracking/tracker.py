"""Frame -> fingertip positions: the measurement step of `softgrip track`.

For every finger of the calibration: find its ArUco marker, map the four sub-pixel corners
into the plane (undistortion, then the homography), and take the marker's centre as the mean
of the mapped corners (in the plane the marker is a square again, so this is its true centre,
unlike the centroid of its perspective image). The marker's axes come from its edges; the tip
is the centre plus the calibrated tip offset along them. A marker that is not found, or whose
mapped corners are not the square of the calibrated size (wrong plane, wrong size, a false
detection), gives an invalid tip: never the previous position.
"""
from __future__ import annotations

from typing import List

import numpy as np

from ..rig import tip_stream as ts
from .calibration import Calibration
from .markers import MarkerDetector, to_grey

#: A marker whose corners miss the calibrated square by more than this fraction of its side
#: (RMS) is rejected: a perspective or size error that large is not a fingertip marker.
SHAPE_GATE = 0.12

_SIGNS = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)  # corners 0..3 in (u, v)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def tip_from_corners(plane_corners: np.ndarray, size: float, offset) -> tuple[np.ndarray, float]:
    """Tip [m] and the RMS misfit [m] of the corners to a square of side `size`."""
    P = plane_corners
    centre = P.mean(axis=0)
    eu = _unit((P[1] - P[0]) + (P[2] - P[3]))  # the printed marker's right
    ev = _unit((P[3] - P[0]) + (P[2] - P[1]))  # and its down
    ideal = centre + 0.5 * size * (_SIGNS[:, :1] * eu + _SIGNS[:, 1:] * ev)
    misfit = float(np.sqrt(np.mean(np.sum((P - ideal) ** 2, axis=1))))
    return centre + offset[0] * eu + offset[1] * ev, misfit


class TipTracker:
    """Measures the calibrated fingertips in grey or BGR frames."""

    def __init__(self, calibration: Calibration, roi: bool = True):
        self.cal = calibration
        self.detector = MarkerDetector([f.marker_id for f in calibration.fingers],
                                       calibration.dictionary, roi_margin=1.5 if roi else 0.0)
        self._roi = roi

    def measure(self, frame: np.ndarray, seq: int, capture_time_us: int) -> List[ts.TipSample]:
        grey = to_grey(frame)
        if not self._roi:
            self.detector.reset()
        found = self.detector.detect(grey)
        out = []
        for f in self.cal.fingers:
            corners = found.get(f.marker_id)
            if corners is None:
                out.append(ts.lost(f.finger, seq, capture_time_us))
                continue
            tip, misfit = tip_from_corners(self.cal.pixels_to_plane(corners), self.cal.marker_size,
                                           f.tip_offset)
            if misfit > SHAPE_GATE * self.cal.marker_size or not np.all(np.isfinite(tip)):
                out.append(ts.lost(f.finger, seq, capture_time_us, status=ts.REJECTED))
                continue
            out.append(ts.TipSample(f.finger, ts.VALID, seq, capture_time_us, 0,
                                    float(tip[0]), float(tip[1]),
                                    min(int(round(misfit * 1e6)), ts.NO_QUALITY - 1)))
        return out
