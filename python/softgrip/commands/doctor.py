"""``softgrip doctor``: what this installation has and lacks, each piece checked by using it
(the apps are run, the sockets opened, the modules imported), and for each missing piece the
command that fixes it (docs/rig.md "Checking an installation: softgrip doctor").

Exit status: 0 when ``core`` works (optional pieces missing are reported, not fatal); with
``--need A,B`` 1 when any needed piece is not ok; 2 for a usage error (unknown name).
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import re
import socket
import subprocess
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

#: The UDP port softgrip-rig's tip receiver binds by default (examples/rig.toml [tip] bind).
DEFAULT_TIP_PORT = 47000
#: ARPHRD_CAN, the link type of CAN interfaces in /sys/class/net/<if>/type.
ARPHRD_CAN = 280
APPS = ("softgrip-rig", "softgrip-virtual-rig")
APP_TIMEOUT_S = 20.0  # generous: a busy machine may take seconds to start a process
REINSTALL = "pip install --force-reinstall .   (in the softgrip source tree)"
STATUS_RANK = {"ok": 0, "missing": 1, "failed": 2}


@dataclass
class Result:
    """One check's verdict: status ok | missing | failed, one line of detail, the fixes."""

    name: str
    status: str
    detail: str
    fix: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def _worst(name: str, parts: list) -> Result:
    """Several findings of one check as one Result: the worst status, details and fixes joined."""
    status = max((p.status for p in parts), key=STATUS_RANK.__getitem__)
    fixes = [f for p in parts for f in p.fix]
    return Result(name, status, "; ".join(p.detail for p in parts), list(dict.fromkeys(fixes)))


def package_version() -> str:
    """The installed distribution's version (what the apps must match); the module's if the
    package runs from a source tree without being installed."""
    from importlib import metadata

    try:
        return metadata.version("softgrip")
    except metadata.PackageNotFoundError:
        from .. import __version__

        return __version__


# ---- the checks -----------------------------------------------------------------------------


def check_core(args) -> Result:
    """The C++ core is the package: without it nothing but this report works."""
    try:
        from .. import _core

        _core.default_rig_config()  # calls into the extension, not only loads it
    except Exception as exc:  # ImportError, or a broken build failing on first use
        return Result("core", "failed", f"softgrip._core: {type(exc).__name__}: {exc}",
                      [REINSTALL + " (needs a C++17 compiler and CMake: apt-get install -y g++ cmake)"])
    return Result("core", "ok", f"softgrip {package_version()}, softgrip._core from {Path(_core.__file__).name}")


def apps_dir() -> Path:
    """Where the softgrip-rig shims look (softgrip.apps.BIN), unless $SOFTGRIP_APPS_DIR says
    otherwise (as in tests/python/rig_harness.py)."""
    if os.environ.get("SOFTGRIP_APPS_DIR"):
        return Path(os.environ["SOFTGRIP_APPS_DIR"])
    from ..apps import BIN

    return BIN


def _app_version(path: Path, want: str) -> Result:
    """Runs `path --version` and compares its version and wire protocol with this package's."""
    from ..rig.protocol import PROTOCOL_VERSION

    if not path.is_file():
        return Result("rig", "missing", f"{path.name}: not in {path.parent}")
    try:
        run = subprocess.run([str(path), "--version"], capture_output=True, text=True, timeout=APP_TIMEOUT_S)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return Result("rig", "failed", f"{path.name} --version: {exc}")
    out = (run.stdout or run.stderr).strip().splitlines()
    m = re.fullmatch(r"(\S+) (\S+) \(wire protocol v(\d+)\)", out[0].strip() if out else "")
    if run.returncode != 0 or not m:
        first = out[0][:80] if out else "no output"
        return Result("rig", "failed", f"{path.name} --version: exit {run.returncode}, '{first}' "
                                       "(an app older than --version?)")
    if m.group(2) != want:
        return Result("rig", "failed", f"{path.name} is version {m.group(2)}, the package {want}")
    if int(m.group(3)) != PROTOCOL_VERSION:
        return Result("rig", "failed", f"{path.name} speaks wire protocol v{m.group(3)}, the package "
                                       f"v{PROTOCOL_VERSION}")
    return Result("rig", "ok", f"{path.name} {m.group(2)}")


