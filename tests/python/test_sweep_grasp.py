"""Grasp studies in softgrip sweep ([study] kind = "grasp", docs/sweep.md): the new tables and
their refusals, a row equal to the run rebuilt by hand from its inputs (scores computed here
from the tips and the reference), the same table serially and on a LocalCluster, the drop
verdict against the object's own fall, and --replay of a grasp row."""

import math
import re
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import softgrip
from softgrip.hands import grasp
from softgrip.cli import main
from softgrip.experiments import chapter7
from softgrip.study import SpecError, parse_spec, sweep
from softgrip.study.grasp_run import simulate_grasp_run
from softgrip.study.run import draw_inputs, run_index
from softgrip.study.runner import local_client

from rig_harness import EXAMPLE_CONFIG
from test_sweep import SMALL, refusal, serial_rows

GRASP = """
[study]
kind = "grasp"
runs = {runs}
seed = 5
duration = 2.0
transient = 0.05
plant = "{plant}"

[finger]
stiffness = {{ uniform = [0.06, 0.08] }}

[finger2]
masses = {{ uniform = [0.015, 0.025] }}

[rig1]
time_constant = {{ uniform = [0.02, 0.04] }}

[object]
mass = {{ uniform = [0.010, 0.030] }}

[contact]
friction = {{ uniform = [0.8, 1.0] }}

[estimate]
scale = {{ choice = [0.9, 1.1] }}

[controller.shaped-locked]
kv_L = {{ uniform = [1.2, 1.8] }}
"""


def grasp_study(runs=3, plant="virtual"):
    return parse_spec(GRASP.format(runs=runs, plant=plant), "g.toml")


