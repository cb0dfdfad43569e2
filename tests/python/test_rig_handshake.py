"""The real RigLoop's handshake against a scripted board (softgrip._core.io.run_scripted_loop,
on a stepped clock): a v1 board is refused with what to do, a board with fewer channels than
the run's segments use is refused naming segment, channel and count, and in both cases the
host sends Vent and never a valve command. The scripted run drives two segments on channels
0 and 1 (flex, pressure and valve)."""
from __future__ import annotations

import pytest

from softgrip import _core

core_io = _core.io
V = core_io.PROTOCOL_VERSION


def hello_ack(version=V, n_flex=4, n_pressure=4, n_valves=4) -> dict:
    return {"type": "HelloAck", "seq": 0, "version": version, "n_flex": n_flex, "n_pressure": n_pressure,
            "n_valves": n_valves, "sample_rate_hz": 1000, "target": "scripted"}


def frames(n: int, channels: int = 4, start_seq: int = 1) -> list:
    """n sensor frames from seq start_seq on, one per ms (seq 1 at 1.3 ms, board time 1 ms)."""
    return [(0.0003 + 0.001 * s, V, {"type": "SensorFrame", "seq": s, "board_time_us": 1000 * s,
                                     "flex": [2448] * channels, "pressure": [400] * channels, "status": 0})
            for s in range(start_seq, start_seq + n)]


def run(script: list) -> dict:
    return core_io.run_scripted_loop(script, [(0.5, 0.5)], duration=0.05)


def sent_types(r: dict) -> list[str]:
    return [m["type"] for _, m in r["sent"]]


@pytest.mark.parametrize("version", [1, 2])
def test_a_v1_or_v2_board_is_refused_with_what_to_do(version):
    r = run([(0.0, version, hello_ack(version=version))] + frames(20))
    assert r["error"] == ("VersionMismatch", f"protocol version mismatch: softgrip-rig speaks v3, the board v{version} "
                                             "(update the board's firmware to protocol v3, or run a softgrip "
                                             f"release that speaks v{version})")
    assert "ValveCommand" not in sent_types(r) and "Vent" in sent_types(r)


@pytest.mark.parametrize("kind", ["flex", "pressure", "valve"])
def test_a_board_with_fewer_channels_than_the_segments_use_is_refused(kind):
    r = run([(0.0, V, hello_ack(**{f"n_{kind if kind != 'valve' else 'valves'}": 1}))] + frames(20))
    assert r["error"][0] == "ProtocolError"
    assert (f"serves 1 {kind} channels (0..0), segment 2 is configured on {kind} channel 1: connect a board "
            f"with at least 2 {kind} channels") in r["error"][1]
    assert "ValveCommand" not in sent_types(r) and "Vent" in sent_types(r)


def test_every_command_carries_the_boards_valve_count():
    r = run([(0.0, V, hello_ack(n_valves=7))] + frames(40))
    assert r["error"] is None
    commands = [m for _, m in r["sent"] if m["type"] == "ValveCommand"]
    assert commands and all(len(m["valve"]) == 7 for m in commands)
    assert all(m["valve"][2:] == [0] * 5 for m in commands)  # no segment drives channels 2..6


def test_a_sensor_frame_with_fewer_channels_than_a_segment_reads_is_a_protocol_error():
    r = run([(0.0, V, hello_ack())] + frames(5) + frames(20, channels=1, start_seq=6))
    assert r["error"][0] == "ProtocolError"
    assert "sensor frame carries 1 channels, segment 2 reads channel 1" in r["error"][1]
