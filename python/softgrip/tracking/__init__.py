"""Fingertip tracking by camera (docs/tracking.md): ArUco markers on the fingertips, a
pixel -> plane homography, and the UDP tip stream (:mod:`softgrip.rig.tip_stream`).

Needs OpenCV (``pip install "softgrip[track]"``, the ``opencv-python-headless`` wheel);
importing this package without it raises ImportError naming that extra.
"""
from __future__ import annotations

try:
    import cv2  # noqa: F401
except ImportError as exc:  # pragma: no cover - depends on the install
    raise ImportError("softgrip.tracking needs OpenCV: pip install 'softgrip[track]' "
                      "(opencv-python-headless)") from exc

from .calibration import Calibration, CalibrationError, FingerMarker
from .tracker import TipTracker

__all__ = ["Calibration", "CalibrationError", "FingerMarker", "TipTracker"]