def check_rig(args) -> Result:
    """The rig apps are C++ built with the wheel: absent when the build skipped them, stale
    when another build's apps are found, so each is run and its version compared."""
    where, want = apps_dir(), package_version()
    parts = [_app_version(where / name, want) for name in APPS]
    res = _worst("rig", parts)
    if res.ok:
        from ..rig.protocol import PROTOCOL_VERSION

        res.detail = f"{', '.join(p.detail for p in parts)} (wire protocol v{PROTOCOL_VERSION}) in {where}"
    else:
        res.fix = [REINSTALL + ": rebuilds the apps with the package",
                   "the build needs a C++17 compiler and CMake: apt-get install -y g++ cmake (Debian)"]
        if os.environ.get("SOFTGRIP_APPS_DIR"):
            res.fix.append(f"or unset SOFTGRIP_APPS_DIR (now {where})")
    return res


def check_track(args) -> Result:
    """`softgrip track` needs OpenCV >= 4.8 with the ArUco detector; a detection on a blank
    image proves the module works, not only that a file called cv2 exists."""
    fix = ['pip install "softgrip[track]"   (opencv-python-headless >= 4.8)']
    try:
        import cv2
    except ImportError as exc:
        return Result("track", "missing", f"OpenCV (cv2) does not import: {exc}", fix)
    version = getattr(cv2, "__version__", "?")
    if _version_tuple(version) < (4, 8):
        return Result("track", "failed", f"OpenCV {version} is older than 4.8", fix)
    try:
        import numpy as np

        aruco = cv2.aruco
        detector = aruco.ArucoDetector(aruco.getPredefinedDictionary(aruco.DICT_4X4_50))
        detector.detectMarkers(np.zeros((32, 32), np.uint8))
    except Exception as exc:  # no aruco module, or a broken build
        return Result("track", "failed", f"OpenCV {version}: aruco.ArucoDetector fails: "
                                         f"{type(exc).__name__}: {exc}",
                      ["pip uninstall -y opencv-python opencv-contrib-python; " + fix[0]])
    return Result("track", "ok", f"OpenCV {version} with aruco.ArucoDetector")


def _version_tuple(text: str) -> tuple:
    return tuple(int(x) for x in re.findall(r"\d+", text)[:3]) or (0,)


def check_sweep(args) -> Result:
    """`softgrip sweep` / `tune` run on Dask and store results with pyarrow, trials with optuna:
    importing each is the check (no cluster is started: that takes seconds)."""
    found, lacking = [], []
    for name in ("dask", "distributed", "pyarrow", "optuna"):
        try:
            module = __import__(name)
            found.append(f"{name} {getattr(module, '__version__', '?')}")
        except ImportError as exc:  # "No module named X" says nothing more than the name
            lacking.append(name if getattr(exc, "name", None) == name else f"{name} ({exc})")
    if lacking:
        return Result("sweep", "missing", "do not import: " + ", ".join(lacking),
                      ['pip install "softgrip[sweep]"   (dask[distributed], pyarrow, optuna)'])
    return Result("sweep", "ok", ", ".join(found))


VIEWS_FIX = 'pip install "softgrip[views]"   (mcap, pandas)'
WINDOW_FIX = ("a display ($DISPLAY or $WAYLAND_DISPLAY) and a GUI toolkit for matplotlib: apt-get install -y "
              "python3-tk (TkAgg), or pip install PyQt6 (QtAgg); MPLBACKEND=NAME picks one")


