"""The compliance `softgrip identify-compliance` fits reaches softgrip-rig's Cartesian
controller over the wire: softgrip-virtual-rig plays the board on a real pty and the camera
over UDP (60 Hz, 25 ms), its finger compliant (2 and 3 rad/(N m)) and pushed by 0.2 N along +x
from 3 s on; softgrip-rig --controller cartesian-adaptive follows a 12 x 10 mm ellipse with
[controller.cartesian_adaptive] compliance = the fit's JSON file.

Judged from the rig's log only (its board clock, the camera's frames, the controller's
signals), never from wall-clock time: the observed tip force steps by the load, the length
estimates do not move when it comes on, and the camera's tip follows the path. The numbers beside the ideal plant: bench/cartesian_rig_numbers.py.
"""
from __future__ import annotations

import json
import socket
import time

import numpy as np
import pytest

from rig_harness import (EXIT, VirtualRig, find_apps, read_log, read_truth_log, run_rig, summary_value,
                         true_tip_rmse, write_config)

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

LOAD = (0.2, 0.0)   # [N], chapter 6's
LOAD_ON = 3.0       # [s]
DURATION = 8.0      # [s]


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def compliant_rig_config(tmp_path, link, port, compliance_json):
    from softgrip.experiments import chapter6_load as cn
    from softgrip.experiments import chapter6
    from softgrip.finger.model import Finger

    finger = Finger.thesis()
    ref, amp, centre = cn.ellipse_path(finger)  # held at rest with and without the load
    q0 = chapter6.start_angles(finger, ref)
    cfg = write_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000",
                       source='"udp"', bind=f'"127.0.0.1:{port}"', max_age_ms="200",
                       q0_rad=f"[{q0[0]:.9f}, {q0[1]:.9f}]",
                       reference=f'"ellipse:{centre[0]:.9f},{centre[1]:.9f},{amp[0]},{amp[1]},1.0"')
    text = cfg.read_text()
    text = text.replace("\n[virtual_rig.camera]", "base_compliance = 2.0\njunction_compliance = 3.0\n"
                        "\n[virtual_rig.camera]", 1)
    text = text.replace("\n[reference]", "\n[controller.cartesian_adaptive]\n"
                        f'compliance = "{compliance_json.name}"\n'
                        f"angle_lag_ms = {chapter6.FLEX_DELAY * 1e3:.6f}\n\n[reference]", 1)
    text += f"\n[virtual_rig.force]\nenabled = true\nstart = {LOAD_ON}\nforce = [{LOAD[0]}, {LOAD[1]}]\n"
    cfg.write_text(text)
    return cfg, finger


