#!/usr/bin/env python3
"""How soon the rig stack reacts, on this host (a benchmark, not a test): softgrip-rig
against softgrip-virtual-rig on a real pty, each reaction repeated --repeat times, printed
as median / p90 / max in ms with the load average beside them.

    python bench/rig_reactions.py [--repeat 20] [--apps build/apps]

The end-to-end tests (tests/python/test_rig_*e2e.py) check that each reaction happens, in
the right order and never before its bound; how soon is these numbers, which depend on what
else the host runs. The exact times on a stepped clock are tests/cpp/rt/test_rig_loop_scripted.cpp's.

- watchdog: the board stops streaming; the rig's "no valid sensor frame for X ms" (watchdog
  50 ms; documented: fires in (50, 51] ms plus the wake-up's latency) and the board's delay
  from its last frame to the Vent arriving (documented: <= 52 ms);
- sensor fault: a NaN reading; the rig's "vent after fault" (documented < 1 ms) and the
  board's delay from sending the faulty frame to the Vent arriving (<= 2.2 ms);
- board watchdog: softgrip-rig killed with SIGKILL; the board's delay from the last command
  it read to its own vent (command_timeout 50 ms; documented (50, 51] ms);
- SIGINT in the handshake: from the signal to the Vent on the board's side (documented <= 2 ms);
- tracking: a 5 s adaptive run's tracking RMSE over its offline twin's (per segment).
"""
from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "python"))
from rig_harness import VirtualRig, read_log, run_rig, summary_value, tracking_rmse, write_config  # noqa: E402


def constant_run(apps, tmp, watchdog_ms, *flags):
    """softgrip-rig's constant controller for up to 3 s against a board injecting `flags`."""
    link = tmp / "vrig"
    cfg = write_config(tmp, str(link), watchdog_ms=watchdog_ms, command_timeout_ms="2000")
    with VirtualRig(apps, cfg, link, *flags) as vr:
        run = run_rig(apps, cfg, "--controller", "constant", "--duration", "3")
        time.sleep(0.05)
    return run, vr


def watchdog(apps, tmp):
    run, vr = constant_run(apps, tmp, "50", "--stop-after", "0.3")
    m = re.search(r"no valid sensor frame for ([\d.]+) ms", run.stderr)
    if not m or vr.event("vent_received") is None:
        return None
    return {"watchdog: fired after [ms]": float(m.group(1)),
            "watchdog: board, last frame -> Vent [ms]": (vr.event("vent_received") - vr.event("streaming_stopped")) / 1e6}


def sensor_fault(apps, tmp):
    run, vr = constant_run(apps, tmp, "500", "--nan-at", "0.3")
    if vr.event("vent_received") is None:
        return None
    (host_ms,) = summary_value(run.stdout, "vent after fault")
    return {"sensor fault: rig, detection -> Vent written [ms]": host_ms,
            "sensor fault: board, faulty frame -> Vent [ms]": (vr.event("vent_received") - vr.event("nan_injected")) / 1e6}


def board_watchdog(apps, tmp):
    link = tmp / "vrig"
    cfg = write_config(tmp, str(link), watchdog_ms="1000", command_timeout_ms="50")
    with VirtualRig(apps, cfg, link) as vr:
        proc = subprocess.Popen([str(apps / "softgrip-rig"), "--config", str(cfg), "--controller", "constant"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(0.6)
        proc.kill()
        proc.wait()
        time.sleep(0.2)
    vent = vr.event("command_timeout_vent")
    if vent is None:
        return None
    return {"board watchdog: last command -> own vent [ms]": (vent - vr.event("last_command")) / 1e6}


def sigint_in_handshake(apps, tmp):
    import tty

    from softgrip.rig import protocol

    master, slave = os.openpty()
    tty.setraw(slave)
    cfg = write_config(tmp, os.ttyname(slave), handshake_timeout_ms="5000")
    vent_at: list[int] = []

    def board():
        dec = protocol.StreamDecoder()
        while not vent_at:
            try:
                data = os.read(master, 256)
            except OSError:
                return
            if any(m["type"] == "Vent" for m in dec.feed(data)):
                vent_at.append(time.monotonic_ns())

    reader = threading.Thread(target=board, daemon=True)
    reader.start()
    proc = subprocess.Popen([str(apps / "softgrip-rig"), "--config", str(cfg), "--controller", "constant"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    sent = time.monotonic_ns()
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=10)
    reader.join(timeout=2)
    os.close(master)
    os.close(slave)
    return {"SIGINT in handshake -> Vent [ms]": (vent_at[0] - sent) / 1e6} if vent_at else None


def tracking(apps, tmp):
    link = tmp / "vrig"
    cfg = write_config(tmp, str(link), watchdog_ms="1000", command_timeout_ms="2000")
    run_rig(apps, cfg, "--controller", "adaptive", "--duration", "5", "--offline", "--log", str(tmp / "off.csv"))
    with VirtualRig(apps, cfg, link):
        run_rig(apps, cfg, "--controller", "adaptive", "--duration", "5", "--log", str(tmp / "rig.csv"))
    ratio = tracking_rmse(read_log(tmp / "rig.csv")) / tracking_rmse(read_log(tmp / "off.csv"))
    return {"tracking: RMSE rig / offline twin, segment 1": ratio[0],
            "tracking: RMSE rig / offline twin, segment 2": ratio[1]}


REACTIONS = (watchdog, sensor_fault, board_watchdog, sigint_in_handshake, tracking)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--apps", type=Path, default=REPO / "build" / "apps")
    args = ap.parse_args()
    for exe in ("softgrip-rig", "softgrip-virtual-rig"):
        if not (args.apps / exe).is_file():
            print(f"{args.apps / exe} not found: build the apps first", file=sys.stderr)
            return 2
    print(f"load average before: {os.getloadavg()[0]:.2f}; {args.repeat} repetitions each")
    samples: dict[str, list[float]] = {}
    failed = 0
    for k in range(args.repeat):
        for reaction in REACTIONS:
            with tempfile.TemporaryDirectory() as tmp:
                got = reaction(args.apps, Path(tmp))
            if got is None:
                failed += 1
                continue
            for name, value in got.items():
                samples.setdefault(name, []).append(value)
    print(f"{'reaction':54s} {'n':>3s} {'median':>8s} {'p90':>8s} {'max':>8s}")
    for name, v in samples.items():
        v = np.asarray(v)
        print(f"{name:54s} {len(v):3d} {np.median(v):8.3f} {np.percentile(v, 90):8.3f} {v.max():8.3f}")
    print(f"load average after: {os.getloadavg()[0]:.2f}; runs without the reaction: {failed}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
