"""``softgrip identify-compliance`` end to end as a subprocess on a real file written from the
independent generator, and bad files refused with file:line:column, exit 2, nothing written."""

import json
import subprocess
import sys

import numpy as np
import pytest

import compliance_generator as gen
import softgrip

TRUE_C = np.array([2.0, 1.5])


def _run(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "softgrip.cli", "identify-compliance", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    rng = np.random.default_rng(11)
    L = np.asarray(softgrip.Finger.thesis().lengths)
    d = gen.experiment(rng, L, TRUE_C)
    path = tmp_path_factory.mktemp("compliance") / "cell.csv"
    rows = ["t,q_1,q_2,p_1,p_2,fx,fy,x_tip,y_tip"]
    for k in range(len(d["q"])):
        vals = [k * 2.0, *d["q"][k], 1.0, 1.0, *d["force"][k], *d["tip"][k]]
        rows.append(",".join(repr(float(v)) for v in vals))
    path.write_text("\n".join(rows) + "\n")
    return path


def test_cli_recovers_the_compliance_and_writes_result_and_plot(log, tmp_path):
    out, fig = tmp_path / "c.json", tmp_path / "c.png"
    run = _run(log, "--out", out, "--plot", fig)
    assert run.returncode == 0, run.stderr
    assert "junction 1" in run.stdout and "rigid PCC" in run.stdout and "[mm RMS]" in run.stdout
    r = json.loads(out.read_text())
    z = (np.array(r["compliance"]) - TRUE_C) / np.array(r["std_error"])
    assert np.all(np.abs(z) < 4), z
    assert r["residual_rms_m"] < 1.5 * gen.CAMERA_NOISE < r["rigid_residual_rms_m"]
    assert fig.stat().st_size > 10_000


@pytest.mark.parametrize("edit,message", [
    (lambda ls: [ls[0].replace(",fy", "")] + [",".join(l.split(",")[:6] + l.split(",")[7:]) for l in ls[1:]],
     ":1: missing column 'fy'"),
    (lambda ls: ls[:-1] + [ls[-1][:8]], "truncated last line"),
    (lambda ls: ls[:4] + [",".join(ls[4].split(",")[:7] + ["nan"] + ls[4].split(",")[8:])] + ls[5:],
     ":5:8: NaN value"),
    (lambda ls: ls[:3] + [ls[2]] + ls[4:], ":4:1: time does not increase"),
])
def test_bad_files_are_refused_with_file_line_column(log, tmp_path, edit, message):
    lines = log.read_text().splitlines()
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(edit(lines)) + ("" if "truncated" in message else "\n"))
    out = tmp_path / "c.json"
    run = _run(bad, "--out", out)
    assert run.returncode == 2
    assert "softgrip identify-compliance: error:" in run.stderr and str(bad) in run.stderr
    assert message in run.stderr, run.stderr
    assert not out.exists()


def test_missing_file_and_wrong_segment_count_exit_2(tmp_path, log):
    run = _run(tmp_path / "nope.csv")
    assert run.returncode == 2 and "cannot read" in run.stderr
    params = tmp_path / "p.json"
    params.write_text(json.dumps({"lengths": [0.05, 0.05, 0.05], "masses": [0.01, 0.01, 0.01]}))
    run = _run(log, "--params", params)
    assert run.returncode == 2 and "3 segments" in run.stderr, run.stderr
