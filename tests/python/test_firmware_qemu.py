"""The board firmware (firmware/) against the real host: the ELF cross-compiled with
arm-none-eabi-gcc runs in qemu-system-arm, its protocol UART on a pty, and softgrip-rig (or
this test, with the independent Python codec softgrip.rig.protocol) speaks to it there.

In QEMU the sensors and valves are the firmware's plant model (firmware/targets/qemu/plant.c)
behind the same hardware layer a real board implements; the UARTs and the tick timer are the
emulated machines' registers. QEMU may run slower than real time, so everything is judged on
the board's own clock: its tick numbers (console) and board_time_us (frames), never wall time.
Skipped, naming what is missing, only when the cross toolchain or QEMU is not installed
(scripts/install_deps.sh installs both).
"""
from __future__ import annotations

import os
import select
import signal
import subprocess
import termios
import threading
import time
import tty

import numpy as np
import pytest

from firmware_harness import Qemu, build_firmware, missing_tools, parse_event
from rig_harness import EXIT, REPO, find_apps, run_rig, summary_value, write_config

from softgrip.rig import protocol as P
from softgrip.rig.record import read

MISSING = missing_tools()
pytestmark = [
    pytest.mark.skipif(bool(MISSING), reason=f"{', '.join(MISSING)} not installed (scripts/install_deps.sh installs "
                                             "gcc-arm-none-eabi, libnewlib-arm-none-eabi and qemu-system-arm)"),
    pytest.mark.usefixtures("rig_apps"),  # missing rig apps fail, never skip
]
APPS = find_apps()
CHANNELS = 6  # the firmware's default build: up to three fingers of two segments
#: K fingers -> the example configuration and softgrip-rig's mode flag
LAYOUTS = {1: ("rig.toml", []), 2: ("gripper.toml", ["--gripper"]), 3: ("hand.toml", ["--hand"])}


@pytest.fixture(scope="module")
def elfs(tmp_path_factory):
    return build_firmware(tmp_path_factory.mktemp("fw"))


#: the watchdog of the board that judges the codec: bytes cross QEMU's UART at the host's pace,
#: so on a busy host two valid commands may arrive more than the default 50 board ticks apart
PATIENT_TIMEOUT_MS = 60000


@pytest.fixture(scope="module")
def patient_elfs(tmp_path_factory):
    return build_firmware(tmp_path_factory.mktemp("fw_patient"), SG_FW_COMMAND_TIMEOUT_MS=str(PATIENT_TIMEOUT_MS))


def rig_config(tmp_path, fingers: int, device: str):
    """The example configuration of K fingers on `device`. The host's frame watchdog is
    widened: QEMU's board may deliver its (evenly board-timed) frames in bursts."""
    name, flags = LAYOUTS[fingers]
    return write_config(tmp_path, device, example=REPO / "examples" / name, watchdog_ms="500",
                        handshake_timeout_ms="5000"), flags


def open_raw(pty: str) -> int:
    fd = os.open(pty, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(fd)
    termios.tcflush(fd, termios.TCIOFLUSH)
    return fd


class Drain:
    """Reads (and decodes) everything the board sends on the pty in a thread, for the times no
    host reads it. Needed: QEMU's PL011 blocks the whole emulated board in its write until the
    pty takes the byte, so a pty nobody reads freezes the board (and its watchdog)."""

    def __init__(self, pty: str):
        self.fd = open_raw(pty)
        self.decoder = P.StreamDecoder()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        while not self._stop.is_set():
            if select.select([self.fd], [], [], 0.02)[0]:
                try:
                    self.decoder.feed(os.read(self.fd, 65536))
                except OSError:
                    return

    def __enter__(self) -> "Drain":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=2)
        os.close(self.fd)


def read_messages(fd: int, decoder: P.StreamDecoder, until, limit_s: float = 20.0) -> list[dict]:
    """Messages from the board until until(messages) holds (the limit only ends a wait for a
    board that stopped; nothing is judged by it)."""
    got: list[dict] = []
    deadline = time.monotonic() + limit_s
    while not until(got):
        assert time.monotonic() < deadline, f"the board stopped answering: {got[-3:]}"
        if select.select([fd], [], [], 0.05)[0]:
            got += decoder.feed(os.read(fd, 4096))
    return got


