"""The two-finger gripper on the rig: softgrip-rig --gripper against softgrip-virtual-rig
--gripper, real processes on a real pty, real time (thesis chapter 7; docs/rig.md, "The
gripper").

Both fingers are on the one emulated board (channels 0-1 finger 1, 2-3 finger 2), the virtual
rig holds an object between the tips and reports at exit where it is and whether it dropped.
As in test_rig_e2e.py the watchdogs are generous and nothing is judged by how soon it
happened on the host's clock: order, counts and the board's tick-counted stamps only.
"""
from __future__ import annotations

import re
import socket
import time

import numpy as np
import pytest

from rig_harness import EXIT, REPO, VirtualRig, find_apps, read_log, run_rig, summary_value, write_config

APPS = find_apps()
pytestmark = pytest.mark.usefixtures("rig_apps")  # missing apps fail, never skip

GRIPPER_CONFIG = REPO / "examples" / "gripper.toml"
#: the record's names of the four segments, finger-major (docs/conventions.md section 5)
SEGMENTS = ("f1_s1", "f1_s2", "f2_s1", "f2_s2")
REFERENCE_COLUMNS = ("xL_ref", "yL_ref", "dxL_ref", "dyL_ref", "ddxL_ref", "ddyL_ref",
                     "xE_ref", "yE_ref", "dxE_ref", "dyE_ref", "ddxE_ref", "ddyE_ref")
P_MAX = 2.0  # examples/gripper.toml, every segment


@pytest.fixture
def link(tmp_path):
    return tmp_path / "vrig"


def write_gripper_config(tmp_path, device: str, **keys) -> "Path":
    """examples/gripper.toml with `device` and any `key = value` replaced (value as TOML text)."""
    return write_config(tmp_path, device, example=GRIPPER_CONFIG, **keys)


def gripper_final(vr: VirtualRig) -> dict:
    """The virtual rig's exit report: the object's pose, the drop verdict, the chambers."""
    for line in vr.lines:
        if line.startswith("gripper_final "):
            return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line)}
    raise AssertionError("no gripper_final line from softgrip-virtual-rig:\n" + "\n".join(vr.lines[-20:]))


def thesis_reference(t: np.ndarray) -> dict:
    """Chapter 7's protocol as printed: x_E = (20, 0) mm, x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm."""
    s, c = np.sin(3 * t), np.cos(3 * t)
    return {"xL_ref": 0.010 + 0.010 * s, "yL_ref": 0.081 - 0.017 * s,
            "dxL_ref": 0.030 * c, "dyL_ref": -0.051 * c,
            "ddxL_ref": -0.090 * s, "ddyL_ref": 0.153 * s,
            "xE_ref": 0.020 + 0 * t, "yE_ref": 0 * t, "dxE_ref": 0 * t, "dyE_ref": 0 * t,
            "ddxE_ref": 0 * t, "ddyE_ref": 0 * t}


def controller_time(log) -> np.ndarray:
    """The controller's time of each row: board time since the first frame (the loop's m.t)."""
    b = log["board_time_us"].astype(np.int64)
    return ((b - b[0]) % (1 << 32)) * 1e-6


@pytest.fixture(scope="module")
def grasp_run(tmp_path_factory):
    """One 5 s run of the shaped-locked controller on the chapter-7 reference (thesis-7)."""
    tmp_path = tmp_path_factory.mktemp("grasp")
    link = tmp_path / "vrig"
    cfg = write_gripper_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
    log_path = tmp_path / "grasp.csv"
    with VirtualRig(APPS, cfg, link, "--gripper") as vr:
        run = run_rig(APPS, cfg, "--gripper", "--duration", "5", "--log", str(log_path))
        time.sleep(0.05)
    print(run.stdout[-1500:])
    return run, vr, log_path


