"""softgrip-rig against softgrip-virtual-rig: real processes, a real pty, real time.

These tests check what holds on any host, however busy: the documented exit code and
message, the order of events (the fault, then the Vent, on each side of the link), counts
(rows, periods, frames, skipped deadlines, which add up exactly), bounds on the board's clock
(its tick-counted sample stamps) and lower bounds that a stall can only make larger (the
watchdog's "no valid frame for X ms" is never less than the watchdog). None asserts how soon
something happened on the host's clock: the exact times are checked on a stepped clock
(tests/cpp/rt/test_rig_loop_scripted.cpp), and the real-time numbers (vent delays, jitter)
are benchmark numbers (bench/rig_reactions.py, docs/benchmarks.md). The watchdog is 500 ms
in every test, the one about the watchdog included: no assertion depends on how soon it
fires, only on its firing, and never before a gap.
"""
from __future__ import annotations

import re
import signal
import subprocess
import time

import numpy as np
import pytest

import softgrip
from softgrip.rig.log import RigLog

from rig_harness import EXIT, VirtualRig, find_apps, read_log, run_rig, summary_value, tracking_rmse, write_config

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

TIMING_COLUMNS = ("latency_us", "exec_us", "frame_age_us", "overrun")


@pytest.fixture
def link(tmp_path):
    return tmp_path / "vrig"


WATCHDOG_MS = 500  # generous where the watchdog is not under test; no bound depends on it


def test_five_second_adaptive_run_tracks_and_accounts_for_every_period(tmp_path, link):
    cfg = write_config(tmp_path, str(link), watchdog_ms=str(WATCHDOG_MS), command_timeout_ms="2000")
    offline = run_rig(APPS, cfg, "--controller", "adaptive", "--duration", "5", "--offline", "--log",
                      str(tmp_path / "offline.csv"))
    assert offline.returncode == 0, offline.stderr
    with VirtualRig(APPS, cfg, link) as vr:
        run = run_rig(APPS, cfg, "--controller", "adaptive", "--duration", "5", "--log", str(tmp_path / "adaptive.csv"))
    assert run.returncode == 0, run.stdout + run.stderr
    log = read_log(tmp_path / "adaptive.csv")
    # The finger follows the reference at all (a dead command path leaves the error at the
    # reference's own swing, ~0.3 rad RMS). How closely it tracks compared with the offline twin
    # depends on how much CPU the host gave the loop: bench/rig_reactions.py prints that ratio.
    rmse = tracking_rmse(log)
    print(f"tracking RMSE rig {rmse} rad, offline twin {tracking_rmse(read_log(tmp_path / 'offline.csv'))} rad")
    assert (rmse < 0.1).all(), rmse
    overruns, skipped = summary_value(run.stdout, "overruns")
    assert 4995 <= len(log) + skipped <= 5100, (len(log), skipped)
    assert log["t"][-1] <= 5.0
    for col in TIMING_COLUMNS:
        assert col in log.dtype.names
    assert log["latency_us"].min() >= 0
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    (periods,) = summary_value(run.stdout, "periods run")
    # the periods before the first frame have no row; the first row's deadline counts them
    waiting = int(round(log["t"][0] * 1e3 - log["latency_us"][0] * 1e-3))
    assert 0 <= periods - len(log) - waiting <= 1, (periods, len(log), waiting)
    assert "vent               sent, confirmed by the board" in run.stdout
    assert vr.event("vent_received") is not None
    # the board named by its HelloAck: the virtual rig's target, its default 4 channels of each
    assert ("board              softgrip-virtual-rig (protocol v3, 4 flex, 4 pressure, 4 valve channels, "
            "1000 Hz)\n") in run.stdout
    # "plus whatever else a controller logs": one ctrl_<name> column per controller signal,
    # named as the controller (through the bindings) names them, in the rig log and in the
    # offline twin's alike, read by the rig-log reader with the extra columns kept
    names = softgrip.AdaptiveSlidingController(softgrip.Finger.thesis()).signal_names
    assert {"s_1", "s_2", "V_hat", "fx_hat"} <= set(names)
    for path in (tmp_path / "adaptive.csv", tmp_path / "offline.csv"):
        rl = RigLog.read_csv(path, require=["t", "p", "q"])
        for nm in names:
            col = rl.columns[f"ctrl_{nm}"]
            assert col.shape == (len(rl),) and np.isfinite(col).all(), (path, nm)
        assert np.ptp(rl.columns["ctrl_s_1"]) > 0  # the sliding variable moves


