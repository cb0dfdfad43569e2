"""A board that breaks the protocol's sequence and time rules, on real processes over a real
pty: softgrip-virtual-rig sends CRC-valid frames that only the host's semantic checks can
refuse (a clock that steps back or jumps, replays, reordering, duplicates, a frozen board, a
foreign version mid-run, reserved status bits, an Error report, a board that vents on its
own). In each run, whatever the board did:

- no command in the log steps faster than the slope limit against the host's own clock;
- the controller (adaptive-sliding) never adapts on a refused sample: a row whose frame is
  the previous row's has the previous row's controller signals, and the frames used never go
  back in seq or board time;
- the exit code and message are the documented ones (docs/rig.md, "Faults"), the board saw
  the Vent, and the log holds every row up to the end.

The exact time bounds are checked on a stepped clock (tests/cpp/rt/test_rig_loop_scripted.cpp);
here the host's scheduling is real, so these tests check what happened, not within how many
microseconds.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from softgrip.rig import protocol

from rig_harness import EXIT, REPO, VirtualRig, find_apps, read_log, run_rig, summary_value, write_config

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

RATE = 20.0        # bar/s, examples/rig.toml
WATCHDOG = 0.500   # s, generous: no assertion depends on how soon it fires (the 20 ms default is timed on a stepped clock)


def fault_run(tmp_path, link, flags, duration="1.5", controller="adaptive", **keys):
    keys.setdefault("watchdog_ms", str(int(WATCHDOG * 1e3)))
    keys.setdefault("command_timeout_ms", "2000")
    cfg = write_config(tmp_path, str(link), **keys)
    log_path = tmp_path / "run.csv"
    with VirtualRig(APPS, cfg, link, *flags) as vr:
        run = run_rig(APPS, cfg, "--controller", controller, "--duration", duration, "--log", str(log_path))
        time.sleep(0.05)
    log = read_log(log_path) if log_path.exists() else None
    return run, vr, log


# The log prints t and p_cmd with 6 decimals: each difference is known to 1e-6 s and 1e-6 bar.
LOG_RESOLUTION = RATE * 1e-6 + 1e-6


def assert_slope_limited_on_host_time(log, watchdog_s=WATCHDOG):
    t = log["t"]
    for i in (1, 2):
        p = log[f"p_cmd_{i}"]
        allowed = RATE * np.minimum(np.diff(t), watchdog_s) + LOG_RESOLUTION
        worst = np.max(np.abs(np.diff(p)) - allowed) if len(p) > 1 else -1
        assert worst <= 0, f"p_cmd_{i} stepped {worst:.4f} bar beyond the slope limit"
        assert p[0] <= RATE * 0.001 + 1e-6  # the first command starts from the vented chambers


def assert_never_adapted_on_a_refused_frame(log):
    seq, bt = log["seq"].astype(int), log["board_time_us"].astype(np.int64)
    assert np.all(np.diff(seq) >= 0), "a row used an older frame than the row before"
    assert np.all(np.diff(bt) >= 0), "a row used a frame stamped earlier than the row before"
    same = np.diff(seq) == 0
    for name in log.dtype.names:
        if name.startswith("ctrl_"):
            moved = np.diff(log[name])[same] != 0
            assert not moved.any(), f"{name} changed in a period without a new admitted frame"


def assert_complete(run, vr, log):
    assert vr.event("vent_received") is not None, vr.lines
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]


def out_of_sequence(stdout):
    total, dup, reord, replayed, not_adv, jump = summary_value(stdout, "out of sequence")
    return dict(total=total, duplicate=dup, reordered=reord, replayed=replayed, not_advancing=not_adv, jump=jump)


@pytest.fixture
def link(tmp_path):
    return tmp_path / "vrig"


@pytest.mark.parametrize("step_ms, kind", [(-100, "not_advancing"), (+1000, "jump")], ids=["back", "ahead"])
def test_board_clock_step_is_refused_then_a_protocol_error(tmp_path, link, step_ms, kind):
    run, vr, log = fault_run(tmp_path, link, ["--clock-step-at", "0.5", "--clock-step-ms", str(step_ms)])
    assert run.returncode == EXIT["protocol"], run.stdout + run.stderr
    assert "more than safety.max_out_of_sequence = 10" in run.stderr
    n = out_of_sequence(run.stdout)
    assert n[kind] == 11 and n["total"] == 11, n
    assert vr.event("clock_stepped") is not None
    # the log ends at the last admitted frame: board time never jumped in it
    assert np.all(np.diff(log["board_time_us"].astype(np.int64)) <= WATCHDOG * 1e6)
    assert_slope_limited_on_host_time(log)
    assert_never_adapted_on_a_refused_frame(log)
    assert_complete(run, vr, log)


@pytest.mark.parametrize("flags, kind, count", [
    (["--replay-at", "0.5", "--replay-count", "5"], "replayed", 5),
    (["--reorder-at", "0.5"], "reordered", 1),
    (["--duplicate-at", "0.5", "--duplicate-count", "3"], "duplicate", 3),
], ids=["replay", "reorder", "duplicate"])
def test_replayed_reordered_and_duplicate_frames_are_counted_not_used_not_lost(tmp_path, link, flags, kind, count):
    run, vr, log = fault_run(tmp_path, link, flags)
    assert run.returncode == 0, run.stdout + run.stderr
    n = out_of_sequence(run.stdout)
    assert n[kind] == count and n["total"] == count, n
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    assert lost == 0 and rejected == 0, run.stdout  # a replay once cost 765 "lost" frames
    assert_slope_limited_on_host_time(log)
    assert_never_adapted_on_a_refused_frame(log)
    assert_complete(run, vr, log)


def test_frozen_board_repeating_one_frame_is_a_protocol_error(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--freeze-at", "0.5"])
    assert run.returncode == EXIT["protocol"], run.stdout + run.stderr
    assert out_of_sequence(run.stdout)["duplicate"] == 11
    assert vr.event("frozen") is not None
    assert_slope_limited_on_host_time(log)
    assert_never_adapted_on_a_refused_frame(log)
    assert_complete(run, vr, log)


def test_frozen_board_does_not_feed_the_watchdog(tmp_path, link):
    # with the duplicate count out of the way, the watchdog is what stops a frozen board
    run, vr, log = fault_run(tmp_path, link, ["--freeze-at", "0.5"], duration="2", max_out_of_sequence="1000000")
    assert run.returncode == EXIT["watchdog"], run.stdout + run.stderr
    assert "WatchdogTimeout: no valid sensor frame for" in run.stderr
    assert_slope_limited_on_host_time(log)
    assert_complete(run, vr, log)


def test_foreign_version_mid_run_is_a_version_mismatch(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--foreign-at", "0.5"])
    assert run.returncode == EXIT["version"], run.stdout + run.stderr  # was 4 (ProtocolError)
    assert ("VersionMismatch: protocol version mismatch: softgrip-rig speaks v3, the board v4 (update softgrip "
            "to a release that speaks protocol v4) (a frame during the run); vented") in run.stderr
    assert abs(log["board_time_us"][-1] * 1e-6 - 0.5) < 0.01
    assert_slope_limited_on_host_time(log)
    assert_complete(run, vr, log)


def test_heartbeats_between_frames_share_the_sequence_and_cost_no_loss(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--heartbeat-ms", "5"])
    assert run.returncode == 0, run.stdout + run.stderr
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    assert lost == 0 and out_of_sequence(run.stdout)["total"] == 0, run.stdout
    assert_complete(run, vr, log)


def test_adc_overrun_frames_are_counted_and_not_stepped_on(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--adc-overrun-at", "0.5", "--adc-overrun-frames", "5"])
    assert run.returncode == 0, run.stdout + run.stderr
    assert summary_value(run.stdout, "adc overruns") == [5]
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    assert lost == 0
    assert_never_adapted_on_a_refused_frame(log)
    assert_complete(run, vr, log)


def test_reserved_status_bits_are_rejected_frames(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--reserved-status-at", "0.5"], duration="2")
    assert run.returncode == EXIT["watchdog"], run.stdout + run.stderr  # no valid frame after 0.5 s
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    assert rejected > 0  # every frame after 0.5 s, until the watchdog fired
    assert abs(log["board_time_us"][-1] * 1e-6 - 0.5) < 0.01
    assert_complete(run, vr, log)


def test_board_error_report_is_a_protocol_error(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--error-at", "0.5"])
    assert run.returncode == EXIT["protocol"], run.stdout + run.stderr
    assert "ProtocolError: board reported error code 257 detail 1" in run.stderr
    assert_complete(run, vr, log)


def test_board_venting_on_its_own_is_a_protocol_error(tmp_path, link):
    run, vr, log = fault_run(tmp_path, link, ["--self-vent-at", "0.5"])
    assert run.returncode == EXIT["protocol"], run.stdout + run.stderr
    assert "the board reports it vented on its own" in run.stderr
    assert_complete(run, vr, log)


# ---------------------------------------------------------------------------------------
# Every exit code docs/rig.md lists, from a real process.

def _docs_exit_codes() -> set[int]:
    text = (REPO / "docs" / "rig.md").read_text()
    table = text[text.index("| fault | detected when"):]
    table = table[:table.index("\n\n")]
    return {int(m) for m in re.findall(r"\|\s*(\d+)\s*\|\s*[\w`,. -]*\|?\s*$", table, re.M)}


EXIT_CASES = {
    0: dict(flags=[], args=["--duration", "0.5"]),
    2: dict(flags=None, args=["--duration", "0.5", "--controller", "no-such-controller"]),
    3: dict(flags=None, args=["--duration", "0.5"], device="missing"),
    4: dict(flags=["--error-at", "0.2"], args=["--duration", "1"]),
    5: dict(flags=["--version", "1"], args=["--duration", "1"]),
    6: dict(flags=["--stop-after", "0.2"], args=["--duration", "2"]),
    7: dict(flags=["--nan-at", "0.2"], args=["--duration", "1"]),
    8: dict(flags=None, args=["--duration", "0.5", "--realtime", "enforce"], no_rt_caps=True),
    # a reference whose rates overflow to inf (A w = 1e311): the PID refuses it at its first step
    9: dict(flags=[], args=["--duration", "1", "--controller", "pid", "--reference", "sine:0,1e308,1000"]),
    # a fingertip controller whose tip stream never starts (port 0: any free port, no sender)
    10: dict(flags=[], args=["--duration", "1", "--controller", "cartesian-adaptive"],
             keys=dict(source='"udp"', bind='"127.0.0.1:0"')),
}


def test_the_documented_exit_codes_are_all_tested():
    assert _docs_exit_codes() == set(EXIT_CASES), _docs_exit_codes()


@pytest.mark.parametrize("code", sorted(EXIT_CASES))
def test_every_documented_exit_code_from_a_real_process(tmp_path, link, code):
    case = EXIT_CASES[code]
    device = str(tmp_path / "no-such-tty") if case.get("device") == "missing" else str(link)
    cfg = write_config(tmp_path, device, watchdog_ms="500", command_timeout_ms="2000", **case.get("keys", {}))
    cmd = [str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant", *case["args"]]
    if "--controller" in case["args"][2:]:
        cmd = [str(APPS / "softgrip-rig"), "--config", str(cfg), *case["args"]]
    if case.get("no_rt_caps"):
        # SCHED_FIFO refused: without CAP_SYS_NICE and with RLIMIT_RTPRIO 0 even root cannot
        cmd = ["setpriv", "--bounding-set=-sys_nice,-ipc_lock", "--inh-caps=-sys_nice,-ipc_lock",
               "prlimit", "--rtprio=0", *cmd]
    if case["flags"] is None:
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
    else:
        with VirtualRig(APPS, cfg, link, *case["flags"]):
            run = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
    assert run.returncode == code, run.stdout + run.stderr


# ---------------------------------------------------------------------------------------
# A signal during the handshake: acted on at once, not after the handshake gives up.

def test_sigint_during_the_handshake_vents_and_exits_before_the_handshake_times_out(tmp_path):
    """softgrip-rig against a board that never answers (a raw pty nobody answers on), SIGINT
    once the Hello is out: the rig vents and exits 0, "stopped by signal", instead of waiting
    out its 60 s handshake timeout (exit 4). (The serial wait once restarted its full timeout
    after EINTR.) How soon: bench/rig_reactions.py (docs/benchmarks.md)."""
    import tty

    master, slave = os.openpty()
    tty.setraw(slave)
    cfg = write_config(tmp_path, os.ttyname(slave), handshake_timeout_ms="60000")
    seen: list[str] = []

    def board():  # it only watches what the rig sends
        dec = protocol.StreamDecoder()
        while "Vent" not in seen:
            try:
                data = os.read(master, 256)
            except OSError:
                return
            seen.extend(m["type"] for m in dec.feed(data))

    reader = threading.Thread(target=board, daemon=True)
    reader.start()
    proc = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        while not seen and proc.poll() is None:
            time.sleep(0.01)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    reader.join(timeout=5)
    os.close(master)
    os.close(slave)
    assert proc.returncode == 0, out + err
    assert "stopped by signal" in out, out
    assert seen[0] == "Hello" and "Vent" in seen, seen
