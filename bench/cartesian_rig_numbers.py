"""The adaptive Jacobian fingertip controller over the wire (issue 24 item 3, docs/control.md
"Load rejection over the pty rig"): softgrip-rig --controller cartesian-adaptive on a real pty
against softgrip-virtual-rig --tip-udp (the board and the camera's tip stream, 60 Hz / 25 ms),
beside the same controller in the rig's offline twin (softgrip-rig --offline) and in the
Python simulations of bench/cartesian_numbers.py (softgrip.experiments.chapter6_load: the ideal plant
and the virtual one).

Setting (chapter 6, as softgrip.experiments.chapter6_load): the thesis finger as the plant, the
controller's model at 70 % (lengths, masses, K, D, alpha; given to the rig with --params),
base and junction compliance 2 and 3 rad/(N m), the 12 x 10 mm ellipse of
``cartesian_numbers.ellipse_path`` (omega 1 rad/s; held at rest with and without the load),
20 s, with and without 0.2 N along +x from 5 to 15 s. The controller's observer compliance:
none (0) or the fit of ``chapter6.compliance_study`` (the virtual rig's load-cell holds, what
``softgrip identify-compliance`` fits) written as its JSON file and given as
``compliance = "fit.json"`` in [controller.cartesian_adaptive]; angle_lag_ms = the virtual
rig's flex delay.

The pty rig is judged by the plant's true tip (softgrip-virtual-rig --truth-log, joined to the
rig's log on the board clock, t >= 2 s) and, as its twin, from its log: the camera's tip (each frame once, at its
capture time) against the reference at that time, t >= 2 s. That includes the camera's
noise (0.2 mm per axis), so the table also gives sqrt(RMSE^2 - 2 sigma^2), the tip's own
error if the noise is white and independent of it. The Python rows are the plant's true tip
over t >= 2 s (ideal: noise-free camera).

With --camera-noise-mm 0 the virtual rig's camera is exact (the rig, its twin and the Python
virtual plant), so the camera's tip at its capture time is the true tip and the rig's
numbers need no correction.

With --fingers S the same runs are made on the seven fingers of chapter6_load.fingers(S)
(the thesis finger, docs/control.md's three random fingers and three from seed S), each its
own plant over the pty (``[virtual_rig] finger``, a parameter file) and in the twin, on its
own ellipse (``chapter6_load.ellipse_path``), told its model at 70 % and the compliance fitted
from its own load-cell holds.

    python bench/cartesian_rig_numbers.py [--duration 20] [--seed 7] [--fl] [--camera-noise-mm 0.2]
                                          [--fingers S] [--only-identified]
"""

from __future__ import annotations

import argparse
import json
import re
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from softgrip.tip import control as cartesian
from softgrip.experiments import chapter6_load as cn
from softgrip.experiments import chapter6
from softgrip.finger.model import Finger
from softgrip.rig.record import read

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from rig_harness import VirtualRig, find_apps, read_log, read_truth_log, true_tip_rmse  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CAMERA_NOISE = chapter6.CAMERA["noise"]  # [m] per axis (--camera-noise-mm sets it)
TRANSIENT = chapter6.TRANSIENT


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def write_params(path: Path, est: Finger) -> None:
    """A finger as a `softgrip identify --out` parameter file (the controller's --params, the
    plant's [virtual_rig] finger)."""
    path.write_text(json.dumps({"lengths": list(est.lengths), "masses": list(est.masses),
                                "stiffness": list(est.stiffness), "damping": list(est.damping),
                                "alpha": list(est.alpha), "gravity": list(est.gravity)}))


def rig_config(d: Path, link: Path, port: int, centre, amp, q0, load: bool, compliance_file: str | None,
               seed: int, observer=(), plant_file: str | None = None) -> Path:
    """examples/rig.toml with chapter 6's virtual rig (softgrip.experiments.chapter6_load 'virtual':
    the plant's defaults, its compliance and load, the camera) and the tip stream."""
    text = (REPO / "examples" / "rig.toml").read_text()
    text = re.sub(r'(?m)^device = "[^"]*"', f'device = "{link}"', text)
    # the plant's own defaults (softgrip.experiments.chapter6_load' virtual plant sets no noise keys)
    text = re.sub(r"(?m)^(flex_noise|pressure_noise) = .*\n", "", text)

    def sub(key, value):
        nonlocal text
        text, n = re.subn(rf"(?m)^{key} = [^#\n]*", f"{key} = {value} ", text)
        assert n == 1, key

    # a busy host: the sensor watchdog is not what is measured here
    sub("watchdog_ms", "500")
    sub("command_timeout_ms", "2000")
    sub("seed", str(seed))
    sub("q0_rad", f"[{q0[0]:.9f}, {q0[1]:.9f}]")
    sub("enabled", "true")
    sub("noise", repr(CAMERA_NOISE))
    sub("source", '"udp"')
    sub("bind", f'"127.0.0.1:{port}"')
    sub("max_age_ms", "200")
    sub("reference", f'"ellipse:{centre[0]:.9f},{centre[1]:.9f},{amp[0]},{amp[1]},1.0"')
    vr = (f"base_compliance = {chapter6.COMPLIANCE[0]}\njunction_compliance = {chapter6.COMPLIANCE[1]}\n")
    if plant_file:
        vr += f'finger = "{plant_file}"\n'
    text = text.replace("\n[virtual_rig.camera]", vr + "\n[virtual_rig.camera]", 1)
    extra = "[controller.cartesian_adaptive]\n"
    extra += f"angle_lag_ms = {chapter6.FLEX_DELAY * 1e3:.6f}\n"
    if compliance_file:
        extra += f'compliance = "{compliance_file}"\n'
    extra += "".join(f"{kv}\n" for kv in observer)
    text = text.replace("\n[reference]", "\n" + extra + "\n[reference]", 1)
    if load:
        w = chapter6.FORCE_WINDOW
        text += (f"\n[virtual_rig.force]\nenabled = true\nstart = {w[0]}\nend = {w[1]}\n"
                 f"force = [{chapter6.FORCE[0]}, {chapter6.FORCE[1]}]\n")
    path = d / "rig.toml"
    path.write_text(text)
    return path


