"""softgrip-rig against softgrip-virtual-rig: real processes, a real pty, real time.

The machine these run on is a VM whose host stalls its vCPUs now and then: a SCHED_FIFO
1 kHz sleeper sees ~8 wake-ups per second more than 3 ms late, up to ~60 ms (docs/rig.md).
So the watchdog is generous (200 ms) wherever it is not what is tested; the watchdog test
uses 50 ms (the 20 ms default is tested in-process, tests/cpp/io/test_rig_loop.cpp); and an
attempt spoilt by a stall (the watchdog fired before the injected fault, or the vent
arrived late) is repeated, at most 5 times, saying so.
"""
from __future__ import annotations

import signal
import subprocess
import time

import numpy as np
import pytest

import softgrip
from softgrip.riglog import RigLog

from rig_harness import (EXIT, VirtualRig, find_apps, read_log, run_rig, stall_mask, summary_value,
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


def test_five_second_adaptive_run_tracks_like_the_offline_simulation(tmp_path, link):
    cfg = write_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
    offline = run_rig(APPS, cfg, "--controller", "adaptive", "--duration", "5", "--offline", "--log",
                      str(tmp_path / "offline.csv"))
    assert offline.returncode == 0, offline.stderr
    ref = read_log(tmp_path / "offline.csv")
    for attempt in range(3):
        with VirtualRig(APPS, cfg, link) as vr:
            run = run_rig(APPS, cfg, "--controller", "adaptive", "--duration", "5", "--log",
                          str(tmp_path / "run.csv"))
        if run.returncode == EXIT["watchdog"]:
            print(f"attempt {attempt}: a host stall of more than 1 s, again")
            continue
        assert run.returncode == 0, run.stdout + run.stderr
        log = read_log(tmp_path / "run.csv")
        # The stack is judged on the periods the host let it run: 100 ms after each host
        # stall (> 3 ms) are left out; at least 30 % of t >= 1 s must remain.
        calm = stall_mask(log)
        kept = calm[log["t"] >= 1.0].mean()
        if kept >= 0.3:
            break
        print(f"attempt {attempt}: the host stalled the run too often ({kept:.0%} calm), again")
    else:
        pytest.fail("three attempts spoilt by host stalls")
    # one row per period of 5 s at 1 kHz, less the periods a host stall made it skip
    overruns, skipped = summary_value(run.stdout, "overruns")
    assert 4995 <= len(log) + skipped <= 5100 and len(log) >= 4000, (len(log), skipped)
    assert abs(log["t"][-1] - 5.0) < 0.01
    for col in TIMING_COLUMNS:
        assert col in log.dtype.names
    assert log["latency_us"].min() >= 0
    rmse_rig, rmse_all, rmse_sim = tracking_rmse(log, mask=calm), tracking_rmse(log), tracking_rmse(ref)
    print(f"tracking RMSE rig {rmse_rig} rad ({kept:.0%} of t >= 1 s; all rows {rmse_all}), "
          f"offline {rmse_sim} rad")
    assert (rmse_rig <= 1.5 * rmse_sim).all(), (rmse_rig, rmse_sim)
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
    for path in (tmp_path / "run.csv", tmp_path / "offline.csv"):
        rl = RigLog.read_csv(path, require=["t", "p", "q"])
        for nm in names:
            col = rl.columns[f"ctrl_{nm}"]
            assert col.shape == (len(rl),) and np.isfinite(col).all(), (path, nm)
        assert np.ptp(rl.columns["ctrl_s_1"]) > 0  # the sliding variable moves


def test_offline_twin_with_the_force_estimate_tracks_like_the_closed_loop_simulator(tmp_path, link):
    # The same controller (Table 4.1, force estimate on, exact estimate), reference, virtual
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


def run_fault(tmp_path, link, flags, expect_code, *, duration="3", attempts=5, stop_event="streaming_stopped",
              timely=None, **keys):
    """Runs until the expected fault; an attempt spoilt by a host stall is repeated."""
    keys.setdefault("command_timeout_ms", "400")  # the board's own watchdog: not under test here
    keys.setdefault("watchdog_ms", "200")
    cfg = write_config(tmp_path, str(link), **keys)
    for attempt in range(attempts):
        log_path = tmp_path / f"fault{attempt}.csv"
        with VirtualRig(APPS, cfg, link, *flags) as vr:
            run = run_rig(APPS, cfg, "--controller", "constant", "--duration", duration, "--log", str(log_path))
            time.sleep(0.05)
        if run.returncode == EXIT["watchdog"] and expect_code != EXIT["watchdog"]:
            print(f"attempt {attempt}: watchdog before the injected fault (host stall), again")
            continue
        stopped = vr.event(stop_event)
        if expect_code == EXIT["watchdog"] and stopped is None:
            print(f"attempt {attempt}: watchdog before the stream stopped (host stall), again")
            continue
        late = timely(vr) if timely is not None and run.returncode == expect_code else None
        if late is not None and attempt + 1 < attempts:
            print(f"attempt {attempt}: {late} (host stall?), again")
            continue
        return run, vr, read_log(log_path)
    pytest.fail(f"{attempts} host stalls in a row")


def vent_delay_ms(vr, since="streaming_stopped"):
    return (vr.event("vent_received") - vr.event(since)) / 1e6


def test_stream_stop_vents_within_watchdog_plus_one_period(tmp_path, link):
    def timely(vr):
        d = vent_delay_ms(vr)
        return None if 49.0 <= d <= 52.0 else f"vent {d:.1f} ms after the stream stopped"

    run, vr, log = run_fault(tmp_path, link, ["--stop-after", "0.3"], EXIT["watchdog"], timely=timely,
                             watchdog_ms="50")
    assert run.returncode == EXIT["watchdog"], run.stdout + run.stderr
    assert "WatchdogTimeout: no valid sensor frame for" in run.stderr
    assert "vented" in run.stderr
    dt_ms = vent_delay_ms(vr)
    # the last frame left one board period before "stopped"; watchdog 50 ms + one 1 ms period
    assert 49.0 <= dt_ms <= 50.0 + 1.0 + 1.0, dt_ms
    # the log keeps every row up to the fault
    assert abs(log["t"][-1] - (0.3 + 0.050)) < 0.01
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    assert len(log) > 250  # (periods skipped after an overrun have no row)


def test_nan_reading_is_a_sensor_fault(tmp_path, link):
    def timely(vr):
        d = vent_delay_ms(vr, "nan_injected")
        return None if d <= 3.0 else f"vent {d:.1f} ms after the NaN"

    run, vr, log = run_fault(tmp_path, link, ["--nan-at", "0.3"], EXIT["sensor"], timely=timely)
    assert run.returncode == EXIT["sensor"], run.stdout + run.stderr
    assert "SensorFault: board flagged a reading invalid (non-finite" in run.stderr
    # the frame leaves with the NaN flag; the rig sees it within one period and vents
    assert 0 <= vent_delay_ms(vr, "nan_injected") <= 1.0 + 1.0 + 1.0
    assert abs(log["t"][-1] - 0.3) < 0.01


def test_out_of_range_reading_is_a_sensor_fault(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--out-of-range-at", "0.3"], EXIT["sensor"])
    assert run.returncode == EXIT["sensor"], run.stdout + run.stderr
    assert "SensorFault: segment 1 flex reading" in run.stderr and "outside" in run.stderr
    assert vr.event("vent_received") is not None
    # the log is intact up to the faulty frame, which the board sends at its time 0.3 s (loop
    # time can drift from board time by the periods a host stall made the loop skip)
    assert abs(log["board_time_us"][-1] * 1e-6 - 0.3) < 0.01


def test_wrong_protocol_version_refuses_to_start(tmp_path, link):
    run, vr, log = run_fault(tmp_path, link, ["--version", "2"], EXIT["version"])
    assert run.returncode == EXIT["version"], run.stdout + run.stderr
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
    run, vr, log = run_fault(tmp_path, link, ["--pause-at", "0.3", "--pause-ms", "8"], EXIT["ok"], duration="1",
                             watchdog_ms="50")
    assert run.returncode == 0, run.stdout + run.stderr
    assert summary_value(run.stdout, "stale periods")[0] >= 7
    run, vr, log = run_fault(tmp_path, link, ["--pause-at", "0.3", "--pause-ms", "120"], EXIT["watchdog"],
                             duration="1", stop_event="pause_started", watchdog_ms="50")
    assert run.returncode == EXIT["watchdog"], run.stdout + run.stderr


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
    """SIGKILL cannot be caught: the board's own command watchdog vents (50 ms)."""
    cfg = write_config(tmp_path, str(link), watchdog_ms="1000")
    for attempt in range(3):
        with VirtualRig(APPS, cfg, link) as vr:
            proc = subprocess.Popen([str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "constant"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            time.sleep(0.6)
            exited_early = proc.poll() is not None
            proc.kill()
            killed = time.monotonic_ns()
            _, err = proc.communicate()
            time.sleep(0.2)
        if not exited_early:
            break
        # A host stall longer than the board's 50 ms command timeout made the board vent on
        # its own and the rig stop with a fault before the kill: not the case under test.
        print(f"attempt {attempt}: the rig stopped before SIGKILL ({err.strip()[-200:]}), again")
    else:
        pytest.fail("three attempts spoilt by host stalls")
    vent = vr.event("command_timeout_vent")
    assert vent is not None, vr.lines
    assert vr.event("vent_received") is None
    assert (vent - killed) / 1e6 < 50 + 100  # 50 ms timeout; generous: a stall may intervene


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
