"""softgrip-rig against softgrip-virtual-rig: real processes, a real pty, real time.

The machine these run on is a VM whose host stalls its vCPUs now and then: a SCHED_FIFO
1 kHz sleeper sees ~8 wake-ups per second more than 3 ms late, up to ~60 ms (docs/rig.md).
So the watchdog is generous (200 ms) wherever it is not what is tested; the watchdog test
uses 50 ms (the 20 ms default is timed exactly on a stepped clock,
tests/cpp/rt/test_rig_loop_scripted.cpp). A test that times a reaction against the
documented bound runs three attempts, prints each, and needs two to pass: a bug that spoils
half the runs fails it. An attempt during which the host stole more than 2 % of the CPU
(/proc/stat's steal) is not judged and is repeated (rig_harness.majority). The bound itself
is never widened for the noise; the tracking test measures the noise instead (a calibration
run with a trivial controller in the same test).
"""
from __future__ import annotations

import re
import signal
import subprocess
import time

import numpy as np
import pytest

import softgrip
from softgrip.riglog import RigLog

from rig_harness import (EXIT, VirtualRig, assert_majority, find_apps, majority, read_log, run_rig, summary_value,
                         tracking_rmse, write_config)

APPS = find_apps()
pytestmark = pytest.mark.skipif(
    APPS is None,
    reason="softgrip-rig/softgrip-virtual-rig not built (they need toml++: apt-get install "
           "libtomlplusplus-dev); set SOFTGRIP_APPS_DIR or build into <repo>/build",
)

TIMING_COLUMNS = ("latency_us", "exec_us", "frame_age_us", "overrun")


@pytest.fixture
def link(tmp_path):
    return tmp_path / "vrig"


def long_periods(log, us: float = 2000.0) -> int:
    """Periods whose wake-up or work took longer than `us` (a period is 1000 us)."""
    return int(((log["latency_us"] > us) | (log["exec_us"] > us)).sum())


def test_five_second_adaptive_run_tracks_like_the_offline_simulation(tmp_path, link):
    cfg = write_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
    offline = run_rig(APPS, cfg, "--controller", "adaptive", "--duration", "5", "--offline", "--log",
                      str(tmp_path / "offline.csv"))
    assert offline.returncode == 0, offline.stderr
    ref = read_log(tmp_path / "offline.csv")
    rmse_sim = tracking_rmse(ref)
    runs = {}

    def trial(k):
        # The machine's own noise, measured by the same harness in the same test: a run of
        # the trivial constant controller, then the adaptive run. Every row counts (none is
        # dropped as "late"); the adaptive run may have no more long periods than the
        # calibration run's count plus three Poisson standard deviations plus 5: a control
        # thread that blocks 5 ms every 250 ms adds 20 in 5 s.
        logs = {}
        for ctrl in ("constant", "adaptive"):
            with VirtualRig(APPS, cfg, link) as vr:
                run = run_rig(APPS, cfg, "--controller", ctrl, "--duration", "5", "--log", str(tmp_path / f"{ctrl}.csv"))
            if run.returncode != 0:
                return f"{ctrl} exited {run.returncode}: {run.stderr.strip()[-200:]}"
            logs[ctrl] = read_log(tmp_path / f"{ctrl}.csv")
            runs[ctrl] = (run, vr)
        calib, log = long_periods(logs["constant"]), long_periods(logs["adaptive"])
        rmse = tracking_rmse(logs["adaptive"])
        print(f"  long periods: calibration {calib}, adaptive {log}; RMSE rig {rmse} rad, offline {rmse_sim} rad")
        if log > calib + 3 * np.sqrt(calib + 1) + 5:
            return f"{log} long periods against the calibration's {calib}"
        if not (rmse <= 1.5 * rmse_sim).all():
            return f"RMSE {rmse} > 1.5 x offline {rmse_sim}"
        runs["log"] = logs["adaptive"]
        return None

    assert_majority(majority(3, trial))
    log = runs["log"]
    run, vr = runs["adaptive"]
    # one row per period of 5 s at 1 kHz, less the periods a host stall made it skip
    overruns, skipped = summary_value(run.stdout, "overruns")
    assert 4995 <= len(log) + skipped <= 5100 and len(log) >= 4000, (len(log), skipped)
    assert abs(log["t"][-1] - 5.0) < 0.01
    for col in TIMING_COLUMNS:
        assert col in log.dtype.names
    assert log["latency_us"].min() >= 0
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    (periods,) = summary_value(run.stdout, "periods run")
    assert len(log) <= periods <= len(log) + 5  # the first periods wait for the first frame
    assert "vent               sent, confirmed by the board" in run.stdout
    assert vr.event("vent_received") is not None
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
    from softgrip import Finger, _core, control, references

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


