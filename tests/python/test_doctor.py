"""`softgrip doctor` (python/softgrip/commands/doctor.py), run for real in a subprocess; each
piece is hidden in turn (an empty or fake apps dir, a cv2 / dask that fails to import, a CAN
interface that does not exist, the tip port held by this test) and must be reported so, with its
fix, and `--need` of it must exit 1, while the other checks keep their verdict."""
from __future__ import annotations

import json
import os
import shutil
import socket
import stat
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest


CHECKS = ["core", "rig", "track", "sweep", "views", "window", "can", "camera"]
VERSION = metadata.version("softgrip")


def doctor(*args: str, tmp_path: Path, hide: Path | None = None, **env: str) -> subprocess.CompletedProcess:
    """`python -m softgrip doctor ARGS`; `hide` goes first on PYTHONPATH, `env` is added."""
    e = dict(os.environ)
    e.pop("SOFTGRIP_APPS_DIR", None)  # the installation's apps, unless the test names others
    e.update(env)
    if hide is not None:
        e["PYTHONPATH"] = os.pathsep.join(p for p in (str(hide), os.environ.get("PYTHONPATH")) if p)
    return subprocess.run([sys.executable, "-m", "softgrip", "doctor", *args], cwd=tmp_path, env=e,
                          capture_output=True, text=True, timeout=300)


def verdicts(*args: str, tmp_path: Path, **kw) -> dict:
    """name -> check entry of `doctor --json ARGS`."""
    run = doctor("--json", *args, tmp_path=tmp_path, **kw)
    assert run.returncode in (0, 1), run.stderr
    return {c["name"]: c for c in json.loads(run.stdout)["checks"]}


def line(stdout: str, name: str) -> str:
    """The listing's line of check `name`."""
    found = [ln for ln in stdout.splitlines() if ln.split()[:1] == [name]]
    assert len(found) == 1, stdout
    return found[0]


def fake_apps(folder: Path, version: str) -> Path:
    folder.mkdir()
    for name in ("softgrip-rig", "softgrip-virtual-rig"):
        script = folder / name
        script.write_text(f"#!/bin/sh\necho '{name} {version} (wire protocol v3)'\n")
        script.chmod(script.stat().st_mode | stat.S_IXUSR)
    return folder


def hidden_module(tmp_path: Path, name: str) -> Path:
    """A folder whose `name` raises ImportError on import, as if it were not installed."""
    folder = tmp_path / f"hide-{name}"
    target = folder / name / "__init__.py" if name == "dask" else folder / f"{name}.py"
    target.parent.mkdir(parents=True)
    target.write_text(f"raise ImportError('{name} hidden by test_doctor')\n")
    return folder


@pytest.fixture(scope="module")
def baseline(tmp_path_factory) -> dict:
    return verdicts(tmp_path=tmp_path_factory.mktemp("doctor"))


# ---- rig apps ---------------------------------------------------------------------------------


def test_apps_missing(tmp_path):
    empty = tmp_path / "no-apps"
    empty.mkdir()
    run = doctor(tmp_path=tmp_path, SOFTGRIP_APPS_DIR=str(empty))
    assert run.returncode == 0, run.stdout + run.stderr  # optional: reported, not fatal
    assert "MISSING" in line(run.stdout, "rig") and str(empty) in line(run.stdout, "rig")
    assert "pip install --force-reinstall ." in run.stdout
    run = doctor("--need", "rig", tmp_path=tmp_path, SOFTGRIP_APPS_DIR=str(empty))
    assert run.returncode == 1
    assert run.stdout.splitlines()[-1] == "needed but not ok: rig"


def test_apps_version_mismatch(tmp_path):
    apps = fake_apps(tmp_path / "old-apps", "9.9.9")
    run = doctor("--need", "rig", tmp_path=tmp_path, SOFTGRIP_APPS_DIR=str(apps))
    assert run.returncode == 1
    rig = line(run.stdout, "rig")
    assert "FAILED" in rig
    for name in ("softgrip-rig", "softgrip-virtual-rig"):
        assert f"{name} is version 9.9.9, the package {VERSION}" in rig


def test_fake_apps_of_this_version_are_ok(tmp_path):
    apps = fake_apps(tmp_path / "apps", VERSION)
    run = doctor("--need", "rig", tmp_path=tmp_path, SOFTGRIP_APPS_DIR=str(apps))
    assert run.returncode == 0, run.stdout
    assert line(run.stdout, "rig").split()[1] == "ok"


