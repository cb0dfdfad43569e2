"""The softgrip rig wire protocol in pure Python (docs/protocol.md).

A second, independent implementation of what ``cpp/src/io`` does, for tooling (sniffing a
serial link, replaying a capture, scripting a board) and for cross-checking the C++ code:
the tests compare both byte for byte. A message is a dict with ``type`` and ``seq`` and the
fields of its type, e.g. ``{"type": "ValveCommand", "seq": 3, "valve": [0, 1365, 0, 0]}``.

>>> frame = encode_frame({"type": "Vent", "seq": 258})
>>> frame.hex()
'050121020105d9f353f900'
>>> decode_frame(frame[:-1])
{'type': 'Vent', 'seq': 258}
"""
from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field

PROTOCOL_VERSION = 1
HEADER = struct.Struct("<BBHB")  # version, type, seq, payload length
MAX_PAYLOAD = 32
# SensorFrame status bits defined in version 1 (ADC overrun, valves vented, reading invalid);
# the others are reserved and must be 0.
STATUS_DEFINED = 0x7

# type code -> (name, struct of the payload, field names); counts are 4 x u16.
LAYOUTS: dict[int, tuple[str, struct.Struct, tuple[str, ...]]] = {
    0x01: ("Hello", struct.Struct("<HH"), ("version", "flags")),
    0x02: ("HelloAck", struct.Struct("<HBBBxH"), ("version", "n_flex", "n_pressure", "n_valves", "sample_rate_hz")),
    0x10: ("SensorFrame", struct.Struct("<I4H4HH"), ("board_time_us", "flex", "pressure", "status")),
    0x20: ("ValveCommand", struct.Struct("<4H"), ("valve",)),
    0x21: ("Vent", struct.Struct("<"), ()),
    0x30: ("Heartbeat", struct.Struct("<IBB"), ("time_us", "state", "error_count")),
    0x3F: ("Error", struct.Struct("<HH"), ("code", "detail")),
}
TYPE_CODES = {name: code for code, (name, _, _) in LAYOUTS.items()}
ARRAY_FIELDS = {"flex", "pressure", "valve"}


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


def _flatten(msg: dict, names: tuple[str, ...]) -> list[int]:
    values: list[int] = []
    for n in names:
        v = msg[n]
        values.extend(v if n in ARRAY_FIELDS else [v])
    return values


def encode_payload(msg: dict) -> tuple[int, bytes]:
    code = TYPE_CODES[msg["type"]]
    _, layout, names = LAYOUTS[code]
    return code, layout.pack(*_flatten(msg, names))


def encode_frame(msg: dict, version: int = PROTOCOL_VERSION) -> bytes:
    """One message as a serial frame: COBS(header | payload | crc32) + 0x00."""
    code, payload = encode_payload(msg)
    body = HEADER.pack(version, code, msg["seq"], len(payload)) + payload
    return cobs_encode(body + struct.pack("<I", zlib.crc32(body))) + b"\0"


def decode_packet(pkt: bytes) -> dict:
    """A COBS-decoded packet -> message; raises ProtocolError with the reject reason."""
    if len(pkt) < HEADER.size + 4:
        raise ProtocolError("too short")
    body, (crc,) = pkt[:-4], struct.unpack("<I", pkt[-4:])
    if zlib.crc32(body) != crc:
        raise ProtocolError("bad CRC")
    version, code, seq, length = HEADER.unpack(body[:HEADER.size])
    if version != PROTOCOL_VERSION:
        raise ProtocolError("foreign version", str(version))
    if code not in LAYOUTS:
        raise ProtocolError("unknown type", hex(code))
    name, layout, names = LAYOUTS[code]
    payload = body[HEADER.size:]
    if length != len(payload) or length != layout.size:  # never trust the length byte
        raise ProtocolError("bad length")
    values = list(layout.unpack(payload))
    msg: dict = {"type": name, "seq": seq}
    for n in names:
        if n in ARRAY_FIELDS:
            msg[n], values = values[:4], values[4:]
        else:
            msg[n] = values.pop(0)
    if name == "HelloAck" and payload[5] != 0:
        raise ProtocolError("bad field", "reserved byte")
    if name == "SensorFrame" and msg["status"] & ~STATUS_DEFINED:
        raise ProtocolError("bad field", "reserved status bits")
    if name == "Heartbeat" and msg["state"] > 3:
        raise ProtocolError("bad field", "state")
    return msg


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
