"""The wire protocol: the pure-Python implementation (softgrip.rig.protocol) and the C++ one
(softgrip._core.io) agree byte for byte on every message, and each decodes the other's
frames. COBS is checked against the published examples, CRC-32 against zlib."""
from __future__ import annotations

import struct
import zlib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import protocol_strategies

from softgrip.rig import protocol as P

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
@given(messages, st.integers(0, 100), st.integers(1, 255))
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
    other = P.PROTOCOL_VERSION + 1
    frame = P.encode_frame({"type": "Vent", "seq": 1}, version=other)
    assert core_io.encode_frame({"type": "Vent", "seq": 1}, version=other) == frame
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["version_mismatches"] == 1
    with pytest.raises(P.ProtocolError, match="foreign version"):
        P.decode_frame(frame[:-1])


def v1_sensor_frame(seq: int = 5) -> bytes:
    """A version-1 board's SensorFrame, laid out as v1 did it (written here from the v1 spec:
    time u32, flex[4], pressure[4], status u16; 22 bytes)."""
    payload = struct.pack("<I4H4HH", 1000, 1, 2, 3, 4, 5, 6, 7, 8, 0)
    return P.frame_of(P.HEADER.pack(1, 0x10, seq, len(payload)) + payload)


def test_a_v1_frame_is_a_foreign_version_for_both():
    frame = v1_sensor_frame()
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["version_mismatches"] == 1 and stats["frames_rejected"] == 0
    with pytest.raises(P.ProtocolError, match="foreign version: v1"):
        P.decode_frame(frame[:-1])


def test_length_byte_is_never_trusted():
    # a 4-channel SensorFrame header claiming 23 bytes followed by only 8, with a valid CRC
    body = P.HEADER.pack(P.PROTOCOL_VERSION, 0x10, 0, 23) + b"\x01\x02\x03\x04\x00\x00\x04\x08"
    frame = P.frame_of(body)
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["bad length"] == 1
    with pytest.raises(P.ProtocolError, match="bad length"):
        P.decode_frame(frame[:-1])


def hostile_variable(code: int, count: int, carried: int) -> bytes:
    """A SensorFrame (0x10) or ValveCommand (0x20) saying it has `count` channels and carrying
    `carried` channels of counts, its len byte consistent with what is sent, CRC valid."""
    head = struct.pack("<IHB", 7, 0, count % 256) if code == 0x10 else struct.pack("<B", count % 256)
    payload = head + b"\x34\x12" * (carried * (2 if code == 0x10 else 1))
    return P.frame_of(P.HEADER.pack(P.PROTOCOL_VERSION, code, 9, len(payload)) + payload)


def expected_verdict(code: int, count: int, carried: int) -> str:
    """From docs/protocol.md: the frame bound first, then the count's range, then count vs size."""
    packet = 5 + (7 if code == 0x10 else 1) + 2 * carried * (2 if code == 0x10 else 1) + 4
    if P.cobs_max_encoded(packet) > 82:  # (no 0x00 in these packets: COBS adds exactly one byte)
        return "overlong"
    if not 1 <= count <= 16:
        return "bad field"
    return "ok" if count == carried else "bad length"


@settings(max_examples=400)
@given(st.sampled_from([0x10, 0x20]), st.integers(0, 40), st.integers(0, 20))
def test_hostile_channel_counts_get_the_same_verdict_from_both(code, count, carried):
    frame = hostile_variable(code, count, carried)
    want = expected_verdict(code, count, carried)
    decoded, stats = core_io.decode_stream(frame)
    try:
        P.decode_frame(frame[:-1])
        python = "ok"
    except P.ProtocolError as e:
        python = e.reason
    assert python == want
    if want == "ok":
        assert len(decoded) == 1 and stats["frames_ok"] == 1
    else:
        assert decoded == [] and stats[want] == 1


@given(st.sampled_from(["n_flex", "n_pressure", "n_valves"]), st.sampled_from([0, 17, 255]))
def test_a_hello_ack_announcing_0_or_more_than_16_channels_is_refused_by_both(key, n):
    ack = {"type": "HelloAck", "seq": 0, "version": P.PROTOCOL_VERSION, "n_flex": 4, "n_pressure": 4, "n_valves": 4,
           "sample_rate_hz": 1000, "target": "b", key: n}
    frame = P.encode_frame(ack)
    assert frame == core_io.encode_frame(ack)  # (the encoders can write it: a hostile board)
    with pytest.raises(P.ProtocolError, match="bad field"):
        P.decode_frame(frame[:-1])
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats["bad field"] == 1


