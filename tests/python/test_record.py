"""The record (docs/conventions.md section 5): its columns for any K x n and reference space,
the reader and writer, simulated runs read as the same type, v0 logs refused with how to
convert them and converted, bad files refused naming file, line and column.

Names and values are checked against the convention written out here (q_<i> for one finger,
q_f<k>_s<i> for more, finger-major), not against the schema function the code uses."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import softgrip
from softgrip.finger import control, references
from softgrip.hands import grasp, shaped_locked as grasp_control
from softgrip.rig import record, record_v0
from softgrip.cli import main
from softgrip.rig.record import Record, RecordError


def seg_name(base, K, k, i):
    return f"{base}_{i}" if K == 1 else f"{base}_f{k}_s{i}"


def expected_fixed(K, n, space):
    segs = [(k, i) for k in range(1, K + 1) for i in range(1, n + 1)]
    out = ["t"]
    for base in ("q", "p", "p_cmd"):
        out += [seg_name(base, K, k, i) for k, i in segs]
    if space == "joint":
        for base in ("qd", "dqd", "ddqd"):
            out += [seg_name(base, K, k, i) for k, i in segs]
    elif space == "tip":
        out += ["xd_x", "xd_y", "dxd_x", "dxd_y", "ddxd_x", "ddxd_y"]
    elif space == "gripper":
        out += [f"{d}{a}{s}_ref" for s in "LE" for d in ("", "d", "dd") for a in "xy"]
    return out + ["fault"]


def valid(K, space):
    return not (space == "tip" and K != 1) and not (space == "gripper" and K != 2)


@settings(max_examples=60, deadline=None)
@given(K=st.integers(1, 3), n=st.integers(1, 4), space=st.sampled_from(["joint", "tip", "gripper", "none"]),
       groups=st.lists(st.sampled_from(record.GROUPS), unique=True), n_signals=st.integers(0, 3),
       T=st.integers(0, 5), seed=st.integers(0, 2**32 - 1))
def test_columns_are_unique_ordered_and_read_back_in_the_right_shapes(tmp_path_factory, K, n, space, groups,
                                                                       n_signals, T, seed):
    signals = [f"s{j}" for j in range(n_signals)]
    if not valid(K, space):
        with pytest.raises(ValueError, match="fingertip|gripper"):
            record.columns(K, n, space, groups, signals)
        return
    cols = record.columns(K, n, space, groups, signals)
    names = [c[0] for c in cols]
    assert len(set(names)) == len(names)
    fixed = expected_fixed(K, n, space)
    assert names[:len(fixed)] == fixed  # the mandatory block first, in the convention's order
    assert names[len(names) - n_signals:] == [f"ctrl_s{j}" for j in range(n_signals)]
    group_order = [record.GROUPS.index(g) for g in record.GROUPS if g in groups]
    assert group_order == sorted(group_order)
    # a record of random values round-trips through the file, in (T, K, n)
    rng = np.random.default_rng(seed)
    data = rng.standard_normal((T, len(names)))
    data[:, 0] = np.cumsum(rng.uniform(1e-4, 1.0, T))
    rec = Record({nm: data[:, j] for j, nm in enumerate(names)}, dict(cols), K, n, space, tuple(
        g for g in record.GROUPS if g in groups), {"seed": seed})
    path = tmp_path_factory.mktemp("rec") / "r.csv"
    back = record.read(rec.write(path))
    assert (back.fingers, back.segments, back.space, back.settings) == (K, n, space, {"seed": seed})
    for base in ("q", "p", "p_cmd"):
        arr = back.per_segment(base)
        assert arr.shape == (T, K, n)
        for k in range(K):
            for i in range(n):  # bit for bit, at the place the convention puts it
                np.testing.assert_array_equal(arr[:, k, i], data[:, names.index(seg_name(base, K, k + 1, i + 1))])
    assert back.flat("q").shape == (T, K * n)
    assert list(back.signals) == signals
    assert list(back.reference) == fixed[1 + 3 * K * n:-1]


def test_a_closed_loop_run_is_a_record_whose_reference_is_the_generators(tmp_path):
    f = softgrip.Finger.thesis()
    ref = references.sinusoid([0.6, 0.5], [0.2, 0.3], [2.0, 3.0], [0.0, 1.0])
    res = control.simulate_closed_loop(softgrip.VirtualRig(f), control.PidController(f), ref, 0.5)
    rec = res.record
    assert (rec.fingers, rec.segments, rec.space) == (1, 2, "joint")
    assert {"truth", "tip_force"} <= set(rec.groups) and "rig_timing" not in rec.groups
    back = record.read(rec.write(tmp_path / "run.csv"))
    for name, col in rec.columns.items():
        np.testing.assert_array_equal(back.columns[name], col, err_msg=name)  # %.17g: bit for bit
    # the reference columns are the generator's at the logged times (an independent evaluation)
    qd, dqd, ddqd = ref.sample(back.t)
    np.testing.assert_allclose(back.flat("qd"), qd, rtol=0, atol=1e-15)
    np.testing.assert_allclose(back.flat("dqd"), dqd, rtol=0, atol=1e-14)
    np.testing.assert_allclose(back.flat("ddqd"), ddqd, rtol=0, atol=1e-13)
    # the result's arrays are the record's
    np.testing.assert_array_equal(res.q, back.flat("q_true"))
    np.testing.assert_array_equal(res.q_meas, back.q[:, 0, :])


def test_a_grasp_run_is_a_two_finger_record_with_its_outcome(tmp_path):
    f = softgrip.Finger.thesis()
    rig = grasp.thesis_gripper(f, f, plant="ideal")
    ctrl = grasp_control.ShapedLockedController(f, f, p_max=3.0)
    res = grasp.simulate(rig, ctrl, grasp.thesis_reference(), 0.2)
    back = record.read(res.record.write(tmp_path / "grasp.csv"))
    assert (back.fingers, back.segments, back.space) == (2, 2, "gripper")
    assert back.q.shape == (len(res.t), 2, 2)
    # finger-major: finger 2's segment 1 is column 3 of the simulator's (k, 4) arrays
    np.testing.assert_array_equal(back.q[:, 1, 0], res.q_meas[:, 2])
    np.testing.assert_array_equal(back.per_segment("q_true")[:, 0, 1], res.q[:, 1])
    assert back.outcome == {"object_enabled": res.object_enabled, "dropped": res.dropped,
                            "drop_time": res.drop_time}
    x_l, _ = grasp.thesis_reference().sample(back.t)
    np.testing.assert_allclose(np.column_stack([back.columns["xL_ref"], back.columns["yL_ref"]]), x_l, atol=1e-15)


# ---- v0 logs ------------------------------------------------------------------------------------

V0_JOINT = ("t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,qd_1,qd_2,latency_us,exec_us,frame_age_us,overrun,"
            "board_time_us,seq,ctrl_e_1")
V0_GRIPPER = ("t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,p_cmd_3,p_3,q_3,p_cmd_4,p_4,q_4,latency_us,exec_us,frame_age_us,"
              "overrun,board_time_us,seq,xL_ref,yL_ref,dxL_ref,dyL_ref,ddxL_ref,ddyL_ref,xE_ref,yE_ref,dxE_ref,"
              "dyE_ref,ddxE_ref,ddyE_ref")
V0_TIP = ("t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,latency_us,exec_us,frame_age_us,overrun,"
          "board_time_us,seq,tip_t,tip_x,tip_y,tip_valid,xd_1,xd_2")


def write_v0(path, header, rows=3):
    names = header.split(",")
    data = np.arange(rows)[:, None] + np.arange(len(names))[None, :] / 64.0  # row + column/64: exact in %.6f
    path.write_text(header + "\n" + "\n".join(",".join(f"{v:.6f}" for v in r) for r in data) + "\n")
    return {nm: data[:, j] for j, nm in enumerate(names)}


def test_a_v0_log_is_refused_with_how_to_convert_it(tmp_path):
    path = tmp_path / "old.csv"
    write_v0(path, V0_JOINT)
    with pytest.raises(RecordError, match=rf"{path}:1: a v0 log .*softgrip record convert {path} NEW.csv"):
        record.read(path)
    # the identification reader still takes it as a plain table
    assert softgrip.RigLog.read_csv(path).q.shape == (3, 2)


@pytest.mark.parametrize("header, layout", [(V0_JOINT, (1, 2, "joint")), (V0_GRIPPER, (2, 2, "gripper")),
                                            (V0_TIP, (1, 2, "tip"))])
def test_softgrip_record_convert_maps_every_v0_column(tmp_path, capsys, header, layout):
    old, new = tmp_path / "old.csv", tmp_path / "new.csv"
    v0 = write_v0(old, header)
    assert main(["record", "convert", str(old), str(new)]) == 0
    rec = record.read(new)
    assert (rec.fingers, rec.segments, rec.space) == layout
    K, n = rec.fingers, rec.segments
    for k in range(1, K + 1):
        for i in range(1, n + 1):
            for base in ("q", "p", "p_cmd"):  # v0 numbered a gripper's segments 1..4
                np.testing.assert_array_equal(rec.columns[seg_name(base, K, k, i)], v0[f"{base}_{(k - 1) * n + i}"])
    for name in ("latency_us", "seq", "board_time_us"):
        np.testing.assert_array_equal(rec.columns[name], v0[name])
    if layout[2] == "tip":
        np.testing.assert_array_equal(rec.columns["xd_y"], v0["xd_2"])
        np.testing.assert_array_equal(rec.columns["tip_valid"], v0["tip_valid"])
    if layout[2] == "gripper":
        np.testing.assert_array_equal(rec.columns["ddyE_ref"], v0["ddyE_ref"])
    if layout[2] == "joint":
        np.testing.assert_array_equal(rec.columns["ctrl_e_1"], v0["ctrl_e_1"])
    # what v0 never had is 0 and listed, and the command says so
    assert "fault" in rec.settings["v0_missing"] and not rec.columns["fault"].any()
    assert "filled with 0 (v0 had none): " in capsys.readouterr().out


def test_a_v0_column_the_record_has_no_place_for_is_refused_by_name(tmp_path):
    old = tmp_path / "old.csv"
    write_v0(old, V0_JOINT + ",mystery")
    with pytest.raises(RecordError, match=r":1:17: column 'mystery' has no place in the record"):
        record_v0.convert(old, tmp_path / "new.csv")
    assert not (tmp_path / "new.csv").exists()


# ---- bad files ----------------------------------------------------------------------------------


@pytest.fixture
def good(tmp_path):
    f = softgrip.Finger.thesis()
    res = control.simulate_closed_loop(control.IdealRig(f), control.PidController(f), references.thesis_pid(), 0.01)
    return res.record.write(tmp_path / "good.csv")


def edit(path, fn):
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(fn(lines)))
    return path


def test_a_truncated_record_names_file_and_line(good):
    text = good.read_text()
    good.write_text(text[: text.rstrip("\n").rfind(",")])  # cut inside the last row
    n_lines = len(good.read_text().splitlines())
    with pytest.raises(RecordError, match=rf"{good}:{n_lines}: truncated last line: .* and no final newline"):
        record.read(good)


@pytest.mark.parametrize("fn, message", [
    (lambda ls: [ls[0], "# fingers 1\n"] + ls[2:], r":2: malformed header line '# fingers 1'"),
    (lambda ls: [ls[0]] + [ln for ln in ls[1:] if not ln.startswith("# space")],
     r":7: the header block has no 'space' line"),
    (lambda ls: ["# softgrip record 9\n"] + ls[1:], r":1: schema version 9 is newer"),
    (lambda ls: [ln.replace("# settings = {", "# settings = {,") for ln in ls], r":6: settings: not JSON"),
    (lambda ls: [ln.replace("# units = s,rad", "# units = s,deg") for ln in ls], r":7:2: unit 'deg', the schema's is 'rad' \(column 'q_1'\)"),
    (lambda ls: [ln.replace("t,q_1,q_2,p_1", "t,q_2,q_1,p_1") for ln in ls], r":8:2: expected column 'q_1' here"),
    (lambda ls: ls[:9] + [ls[9].replace(",", ",x", 1)] + ls[10:], r":10:2: 'x[-0-9.e]+' is not a number \(column 'q_1'\)"),
])
def test_a_malformed_record_names_file_line_and_column(good, fn, message):
    with pytest.raises(RecordError, match=message):
        record.read(edit(good, fn))


def test_riglog_reads_a_record_through_the_record_reader(good):
    log = softgrip.RigLog.read_csv(good)
    assert log.record is not None and log.n == 2
    np.testing.assert_array_equal(log.q, log.record.q[:, 0, :])
    np.testing.assert_array_equal(log.qd, log.record.flat("qd"))


def test_softgrip_record_show_prints_the_layout_settings_and_units(good, capsys):
    assert main(["record", "show", str(good)]) == 0
    out = capsys.readouterr().out
    assert "1 fingers x 2 segments, space joint, groups tip_sample,truth,tip_force" in out  # IdealRig has a tip
    assert "  p_cmd_2 [bar]" in out and "  ddqd_1 [rad/s^2]" in out and "'controller': 'pid'" in out
    # and a v0 log is an error that says how to convert it (exit 2, one line)
    old = good.parent / "old.csv"
    write_v0(old, V0_JOINT)
    assert main(["record", "show", str(old)]) == 2
    assert f"softgrip record convert {old} NEW.csv" in capsys.readouterr().err


def test_the_moved_convert_says_where_it_went():
    import softgrip.rig.record as rec
    with pytest.raises(AttributeError, match=r"softgrip\.rig\.record_v0\.convert"):
        rec.convert