def test_five_second_grasp_run_drives_both_fingers_on_the_chapter7_reference(grasp_run):
    run, vr, log_path = grasp_run
    assert run.returncode == 0, run.stderr
    assert "softgrip-rig: shaped-locked on" in run.stdout
    assert "faults             none" in run.stdout
    assert "vent               sent, confirmed by the board" in run.stdout
    log = read_log(log_path)
    names = log.dtype.names
    for seg in SEGMENTS:
        assert {f"p_cmd_{seg}", f"p_{seg}", f"q_{seg}"} <= set(names)
    assert set(REFERENCE_COLUMNS) <= set(names)
    assert "qd_1" not in names and "tip_x" not in names
    assert {"ctrl_eL_x", "ctrl_eE_x", "ctrl_grip_force"} <= set(names)  # the controller's signals
    # one row per period of 5 s at 1 kHz, less the periods a host stall made the loop skip
    _, skipped = summary_value(run.stdout, "overruns")
    assert 4995 <= len(log) + skipped <= 5100 and len(log) >= 4000, (len(log), skipped)
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    for col in names:
        assert np.isfinite(log[col]).all(), col
    # the reference the controller followed is chapter 7's, at the controller's time
    t = controller_time(log)
    for col, want in thesis_reference(t).items():
        np.testing.assert_allclose(log[col], want, atol=2e-7, err_msg=col)
    # both fingers were driven: every chamber pressurised, no command outside [0, p_max]
    for i in SEGMENTS:
        assert log[f"p_cmd_{i}"].min() >= 0 and log[f"p_cmd_{i}"].max() <= P_MAX + 1e-6, i
        assert log[f"p_{i}"][t > 1.0].mean() > 0.05, f"chamber {i} never pressurised"
    # the run took over the grasp in hand: the first command is the start pressure less one
    # period of the 20 bar/s slope limit at most (not a ramp from 0 bar)
    for i, p0 in zip(SEGMENTS, (1.0, 1.5, 1.0, 1.5)):
        assert abs(log[f"p_cmd_{i}"][0] - p0) <= 0.02 + 0.03, (i, log[f"p_cmd_{i}"][0])
    final = gripper_final(vr)
    print("virtual rig:", final)
    assert final["object_enabled"] == "1", final
    assert all(np.isfinite(float(final[k])) for k in ("object_x_m", "object_y_m", "object_angle_rad"))


#: a reference reachable under the example's 2 bar: the object held 3 mm either side of the
#: grasp's start, at 1 rad/s, the tips 20 mm apart (softgrip workspace)
SLOW_REFERENCE = '"sine:0,0.0823,0.003,0.003,1,0.02,0"'
RATE_LIMIT = 20.0  # bar/s, examples/gripper.toml's [safety] rate_limit_bar_per_s


def slope_limited_config(tmp_path, device: str, reference: str = SLOW_REFERENCE, **keys) -> "Path":
    """examples/gripper.toml with the slope_limited preset in place of the example's own task
    gains, the object told as at most 20 g on pads of friction at least 0.8 (bounds, not the
    plant's values: the virtual rig's object is 20 g at friction 1.0)."""
    cfg = write_gripper_config(tmp_path, device, reference=reference, **keys)
    text = cfg.read_text()
    for key in ("lambda_1", "kv_L", "k_E", "kd_E", "lambda_2", "gripping_stiffness_N_per_m", "gripping_feedforward"):
        text, n = re.subn(rf"(?m)^{key} = [^\n]*\n", "", text, count=1)
        assert n == 1, key
    text, n = re.subn(r'(?m)^preset = "virtual_rig"[^\n]*', 'preset = "slope_limited"\nobject_mass_kg = 0.02\nfriction_min = 0.8', text)
    assert n == 1
    cfg.write_text(text)
    return cfg


