"""A hand of three fingers on the rig: softgrip-rig --hand against softgrip-virtual-rig --hand,
real processes on a real pty, six chambers on one board served over protocol v3's channels
(examples/hand.toml; docs/rig.md, "A hand of K fingers"). Judged by the record and the
summaries' counts, against the offline twin of the same config; nothing by wall-clock time.
"""
from __future__ import annotations

import json
import time

import numpy as np
import pytest

from rig_harness import EXIT, REPO, VirtualRig, find_apps, run_rig, write_config

from softgrip.finger.model import Finger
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


#: Finger 2's own finger: other lengths, masses, stiffness, damping and gains than the thesis's
#: (tests/python/test_rig_plant_finger_e2e.py's; alpha / K = 0.75, 1.33 rad/bar against 1.12, 0.89).
OTHER = dict(lengths=[0.055, 0.080], masses=[0.012, 0.027], stiffness=[0.08, 0.06], damping=[0.003, 0.004],
             alpha=[0.06, 0.08], gravity=[0.0, 9.81])
OWN_FINGER = """
[[hand.finger]]              # finger 2
{keys}

[[hand.finger]]              # finger 3: finger 1's models
"""


def settled_mean(rec, t_from=1.0):
    return rec.per_segment("q")[rec.t >= t_from].mean(axis=0)  # (K, n)


def test_a_finger_with_a_plant_of_its_own_settles_where_that_finger_alone_does(tmp_path):
    """Under constant pressure the hand's twin against two one-finger twins of the same file
    (softgrip-rig without --hand drives finger 1 alone): finger 2 on its own plant, fingers 1
    and 3 on the thesis finger, which settles 0.1 rad and more away."""
    (tmp_path / "other.json").write_text(json.dumps(OTHER))
    cfg = write_hand_config(tmp_path, "unused", text_edit=lambda text: text + OWN_FINGER.format(keys='plant = "other.json"'))
    hand = run_rig(APPS, cfg, "--hand", "--offline", "--controller", "constant", "--duration", "2",
                   "--log", str(tmp_path / "hand.csv"))
    assert hand.returncode == EXIT["ok"], hand.stdout + hand.stderr
    alone = {}
    for name, edit in {"thesis": None, "other": lambda text: text.replace("\n[virtual_rig.camera]",
                                                                           '\nfinger = "other.json"\n\n[virtual_rig.camera]', 1)}.items():
        (tmp_path / name).mkdir()
        (tmp_path / name / "other.json").write_text(json.dumps(OTHER))
        one = write_hand_config(tmp_path / name, "unused", text_edit=edit)
        r = run_rig(APPS, one, "--offline", "--controller", "constant", "--duration", "2", "--log", str(tmp_path / f"{name}.csv"))
        assert r.returncode == EXIT["ok"], r.stdout + r.stderr
        alone[name] = settled_mean(read(tmp_path / f"{name}.csv"))[0]
    rec = read(tmp_path / "hand.csv")
    # the record says which finger ran on which plant
    assert rec.settings["hand.finger2.plant"] == str(tmp_path / "other.json"), rec.settings
    assert not any(k.startswith("hand.finger3") for k in rec.settings), rec.settings
    q = settled_mean(rec)
    assert np.abs(alone["other"] - alone["thesis"]).max() > 0.1, alone
    np.testing.assert_allclose(q[1], alone["other"], atol=5e-3)  # (3 mrad flex noise, other seeds)
    np.testing.assert_allclose(q[0], alone["thesis"], atol=5e-3)
    np.testing.assert_allclose(q[2], alone["thesis"], atol=5e-3)


