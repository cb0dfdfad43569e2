"""The wire protocol: the pure-Python implementation (softgrip.protocol) and the C++ one
(softgrip._core.io) agree byte for byte on every message, and each decodes the other's
frames. COBS is checked against the published examples, CRC-32 against zlib."""
from __future__ import annotations

import zlib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import protocol_strategies

from softgrip import protocol as P

core_io = pytest.importorskip("softgrip._core").io

messages = protocol_strategies.messages(count_bits=16)


def test_cobs_matches_the_published_examples():
    assert P.cobs_encode(b"\x00") == b"\x01\x01"
    assert P.cobs_encode(b"\x00\x00") == b"\x01\x01\x01"
    assert P.cobs_encode(b"\x11\x22\x00\x33") == b"\x03\x11\x22\x02\x33"
    assert P.cobs_encode(b"\x11\x00\x00\x00") == b"\x02\x11\x01\x01\x01"
    run = bytes(range(1, 255))
    assert P.cobs_encode(run) == b"\xff" + run
    assert P.cobs_encode(bytes(range(1, 256))) == b"\xff" + run + b"\x02\xff"


@given(st.binary(max_size=700))
def test_cobs_round_trips_and_leaves_no_zero(data):
    enc = P.cobs_encode(data)
    assert 0 not in enc
    assert len(enc) <= P.cobs_max_encoded(len(data))
    assert P.cobs_decode(enc) == data


@settings(max_examples=300)
@given(messages)
def test_python_and_cpp_encoders_agree_byte_for_byte(msg):
    frame = P.encode_frame(msg)
    assert core_io.encode_frame(msg) == frame
    assert frame.endswith(b"\0") and b"\0" not in frame[:-1]
    # and the CRC is zlib's CRC-32 over header and payload
    pkt = P.cobs_decode(frame[:-1])
    assert int.from_bytes(pkt[-4:], "little") == zlib.crc32(pkt[:-4])


@settings(max_examples=300)
@given(st.lists(messages, min_size=1, max_size=8))
def test_each_decodes_the_others_stream(msgs):
    stream = b"".join(P.encode_frame(m) for m in msgs)
    decoded, stats = core_io.decode_stream(stream)
    assert decoded == msgs
    assert stats["frames_ok"] == len(msgs) and stats["frames_rejected"] == 0
    cpp_stream = b"".join(core_io.encode_frame(m) for m in msgs)
    assert P.StreamDecoder().feed(cpp_stream) == msgs


@settings(max_examples=300)
@given(messages, st.integers(0, 40), st.integers(1, 255))
def test_a_changed_byte_is_rejected_by_both(msg, pos, delta):
    frame = bytearray(P.encode_frame(msg))
    i = pos % (len(frame) - 1)
    new = (frame[i] + delta) % 256
    if new == 0:  # a zero would split the frame: a different (also rejected) case
        new = 1 if frame[i] != 1 else 2
    frame[i] = new
    decoded, stats = core_io.decode_stream(bytes(frame))
    assert decoded == [] and stats["frames_rejected"] == 1
    dec = P.StreamDecoder()
    assert dec.feed(bytes(frame)) == [] and sum(dec.rejected.values()) == 1


def test_foreign_version_is_not_decoded():
    frame = P.encode_frame({"type": "Vent", "seq": 1}, version=2)
    assert core_io.encode_frame({"type": "Vent", "seq": 1}, version=2) == frame
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["version_mismatches"] == 1
    with pytest.raises(P.ProtocolError, match="foreign version"):
        P.decode_frame(frame[:-1])


def test_length_byte_is_never_trusted():
    # a SensorFrame header claiming 22 bytes followed by only 4, with a valid CRC
    body = P.HEADER.pack(P.PROTOCOL_VERSION, 0x10, 0, 22) + b"\x01\x02\x03\x04"
    frame = P.cobs_encode(body + zlib.crc32(body).to_bytes(4, "little")) + b"\0"
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["bad length"] == 1
    with pytest.raises(P.ProtocolError, match="bad length"):
        P.decode_frame(frame[:-1])


def test_message_dicts_are_checked():
    with pytest.raises(ValueError, match="unknown message type"):
        core_io.encode_frame({"type": "Teleport", "seq": 0})
    with pytest.raises(KeyError, match="valve"):
        core_io.encode_frame({"type": "ValveCommand", "seq": 0})


@given(st.integers(3, 15))
def test_both_decoders_refuse_a_reserved_status_bit(bit):
    # docs/protocol.md: status bits 3-15 are 0 in version 1; both implementations call a
    # CRC-valid frame with one of them "bad field" (the encoders can still write one: the
    # virtual rig injects it)
    msg = {"type": "SensorFrame", "seq": 3, "board_time_us": 1000, "flex": [1, 2, 3, 4],
           "pressure": [5, 6, 7, 8], "status": 1 << bit}
    frame = P.encode_frame(msg)
    assert frame == core_io.encode_frame(msg)
    with pytest.raises(P.ProtocolError, match="bad field"):
        P.decode_frame(frame[:-1])  # without the 0x00 delimiter
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["bad field"] == 1
