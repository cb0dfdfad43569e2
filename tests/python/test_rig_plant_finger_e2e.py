"""[virtual_rig] finger = a parameter file makes that finger the plant: behind the board on a
real pty (softgrip-virtual-rig) and in softgrip-rig's offline twin alike. Judged against the
finger's own kinematics (softgrip.Finger, not the apps' code), which the thesis
finger's miss by far more than the sensors' noise."""
from __future__ import annotations

import json
import time

import numpy as np
import pytest

from rig_harness import EXIT, VirtualRig, find_apps, read_log, read_truth_log, run_rig, write_config
from softgrip.finger.model import Finger

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

OTHER = dict(lengths=[0.055, 0.080], masses=[0.012, 0.027], stiffness=[0.08, 0.06], damping=[0.003, 0.004],
             alpha=[0.06, 0.08], gravity=[0.0, 9.81])


def plant_config(tmp_path, link, plant_file: str | None):
    cfg = write_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000")
    if plant_file:
        cfg.write_text(cfg.read_text().replace("\n[virtual_rig.camera]", f'finger = "{plant_file}"\n'
                                               "\n[virtual_rig.camera]", 1))
    return cfg


def settled_angles(log, t_from=1.0):
    t = (log["board_time_us"] - log["board_time_us"][0]) * 1e-6
    keep = t >= t_from
    return np.c_[log["q_1"], log["q_2"]][keep], keep


def test_the_plant_is_the_files_finger_over_the_pty_and_in_the_twin(tmp_path):
    (tmp_path / "plant.json").write_text(json.dumps(OTHER))
    other, thesis = Finger(**OTHER), Finger.thesis()
    link, log_path, truth_path = tmp_path / "vrig", tmp_path / "run.csv", tmp_path / "truth.csv"
    cfg = plant_config(tmp_path, link, "plant.json")  # relative to the rig file
    with VirtualRig(APPS, cfg, link, "--truth-log", str(truth_path)):
        run = run_rig(APPS, cfg, "--controller", "constant", "--duration", "2", "--log", str(log_path))
        time.sleep(0.05)
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    log, truth = read_log(log_path), read_truth_log(truth_path)

    # the plant's true tip at each board sample against the tips of the angles the board read
    # (3 mrad flex noise: ~0.3 mm of tip), through each finger's kinematics
    q, keep = settled_angles(log)
    bt = np.rint(np.asarray(log["board_time_us"], float)).astype(np.int64)[keep]
    k = np.searchsorted(truth["board_time_us"], bt)
    assert np.all(truth["board_time_us"][k] == bt)
    tip = truth["tip"][k]
    off = lambda f: float(np.sqrt(np.mean(np.sum((np.array([f.tip(qi) for qi in q]) - tip) ** 2, axis=1))))  # noqa: E731
    assert off(other) < 1e-3 < 5e-3 < off(thesis), (off(other), off(thesis))

    # the twin holds the same constant pressure on the same finger: it settles where the
    # pty's plant did, not where the thesis finger does (alpha / K 0.75 and 1.33 rad/bar
    # against the thesis's 1.12 and 0.89)
    twin_log = tmp_path / "twin.csv"
    r = run_rig(APPS, cfg, "--controller", "constant", "--duration", "2", "--log", str(twin_log), "--offline")
    assert r.returncode == EXIT["ok"], r.stdout + r.stderr
    q_twin = settled_angles(read_log(twin_log))[0].mean(axis=0)
    (tmp_path / "thesis").mkdir()
    r = run_rig(APPS, plant_config(tmp_path / "thesis", link, None), "--controller", "constant", "--duration", "2",
                "--log", str(tmp_path / "thesis_twin.csv"), "--offline")
    assert r.returncode == EXIT["ok"], r.stdout + r.stderr
    q_thesis_twin = settled_angles(read_log(tmp_path / "thesis_twin.csv"))[0].mean(axis=0)
    assert np.max(np.abs(q_twin - q.mean(axis=0))) < 5e-3, (q_twin, q.mean(axis=0))
    assert np.max(np.abs(q_twin - q_thesis_twin)) > 0.05, (q_twin, q_thesis_twin)