def run_over_the_rig(cfg, link, duration: float, log_path) -> dict:
    """softgrip-rig --gripper against softgrip-virtual-rig --gripper over the pty for
    `duration` s of run: it must end without a fault; returns the virtual rig's report."""
    with VirtualRig(APPS, cfg, link, "--gripper", duration=duration + 30) as vr:
        run = run_rig(APPS, cfg, "--gripper", "--duration", str(duration), "--log", str(log_path),
                      timeout=duration + 30)
        time.sleep(0.05)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "faults             none" in run.stdout
    return gripper_final(vr)


def assert_commands_keep_the_slope(log):
    """Every command within [0, p_max] and each step within the slope limit over the host time
    between the two rows (the record's t: the period's wake-up), as the supervisor limits it."""
    p = np.column_stack([log[f"p_cmd_{s}"] for s in SEGMENTS])
    assert p.min() >= 0.0 and p.max() <= P_MAX + 1e-9
    dt = np.diff(log["t"])
    step = np.abs(np.diff(p, axis=0)).max(axis=1)
    assert np.all(step <= RATE_LIMIT * dt + 1e-9), (step / np.maximum(dt, 1e-9)).max()


def test_the_grasp_is_held_for_a_minute_over_the_rig_within_the_slope_limit(tmp_path, link):
    # softgrip-rig against softgrip-virtual-rig over the real pty for 60 s, the supervisor's
    # 20 bar/s slope limit and 2 bar p_max as examples/gripper.toml sets them; the verdict is
    # the virtual rig's (its object, its contacts), not softgrip-rig's. The rig vents at the
    # end of the run and the fingers let the object go then: held means no drop before it.
    cfg = slope_limited_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
    duration = 60.0
    log_path = tmp_path / "hold.csv"
    final = run_over_the_rig(cfg, link, duration, log_path)
    assert final["dropped"] == "0" or float(final["drop_time_s"]) >= duration, final
    log = read_log(log_path)
    assert_commands_keep_the_slope(log)
    # the squeeze was regulated, and the reference is the one asked for
    assert np.all(log["ctrl_squeeze_target"] <= 0.8 + 1e-9)
    t = controller_time(log)
    np.testing.assert_allclose(log["yL_ref"], 0.0823 + 0.003 * np.sin(t), atol=2e-7)


@pytest.mark.xfail(strict=True, reason="measured: the offline twin drops chapter 7's object on thesis-7 at "
                   "p_max 3 bar with the slope_limited preset (3 of 3 seeds); moving the object at the "
                   "thesis's 3 rad/s behind a 20 bar/s slope limit is open (docs/control.md, 'Behind a slope limit')")
def test_the_chapter7_grasp_is_held_on_thesis7_behind_the_slope_limit(tmp_path):
    cfg = slope_limited_config(tmp_path, str(tmp_path / "unused"), reference='"thesis-7"')
    text = re.sub(r"(?m)^p_max_bar = 2.0", "p_max_bar = 3.0", cfg.read_text())
    cfg.write_text(text)
    run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", "20")
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    assert "object held" in run.stdout, run.stdout


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_the_offline_twin_holds_the_grasp_for_a_minute_within_the_slope_limit(tmp_path, seed):
    # The rig's loop without the link (bit-identical to it given the same frames), over seeds
    # of the virtual rig's noise: every one holds the object for 60 s of board time with the
    # commands inside the slope limit.
    cfg = slope_limited_config(tmp_path, str(tmp_path / "unused"))
    cfg.write_text(re.sub(r"(?m)^seed = 1\b", f"seed = {seed}", cfg.read_text()))
    log_path = tmp_path / "twin.csv"
    run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", "60", "--log", str(log_path), timeout=120)
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    assert "object held" in run.stdout, run.stdout
    assert_commands_keep_the_slope(read_log(log_path))


