"""A hand of three fingers on the rig: softgrip-rig --hand against softgrip-virtual-rig --hand,
real processes on a real pty, six chambers on one board served over protocol v2's channels
(examples/hand.toml; docs/rig.md, "A hand of K fingers"). Judged by the record and the
summaries' counts, against the offline twin of the same config; nothing by wall-clock time.
"""
from __future__ import annotations

import time

import numpy as np
import pytest

from rig_harness import EXIT, REPO, VirtualRig, find_apps, run_rig, write_config

from softgrip.rig.record import read

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

HAND_CONFIG = REPO / "examples" / "hand.toml"
FINGERS = 3


def write_hand_config(tmp_path, device: str, text_edit=None, **keys):
    """examples/hand.toml with `device` and any `key = value` replaced (value as TOML text)."""
    return write_config(tmp_path, device, example=HAND_CONFIG, text_edit=text_edit, **keys)


def rmse_per_segment(rec, t_from=1.0):
    keep = rec.t >= t_from
    e = rec.per_segment("q")[keep] - rec.per_segment("qd")[keep]
    return np.sqrt(np.mean(e ** 2, axis=0))  # (K, n)


@pytest.fixture(scope="module")
def hand_runs(tmp_path_factory):
    tmp_path = tmp_path_factory.mktemp("hand")
    link = tmp_path / "vrig"
    # Generous watchdogs: a busy host may stall a period; nothing here is judged by timing.
    cfg = write_hand_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000")
    rig_log, twin_log = tmp_path / "hand.csv", tmp_path / "twin.csv"
    with VirtualRig(APPS, cfg, link, "--hand", "--channels", "6") as vr:
        run = run_rig(APPS, cfg, "--hand", "--duration", "4", "--log", str(rig_log))
        time.sleep(0.05)
    twin = run_rig(APPS, cfg, "--hand", "--offline", "--duration", "4", "--log", str(twin_log))
    return run, vr, twin, rig_log, twin_log