def frame_rmse(t, tip_t, tip_x, tip_y, valid, xd_x, xd_y, t_from=TRANSIENT):
    """(RMSE [m] of the camera's tip against x_d at its capture time, frames): each valid frame
    once (rows repeat a frame's tip bit for bit until the next), t >= t_from."""
    new = np.r_[True, (np.diff(tip_x) != 0) | (np.diff(tip_y) != 0)]
    first = np.flatnonzero((valid > 0) & new & (t >= t_from))
    tt = tip_t[first]
    e = np.hypot(tip_x[first] - np.interp(tt, t, xd_x), tip_y[first] - np.interp(tt, t, xd_y))
    return float(np.sqrt(np.mean(e ** 2))), len(e)


def log_numbers(log_path: Path, lengths):
    """From a rig log: the camera-tip RMSE and frames, the observed force's mean over [6, 15) s
    [N], the largest |L_hat / L - 1| there and the observer's load jumps in the run."""
    c = read(log_path).columns
    t = (c["board_time_us"] - c["board_time_us"][0]) * 1e-6  # the controller's clock
    rmse, frames = frame_rmse(t, c["tip_t"], c["tip_x"], c["tip_y"], c["tip_valid"], c["xd_x"], c["xd_y"])
    win = (t >= chapter6.FORCE_WINDOW[0] + 1.0) & (t < chapter6.FORCE_WINDOW[1])
    if "ctrl_fx_obs" not in c or not win.any():
        return rmse, frames, None, None, 0
    f = np.array([c["ctrl_fx_obs"][win].mean(), c["ctrl_fy_obs"][win].mean()])
    L = np.c_[c["ctrl_length_hat_1"][win], c["ctrl_length_hat_2"][win]]
    return rmse, frames, f, float(np.max(np.abs(L / np.asarray(lengths) - 1))), int(c["ctrl_load_jumps"].max())


def denoised(rmse: float) -> float:
    return float(np.sqrt(max(rmse ** 2 - 2 * CAMERA_NOISE ** 2, 0.0)))


def rig_run(apps, d: Path, args, load, compliance_file, controller, offline: bool):
    port = free_udp_port()
    link = d / "vrig"
    cfg = rig_config(d, link, port, args.centre, args.amp, args.q0, load, compliance_file, args.seed, args.set,
                     args.plant_file)
    log = d / ("offline.csv" if offline else "run.csv")
    cmd = [str(apps / "softgrip-rig"), "--config", str(cfg), "--params", str(d / "params.json"),
           "--controller", controller, "--duration", str(args.duration), "--log", str(log)]
    truth = d / "truth.csv"
    if offline:
        r = subprocess.run(cmd + ["--offline"], capture_output=True, text=True, timeout=600)
    else:
        with VirtualRig(apps, cfg, link, "--tip-udp", f"127.0.0.1:{port}", "--truth-log", str(truth),
                        duration=args.duration + 30):
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=args.duration + 60)
    if r.returncode != 0:
        sys.exit(f"softgrip-rig exit {r.returncode}: {r.stderr.strip()}")
    true_rmse = None if offline else true_tip_rmse(read_log(log), read_truth_log(truth), TRANSIENT)[0]
    return (*log_numbers(log, args.finger.lengths), true_rmse)


def python_rmse(finger, ref, plant, compliance, load, controller, seed, duration):
    """softgrip.experiments.chapter6_load.run for `duration` s: the true tip's RMSE over t >= 2 s and
    the camera-tip one the rig's logs are judged by."""
    r = cartesian.simulate(cn.rig(finger, plant, seed, cn.FORCE if load else np.zeros(2)),
                           cn.controller(controller, finger, np.asarray(compliance, float), plant), ref,
                           duration, q0=chapter6.start_angles(finger, ref))
    keep = r.t >= TRANSIENT
    cam = r.camera
    by_camera, _ = frame_rmse(r.t, cam["tip_t"], cam["tip_x"], cam["tip_y"], cam["tip_valid"], r.xd[:, 0], r.xd[:, 1])
    return float(np.sqrt(np.mean(np.sum(r.error[keep] ** 2, axis=1)))), by_camera