#: The grasp made over the wire: the fingers start open around the object on its support. The
#: path lifts the object first (y down: -3 mm of sine), so the support under it carries nothing
#: from the moment the grasp is loaded (~1.8 s) until the operator takes it away at 3 s; after
#: 60.5 s on the path the sequence places it (2 s), and the operator puts the support back at
#: 63 s, while the object is being set down from above its pick point (docs/rig.md, "The grasp
#: made, held and released over the wire").
LIFT_FIRST_REFERENCE = '"sine:0,0.0823,0.003,-0.003,1,0.02,0"'
OPEN_START = "[0.59, 1.86]"  # bar: the fingers' tips 34 mm apart around the 20 mm object
SUPPORT_AWAY = (3.0, 63.0)   # s, the operator's schedule on the board's clock
SEQUENCE = {"hold_time": 60.5, "place_time": 2.0}
MADE_RUN = 68.0  # s: close and load ~1.8, hold 60.5, place 2, release 0.5, open ~1


def made_grasp_config(tmp_path, device: str, **keys) -> "Path":
    """slope_limited_config with the fingers open around the object on a scheduled support and
    the shaped-locked controller's grasp sequence on."""
    cfg = slope_limited_config(tmp_path, device, reference=LIFT_FIRST_REFERENCE, start_pressure_bar=OPEN_START,
                               **keys)
    text = cfg.read_text()
    support = (f"[gripper.support]\nenabled = true\nremove_at = {SUPPORT_AWAY[0]}\nreturn_at = {SUPPORT_AWAY[1]}\n\n"
               "[gripper.shaped_locked.sequence]\nenabled = true\n"
               + "".join(f"{k} = {v}\n" for k, v in SEQUENCE.items()) + "\n")
    text, n = re.subn(r"(?m)^\[\[gripper.segment\]\]", support + "[[gripper.segment]]", text, count=1)
    assert n == 1
    cfg.write_text(text)
    return cfg


def assert_made_held_placed(log, final: dict):
    """The sequence's phases in order, each once (close, load, hold, place, release, open,
    done), the hold as long as asked, and, by the virtual rig's truth: never dropped, the
    tips started clear of the faces, and at the end the object rests on its support, still,
    square, where it was picked."""
    phase = log["ctrl_grasp_phase"].astype(int)
    changes = phase[np.r_[True, np.diff(phase) != 0]]
    np.testing.assert_array_equal(changes, np.arange(7))
    t = controller_time(log)
    hold = t[phase == 2]
    assert hold[-1] - hold[0] >= SEQUENCE["hold_time"] - 2e-3, (hold[0], hold[-1])
    # the grasp was loaded before the support went, and placed after it came back
    assert hold[0] < SUPPORT_AWAY[0] and t[phase == 3][0] < SUPPORT_AWAY[1] < t[phase == 4][0]
    assert final["dropped"] == "0", final
    assert float(final["start_gap_m"]) >= 0.005, final  # each tip at least 5 mm from its face
    assert final["support_present"] == "1", final
    mass, g = 0.02, 9.81  # the virtual rig's object (docs/virtual_rig.md)
    assert abs(float(final["support_force_N"]) - mass * g) <= 0.1 * mass * g, final  # resting on it alone
    assert float(final["object_speed_m_s"]) <= 1e-4, final
    assert abs(float(final["object_angle_rad"])) <= 0.05, final
    moved = np.hypot(float(final["object_x_m"]) - float(final["start_x_m"]),
                     float(final["object_y_m"]) - float(final["start_y_m"]))
    assert moved <= 0.010, final