def test_three_fingers_run_over_the_pty_and_follow_their_reference_as_their_twin_does(hand_runs):
    run, vr, twin, rig_log, twin_log = hand_runs
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    assert twin.returncode == EXIT["ok"], twin.stdout + twin.stderr
    assert "faults             none" in run.stdout and "vent               sent, confirmed by the board" in run.stdout
    rec, tw = read(rig_log), read(twin_log)
    assert (rec.fingers, rec.segments) == (FINGERS, 2) and (tw.fingers, tw.segments) == (FINGERS, 2)
    assert len(rec.t) >= 3500 and len(tw.t) == 4000
    p_cmd = rec.per_segment("p_cmd")
    assert p_cmd.min() >= 0.0 and p_cmd.max() <= 2.0
    # every one of the six chambers was driven (a segment left on another's channel would not be)
    assert (p_cmd[len(rec.t) // 2:].max(axis=0) > 0.3).all(), p_cmd.max(axis=0)
    # each finger is read on its own channels: its own sensors' noise, not finger 1's readings
    q = rec.per_segment("q")
    for k in range(1, FINGERS):
        assert np.abs(q[:, k] - q[:, 0]).max() > 0.005, f"finger {k + 1} reads finger 1's channels"
    rig_rmse, twin_rmse = rmse_per_segment(rec), rmse_per_segment(tw)
    print("RMSE per finger and segment [rad]: rig", np.round(rig_rmse, 4).tolist(), "twin", np.round(twin_rmse, 4).tolist())
    # the twin tracks (PID on the thesis finger: a few hundredths of a rad) ...
    assert (twin_rmse < 0.1).all(), twin_rmse
    # ... and the rig, the same physics behind the wire, tracks as its twin does; the bound
    # leaves room for the host's stale periods (held measurements), not for a wrong channel map
    assert (rig_rmse < 2.0 * twin_rmse + 0.02).all(), (rig_rmse, twin_rmse)


def test_a_hand_on_a_four_channel_board_is_refused_before_it_commands(tmp_path):
    link = tmp_path / "vrig"
    cfg = write_hand_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000")
    with VirtualRig(APPS, cfg, link) as vr:  # the default four channels, one finger's plant
        run = run_rig(APPS, cfg, "--hand", "--duration", "1")
        time.sleep(0.05)
    assert run.returncode == EXIT["protocol"], run.stdout + run.stderr
    assert "channel" in run.stderr and "4" in run.stderr, run.stderr


def test_a_hand_config_with_a_shared_channel_or_no_hand_is_refused_with_its_key(tmp_path):
    def share(text):  # finger 3's upper segment on finger 2's lower valve
        return text.replace('name = "finger 3 upper"\nflex_channel = 4\npressure_channel = 4\nvalve_channel = 4',
                            'name = "finger 3 upper"\nflex_channel = 4\npressure_channel = 4\nvalve_channel = 3')
    cfg = write_hand_config(tmp_path, str(tmp_path / "unused"), text_edit=share)
    run = run_rig(APPS, cfg, "--hand", "--offline", "--duration", "0.1")
    assert run.returncode == EXIT["config"], run.stdout + run.stderr
    assert "hand.segment[3].valve_channel: 3 is already hand.segment[2]'s" in run.stderr, run.stderr
    plain = REPO / "examples" / "rig.toml"
    run = run_rig(APPS, plain, "--hand", "--offline", "--duration", "0.1")
    assert run.returncode == EXIT["config"] and "has no [hand] table" in run.stderr, run.stderr
    run = run_rig(APPS, write_hand_config(tmp_path, "x", controller='"cartesian-adaptive"'), "--hand", "--offline")
    assert run.returncode == EXIT["config"] and "controller 'cartesian_adaptive' drives K = 1, not K = 3; for K = 3: pid, adaptive_sliding, constant" in run.stderr, run.stderr


#: Fingers 2 and 3 on references of their own (finger 1 keeps [reference]: 0.8 + 0.4 sin 2t).
OWN_REFERENCES = """
[[hand.reference]]           # finger 2: slower, out of phase, segment 2 lower
offset_rad = [0.6, 0.5]
amplitude_rad = 0.2
omega_rad_s = 1.0
phase_rad = [1.5, 0.0]

[[hand.reference]]           # finger 3: held (the other keys are [reference]'s)
kind = "hold"
offset_rad = [1.0, 0.3]
"""


def test_each_finger_follows_its_own_reference_when_the_hand_gives_one(tmp_path):
    cfg = write_hand_config(tmp_path, "unused", text_edit=lambda text: text + OWN_REFERENCES)
    log = tmp_path / "own.csv"
    run = run_rig(APPS, cfg, "--hand", "--offline", "--duration", "3", "--log", str(log))
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    rec = read(log)
    t = rec.t[:, None]
    want = np.stack([0.8 + 0.4 * np.sin(2.0 * t) * np.ones(2),
                     np.array([0.6, 0.5]) + 0.2 * np.sin(1.0 * t + np.array([1.5, 0.0])),
                     np.broadcast_to(np.array([1.0, 0.3]), (len(rec.t), 2))], axis=1)  # (k, K, n)
    np.testing.assert_allclose(rec.per_segment("qd"), want, atol=1e-9)
    # and the fingers follow them: each finger's own path, not finger 1's
    assert (rmse_per_segment(rec) < 0.1).all(), rmse_per_segment(rec)


def test_a_hand_reference_for_the_wrong_number_of_fingers_or_with_a_bad_key_is_refused(tmp_path):
    one = OWN_REFERENCES.split("[[hand.reference]]           # finger 3")[0]
    cfg = write_hand_config(tmp_path, "unused", text_edit=lambda text: text + one)
    run = run_rig(APPS, cfg, "--hand", "--offline", "--duration", "0.1")
    assert run.returncode == EXIT["config"], run.stdout + run.stderr
    assert "hand.reference: expected 2 [[hand.reference]] tables (fingers 2..3), got 1" in run.stderr, run.stderr
    typo = OWN_REFERENCES.replace("omega_rad_s = 1.0", "omega = 1.0")
    cfg = write_hand_config(tmp_path, "unused", text_edit=lambda text: text + typo)
    run = run_rig(APPS, cfg, "--hand", "--offline", "--duration", "0.1")
    assert run.returncode == EXIT["config"], run.stdout + run.stderr
    assert "hand.reference[1].omega: unknown key" in run.stderr, run.stderr
