"""MCAP and pandas views of the record (docs/views.md): every kind of run - a rig's log (the
--offline twin, written by the C++ LogWriter), a closed-loop simulation, a hand, a fingertip
run with the camera, a grasp - goes to MCAP and back with `softgrip convert`, and into a
DataFrame with `softgrip.read_log`.

The MCAP files are read with the `mcap` package's reader, not softgrip's; every message is
validated with `jsonschema` against its channel's schema, and every value is checked against
the CSV parsed by the `csv` module, at the column the convention of docs/conventions.md
section 5 gives the field (spelled out here, not taken from softgrip.rig.channels)."""

from __future__ import annotations

import csv
import json

import jsonschema
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings, strategies as st
from mcap.reader import make_reader
from mcap.writer import Writer

import softgrip
from softgrip.tip import control as cartesian
from softgrip.finger import control, references
from softgrip.hands import grasp, shaped_locked as grasp_control, hand
from softgrip.rig import record
from softgrip.cli import main
from softgrip.experiments import chapter6
from softgrip.rig.record import Record, RecordError

from rig_harness import find_apps, run_rig, write_config


# ---- runs of every kind --------------------------------------------------------------------------


def closed_loop():
    f = softgrip.Finger.thesis()
    ref = references.sinusoid([0.6, 0.5], [0.2, 0.3], [2.0, 3.0], [0.0, 1.0])
    return control.simulate_closed_loop(softgrip.VirtualRig(f), control.AdaptiveSlidingController(f), ref, 0.3)


def hand_run():
    f = softgrip.Finger.thesis()
    rig = hand.HandRig([f, f], placements=hand.opposed(1, 1, 0.12))
    c = hand.FingerwiseController([control.PidController(f), control.PidController(f)])
    return control.simulate_closed_loop(rig, c, references.sinusoid([0.6, 0.5, 0.7, 0.4], [0.2, 0.3, 0.25, 0.2], [2.0, 3.0, 2.5, 1.5]), 0.2)


def tip_run():
    f = softgrip.Finger.thesis()
    qc = np.array([0.9, 1.1])
    ref = cartesian.ellipse(np.asarray(f.tip(qc)), (0.008, 0.008))
    return cartesian.simulate(chapter6.chapter6_rig(f, 10), cartesian.CartesianAdaptiveController(f, p_max=2.0),
                              ref, 0.3, q0=qc)


def grasp_run():
    f = softgrip.Finger.thesis()
    rig = grasp.thesis_gripper(f, f, plant="ideal")
    return grasp.simulate(rig, grasp_control.ShapedLockedController(f, f, p_max=3.0), grasp.thesis_reference(), 0.1)


def rig_log(tmp_path):
    apps = find_apps()
    if apps is None:
        pytest.fail("softgrip-rig not found: build the apps (cmake --build build) or reinstall", pytrace=False)
    cfg = write_config(tmp_path, str(tmp_path / "unused-link"))
    out = run_rig(apps, cfg, "--controller", "adaptive", "--duration", "0.3", "--offline", "--log",
                  str(tmp_path / "rig.csv"))
    assert out.returncode == 0, out.stderr
    return tmp_path / "rig.csv"


RUNS = {"closed_loop": closed_loop, "hand": hand_run, "tip": tip_run, "grasp": grasp_run, "rig": rig_log}


@pytest.fixture(params=list(RUNS))
def run_csv(request, tmp_path):
    """A run's record on disk, as its writer wrote it."""
    make = RUNS[request.param]
    if request.param == "rig":
        return make(tmp_path)
    return make().to_record().write(tmp_path / f"{request.param}.csv")


# ---- the CSV, read independently -----------------------------------------------------------------


def parse_csv(path):
    """(header dict, column names, {name: float64 array}) by the csv module alone."""
    header, rows = {}, []
    with open(path, newline="") as fh:
        lines = fh.read().splitlines()
    i = 1
    while lines[i].startswith("#"):
        key, _, value = lines[i][1:].partition("=")
        header[key.strip()] = value.strip()
        i += 1
    names = next(csv.reader([lines[i]]))
    rows = [[float(x) for x in r] for r in csv.reader(lines[i + 1:])]
    data = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return header, names, {nm: data[:, j] for j, nm in enumerate(names)}