def test_the_grasp_is_made_held_for_a_minute_and_released_over_the_rig(tmp_path, link):
    # softgrip-rig against softgrip-virtual-rig over the real pty: the controller closes on an
    # object it was told only bounds of (<= 20 g, friction >= 0.8), feels the contact, loads
    # it, holds it on the path for 60.5 s with the support away for 60 s, sets it down and lets
    # go. Judged by the virtual rig's verdict and the board's clock; the commands keep the
    # supervisor's 20 bar/s and p_max 2 bar.
    cfg = made_grasp_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000")
    log_path = tmp_path / "made.csv"
    final = run_over_the_rig(cfg, link, MADE_RUN, log_path)
    print("virtual rig:", final)
    log = read_log(log_path)
    assert_commands_keep_the_slope(log)
    assert np.all(log["ctrl_squeeze_target"] <= 0.8 + 1e-9)
    assert_made_held_placed(log, final)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_the_offline_twin_makes_holds_and_releases_the_grasp(tmp_path, seed):
    # The same run without the link (the rig's loop against the virtual gripper in-process,
    # the same start and support schedule), over seeds of the virtual rig's noise.
    cfg = made_grasp_config(tmp_path, str(tmp_path / "unused"))
    cfg.write_text(re.sub(r"(?m)^seed = 1\b", f"seed = {seed}", cfg.read_text()))
    log_path = tmp_path / "twin.csv"
    run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", str(MADE_RUN), "--log", str(log_path), timeout=120)
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    assert "object held, on its support at the end" in run.stdout, run.stdout
    log = read_log(log_path)
    assert_commands_keep_the_slope(log)
    phase = log["ctrl_grasp_phase"].astype(int)
    np.testing.assert_array_equal(phase[np.r_[True, np.diff(phase) != 0]], np.arange(7))


def test_a_support_schedule_that_returns_before_it_goes_is_refused_at_its_line(tmp_path):
    cfg = made_grasp_config(tmp_path, str(tmp_path / "unused"))
    text = cfg.read_text().replace(f"return_at = {SUPPORT_AWAY[1]}", "return_at = 1.0")
    cfg.write_text(text)
    line = 1 + text[:text.index("return_at = 1.0")].count("\n")
    run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", "1")
    assert run.returncode == EXIT["config"], run.stdout + run.stderr
    assert f"gripper.toml:{line}:" in run.stderr and "support.return_at" in run.stderr, run.stderr


def test_open_fingers_that_would_stand_inside_the_object_are_refused(tmp_path):
    cfg = made_grasp_config(tmp_path, str(tmp_path / "unused"))
    cfg.write_text(cfg.read_text().replace(f"start_pressure_bar = {OPEN_START}", "start_pressure_bar = [1.0, 1.5]"))
    run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", "1")
    assert run.returncode == EXIT["config"], run.stdout + run.stderr
    assert "inside the 20 mm object" in run.stderr, run.stderr


def test_nan_on_finger2_flex_vents_both_fingers(tmp_path, link):
    # NaN on flex channel 2 (finger 2, segment 1) from 0.5 s: SensorFault (exit 7) naming
    # finger 2, the Vent after the faulty frame on the board's side, and after it all four
    # chambers empty. (How soon: the single-finger numbers of bench/rig_reactions.py.)
    cfg = write_gripper_config(tmp_path, str(link), watchdog_ms="500", command_timeout_ms="2000")
    log_path = tmp_path / "nan.csv"
    with VirtualRig(APPS, cfg, link, "--gripper", "--nan-at", "0.5", "--nan-channel", "2") as vr:
        run = run_rig(APPS, cfg, "--gripper", "--duration", "3", "--log", str(log_path))
        time.sleep(1.0)  # the chambers vent on the board side (valve lag <= 80 ms) before it is stopped
    assert run.returncode == EXIT["sensor"], run.stdout + run.stderr
    log = read_log(log_path)
    assert "SensorFault: board flagged a reading invalid (non-finite sensor value): finger 2 segment 1 flex reading" \
        in run.stderr, run.stderr
    assert "(board channel 2)" in run.stderr and "vented" in run.stderr
    assert "vent               sent, confirmed by the board" in run.stdout
    assert vr.event("vent_received") > vr.event("nan_injected")
    # the log is intact up to the faulty frame, which the board sent at its time 0.5 s
    assert 0.49 <= log["board_time_us"][-1] * 1e-6 <= 0.5 + 0.002
    assert summary_value(run.stdout, "log rows / dropped") == [len(log), 0]
    # both fingers were commanded before the fault, and the board vented them all
    for i in SEGMENTS:
        assert log[f"p_cmd_{i}"][-100:].max() > 0.0, f"segment {i} not commanded before the fault"
    final = gripper_final(vr)
    chambers = [float(x) for x in final["p_chamber_bar"].split(",")]
    assert len(chambers) == 4 and max(chambers) < 0.05, final


