"""`softgrip calibrate` (docs/calibration.md): the virtual rig's sensor errors against an
independent model of them, a calibration of a virtual rig whose constants the calibrator was
not told (z = (estimate - truth) / standard error), the rig.toml it writes read back by
softgrip-rig's own config reader, and the drift report between two sessions."""

import json
import subprocess

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import softgrip
import softgrip.rig.record
from softgrip import _core, apps, cli
from softgrip.finger.calibration import (Calibration, FlexFit, PressureFit, approach_directions, calibrate, find_holds,
                                  read_jig_csv)
from softgrip.finger.excitation import calibration_staircase, run_on_rig
from softgrip.rig.toml_calibration import new_constants, read_segments, updated_config

from rig_harness import REPO

CONFIG = REPO / "examples" / "rig.toml"
FINGER = softgrip.Finger.thesis()
#: (name in the rig's settings, name in the fit) of each flex constant
FLEX_KEYS = (("flex_offset", "offset"), ("flex_scale", "scale"), ("flex_hysteresis", "hysteresis"),
             ("flex_drift", "drift"))


def hidden_constants(seed: int) -> dict:
    """Sensor errors the calibrator is not told: offsets within +-0.1 rad, scales 0.85-1.15,
    backlash 0-30 mrad, drift within +-0.3 mrad/s, pressure offsets within +-50 mbar."""
    g = np.random.default_rng(seed)
    return {"flex_offset": list(g.uniform(-0.1, 0.1, 2)), "flex_scale": list(g.uniform(0.85, 1.15, 2)),
            "flex_hysteresis": list(g.uniform(0.0, 0.03, 2)), "flex_drift": list(g.uniform(-3e-4, 3e-4, 2)),
            "pressure_offset": list(g.uniform(-0.05, 0.05, 2))}


def session(seed: int, hidden: dict, truth: bool = True):
    """A calibration log of a virtual rig with these hidden sensor errors, its camera on."""
    rig = _core.VirtualRig(FINGER, dict(hidden, camera={"enabled": True}), seed=seed)
    proto = calibration_staircase()
    return run_on_rig(rig, proto, truth=truth).record, proto


def true_constants(hidden: dict, proto) -> list:
    """What the fit estimates, per channel: the offset on the log's clock (the rig ran
    ``proto.settle`` s before the log started, drifting all along)."""
    out = []
    for i in range(2):
        c = {fit: hidden[key][i] for key, fit in FLEX_KEYS}
        c["offset"] += c["drift"] * proto.settle
        out.append(c)
    return out


# ---- the virtual rig's sensor model --------------------------------------------------------


def play(q: np.ndarray, h: float, y0: float) -> np.ndarray:
    """A backlash of width h, written out: the output stays unless the input is more than h/2 away."""
    y, out = y0, np.empty_like(q)
    for k, x in enumerate(q):
        if x - y > h / 2:
            y = x - h / 2
        elif y - x > h / 2:
            y = x + h / 2
        out[k] = y
    return out


def test_the_virtual_rigs_sensor_errors_are_offset_drift_scale_and_backlash():
    hidden = hidden_constants(7)
    ideal = {"flex_noise": 0.0, "flex_quantum": 0.0, "flex_cutoff": 0.0, "pressure_noise": 0.0}
    rig = _core.VirtualRig(FINGER, dict(ideal, **hidden), seed=1)
    t = np.arange(4000) / 1000.0
    p_cmd = np.column_stack([0.9 + 0.8 * np.sin(2.0 * t), 0.9 + 0.8 * np.sin(3.0 * t + 1.0)])
    rig.reset([0.0, 0.0])
    out = rig.run(p_cmd)
    for i in range(2):
        q = out["q_true"][:, i]
        y = play(q, hidden["flex_hysteresis"][i], 0.0)
        expect = hidden["flex_offset"][i] + hidden["flex_drift"][i] * out["t"] + hidden["flex_scale"][i] * y
        np.testing.assert_allclose(out["q"][:, i], expect, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out["p"][:, i], out["p_chamber"][:, i] + hidden["pressure_offset"][i],
                                   rtol=0, atol=1e-12)
    # the ideal sensor's defaults, given explicitly, change nothing, to the bit
    plain = _core.VirtualRig(FINGER, None, seed=1)
    given = _core.VirtualRig(FINGER, {"flex_offset": [0.0], "flex_scale": [1.0], "flex_hysteresis": [0.0],
                                      "flex_drift": [0.0], "pressure_offset": [0.0]}, seed=1)
    a, b = (r.run(p_cmd[:500]) for r in (plain, given))
    assert np.array_equal(a["q"], b["q"]) and np.array_equal(a["p"], b["p"])


