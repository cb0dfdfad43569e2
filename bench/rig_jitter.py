#!/usr/bin/env python3
"""Jitter benchmark of the real-time rig stack (not a test): softgrip-rig against
softgrip-virtual-rig on a pty for --duration seconds (default 60) at 1 kHz, then prints the
loop's wake-up jitter (median / p99 / max), overruns, frames lost/rejected and the CPU use
of both processes (user + system time over wall time, from wait4's rusage).

    python bench/rig_jitter.py [--duration 60] [--controller adaptive] [--apps build/apps] [--publish off|on|both]

--publish both: the same run without and with the live view's feed (softgrip-rig --publish to
a receiver in this process), one after the other, and the ratios of the period's numbers.

Jitter = actual wake-up minus the absolute deadline (clock_nanosleep TIMER_ABSTIME).
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
from softgrip.rig.live_feed import FeedReceiver
from softgrip.rig.record import read as read_record

REPO = Path(__file__).resolve().parents[1]


def wait_rusage(proc: subprocess.Popen, timeout: float):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
        if pid == proc.pid:
            proc.returncode = os.waitstatus_to_exitcode(status)
            return ru
        time.sleep(0.05)
    proc.kill()
    _, status, ru = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return ru


def measure(args, publish: bool) -> int:
    """One run; with `publish`, softgrip-rig --publish to a receiver drained in a thread here."""
    receiver, stop = None, threading.Event()
    if publish:
        receiver = FeedReceiver("127.0.0.1:0")
        drain = threading.Thread(target=lambda: [receiver.poll(0.05) for _ in iter(stop.is_set, True)], daemon=True)
        drain.start()
    with tempfile.TemporaryDirectory() as tmp:
        link = Path(tmp) / "vrig"
        cfg = Path(tmp) / "rig.toml"
        text = args.config.read_text()
        text = re.sub(r'(?m)^device = "[^"]*"', f'device = "{link}"', text)
        text = re.sub(r"(?m)^watchdog_ms = [^#\n]*", f"watchdog_ms = {args.watchdog_ms} ", text)
        text = re.sub(r"(?m)^command_timeout_ms = [^#\n]*", "command_timeout_ms = 5000 ", text)
        cfg.write_text(text)
        log = Path(tmp) / "run.csv"
        vr = subprocess.Popen([str(args.apps / "softgrip-virtual-rig"), "--config", str(cfg), "--link", str(link),
                               "--duration", str(args.duration + 10)], stdout=subprocess.PIPE, text=True)
        try:
            t0 = time.monotonic()
            while not link.is_symlink():
                if time.monotonic() - t0 > 5 or vr.poll() is not None:
                    raise RuntimeError("softgrip-virtual-rig did not come up")
                time.sleep(0.01)
            vr_start = time.monotonic()
            extra = ["--publish", f"127.0.0.1:{receiver.port}"] if publish else []
            rig = subprocess.Popen([str(args.apps / "softgrip-rig"), "--config", str(cfg), "--controller",
                                    args.controller, "--duration", str(args.duration), "--log", str(log), *extra],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            rig_start = time.monotonic()
            rig_ru = wait_rusage(rig, args.duration + 30)
            rig_wall = time.monotonic() - rig_start
            out, err = rig.stdout.read(), rig.stderr.read()
            vr.terminate()
            vr_ru = wait_rusage(vr, 5)
            vr_wall = time.monotonic() - vr_start
        finally:
            if vr.poll() is None:
                vr.kill()
            stop.set()
        print(out, end="")
        if rig.returncode != 0:
            print(err, file=sys.stderr)
            return rig.returncode
        d = read_record(log).columns  # the rig's record (docs/conventions.md section 5)
        lat = d["latency_us"]
        print(f"\n== {args.duration:.0f} s at 1 kHz, {args.controller}, view feed {'ON' if publish else 'off'}, on "
              f"{os.uname().nodename} ({os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f})")
        print(f"rows                 {len(d['t'])}")
        print(f"jitter median/p99/max [us]  {np.median(lat):.1f} / {np.percentile(lat, 99):.1f} / {lat.max():.1f}")
        print(f"periods > 100 us late        {np.count_nonzero(lat > 100)} ({np.mean(lat > 100):.2%})")
        print(f"overruns                     {int(d['overrun'].sum())}")
        print(f"exec median/p99 [us]         {np.median(d['exec_us']):.1f} / {np.percentile(d['exec_us'], 99):.1f}")
        print(f"CPU softgrip-rig             {100 * (rig_ru.ru_utime + rig_ru.ru_stime) / rig_wall:.1f} %")
        print(f"CPU softgrip-virtual-rig     {100 * (vr_ru.ru_utime + vr_ru.ru_stime) / vr_wall:.1f} %")
        if receiver is not None:
            print(f"view feed rows received      {len(receiver.rows)} of {len(d['t'])}")
            receiver.close()
        RESULTS[publish] = (np.median(lat), np.percentile(lat, 99), np.median(d["exec_us"]),
                            np.percentile(d["exec_us"], 99))
    return 0


RESULTS: dict = {}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--controller", default="adaptive")
    ap.add_argument("--apps", type=Path, default=REPO / "build" / "apps")
    ap.add_argument("--config", type=Path, default=REPO / "examples" / "rig.toml")
    ap.add_argument("--watchdog-ms", default="1000", help="generous: a benchmark measures, it does not trip")
    ap.add_argument("--publish", choices=("off", "on", "both"), default="off",
                    help="softgrip-rig --publish (the live view's feed): off, on, or both runs one after the other")
    args = ap.parse_args()
    for exe in ("softgrip-rig", "softgrip-virtual-rig"):
        if not (args.apps / exe).is_file():
            print(f"{args.apps / exe} not found: build the apps first (needs toml++)", file=sys.stderr)
            return 2
    for publish in {"off": [False], "on": [True], "both": [False, True]}[args.publish]:
        code = measure(args, publish)
        if code:
            return code
    if len(RESULTS) == 2:
        off, on = RESULTS[False], RESULTS[True]
        print("\n== the view feed's cost (on / off)")
        for j, label in enumerate(("jitter median", "jitter p99", "exec median", "exec p99")):
            print(f"{label:<16} off {off[j]:7.1f} us   on {on[j]:7.1f} us   ratio {on[j] / off[j]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
