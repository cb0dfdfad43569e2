"""docs/softgrip.dbc describes exactly what the C++ CAN mapping puts on the bus: cantools
decodes the C++ frames to the message's fields and encodes the fields to the same bytes."""
from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings

import protocol_strategies

cantools = pytest.importorskip("cantools")
core_io = pytest.importorskip("softgrip._core").io

DBC = Path(__file__).resolve().parents[2] / "docs" / "softgrip.dbc"
db = cantools.database.load_file(str(DBC))

messages = protocol_strategies.messages(count_bits=12)


def expected_signals(msg: dict) -> dict[str, dict[str, int]]:
    """What the DBC must decode, per CAN message name, written from docs/protocol.md."""
    s = msg["seq"] & 0xFF
    t = msg["type"]
    if t == "SensorFrame":
        return {
            "SENSOR_FLEX": {"seq": s, **{f"flex_{i}": v for i, v in enumerate(msg["flex"])},
                            "status_lo": msg["status"] & 0xFF},
            "SENSOR_PRESSURE": {"seq": s, **{f"pressure_{i}": v for i, v in enumerate(msg["pressure"])},
                                "status_hi": msg["status"] >> 8},
            "SENSOR_TIME": {"seq": s, "board_time_us": msg["board_time_us"]},
        }
    if t == "ValveCommand":
        return {"VALVE_COMMAND": {"seq": s, **{f"valve_{i}": v for i, v in enumerate(msg["valve"])}}}
    name = {"Hello": "HELLO", "HelloAck": "HELLO_ACK", "Vent": "VENT", "Heartbeat": "HEARTBEAT",
            "Error": "ERROR"}[t]
    fields = {k: v for k, v in msg.items() if k not in ("type", "seq")}
    return {name: {"seq": s, **fields}}


@settings(max_examples=300)
@given(messages)
def test_dbc_decodes_the_cpp_frames_to_the_message_fields(msg):
    frames = core_io.can_encode(msg)
    expected = expected_signals(msg)
    assert [db.get_message_by_frame_id(i).name for i, _ in frames] == list(expected)
    for frame_id, data in frames:
        m = db.get_message_by_frame_id(frame_id)
        assert len(data) == m.length
        decoded = m.decode(data, decode_choices=False)
        assert decoded == expected[m.name]
        # and cantools encodes the same fields to the same bytes
        assert m.encode(expected[m.name]) == data


@settings(max_examples=200)
@given(messages)
def test_cpp_assembles_what_cantools_encodes(msg):
    frames = [(db.get_message_by_name(n).frame_id, db.get_message_by_name(n).encode(sig))
              for n, sig in expected_signals(msg).items()]
    (decoded,) = core_io.can_decode(frames)
    want = dict(msg)
    assert decoded == want | {"seq": msg["seq"] & 0xFF}


def test_counts_above_12_bits_are_refused_on_can():
    with pytest.raises(ValueError, match="4095"):
        core_io.can_encode({"type": "ValveCommand", "seq": 0, "valve": [4096, 0, 0, 0]})


def test_vent_has_the_highest_priority_id():
    assert db.get_message_by_name("VENT").frame_id == min(m.frame_id for m in db.messages)