def _mcap_round_trip() -> str:
    """A one-message MCAP written to memory and read back with the mcap package's reader."""
    import io

    import mcap
    from mcap.reader import make_reader
    from mcap.writer import Writer

    buf = io.BytesIO()
    w = Writer(buf)
    w.start()
    ch = w.register_channel("/doctor", "json", w.register_schema("doctor", "jsonschema", b"{}"))
    w.add_message(ch, log_time=1, publish_time=1, data=b"{}")
    w.finish()
    buf.seek(0)
    got = [m.data for _, _, m in make_reader(buf).iter_messages()]
    if got != [b"{}"]:
        raise RuntimeError(f"read back {got!r}, wrote [b'{{}}']")
    return f"mcap {getattr(mcap, '__version__', '?')}"


def _pandas_frame() -> str:
    import pandas as pd

    df = pd.DataFrame({"q_1": [0.0, 1.0]}, index=pd.Index([0.0, 0.001], name="t"))
    df.attrs["units"] = {"t": "s", "q_1": "rad"}
    if df.loc[0.001, "q_1"] != 1.0:
        raise RuntimeError("a two-row frame does not index by t")
    return f"pandas {pd.__version__}"


def check_views(args) -> Result:
    """`softgrip convert`, `read_log`, `view LOG.mcap` need mcap and pandas: each is used (an MCAP
    written and read in memory, a DataFrame indexed by time), not only imported."""
    found, lacking, broken = [], [], []
    for name, use in (("mcap", _mcap_round_trip), ("pandas", _pandas_frame)):
        try:
            found.append(use())
        except ImportError as exc:
            lacking.append(name if getattr(exc, "name", None) == name else f"{name} ({exc})")
        except Exception as exc:  # imports, but fails on use
            broken.append(f"{name}: {type(exc).__name__}: {exc}")
    if broken:
        return Result("views", "failed", "; ".join(broken), [VIEWS_FIX.replace("pip install", "pip install --force-reinstall")])
    if lacking:
        return Result("views", "missing", "do not import: " + ", ".join(lacking) + " (softgrip convert, read_log)",
                      [VIEWS_FIX])
    return Result("views", "ok", ", ".join(found))


def check_window(args) -> Result:
    """`softgrip view --listen` draws in a window: matplotlib's backend (MPLBACKEND, or the one
    it picks) must be interactive and load (pyplot imported with it). Headless, `softgrip view
    --png` still works: so a file backend is reported missing, not failed."""
    from .view import interactive_backend

    try:
        import matplotlib

        backend = matplotlib.get_backend()
    except Exception as exc:
        return Result("window", "failed", f"matplotlib: {type(exc).__name__}: {exc}",
                      ["pip install --force-reinstall matplotlib"])
    if not interactive_backend(backend):
        return Result("window", "missing", f"matplotlib backend {backend} draws to files only: softgrip view "
                                           "--listen opens no window (--png works headless)", [WINDOW_FIX])
    try:
        import matplotlib.pyplot as plt

        plt.switch_backend(backend)  # loads the backend and checks its GUI framework can run
    except Exception as exc:  # e.g. TkAgg with no display: "as 'headless' is currently running"
        return Result("window", "failed", f"matplotlib backend {backend} does not load: {type(exc).__name__}: {exc}",
                      [WINDOW_FIX])
    return Result("window", "ok", f"matplotlib {matplotlib.__version__}, backend {backend}")


def can_interfaces() -> list:
    """Network interfaces of link type CAN (real or vcan), by name."""
    names = []
    for type_file in sorted(glob.glob("/sys/class/net/*/type")):
        try:
            if int(Path(type_file).read_text().strip()) == ARPHRD_CAN:
                names.append(Path(type_file).parent.name)
        except (OSError, ValueError):
            pass
    return names