def board_sessions(events: list[dict]) -> tuple[list[dict], list[int]]:
    """The sessions the board streamed, from its console, in order: the Hello that started
    each (its tick, the seq of its HelloAck) and the session's final account (the
    `session_end` a later Hello printed, else its vent); and the seq of every message the
    board sent that is not a sample frame (HelloAcks, Errors), as the board numbered them.
    The host repeats its Hello every 50 ms until a HelloAck arrives; a QEMU board that reads
    the pty late answers each one, and each restarts the session (docs/protocol.md)."""
    sessions: list[dict] = []
    not_frames: list[int] = []
    for e in events:
        kind = e["event"]
        if kind in ("hello", "refused_hello"):
            not_frames.append(int(e["ack_seq"]))
        elif kind == "error":
            not_frames.append(int(e["seq"]))
        if kind == "hello":
            sessions.append({"hello": e})
        elif sessions and (kind == "session_end" or kind.startswith("vent_")):
            sessions[-1]["account"] = e  # (a session_end comes after the session's vent)
    assert sessions and all("account" in s for s in sessions), events
    return sessions, sorted(not_frames)


def check_session(seq, tick, account: dict) -> None:
    """One session's frames that the host used (seq and board tick) against the board's own
    account of the session: every tick after the Hello's up to the last sampled one was
    streamed, or skipped and said so by an ADC-overrun frame."""
    hello_tick, sampled = int(account["hello_tick"]), int(account["sampled_tick"])
    frames, skipped, overruns = int(account["frames"]), int(account["skipped_ticks"]), int(account["overruns"])
    assert frames + skipped == sampled - hello_tick and (skipped == 0) == (overruns == 0), account
    # a vent inside the sample (watchdog, over-pressure) writes the account before that tick's
    # frame goes out, which the host may still use
    inside_sample = account["event"] in ("vent_watchdog", "vent_over_pressure")
    assert ((tick > hello_tick) & (tick <= sampled + inside_sample)).all(), account
    dseq, dtick = np.diff(seq), np.diff(tick)
    assert (dseq >= 1).all()
    # board time is the tick count: between two frames the host used, as many ticks as frames
    # sent, plus ticks the board skipped (at most all it skipped, each gap marked by an overrun)
    extra = dtick - dseq
    assert (extra >= 0).all() and extra.sum() <= skipped and (extra > 0).sum() <= overruns, (account, extra)