def run_fault(tmp_path, link, flags, expect_code, *, duration="3", check=None, **keys):
    """Runs softgrip-rig (constant controller) against a board injecting `flags` until the
    expected exit. With a timing `check(run, vr, log) -> None | why`, a majority of three
    attempts must pass it (this VM stalls now and then; every attempt is reported); returns
    the last passing attempt."""
    keys.setdefault("command_timeout_ms", "400")  # the board's own watchdog: not under test here
    keys.setdefault("watchdog_ms", "200")
    cfg = write_config(tmp_path, str(link), **keys)
    last = {}

    def trial(k):
        log_path = tmp_path / f"fault{k}.csv"
        with VirtualRig(APPS, cfg, link, *flags) as vr:
            run = run_rig(APPS, cfg, "--controller", "constant", "--duration", duration, "--log", str(log_path))
            time.sleep(0.05)
        if run.returncode != expect_code:
            return f"exit {run.returncode}, expected {expect_code}: {run.stderr.strip()[-300:]}"
        why = check(run, vr, read_log(log_path)) if check is not None else None
        if why is None:
            last["r"] = (run, vr, read_log(log_path))
        return why

    if check is None:
        why = trial(0)
        assert why is None, why
    else:
        assert_majority(majority(3, trial))
    return last["r"]


def vent_delay_ms(vr, since="streaming_stopped"):
    return (vr.event("vent_received") - vr.event(since)) / 1e6


def host_vent_ms(run) -> float:
    (ms,) = summary_value(run.stdout, "vent after fault")
    return ms


def test_stream_stop_vents_within_watchdog_plus_one_period(tmp_path, link):
    # docs/rig.md: the watchdog counts host time from the wake-up that read the last valid
    # frame and fires at the first wake-up more than watchdog_ms later: the fault says how
    # long it had been, in (50, 51] ms plus that wake-up's own latency (under 0.2 ms on this
    # machine when no stall hits it); the Vent is written in that same period (< 1 ms). The
    # board, which reads its link once per 1 ms tick, sees it at most 50 + 1 + 1 ms after it
    # stopped (its last frame left one tick before that).
    def check(run, vr, log):
        since = float(re.search(r"no valid sensor frame for ([\d.]+) ms", run.stderr).group(1))
        d = vent_delay_ms(vr)
        if not 50.0 < since <= 51.2:
            return f"watchdog fired {since} ms after the last frame was read"
        if host_vent_ms(run) > 1.0 or not 49.0 <= d <= 52.0:
            return f"vent {host_vent_ms(run)} ms after the fault, board saw it {d:.2f} ms after it stopped"
        return None

    run, vr, log = run_fault(tmp_path, link, ["--stop-after", "0.3"], EXIT["watchdog"], check=check, watchdog_ms="50")
    assert "vented" in run.stderr
    # the log keeps every row up to the fault
    assert abs(log["t"][-1] - (0.3 + 0.050)) < 0.01
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    assert len(log) > 250  # (periods skipped after an overrun have no row)


def sensor_fault_is_timely(event):
    # docs/rig.md: a faulty reading is vented in the period that reads it (Vent written < 1 ms
    # after detection); the host reads at its first wake-up after the board sent it (within one
    # period, plus that wake-up's own latency: under 0.2 ms on this machine when no stall hits
    # it, the same allowance as the watchdog test's), and the board sees the Vent at its next
    # tick: at most 2 ms + 0.2 ms after the board sent the frame. Without the wake-up's
    # latency the bound failed at 2.01-2.14 ms in about one run of three on an idle machine.
    def check(run, vr, log):
        d = vent_delay_ms(vr, event)
        if host_vent_ms(run) > 1.0 or not 0 <= d <= 2.2:
            return f"vent {host_vent_ms(run)} ms after detection, {d:.2f} ms after the board sent it"
        return None
    return check