def test_gripper_config_errors_are_refused_with_file_line_and_key(tmp_path, link):
    # --gripper on a single-finger config: no [gripper] table (both programs)
    single = REPO / "examples" / "rig.toml"
    run = run_rig(APPS, single, "--gripper", "--duration", "1")
    assert run.returncode == EXIT["config"] and "has no [gripper] table" in run.stderr, run.stderr
    # an unknown key in [gripper] or in finger 2's segment tables: file:line:col: key
    cfg = write_gripper_config(tmp_path, str(link))
    text = cfg.read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("object = true", "object = true\nobjekt = true", 1))
    run = run_rig(APPS, bad, "--gripper", "--duration", "1")
    assert run.returncode == EXIT["config"], run.stderr
    assert re.search(r"bad\.toml:\d+:\d+: gripper\.objekt: unknown key", run.stderr), run.stderr
    bad.write_text(text.replace("valve_channel = 3", "valve_channel = 1", 1))
    run = run_rig(APPS, bad, "--gripper", "--duration", "1")
    assert run.returncode == EXIT["config"], run.stderr
    assert "gripper.segment[2].valve_channel: 1 is already segment[2]'s" in run.stderr, run.stderr
    run = run_rig(APPS, cfg, "--gripper", "--reference", "thesis-6", "--duration", "1")
    assert run.returncode == EXIT["config"] and "expected thesis-7 or sine:" in run.stderr, run.stderr


def test_the_grippers_offline_twin_takes_over_the_grasp_and_writes_the_record(tmp_path):
    """softgrip-rig --offline --gripper: the grasp simulator with the rig's signal path, no link.
    Its record has the gripper's four segments and reference; its commands start from the
    chambers at gripper.start_pressure_bar (the take-over) and stay within [0, p_max] and the
    slope limit; it says whether the object was held (to the bit against the rig's loop:
    OnePeriod.TheGrippersRigRunAndItsOfflineTwinAgreeToTheLastBit)."""
    cfg = write_gripper_config(tmp_path, str(tmp_path / "unused"))
    log_path = tmp_path / "twin.csv"
    run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", "1.0", "--log", str(log_path))
    assert run.returncode == EXIT["ok"], run.stdout + run.stderr
    assert re.search(r"offline run: 1000 periods of shaped-locked written to .*; object (held|dropped)", run.stdout), \
        run.stdout
    log = read_log(log_path)
    assert len(log["t"]) == 1000
    for name in REFERENCE_COLUMNS:
        assert name in log.dtype.names, name
    p_cmd = np.column_stack([log[f"p_cmd_{s}"] for s in SEGMENTS])
    assert p_cmd.min() >= 0.0 and p_cmd.max() <= P_MAX
    start = [float(v) for v in re.search(r"(?m)^start_pressure_bar\s*=\s*\[([^\]]*)\]",
                                         cfg.read_text()).group(1).split(",")]
    # the first command is the take-over: one period's slope (20 bar/s x 1 ms) from the measured
    # chambers, which read the start pressure with the sensor's noise (0.005 bar; 6 sigma here).
    # Starting from 0 bar instead would be 1 bar off.
    np.testing.assert_allclose(p_cmd[0], start + start, atol=0.02 + 0.03)
    assert np.abs(np.diff(p_cmd, axis=0)).max() <= 20.0 * 1e-3 + 1e-9


