"""A study of hands ([study] fingers = K): every finger drawn on its own stream, run through
softgrip.hands.hand. Finger 1 of a hand is the one-finger study's run, to the bit (its draws do not
move and the fingers do not touch); finger k is a one-finger run built by hand from its own
inputs; the table has per-finger results; bad values are refused at their line."""

from __future__ import annotations

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger import control, references
from softgrip.study import SpecError, parse_spec
from softgrip.study.finger_run import build_controller, build_finger, build_rig_config, finger_values
from softgrip.study.run import draw_inputs, run_index

from test_sweep import SMALL


def spec(fingers: int):
    text = SMALL.format(runs=4, batch=1).replace("batch = 1", f"batch = 1\nfingers = {fingers}")
    return parse_spec(text, "hand.toml")


def one_finger_rmse(study, values: dict, name: str) -> float:
    f = build_finger(values)
    res = control.simulate_closed_loop(_core.VirtualRig(f, build_rig_config(values)), build_controller(name, values, f),
                                       references.thesis_adaptive_free(), study.duration)
    e = res.error[res.t >= study.transient]
    return float(np.sqrt(np.mean(e ** 2)))


def test_finger_1_of_a_hand_study_is_the_one_finger_study_and_each_finger_its_own_run():
    hand3, one = spec(3), spec(1)
    for index in (0, 3):
        rows3, rows1 = run_index(hand3, index), run_index(one, index)
        for r3, r1 in zip(rows3, rows1):
            assert r3["controller"] == r1["controller"]
            assert r3["rmse_f1"] == r1["rmse"]  # bit for bit: HandRig vs VirtualRig, same draws
            assert r3["finger.stiffness_1"] == r1["finger.stiffness_1"]
            assert r3["f2.finger.stiffness_1"] != r3["finger.stiffness_1"]  # its own draw
        values = draw_inputs(hand3, index)
        for k in (2, 3):
            assert rows3[0][f"rmse_f{k}"] == one_finger_rmse(hand3, finger_values(values, k), rows3[0]["controller"])
        r = rows3[0]
        assert r["rmse"] == pytest.approx(np.sqrt(np.mean([r[f"rmse_f{k}"] ** 2 for k in (1, 2, 3)])), rel=1e-12)


@pytest.mark.parametrize("value", [0, 9])
def test_a_hand_of_no_fingers_or_too_many_is_refused_at_its_line(value):
    with pytest.raises(SpecError, match=r"hand.toml:\d+: study.fingers: must be in \[1, 8\]"):
        spec(value)


def test_a_hand_study_runs_on_the_cluster_and_writes_its_table(tmp_path):
    from softgrip.study import sweep
    from softgrip.study.runner import local_client

    s = spec(3)
    with local_client(2, threads=True) as client:
        arrow = sweep(s, client, out=tmp_path / "out")
    table = arrow.to_pylist()
    assert len(table) == s.total_runs * len(s.controllers)
    serial = {(r["run"], r["controller"]): r["rmse_f3"] for i in range(s.total_runs) for r in run_index(s, i)}
    assert {(r["run"], r["controller"]): r["rmse_f3"] for r in table} == serial
    assert (tmp_path / "out" / "results.parquet").exists()
    from softgrip.study.report import summary

    assert "a hand of 3 fingers" in summary(arrow, s)


def test_the_example_hand_study_parses_and_its_first_run_has_three_fingers():
    from pathlib import Path

    s = parse_spec((Path(__file__).parents[2] / "examples" / "sweep_hand.toml").read_text(), "sweep_hand.toml")
    assert s.fingers == 3 and s.total_runs == 100
    row = run_index(s, 0)[0]
    assert {"rmse_f1", "rmse_f2", "rmse_f3", "f3.finger.lengths_2"} <= set(row)