HEADER = ("| finger | controller | observer compliance | load | pty rig: true tip [mm] | pty rig: camera [mm] "
          "| offline twin: camera [mm] | Python ideal: true tip (camera) [mm] | Python virtual: true tip (camera) [mm] "
          "| pty rig / ideal (true tip / true tip) | pty rig: observed force 6-15 s [N], max L error, load jumps |")


def finger_rows(apps, root: Path, name: str, finger: Finger, args, cases):
    """The table's rows of one finger (its plant, path, estimate and fitted compliance)."""
    ref, amp, centre = cn.ellipse_path(finger)
    if ref is None:
        print(f"| {name} | no 12 x 10 mm ellipse held with and without the load: not run |", flush=True)
        return
    args.finger, args.centre, args.amp = finger, centre, amp
    args.q0 = chapter6.start_angles(finger, ref)
    fit, *_ = chapter6.compliance_study(finger)  # from the load-cell holds' camera
    fdir = root / name.replace(" ", "_").replace("#", "")
    fdir.mkdir()
    write_params(fdir / "params.json", chapter6.scaled_estimate(finger))
    write_params(fdir / "plant.json", finger)
    args.plant_file = None if name == "thesis" else str(fdir / "plant.json")
    (fdir / "fit.json").write_text(json.dumps(fit.to_dict()))
    mm = lambda v: f"{v * 1e3:.2f}"  # noqa: E731
    for controller, with_c in cases:
        for load in (False, True):
            d = fdir / f"{controller}-{int(with_c)}-{int(load)}"
            d.mkdir()
            (d / "params.json").write_text((fdir / "params.json").read_text())
            cfile = str(fdir / "fit.json") if with_c else None
            rig, frames, f_obs, lerr, jumps, rig_true = rig_run(apps, d, args, load, cfile, controller, offline=False)
            off, *_ = rig_run(apps, d, args, load, cfile, controller, offline=True)
            pc = fit.compliance if with_c else np.zeros(2)
            pname = "adaptive" if controller == "cartesian-adaptive" else "fl"
            ideal, ideal_cam = python_rmse(finger, ref, "ideal", pc, load, pname, args.seed, args.duration)
            virt, virt_cam = python_rmse(finger, ref, "virtual", pc, load, pname, args.seed, args.duration)
            # c = 0: the force is not observable and the observer's jump count means nothing
            jump_text = f"{jumps} jumps" if with_c else "-"
            est = "-" if f_obs is None else f"({f_obs[0]:.3f}, {f_obs[1]:.3f}), {lerr * 100:.2f} %, {jump_text}"
            print(f"| {name} | {controller} | {'identified' if with_c else 'none (0)'} | {'0.2 N 5-15 s' if load else 'none'} "
                  f"| {mm(rig_true)} | {mm(rig)} ({frames} frames; {mm(denoised(rig))} noise removed) "
                  f"| {mm(off)} ({mm(denoised(off))}) | {mm(ideal)} ({mm(ideal_cam)}) | {mm(virt)} ({mm(virt_cam)}) "
                  f"| {rig_true / ideal:.1f}x | {est} |", flush=True)


def main():
    global CAMERA_NOISE
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=chapter6.DURATION)
    ap.add_argument("--seed", type=int, default=7, help="the virtual rig's noise seed (rig, twin, Python)")
    ap.add_argument("--fl", action="store_true", help="also feedback linearisation (no compliance)")
    ap.add_argument("--camera-noise-mm", type=float, default=CAMERA_NOISE * 1e3)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a [controller.cartesian_adaptive] key for the rig and its twin (TOML), e.g. timing_noise_ms=15")
    ap.add_argument("--only-identified", action="store_true", help="only the runs with the identified compliance")
    ap.add_argument("--fingers", type=int, default=None, metavar="S",
                    help="the seven fingers of chapter6_load.fingers(S), each its own plant (default: the thesis finger)")
    args = ap.parse_args()
    CAMERA_NOISE = args.camera_noise_mm * 1e-3
    apps = find_apps()
    if apps is None:
        sys.exit("softgrip-rig / softgrip-virtual-rig not found (build them, or set SOFTGRIP_APPS_DIR)")
    chapter6.CAMERA = dict(chapter6.CAMERA, noise=CAMERA_NOISE)  # the Python virtual plant's camera
    cases = [("cartesian-adaptive", True)] if args.only_identified else \
        [("cartesian-adaptive", False), ("cartesian-adaptive", True)]
    if args.fl:
        cases.append(("cartesian-fl", False))
    fingers = [("thesis", Finger.thesis())] if args.fingers is None else cn.fingers(args.fingers)
    print(f"12 x 10 mm ellipse per finger, {args.duration:g} s, camera noise {args.camera_noise_mm:g} mm, "
          f"rig keys {args.set}, the compliance fitted per finger")
    print(HEADER)
    print("|---" * (HEADER.count("|") - 1) + "|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, finger in fingers:
            finger_rows(apps, Path(tmp), name, finger, args, cases)


if __name__ == "__main__":
    main()