def test_the_gripper_run_reads_both_fingers_camera_tips_from_the_tip_stream(tmp_path, link):
    # [tip] source = "udp": softgrip-rig serves both fingers' tips (finger ids 0, 1) and the
    # shaped-locked controller reads them (use_camera_tips); softgrip-virtual-rig --gripper
    # --tip-udp sends both cameras' frames in the gripper frame. Each finger's recorded tip is
    # its camera's, on that finger's side: finger 1 on the +x side, finger 2 on the -x. (Whether
    # the object is held is not this test's: examples/gripper.toml's preset loses it behind the
    # slope limit with or without the tips.) Its offline twin records the same columns.
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cfg = write_gripper_config(tmp_path, str(link), watchdog_ms="1000", command_timeout_ms="2000",
                               source='"udp"', bind=f'"127.0.0.1:{port}"', max_age_ms="500")
    log_path = tmp_path / "tips.csv"
    with VirtualRig(APPS, cfg, link, "--gripper", "--tip-udp", f"127.0.0.1:{port}") as vr:
        run = run_rig(APPS, cfg, "--gripper", "--duration", "2", "--log", str(log_path))
        time.sleep(0.05)
    assert run.returncode == 0, run.stderr
    assert "tip stream on udp" in run.stdout
    assert "faults             none" in run.stdout
    log = read_log(log_path)
    assert {"tip_x_f1", "tip_y_f1", "tip_valid_f1", "tip_x_f2", "tip_valid_f2", "ctrl_x_tip1"} <= set(log.dtype.names)
    received, accepted, *refused = summary_value(run.stdout, "tip datagrams")
    assert accepted > 0 and sum(refused) == 0, (received, accepted, refused)
    t = controller_time(log)
    for f, side in ((1, +1.0), (2, -1.0)):
        valid = log[f"tip_valid_f{f}"] > 0
        assert valid[len(log) // 2:].all(), f  # after the first frames every period has a tip
        x, seq = log[f"tip_x_f{f}"][valid], log[f"tip_seq_f{f}"][valid]
        # a 60 Hz camera for 2 s: each frame's seq once, ~120 of them
        assert 60 <= len(np.unique(seq)) <= 130, (f, len(np.unique(seq)))
        # captured before the period that used it (the camera is 25 ms late) and
        # within tip.max_age_ms, on the controller's clock
        age = t[valid] - log[f"tip_t_f{f}"][valid]
        assert (age > 0.01).all() and (age < 0.5).all(), (f, age.min(), age.max())
        # in the gripper frame: holding the object at the start, finger 1's tip is on the +x side
        # of the object's centre line, finger 2's on the -x side
        assert (side * x[:50] > 0.003).all(), (f, x[:50])
    assert not np.array_equal(log["tip_x_f1"], log["tip_x_f2"])  # two streams, not one twice
    # The offline twin of the same config writes the rig's record, tip columns included: its
    # cameras stand in for the stream, each frame first used one latency (25 ms) after capture,
    # on its finger's side.
    twin_path = tmp_path / "twin.csv"
    twin_run = run_rig(APPS, cfg, "--gripper", "--offline", "--duration", "2", "--log", str(twin_path))
    assert twin_run.returncode == EXIT["ok"], twin_run.stdout + twin_run.stderr
    twin = read_log(twin_path)
    assert twin.dtype.names == log.dtype.names
    for f, side in ((1, +1.0), (2, -1.0)):
        valid = twin[f"tip_valid_f{f}"] > 0
        seq = twin[f"tip_seq_f{f}"]
        new = valid & np.r_[True, np.diff(seq) != 0]
        assert 115 <= new.sum() <= 120, (f, new.sum())  # 2 s of a 60 Hz camera
        age = twin["t"][new] - twin[f"tip_t_f{f}"][new]
        assert np.all(np.abs(age - 0.025) <= 0.001 + 1e-9), (f, age.min(), age.max())
        assert (side * twin[f"tip_x_f{f}"][valid][:50] > 0.003).all(), f
        assert np.all(twin[f"tip_x_f{f}"][~valid] == 0.0)