def comparable(rows):
    # every column but the wall time; NaN (a held object's drop_time) compared as a token
    return [{k: ("nan" if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()
             if k != "run_time_s" and v is not None} for r in rows]


# ---- the spec ---------------------------------------------------------------------------------

def test_a_grasp_spec_parses_with_the_chapter7_defaults():
    s = grasp_study()
    assert (s.kind, s.plant, s.reference, s.controllers) == ("grasp", "virtual", "thesis_grasp", ["shaped-locked"])
    assert [p.column for p in s.parameters] == [
        "finger.stiffness", "finger2.masses", "rig1.time_constant", "object.mass", "contact.friction",
        "estimate.scale", "shaped-locked.kv_L"]
    d = parse_spec('[study]\nkind = "grasp"\n', "d")
    assert (d.duration, d.transient, d.plant, d.parameters) == (10.0, 0.0, "virtual", [])
    ref = parse_spec('[study]\nkind = "grasp"\nreference = { locked_centre = [0.01, 0.08], '
                     'locked_amplitude = [0.0, 0.005], omega = [2.0, 2.0] }\n', "r").reference
    assert ref["locked_amplitude"] == [0.0, 0.005]
    example = parse_spec(Path(EXAMPLE_CONFIG).with_name("sweep_grasp.toml").read_text(), "x")
    assert example.kind == "grasp" and example.plant == "ideal" and example.total_runs == 200
    gains = {p.key: p.value for p in example.parameters if p.group == "shaped-locked"}
    assert gains["gripping_stiffness"] == pytest.approx(chapter7.design_stiffness(), rel=1e-12)
    assert {k: gains[k] for k in chapter7.GAINS} == chapter7.GAINS


@pytest.mark.parametrize("edit, line, key", [
    (("stiffness = {", "stifness = {"), 11, "finger.stifness"),
    (("[finger2]\nmasses", "[finger2]\nmass"), 14, "finger2.mass"),
    (("time_constant = {", "time_constan = {"), 17, "rig1.time_constan"),
    (("[rig1]", "[rig3]"), 16, "rig3"),
    (("mass = { uniform = [0.010", "weight = { uniform = [0.010"), 20, "object.weight"),
    (("friction = {", "friction_coefficient = {"), 23, "contact.friction_coefficient"),
    (("{ uniform = [0.8, 1.0] }", "{ uniform = [1.0, 0.8] }"), 23, "contact.friction"),
    (("kv_L = {", "kv_l = {"), 29, "controller.shaped-locked.kv_l"),
    (("[controller.shaped-locked]", "[controller.adaptive]"), 28, "controller.adaptive"),
    (('plant = "virtual"', 'plant = "real"'), 8, "study.plant"),
    (("transient = 0.05", "fail_rmse = 0.1"), 7, "study.fail_rmse"),
    (('kind = "grasp"', 'kind = "grasp"\ncontrollers = ["adaptive"]'), 4, "study.controllers"),
    (('kind = "grasp"', 'kind = "grasp"\nreference = "thesis_pid"'), 4, "study.reference"),
    (('kind = "grasp"', 'kind = "grip"'), 3, "study.kind"),
])
def test_unknown_grasp_keys_are_refused_with_their_line(edit, line, key):
    _, msg = refusal(GRASP.format(runs=2, plant="virtual"), edit, "g.toml")
    assert msg.startswith(f"g.toml:{line}: {key}:"), msg


def test_grasp_tables_are_refused_in_a_finger_study_and_tune_in_a_grasp_study():
    with pytest.raises(SpecError, match=r"^f.toml:\d+: object: unknown key"):
        parse_spec(SMALL.format(runs=2, batch=1) + "\n[object]\nmass = 0.02\n", "f.toml")
    with pytest.raises(SpecError, match=r"^g.toml:\d+: tune: unknown key"):
        parse_spec(GRASP.format(runs=2, plant="ideal") + "\n[tune]\ntrials = 3\n", "g.toml")
    with pytest.raises(SpecError, match=r"^g.toml:1: study: expected a table"):
        parse_spec("study = 3\n", "g.toml")
    with pytest.raises(SpecError, match=r"^g.toml:\d+: study.reference.shaped: expected two numbers"):
        parse_spec('[study]\nkind = "grasp"\nreference = { locked_centre = [0.01, 0.08], '
                   'locked_amplitude = [0.0, 0.0], shaped = 0.02 }\n', "g.toml")


def test_an_explicit_finger_kind_is_todays_study():
    text = SMALL.format(runs=2, batch=1)
    plain, explicit = parse_spec(text, "s"), parse_spec(text.replace("[study]", '[study]\nkind = "finger"'), "s")
    assert draw_inputs(plain, 1) == draw_inputs(explicit, 1)
    assert explicit.kind == "finger" and "rig.seed" in draw_inputs(explicit, 1)


# ---- draws and a row --------------------------------------------------------------------------

def test_each_finger_draws_its_own_rig_seed_from_the_run_stream():
    s = grasp_study(runs=4)
    v = draw_inputs(s, 2)
    assert v == draw_inputs(s, 2) and "rig.seed" not in v
    assert v["rig1.seed"] != v["rig2.seed"]
    assert draw_inputs(s, 3)["rig1.seed"] != v["rig1.seed"]
    assert len(v["finger.stiffness"]) == 2 and all(0.06 <= k <= 0.08 for k in v["finger.stiffness"])


def _locked_rmse(res, transient):
    # from the true tips and the reference, here (not GraspResult.rmse_locked)
    keep = (res.t >= transient) & ((res.t < res.drop_time) if res.dropped else True)
    mid = 0.5 * (res.tip[keep, :2] + res.tip[keep, 2:])
    return np.sqrt(np.mean((mid - res.reference["xL"][keep]) ** 2, axis=0))


def _rebuilt(row, plant, support=None, **gripper):
    """The row's gripper and the controller's finger models, built here from its inputs."""
    base = softgrip.Finger.thesis()
    k = [row["finger.stiffness_1"], row["finger.stiffness_2"]]
    f1 = base.replace(stiffness=k)
    f2 = base.replace(stiffness=k, masses=[row["finger2.masses_1"], row["finger2.masses_2"]])
    tau = [row["rig1.time_constant_1"], row["rig1.time_constant_2"]]
    config = {"finger1": {"seed": row["rig1.seed"], "time_constant": tau}, "finger2": {"seed": row["rig2.seed"]},
              "object": {"mass": row["object.mass"]}, "contact": {"friction": row["contact.friction"]}}
    if support:
        config["support"] = support
    rig = grasp.thesis_gripper(f1, f2, plant=plant, config=config, **gripper)
    sc = row["estimate.scale"]
    est = [f.replace(masses=list(np.multiply(f.masses, sc)), stiffness=list(np.multiply(f.stiffness, sc)),
                     damping=list(np.multiply(f.damping, sc))) for f in (f1, f2)]
    return rig, est


def test_a_row_matches_the_grasp_rebuilt_by_hand_from_its_inputs():
    s = grasp_study(runs=2)
    row = run_index(s, 1)[0]
    rig, est = _rebuilt(row, "virtual")
    gains = dict(chapter7.RIG_GAINS, p_max=3.0, gripping_stiffness=chapter7.design_stiffness(), use_camera_tips=True,
                 kv_L=row["shaped-locked.kv_L"])
    ctrl = softgrip.hands.shaped_locked.ShapedLockedController(*est, **gains)
    res = grasp.simulate(rig, ctrl, grasp.thesis_reference(), 2.0)
    lx, ly = _locked_rmse(res, 0.05)
    assert np.all(np.isfinite([lx, ly]))
    assert (row["rmse_locked_x"], row["rmse_locked_y"]) == pytest.approx((lx, ly), rel=1e-12)
    assert row["max_p_cmd"] == pytest.approx(res.p_cmd.max(), rel=1e-12)
    # held or not, the row says what the run did
    assert row["dropped"] is res.dropped
    assert row["drop_time"] == res.drop_time if res.dropped else math.isnan(row["drop_time"])
    assert row["failed"] is bool(res.dropped or np.any(res.fault))
    assert row["max_slip"] == pytest.approx(res.slip.max(), rel=1e-12)


def test_an_ideal_plant_row_is_the_chapter7_protocol_run():
    # no noise on the ideal plant: the row's grasp is chapter7.run_protocol's with its object
    s = parse_spec(CELLS, "cells.toml")
    row = run_index(s, 3)[0]
    res = chapter7.run_protocol(softgrip.Finger.thesis(), "ideal", s.duration, config={
        "object": {"mass": row["object.mass"]}, "contact": {"friction": row["contact.friction"]}})
    assert (row["object.mass"], row["contact.friction"]) == (0.010, 1.0)
    assert row["dropped"] is res.dropped is False
    assert [row["rmse_locked_x"], row["rmse_locked_y"]] == pytest.approx(list(_locked_rmse(res, 0.0)), rel=1e-12)


# ---- the same table serially and on a cluster -------------------------------------------------

def test_same_grasp_table_from_a_serial_loop_and_a_one_worker_cluster():
    s = grasp_study(runs=3)
    expected = comparable(serial_rows(s))
    with local_client(1) as client:
        got = sweep(s, client).to_pylist()
    assert comparable(got) == expected


# ---- the drop verdict is the object's fall ----------------------------------------------------

CELLS = """
[study]
kind = "grasp"
runs = 1
duration = 2.5
plant = "ideal"

[object]
mass = { grid = [0.060, 0.010] }

[contact]
friction = { grid = [0.2, 1.0] }
"""


def test_a_heavy_slippery_object_drops_and_a_light_grippy_one_is_held():
    s = parse_spec(CELLS, "cells.toml")
    assert s.total_runs == 4
    cells = {(draw_inputs(s, i)["object.mass"], draw_inputs(s, i)["contact.friction"]): i for i in range(4)}
    for (mass, mu), should_drop in (((0.060, 0.2), True), ((0.010, 1.0), False)):
        i = cells[(mass, mu)]
        row = run_index(s, i)[0]
        res, _ = simulate_grasp_run(s, draw_inputs(s, i), "shaped-locked")
        # the object's truth: how far its centre went from the tips' midpoint (y down)
        gap = res.object[:, :2] - res.locked
        if should_drop:
            assert row["dropped"] and row["failed"] and 0 < row["drop_time"] < s.duration
            assert row["drop_time"] == res.drop_time
            # the plant's rule (docs/virtual_rig.md): dropped once the centre is more than one
            # side below the tips' midpoint, or no tip touched it for 50 ms; checked on the log
            side, t_drop = 0.020, row["drop_time"]
            before = res.t < t_drop - 0.002
            assert np.max(gap[before, 1]) <= side
            just_after = np.flatnonzero(res.t > t_drop + 0.002)[0]
            lost = ~res.in_contact[(res.t > t_drop - 0.05) & (res.t <= t_drop)].any(axis=1)
            assert gap[just_after, 1] > side or lost.all()
            # and it does fall: far below the tips and moving down fast a little later
            after = res.t > t_drop + 0.2
            assert np.min(gap[after, 1]) > 2 * side and res.object_velocity[-1, 1] > 0.5
        else:
            assert not row["dropped"] and not row["failed"] and math.isnan(row["drop_time"])
            assert np.max(np.abs(gap)) < 5e-3  # between the tips all through
            assert row["max_slip"] < 5e-3


# ---- CLI: report and replay -------------------------------------------------------------------

def test_cli_grasp_sweep_report_and_replay(tmp_path, capsys):
    spec = tmp_path / "cells.toml"
    spec.write_text(CELLS.replace("duration = 2.5", "duration = 2.0"))
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    table = pq.read_table(out / "results.parquet").to_pylist()
    assert len(table) == 4 and len((out / "results.csv").read_text().splitlines()) == 5
    summary = (out / "summary.md").read_text()
    drops = sum(r["dropped"] for r in table)
    assert 0 < drops < 4
    assert f"| shaped-locked | 4 | {100 * drops / 4:.1f} % ±" in summary
    worst = int(re.search(r"- row (\d+): shaped-locked, run \d+, dropped", summary).group(1))
    assert table[worst]["dropped"]
    capsys.readouterr()
    assert main(["sweep", "--replay", str(out), str(worst)]) == 0
    assert "every score as in the table" in capsys.readouterr().out
    folder = out / f"replay-{worst}"
    assert (folder / "run.png").is_file()
    rec = softgrip.rig.record.read(folder / "log.csv")  # the run's record
    assert (rec.fingers, rec.segments, rec.space) == (2, 2, "gripper") and rec.settings["run"] == table[worst]["run"]
    assert rec.outcome["dropped"] and rec.outcome["drop_time"] == table[worst]["drop_time"]
    log = rec.columns
    keep = log["t"] < table[worst]["drop_time"]
    mid_x = 0.5 * (log["x_tip_f1"] + log["x_tip_f2"])[keep]
    assert np.sqrt(np.mean((mid_x - log["xL_ref"][keep]) ** 2)) == pytest.approx(table[worst]["rmse_locked_x"],
                                                                               rel=1e-9)
    # the logged object is below the tips' midpoint by more than its side at the end: it fell
    assert log["object_y"][-1] - 0.5 * (log["y_tip_f1"][-1] + log["y_tip_f2"][-1]) > 0.020


def test_a_finger_that_cannot_reach_the_start_is_a_failed_row_saying_why():
    # finger 1's segments 30 mm long: its tip cannot get to (20, 81) mm (the reference's start)
    s = parse_spec('[study]\nkind = "grasp"\nruns = 1\nduration = 0.5\nplant = "ideal"\n'
                   '[finger1]\nlengths = 0.03\n', "u.toml")
    row = run_index(s, 0)[0]
    assert row["failed"] and not row["dropped"] and "finger 1's start tip" in row["error"]
    assert all(math.isnan(row[k]) for k in ("rmse_locked_x", "rmse_object_angle", "max_slip", "drop_time"))


SEQUENCE = """
[controller.shaped-locked]
regulate_squeeze = true
friction_min = 0.5
object_mass = 0.02
grip_force_min = 0.5

[controller.shaped-locked.sequence]
enabled = true
hold_time = {hold}
"""


def test_a_sequence_study_makes_its_grasp_on_a_support_like_the_run_built_by_hand():
    """[controller.shaped-locked.sequence] reaches the controller, the rig gets its support and
    no protocol disturbance: the row equals the sequence run built here from its inputs."""
    # exact estimates: with the told fingers 10 % stiffer the closing width loop runs away
    # (docs/control.md, "Made, held, placed")
    text = GRASP.format(runs=1, plant="ideal").split("[controller.shaped-locked]")[0] + SEQUENCE.format(hold=0.5)
    text = text.replace("scale = {{ choice = [0.9, 1.1] }}".replace("{{", "{").replace("}}", "}"), "scale = 1.0")
    assert "scale = 1.0" in text
    s = parse_spec(text.replace("duration = 2.0", "duration = 3.0"), "g.toml")
    row = run_index(s, 0)[0]
    rig, est = _rebuilt(row, "ideal", force=None, support={"enabled": True})
    gains = dict(chapter7.GAINS, p_max=3.0, gripping_stiffness=chapter7.design_stiffness(), regulate_squeeze=True,
                 friction_min=0.5, object_mass=0.02, grip_force_min=0.5, sequence={"enabled": True, "hold_time": 0.5})
    res = grasp.simulate(rig, softgrip.hands.shaped_locked.ShapedLockedController(*est, **gains), grasp.thesis_reference(), 3.0)
    assert set(res.signals["grasp_phase"].astype(int)) >= {0, 1, 2, 3}  # made, held, placing
    assert row["max_slip"] == pytest.approx(res.slip.max(), rel=1e-12)
    assert row["rmse_locked_y"] == pytest.approx(_locked_rmse(res, 0.05)[1], rel=1e-12)
    assert row["dropped"] is res.dropped is False


def test_an_unknown_sequence_key_is_refused_with_its_line():
    text = GRASP.format(runs=1, plant="ideal").split("[controller.shaped-locked]")[0] + SEQUENCE.format(hold=0.5)
    _, msg = refusal(text, ("hold_time", "hold_for"), "g.toml")
    assert "controller.shaped-locked.sequence.hold_for" in msg, msg