def test_offline_twin_with_the_force_estimate_tracks_like_the_closed_loop_simulator(tmp_path, link):
    # The same controller (the default normalised gains, force estimate on, exact estimate), reference, virtual
    # rig and seed through the rig's signal path (calibration counts, the supervisor's 20 bar/s
    # slope limit) and through simulate_closed_loop (neither). Before the controller knew the
    # supervisor's slope limit, its adaptation laws integrated the torque the supervisor held
    # back during the start from rest: F_hat wound up and the twin tracked 1.5x worse.
    np = pytest.importorskip("numpy")
    from softgrip import Finger, _core
    from softgrip.finger import control, references

    cfg = write_config(tmp_path, str(link), estimate_force="true")
    twin = run_rig(APPS, cfg, "--controller", "adaptive", "--reference", "free", "--duration", "5",
                   "--offline", "--log", str(tmp_path / "offline.csv"))
    assert twin.returncode == 0, twin.stderr
    rmse_twin = tracking_rmse(read_log(tmp_path / "offline.csv"))
    finger = Finger.thesis()
    res = control.simulate_closed_loop(
        _core.VirtualRig(finger, {"seed": 1, "flex_noise": 0.003, "pressure_noise": 0.005}),
        control.AdaptiveSlidingController(finger), references.thesis_adaptive_free(), 5.0)
    m = res.t >= 1.0
    rmse_sim = np.sqrt(np.mean((res.q_meas[m] - res.qd[m]) ** 2, axis=0))
    print(f"tracking RMSE offline twin {rmse_twin} rad, simulate_closed_loop {rmse_sim} rad")
    assert (rmse_twin < 0.03).all(), rmse_twin  # no limit cycle (it had ~0.4 rad)
    assert (rmse_twin <= 1.25 * rmse_sim).all(), (rmse_twin, rmse_sim)


def run_fault(tmp_path, link, flags, expect_code, *, duration="3", **keys):
    """Runs softgrip-rig (constant controller) once against a board injecting `flags`; the
    exit code must be the expected one. Returns (run, virtual rig, log)."""
    keys.setdefault("command_timeout_ms", "2000")  # the board's own watchdog: not under test here
    keys.setdefault("watchdog_ms", str(WATCHDOG_MS))
    cfg = write_config(tmp_path, str(link), **keys)
    log_path = tmp_path / "fault.csv"
    with VirtualRig(APPS, cfg, link, *flags) as vr:
        run = run_rig(APPS, cfg, "--controller", "constant", "--duration", duration, "--log", str(log_path))
        time.sleep(0.05)
    assert run.returncode == expect_code, f"exit {run.returncode}, expected {expect_code}:\n{run.stdout}{run.stderr}"
    return run, vr, read_log(log_path)


def assert_vented_after(vr, event):
    """The board saw the Vent, and only after `event` (both on the board's one clock)."""
    assert vr.event(event) is not None, vr.lines[-5:]
    assert vr.event("vent_received") is not None, vr.lines[-5:]
    assert vr.event("vent_received") > vr.event(event), (vr.event(event), vr.event("vent_received"))


def last_board_time_s(log) -> float:
    return float(log["board_time_us"][-1]) * 1e-6


