"""The softgrip rig wire protocol in pure Python (docs/protocol.md).

A second, independent implementation of what ``cpp/src/io`` does, for tooling (sniffing a
serial link, replaying a capture, scripting a board) and for cross-checking the C++ code:
the tests compare both byte for byte. A message is a dict with ``type`` and ``seq`` and the
fields of its type, e.g. ``{"type": "ValveCommand", "seq": 3, "valve": [0, 1365, 0, 0]}``; the
channel count of a SensorFrame or ValveCommand is the length of its lists (1..16).

>>> frame = encode_frame({"type": "Vent", "seq": 258})
>>> frame.hex()
'050321020105b9a0938300'
>>> decode_frame(frame[:-1])
{'type': 'Vent', 'seq': 258}
"""
from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field

PROTOCOL_VERSION = 3
HEADER = struct.Struct("<BBHB")  # version, type, seq, payload length
MAX_CHANNELS = 16  # flex, pressure or valve channels of a board: K fingers x n segments <= 16
# SensorFrame status bits defined (ADC overrun, valves vented, reading invalid); the others
# are reserved and must be 0.
STATUS_DEFINED = 0x7
MAX_TARGET = 24  # a HelloAck's build-target name: printable ASCII, no space

# Fixed-size types: type code -> (name, struct of the payload, field names).
LAYOUTS: dict[int, tuple[str, struct.Struct, tuple[str, ...]]] = {
    0x01: ("Hello", struct.Struct("<HH"), ("version", "flags")),
    0x21: ("Vent", struct.Struct("<"), ()),
    0x30: ("Heartbeat", struct.Struct("<IBB"), ("time_us", "state", "error_count")),
    0x3F: ("Error", struct.Struct("<HH"), ("code", "detail")),
}
# Types that carry a channel count n and n counts per array field: code -> (name, struct of
# the fields before the counts (the last one is n), array fields).
VARIABLE: dict[int, tuple[str, struct.Struct, tuple[str, ...], tuple[str, ...]]] = {
    0x10: ("SensorFrame", struct.Struct("<IHB"), ("board_time_us", "status"), ("flex", "pressure")),
    0x20: ("ValveCommand", struct.Struct("<B"), (), ("valve",)),
}
# HelloAck: these fields, the target's length (u8), then the target's characters.
HELLO_ACK = struct.Struct("<HBBBxHB")
HELLO_ACK_FIELDS = ("version", "n_flex", "n_pressure", "n_valves", "sample_rate_hz")
TYPE_CODES = {name: code for code, (name, *_) in (LAYOUTS | VARIABLE).items()} | {"HelloAck": 0x02}
MAX_PAYLOAD = max(head.size + 2 * MAX_CHANNELS * len(arrays) for _, head, _, arrays in VARIABLE.values())


class ProtocolError(ValueError):
    """A frame that is not a valid message; ``reason`` is one of the decoder's reject reasons."""

    def __init__(self, reason: str, detail: str = ""):
        super().__init__(f"{reason}{': ' + detail if detail else ''}")
        self.reason = reason


def cobs_encode(data: bytes) -> bytes:
    """Consistent Overhead Byte Stuffing: the result contains no 0x00 byte."""
    out = bytearray()
    block = bytearray()
    for i, b in enumerate(data):
        if b == 0:
            out.append(len(block) + 1)
            out += block
            block.clear()
            continue
        block.append(b)
        if len(block) == 254:
            out.append(255)
            out += block
            block.clear()
            if i == len(data) - 1:
                return bytes(out)
    out.append(len(block) + 1)
    out += block
    return bytes(out)


def cobs_decode(data: bytes) -> bytes:
    out = bytearray()
    i = 0
    while i < len(data):
        code = data[i]
        i += 1
        if code == 0 or i + code - 1 > len(data):
            raise ProtocolError("bad COBS")
        block = data[i:i + code - 1]
        if 0 in block:
            raise ProtocolError("bad COBS")
        out += block
        i += code - 1
        if code != 255 and i < len(data):
            out.append(0)
    return bytes(out)


def channels_of(msg: dict) -> int:
    """The channel count of a SensorFrame / ValveCommand: the length of its lists (all equal)."""
    _, _, _, arrays = VARIABLE[TYPE_CODES[msg["type"]]]
    lengths = {len(msg[a]) for a in arrays}
    if len(lengths) != 1:
        raise ValueError(f"{msg['type']}: {', '.join(arrays)} must have one length (the channel count)")
    (n,) = lengths
    if not 1 <= n <= MAX_CHANNELS:
        raise ValueError(f"{msg['type']}: {n} channels, a message carries 1..{MAX_CHANNELS}")
    return n


def _valid_target(target: bytes) -> bool:
    return len(target) <= MAX_TARGET and all(0x20 < b <= 0x7E for b in target)


def encode_payload(msg: dict) -> tuple[int, bytes]:
    code = TYPE_CODES[msg["type"]]
    if code == 0x02:
        target = msg["target"].encode("utf-8")
        if not _valid_target(target):
            raise ValueError(f"HelloAck target {msg['target']!r}: at most {MAX_TARGET} printable ASCII characters, "
                             "no space")
        return code, HELLO_ACK.pack(*(msg[k] for k in HELLO_ACK_FIELDS), len(target)) + target
    if code in VARIABLE:
        _, head, names, arrays = VARIABLE[code]
        n = channels_of(msg)
        counts = [c for a in arrays for c in msg[a]]
        return code, head.pack(*(msg[k] for k in names), n) + struct.pack(f"<{len(counts)}H", *counts)
    _, layout, names = LAYOUTS[code]
    return code, layout.pack(*(msg[k] for k in names))