def test_identified_compliance_lets_the_rig_see_the_load_over_the_wire(tmp_path):
    from softgrip.experiments import chapter6_load as cn
    from softgrip.experiments import chapter6
    from softgrip.finger.model import Finger

    # the fit from the virtual rig's load-cell holds, written as identify-compliance writes it
    fit, *_ = chapter6.compliance_study(Finger.thesis())
    fit_path = tmp_path / "compliance.json"
    fit_path.write_text(json.dumps(fit.to_dict(), indent=2))
    port = free_udp_port()
    link = tmp_path / "vrig"
    cfg, finger = compliant_rig_config(tmp_path, link, port, fit_path)
    log_path, truth_path = tmp_path / "run.csv", tmp_path / "truth.csv"
    with VirtualRig(APPS, cfg, link, "--tip-udp", f"127.0.0.1:{port}", "--truth-log", str(truth_path)) as vr:
        run = run_rig(APPS, cfg, "--controller", "cartesian-adaptive", "--duration", str(DURATION),
                      "--log", str(log_path), timeout=60.0)
        time.sleep(0.05)
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    truth = read_truth_log(truth_path)
    assert f"truth_log rows={len(truth['t'])} path={truth_path}" in vr.lines, vr.lines[-5:]
    assert vr.event("vent_received") is not None, vr.lines
    log = read_log(log_path)
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    t = (log["board_time_us"] - log["board_time_us"][0]) * 1e-6  # the controller's clock
    assert t[-1] > DURATION - 0.5, t[-1]

    # the observer sees the load come on: its force estimate steps by the load (from the half
    # second before it to 1 s after it on). Not judged: its level, which carries the
    # lengths' error of this short run (about -0.05 N before the load, 0.16 N under it).
    f = np.c_[log["ctrl_fx_obs"], log["ctrl_fy_obs"]]
    before_f = f[(t >= LOAD_ON - 0.5) & (t < LOAD_ON)].mean(axis=0)
    f_obs = f[t >= LOAD_ON + 1.0].mean(axis=0) - before_f
    assert abs(f_obs[0] - LOAD[0]) < 0.05 and abs(f_obs[1] - LOAD[1]) < 0.05, (before_f, f_obs)
    # ... and the lengths do not absorb it: from just before the load to any time under it they
    # move by less than 0.5 % (given c = 0 they go 67/77 mm -> 55/88 mm: docs/control.md). Their
    # distance from the truth is not judged on 8 s: the observer starts from a 30 % prior and
    # the flex noise, lag and camera noise leave them 1-2 % off here before the load comes on.
    L = np.c_[log["ctrl_length_hat_1"], log["ctrl_length_hat_2"]]
    before = L[(t >= LOAD_ON - 0.5) & (t < LOAD_ON)].mean(axis=0)
    moved = np.max(np.abs(L[t >= LOAD_ON] / before - 1))
    assert moved < 0.005, (before, L[t >= LOAD_ON].min(axis=0), L[t >= LOAD_ON].max(axis=0))
    assert np.max(np.abs(before / np.asarray(finger.lengths) - 1)) < 0.05, before

    # Each camera frame reaches the controller as one sample: one capture time per camera seq
    # (mapped again every period, the time moved with the host's wake jitter and the observer
    # took each frame ~13 times: false load jumps and a bias, docs/control.md). Then the
    # observer takes the load coming on as a jump and no other: 0 in 20 s without a load
    # (bench/cartesian_rig_numbers.py), 14-26 before the fix.
    valid = log["tip_valid"] > 0
    assert len(set(zip(log["tip_seq"][valid], log["tip_t"][valid]))) == len(set(log["tip_seq"][valid]))
    assert 1 <= int(log["ctrl_load_jumps"].max()) <= 3, int(log["ctrl_load_jumps"].max())

    # the camera's own tip against the path at its capture time (each frame once), t >= 2 s
    new = np.r_[True, (np.diff(log["tip_x"]) != 0) | (np.diff(log["tip_y"]) != 0)]
    first = np.flatnonzero((log["tip_valid"] > 0) & new & (t >= 2.0))
    assert len(first) >= 0.8 * 60 * (t[-1] - 2.0), len(first)
    tt = log["tip_t"][first]
    e = np.hypot(log["tip_x"][first] - np.interp(tt, t, log["xd_x"]),
                 log["tip_y"][first] - np.interp(tt, t, log["xd_y"]))
    rmse = float(np.sqrt(np.mean(e ** 2)))
    print(f"camera-tip RMSE t >= 2 s: {rmse * 1e3:.2f} mm over {len(e)} frames; observed force step {f_obs} N; "
          f"lengths moved {moved * 100:.2f} % under the load")
    # Standing at the ellipse's centre would score ~5.5 mm; the bench measures ~1 mm under this
    # load on 20 s (docs/control.md); 2 mm leaves a busy host's late periods their margin.
    assert rmse < 2e-3, rmse

    # The plant's true tip (softgrip-virtual-rig --truth-log), joined to the log on the board
    # clock. Its first sample is within 1 mm of the tip of the start angles (the finger's own
    # kinematics; no load yet, so no deflection; 1 mm: the unpressurised finger falls back for
    # the board's first periods before the rig's commands reach it), so it is in the finger base
    # frame and in metres; then the same bound on the truth as on the camera, which carries
    # 0.2 mm of noise the truth has not.
    assert np.all(np.diff(truth["board_time_us"]) == 1000) and np.all(np.diff(truth["t"]) > 0)
    q0 = chapter6.start_angles(finger, cn.ellipse_path(finger)[0])
    assert np.linalg.norm(truth["tip"][0] - np.asarray(finger.tip(q0))) < 1e-3, (truth["tip"][0], finger.tip(q0))
    true_rmse, rows = true_tip_rmse(log, truth, 2.0)
    assert rows == int(np.sum(t >= 2.0))
    print(f"true-tip RMSE t >= 2 s: {true_rmse * 1e3:.2f} mm over {rows} rows")
    assert true_rmse < 2e-3, true_rmse


def test_the_truth_log_is_one_fingers_and_says_so(tmp_path):
    import subprocess

    from rig_harness import REPO

    out = tmp_path / "truth.csv"
    r = subprocess.run([str(APPS / "softgrip-virtual-rig"), "--config", str(REPO / "examples" / "gripper.toml"),
                        "--gripper", "--truth-log", str(out)], capture_output=True, text=True, timeout=30)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "--truth-log: one finger only" in r.stderr and not out.exists(), r.stderr