def column_of(topic, field, index, fingers):
    """The record column a message field holds, by the convention (docs/conventions.md 5,
    docs/views.md): q[i] of /finger<k> is q_<i+1> (one finger) or q_f<k>_s<i+1>; the camera tip's
    t_capture, x, y, valid, seq are tip_t, tip_x, ...; every other field is its column's name."""
    parts = topic.strip("/").split("/")
    if parts[0].startswith("finger"):
        k = int(parts[0][len("finger"):])
        base = {"t_capture": "tip_t"}.get(field, "tip_" + field) if parts[1:] == ["camera_tip"] else field
        if index is not None:
            return f"{base}_{index + 1}" if fingers == 1 else f"{base}_f{k}_s{index + 1}"
        return base if fingers == 1 else f"{base}_f{k}"
    return field


def read_with_mcap_package(path):
    """(metadata by name, [(topic, schema dict, schema name, message dict, log_time, sequence)])."""
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        msgs = []
        for schema, channel, message in reader.iter_messages():
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            msgs.append((channel.topic, json.loads(schema.data), schema.name, json.loads(message.data),
                         message.log_time, message.sequence))
    return meta, msgs


# ---- MCAP ------------------------------------------------------------------------------------


def test_every_value_of_every_run_is_in_the_mcap_file_on_a_valid_message(run_csv, tmp_path, capsys):
    mcap_path = tmp_path / "run.mcap"
    assert main(["convert", str(run_csv), str(mcap_path)]) == 0
    header, names, cols = parse_csv(run_csv)
    T, K = len(cols["t"]), int(header["fingers"])
    meta, msgs = read_with_mcap_package(mcap_path)
    validators = {}
    seen = {nm: np.full(T, np.nan) for nm in names}
    times = {}
    for topic, schema, schema_name, msg, log_time, seq in msgs:
        if topic == "/events":
            assert schema_name == "foxglove.Log"
        v = validators.setdefault(topic, jsonschema.Draft202012Validator(schema))
        v.validate(msg)  # raises naming the field
        if topic == "/events":
            continue
        assert 0 <= seq < T
        assert msg["t"] == cols["t"][seq]  # every message says its period's time
        assert log_time == round(cols["t"][seq] * 1e9)
        times.setdefault(topic, []).append(seq)
        for field, value in msg.items():
            if field == "t" and topic != "/run":
                continue
            for index, x in (enumerate(value) if isinstance(value, list) else [(None, value)]):
                nm = column_of(topic, field, index, K)
                assert nm in cols, f"{topic}.{field}[{index}] -> '{nm}', not a column of the CSV"
                assert np.isnan(seen[nm][seq]), f"{nm} row {seq} given twice"
                seen[nm][seq] = x
    for topic, seqs in times.items():
        assert sorted(seqs) == list(range(T)), f"{topic}: one message per period"
    for nm in names:  # every column, every row, bit for bit
        np.testing.assert_array_equal(seen[nm], cols[nm], err_msg=nm)
    # the run's settings and layout as metadata
    assert {k: v for k, v in meta["settings"].items()} == {
        k: v if isinstance(v, str) else json.dumps(v) for k, v in json.loads(header["settings"]).items()}
    lines = open(run_csv).read().splitlines()
    assert meta["softgrip.record"]["header"].splitlines() == lines[:lines.index(",".join(names)) + 1]


def test_mcap_converts_back_to_the_same_record(run_csv, tmp_path):
    mcap_path, back = tmp_path / "run.mcap", tmp_path / "back.csv"
    assert main(["convert", str(run_csv), str(mcap_path)]) == 0
    assert main(["convert", str(mcap_path), str(back)]) == 0
    h0, names0, c0 = parse_csv(run_csv)
    h1, names1, c1 = parse_csv(back)
    assert names1 == names0
    assert h1 == h0  # layout, units, settings, outcome
    for nm in names0:
        assert c1[nm].tobytes() == c0[nm].tobytes(), nm  # bit for bit


def faulted_tip_record():
    """A fingertip run with a controller fault in rows 100..119 (zero pressure commanded)."""
    rec = tip_run().to_record()
    rec.columns["fault"] = np.zeros(len(rec))
    rec.columns["fault"][100:120] = 1.0
    for nm in ("p_cmd_1", "p_cmd_2"):
        rec.columns[nm] = rec.columns[nm].copy()
        rec.columns[nm][100:120] = 0.0
    return rec


