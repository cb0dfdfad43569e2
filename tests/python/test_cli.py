"""The softgrip command line: the rig -> identify -> validate chain, bad logs refused with
file/line/column and nothing written, reproduce's report and its not-implemented lines."""

import json

import pytest

from softgrip import cli
from softgrip.experiments import CHAPTERS


@pytest.fixture(scope="module")
def ramp_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("logs") / "ramp.csv"
    assert cli.main(["rig-sim", "--protocol", "ramp", "--out", str(path), "--seed", "2"]) == 0
    return path


def test_rig_sim_identify_validate_chain(ramp_log, tmp_path, capsys):
    out = tmp_path / "params.json"
    fig = tmp_path / "id.png"
    assert cli.main(["identify", str(ramp_log), "--out", str(out), "--plot", str(fig)]) == 0
    text = capsys.readouterr().out
    assert "K_1" in text and "condition number" in text and "D_1 is poorly excited" in text
    params = json.loads(out.read_text())
    assert params["stiffness"][0] == pytest.approx(0.068, rel=0.05)
    assert fig.stat().st_size > 10_000
    assert cli.main(["validate", str(ramp_log), "--params", str(out)]) == 0
    assert "0.1278" in capsys.readouterr().out  # Table 3.4 printed beside ours


def test_known_parameters_file_supplies_lengths_and_masses(ramp_log, tmp_path, capsys):
    known = tmp_path / "known.json"
    known.write_text(json.dumps({"lengths": [0.067, 0.077], "masses": [0.020, 0.0251]}))
    assert cli.main(["identify", str(ramp_log), "--params", str(known), "--no-refine"]) == 0
    assert "equation-error" in capsys.readouterr().out


