"""The UDP tip stream in pure Python (docs/protocol.md, "Tip stream").

One fixed 36-byte little-endian datagram per fingertip per camera frame, from a tracker
(``softgrip track``) to whoever controls the fingers. This is the reference the C++ codec
(``cpp/src/io/tip_datagram.cpp``, ``softgrip._core.io.encode_tip_datagram``) is checked
against byte for byte. A tip that was not measured is sent with NaN coordinates, so no
receiver can take a stale position from it.

>>> s = TipSample(finger=1, status=VALID, seq=7, capture_time_us=1_000_000, latency_us=2500,
...               x=0.0625, y=0.125, quality_um=40)
>>> encode(s).hex()
'010100000700000040420f0000000000c40900000000803d0000003e28000000fd8c0862'
>>> decode(encode(s)) == s
True
"""
from __future__ import annotations

import math
import struct
import zlib
from dataclasses import dataclass, replace

VERSION = 1
SIZE = 36
FINGERS = 8  # finger ids 0..7: a hand of up to eight fingers
NO_QUALITY = 0xFFFF
NAN_BITS = 0x7FC00000
VALID, LOST, REJECTED = 0, 1, 2
STATUS_NAMES = {VALID: "valid", LOST: "lost", REJECTED: "rejected"}

# version, finger, status, reserved, seq, capture_time_us, latency_us, x, y, quality, reserved
_BODY = struct.Struct("<BBBBIQIIIHH")
_CRC = struct.Struct("<I")
assert _BODY.size + _CRC.size == SIZE


class TipDatagramError(ValueError):
    """A datagram that is not a valid tip; ``reason`` is one of the documented reject reasons."""

    def __init__(self, reason: str, detail: str = ""):
        super().__init__(f"{reason}{': ' + detail if detail else ''}")
        self.reason = reason


@dataclass(frozen=True, eq=False)
class TipSample:
    """One tip of one camera frame; ``x``, ``y`` in metres, NaN unless ``status == VALID``."""

    finger: int
    status: int
    seq: int
    capture_time_us: int
    latency_us: int = 0
    x: float = math.nan
    y: float = math.nan
    quality_um: int = NO_QUALITY

    @property
    def valid(self) -> bool:
        return self.status == VALID

    def __eq__(self, other) -> bool:  # NaN coordinates of invalid tips compare equal
        if not isinstance(other, TipSample):
            return NotImplemented
        same = (self.finger, self.status, self.seq, self.capture_time_us, self.latency_us,
                self.quality_um) == (other.finger, other.status, other.seq,
                                     other.capture_time_us, other.latency_us, other.quality_um)
        return same and all(a == b or (math.isnan(a) and math.isnan(b))
                            for a, b in ((self.x, other.x), (self.y, other.y)))


def _f32_bits(v: float) -> int:
    return struct.unpack("<I", struct.pack("<f", v))[0]


def _bits_f32(b: int) -> float:
    return struct.unpack("<f", struct.pack("<I", b))[0]


def encode(s: TipSample, version: int = VERSION) -> bytes:
    """The datagram of one tip. Raises ValueError for a tip that cannot be sent."""
    if not 0 <= s.finger < FINGERS:
        raise ValueError(f"finger: expected 0..{FINGERS - 1}, got {s.finger}")
    if s.status not in STATUS_NAMES:
        raise ValueError(f"status: expected 0 (valid), 1 (lost) or 2 (rejected), got {s.status}")
    if s.valid:
        if not (math.isfinite(s.x) and math.isfinite(s.y)):
            raise ValueError(f"a valid tip needs finite x, y, got ({s.x}, {s.y})")
        xb, yb, q = _f32_bits(s.x), _f32_bits(s.y), s.quality_um
    else:  # an unmeasured tip carries no number that could pass for a position
        xb, yb, q = NAN_BITS, NAN_BITS, NO_QUALITY
    body = _BODY.pack(version, s.finger, s.status, 0, s.seq, s.capture_time_us, s.latency_us,
                      xb, yb, q, 0)
    return body + _CRC.pack(zlib.crc32(body))


def decode(data: bytes) -> TipSample:
    """A received datagram -> TipSample; raises TipDatagramError with the reject reason."""
    if len(data) != SIZE:
        raise TipDatagramError("bad length", f"{len(data)} bytes, expected {SIZE}")
    body = data[:_BODY.size]
    if zlib.crc32(body) != _CRC.unpack(data[_BODY.size:])[0]:
        raise TipDatagramError("bad CRC")
    version, finger, status, r8, seq, t_us, lat_us, xb, yb, q, r16 = _BODY.unpack(body)
    if version != VERSION:
        raise TipDatagramError("foreign version", str(version))
    if finger >= FINGERS or status not in STATUS_NAMES or r8 or r16:
        raise TipDatagramError("bad field", "finger, status or reserved byte")
    x, y = _bits_f32(xb), _bits_f32(yb)
    if status == VALID and not (math.isfinite(x) and math.isfinite(y)):
        raise TipDatagramError("bad field", "valid tip with a non-finite coordinate")
    if status != VALID and (xb != NAN_BITS or yb != NAN_BITS or q != NO_QUALITY):
        raise TipDatagramError("bad field", "invalid tip carries a position or quality")
    return TipSample(finger, status, seq, t_us, lat_us, x, y, q)


def lost(finger: int, seq: int, capture_time_us: int, latency_us: int = 0,
         status: int = LOST) -> TipSample:
    """The sample of a tip that was not measured in this frame."""
    return TipSample(finger, status, seq, capture_time_us, latency_us)


def with_latency(s: TipSample, latency_us: int) -> TipSample:
    return replace(s, latency_us=latency_us)