def assert_rows_account_for_the_run(run, log, duration_s):
    """One row per period that had a frame; the periods before the first frame (the first
    row's deadline counts them) have none, nor do the deadlines a late period skipped; together
    they are the run's deadlines, whatever the host did."""
    (periods,) = summary_value(run.stdout, "periods run")
    _, skipped = summary_value(run.stdout, "overruns")
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    waiting = int(round(log["t"][0] * 1e3 - log["latency_us"][0] * 1e-3))
    assert 0 <= periods - len(log) - waiting <= 1, (periods, len(log), waiting)
    assert abs(periods + skipped - duration_s * 1e3) <= 2, (periods, skipped)


def test_stream_stop_trips_the_watchdog_and_vents(tmp_path, link):
    # docs/rig.md: no admitted frame for watchdog_ms of host time -> WatchdogTimeout, Vent in
    # that period. The time it says it waited is never less than the watchdog (a stall makes
    # it longer, never shorter); how soon it fires is timed on a stepped clock
    # (test_rig_loop_scripted.cpp) and benchmarked (bench/rig_reactions.py).
    run, vr, log = run_fault(tmp_path, link, ["--stop-after", "0.3"], EXIT["watchdog"])
    since = float(re.search(r"no valid sensor frame for ([\d.]+) ms", run.stderr).group(1))
    assert since >= WATCHDOG_MS, run.stderr  # (fires past it; the message rounds to 1 us)
    assert "vented" in run.stderr
    assert_vented_after(vr, "streaming_stopped")
    # the log keeps every row up to the fault, the last with the last frame the board sent
    # before it stopped (stamped by the board's tick count)
    assert last_board_time_s(log) <= 0.3 + 0.002
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]


@pytest.mark.parametrize("flag, event, message", [
    ("--nan-at", "nan_injected", "SensorFault: board flagged a reading invalid (non-finite"),
    ("--out-of-range-at", "out_of_range_injected", "SensorFault: segment 1 flex reading"),
], ids=["nan", "out_of_range"])
def test_a_faulty_reading_is_a_sensor_fault_vented_after_it_and_logged_up_to_it(tmp_path, link, flag, event, message):
    run, vr, log = run_fault(tmp_path, link, [flag, "0.3"], EXIT["sensor"])
    assert message in run.stderr, run.stderr
    assert_vented_after(vr, event)
    # the faulty frame, sent at the board's 0.3 s, is not in the log; the one before it is
    assert 0.29 <= last_board_time_s(log) <= 0.3 + 0.002
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]


def test_a_sixteen_channel_board_serves_a_one_finger_run(tmp_path, link):
    # 16-channel sensor frames are the longest frames of the protocol (82 bytes): the real pty,
    # the transports' buffers and the decoder take every one of them at 1 kHz
    run, vr, log = run_fault(tmp_path, link, ["--channels", "16"], EXIT["ok"], duration="1")
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    assert ok > 0 and rejected == 0 and foreign == 0, run.stdout
    assert vr.event("first_command") is not None and len(log) > 0