def test_faults_vents_and_camera_dropouts_are_log_events_at_their_rows(tmp_path):
    rec = faulted_tip_record()
    T = len(rec)
    path = rec.write(tmp_path / "fault.csv")
    assert main(["convert", str(path), str(tmp_path / "fault.mcap")]) == 0
    _, _, cols = parse_csv(path)
    _, msgs = read_with_mcap_package(tmp_path / "fault.mcap")
    ev = [(m["timestamp"]["sec"] * 10**9 + m["timestamp"]["nsec"], m["name"], m["level"], m["message"])
          for topic, _, _, m, _, _ in msgs if topic == "/events"]
    ns = lambda r: round(cols["t"][r] * 1e9)  # noqa: E731
    faults = [e for e in ev if e[1] == "fault"]
    assert [(e[0], e[2]) for e in faults] == [(ns(100), 4), (ns(120), 2)]
    assert "non-finite measurement" in faults[0][3]
    p_cmd = np.column_stack([cols["p_cmd_1"], cols["p_cmd_2"]])
    vent_rows = [r for r in range(1, T) if (p_cmd[r] == 0).all() and (p_cmd[r - 1] > 0).any()]
    assert 100 in vent_rows
    assert [e[0] for e in ev if e[1] == "vent"] == [ns(r) for r in vent_rows]
    valid = cols["tip_valid"] != 0
    lost = [r for r in range(1, T) if valid[r - 1] and not valid[r]]
    assert [e[0] for e in ev if e[1] == "camera" and "lost" in e[3]] == [ns(r) for r in lost]
    assert ev[-1][1] == "end" and ev[-1][0] == ns(T - 1)


def random_record(K, n, space, groups, n_signals, T, seed):
    cols = record.columns(K, n, space, groups, [f"s{j}" for j in range(n_signals)])
    rng = np.random.default_rng(seed)
    data = rng.standard_normal((T, len(cols))) * 10.0 ** rng.integers(-300, 300, (T, len(cols)))
    data[:, 0] = np.cumsum(rng.uniform(1e-4, 1.0, T))
    data[::3, -1] = -0.0
    data[:, [nm for nm, _ in cols].index("fault")] = rng.integers(0, 4, T)  # a ControllerFault code
    return Record({nm: data[:, j] for j, (nm, _) in enumerate(cols)}, dict(cols), K, n, space,
                  tuple(g for g in record.GROUPS if g in groups), {"seed": seed, "nested": {"a": [1, 2]}})


@settings(max_examples=40, deadline=None)
@given(layout=st.sampled_from([(1, 2, "joint"), (3, 1, "joint"), (1, 3, "tip"), (2, 2, "gripper"), (2, 4, "none")]),
       groups=st.lists(st.sampled_from(record.GROUPS), unique=True), n_signals=st.integers(0, 3),
       T=st.integers(0, 6), seed=st.integers(0, 2**32 - 1))
def test_any_record_round_trips_through_mcap_bit_for_bit(tmp_path_factory, layout, groups, n_signals, T, seed):
    from softgrip.rig.mcap_log import read_mcap

    rec = random_record(*layout, groups, n_signals, T, seed)
    path = tmp_path_factory.mktemp("mcap") / "r.mcap"
    back = read_mcap(rec.write_mcap(path))
    assert (back.fingers, back.segments, back.space, back.groups, back.settings) == \
        (rec.fingers, rec.segments, rec.space, rec.groups, rec.settings)
    assert list(back.columns) == list(rec.columns) and back.units == rec.units
    for nm, col in rec.columns.items():
        assert back.columns[nm].tobytes() == col.tobytes(), nm  # -0.0 and 1e-300 included