def test_nan_reading_is_a_sensor_fault(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--nan-at", "0.3"], EXIT["sensor"], check=sensor_fault_is_timely("nan_injected"))
    assert "SensorFault: board flagged a reading invalid (non-finite" in run.stderr
    assert abs(log["t"][-1] - 0.3) < 0.01


def test_out_of_range_reading_is_a_sensor_fault(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--out-of-range-at", "0.3"], EXIT["sensor"],
                             check=sensor_fault_is_timely("out_of_range_injected"))
    assert "SensorFault: segment 1 flex reading" in run.stderr and "outside" in run.stderr
    # the log is intact up to the faulty frame, which the board sends at its time 0.3 s (loop
    # time can drift from board time by the periods a host stall made the loop skip)
    assert abs(log["board_time_us"][-1] * 1e-6 - 0.3) < 0.01


def test_wrong_protocol_version_refuses_to_start(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--version", "2"], EXIT["version"])
    assert "VersionMismatch: protocol version mismatch: softgrip-rig speaks v1, the board v2" in run.stderr
    assert vr.event("first_command") is None  # not a single valve command
    assert vr.event("vent_received") is not None
    assert len(log) == 0


def test_corrupt_frames_are_counted_and_rejected(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--corrupt", "0.2"], EXIT["ok"], duration="1.5")
    assert run.returncode == 0, run.stdout + run.stderr
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    corrupted = vr.stat("corrupted", at_vent=True)
    # every corrupted frame is rejected (a frame in flight at the end may be missing) and
    # each one shows as a gap in the sequence numbers
    assert corrupted - 5 <= rejected <= corrupted, (rejected, corrupted)
    assert 0.15 * (ok + rejected) < rejected < 0.25 * (ok + rejected)
    assert lost >= rejected - 5
    # one row per period run; periods a host stall made the loop skip have none, but together
    # they cover the 1.5 s
    (periods,) = summary_value(run.stdout, "periods run")
    _, skipped = summary_value(run.stdout, "overruns")
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    assert periods - 1 <= len(log) <= periods  # the period interrupted by the end may have none
    assert periods + skipped >= 1495


def test_dropped_frames_show_as_lost(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--drop", "0.1"], EXIT["ok"], duration="1.5")
    assert run.returncode == 0, run.stdout + run.stderr
    ok, lost, rejected, foreign = summary_value(run.stdout, "frames ok / lost / rejected / foreign-version")
    dropped = vr.stat("dropped", at_vent=True)
    assert dropped - 5 <= lost <= dropped
    assert rejected == 0


def test_short_pause_is_ridden_through_long_pause_trips_the_watchdog(tmp_path, link):
    # a 50 ms watchdog on a VM that stalls: each half needs a majority of three attempts
    def rode_through(run, vr, log):
        stale = summary_value(run.stdout, "stale periods")[0]
        return None if stale >= 7 else f"{stale} stale periods"

    run_fault(tmp_path, link, ["--pause-at", "0.3", "--pause-ms", "8"], EXIT["ok"], duration="1",
              check=rode_through, watchdog_ms="50")

    def tripped_at_the_pause(run, vr, log):
        return None if vr.event("pause_started") is not None else "tripped before the pause"

    run_fault(tmp_path, link, ["--pause-at", "0.3", "--pause-ms", "120"], EXIT["watchdog"], duration="1",
              check=tripped_at_the_pause, watchdog_ms="50")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_vents_flushes_the_log_and_exits_zero(tmp_path, link, sig):
    cfg = write_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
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
    assert 700 < len(log) < 1100


def test_killed_rig_is_vented_by_the_board_watchdog(tmp_path, link):
    """SIGKILL cannot be caught: the board's own command watchdog vents. docs/rig.md: the
    board vents at its first tick more than command_timeout_ms (50) after the tick that read
    the last command, i.e. in (50, 51] ms; the rig commanded every period until it died, so
    that last command was read within a few ms of the kill."""
    cfg = write_config(tmp_path, str(link), watchdog_ms="1000")

    def trial(k):
        with VirtualRig(APPS, cfg, link) as vr:
            proc = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            time.sleep(0.6)
            exited_early = proc.poll() is not None
            killed = time.monotonic_ns()
            proc.kill()
            _, err = proc.communicate()
            time.sleep(0.2)
        if exited_early:  # the board vented on its own before the kill (a host stall > 50 ms)
            return f"the rig stopped before SIGKILL ({err.strip()[-200:]})"
        vent = vr.event("command_timeout_vent")
        if vent is None or vr.event("vent_received") is not None:
            return f"no board-watchdog vent: {vr.lines[-5:]}"
        d = (vent - vr.event("last_command")) / 1e6
        last = (vr.event("last_command") - killed) / 1e6
        if not 50.0 < d <= 51.0:
            return f"board vented {d:.2f} ms after the last command it read"
        return None if -5.0 <= last <= 1.0 else f"the last command was read {last:.2f} ms after the kill"

    assert_majority(majority(3, trial))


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
    cfg = write_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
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
    assert len(log) > 200