# ---- calibrating a virtual rig it was not told about ---------------------------------------


def z_table(cal, hidden, proto) -> list:
    rows = []
    for i, (fit, truth) in enumerate(zip(cal.flex, true_constants(hidden, proto))):
        for key in ("offset", "scale", "hysteresis", "drift"):
            est, se = getattr(fit, key), fit.std_error[key]
            rows.append((f"flex {i + 1} {key}", est, truth[key], se, (est - truth[key]) / se))
    for i, fit in enumerate(cal.pressure):
        truth = hidden["pressure_offset"][i]
        rows.append((f"pressure {i + 1} offset", fit.offset, truth, fit.std_error, (fit.offset - truth) / fit.std_error))
    return rows


def hold_angle_errors(rec, cal, linear: bool) -> np.ndarray:
    """Per hold and segment: the angle the calibration gives the hold's mean reading minus the
    true mean angle (the backlash's side from the truth's own moves, or its centre if linear)."""
    holds = find_holds(rec.t, rec.flat("p_cmd"))
    q_true = np.array([rec.flat("q_true")[h.start:h.end].mean(axis=0) for h in holds])
    reading = np.array([rec.flat("q")[h.start:h.end].mean(axis=0) for h in holds])
    t = np.array([rec.t[h.start:h.end].mean() for h in holds])
    side = np.nan_to_num(approach_directions(q_true))
    err = np.column_stack([f.angle(reading[:, i], t, 0.0 if linear else side[:, i]) - q_true[:, i]
                           for i, f in enumerate(cal.flex)])
    return err


@pytest.mark.parametrize("seed", range(6))
def test_a_virtual_rig_whose_sensor_constants_it_was_not_told_is_calibrated(seed):
    hidden = hidden_constants(seed)
    rec, proto = session(100 + seed, hidden)
    cal = calibrate(rec, FINGER)   # it reads q, p, p_cmd and the camera's tips, never the truth
    rows = z_table(cal, hidden, proto)
    print(f"\nseed {seed}: {'constant':<20} {'estimate':>12} {'truth':>12} {'std error':>10} {'z':>6}")
    for name, est, truth, se, z in rows:
        print(f"         {name:<20} {est:12.6g} {truth:12.6g} {se:10.3g} {z:6.2f}")
    assert all(abs(z) <= 3.0 for *_, z in rows), rows
    # the angles the fitted sensor model gives at every hold, the backlash's side known (over
    # 50 seeds the largest error is 3.5 mrad, scripts/calibration_z_table.py)
    err = hold_angle_errors(rec, cal, linear=False)
    assert np.max(np.abs(err)) <= 4e-3, err
    # rig.toml's linear map (no backlash): within half the backlash and the same 4 mrad
    lin = hold_angle_errors(rec, cal, linear=True)
    assert np.all(np.abs(lin) <= 0.5 * np.array(hidden["flex_hysteresis"]) + 4e-3), lin


# ---- the rig.toml it writes, read back by softgrip-rig --------------------------------------