def check_can(args) -> Result:
    """A CAN rig (transport.kind = "can") needs a SocketCAN interface: a raw CAN socket is
    opened and bound to it, as softgrip-rig does."""
    found = can_interfaces()
    iface = args.can or (found[0] if found else "vcan0")
    fix = [f"ip link add dev {iface} type vcan && ip link set up {iface}   (a virtual bus; needs "
           "the vcan kernel module: modprobe vcan; a real adapter: ip link set can0 up type can "
           "bitrate 500000)"]
    only = "only needed for a CAN rig"
    if iface not in found:
        if Path(f"/sys/class/net/{iface}").exists():
            other = f"--can {found[0]}" if found else fix[0].replace(iface, "vcan0")
            return Result("can", "failed", f"{iface} is not a CAN interface; {only}", [other])
        what = f"no CAN interface '{iface}'" if args.can else "no CAN interface"
        seen = f" (CAN interfaces: {', '.join(found)})" if found else " in /sys/class/net"
        return Result("can", "missing", f"{what}{seen}; {only}", fix)
    if not hasattr(socket, "AF_CAN"):
        return Result("can", "failed", f"this Python has no socket.AF_CAN; {only}", [])
    try:
        with socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW) as s:
            s.bind((iface,))
    except OSError as exc:
        return Result("can", "failed", f"raw CAN socket on {iface}: {exc}; {only}",
                      [f"ip link set up {iface}"] + fix)
    return Result("can", "ok", f"raw CAN socket bound to {iface}")


def port_owner(port: int) -> str:
    """'name (pid N)' of a process holding UDP `port`, from /proc; '' when it cannot be told."""
    inodes = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            rows = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            cols = row.split()
            if len(cols) > 9 and int(cols[1].rsplit(":", 1)[1], 16) == port:
                inodes.add(f"socket:[{cols[9]}]")
    for fd in glob.glob("/proc/[0-9]*/fd/*") if inodes else []:
        try:
            if os.readlink(fd) in inodes:
                pid = fd.split("/")[2]
                return f"{Path(f'/proc/{pid}/comm').read_text().strip()} (pid {pid})"
        except OSError:
            pass
    return ""


def _camera_port(port: int) -> Result:
    """The tip receiver binds this port: anything else holding it makes softgrip-rig exit 3."""
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(("127.0.0.1", port))
    except OSError as exc:
        owner = port_owner(port)
        return Result("camera", "failed", f"UDP 127.0.0.1:{port} in use{' by ' + owner if owner else ''} "
                                          f"({exc.strerror})",
                      [f"stop {owner or 'what holds it'}, or use another port: [tip] bind = "
                       f'"127.0.0.1:PORT" in rig.toml and softgrip track --send 127.0.0.1:PORT'])
    return Result("camera", "ok", f"UDP 127.0.0.1:{port} free (tip receiver)")


def _camera_device(index) -> Result:
    """Lists the V4L2 devices; with --camera N opens N and grabs one frame, as track does."""
    devices = sorted(glob.glob("/dev/video*"))
    listed = f"V4L2: {', '.join(devices)}" if devices else "no V4L2 devices (/dev/video*)"
    if index is None:
        return Result("camera", "ok", listed)
    if f"/dev/video{index}" not in devices:
        return Result("camera", "missing", f"no /dev/video{index} ({listed})",
                      ["connect the camera; v4l2-ctl --list-devices (apt-get install -y v4l-utils) lists them"])
    try:
        import cv2
    except ImportError:
        return Result("camera", "missing", f"/dev/video{index} present, OpenCV missing to open it",
                      ['pip install "softgrip[track]"'])
    cap = cv2.VideoCapture(index)
    opened = cap.isOpened()
    try:
        ok, frame = cap.read() if opened else (False, None)
    finally:
        cap.release()
    if not ok or frame is None:
        how = "opens but gives no frame" if opened else "does not open"
        return Result("camera", "failed", f"/dev/video{index} {how} (cv2.VideoCapture({index}))",
                      [f"check that nothing else uses /dev/video{index} (fuser /dev/video{index}) "
                       "and that you may read it (group video)"])
    return Result("camera", "ok", f"/dev/video{index}: {frame.shape[1]}x{frame.shape[0]} frame grabbed")


def check_camera(args) -> Result:
    """The camera side of `softgrip track --send`: the rig's tip port free, the camera there."""
    return _worst("camera", [_camera_port(args.port), _camera_device(args.camera)])