def test_an_mcap_file_that_is_not_a_record_is_refused_saying_so(tmp_path, capsys):
    foreign = tmp_path / "foreign.mcap"
    with open(foreign, "wb") as fh:
        w = Writer(fh)
        w.start()
        sid = w.register_schema("x", "jsonschema", b"{}")
        ch = w.register_channel("/x", "json", sid)
        w.add_message(ch, log_time=0, publish_time=0, data=b"{}")
        w.finish()
    assert main(["convert", str(foreign), str(tmp_path / "out.csv")]) == 2
    assert "without the 'softgrip.record' metadata" in capsys.readouterr().err
    assert not (tmp_path / "out.csv").exists()
    good = closed_loop().to_record().write_mcap(tmp_path / "good.mcap")
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    assert main(["convert", str(cut), str(tmp_path / "out.csv")]) == 2
    assert "cut.mcap" in capsys.readouterr().err
    assert main(["convert", str(good), str(tmp_path / "out.parquet")]) == 2
    assert "unknown format '.parquet'" in capsys.readouterr().err


# ---- pandas ----------------------------------------------------------------------------------------


def test_read_log_gives_the_same_frame_for_csv_and_mcap_with_units_in_attrs(run_csv, tmp_path):
    mcap_path = tmp_path / "run.mcap"
    assert main(["convert", str(run_csv), str(mcap_path)]) == 0
    header, names, cols = parse_csv(run_csv)
    a, b = softgrip.read_log(run_csv), softgrip.read_log(mcap_path)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert (a.attrs.pop("source"), b.attrs.pop("source")) == (str(run_csv), str(mcap_path))
    assert a.attrs == b.attrs
    assert a.index.name == "t" and list(a.columns) == names[1:]
    np.testing.assert_array_equal(a.index.to_numpy(), cols["t"])
    for nm in names[1:]:
        assert a[nm].to_numpy().tobytes() == cols[nm].tobytes(), nm
    assert a.attrs["units"] == dict(zip(names, header["units"].split(",")))
    assert a.attrs["settings"] == json.loads(header["settings"])
    assert (a.attrs["fingers"], a.attrs["segments"], a.attrs["space"]) == \
        (int(header["fingers"]), int(header["segments"]), header["space"])


@pytest.mark.parametrize("make", [closed_loop, tip_run, grasp_run])
def test_a_result_converts_to_the_frame_of_its_record(make, tmp_path):
    from softgrip.rig.dataframe import from_dataframe

    res = make()
    df = res.to_dataframe()
    path = res.to_record().write(tmp_path / "r.csv")
    _, names, cols = parse_csv(path)
    assert list(df.columns) == names[1:]
    for nm in names:
        got = df.index.to_numpy() if nm == "t" else df[nm].to_numpy()
        assert got.tobytes() == cols[nm].tobytes(), nm
    back = from_dataframe(df)  # and back to the record
    for nm in names:
        assert back.columns[nm].tobytes() == cols[nm].tobytes(), nm


def test_a_rig_log_converts_to_a_frame_through_its_record(tmp_path):
    path = rig_log(tmp_path)
    log = softgrip.RigLog.read_csv(path)
    pd.testing.assert_frame_equal(log.to_dataframe(), softgrip.read_log(path), check_exact=True)
    with pytest.raises(TypeError, match="carries no record"):
        softgrip.RigLog.from_arrays(t=np.arange(3) * 1e-3, p=np.ones((3, 2)), q=np.zeros((3, 2))).to_dataframe()
    with pytest.raises(RecordError, match="missing.csv"):
        softgrip.read_log(tmp_path / "missing.csv")


# ---- the view's figure -------------------------------------------------------------------------------


