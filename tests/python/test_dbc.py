"""docs/softgrip.dbc describes exactly what the C++ CAN mapping puts on the bus: it is the
file scripts/gen_dbc.py writes from the codec's own table, and cantools (an independent DBC
implementation) decodes the C++ frames of random messages of 1..16 channels to the
message's fields and encodes those fields to the same bytes."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from hypothesis import given, settings

import protocol_strategies

cantools = pytest.importorskip("cantools")
core_io = pytest.importorskip("softgrip._core").io

ROOT = Path(__file__).resolve().parents[2]
DBC = ROOT / "docs" / "softgrip.dbc"
db = cantools.database.load_file(str(DBC))

messages = protocol_strategies.messages(count_bits=12)

_spec = importlib.util.spec_from_file_location("gen_dbc", ROOT / "scripts" / "gen_dbc.py")
gen_dbc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(gen_dbc)


def groups(values: list[int]) -> list[list[int]]:
    """Four channels per CAN frame; the last group padded with 0 (docs/protocol.md)."""
    padded = values + [0] * (-len(values) % 4)
    return [padded[i:i + 4] for i in range(0, len(padded), 4)]


def expected_signals(msg: dict) -> dict[str, dict[str, int]]:
    """What the DBC must decode, per CAN message name, written from docs/protocol.md."""
    s = msg["seq"] & 0xFF
    t = msg["type"]
    if t == "SensorFrame":
        out: dict[str, dict[str, int]] = {}
        for kind, name in (("flex", "SENSOR_FLEX"), ("pressure", "SENSOR_PRESSURE")):
            for g, vals in enumerate(groups(msg[kind])):
                out[f"{name}_{g}"] = {"seq": s, **{f"{kind}_{4 * g + i}": v for i, v in enumerate(vals)}}
        out["SENSOR_TIME"] = {"seq": s, "board_time_us": msg["board_time_us"], "status": msg["status"],
                              "channels": len(msg["flex"])}
        return out
    if t == "ValveCommand":
        return {f"VALVE_COMMAND_{g}": {"seq": s, "channels": len(msg["valve"]),
                                       **{f"valve_{4 * g + i}": v for i, v in enumerate(vals)}}
                for g, vals in enumerate(groups(msg["valve"]))}
    name = {"Hello": "HELLO", "HelloAck": "HELLO_ACK", "Vent": "VENT", "Heartbeat": "HEARTBEAT",
            "Error": "ERROR"}[t]
    fields = {k: v for k, v in msg.items() if k not in ("type", "seq", "target")}  # (no target on CAN)
    return {name: {"seq": s, **fields}}


def test_the_committed_dbc_is_the_one_generated_from_the_codec_table():
    assert DBC.read_text() == gen_dbc.generate(), "docs/softgrip.dbc is out of date: run scripts/gen_dbc.py"


def test_the_dbc_names_the_protocol_version():
    assert f'VERSION "softgrip wire protocol v{core_io.PROTOCOL_VERSION}"' in DBC.read_text()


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
    want = dict(msg) | ({"target": ""} if msg["type"] == "HelloAck" else {})  # CAN carries no target
    assert decoded == want | {"seq": msg["seq"] & 0xFF}


def test_counts_above_12_bits_are_refused_on_can():
    with pytest.raises(ValueError, match="4095"):
        core_io.can_encode({"type": "ValveCommand", "seq": 0, "valve": [4096, 0, 0, 0]})


def test_vent_has_the_highest_priority_id():
    assert db.get_message_by_name("VENT").frame_id == min(m.frame_id for m in db.messages)


def test_sixteen_channels_fit_the_dbc_groups():
    names = {m.name for m in db.messages}
    assert {f"SENSOR_FLEX_{g}" for g in range(4)} <= names and "SENSOR_FLEX_4" not in names
    assert {f"VALVE_COMMAND_{g}" for g in range(4)} <= names