def rig_check(config) -> dict:
    """softgrip-rig's own reading of a config's calibration (--check), by segment and sensor."""
    exe = apps.BIN / "softgrip-rig"
    if not exe.is_file():  # every wheel ships it: a missing one is a broken install
        pytest.fail(f"softgrip-rig not installed in {apps.BIN}: reinstall softgrip (pip install .)", pytrace=False)
    run = subprocess.run([str(exe), "--config", str(config), "--check"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    out = {}
    for line in run.stdout.splitlines():
        if line.startswith("segment "):
            words = line.split()
            out[(int(words[1]), words[2])] = {k: float(v) for k, v in (w.split("=") for w in words[3:])}
    return out


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("calibrate")
    hidden = hidden_constants(41)
    rec, proto = session(141, hidden)
    softgrip.rig.record.write(rec, d / "cal.csv")
    assert cli.main(["calibrate", str(d / "cal.csv"), "--config", str(CONFIG), "--out", str(d / "rig.toml"),
                     "--json", str(d / "cal.json")]) == 0
    return d, hidden, rec


def test_the_written_rig_toml_is_read_by_softgrip_rig_and_gives_the_calibrated_angles(written):
    d, hidden, rec = written
    cal = Calibration.from_dict(json.loads((d / "cal.json").read_text()))
    expect = new_constants(read_segments(CONFIG), cal)
    seen = rig_check(d / "rig.toml")
    old = rig_check(CONFIG)
    for i in range(2):
        assert seen[(i + 1, "flex")]["offset_counts"] == expect[i]["flex"]["offset_counts"]
        assert seen[(i + 1, "flex")]["rad_per_count"] == expect[i]["flex"]["rad_per_count"]
        assert seen[(i + 1, "pressure")]["offset_counts"] == expect[i]["pressure"]["offset_counts"]
        for sensor in ("flex", "pressure"):  # the ranges and channels stay the old config's
            for key in ("channel", "min", "max"):
                assert seen[(i + 1, sensor)][key] == old[(i + 1, sensor)][key]
    # the board's counts (the old calibration's inverse of the log's readings) through the
    # calibration softgrip-rig read: the true angles, within half the backlash, the drift
    # since the log's end (the offset written is the one then) and 2 mrad
    holds = find_holds(rec.t, rec.flat("p_cmd"))
    for i in range(2):
        f_old, f_new = old[(i + 1, "flex")], seen[(i + 1, "flex")]
        for h in holds:
            counts = rec.flat("q")[h.start:h.end, i] / f_old["rad_per_count"] + f_old["offset_counts"]
            angle = np.mean((counts - f_new["offset_counts"]) * f_new["rad_per_count"])
            q_true = rec.flat("q_true")[h.start:h.end, i].mean()
            since_end = abs(hidden["flex_drift"][i]) * (rec.t[-1] - rec.t[h.start:h.end].mean())
            assert abs(angle - q_true) <= 0.5 * hidden["flex_hysteresis"][i] + since_end / hidden["flex_scale"][i] + 2e-3
        vented = [h for h in holds if h.p_cmd[i] == 0.0]
        p_old, p_new = old[(i + 1, "pressure")], seen[(i + 1, "pressure")]
        counts = np.concatenate([rec.flat("p")[h.start:h.end, i] for h in vented]) / p_old["bar_per_count"] + p_old["offset_counts"]
        assert abs(np.mean((counts - p_new["offset_counts"]) * p_new["bar_per_count"])) <= 3e-4


def test_the_written_copy_changes_only_the_calibration_lines(written):
    d, _, _ = written
    old, new = CONFIG.read_text().splitlines(), (d / "rig.toml").read_text().splitlines()
    assert len(old) == len(new)
    changed = [(a, b) for a, b in zip(old, new) if a != b]
    assert len(changed) == 4 and all(a.split("=")[0] == b.split("=")[0] for a, b in changed)
    assert all(a.lstrip().startswith(("flex = {", "pressure = {")) for a, _ in changed)


# ---- the jig, the drift report, bad input --------------------------------------------------


def test_jig_angles_calibrate_as_the_camera_does(tmp_path):
    hidden = hidden_constants(9)
    rec, proto = session(109, hidden)
    holds = find_holds(rec.t, rec.flat("p_cmd"))
    lines = ["t,segment,angle"]
    for h in holds[1:]:  # a protractor at every hold but the first
        for i in range(2):
            lines.append(f"{float(rec.t[(h.start + h.end) // 2])!r},{i + 1},{float(rec.flat('q_true')[h.start:h.end, i].mean())!r}")
    (tmp_path / "jig.csv").write_text("\n".join(lines) + "\n")
    cal = calibrate(rec, FINGER, jig=read_jig_csv(tmp_path / "jig.csv"))
    assert cal.angle_source == "jig"
    rows = z_table(cal, hidden, proto)
    assert all(abs(z) <= 3.0 for *_, z in rows), rows
    # exact angles at every hold: the straight ones count too, and the errors are the readings'
    assert all(f.holds == len(holds) - 1 for f in cal.flex)
    assert all(f.std_error["scale"] < 1e-4 for f in cal.flex)


def test_compare_reports_the_constant_that_drifted_between_sessions(tmp_path, capsys):
    hidden = hidden_constants(11)
    moved = json.loads(json.dumps(hidden))
    moved["flex_offset"][1] += 0.02      # segment 2's sensor slipped by 20 mrad
    moved["pressure_offset"][0] += 0.01  # and chamber 1's sensor by 10 mbar
    for name, h, seed in (("a", hidden, 111), ("b", moved, 112)):
        softgrip.rig.record.write(session(seed, h, truth=False)[0], tmp_path / f"{name}.csv")
        assert cli.main(["calibrate", str(tmp_path / f"{name}.csv"), "--json", str(tmp_path / f"{name}.json")]) == 0
    capsys.readouterr()
    assert cli.main(["calibrate", "--compare", str(tmp_path / "a.json"), str(tmp_path / "b.json")]) == 0
    out = capsys.readouterr().out
    flagged = {" ".join(line.split()[:3]) for line in out.splitlines() if line.endswith("changed")}
    assert flagged == {"flex 2 offset", "pressure 1 offset"}, out
    assert "2 constants changed by more than 3 standard errors" in out


@pytest.mark.parametrize("args, message", [
    (["LOG", "--out", "x.toml"], "--out writes a copy of --config"),
    ([], "give a LOG to calibrate"),
    (["LOG", "--jig", "JIG"], "JIG:3: expected 3 cells"),
])
def test_bad_input_is_refused_naming_what_and_where(tmp_path, capsys, args, message):
    rig = _core.VirtualRig(FINGER, {"camera": {"enabled": True}}, seed=5)
    softgrip.rig.record.write(run_on_rig(rig, calibration_staircase(cycles=1, hold=1.6, move=0.5)).record,
                          tmp_path / "log.csv")
    (tmp_path / "jig.csv").write_text("t,segment,angle\n1.0,1,0.5\n2.0,1\n")
    args = [a.replace("LOG", str(tmp_path / "log.csv")).replace("JIG", str(tmp_path / "jig.csv")) for a in args]
    assert cli.main(["calibrate", *args]) == 2
    assert message.replace("JIG", str(tmp_path / "jig.csv")) in capsys.readouterr().err


def test_a_log_without_camera_tips_or_jig_is_refused(tmp_path, capsys):
    rig = _core.VirtualRig(FINGER, None, seed=1)
    softgrip.rig.record.write(run_on_rig(rig, calibration_staircase(cycles=1, hold=1.6, move=0.5)).record,
                          tmp_path / "log.csv")
    assert cli.main(["calibrate", str(tmp_path / "log.csv")]) == 2
    assert "no camera tips" in capsys.readouterr().err


# ---- the composition with the old calibration, as a law ------------------------------------

def fit(offset, scale, drift):
    se = {k: 1.0 for k in ("offset", "scale", "hysteresis", "drift")}
    return FlexFit(offset, scale, 0.01, drift, se, 0.0, 10)


@settings(max_examples=200, deadline=None)
@given(oc=st.floats(0, 4000), rpc=st.floats(1e-4, 1e-2) | st.floats(-1e-2, -1e-4),
       offset=st.floats(-0.3, 0.3), scale=st.floats(0.5, 2.0), drift=st.floats(-1e-3, 1e-3),
       t_end=st.floats(1, 1000), counts=st.floats(0, 4095))
def test_the_new_constants_give_the_fitted_angle_of_the_old_reading(oc, rpc, offset, scale, drift, t_end, counts):
    """(counts - oc') rpc' is the angle the fit gives the old reading (counts - oc) rpc at t_end."""
    segs = [{"flex": {"offset_counts": oc, "rad_per_count": rpc},
             "pressure": {"offset_counts": 400.0, "bar_per_count": 0.001}}]
    cal = Calibration([fit(offset, scale, drift)], [PressureFit(0.02, 1.0, 10)], t_end)
    new = new_constants(segs, cal)[0]
    angle = (counts - new["flex"]["offset_counts"]) * new["flex"]["rad_per_count"]
    expect = cal.flex[0].angle((counts - oc) * rpc, t_end)
    assert angle == pytest.approx(expect, abs=1e-9 * (1 + abs(expect)) + 1e-12 * abs(oc * rpc))
    p = (400.0 - new["pressure"]["offset_counts"]) * new["pressure"]["bar_per_count"]
    assert p == pytest.approx(-0.02, abs=1e-12)


def test_a_config_with_segment_sub_tables_is_rewritten_too():
    text = ('[transport]\nkind = "serial"\n\n[[segment]]\nname = "upper"\n[segment.flex]\noffset_counts = 1024\n'
            'rad_per_count = 0.001   # a comment that stays\n[segment.pressure]\noffset_counts = 400\n'
            'bar_per_count = 0.001\n\n[[segment]]\nname = "lower"\n'
            'flex = { offset_counts = 1000, rad_per_count = 0.002 }\npressure = { offset_counts = 0, bar_per_count = 0.01 }\n'
            '\n[controller]\nname = "pid"\n')
    constants = [{"flex": {"offset_counts": 1100.5, "rad_per_count": 0.0009},
                  "pressure": {"offset_counts": 420.25, "bar_per_count": 0.001}},
                 {"flex": {"offset_counts": 990.0, "rad_per_count": 0.0021},
                  "pressure": {"offset_counts": 1.5, "bar_per_count": 0.01}}]
    out = updated_config(text, constants)
    assert "rad_per_count = 0.0009   # a comment that stays" in out
    assert "flex = { offset_counts = 990.0, rad_per_count = 0.0021 }" in out
    assert out.count("\n") == text.count("\n") and 'name = "pid"' in out
