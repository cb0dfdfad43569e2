"""softgrip-rig with a fingertip controller on real processes: softgrip-virtual-rig plays the
board on a real pty and the tracker over a real UDP socket (its camera model's frames as the
tip datagrams of docs/protocol.md), softgrip-rig --controller cartesian-adaptive follows a
5 mm circle. Checked in each run: the documented exit code and reaction (docs/rig.md, "Tip
source"), no command and no chamber pressure above p_max, and the log complete (one row per
period run, none dropped).

The tracking error is the camera's own tip (the datagrams' x, y as the log records them)
against the reference at the tip's capture time, i.e. what the tracker saw, not what the
controller estimated. The exact watchdog times are checked on a stepped clock
(tests/cpp/rt/test_rig_loop_tip.cpp); here the host's scheduling is real.
"""
from __future__ import annotations

import socket
import time

import numpy as np
import pytest

from rig_harness import EXIT, VirtualRig, find_apps, read_log, run_rig, summary_value, write_config

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

P_MAX = 2.0            # bar, examples/rig.toml
PRESSURE_NOISE = 0.005  # bar, [virtual_rig] pressure_noise: measured p may exceed p_max by noise
CIRCLE_RADIUS = 0.005  # m, tip reference "reachable"


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def tip_run(tmp_path, vr_flags, duration, max_age_ms=200, on_stale="vent", controller="cartesian-adaptive"):
    port = free_udp_port()
    link = tmp_path / "vrig"
    # A generous sensor watchdog and tip age: nothing here is judged by how soon they fire
    # (the documented defaults are timed on a stepped clock, test_rig_loop_tip.cpp).
    cfg = write_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000",
                       source='"udp"', bind=f'"127.0.0.1:{port}"', max_age_ms=str(max_age_ms),
                       on_stale=f'"{on_stale}"', q0_rad="[0.9, 1.1]")
    log_path = tmp_path / "run.csv"
    with VirtualRig(APPS, cfg, link, "--tip-udp", f"127.0.0.1:{port}", *vr_flags) as vr:
        run = run_rig(APPS, cfg, "--controller", controller, "--duration", str(duration), "--log", str(log_path))
        time.sleep(0.05)
    return run, vr, read_log(log_path), cfg


def tip_counts(stdout):
    received, accepted, malformed, foreign_version, foreign_finger, out_of_order, from_future = \
        summary_value(stdout, "tip datagrams")
    return dict(received=received, accepted=accepted, malformed=malformed, foreign_version=foreign_version,
                foreign_finger=foreign_finger, out_of_order=out_of_order, from_future=from_future)


def camera_tracking_rmse(log, t_from=1.0):
    """RMS distance [m] of the camera's tip from x_d at its capture time, valid rows, t >= t_from."""
    t_meas = (log["board_time_us"] - log["board_time_us"][0]) * 1e-6  # the controller's clock
    valid = (log["tip_valid"] > 0) & (t_meas >= t_from)
    # each camera frame once: rows repeat a frame's x, y (bit for bit) until the next arrives
    new = np.r_[True, (np.diff(log["tip_x"]) != 0) | (np.diff(log["tip_y"]) != 0)]
    first = np.flatnonzero(valid & new)
    tip_t = log["tip_t"][first]
    xd = np.interp(tip_t, t_meas, log["xd_x"])
    yd = np.interp(tip_t, t_meas, log["xd_y"])
    e = np.hypot(log["tip_x"][first] - xd, log["tip_y"][first] - yd)
    return float(np.sqrt(np.mean(e ** 2))), len(e)


def assert_safe_and_complete(run, vr, log):
    assert log["p_cmd_1"].max() <= P_MAX and log["p_cmd_2"].max() <= P_MAX
    assert max(log["p_1"].max(), log["p_2"].max()) <= P_MAX + 6 * PRESSURE_NOISE
    assert vr.event("vent_received") is not None, vr.lines
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]


def test_cartesian_adaptive_tracks_the_camera_tip_over_udp(tmp_path):
    run, vr, log, cfg = tip_run(tmp_path, [], duration=5.0)
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    n = tip_counts(run.stdout)
    # 60 Hz for 5 s: about 300 frames, every one well-formed and in order
    assert n["accepted"] >= 250 and n["accepted"] == n["received"], n
    assert summary_value(run.stdout, "tip stale periods")[0] == 0
    rmse, frames = camera_tracking_rmse(log)
    from softgrip.rig.log import RigLog

    assert len(RigLog.read_csv(tmp_path / "run.csv")) == len(log)  # the strict reader takes it (no NaN)
    # the same run in-process (--offline: simulator, same controller, camera model on)
    off_path = tmp_path / "offline.csv"
    off = run_rig(APPS, cfg, "--controller", "cartesian-adaptive", "--offline", "--duration", "5",
                  "--log", str(off_path))
    assert off.returncode == 0, off.stderr
    rmse_off, frames_off = camera_tracking_rmse(read_log(off_path))
    assert frames_off >= 200
    print(f"camera-tip RMSE after 1 s: rig {rmse * 1e3:.3f} mm over {frames} frames, "
          f"offline twin {rmse_off * 1e3:.3f} mm")
    # Holding still at the circle's centre would score the radius (5 mm); the camera's own
    # noise alone is 0.2 mm per axis. Tracking must be within half the radius.
    assert rmse < 0.5 * CIRCLE_RADIUS, rmse
    assert_safe_and_complete(run, vr, log)