def test_the_view_draws_the_records_columns_and_marks_its_fault(tmp_path, capsys):
    from softgrip.rig.live_view import RunView

    path = faulted_tip_record().write(tmp_path / "fault.csv")
    _, names, cols = parse_csv(path)
    view = RunView()
    view.show(record.read(path))
    for nm in ("q_1", "q_2", "p_1", "p_cmd_2"):
        np.testing.assert_array_equal(view.lines[nm].get_ydata(), cols[nm], err_msg=nm)
        np.testing.assert_array_equal(view.lines[nm].get_xdata(), cols["t"], err_msg=nm)
    np.testing.assert_array_equal(view.lines["tip_f1"].get_xdata(), cols["x_tip"])  # a simulation's true tip
    np.testing.assert_array_equal(view.lines["xd"].get_ydata(), cols["xd_y"])
    marks = [(e.name, e.t) for e in view.markers]
    assert ("fault", cols["t"][100]) in marks and ("fault", cols["t"][120]) in marks
    assert ("vent", cols["t"][100]) in marks
    # the last window only
    view.show(record.read(path), window=0.1)
    t = view.lines["q_1"].get_xdata()
    assert t[-1] == cols["t"][-1] and t[0] >= cols["t"][-1] - 0.1 and t.size < len(cols["t"])
    assert main(["view", str(path), "--png", str(tmp_path / "v.png")]) == 0
    assert (tmp_path / "v.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ---- the live feed's datagrams, packed here by the layout docs/views.md gives -----------------------


def datagram(kind, run_id, body):
    import struct

    return struct.pack("<4sBBHI", b"SGRL", 1, kind, 0, run_id) + body


def rows_datagram(run_id, first, data):
    import struct

    return datagram(2, run_id, struct.pack("<QII", first, data.shape[0], data.shape[1]) + data.astype("<f8").tobytes())


def test_the_feed_receiver_decodes_rows_by_index_and_refuses_what_is_not_the_feed():
    from softgrip.rig.live_feed import FeedReceiver

    rec = closed_loop().to_record()
    data = np.column_stack(list(rec.columns.values()))
    with FeedReceiver("127.0.0.1:0") as rx:
        rx.feed(rows_datagram(7, 0, data[0:3]))  # rows before the header are kept
        rx.feed(datagram(1, 7, rec.header().encode()))
        rx.feed(rows_datagram(7, 5, data[5:9]))  # a gap: rows 3, 4 lost
        for bad in (b"SGRL", datagram(9, 7, b""), b"XXXX" + datagram(2, 7, b"")[4:],
                    rows_datagram(7, 9, data[9:10, :-1]),  # a row one column short
                    datagram(2, 7, b"\0" * 5)):
            rx.feed(bad)
        assert rx.malformed == 5
        got = rx.to_record()
        assert list(got.columns) == list(rec.columns) and got.units == rec.units
        np.testing.assert_array_equal(rx.indices(), [0, 1, 2, 5, 6, 7, 8])
        np.testing.assert_array_equal(np.column_stack(list(got.columns.values())), data[[0, 1, 2, 5, 6, 7, 8]])
        rx.feed(datagram(1, 8, rec.header().encode()))  # a new run starts over
        assert rx.to_record() is not None and len(rx.to_record()) == 0


def test_record_show_prints_the_same_for_the_csv_and_its_mcap(tmp_path, capsys):
    path = closed_loop().to_record().write(tmp_path / "r.csv")
    assert main(["convert", str(path), str(tmp_path / "r.mcap")]) == 0
    capsys.readouterr()
    assert main(["record", "show", str(path)]) == 0
    from_csv = capsys.readouterr().out
    assert main(["record", "show", str(tmp_path / "r.mcap")]) == 0
    assert capsys.readouterr().out == from_csv and "q_1 [rad]" in from_csv


def test_a_camera_that_goes_silent_is_marked_where_the_silence_passes_100_ms_and_where_it_ends(tmp_path):
    rec = tip_run().to_record()
    T = len(rec)
    changes = [r for r in range(17, T, 17) if not 51 < r < 250] + [250]  # new samples; none in 52..249
    seq = np.zeros(T)
    for r in sorted(changes):
        seq[r:] += 1
    rec.columns["tip_seq"] = seq
    rec.columns["tip_valid"] = np.ones(T)
    path = rec.write(tmp_path / "silent.csv")
    assert main(["convert", str(path), str(tmp_path / "silent.mcap")]) == 0
    _, _, cols = parse_csv(path)
    _, msgs = read_with_mcap_package(tmp_path / "silent.mcap")
    camera = [(m["timestamp"]["sec"] * 10**9 + m["timestamp"]["nsec"], m["message"])
              for topic, _, _, m, _, _ in msgs if topic == "/events" and m["name"] == "camera"]
    t = cols["t"]
    silent_from = int(np.argmax(t - t[51] >= 0.1))  # the first row 100 ms after the last new sample
    assert camera == [(round(t[silent_from] * 1e9), "finger 1: no new camera tip for 100 ms"),
                      (round(t[250] * 1e9), f"finger 1: camera tip again after {1e3 * (t[250] - t[51]):.0f} ms")]