def encode_frame(msg: dict, version: int = PROTOCOL_VERSION) -> bytes:
    """One message as a serial frame: COBS(header | payload | crc32) + 0x00."""
    code, payload = encode_payload(msg)
    return frame_of(HEADER.pack(version, code, msg["seq"], len(payload)) + payload)


def frame_of(body: bytes) -> bytes:
    """Header and payload (any bytes, e.g. a hostile one) as a frame with a valid CRC."""
    return cobs_encode(body + struct.pack("<I", zlib.crc32(body))) + b"\0"


def _decode_variable(code: int, payload: bytes) -> dict:
    name, head, names, arrays = VARIABLE[code]
    if len(payload) < head.size:
        raise ProtocolError("bad length", "shorter than its channel count")
    *values, n = head.unpack(payload[:head.size])
    if not 1 <= n <= MAX_CHANNELS:
        raise ProtocolError("bad field", f"{n} channels (1..{MAX_CHANNELS})")
    if len(payload) != head.size + 2 * n * len(arrays):  # the count, not the length byte, says the size
        raise ProtocolError("bad length", f"{len(payload)} bytes for {n} channels")
    counts = struct.unpack(f"<{n * len(arrays)}H", payload[head.size:])
    msg: dict = {"type": name, **dict(zip(names, values))}
    for i, a in enumerate(arrays):
        msg[a] = list(counts[i * n:(i + 1) * n])
    if name == "SensorFrame" and msg["status"] & ~STATUS_DEFINED:
        raise ProtocolError("bad field", "reserved status bits")
    return msg


def _decode_hello_ack(payload: bytes) -> dict:
    if len(payload) < HELLO_ACK.size:
        raise ProtocolError("bad length", "shorter than its target's length")
    *values, n = HELLO_ACK.unpack(payload[:HELLO_ACK.size])
    if n > MAX_TARGET:
        raise ProtocolError("bad field", f"target of {n} characters (0..{MAX_TARGET})")
    if len(payload) != HELLO_ACK.size + n:  # the target's length, not the length byte, says the size
        raise ProtocolError("bad length", f"{len(payload)} bytes for a target of {n}")
    msg: dict = {"type": "HelloAck", **dict(zip(HELLO_ACK_FIELDS, values))}
    if payload[5] != 0:
        raise ProtocolError("bad field", "reserved byte")
    for k in ("n_flex", "n_pressure", "n_valves"):
        if not 1 <= msg[k] <= MAX_CHANNELS:
            raise ProtocolError("bad field", f"{k} {msg[k]} (1..{MAX_CHANNELS})")
    target = payload[HELLO_ACK.size:]
    if not _valid_target(target):
        raise ProtocolError("bad field", "target: printable ASCII without a space")
    msg["target"] = target.decode("ascii")
    return msg


def _decode_fixed(code: int, payload: bytes) -> dict:
    if code == 0x02:
        return _decode_hello_ack(payload)
    name, layout, names = LAYOUTS[code]
    if len(payload) != layout.size:
        raise ProtocolError("bad length")
    msg: dict = {"type": name, **dict(zip(names, layout.unpack(payload)))}
    if name == "Heartbeat" and msg["state"] > 3:
        raise ProtocolError("bad field", "state")
    return msg


def decode_packet(pkt: bytes) -> dict:
    """A COBS-decoded packet -> message; raises ProtocolError with the reject reason."""
    if len(pkt) < HEADER.size + 4:
        raise ProtocolError("too short")
    body, (crc,) = pkt[:-4], struct.unpack("<I", pkt[-4:])
    if zlib.crc32(body) != crc:
        raise ProtocolError("bad CRC")
    version, code, seq, length = HEADER.unpack(body[:HEADER.size])
    if version != PROTOCOL_VERSION:
        raise ProtocolError("foreign version", f"v{version} (this is v{PROTOCOL_VERSION})")
    if code not in TYPE_CODES.values():
        raise ProtocolError("unknown type", hex(code))
    payload = body[HEADER.size:]
    if length != len(payload):  # never trust the length byte
        raise ProtocolError("bad length")
    msg = _decode_variable(code, payload) if code in VARIABLE else _decode_fixed(code, payload)
    return {"type": msg.pop("type"), "seq": seq, **msg}


def decode_frame(frame: bytes) -> dict:
    """One frame without its 0x00 delimiter -> message."""
    if len(frame) > cobs_max_encoded(HEADER.size + MAX_PAYLOAD + 4) + 1:
        raise ProtocolError("overlong")
    return decode_packet(cobs_decode(frame))


def cobs_max_encoded(n: int) -> int:
    return n + n // 254 + 1


@dataclass
class StreamDecoder:
    """Splits a byte stream at 0x00 and decodes every frame; counts what it rejects."""

    messages: list[dict] = field(default_factory=list)
    rejected: dict[str, int] = field(default_factory=dict)
    _buf: bytearray = field(default_factory=bytearray)

    def feed(self, data: bytes) -> list[dict]:
        new: list[dict] = []
        for b in data:
            if b != 0:
                self._buf.append(b)
                continue
            if not self._buf:
                continue
            try:
                new.append(decode_frame(bytes(self._buf)))
            except ProtocolError as e:
                self.rejected[e.reason] = self.rejected.get(e.reason, 0) + 1
            self._buf.clear()
        self.messages += new
        return new