def check_stream(log_path, stdout: str, events: list[dict]) -> int:
    """The run judged on the board's clock, from three accounts that share no code: the
    host's summary, the host's record (board_time_us and seq of the frame each period used)
    and the board's console (each session's counts, the seq of each message that is not a
    sample frame). Returns the board ticks the last session streamed."""
    ok, lost, rejected, foreign = summary_value(stdout, "frames ok / lost / rejected / foreign-version")
    assert (lost, rejected, foreign) == (0, 0, 0), stdout  # no malformed frame, none missing
    assert summary_value(stdout, "out of sequence")[0] == 0, stdout
    (host_overruns,) = summary_value(stdout, "adc overruns")
    sessions, not_frames = board_sessions(events)
    accounts = [s["account"] for s in sessions]
    # the host admitted at most what the board sent, plus the frame of the tick the board vented
    # in: a vent inside the sample (watchdog, over-pressure) writes its account before that
    # tick's frame goes out (sg_board.c), and under load the host still reads it (8412 + 243 =
    # 8654 + 1 once)
    assert ok + host_overruns <= sum(int(a["frames"]) for a in accounts) + 1
    assert host_overruns <= sum(int(a["overruns"]) for a in accounts)
    rec = read(log_path)
    seq = rec.columns["seq"].astype(np.int64)
    board_us = rec.columns["board_time_us"].astype(np.int64)
    first = np.r_[True, np.diff(seq) != 0]  # a period without a new frame repeats the last one
    seq, board_us = seq[first], board_us[first]
    assert (board_us % 1000 == 0).all() and not np.isin(seq, not_frames).any()
    # each frame belongs to the session whose HelloAck came last before it: between that
    # HelloAck's seq and the board's next message that is not a sample frame
    judged = 0
    for s in sessions:
        ack = int(s["hello"]["ack_seq"])
        later = [n for n in not_frames if n > ack]
        mine = (seq > ack) & (seq < (later[0] if later else np.iinfo(np.int64).max))
        check_session(seq[mine], board_us[mine] // 1000, s["account"])
        judged += int(mine.sum())
    assert judged == len(seq)  # (none outside a session)
    return int(accounts[-1]["sampled_tick"]) - int(accounts[-1]["hello_tick"])


def wait_final_vent(q: Qemu, limit_s: float = 90) -> list[dict]:
    """The console once the session of the last Hello has vented. The Hellos the host
    repeated are queued before its commands, so they are all answered by then."""
    deadline = time.monotonic() + limit_s
    while True:
        events = [parse_event(x) for x in q.console_lines()]
        kinds = [e["event"] for e in events]
        last_hello = max((i for i, k in enumerate(kinds) if k == "hello"), default=len(kinds))
        if any(k.startswith("vent_") for k in kinds[last_hello:]):
            return events
        assert q.proc.poll() is None and time.monotonic() < deadline, f"the board never vented: {kinds[-5:]}"
        time.sleep(0.02)


def run_layout(elfs, tmp_path, target: str, fingers: int, duration: float):
    with Qemu(target, elfs[target], tmp_path / "console.txt") as q:
        assert q.runs_the_elf() and q.holds_pty_master(), "the pty's other end is not the QEMU running the ELF"
        cfg, flags = rig_config(tmp_path, fingers, q.pty)
        log = tmp_path / "run.csv"
        run = run_rig(APPS, cfg, *flags, "--duration", str(duration), "--log", str(log), timeout=duration + 30)
        assert run.returncode == EXIT["ok"], run.stdout + run.stderr
        # The Vent queues behind the commands QEMU has not read yet: on a loaded machine the
        # emulated UART drains more slowly than 1 kHz of commands arrive, and what is still
        # queued when the rig closes the pty can be lost with it; then the board's watchdog
        # ends the session 50 ticks after the last command that arrived (docs/firmware.md).
        with Drain(q.pty):
            events = wait_final_vent(q)
    vent = [e for e in events if e["event"].startswith("vent_")][-1]
    assert vent["event"] in ("vent_command", "vent_watchdog"), vent
    # The rig waits 100 ms of its own clock for a vented frame, which a QEMU board running
    # behind real time may not send in time; the board's console line is its confirmation.
    assert "vent               sent" in run.stdout, run.stdout
    # the handshake names the build target, the protocol and the board's channels, on the
    # board's console and in the HelloAck the host read; Hellos the host repeated before QEMU
    # read the pty each restarted the session (docs/protocol.md)
    hello = [e for e in events if e["event"] == "hello"][-1]
    assert (hello["target"], hello["protocol"], hello["channels"]) == (q.machine, "3", str(CHANNELS))
    assert (f"board              {q.machine} (protocol v3, {CHANNELS} flex, {CHANNELS} pressure, {CHANNELS} valve "
            "channels, 1000 Hz)\n") in run.stdout, run.stdout
    assert hello["tick"] == vent["hello_tick"]
    assert "vent_over_pressure" not in {e["event"] for e in events}
    ticks = check_stream(log, run.stdout, events)
    print(f"{target} K={fingers}: {ticks} board ticks streamed ({vent['skipped_ticks']} skipped), "
          f"{vent['commands']} commands, in a {duration} s run; ended by {vent['event']}; "
          f"{sum(e['event'] == 'hello' for e in events)} Hellos answered")
    return ticks


#: the targets the Python-host tests run on (both QEMU machines)
TARGETS = ["mps2_an385", "lm3s6965evb"]


# The 1 kHz softgrip-rig runs use the lm3s6965evb. QEMU's CMSDK UART (mps2-an385) takes one
# byte per pass of QEMU's main loop; beside two CPU hogs that carried 6.5-17 bytes per board
# tick, below the 24 of a 6-channel ValveCommand per tick, so the pty filled, the rig dropped
# commands and its final Vent ("vent NOT sent") and the board's watchdog vented. The PL011's
# 16-byte FIFO carried 35-38 (docs/firmware.md, "What QEMU does to the timing").
@pytest.mark.parametrize("fingers", [1, 2])
def test_rig_streams_to_the_firmware_in_qemu(elfs, tmp_path, fingers):
    run_layout(elfs, tmp_path, "lm3s6965evb", fingers, duration=3)


def test_rig_streams_ten_seconds_to_a_hand_of_three_fingers(elfs, tmp_path):
    run_layout(elfs, tmp_path, "lm3s6965evb", 3, duration=10)


def test_firmware_watchdog_vents_when_the_rig_dies(elfs, tmp_path):
    """softgrip-rig killed mid-run (SIGKILL: no Vent): the board vents on its own exactly one
    tick past its 50-tick command timeout, and says so in every frame after."""
    with Qemu("lm3s6965evb", elfs["lm3s6965evb"], tmp_path / "console.txt") as q:
        cfg, _ = rig_config(tmp_path, 1, q.pty)
        rig = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--duration", "30"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            q.wait_console("sgfw hello")
            time.sleep(0.5)  # let it command for a while (how long is judged on the board's ticks below)
            alive = rig.poll() is None  # (a rig that saw a vented frame would have stopped by itself)
        finally:
            rig.send_signal(signal.SIGKILL)
            rig.wait()
        with Drain(q.pty) as drain:
            vent = parse_event(q.wait_console("sgfw vent_watchdog")[0])
            vented_at = int(vent["tick"])
            while not any(m["type"] == "SensorFrame" and m["board_time_us"] >= (vented_at + 20) * 1000
                          for m in list(drain.decoder.messages)):
                assert q.proc.poll() is None
                time.sleep(0.02)
        frames = [m for m in drain.decoder.messages if m["type"] == "SensorFrame"]
    assert alive, rig.stdout.read()
    last_command = int(vent["last_command_tick"])
    assert vented_at - last_command == 50 + 1  # the first tick more than 50 ticks after the last command
    assert last_command > int(vent["hello_tick"]) and int(vent["commands"]) > 0  # the rig had been commanding
    after = [f for f in frames if f["board_time_us"] >= vented_at * 1000]
    assert after and all(f["status"] & 0x2 for f in after)  # "valves vented" from then on


@pytest.mark.parametrize("target", TARGETS)
def test_board_handshakes_streams_and_vents_without_commands(elfs, tmp_path, target):
    """The board, spoken to by the independent Python codec (softgrip.rig.protocol): the HelloAck,
    then one frame per board tick in sequence, and with no command ever sent the watchdog
    vents on tick hello + 51, flagged in exactly the frames from that tick on."""
    with Qemu(target, elfs[target], tmp_path / "console.txt") as q:
        assert q.runs_the_elf() and q.holds_pty_master(), "the pty's other end is not the QEMU running the ELF"
        fd = open_raw(q.pty)
        dec = P.StreamDecoder()
        try:
            os.write(fd, P.encode_frame({"type": "Hello", "seq": 0, "version": P.PROTOCOL_VERSION, "flags": 0}))
            got = read_messages(fd, dec, lambda g: len(g) >= 301)
        finally:
            os.close(fd)
        hello = parse_event(q.wait_console("sgfw hello")[0])
        vent = parse_event(q.wait_console("sgfw vent_watchdog")[0])
    ack, frames = got[0], got[1:301]
    assert ack == {"type": "HelloAck", "seq": ack["seq"], "version": P.PROTOCOL_VERSION, "n_flex": CHANNELS,
                   "n_pressure": CHANNELS, "n_valves": CHANNELS, "sample_rate_hz": 1000, "target": q.machine}
    assert hello["target"] == q.machine and int(hello["ack_seq"]) == ack["seq"] and dec.rejected == {}
    assert [f["seq"] for f in frames] == list(range(ack["seq"] + 1, ack["seq"] + 301))
    t0 = int(hello["tick"])
    for prev, f in zip([{"board_time_us": t0 * 1000}] + frames, frames):
        step = f["board_time_us"] - prev["board_time_us"]
        assert step == 1000 or (step > 1000 and f["status"] & 0x1), (prev, f)  # a skipped tick is flagged
    assert int(vent["tick"]) == t0 + 51 and int(vent["last_command_tick"]) == t0
    for f in frames:
        assert bool(f["status"] & 0x2) == (f["board_time_us"] >= (t0 + 51) * 1000), f


@pytest.mark.parametrize("target", TARGETS)
def test_version_mismatch_is_refused(elfs, tmp_path, target):
    """A host of another protocol version gets no session: CRC-valid v1 and v2 frames are not
    answered, a v3 Hello announcing version 4 is answered with the board's version (so that
    host can refuse) but starts no stream. Judged by the board's sequence numbers."""
    with Qemu(target, elfs[target], tmp_path / "console.txt") as q:
        fd = open_raw(q.pty)
        dec = P.StreamDecoder()
        try:
            for old in (1, 2):
                os.write(fd, P.encode_frame({"type": "Hello", "seq": 0, "version": old, "flags": 0}, version=old))
            os.write(fd, P.encode_frame({"type": "Hello", "seq": 1, "version": P.PROTOCOL_VERSION + 1, "flags": 0}))
            q.wait_console("sgfw refused_hello")
            os.write(fd, P.encode_frame({"type": "Hello", "seq": 2, "version": P.PROTOCOL_VERSION, "flags": 0}))
            got = read_messages(fd, dec, lambda g: len(g) >= 3)
        finally:
            os.close(fd)
        events = [parse_event(x) for x in q.console_lines()]
    refused_ack, ack, first_frame = got[:3]
    assert refused_ack["type"] == "HelloAck" and refused_ack["version"] == 3  # the v1, v2 frames got nothing
    assert ack["type"] == "HelloAck" and ack["seq"] == refused_ack["seq"] + 1  # no frame streamed in between
    assert first_frame["type"] == "SensorFrame" and first_frame["seq"] == ack["seq"] + 1
    assert dec.rejected == {}
    kinds = [e["event"] for e in events]
    assert kinds.index("foreign_version") < kinds.index("refused_hello") < kinds.index("hello")
    assert [e["version"] for e in events if e["event"] == "foreign_version"] == ["1", "2"]
    refused = next(e for e in events if e["event"] == "refused_hello")
    assert refused["version"] == "4" and int(refused["ack_seq"]) == refused_ack["seq"]


def hostile_stream(rng: np.random.Generator, n: int) -> bytes:
    """n chunks between delimiters: valid 6-channel ValveCommands, the same mutated (bytes
    changed, dropped, inserted, cut), garbage, channel counts that lie (0..40 said, 0..20
    carried, CRC valid), valid commands of another channel count."""
    out = bytearray()
    for k in range(n):
        cmd = P.encode_frame({"type": "ValveCommand", "seq": k % 65536, "valve": [int(v) for v in rng.integers(0, 4096, CHANNELS)]})
        kind = k % 6
        if kind == 0:
            chunk = cmd
        elif kind == 1:
            body = bytearray(cmd[:-1])
            i = int(rng.integers(len(body)))
            op = int(rng.integers(4))
            if op == 0:
                body[i] = int(rng.integers(1, 256))
            elif op == 1:
                del body[i]
            elif op == 2:
                body.insert(i, int(rng.integers(0, 256)))
            else:
                body = body[:i]
            chunk = bytes(body) + b"\0"
        elif kind == 2:
            chunk = bytes(rng.integers(1, 256, int(rng.integers(1, 120)), dtype=np.uint8)) + b"\0"
        elif kind == 3:
            count, carried = int(rng.integers(0, 41)), int(rng.integers(0, 21))
            payload = bytes([count]) + b"\x34\x12" * carried
            chunk = P.frame_of(P.HEADER.pack(P.PROTOCOL_VERSION, 0x20, k % 65536, len(payload)) + payload)
        elif kind == 4:
            chunk = P.encode_frame({"type": "ValveCommand", "seq": k % 65536, "valve": [100] * int(rng.integers(1, CHANNELS))})
        else:
            chunk = cmd
        out += chunk
    return bytes(out)


def test_firmware_and_the_python_codec_agree_on_hostile_frames(patient_elfs, tmp_path):
    """The C codec compiled for the Cortex-M, judged frame by frame against the independent
    Python codec: a stream of valid, mutated, lying and garbage frames after a Hello; the board's
    own account at the final Vent must equal what softgrip.rig.protocol makes of the same bytes:
    every command it decodes (with the board's channel count) applied, everything else refused.
    The ~20 kB are written as fast as the pty takes them: the board must lose none (a full
    receive ring pauses the UART; docs/firmware.md). On a board built with a 60 s watchdog: the
    bytes cross QEMU's UART at the host's pace, so beside two CPU hogs two valid commands could
    arrive more than the default 50 board ticks apart and the watchdog vent mid-stream, as it
    must; the watchdog's own tests use the default build."""
    stream = hostile_stream(np.random.default_rng(28), 600)
    python = P.StreamDecoder()
    decoded = python.feed(stream)
    commands = sum(1 for m in decoded if m["type"] == "ValveCommand" and len(m["valve"]) == CHANNELS)
    refused = sum(python.rejected.values()) + sum(1 for m in decoded if len(m.get("valve", [])) != CHANNELS)
    assert commands >= 200 and refused >= 300 and "foreign version" not in python.rejected
    with Qemu("lm3s6965evb", patient_elfs["lm3s6965evb"], tmp_path / "console.txt") as q:
        boot = parse_event(q.wait_console("sgfw boot ")[0])
        assert int(boot["command_timeout_ticks"]) == PATIENT_TIMEOUT_MS  # (1 kHz: the patient build)
        with Drain(q.pty) as drain:
            os.write(drain.fd, P.encode_frame({"type": "Hello", "seq": 0, "version": P.PROTOCOL_VERSION, "flags": 0}))
            q.wait_console("sgfw hello")
            for i in range(0, len(stream), 512):  # (a pty takes a few KiB at a time)
                os.write(drain.fd, stream[i:i + 512])
            os.write(drain.fd, b"\0" + P.encode_frame({"type": "Vent", "seq": 1}))
            vent = parse_event(q.wait_console("sgfw vent_", limit_s=60)[0])
        assert drain.decoder.rejected == {}  # (and what the board sent was well formed)
    assert vent["event"] == "vent_command", vent  # (not the watchdog: commands kept coming)
    assert (int(vent["commands"]), int(vent["rejected"])) == (commands, refused), python.rejected