def test_the_virtual_rig_refuses_a_channel_count_above_16(tmp_path, link):
    cfg = write_config(tmp_path, str(link))
    r = subprocess.run([str(APPS / "softgrip-virtual-rig"), "--config", str(cfg), "--channels", "17"],
                       capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "--channels in [1, 16]" in r.stderr, r.stderr


@pytest.mark.parametrize("version", ["1", "2"])
def test_wrong_protocol_version_refuses_to_start(tmp_path, link, version):
    # a board of protocol v1 (4 fixed channels) or v2 (no target): refused at its HelloAck, with what to do
    run, vr, log = run_fault(tmp_path, link, ["--version", version], EXIT["version"])
    assert (f"VersionMismatch: protocol version mismatch: softgrip-rig speaks v3, the board v{version} (update the "
            f"board's firmware to protocol v3, or run a softgrip release that speaks v{version})") in run.stderr
    assert vr.event("first_command") is None  # not a single valve command
    assert vr.event("vent_received") is not None
    assert len(log) == 0


def test_corrupt_frames_are_counted_and_rejected(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--corrupt", "0.2"], EXIT["ok"], duration="1.5")
    assert run.returncode == 0, run.stdout + run.stderr
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    corrupted = vr.stat("corrupted", at_vent=True)
    # a frame the full pty would not take whole (a busy host) is lost, or its head merges
    # with the next frame into one more invalid one: the board counts those
    unsent = vr.stat("unsent", at_vent=True)
    # every corrupted frame is rejected (a frame in flight at the end may be missing) and
    # each one shows as a gap in the sequence numbers
    assert corrupted - 5 <= rejected <= corrupted + unsent, (rejected, corrupted, unsent)
    assert 0.15 * (ok + rejected) < rejected < 0.25 * (ok + rejected)
    assert lost >= rejected - 5
    assert_rows_account_for_the_run(run, log, 1.5)


def test_dropped_frames_show_as_lost(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--drop", "0.1"], EXIT["ok"], duration="1.5")
    assert run.returncode == 0, run.stdout + run.stderr
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    dropped = vr.stat("dropped", at_vent=True)
    unsent = vr.stat("unsent", at_vent=True)  # lost whole, or merged with the next: two lost
    assert dropped - 5 <= lost <= dropped + 2 * unsent, (lost, dropped, unsent)
    assert rejected <= unsent


def test_short_pause_is_ridden_through(tmp_path, link):
    # 8 ms without a frame, well inside the watchdog: the run goes on to its end. The board's
    # tick-counted stamps show the gap in the log (its ticks go on while it is silent).
    run, vr, log = run_fault(tmp_path, link, ["--pause-at", "0.3", "--pause-ms", "8"], EXIT["ok"], duration="1")
    assert vr.event("pause_started") is not None
    gaps = np.diff(log["board_time_us"].astype(np.int64))
    assert gaps.max() >= 8000, gaps.max()
    assert_rows_account_for_the_run(run, log, 1.0)


def test_long_pause_trips_the_watchdog_after_the_pause_began(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--pause-at", "0.3", "--pause-ms", "3000"], EXIT["watchdog"],
                             duration="3")
    assert "WatchdogTimeout: no valid sensor frame for" in run.stderr
    assert_vented_after(vr, "pause_started")
    assert last_board_time_s(log) <= 0.3 + 0.002


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_vents_flushes_the_log_and_exits_zero(tmp_path, link, sig):
    cfg = write_config(tmp_path, str(link), watchdog_ms=str(WATCHDOG_MS), command_timeout_ms="2000")
    log_path = tmp_path / "sig.csv"
    with VirtualRig(APPS, cfg, link) as vr:
        proc = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant",
                                 "--log", str(log_path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            time.sleep(1.0)
            proc.send_signal(sig)
            out, err = proc.communicate(timeout=5)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        time.sleep(0.05)
    assert proc.returncode == 0, out + err
    assert "stopped by signal" in out
    assert vr.event("vent_received") is not None
    log = read_log(log_path)
    assert summary_value(out, "log rows / dropped") == [len(log), 0]
    assert len(log) > 0


def test_killed_rig_is_vented_by_the_board_watchdog(tmp_path, link):
    """SIGKILL cannot be caught: the board's own command watchdog vents. docs/rig.md: the
    board vents at its first tick more than command_timeout_ms after the tick that read the
    last command. Here: the rig ran until the kill, the board vented on its own (the rig never
    sent a Vent) after the kill, and no sooner than command_timeout_ms after the last command
    it read (a lower bound a stall cannot break; how much later is bench/rig_reactions.py's)."""
    timeout_ms = 300
    cfg = write_config(tmp_path, str(link), watchdog_ms=str(WATCHDOG_MS), command_timeout_ms=str(timeout_ms))
    with VirtualRig(APPS, cfg, link) as vr:
        proc = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        while vr.event("first_command") is None and proc.poll() is None:
            time.sleep(0.01)
        time.sleep(0.2)
        running = proc.poll() is None
        killed = time.monotonic_ns()
        proc.kill()
        _, err = proc.communicate()
        while vr.event("command_timeout_vent") is None and vr.proc.poll() is None:
            time.sleep(0.01)
    assert running, f"the rig stopped before SIGKILL: {err.strip()[-300:]}"
    vent = vr.event("command_timeout_vent")
    assert vent is not None, vr.lines[-5:]
    assert vr.event("vent_received") is None  # the board's own vent, not the rig's
    assert vr.event("last_command") < vent and killed < vent
    assert (vent - vr.event("last_command")) / 1e6 > timeout_ms


def test_missing_device_and_bad_config_are_clear_errors(tmp_path):
    cfg = write_config(tmp_path, str(tmp_path / "no-such-tty"))
    run = run_rig(APPS, cfg, "--duration", "1")
    assert run.returncode == EXIT["transport"]
    assert f"cannot open serial device {tmp_path / 'no-such-tty'}" in run.stderr
    bad = write_config(tmp_path, "/dev/null", watchdog_ms='"twenty"')
    run = run_rig(APPS, bad, "--duration", "1")
    assert run.returncode == EXIT["config"]
    assert "safety.watchdog_ms: expected a number, got a string" in run.stderr
    assert f"{bad}:" in run.stderr  # file:line:col


def test_board_disappearing_is_a_transport_error(tmp_path, link):
    """The link itself goes (board unplugged): TransportError, exit 3, log kept."""
    cfg = write_config(tmp_path, str(link), watchdog_ms=str(WATCHDOG_MS), command_timeout_ms="2000")
    log_path = tmp_path / "gone.csv"
    with VirtualRig(APPS, cfg, link) as vr:
        proc = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant",
                                 "--duration", "5", "--log", str(log_path)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            time.sleep(0.5)
            vr.proc.kill()  # the pty's master side closes with the process
            out, err = proc.communicate(timeout=5)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    assert proc.returncode == EXIT["transport"], out + err
    assert "TransportError: link closed" in err
    log = read_log(log_path)
    assert summary_value(out, "log rows / dropped") == [len(log), 0]
    assert len(log) > 0


def test_the_offline_twins_record_reads_back_with_the_configs_reference_and_settings(tmp_path, link):
    # softgrip-rig's C++ LogWriter -> softgrip.rig.record: the layout, the header's settings, and the
    # reference columns against examples/rig.toml's q_d = 0.8 + 0.4 sin(2t) evaluated here
    cfg = write_config(tmp_path, str(link))
    path = tmp_path / "offline.csv"
    run = run_rig(APPS, cfg, "--controller", "adaptive", "--duration", "0.5", "--offline", "--log", str(path))
    assert run.returncode == 0, run.stderr
    rec = softgrip.rig.record.read(path)
    assert (rec.fingers, rec.segments, rec.space, rec.groups) == (1, 2, "joint", ("rig_timing",))
    assert rec.settings["runner"] == "softgrip-rig --offline" and rec.settings["controller"] == "adaptive_sliding"
    assert rec.settings["config"] == str(cfg)
    assert rec.q.shape == (500, 1, 2) and {"s_1", "s_2", "mass_hat_1", "V_hat"} <= set(rec.signals)  # docs/rig.md
    t = rec.t[:, None]
    np.testing.assert_allclose(rec.flat("qd"), 0.8 + 0.4 * np.sin(2 * t) * np.ones(2), rtol=0, atol=1e-15)
    np.testing.assert_allclose(rec.flat("dqd"), 0.8 * np.cos(2 * t) * np.ones(2), rtol=0, atol=1e-15)
    np.testing.assert_allclose(rec.flat("ddqd"), -1.6 * np.sin(2 * t) * np.ones(2), rtol=0, atol=1e-14)
    assert not rec.fault.any()
    assert rec.units["p_cmd_1"] == "bar" and rec.units["latency_us"] == "us"