def test_camera_dropout_vents_and_malformed_datagrams_are_dropped(tmp_path):
    run, vr, log, _ = tip_run(tmp_path, ["--camera-dropout-at", "1.5", "--camera-dropout-ms", "1500",
                                         "--malformed-tip-at", "0.5", "--malformed-tip-count", "30"], duration=4.0)
    assert run.returncode == EXIT["tip_stale"], run.stdout + run.stderr
    assert "TipStale: no valid tip for" in run.stderr and "vented" in run.stderr
    n = tip_counts(run.stdout)
    # the sender cycles bad CRC, short datagram, foreign version: 10 + 10 malformed, 10 foreign
    assert n["malformed"] == 20 and n["foreign_version"] == 10, n
    assert "tip_stats sent=" in vr.lines[-1] and "malformed=30" in vr.lines[-1], vr.lines[-3:]
    # none of them reached the controller: their tip (0.5 m, 0.5 m) is far off the finger
    assert log["tip_x"][log["tip_valid"] > 0].max() < 0.3
    # the run ended on the dropout: the camera's last valid frame was captured before 1.5 s,
    # the rows after it carry the Lost frames as invalid, and the vent came at max_age
    t_meas = (log["board_time_us"] - log["board_time_us"][0]) * 1e-6
    last_valid = log["tip_t"][log["tip_valid"] > 0].max()
    assert last_valid < 1.5 + 0.02, last_valid
    assert log["tip_valid"][-1] == 0
    assert t_meas[-1] > last_valid, (t_meas[-1], last_valid)
    # never before max_age (a late host only makes the age larger; how much: a benchmark)
    age_max = summary_value(run.stdout, "tip stale periods")[1]
    assert age_max >= 200.0, run.stdout
    assert "vent               sent, confirmed by the board" in run.stdout
    assert_safe_and_complete(run, vr, log)


def test_tip_stream_that_stops_holds_the_command_with_on_stale_hold(tmp_path):
    run, vr, log, _ = tip_run(tmp_path, ["--tip-silent-at", "1.0", "--tip-silent-ms", "600"],
                              duration=2.5, max_age_ms=150, on_stale="hold")
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    stale = summary_value(run.stdout, "tip stale periods")[0]
    # silent 1.0 .. 1.6 s; stale from ~1.0 + 0.15 s until frames arrive again (~1.625 s): how
    # many periods that is depends on how many the host ran
    assert stale > 0, run.stdout
    # in the middle of the hold the valves keep one command (a row's board time is never ahead
    # of the host's: its tip was more than max_age old)
    t_meas = (log["board_time_us"] - log["board_time_us"][0]) * 1e-6
    held = (t_meas > 1.25) & (t_meas < 1.5)
    for i in (1, 2):
        assert np.ptp(log[f"p_cmd_{i}"][held]) == 0.0, f"p_cmd_{i} moved during the hold"
    # and tracking resumed after it
    assert (log["tip_valid"][t_meas > 2.0] > 0).all()
    assert_safe_and_complete(run, vr, log)


def test_cartesian_controller_without_tip_source_is_a_config_error(tmp_path):
    cfg = write_config(tmp_path, str(tmp_path / "nowhere"))
    run = run_rig(APPS, cfg, "--controller", "cartesian-fl", "--duration", "1")
    assert run.returncode == EXIT["config"], run.stderr
    assert "reads the fingertip, but the rig has no tip source" in run.stderr
    assert 'set [tip] source = "udp"' in run.stderr


def test_a_tip_stamped_in_the_future_is_refused_and_the_silence_after_it_vents(tmp_path):
    """One frame stamped 20 s ahead, then silence: the receiver refuses it (it would never grow
    old, and the tip watchdog would never fire), so the last honest tip ages and the run vents."""
    run, vr, log, _ = tip_run(tmp_path, ["--tip-future-at", "1.0", "--tip-silent-at", "1.01",
                                         "--tip-silent-ms", "5000"], duration=3.0)
    assert run.returncode == EXIT["tip_stale"], run.stdout + run.stderr
    assert tip_counts(run.stdout)["from_future"] == 1, run.stdout
    # the controller never saw it: no row's tip was captured after that row's own time
    t_meas = (log["board_time_us"] - log["board_time_us"][0]) * 1e-6
    valid = log["tip_valid"] > 0
    assert (log["tip_t"][valid] <= t_meas[valid] + 1e-9).all()
    assert log["tip_t"][valid].max() < 1.0 + 0.02
    assert_safe_and_complete(run, vr, log)
