"""`softgrip-rig --params identified.json`: the rig workflow log -> identify -> control, with
softgrip-rig as a real process (its offline twin, so no pty and no real-time timing)."""

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import softgrip.rig.record
from softgrip import apps, cli

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "examples" / "rig.toml"


def rig_exe() -> Path:
    exe = apps.BIN / "softgrip-rig"
    if not exe.is_file():  # every wheel ships it: a missing one is a broken install
        pytest.fail(f"softgrip-rig not installed in {apps.BIN}: reinstall softgrip (pip install .)", pytrace=False)
    return exe


def run_rig(*args, timeout=60):
    return subprocess.run([str(rig_exe()), "--config", str(CONFIG), "--offline", *args],
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def identified(tmp_path_factory):
    d = tmp_path_factory.mktemp("params")
    assert cli.main(["rig-sim", "--protocol", "ramp", "--seed", "3", "--out", str(d / "ramp.csv")]) == 0
    assert cli.main(["identify", str(d / "ramp.csv"), "--out", str(d / "identified.json")]) == 0
    return d / "identified.json"


def test_log_identify_control_starts_the_controller_at_the_identified_model(identified, tmp_path):
    params = json.loads(identified.read_text())
    log = tmp_path / "run.csv"
    r = run_rig("--params", str(identified), "--controller", "adaptive", "--duration", "2",
                "--log", str(log))
    assert r.returncode == 0, r.stderr
    rows = softgrip.rig.record.read(log).columns
    # the first row's estimate is theta_hat(0) after one adaptation step (dt = 1 ms): the
    # file's values to within what one step can move them, not the thesis finger's
    for i in (1, 2):
        K = params["stiffness"][i - 1]
        assert rows[f"ctrl_stiffness_hat_{i}"][0] == pytest.approx(K, rel=1e-3)
        assert rows[f"ctrl_damping_hat_{i}"][0] == pytest.approx(params["damping"][i - 1], rel=1e-2)
        assert rows[f"ctrl_mass_hat_{i}"][0] == pytest.approx(params["masses"][i - 1], rel=1e-3)
    # and it tracks: the identified model is the virtual rig's own finger (thesis), so the
    # run is as good as the exact-model twin's (RMSE over t >= 1 s, both segments < 0.03 rad)
    keep = rows["t"] >= 1.0
    for i in (1, 2):
        e = rows[f"q_{i}"][keep] - rows[f"qd_{i}"][keep]
        assert math.sqrt(np.mean(e ** 2)) < 0.03


def test_params_with_a_different_model_changes_the_controller(identified, tmp_path):
    params = json.loads(identified.read_text())
    params["stiffness"] = [0.05, 0.09]
    other = tmp_path / "other.json"
    other.write_text(json.dumps(params))
    log = tmp_path / "run.csv"
    r = run_rig("--params", str(other), "--duration", "0.01", "--log", str(log))
    assert r.returncode == 0, r.stderr
    rows = softgrip.rig.record.read(log).columns
    assert rows["ctrl_stiffness_hat_1"][0] == pytest.approx(0.05, rel=1e-3)
    assert rows["ctrl_stiffness_hat_2"][0] == pytest.approx(0.09, rel=1e-3)


@pytest.mark.parametrize("edit, message", [
    (lambda p: p.pop("damping"), "damping: missing (required)"),
    (lambda p: p.update(alpha="high"), "alpha: expected an array of 2 numbers, got a string"),
    (lambda p: p.update(masses=[0.02, -0.01]), "mass"),
    (lambda p: p.update(colour=[1, 2]), "colour: unknown key"),
])
def test_bad_params_file_exits_2_naming_file_and_key(identified, tmp_path, edit, message):
    params = json.loads(identified.read_text())
    edit(params)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(params, indent=2))
    r = run_rig("--params", str(bad), "--duration", "0.01")
    assert r.returncode == 2
    assert str(bad) in r.stderr and message in r.stderr, r.stderr


def test_unreadable_or_broken_params_file_exits_2(tmp_path):
    r = run_rig("--params", str(tmp_path / "missing.json"), "--duration", "0.01")
    assert r.returncode == 2 and "missing.json: cannot read" in r.stderr, r.stderr
    broken = tmp_path / "broken.json"
    broken.write_text('{"lengths": [0.067, 0.077],\n "masses": [0.02 0.025]}')
    r = run_rig("--params", str(broken), "--duration", "0.01")
    assert r.returncode == 2 and f"{broken}:2:" in r.stderr and "not valid JSON" in r.stderr, r.stderr
