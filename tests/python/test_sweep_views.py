"""A sweep's worst cases as MCAP (docs/sweep.md "Results", docs/views.md) and its table as a
DataFrame. `[study] worst_logs = N` (or `softgrip sweep --worst-logs N`) replays the N worst runs
per controller into replay-ROW/ with log.csv and log.mcap; `--replay DIR ROW --mcap` one chosen
run. Which rows are the worst is recomputed here from results.csv parsed by the csv module; the
MCAP files are read with the `mcap` package's reader, each message validated against its
channel's schema with jsonschema, every value checked against log.csv parsed by the csv module,
and the run's RMSE computed from the MCAP messages alone must be the table's."""

from __future__ import annotations

import csv
import math

import jsonschema
import numpy as np
import pytest

from softgrip.cli import main
from softgrip.study import parse_spec, results_frame, sweep
from softgrip.study.runner import local_client
from softgrip.study.worst_logs import write_worst_logs

from test_views import column_of, parse_csv, read_with_mcap_package

SPEC = """
[study]
runs = 3
seed = 11
duration = 1.0
transient = 0.5
controllers = ["adaptive", "pid"]
worst_logs = 2

[finger]
stiffness = { uniform = [0.04, 0.10] }

[rig]
time_constant = { uniform = [0.02, 0.08] }
p_max = 3.0

[controller.pid]
p_max = 3.0
"""

GRASP_SPEC = """
[study]
kind = "grasp"
runs = 2
seed = 3
duration = 0.3
plant = "ideal"
worst_logs = 1

[object]
mass = { uniform = [0.010, 0.060] }
"""


def results_csv(out):
    """results.csv by the csv module: [{column: text}]."""
    with open(out / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def mcap_columns(path, fingers=1):
    """{record column: values by row} from the MCAP file's messages (jsonschema-validated)."""
    _, msgs = read_with_mcap_package(path)
    cols, validators = {}, {}
    for topic, schema, _, msg, _, seq in msgs:
        validators.setdefault(topic, jsonschema.Draft202012Validator(schema)).validate(msg)
        if topic == "/events":
            continue
        for field, value in msg.items():
            if field == "t" and topic != "/run":
                continue
            for index, x in (enumerate(value) if isinstance(value, list) else [(None, value)]):
                cols.setdefault(column_of(topic, field, index, fingers), {})[seq] = x
    return {nm: np.array([v[r] for r in range(len(v))]) for nm, v in cols.items()}


def check_against_csv(mcap_path, csv_path):
    header, names, cols = parse_csv(csv_path)
    got = mcap_columns(mcap_path, int(header["fingers"]))
    assert sorted(got) == sorted(names)
    for nm in names:
        assert got[nm].tobytes() == cols[nm].tobytes(), nm
    return got


def test_the_worst_runs_are_written_as_mcap_and_are_the_tables_runs(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    rows = results_csv(out)
    assert len(rows) == 6
    expected = []
    for c in ("adaptive", "pid"):  # the worst by RMSE, from the CSV
        mine = sorted((k for k, r in enumerate(rows) if r["controller"] == c), key=lambda k: -float(rows[k]["rmse"]))
        expected += mine[:2]
    written = sorted(int(p.name.split("-")[1]) for p in out.glob("replay-*") if (p / "log.mcap").is_file())
    assert written == sorted(expected)
    assert f"{out}/replay-{expected[0]}/log.mcap" in capsys.readouterr().out
    for k in expected:
        got = check_against_csv(out / f"replay-{k}" / "log.mcap", out / f"replay-{k}" / "log.csv")
        late = got["t"] >= 0.5  # the study's transient
        e = np.concatenate([got[f"q_true_{i}"][late] - got[f"qd_{i}"][late] for i in (1, 2)])
        assert math.sqrt(np.mean(e ** 2)) == pytest.approx(float(rows[k]["rmse"]), rel=1e-9), k
    # one chosen run, by the CLI
    chosen = next(k for k in range(6) if k not in expected)
    assert main(["sweep", "--replay", str(out), str(chosen), "--mcap"]) == 0
    check_against_csv(out / f"replay-{chosen}" / "log.mcap", out / f"replay-{chosen}" / "log.csv")
    # a finished study: --resume runs nothing again, --worst-logs 3 replays every run of each controller
    (out / f"replay-{chosen}" / "log.mcap").unlink()
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--no-progress", "--resume",
                 "--worst-logs", "3"]) == 0
    assert sorted(int(p.parent.name.split("-")[1]) for p in out.glob("replay-*/log.mcap")) == list(range(6))
    assert results_csv(out) == rows  # the table as it was
    # the table as a DataFrame: the CSV's values, units by column
    df = results_frame(out)
    assert df.index.name == "row" and list(df.index) == list(range(6))
    assert list(df.columns) == list(rows[0])
    for nm in ("rmse", "rmse_1", "max_p_cmd", "finger.stiffness_1", "rig.time_constant_2", "rig.seed"):
        np.testing.assert_array_equal(df[nm].to_numpy(dtype=float), [float(r[nm]) for r in rows], err_msg=nm)
    assert list(df["controller"]) == [r["controller"] for r in rows]
    units = df.attrs["units"]
    assert (units["rmse"], units["max_p_cmd"], units["run_time_s"], units["finger.stiffness_1"],
            units["rig.time_constant_2"], units["rig.p_max"], units["pid.p_max"], units["rig.seed"]) == \
        ("rad", "bar", "s", "N m/rad", "s", "bar", "bar", "1")
    assert set(units) == {"row", *rows[0]}


def test_a_grasp_studys_worst_run_as_mcap(tmp_path):
    study = parse_spec(GRASP_SPEC, "g.toml")
    assert study.worst_logs == 1
    with local_client(1, threads=True) as client:
        table = sweep(study, client, out=tmp_path)
    logs = write_worst_logs(tmp_path, study, table, study.worst_logs)
    rows = results_csv(tmp_path)
    # the worst grasp: a drop first (earliest), else the largest locked RMSE
    bad = sorted(range(len(rows)), key=lambda k: (rows[k]["dropped"] != "true",
                                                  float(rows[k]["drop_time"] or "nan") if rows[k]["dropped"] == "true" else 0,
                                                  -math.hypot(float(rows[k]["rmse_locked_x"]), float(rows[k]["rmse_locked_y"]))))
    assert [w.row for w in logs] == bad[:1] and all(w.reproduced for w in logs)
    got = check_against_csv(logs[0].folder / "log.mcap", logs[0].folder / "log.csv")
    assert "object_x" in got and "normal_force_c1" in got


def test_worst_logs_below_zero_and_mcap_without_replay_are_refused(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC.replace("worst_logs = 2", "worst_logs = -1"))
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o")]) == 2
    assert f"{spec}:8: study.worst_logs: must be >= 0" in capsys.readouterr().err
    spec.write_text(SPEC)
    assert main(["sweep", str(spec), "--mcap"]) == 2
    assert "--mcap is for --replay DIR ROW" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["sweep", str(spec), "--worst-logs", "two"])
    assert "expected a number of runs >= 0" in capsys.readouterr().err