def hello_ack_packet(length: int, target: bytes) -> bytes:
    """A HelloAck written from docs/protocol.md: 9 fixed bytes (the last the target's length),
    then the target; the len byte consistent with what is sent, CRC valid."""
    payload = struct.pack("<HBBBBHB", P.PROTOCOL_VERSION, 4, 4, 4, 0, 1000, length) + target
    return P.frame_of(P.HEADER.pack(P.PROTOCOL_VERSION, 0x02, 9, len(payload)) + payload)


def test_a_hello_ack_carries_its_target_after_its_length():
    frame = hello_ack_packet(11, b"lm3s6965evb")
    want = {"type": "HelloAck", "seq": 9, "version": P.PROTOCOL_VERSION, "n_flex": 4, "n_pressure": 4,
            "n_valves": 4, "sample_rate_hz": 1000, "target": "lm3s6965evb"}
    assert P.decode_frame(frame[:-1]) == want
    assert core_io.decode_stream(frame)[0] == [want]


@pytest.mark.parametrize("length, target, reason", [
    (25, b"a" * 25, "bad field"), (3, b"a b", "bad field"), (2, b"a\x7f", "bad field"),
    (2, "\u00e9".encode(), "bad field"), (3, b"ab", "bad length"), (1, b"ab", "bad length")])
def test_a_hostile_hello_ack_target_gets_the_same_verdict_from_both(length, target, reason):
    frame = hello_ack_packet(length, target)
    with pytest.raises(P.ProtocolError, match=reason):
        P.decode_frame(frame[:-1])
    decoded, stats = core_io.decode_stream(frame)
    assert decoded == [] and stats[reason] == 1


@pytest.mark.parametrize("target", ["a" * 25, "two words", "caf\u00e9"])
def test_encoders_refuse_a_target_a_hello_ack_cannot_carry(target):
    ack = {"type": "HelloAck", "seq": 0, "version": P.PROTOCOL_VERSION, "n_flex": 4, "n_pressure": 4,
           "n_valves": 4, "sample_rate_hz": 1000, "target": target}
    with pytest.raises(ValueError, match="printable ASCII"):
        P.encode_frame(ack)
    with pytest.raises(ValueError, match="printable ASCII"):
        core_io.encode_frame(ack)


def test_encoders_refuse_channel_counts_outside_1_to_16():
    for n in (0, 17):
        msg = {"type": "ValveCommand", "seq": 0, "valve": [0] * n}
        with pytest.raises(ValueError, match="1..16"):
            P.encode_frame(msg)
        with pytest.raises(ValueError, match="1..16"):
            core_io.encode_frame(msg)
    uneven = {"type": "SensorFrame", "seq": 0, "board_time_us": 0, "flex": [0] * 3, "pressure": [0] * 4, "status": 0}
    with pytest.raises(ValueError, match="one length"):
        P.encode_frame(uneven)
    with pytest.raises(ValueError, match="3 flex but 4 pressure"):
        core_io.encode_frame(uneven)


def test_the_longest_frame_is_a_16_channel_sensor_frame():
    msg = {"type": "SensorFrame", "seq": 0xFFFF, "board_time_us": 2**32 - 1, "flex": [0xFFFF] * 16,
           "pressure": [0xFFFF] * 16, "status": 7}
    frame = P.encode_frame(msg)
    assert len(frame) == 82 and core_io.encode_frame(msg) == frame
    assert P.MAX_PAYLOAD == 71


def test_message_dicts_are_checked():
    with pytest.raises(ValueError, match="unknown message type"):
        core_io.encode_frame({"type": "Teleport", "seq": 0})
    with pytest.raises(KeyError, match="valve"):
        core_io.encode_frame({"type": "ValveCommand", "seq": 0})


@given(st.integers(3, 15))
def test_both_decoders_refuse_a_reserved_status_bit(bit):
    # docs/protocol.md: status bits 3-15 are reserved (0); both implementations call a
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