def test_real_apps_ok(tmp_path):
    # every wheel ships the apps (toml++ is vendored): their absence is a failure here
    run = doctor("--need", "rig", tmp_path=tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    rig = line(run.stdout, "rig")
    assert rig.split()[1] == "ok"
    assert f"softgrip-rig {VERSION}" in rig and f"softgrip-virtual-rig {VERSION}" in rig


# ---- optional Python modules ------------------------------------------------------------------


@pytest.mark.parametrize("check, module, extra", [("track", "cv2", "track"), ("sweep", "dask", "sweep"),
                                                  ("views", "mcap", "views"), ("views", "pandas", "views")])
def test_module_hidden(tmp_path, baseline, check, module, extra):
    hide = hidden_module(tmp_path, module)
    got = verdicts(tmp_path=tmp_path, hide=hide)
    assert got[check]["status"] == "missing", got[check]
    assert f'pip install "softgrip[{extra}]"' in " ".join(got[check]["fix"])
    for other in CHECKS:
        if other != check:
            assert got[other]["status"] == baseline[other]["status"], (other, got[other], baseline[other])
    run = doctor("--need", check, tmp_path=tmp_path, hide=hide)
    assert run.returncode == 1
    assert run.stdout.splitlines()[-1] == f"needed but not ok: {check}"


def test_views_ok_names_the_versions_it_used(baseline):
    from importlib import metadata as md

    views = baseline["views"]
    assert views["status"] == "ok", views  # the test environment has the views extra
    assert f"mcap {md.version('mcap')}" in views["detail"] and f"pandas {md.version('pandas')}" in views["detail"]


def test_views_broken_on_use_is_failed(tmp_path):
    # an mcap whose writer imports but does not write: importing alone would call it fine
    hide = tmp_path / "broken-mcap"
    (hide / "mcap").mkdir(parents=True)
    (hide / "mcap" / "__init__.py").write_text("__version__ = '0.0'\n")
    (hide / "mcap" / "reader.py").write_text("def make_reader(fh):\n    raise ValueError('no reader')\n")
    (hide / "mcap" / "writer.py").write_text("class Writer:\n    def __init__(self, fh):\n        raise OSError('no writer')\n")
    got = verdicts(tmp_path=tmp_path, hide=hide)
    assert got["views"]["status"] == "failed" and "mcap: OSError: no writer" in got["views"]["detail"]


# ---- softgrip view's window: matplotlib's backend -----------------------------------------------

FAKE_GUI = """from matplotlib.backend_bases import FigureCanvasBase, FigureManagerBase


class FigureCanvas(FigureCanvasBase):
    required_interactive_framework = None  # runs anywhere, draws nowhere: a stand-in for a GUI


FigureManager = FigureManagerBase
"""


def _no_display() -> dict:
    return {"DISPLAY": "", "WAYLAND_DISPLAY": ""}


def test_a_file_backend_is_missing_with_what_to_install(tmp_path):
    run = doctor("--need", "window", tmp_path=tmp_path, MPLBACKEND="Agg")
    assert run.returncode == 1
    window = line(run.stdout, "window")
    assert "MISSING" in window and "backend agg draws to files only" in window.lower()
    assert "apt-get install -y python3-tk" in run.stdout and "pip install PyQt6" in run.stdout
    assert run.stdout.splitlines()[-1] == "needed but not ok: window"


def test_an_interactive_backend_that_cannot_run_here_is_failed(tmp_path):
    # TkAgg with no display: matplotlib refuses to load it ('headless' is running), or tkinter is absent
    run = doctor("--json", tmp_path=tmp_path, MPLBACKEND="TkAgg", **_no_display())
    window = {c["name"]: c for c in json.loads(run.stdout)["checks"]}["window"]
    assert window["status"] == "failed" and "TkAgg does not load" in window["detail"], window
    assert any("python3-tk" in f for f in window["fix"])


def test_an_interactive_backend_that_loads_is_ok(tmp_path):
    gui = tmp_path / "gui"
    gui.mkdir()
    (gui / "fake_gui_backend.py").write_text(FAKE_GUI)
    run = doctor("--need", "window", tmp_path=tmp_path, hide=gui, MPLBACKEND="module://fake_gui_backend")
    assert run.returncode == 0, run.stdout + run.stderr
    assert line(run.stdout, "window").split()[1] == "ok" and "module://fake_gui_backend" in line(run.stdout, "window")


# ---- CAN ----------------------------------------------------------------------------------------


def test_can_interface_missing(tmp_path):
    run = doctor("--json", "--can", "no-such-if0", "--need", "can", tmp_path=tmp_path)
    assert run.returncode == 1
    can = {c["name"]: c for c in json.loads(run.stdout)["checks"]}["can"]
    assert can["status"] in ("missing", "failed") and "no-such-if0" in can["detail"]
    assert any("ip link add dev no-such-if0 type vcan" in f for f in can["fix"])


@pytest.fixture
def vcan():
    ip = shutil.which("ip")
    if ip is None:
        pytest.skip("no `ip` command (iproute2) to create a vcan interface")
    made = subprocess.run([ip, "link", "add", "dev", "vcantest0", "type", "vcan"], capture_output=True, text=True)
    if made.returncode != 0:
        pytest.skip(f"cannot create vcan interface vcantest0: {made.stderr.strip()} (needs root and "
                    "the vcan kernel module)")
    try:
        subprocess.run([ip, "link", "set", "up", "vcantest0"], check=True)
        yield "vcantest0"
    finally:
        subprocess.run([ip, "link", "delete", "vcantest0"], capture_output=True)


def test_can_vcan_ok(tmp_path, vcan):
    run = doctor("--can", vcan, "--need", "can", tmp_path=tmp_path)
    assert run.returncode == 0, run.stdout
    assert line(run.stdout, "can").split()[1] == "ok" and vcan in line(run.stdout, "can")


# ---- camera port ------------------------------------------------------------------------------


def test_camera_port_in_use_then_free(tmp_path):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as held:
        held.bind(("127.0.0.1", 0))
        port = held.getsockname()[1]
        run = doctor("--port", str(port), "--need", "camera", tmp_path=tmp_path)
        assert run.returncode == 1
        camera = line(run.stdout, "camera")
        assert "FAILED" in camera and f"127.0.0.1:{port} in use" in camera
        assert f"pid {os.getpid()}" in camera  # who holds it, from /proc
        assert run.stdout.splitlines()[-1] == "needed but not ok: camera"
    run = doctor("--port", str(port), "--need", "camera", tmp_path=tmp_path)
    assert run.returncode == 0, run.stdout
    assert line(run.stdout, "camera").split()[1] == "ok"


def test_camera_device_missing(tmp_path):
    n = next(i for i in range(90, 200) if not Path(f"/dev/video{i}").exists())
    got = verdicts("--camera", str(n), tmp_path=tmp_path)
    assert got["camera"]["status"] == "missing" and f"/dev/video{n}" in got["camera"]["detail"]


# ---- the command --------------------------------------------------------------------------------


def test_json_has_one_entry_per_check(tmp_path):
    run = doctor("--json", tmp_path=tmp_path)
    data = json.loads(run.stdout)
    assert [c["name"] for c in data["checks"]] == CHECKS
    assert all(c["status"] in ("ok", "missing", "failed") and c["detail"] for c in data["checks"])
    assert data["package"] == VERSION and data["exit"] == run.returncode == 0


def test_everything_hidden_still_exits_0_without_need(tmp_path):
    empty = tmp_path / "no-apps"
    empty.mkdir()
    hide = hidden_module(tmp_path, "cv2")
    (hide / "dask").mkdir()
    (hide / "dask" / "__init__.py").write_text("raise ImportError('hidden')\n")
    run = doctor("--can", "no-such-if0", tmp_path=tmp_path, hide=hide, SOFTGRIP_APPS_DIR=str(empty))
    assert run.returncode == 0, run.stdout + run.stderr
    assert line(run.stdout, "core").split()[1] == "ok"
    for name in ("rig", "track", "sweep", "can"):
        assert line(run.stdout, name).split()[1] == "MISSING"
    run = doctor("--need", "rig,track", "--need", "can", "--can", "no-such-if0", tmp_path=tmp_path,
                 hide=hide, SOFTGRIP_APPS_DIR=str(empty))
    assert run.returncode == 1
    assert run.stdout.splitlines()[-1] == "needed but not ok: rig, track, can"


def test_need_of_what_is_there_exits_0(tmp_path, baseline):
    ok = [n for n in CHECKS if baseline[n]["status"] == "ok" and n != "camera"]
    run = doctor("--need", ",".join(ok), tmp_path=tmp_path)
    assert run.returncode == 0, run.stdout
    assert run.stdout.splitlines()[-1] == "everything needed is ok: " + ", ".join(ok)


def test_unknown_need_is_a_usage_error(tmp_path):
    run = doctor("--need", "rig,warp-drive", tmp_path=tmp_path)
    assert run.returncode == 2
    assert "warp-drive" in run.stderr and "valid: " + ", ".join(CHECKS) in run.stderr
