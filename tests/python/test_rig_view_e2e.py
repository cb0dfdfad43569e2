"""`softgrip-rig --publish` and `softgrip view`: real processes on a real pty (softgrip-rig
against softgrip-virtual-rig, tests/python/rig_harness.py), the view's receiver on a real UDP
socket, headless (Agg).

Judged on content and counts, never on time: every row the view received is the rig's log
row of the same index (or time), bit for bit; the datagrams add up exactly (received by the
view + dropped by the kernel at the view's socket, read from /proc/net/udp = sent by the rig);
rows sent + rows the rig's socket refused = log rows. How many frames the view drew is not
judged (a benchmark number: bench/view_fps.py)."""
from __future__ import annotations

import csv
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from matplotlib.backends.backend_agg import FigureCanvasAgg

import softgrip
from softgrip.cli import main
from softgrip.rig.live_feed import FeedReceiver
from softgrip.rig.live_view import RunView

from rig_harness import VirtualRig, find_apps, write_config

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

FEED = re.compile(r"view feed +(\d+) rows sent in (\d+) datagrams to (\S+), (\d+) dropped")


def log_rows(path):
    """The log's data rows (T, C) and names, by the csv module (not softgrip's reader)."""
    lines = open(path).read().splitlines()
    start = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    names = lines[start].split(",")
    data = np.array([[float(x) for x in r] for r in csv.reader(lines[start + 1:])]).reshape(-1, len(names))
    return names, data


def kernel_drops(sock) -> int:
    """Datagrams the kernel dropped at this UDP socket (its receive buffer full): /proc/net/udp."""
    inode = str(os.fstat(sock.fileno()).st_ino)
    for line in open("/proc/net/udp").read().splitlines()[1:]:
        f = line.split()
        if f[9] == inode:
            return int(f[-1])
    raise AssertionError(f"socket inode {inode} not in /proc/net/udp")


def start_rig(tmp_path, link, *args):
    cfg = write_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000")
    return cfg, [str(APPS / "softgrip-rig"), "--config", str(cfg), "--controller", "adaptive", *args]


def test_every_row_the_view_received_is_the_rigs_log_row_and_the_datagrams_add_up(tmp_path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    link, log = tmp_path / "vrig", tmp_path / "run.csv"
    cfg, cmd = start_rig(tmp_path, link)
    with FeedReceiver("127.0.0.1:0") as rx, VirtualRig(APPS, cfg, link, duration=30):
        rig = subprocess.Popen(cmd + ["--duration", "3", "--log", str(log), "--publish", f"127.0.0.1:{rx.port}"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        view = RunView()
        FigureCanvasAgg(view.figure)
        frames = 0
        while rig.poll() is None:
            if rx.poll(0.1):
                rec = rx.to_record(last_seconds=10.0)
                if rec is not None and len(rec):
                    view.show(rec, window=10.0)
                    view.figure.canvas.draw()
                    frames += 1
        out, err = rig.communicate(timeout=10)
        rx.poll(0.0)  # what arrived after the last frame (the rig has exited: nothing more comes)
        drops = kernel_drops(rx.sock)
    assert rig.returncode == 0, err
    m = FEED.search(out)
    assert m, out
    sent, datagrams, dropped = int(m[1]), int(m[2]), int(m[4])
    names, data = log_rows(log)
    assert sent + dropped == len(data)  # every log row went to the feed
    assert rx.datagrams + drops == datagrams  # every datagram sent: received or dropped by the kernel
    assert rx.malformed == 0
    idx = rx.indices()
    assert idx.size > 0 and frames > 0
    got = np.array([rx.rows[i] for i in idx])
    assert list(rx.to_record().units) == names
    np.testing.assert_array_equal(got, data[idx])  # content: bit for bit, row for row
    if drops == 0 and dropped == 0:
        np.testing.assert_array_equal(idx, np.arange(len(data)))
    print(f"view: {idx.size} of {len(data)} rows in {rx.datagrams} datagrams, {frames} frames drawn, "
          f"kernel drops {drops}, rig socket drops {dropped}")
    # the run's log as MCAP reads back to the same frame (a log of the link, its timing columns set)
    assert main(["convert", str(log), str(tmp_path / "run.mcap")]) == 0
    a, b = softgrip.read_log(log), softgrip.read_log(tmp_path / "run.mcap")
    assert a.equals(b) and a["latency_us"].to_numpy().tobytes() == data[:, names.index("latency_us")].tobytes()
    # what the last frame shows is the received rows of its window
    rec = rx.to_record(last_seconds=10.0)
    view.show(rec, window=10.0)
    np.testing.assert_array_equal(view.lines["q_1"].get_ydata(), rec.columns["q_1"])
    np.testing.assert_array_equal(view.lines["qd_2"].get_ydata(), rec.columns["qd_2"])
    np.testing.assert_array_equal(view.lines["p_cmd_1"].get_xdata(), rec.t)


def test_softgrip_view_listening_to_a_run_saves_the_rows_it_received_and_a_png(tmp_path):
    link, log = tmp_path / "vrig", tmp_path / "run.csv"
    cfg, cmd = start_rig(tmp_path, link)
    env = dict(os.environ, MPLBACKEND="Agg")
    viewer = subprocess.Popen([sys.executable, "-m", "softgrip", "view", "--listen", "127.0.0.1:0", "--idle-exit", "2",
                               "--save", str(tmp_path / "received.csv"), "--png", str(tmp_path / "view.png")],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        first = viewer.stdout.readline()
        port = re.search(r"listening on udp 127\.0\.0\.1:(\d+)", first)
        assert port, first + viewer.stderr.read()
        with VirtualRig(APPS, cfg, link, duration=30):
            rig = subprocess.run(cmd + ["--duration", "2", "--log", str(log), "--publish", f"127.0.0.1:{port[1]}"],
                                 capture_output=True, text=True, timeout=30)
        out, err = viewer.communicate(timeout=60)
    finally:
        if viewer.poll() is None:
            viewer.kill()
    assert rig.returncode == 0, rig.stderr
    assert viewer.returncode == 0, err
    names, data = log_rows(log)
    rnames, received = log_rows(tmp_path / "received.csv")
    assert rnames == names
    assert 0 < len(received) <= len(data)
    rows = np.searchsorted(data[:, 0], received[:, 0])  # time is strictly increasing: a row's key
    np.testing.assert_array_equal(received, data[rows])
    assert (tmp_path / "view.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"{len(received)} rows received" in out


@pytest.mark.parametrize("address, message", [("nonsense", "expected HOST:PORT"), ("localhost:47300", "not a numeric IPv4"),
                                              ("127.0.0.1:0", "port must not be 0")])
def test_a_bad_publish_address_is_refused_before_anything_is_opened(tmp_path, address, message):
    cfg = write_config(tmp_path, str(tmp_path / "no-such-link"))
    out = subprocess.run([str(APPS / "softgrip-rig"), "--config", str(cfg), "--publish", address],
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 2, out.stderr  # a config error, not the missing link's TransportError (3)
    assert "--publish" in out.stderr and message in out.stderr
