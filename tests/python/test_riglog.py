"""RigLog CSV: round trip, and every kind of bad file refused with file, line and column."""

import numpy as np
import pytest

from softgrip.rig.log import RigLog, RigLogError

HEADER = "t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2"


def write(tmp_path, text, name="log.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def good_rows(k=5):
    return "\n".join(f"{0.001 * i:.3f},1,1.0,0.{i},1,0.9,0.{i}" for i in range(k))


def test_write_then_read_gives_the_same_columns_and_keeps_extra_ones(tmp_path):
    rng = np.random.default_rng(0)
    t = np.arange(50) * 1e-3
    log = RigLog.from_arrays(t=t, p_cmd=rng.random((50, 2)), p=rng.random((50, 2)),
                             q=rng.normal(size=(50, 2)), x_tip=rng.random(50), mode=np.ones(50))
    path = log.write_csv(tmp_path / "a.csv")
    back = RigLog.read_csv(path)
    assert list(back.columns) == list(log.columns)
    for name in log.columns:
        np.testing.assert_allclose(back.columns[name], log.columns[name], rtol=1e-9, atol=0)
    assert back.n == 2 and back.p.shape == (50, 2)
    assert back.dt == pytest.approx(1e-3)


def test_a_log_with_only_t_p_q_is_enough(tmp_path):
    path = write(tmp_path, "t,p_1,q_1\n0,0.3,0.1\n0.001,0.3,0.1\n")
    log = RigLog.read_csv(path)
    assert log.n == 1 and log.p_cmd is None


def test_missing_column_is_named_with_the_file_and_header_line(tmp_path):
    path = write(tmp_path, "t,p_1,q_1,p_2\n0,1,1,1\n")
    with pytest.raises(RigLogError, match=r"log\.csv:1: missing column 'q_2'"):
        RigLog.read_csv(path)


def test_non_numeric_cell_is_located_by_line_and_column(tmp_path):
    rows = good_rows().splitlines()
    rows[2] = rows[2].replace("0.9", "abc")
    path = write(tmp_path, HEADER + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(RigLogError) as err:
        RigLog.read_csv(path)
    assert err.value.line == 4 and err.value.column == 6 and err.value.name == "p_2"
    assert "log.csv:4:6: 'abc' is not a number (column 'p_2')" in str(err.value)


def test_time_that_does_not_increase_is_refused(tmp_path):
    rows = good_rows().splitlines()
    rows[3] = rows[3].replace("0.003", "0.001", 1)
    path = write(tmp_path, HEADER + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(RigLogError, match=r"log\.csv:5:1: time does not increase"):
        RigLog.read_csv(path)


def test_truncated_last_line_is_reported_as_such(tmp_path):
    path = write(tmp_path, HEADER + "\n" + good_rows() + "\n0.005,1,1.0")
    with pytest.raises(RigLogError, match=r"log\.csv:7: truncated last line: 3 of 7 fields"):
        RigLog.read_csv(path)


def test_nan_row_is_reported_never_used(tmp_path):
    rows = good_rows().splitlines()
    rows[1] = "0.001,nan,nan,nan,nan,nan,nan"
    path = write(tmp_path, HEADER + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(RigLogError, match=r"log\.csv:3:2: NaN value"):
        RigLog.read_csv(path)


def test_empty_cell_and_short_middle_row_are_refused(tmp_path):
    rows = good_rows().splitlines()
    rows[1] = "0.001,1,,0.1,1,0.9,0.1"
    with pytest.raises(RigLogError, match=r":3:3: empty cell \(column 'p_1'\)"):
        RigLog.read_csv(write(tmp_path, HEADER + "\n" + "\n".join(rows) + "\n"))
    rows = good_rows().splitlines()
    rows[1] = "0.001,1,1"
    with pytest.raises(RigLogError, match=r":3: 3 fields, expected 7"):
        RigLog.read_csv(write(tmp_path, HEADER + "\n" + "\n".join(rows) + "\n", "b.csv"))


def test_empty_and_header_only_files_are_refused(tmp_path):
    with pytest.raises(RigLogError, match="empty file"):
        RigLog.read_csv(write(tmp_path, ""))
    with pytest.raises(RigLogError, match="no data rows"):
        RigLog.read_csv(write(tmp_path, HEADER + "\n", "h.csv"))


def test_missing_file_names_the_path(tmp_path):
    with pytest.raises(RigLogError, match="nope.csv: cannot read"):
        RigLog.read_csv(tmp_path / "nope.csv")


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    log = RigLog.from_arrays(t=[0.0, 0.001], p=[[1.0], [1.0]], q=[[0.0], [0.1]])
    import softgrip.rig.log as rl

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(rl.os, "replace", boom)
    with pytest.raises(OSError):
        log.write_csv(tmp_path / "x.csv")
    assert list(tmp_path.iterdir()) == []