def test_a_finger_with_a_controller_model_of_its_own_starts_from_it(tmp_path):
    """The adaptive controller's parameter estimate (masses, K, D; its record signals) starts
    at finger 2's file and at the thesis finger x estimate_scale (1) for fingers 1 and 3."""
    (tmp_path / "other.json").write_text(json.dumps(OTHER))
    cfg = write_hand_config(tmp_path, "unused", text_edit=lambda text: text + OWN_FINGER.format(keys='params = "other.json"'))
    run = run_rig(APPS, cfg, "--hand", "--offline", "--controller", "adaptive", "--duration", "0.01",
                  "--log", str(tmp_path / "hand.csv"))
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    rec = read(tmp_path / "hand.csv")
    assert rec.settings["hand.finger2.params"] == str(tmp_path / "other.json"), rec.settings
    thesis = Finger.thesis()
    for finger, model in ((1, thesis.to_dict()), (2, OTHER), (3, thesis.to_dict())):
        for name in ("mass", "stiffness", "damping"):
            got = [rec.signals[f"f{finger}_{name}_hat_{j}"][0] for j in (1, 2)]
            np.testing.assert_allclose(got, model["masses" if name == "mass" else name], rtol=1e-3,
                                       err_msg=f"finger {finger} {name}")


def test_a_hand_finger_table_of_the_wrong_count_a_bad_key_or_a_missing_file_is_refused(tmp_path):
    one = OWN_FINGER.split("[[hand.finger]]              # finger 3")[0]
    for text, message in ((one.format(keys=""), "hand.finger: expected 2 [[hand.finger]] tables (fingers 2..3), got 1"),
                          (OWN_FINGER.format(keys='model = "x.json"'), "hand.finger[1].model: unknown key"),
                          (OWN_FINGER.format(keys='plant = "absent.json"'), "hand.finger[1].plant: ")):
        cfg = write_hand_config(tmp_path, "unused", text_edit=lambda t, extra=text: t + extra)
        run = run_rig(APPS, cfg, "--hand", "--offline", "--duration", "0.1")
        assert run.returncode == EXIT["config"], run.stdout + run.stderr
        assert message in run.stderr, run.stderr
    assert "absent.json" in run.stderr, run.stderr


def test_a_finger_with_a_sensor_chain_of_its_own_reads_its_own_noise(tmp_path):
    """[hand.finger.virtual_rig] flex_noise = 0.009 on finger 2 ([virtual_rig]'s 0.003), under
    constant pressure: finger 2 reads, to the bit, what it reads in a hand whose every finger is
    told 0.009, and fingers 1 and 3 what they read in a hand told 0.003 (finger i + 1 keeps the
    seed + i either way); the two hands' readings scatter 2.5 x apart."""
    def angles(name, flex_noise, extra=""):
        (tmp_path / name).mkdir()
        cfg = write_hand_config(tmp_path / name, "unused", flex_noise=flex_noise, text_edit=lambda text: text + extra)
        run = run_rig(APPS, cfg, "--hand", "--offline", "--controller", "constant", "--duration", "3",
                      "--log", str(tmp_path / name / "hand.csv"))
        assert run.returncode == EXIT["ok"], run.stdout + run.stderr
        rec = read(tmp_path / name / "hand.csv")
        return rec.per_segment("q")[rec.t >= 1.0]  # (k, K, n)

    own = angles("own", "0.003", OWN_FINGER.format(keys="[hand.finger.virtual_rig]\nflex_noise = 0.009"))
    quiet, noisy = angles("quiet", "0.003"), angles("noisy", "0.009")
    assert np.all(noisy.std(axis=0) > 2.0 * quiet.std(axis=0)), (noisy.std(axis=0), quiet.std(axis=0))
    np.testing.assert_array_equal(own[:, 1], noisy[:, 1])
    np.testing.assert_array_equal(own[:, [0, 2]], quiet[:, [0, 2]])
    bad = OWN_FINGER.format(keys="[hand.finger.virtual_rig]\nsample_rate = 500")
    run = run_rig(APPS, write_hand_config(tmp_path, "unused", text_edit=lambda text: text + bad), "--hand", "--offline",
                  "--duration", "0.1")
    assert run.returncode == EXIT["config"] and "hand.finger[1].virtual_rig.sample_rate" in run.stderr, run.stderr