#: The checks, in report order; `--need` takes these names.
CHECKS: dict[str, Callable[[argparse.Namespace], Result]] = {
    "core": check_core, "rig": check_rig, "track": check_track,
    "sweep": check_sweep, "views": check_views, "window": check_window, "can": check_can,
    "camera": check_camera,
}


# ---- the command ----------------------------------------------------------------------------


def _run_check(name: str, args) -> Result:
    """A check that crashes is reported as failed, so one bug does not hide the others."""
    try:
        return CHECKS[name](args)
    except Exception as exc:
        return Result(name, "failed", f"the check itself failed: {type(exc).__name__}: {exc}")


def _print_text(results: list, missing_needed: list, need: list) -> None:
    """One line per check, then the fixes; the last line names what --need lacks."""
    print(f"softgrip {package_version()} (Python {sys.version.split()[0]}, {sys.executable})")
    for r in results:
        label = "ok" if r.ok else r.status.upper()
        print(f"  {r.name:<7} {label:<8} {r.detail}")
    fixes = [(r.name, f) for r in results if not r.ok for f in r.fix]
    if fixes:
        print("to fix:")
        for name, f in fixes:
            print(f"  {name + ':':<8} {f}")
    if missing_needed:
        print(f"needed but not ok: {', '.join(missing_needed)}")
    elif need:
        print(f"everything needed is ok: {', '.join(need)}")


def _doctor(args) -> int:
    """Runs every check (a report is most useful whole); --need only decides the exit status."""
    need = list(dict.fromkeys(n for group in args.need or [] for n in group))
    results = [_run_check(name, args) for name in CHECKS]
    by_name = {r.name: r for r in results}
    missing_needed = [n for n in need if not by_name[n].ok]
    code = 1 if missing_needed or not by_name["core"].ok else 0
    if args.json:
        print(json.dumps({"package": package_version(), "python": sys.executable,
                          "checks": [asdict(r) for r in results], "need": need,
                          "missing_needed": missing_needed, "exit": code}, indent=2))
    else:
        _print_text(results, missing_needed, need)
    return code


def _need_names(text: str) -> list:
    """--need A,B: names of CHECKS; an unknown one is a usage error listing the valid names."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in CHECKS]
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"unknown check {', '.join(map(repr, unknown)) or repr(text)}; "
                                         f"valid: {', '.join(CHECKS)}")
    return names


def _port(text: str) -> int:
    if not text.isdigit() or not 1 <= int(text) <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number 1..65535")
    return int(text)


def register(sub) -> None:
    p = sub.add_parser("doctor", help="what this installation has and lacks, with the fixes",
                       description="Checks each piece by using it: core (softgrip._core), rig "
                                   "(softgrip-rig and softgrip-virtual-rig --version equal to the "
                                   "package's), track (OpenCV with ArUco), sweep (dask, distributed, "
                                   "pyarrow, optuna), views (mcap, pandas), window (an interactive "
                                   "matplotlib backend for softgrip view), can (a raw SocketCAN socket), camera (the tip "
                                   "receiver's UDP port, V4L2 devices). Exit 0 if core works, 1 if "
                                   "it does not or if a piece named by --need is not ok.")
    p.add_argument("--need", action="append", type=_need_names, metavar="A,B",
                   help=f"exit 1 unless these are ok (comma list or repeated): {', '.join(CHECKS)}")
    p.add_argument("--can", metavar="IFACE", help="CAN interface to open (default: the first found)")
    p.add_argument("--port", type=_port, default=DEFAULT_TIP_PORT,
                   help=f"the tip receiver's UDP port ([tip] bind; default {DEFAULT_TIP_PORT})")
    p.add_argument("--camera", type=int, metavar="N", help="also open /dev/videoN and grab a frame")
    p.add_argument("--json", action="store_true", help="print a JSON object instead of the listing")
    p.set_defaults(func=_doctor)
