"""A grasp study's drop map over the capacity (docs/sweep.md, "The drop map over the
capacity"): a real study of four objects either side of the capacity at one friction, its
capacity_map.csv against an independent call of softgrip.hands.capacity (the disturbance and
the path's acceleration written out here from the protocol, not taken from the report), the
summary's counts against a recount of the CSV rows, and the studies the capacity cannot use."""

import csv
import math

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import softgrip
from softgrip.cli import main
from softgrip.hands.capacity import capacity
from softgrip.study import parse_spec
from softgrip.study.grasp_capacity_map import capacity_rows

FRICTION = 0.3
MASSES = (0.020, 0.035, 0.045, 0.065)  # kg: 40, 70, 90, 130 % of the capacity at friction 0.3 (50 g)
SPEC = f"""
[study]
kind = "grasp"
runs = 1
seed = 3
duration = 1.2
plant = "ideal"

[object]
mass = {{ grid = {list(MASSES)} }}

[contact]
friction = {{ grid = [{FRICTION}] }}

[controller.shaped-locked]
preset = "default"
kd_E = 2.0
k_E = 4.0
lambda_2 = 6.0
lambda_1 = 6.0
kv_L = 1.5
p_max = 3.0
regulate_squeeze = true
friction_min = {FRICTION}
disturbance_max = 0.6
"""
#: the chapter-7 protocol: 0.3 N on each tip, and x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm,
#: whose largest acceleration is 9 |(10, 17)| mm/s^2 (both axes peak together)
DISTURBANCE = 2 * 0.3
ACCELERATION = 9.0 * math.hypot(0.010, 0.017)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("capacity-map")
    spec = folder / "spec.toml"
    spec.write_text(SPEC)
    out = folder / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    with open(out / "capacity_map.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return out, rows


def test_the_map_is_written_as_a_png(study):
    out, _ = study
    assert (out / "capacity_map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_capacity_column_is_the_capacity_api_for_the_study_s_fingers_width_and_disturbance(study):
    _, rows = study
    # the grip law's cap: grip_force_max's default, 2 N (here above what the statics make)
    expected = capacity(softgrip.Finger.thesis(), 3.0, 0.020, FRICTION, 0.2, 2000.0, DISTURBANCE, ACCELERATION,
                        squeeze_max=2.0).mass
    assert len(rows) == len(MASSES)
    for r in rows:
        assert float(r["friction"]) == FRICTION
        assert float(r["squeeze_max_N"]) == 2.0
        assert float(r["disturbance_N"]) == pytest.approx(DISTURBANCE, rel=1e-12)
        assert float(r["acceleration_m_s2"]) == pytest.approx(ACCELERATION, rel=1e-5)
        assert int(r["capacity_exact"]) == 1  # a grid study: its one friction is a curve point
        assert float(r["capacity_kg"]) == pytest.approx(expected, rel=1e-4)
    # the grid straddles the capacity: some objects below 80 % of it, some beyond it
    shares = sorted(float(r["mass_kg"]) / expected for r in rows)
    assert shares[0] < 0.8 and any(0.8 < s <= 1.0 for s in shares) and shares[-1] > 1.0


def test_the_dropped_column_is_the_study_s_and_the_summary_counts_recount_from_the_csv(study):
    out, rows = study
    table = pq.read_table(out / "results.parquet").to_pylist()
    assert [bool(int(r["dropped"])) for r in rows] == [bool(t["dropped"]) for t in table]
    assert [float(r["mass_kg"]) for r in rows] == [t["object.mass"] for t in table]
    share = [float(r["mass_kg"]) / float(r["capacity_kg"]) for r in rows]
    dropped = [bool(int(r["dropped"])) for r in rows]
    below = [d for s, d in zip(share, dropped) if s <= 0.8]
    middle = [d for s, d in zip(share, dropped) if 0.8 < s <= 1.0]
    beyond = [d for s, d in zip(share, dropped) if s > 1.0]
    line = (f"| shaped-locked | {len(rows)} | {len(below)} | {sum(below)} | {len(middle)} ({sum(middle)}) "
            f"| {len(beyond)} | {len(beyond) - sum(beyond)} |")
    assert line in (out / "summary.md").read_text()


def test_a_capped_grip_law_s_capacity_is_what_friction_carries_on_the_cap_and_a_spring_has_none(tmp_path):
    """grip_force_max 1.5 N binds (the statics make more at 3 bar): the capacity is
    (2 mu 1.5 - 0.6) / (g + a), written out here; the spring (no grip law) is capped by nothing."""
    from softgrip.study.grasp_capacity_map import run_context

    capped = parse_spec(SPEC + "grip_force_max = 1.5\n", "capped.toml")
    rows, _ = capacity_rows(_one_row_table(), capped)
    assert rows[0]["squeeze_max_N"] == 1.5
    assert rows[0]["capacity_kg"] == pytest.approx((2 * FRICTION * 1.5 - DISTURBANCE) / (9.81 + ACCELERATION),
                                                   rel=1e-5)
    spring = parse_spec(SPEC.replace("regulate_squeeze = true", "regulate_squeeze = false"), "spring.toml")
    ctx, _, _ = run_context(spring, 0, "shaped-locked", ACCELERATION)
    assert math.isinf(ctx.squeeze_max)


def _one_row_table():
    return pa.Table.from_pylist([{"run": 0, "controller": "shaped-locked", "dropped": False,
                                  "drop_time": float("nan"), "error": ""}])


@pytest.mark.parametrize("tables, message", [
    ("[finger1]\nlengths = 0.07\n", "finger1 and finger2 differ"),
    ("[object]\nside = 0.25\n", r"object.side 0.25 m must be > 0 and below the base separation 0.2 m"),
])
def test_a_study_the_capacity_cannot_use_is_refused_naming_the_run_and_why(tables, message):
    s = parse_spec('[study]\nkind = "grasp"\nruns = 1\nplant = "ideal"\n' + tables, "bad.toml")
    with pytest.raises(ValueError, match=rf"run 0: .*{message}"):
        capacity_rows(_one_row_table(), s)


def test_the_report_of_such_a_study_says_why_it_has_no_map(tmp_path):
    from softgrip.study.grasp_capacity_view import capacity_section

    s = parse_spec('[study]\nkind = "grasp"\nruns = 1\nplant = "ideal"\n[finger1]\nlengths = 0.07\n', "bad.toml")
    lines = capacity_section(_one_row_table(), s, tmp_path)
    assert any(line.startswith("No capacity map: run 0: finger1 and finger2 differ") for line in lines)
    assert not (tmp_path / "capacity_map.csv").exists() and not np.any([p.suffix == ".png" for p in tmp_path.iterdir()])


def test_the_made_grasp_example_parses_and_its_map_is_capped_at_its_grip_law_s_cap():
    """examples/sweep_grasp_made_virtual.toml (docs/sweep.md, "Made on a support: the sweep_grasp
    objects"): the grasp made on a support, so no protocol force on the tips, the map's
    capacity capped at the example's 1.0 N, and the camera tips not read."""
    from pathlib import Path

    from softgrip.study import load_spec
    from softgrip.study.grasp_capacity_map import run_context

    s = load_spec(Path(__file__).resolve().parents[2] / "examples" / "sweep_grasp_made_virtual.toml")
    assert s.total_runs == 200 and s.plant == "virtual"
    ctx, mu, mass = run_context(s, 0, "shaped-locked", ACCELERATION)
    assert ctx.squeeze_max == 1.0 and ctx.disturbance == 0.0 and ctx.p_max == 3.0
    from softgrip.study.draw import draw_inputs
    from softgrip.study.grasp_run import build_controller, build_fingers

    values = draw_inputs(s, 0)
    assert build_controller(s, "shaped-locked", values, build_fingers(values)).gains["use_camera_tips"] is False
    assert 0.2 <= mu <= 1.0 and 0.010 <= mass <= 0.060