@pytest.mark.parametrize("edit,message", [
    (lambda lines: [lines[0].replace(",q_2", "")] + [",".join(l.split(",")[:-1]) for l in lines[1:]],
     ":1: missing column 'q_2'"),
    (lambda lines: lines[:3] + [lines[3].replace(lines[3].split(",")[3], "x1", 1)] + lines[4:],
     ":4:4: 'x1' is not a number (column 'q_1')"),
    (lambda lines: lines[:-1] + [lines[-1][:5]], "truncated last line"),
    (lambda lines: lines[:5] + [lines[3]] + lines[6:], ":6:1: time does not increase"),
    (lambda lines: lines[:7] + [",".join(["nan"] * 7)] + lines[8:], ":8:1: NaN value"),
])
def test_bad_logs_are_refused_naming_file_line_column_and_nothing_is_written(
        ramp_log, tmp_path, capsys, edit, message):
    # the ramp as a plain table (a bare header row t,p_cmd_1,p_1,q_1,...: identification's own
    # format; a record's header block is checked by tests/python/test_record.py)
    from softgrip.rig.log import RigLog

    full = RigLog.read_csv(ramp_log)
    plain = RigLog.from_arrays(t=full.t, p_cmd=full.p_cmd, p=full.p, q=full.q).write_csv(tmp_path / "plain.csv")
    lines = plain.read_text().splitlines()[:400]
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(edit(lines)) + ("\n" if "truncated" not in message else ""))
    out = tmp_path / "params.json"
    assert cli.main(["identify", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "softgrip identify: error:" in err and str(bad) in err and message in err, err
    assert not out.exists()


def test_rig_sim_refuses_unknown_config_keys(tmp_path, capsys):
    cfg = tmp_path / "rig.json"
    cfg.write_text(json.dumps({"flex_noise": 0.001, "pmax": 3}))
    assert cli.main(["rig-sim", "--out", str(tmp_path / "x.csv"), "--config", str(cfg)]) == 2
    assert "unknown key 'pmax'" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()


def test_reproduce_writes_chapter_4_and_a_line_for_missing_chapters(tmp_path, monkeypatch):
    monkeypatch.setitem(CHAPTERS, 99, "softgrip.experiments.chapter99_not_written")
    assert cli.main(["reproduce", "--out", str(tmp_path), "--quick", "--no-progress", "4", "99"]) == 0
    report = (tmp_path / "report.md").read_text()
    assert "| 99 | not implemented yet |" in report
    assert "8/8 checks passed" in report
    assert "0.0474" in report and "0.068" in report  # Tables 3.4 and 3.2 beside ours
    assert (tmp_path / "chapter4" / "identified_parameters.csv").exists()
    assert (tmp_path / "chapter4" / "validation_rmse.csv").exists()
    assert (tmp_path / "chapter4" / "fig_3_11_to_3_13_validation.png").exists()


def test_subcommands_can_come_from_other_modules(monkeypatch):
    import sys
    import types

    mod = types.ModuleType("softgrip_fake_cmd")

    def register(sub):
        p = sub.add_parser("hello")
        p.set_defaults(func=lambda args: 7)

    mod.register = register
    monkeypatch.setitem(sys.modules, "softgrip_fake_cmd", mod)
    monkeypatch.setattr(cli, "COMMANDS", {**cli.COMMANDS, "hello": "softgrip_fake_cmd"})
    assert cli.main(["hello"]) == 7


def test_identify_reads_a_log_with_only_t_p_q(ramp_log, tmp_path, capsys):
    from softgrip.rig.log import RigLog

    full = RigLog.read_csv(ramp_log)
    slim = RigLog.from_arrays(t=full.t, p=full.p, q=full.q)
    path = slim.write_csv(tmp_path / "slim.csv")
    assert path.read_text().splitlines()[0] == "t,p_1,q_1,p_2,q_2"
    assert cli.main(["identify", str(path), "--no-refine"]) == 0
    assert "K_2" in capsys.readouterr().out


def test_rig_executables_are_on_the_path_after_install():
    import shutil
    import subprocess

    for name in ("softgrip-rig", "softgrip-virtual-rig"):
        exe = shutil.which(name)
        assert exe is not None, f"{name} is not on PATH"
        run = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=30)
        assert run.returncode == 0, run.stderr
        assert "--config" in run.stdout + run.stderr


@pytest.mark.parametrize("flags,message", [
    (["--sensor-order", "5"], "argument --sensor-order: 5 is outside [1, 4]"),
    (["--sensor-order", "two"], "argument --sensor-order: 'two' is not an integer"),
    (["--sensor-cutoff", "-10"], "argument --sensor-cutoff: -10 Hz is outside"),
    (["--sensor-delay", "0.5"], "argument --sensor-delay: 0.5 s is outside [0.0, 0.1]"),
    (["--sensor-family", "cheby"], "argument --sensor-family: invalid choice: 'cheby'"),
])
def test_identify_refuses_bad_sensor_chain_flags_naming_them(ramp_log, flags, message, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["identify", str(ramp_log)] + flags)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_estimating_the_chain_needs_the_refinement(ramp_log, capsys):
    assert cli.main(["identify", str(ramp_log), "--no-refine", "--estimate-sensor"]) == 2
    assert "needs the output-error refinement" in capsys.readouterr().err


def test_identify_with_a_given_chain_stores_it_and_validate_uses_it(tmp_path, capsys):
    """A log made with a 2-section 20 Hz chain and 2 ms delay, identified with that chain
    given: printed, stored in the parameter file, reused by validate."""
    log = tmp_path / "ms.csv"
    cfg = tmp_path / "rig.json"
    cfg.write_text(json.dumps({"flex_order": 2, "flex_cutoff": 20.0, "flex_delay": 0.002}))
    assert cli.main(["rig-sim", "--protocol", "multisine", "--duration", "10", "--out", str(log),
                     "--config", str(cfg)]) == 0
    out = tmp_path / "p.json"
    assert cli.main(["identify", str(log), "--sensor-order", "2", "--sensor-cutoff", "20",
                     "--sensor-delay", "0.002", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "sensor chain (given): rc order 2 at 20 Hz, delay 2 ms" in text
    assert "timing check" in text and "-> ok" in text
    stored = json.loads(out.read_text())["identification"]["sensor"]
    assert stored["order"] == 2 and stored["delay"] == 0.002 and stored["estimated"] is False
    assert cli.main(["validate", str(log), "--params", str(out)]) == 0
    assert "sensor chain from" in capsys.readouterr().out


def test_identify_estimates_an_unknown_chain_and_prints_it_with_errors(tmp_path, capsys):
    log = tmp_path / "ms.csv"
    cfg = tmp_path / "rig.json"
    cfg.write_text(json.dumps({"flex_order": 2, "flex_cutoff": 20.0, "flex_delay": 0.002}))
    assert cli.main(["rig-sim", "--protocol", "multisine", "--duration", "10", "--out", str(log),
                     "--config", str(cfg), "--seed", "3"]) == 0
    out = tmp_path / "p.json"
    assert cli.main(["identify", str(log), "--estimate-sensor", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "sensor chain (estimated)" in text and "delay std error" in text
    assert "candidates compared" in text
    ident = json.loads(out.read_text())["identification"]
    assert ident["sensor"]["estimated"] is True and ident["sensor"]["std_errors"]["delay"] > 0
    # the truth: two 20 Hz sections (2 x 7.5 ms at 1 kHz) and 2 ms, within 1 ms
    from softgrip.finger.sensor import SensorChain

    keys = ("family", "order", "cutoff", "delay")
    est = SensorChain(**{k: ident["sensor"][k] for k in keys})
    true = SensorChain(order=2, cutoff=20.0, delay=0.002)
    assert abs(est.group_delay(1e-3) - true.group_delay(1e-3)) < 1e-3
