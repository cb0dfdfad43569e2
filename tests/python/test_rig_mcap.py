"""Rig and virtual-rig runs written as MCAP (docs/views.md, docs/rig.md "The log"): the
`softgrip-rig` entry point with `--mcap OUT.mcap` runs the executable as its child and converts
the run's CSV record after the child has exited (softgrip.rig.mcap_wrapper; the rig's own process, and
so its control thread, never does), and `softgrip rig-sim --out run.mcap` writes a Python
virtual-rig run as MCAP directly. Every MCAP file is read with the `mcap` package's reader, each
message validated against its channel's schema with jsonschema, every value checked against
the CSV parsed by the csv module (test_sweep_views.check_against_csv)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

from softgrip.apps import BIN
from softgrip.cli import main
from softgrip.rig.mcap_wrapper import EXIT_MCAP_FAILED, split_mcap

from rig_harness import VirtualRig, write_config
from test_sweep_views import check_against_csv
from test_views import parse_csv, read_with_mcap_package

SHIM = [sys.executable, "-c", "from softgrip.apps import rig_main; rig_main()"]


def shim(*args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([*SHIM, *args], capture_output=True, text=True, timeout=120, **kw)


def test_an_offline_run_with_mcap_is_its_record(tmp_path):
    cfg = write_config(tmp_path, str(tmp_path / "unused-link"))
    csv_path, mcap_path = tmp_path / "run.csv", tmp_path / "run.mcap"
    out = shim("--config", str(cfg), "--controller", "adaptive", "--duration", "0.3", "--offline",
               "--log", str(csv_path), "--mcap", str(mcap_path))
    assert out.returncode == 0, out.stderr
    assert f"{mcap_path}: the record of {csv_path} as MCAP (300 periods)" in out.stdout
    got = check_against_csv(mcap_path, csv_path)
    assert len(got["t"]) == 300


def lines_of(path):
    try:
        return sum(1 for line in open(path) if line[:1].isdigit())
    except OSError:
        return 0


def test_a_live_run_on_the_virtual_rig_stopped_by_sigterm_converts_after_the_rig_exits(tmp_path):
    link = tmp_path / "vrig"
    cfg = write_config(tmp_path, str(link))
    mcap_path = tmp_path / "live.mcap"
    csv_path = tmp_path / "live.csv"  # no --log: the record goes beside the MCAP
    with VirtualRig(BIN, cfg, link):
        proc = subprocess.Popen([*SHIM, "--config", str(cfg), "--controller", "adaptive", "--duration", "60",
                                 "--mcap", str(mcap_path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.monotonic() + 60  # a guard against a hang, not a bound on speed
            while lines_of(csv_path) < 300 and proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.05)
            assert proc.poll() is None and not mcap_path.exists()  # running, nothing converted yet
            proc.send_signal(signal.SIGTERM)  # to the entry point: passed on to the rig
            stdout, stderr = proc.communicate(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert proc.returncode == 0, stderr
    assert "periods run" in stdout and f"{mcap_path}: the record of {csv_path} as MCAP" in stdout
    assert stdout.index("periods run") < stdout.index(str(mcap_path))  # the rig's summary, then the MCAP
    got = check_against_csv(mcap_path, csv_path)  # every row the rig wrote, to its last
    assert len(got["t"]) >= 300 and got["latency_us"].size == len(got["t"])
    _, msgs = read_with_mcap_package(mcap_path)
    events = [(m["name"], m["message"]) for topic, _, _, m, _, _ in msgs if topic == "/events"]
    assert events[-1] == ("end", "run ends; softgrip-rig vents every chamber on every exit")  # after the last row


def test_the_rigs_exit_code_passes_through_and_no_log_means_no_mcap(tmp_path):
    cfg = write_config(tmp_path, str(tmp_path / "unused-link"))
    out = shim("--config", str(cfg), "--controller", "no-such", "--offline", "--mcap", str(tmp_path / "x.mcap"))
    assert out.returncode == 2  # softgrip-rig's ConfigError, from the executable
    assert "--controller no-such" in out.stderr and "wrote no log" in out.stderr
    assert not (tmp_path / "x.mcap").exists()
    out = shim("--config", str(cfg), "--offline", "--mcap", str(tmp_path / "x.csv"))
    assert out.returncode == 2 and "expected a .mcap path" in out.stderr
    # the run ends normally, its MCAP cannot be written (its folder is a file): 11, the CSV kept
    log, nowhere = tmp_path / "kept.csv", tmp_path / "a-file" / "y.mcap"
    (tmp_path / "a-file").write_text("")
    out = shim("--config", str(cfg), "--offline", "--duration", "0.05", "--log", str(log), "--mcap", str(nowhere))
    assert out.returncode == EXIT_MCAP_FAILED == 11, out.stderr
    assert f"--mcap {nowhere}" in out.stderr and f"the CSV log {log} is kept" in out.stderr
    assert len(parse_csv(log)[2]["t"]) == 50 and not nowhere.exists()


@pytest.mark.parametrize("argv, message", [(["--mcap"], "needs a path"), (["--mcap", "--offline"], "needs a path"),
                                           (["--mcap=a.mcap", "--mcap", "b.mcap"], "given twice"),
                                           (["--mcap="], "needs a path")])
def test_bad_mcap_arguments(argv, message):
    with pytest.raises(ValueError, match=message):
        split_mcap(argv)


def test_split_mcap_keeps_the_rest_in_order():
    assert split_mcap(["--config", "r.toml", "--mcap", "o.mcap", "--offline"]) == ("o.mcap", ["--config", "r.toml", "--offline"])
    assert split_mcap(["--mcap=o.mcap", "--log", "l.csv"]) == ("o.mcap", ["--log", "l.csv"])
    assert split_mcap(["--offline"]) == (None, ["--offline"])


def test_rig_sim_writes_mcap_directly(tmp_path):
    csv_path, mcap_path = tmp_path / "ramp.csv", tmp_path / "ramp.mcap"
    for out in (csv_path, mcap_path):  # the same seed: the same run
        assert main(["rig-sim", "--protocol", "multisine", "--duration", "1", "--seed", "3", "--truth-columns",
                     "--out", str(out)]) == 0
    assert mcap_path.read_bytes()[:8] == b"\x89MCAP0\r\n"
    got = check_against_csv(mcap_path, csv_path)
    assert "q_true_1" in got and len(got["t"]) == 1000


def test_the_entry_points_help_adds_mcap_to_the_executables():
    out = shim("--help")
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("usage: softgrip-rig --config rig.toml")
    assert "--mcap OUT.mcap (this entry point, not the executable)" in out.stdout
    assert shim("--mcap", "x.mcap", "--help").stdout == out.stdout  # help, not a run
