"""Runs softgrip-virtual-rig and softgrip-rig as real processes on a real pty, for the
end-to-end tests (tests/python/test_rig_*.py). Every process is killed on the way out.

The executables are looked up in $SOFTGRIP_APPS_DIR, then <repo>/build/apps, then the
installed package's softgrip/bin (every wheel ships them there). A test module that needs
them marks itself ``pytest.mark.usefixtures("rig_apps")`` (conftest.py): missing apps fail
its tests with what to do, they are never skipped.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
EXAMPLE_CONFIG = REPO / "examples" / "rig.toml"

# Exit codes of softgrip-rig (cpp/include/softgrip/io/errors.hpp, docs/rig.md).
EXIT = {"ok": 0, "config": 2, "transport": 3, "protocol": 4, "version": 5, "watchdog": 6,
        "sensor": 7, "realtime": 8, "reference": 9, "tip_stale": 10}


APPS_MISSING = ("softgrip-rig and softgrip-virtual-rig not found in $SOFTGRIP_APPS_DIR, <repo>/build/apps or "
                "the installed package's softgrip/bin: they are always built (toml++ is vendored), so build "
                "them (cmake --build build) or reinstall (pip install .); `softgrip doctor` says what is missing")


def require_apps() -> Path:
    """The rig executables, or a failure (never a skip: a build that lost them is a bug)."""
    apps = find_apps()
    if apps is None:
        pytest.fail(APPS_MISSING, pytrace=False)
    return apps


def find_apps() -> Path | None:
    candidates = []
    if os.environ.get("SOFTGRIP_APPS_DIR"):
        candidates.append(Path(os.environ["SOFTGRIP_APPS_DIR"]))
    candidates.append(REPO / "build" / "apps")
    try:
        import softgrip

        candidates.append(Path(softgrip.__file__).parent / "bin")
    except ImportError:
        pass
    for c in candidates:
        if (c / "softgrip-rig").is_file() and (c / "softgrip-virtual-rig").is_file():
            return c
    return None


def write_config(tmp_path: Path, device: str, *, example: Path = EXAMPLE_CONFIG, text_edit=None,
                 **keys) -> Path:
    """An example config (examples/rig.toml unless `example` names another) written to
    tmp_path under its name, with `device` and any `key=value` replaced (value as TOML text),
    then `text_edit(text)` applied when given."""
    text = example.read_text()
    text = re.sub(r'(?m)^device = "[^"]*"', f'device = "{device}"', text)
    for key, value in keys.items():
        text, n = re.subn(rf"(?m)^{key} = [^#\n]*", f"{key} = {value} ", text)
        assert n >= 1, key
    if text_edit:
        text = text_edit(text)
    path = tmp_path / example.name
    path.write_text(text)
    return path


class VirtualRig:
    """softgrip-virtual-rig in the background; collects its event lines with their times."""

    def __init__(self, apps: Path, config: Path, link: Path, *flags: str, duration: float = 30.0):
        self.cmd = [str(apps / "softgrip-virtual-rig"), "--config", str(config), "--link", str(link),
                    "--duration", str(duration), *flags]
        self.link = link
        self.lines: list[str] = []
        self.proc: subprocess.Popen | None = None

    def __enter__(self) -> "VirtualRig":
        if self.link.is_symlink():
            self.link.unlink()
        self.proc = subprocess.Popen(self.cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        deadline = time.monotonic() + 5.0
        while not any(line.startswith("link ") for line in self.lines):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.__exit__(None, None, None)
                raise RuntimeError("softgrip-virtual-rig did not come up: " + "\n".join(self.lines))
            time.sleep(0.01)
        return self

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(line.rstrip())

    def __exit__(self, *exc) -> None:
        if self.proc is None:
            return
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=3)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._reader.join(timeout=2)

    def stop(self) -> None:
        self.__exit__(None, None, None)

    def event(self, name: str) -> int | None:
        """CLOCK_MONOTONIC time [ns] of the first event `name`, or None."""
        for line in self.lines:
            m = re.match(rf"event {name} t_mono_ns=(\d+)", line)
            if m:
                return int(m.group(1))
        return None

    def stat(self, name: str, at_vent: bool = False) -> int | None:
        """A counter from the final stats line, or from the one printed when Vent arrived."""
        prefix = "stats_at_vent" if at_vent else "stats "
        for line in self.lines:
            m = re.search(rf"\b{name}=(\d+)", line)
            if line.startswith(prefix) and m:
                return int(m.group(1))
        return None


def run_rig(apps: Path, config: Path, *args: str, timeout: float = 20.0) -> subprocess.CompletedProcess:
    return subprocess.run([str(apps / "softgrip-rig"), "--config", str(config), *args],
                          capture_output=True, text=True, timeout=timeout)


def read_log(path: Path) -> np.ndarray:
    """A rig record's columns as a structured array (log["q_1"], len(log), log.dtype.names),
    read by softgrip.rig.record (the header block checked against the schema)."""
    from softgrip.rig.record import read

    cols = read(path).columns
    return np.rec.fromarrays(list(cols.values()), names=list(cols))


TRUTH_HEADER = "board_time_us,t,x_tip,y_tip"


def read_truth_log(path: Path) -> dict:
    """softgrip-virtual-rig --truth-log's CSV (the plant's true tip per board sample), read
    with numpy's reader, not softgrip's: board_time_us (int), t [s], tip (T, 2) [m]."""
    header = Path(path).read_text().split("\n", 1)[0]
    if header != TRUTH_HEADER:
        raise ValueError(f"{path}: line 1: expected {TRUTH_HEADER!r}, got {header!r}")
    a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {"board_time_us": a[:, 0].astype(np.int64), "t": a[:, 1], "tip": a[:, 2:4]}


def true_tip_rmse(log, truth: dict, t_from: float = 2.0) -> tuple[float, int]:
    """(RMSE [m] of the plant's true tip against the log's reference x_d, rows) over the log's
    rows from t_from s after its first on the board clock, each matched to the truth row of
    the same board time (every log row must have one)."""
    bt = np.rint(np.asarray(log["board_time_us"], float)).astype(np.int64)
    k = np.minimum(np.searchsorted(truth["board_time_us"], bt), len(truth["board_time_us"]) - 1)
    missing = truth["board_time_us"][k] != bt
    if missing.any():
        raise ValueError(f"{int(missing.sum())} of {len(bt)} log rows have no truth row (first at board time "
                         f"{bt[np.argmax(missing)]} us)")
    keep = (bt - bt[0]) * 1e-6 >= t_from
    tip = truth["tip"][k[keep]]
    e = np.hypot(tip[:, 0] - np.asarray(log["xd_x"])[keep], tip[:, 1] - np.asarray(log["xd_y"])[keep])
    return float(np.sqrt(np.mean(e ** 2))), int(keep.sum())


def summary_value(stdout: str, label: str) -> list[float]:
    """Numbers on the summary line that starts with `label`."""
    for line in stdout.splitlines():
        if line.startswith(label):
            return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?", line[len(label):])]
    raise AssertionError(f"no '{label}' in the summary:\n{stdout}")


def tracking_rmse(log: np.ndarray, t_from: float = 1.0, mask: np.ndarray | None = None) -> np.ndarray:
    """RMSE of q_i - qd_i for t >= t_from (transients excluded, as in thesis Table 4.3)."""
    m = log["t"] >= t_from
    if mask is not None:
        m &= mask
    return np.array([np.sqrt(np.mean((log[f"q_{i}"][m] - log[f"qd_{i}"][m]) ** 2)) for i in (1, 2)])
