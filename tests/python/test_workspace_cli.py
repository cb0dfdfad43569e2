"""``softgrip workspace`` end to end as a subprocess on real files: the thesis path's report,
a reference CSV in mm, the JSON summary, and bad input refused with file:line:column, exit 2."""

import json
import subprocess
import sys

import numpy as np
import pytest

import planar_finger as pf
import softgrip


def _run(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "softgrip.cli", "workspace", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def test_thesis_path_is_reported_out_of_reach_with_intervals_and_a_nearest_path(tmp_path):
    out, fig = tmp_path / "w.json", tmp_path / "w.png"
    run = _run("--thesis", "6", "--samples", "40", "--out", out, "--plot", fig)
    assert run.returncode == 0, run.stderr
    assert "leaves the static workspace" in run.stdout and "nearest reachable path" in run.stdout
    s = json.loads(out.read_text())
    assert s["check"]["max_distance_m"] > 0.01 and len(s["check"]["intervals"]) >= 1
    e = s["nearest_reachable_path"]["ellipse"]
    assert e["phase_rad"] == 1.57 and e["period_s"] == pytest.approx(2 * np.pi)
    assert 0 < s["nearest_reachable_path"]["scale"] < 1
    assert fig.stat().st_size > 10_000


def test_reference_in_mm_inside_reach_checks_clean(tmp_path):
    # tips of the thesis finger at statically reachable angles, written in mm
    f = softgrip.Finger.thesis()
    from softgrip.tip.inverse_kinematics import static_angles

    qs = [static_angles(f, [1.2 + 0.2 * np.sin(a), 1.0 + 0.3 * np.cos(a)]) for a in np.linspace(0, 3, 12)]
    z = pf.tip(np.asarray(f.lengths), np.array(qs))
    ref = tmp_path / "ref.csv"
    ref.write_text("t,x_mm,y_mm\n" + "".join(f"{0.1 * k},{1e3 * float(v.real)!r},{1e3 * float(v.imag)!r}\n"
                                             for k, v in enumerate(z)))
    run = _run("--check", ref, "--out", tmp_path / "w.json")
    assert run.returncode == 0, run.stderr
    assert "inside the static workspace everywhere" in run.stdout
    assert json.loads((tmp_path / "w.json").read_text())["check"]["intervals"] == []


@pytest.mark.parametrize("content,message", [
    (None, "cannot read"),
    ("t,x,z\n0,0.1,0.1\n", ":1: missing columns: expected x, y [m] or x_mm, y_mm [mm]"),
    ("t,x,y\n0,0.1,0.1\n1,nan,0.1\n", ":3:2: NaN value"),
    ("t,x,y\n0,0.1,0.1\n0,0.1,0.1\n", ":3:1: time does not increase"),
    ("t,x,y\n0,0.1,0.1\n1,0.1", ":3: truncated last line"),
    ("t,x,y\n0,0.1,abc\n", ":2:3: 'abc' is not a number (column 'y')"),
])
def test_bad_reference_is_refused_with_file_line_column(tmp_path, content, message):
    ref = tmp_path / "ref.csv"
    if content is not None:
        ref.write_text(content)
    out = tmp_path / "w.json"
    run = _run("--check", ref, "--out", out, timeout=60)
    assert run.returncode == 2
    assert "softgrip workspace: error:" in run.stderr and str(ref) in run.stderr and message in run.stderr, run.stderr
    assert not out.exists()


def test_bad_options_exit_2(tmp_path):
    assert _run("--p-max", "-1", timeout=60).returncode == 2
    params = tmp_path / "p.json"
    params.write_text("{\"lengths\": [0.1]")
    run = _run("--params", params, timeout=60)
    assert run.returncode == 2 and f"{params}:1:" in run.stderr
