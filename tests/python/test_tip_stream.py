"""The tip stream datagram (docs/protocol.md, "Tip stream"): the pure-Python codec
(softgrip.rig.tip_stream, zlib's CRC-32) and the C++ one (softgrip._core.io) agree byte for byte,
decode each other's datagrams, and refuse the same malformed datagrams for the same reason."""
from __future__ import annotations

import math
import struct
import zlib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from softgrip.rig import tip_stream as ts
from softgrip import _core

core_io = _core.io

positions = st.floats(-1.0, 1.0, allow_nan=False, width=32)
samples = st.builds(ts.TipSample, finger=st.integers(0, ts.FINGERS - 1), status=st.integers(0, 2),
                    seq=st.integers(0, 2**32 - 1), capture_time_us=st.integers(0, 2**64 - 1),
                    latency_us=st.integers(0, 2**32 - 1), x=positions, y=positions,
                    quality_um=st.integers(0, 2**16 - 1))


def as_dict(s: ts.TipSample) -> dict:
    return {k: getattr(s, k) for k in ("finger", "status", "seq", "capture_time_us", "latency_us",
                                       "x", "y", "quality_um")}


def from_dict(d: dict) -> ts.TipSample:
    return ts.TipSample(**d)


@settings(max_examples=300)
@given(samples)
def test_python_and_cpp_encoders_agree_byte_for_byte(s):
    data = ts.encode(s)
    assert len(data) == ts.SIZE == 36
    assert core_io.encode_tip_datagram(as_dict(s)) == data
    assert struct.unpack("<I", data[32:])[0] == zlib.crc32(data[:32])


@settings(max_examples=300)
@given(samples)
def test_each_decodes_the_others_datagram_and_no_invalid_tip_has_a_position(s):
    from_cpp = ts.decode(core_io.encode_tip_datagram(as_dict(s)))
    from_py = from_dict(core_io.decode_tip_datagram(ts.encode(s)))
    assert from_cpp == from_py
    if s.valid:
        assert from_cpp == s
    else:  # whatever the sender held, an unmeasured tip arrives as NaN
        assert math.isnan(from_cpp.x) and math.isnan(from_cpp.y)
        assert from_cpp.quality_um == ts.NO_QUALITY


@settings(max_examples=200)
@given(samples, st.integers(0, 35), st.integers(1, 255))
def test_a_changed_byte_is_rejected_by_both(s, pos, delta):
    data = bytearray(ts.encode(s))
    data[pos] = (data[pos] + delta) % 256
    assert core_io.decode_tip_datagram(bytes(data)) == "bad CRC"
    with pytest.raises(ts.TipDatagramError) as e:
        ts.decode(bytes(data))
    assert e.value.reason == "bad CRC"


def reseal(data: bytearray) -> bytes:
    data[32:] = struct.pack("<I", zlib.crc32(bytes(data[:32])))
    return bytes(data)


GOOD = ts.TipSample(finger=1, status=ts.VALID, seq=7, capture_time_us=10**6, latency_us=2500,
                    x=0.0625, y=0.125, quality_um=40)


def malformed():
    d = ts.encode(GOOD)
    yield "bad length", d[:-1]
    yield "bad length", d + b"\0"
    yield "bad length", b""
    yield "foreign version", reseal(bytearray(b"\x02" + d[1:]))
    for offset, value in ((1, ts.FINGERS), (2, 3), (3, 1), (31, 1)):  # finger, status, reserved bytes
        b = bytearray(d)
        b[offset] = value
        yield "bad field", reseal(b)
    nan = struct.pack("<I", ts.NAN_BITS)
    yield "bad field", reseal(bytearray(d[:20] + nan + d[24:]))             # valid tip, x NaN
    yield "bad field", reseal(bytearray(d[:24] + struct.pack("<f", math.inf) + d[28:]))
    b = bytearray(d)
    b[2] = ts.LOST                                                         # a lost tip still
    yield "bad field", reseal(b)                                           # holding a position


@pytest.mark.parametrize("reason,data", list(malformed()))
def test_both_decoders_refuse_malformed_datagrams_for_the_same_reason(reason, data):
    assert core_io.decode_tip_datagram(data) == reason
    with pytest.raises(ts.TipDatagramError) as e:
        ts.decode(data)
    assert e.value.reason == reason


def test_the_documented_example():
    assert ts.encode(GOOD).hex() == "010100000700000040420f0000000000c40900000000803d0000003e28000000fd8c0862"


def test_unsendable_tips_are_refused_by_both():
    bad = ts.TipSample(0, ts.VALID, 0, 0, 0, math.nan, 0.0)
    with pytest.raises(ValueError, match="finite"):
        ts.encode(bad)
    with pytest.raises(ValueError, match="finite"):
        core_io.encode_tip_datagram(as_dict(bad))
    with pytest.raises(ValueError, match="finger"):
        core_io.encode_tip_datagram(dict(as_dict(GOOD), finger=ts.FINGERS))
    with pytest.raises(ValueError, match="finger"):
        ts.encode(ts.TipSample(ts.FINGERS, ts.VALID, 0, 0, 0, 0.0, 0.0))


@settings(max_examples=300)
@given(st.binary(max_size=80))
def test_arbitrary_bytes_are_refused_with_a_reason_never_a_crash(data):
    r = core_io.decode_tip_datagram(data)
    try:
        s = ts.decode(data)
    except ts.TipDatagramError as e:
        assert r == e.reason
    else:  # only a well-formed datagram (practically never drawn at random)
        assert ts.TipSample(**r) == s
