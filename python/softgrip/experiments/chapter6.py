"""Thesis chapter 6 on the virtual rig: the tip under load (section 6.1) and Cartesian control
under kinematic uncertainty (section 6.3).

Section 6.1, the force experiment. The thesis finger with a rotational compliance at its base
and at the junction (the truth of this experiment: ``COMPLIANCE``), a load cell and a camera.
At fixed pressures the load cell intercepts the tip at several positions; each hold is
averaged once settled into one sample (flex angles, load-cell force, camera tip). The rigid
PCC tip from the measured angles and nominal lengths misses the camera's tip by more as the
force grows (the thesis's Fig 3-15); one least-squares fit of the two compliances over part
of the forces (``softgrip.finger.compliance``) then predicts the held-out ones.

Section 6.3, the controllers. The thesis's protocol: estimates of lengths, masses, stiffness,
damping and alpha at 70 % of the truth, the compliance on, a 0.2 N tip force over a window,
the camera's latency and noise. The adaptive Jacobian controller against task-space feedback
linearisation, on the path as printed (it leaves the finger's reach: ``softgrip workspace
--thesis 6``) and on the nearest reachable path of its shape that keeps the thesis's centre
(our documented choice: the same operating point, only smaller).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from .. import _core
from ..tip import control as cartesian
from ..finger.compliance import ComplianceData, deflected_tips, identify_compliance
from ..finger.model import Finger
from ..tip.workspace import THESIS_CHAPTER6_PATH, nearest_reachable_path
from .chapter6_setting import (  # the chapter's setting, also read as chapter6.NAME
    CAMERA, COMPLIANCE, DURATION, ESTIMATE_SCALE, FLEX_DELAY, FORCE, FORCE_WINDOW, P_MAX, TRANSIENT,
    random_finger, scaled_estimate, start_angles)
from . import chapter6_load as cn
from .report import ChapterReport

TITLE = "Interaction with the environment and Cartesian control"

# ---- section 6.1: the force experiment ---------------------------------------------------------

def _hold(rig, p, settle=1.5, average=0.5):
    """Hold pressures p until settled; the mean flex angles, load-cell force on the tip [N]
    and camera tip over the last `average` seconds (valid camera frames only)."""
    k_settle, k_avg = int(settle * 1000), int(average * 1000)
    out = rig.run(np.tile(np.asarray(p, float), (k_settle + k_avg, 1)))
    sl = slice(k_settle, None)
    valid = out["tip_camera_valid"][sl].astype(bool)
    _, first = np.unique(out["tip_camera_t"][sl][valid], return_index=True)
    cam = out["tip_camera"][sl][valid][first]
    return out["q"][sl].mean(axis=0), out["load_cell"][sl].mean(), cam.mean(axis=0), len(cam)


def _faces(finger: Finger, levels):
    """One load-cell face per contact level p_c [bar]: through the static tip at (p_c, p_c),
    half a millimetre further along the way the tip moves as the pressure rises, facing
    back against that motion (so more pressure pushes the tip into it)."""
    from ..tip.inverse_kinematics import static_angles
    faces = []
    for pc in levels:
        x0 = np.asarray(finger.tip(np.asarray(static_angles(finger, np.array([pc, pc])))))
        x1 = np.asarray(finger.tip(np.asarray(static_angles(finger, np.array([pc + 0.05, pc + 0.05])))))
        d = (x1 - x0) / np.linalg.norm(x1 - x0)
        faces.append((pc, x0 + 5e-4 * d, -d))
    return faces


def force_experiment(finger: Finger, compliance=COMPLIANCE, seed: int = 61,
                     levels=(0.4, 0.6, 0.8, 1.0), pushes=(0.15, 0.3, 0.45, 0.6, 0.75, 0.9)):
    """The load cell at one face per contact level (``_faces``), each held at p_c + push [bar]
    in both chambers; ComplianceData with one sample per hold in contact (thesis 6.1)."""
    q, F, tip, cell = [], [], [], []
    for i, (pc, point, normal) in enumerate(_faces(finger, levels)):
        cfg = {"seed": seed + i, "p_max": P_MAX, "camera": CAMERA,
               "base_compliance": compliance[0], "junction_compliance": compliance[1],
               "load_cell": {"enabled": True, "point": list(point), "normal": list(normal)}}
        rig = _core.VirtualRig(finger, cfg)
        for push in pushes:
            p = min(pc + push, P_MAX)
            qm, f, x, _ = _hold(rig, (p, p))
            if f < 0.01:       # the tip did not press the cell at this pressure
                continue
            q.append(qm)
            F.append(f * normal)  # the cell pushes the tip back along its normal
            tip.append(x)
            cell.append(point)
    return ComplianceData(q=np.array(q), force=np.array(F), tip=np.array(tip), cell=np.array(cell),
                          source="virtual rig, load cell")


def compliance_study(finger: Finger, seed: int = 61):
    """Fit on the forces below the median, predict the rest: (fit, hold-out RMS of the
    compliant and of the rigid model [m], data)."""
    data = force_experiment(finger, seed=seed)
    mag = np.linalg.norm(data.force, axis=1)
    fit_mask = mag <= np.median(mag)
    fit = identify_compliance(finger, data.subset(fit_mask))
    q, f, tip = data.q[~fit_mask], data.force[~fit_mask], data.tip[~fit_mask]
    pred, _ = deflected_tips(finger, q, f, fit.compliance)
    rigid, _ = deflected_tips(finger, q, f, np.zeros(finger.n))
    rms = lambda a: float(np.sqrt(np.mean((a - tip) ** 2)))
    return fit, rms(pred), rms(rigid), data


# ---- section 6.3: the controllers --------------------------------------------------------------

def chapter6_rig(finger: Finger, seed: int, compliance=COMPLIANCE, force=FORCE, window=FORCE_WINDOW):
    return _core.VirtualRig(finger, {
        "seed": seed, "p_max": P_MAX, "camera": CAMERA,
        "base_compliance": compliance[0], "junction_compliance": compliance[1],
        "force": {"enabled": True, "start": window[0], "end": window[1], "force": list(force)}})


def reachable_thesis_path(finger: Finger):
    """The nearest reachable copy of the chapter-6 path that keeps its centre (max_shift 0)."""
    near = nearest_reachable_path(finger, THESIS_CHAPTER6_PATH, P_MAX, max_shift=0.0)
    e = near.ellipse
    w = 2 * np.pi / e.period
    return cartesian.ellipse(e.centre, e.amplitudes, (w, w), (0.0, e.phase)), near


@dataclass
class Comparison:
    adaptive: cartesian.TipRunResult
    fl: cartesian.TipRunResult
    rmse_adaptive: float
    rmse_fl: float
    kin_error_start: float   # |Y_k(q) L_hat - tip| over the first second [m] (mean)
    kin_error_end: float     # ... over the last second


def _rmse(run, transient):
    keep = run.t >= transient
    return float(np.sqrt(np.mean(np.sum(run.error[keep] ** 2, axis=1))))


def compare(finger: Finger, reference, seed: int, q0, duration: float = DURATION,
            transient: float = TRANSIENT, estimate: Optional[Finger] = None, compliance=None) -> Comparison:
    """Both controllers from the same (70 %) estimate on the same rig and seed; the adaptive
    one's load observer with ``compliance`` (base, junction) [rad/(N m)] (None: 0, the load
    is then invisible to it)."""
    est = estimate or scaled_estimate(finger)
    extra = {"angle_lag": FLEX_DELAY}
    if compliance is not None:
        extra["compliance"] = list(np.asarray(compliance, float))
    ada = cartesian.simulate(chapter6_rig(finger, seed),
                             cartesian.CartesianAdaptiveController(est, p_max=P_MAX, **extra),
                             reference, duration, q0=q0)
    fl = cartesian.simulate(chapter6_rig(finger, seed), cartesian.CartesianFlController(est, p_max=P_MAX),
                            reference, duration, q0=q0)
    kin = np.c_[ada.signals["xk_hat"], ada.signals["yk_hat"]]
    d = np.linalg.norm(kin - ada.tip, axis=1)
    return Comparison(ada, fl, _rmse(ada, transient), _rmse(fl, transient),
                      float(d[ada.t < 1.0].mean()), float(d[ada.t >= ada.t[-1] - 1.0].mean()))


# ---- the chapter -------------------------------------------------------------------------------

def _plots(out: Path, comps: dict, comp_fit, data) -> list:
    from matplotlib.figure import Figure

    from ..plot.figure import save_figure
    from ..plot.tip import plot_compliance

    figs = [Path(plot_compliance(comp_fit, out / "ch6_force_error.png"))]
    for name, c in comps.items():
        fig = Figure(figsize=(9, 9), layout="tight")
        axes = fig.subplots(3, 1, sharex=True)
        for ax, j, lab in ((axes[0], 0, "x"), (axes[1], 1, "y")):
            ax.plot(c.adaptive.t, c.adaptive.xd[:, j] * 1e3, "k--", lw=1, label="reference")
            ax.plot(c.adaptive.t, c.adaptive.tip[:, j] * 1e3,
                    label=f"adaptive Jacobian (RMSE {c.rmse_adaptive * 1e3:.2f} mm)")
            ax.plot(c.fl.t, c.fl.tip[:, j] * 1e3, label=f"feedback linearisation (RMSE {c.rmse_fl * 1e3:.2f} mm)")
            ax.set_ylabel(f"{lab} [mm]")
        L = np.c_[c.adaptive.signals["length_hat_1"], c.adaptive.signals["length_hat_2"]]
        axes[2].plot(c.adaptive.t, L * 1e3)
        axes[2].set_ylabel("L_hat [mm]")
        axes[2].set_xlabel("t [s]")
        for ax in axes:
            for tw in FORCE_WINDOW:
                ax.axvline(tw, color="0.5", ls=":", lw=1)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[0].set_title(f"{name}: estimates at 70 %, compliance, 0.2 N over the dotted window")
        figs.append(save_figure(fig, out / f"ch6_tracking_{name}.png", dpi=100))
        fig = Figure(figsize=(6, 6), layout="tight")
        ax = fig.subplots()
        kin = np.c_[c.adaptive.signals["xk_hat"], c.adaptive.signals["yk_hat"]]
        ax.plot(c.adaptive.xd[:, 0] * 1e3, c.adaptive.xd[:, 1] * 1e3, "k--", lw=1, label="reference")
        ax.plot(c.adaptive.tip[:, 0] * 1e3, c.adaptive.tip[:, 1] * 1e3, lw=1, label="tip (adaptive)")
        ax.plot(kin[:, 0] * 1e3, kin[:, 1] * 1e3, lw=1, label="Y_k(q) L_hat")
        ax.plot(c.fl.tip[:, 0] * 1e3, c.fl.tip[:, 1] * 1e3, lw=1, label="tip (FL)")
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.legend(fontsize=8)
        figs.append(save_figure(fig, out / f"ch6_path_{name}.png", dpi=100))
    return figs


def _load_plots(out: Path, load_rows) -> list:
    """One figure per held path of the load-rejection table, on its last plant: the path, the
    true tips of the adaptive controller (without and with the load) and of feedback
    linearisation (with it), their errors and the observed against the applied force."""
    from ..plot.tip import plot_tip_runs
    last = {}
    for r in load_rows:
        if r["held"]:
            last[r["path"]] = r  # rows come ideal then virtual: keep the last plant
    figs = []
    for pname, r in last.items():
        runs = {"adaptive, 0.2 N": (r["runs"]["adaptive_load"].result, r["adaptive_load"]),
                "adaptive, no load": (r["runs"]["adaptive"].result, r["adaptive"]),
                "feedback linearisation, 0.2 N": (r["runs"]["fl_load"].result, r["fl_load"])}
        slug = "ch6_shrunk" if pname.startswith("ch6") else "ellipse"
        title = (f"{r['finger']} finger, {pname}, {r['plant']} plant: estimates at 70 %, the identified compliance,\n"
                 f"{np.hypot(*FORCE):g} N along +x over the shaded window; RMSE of the true tip, t >= {TRANSIENT:g} s "
                 "(issue 24: <= 0.5 mm without the load, <= 1 mm with it)")
        figs.append(Path(plot_tip_runs(runs, FORCE_WINDOW, out / f"ch6_load_{slug}.png", title)))
    return figs


def _rmse_table(out: Path, comps: dict) -> Path:
    rows = [{"path": k, "controller": ctrl, "rmse_mm": 1e3 * v}
            for k, c in comps.items() for ctrl, v in (("adaptive_jacobian", c.rmse_adaptive),
                                                       ("feedback_linearisation", c.rmse_fl))]
    table = out / "ch6_rmse.csv"
    with open(table, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["path", "controller", "rmse_mm"])
        w.writeheader()
        w.writerows(rows)
    return table


def _checks(fit, hold_rms: float, rigid_rms: float, comps: dict, load_rows: list) -> dict:
    c_true = np.asarray(COMPLIANCE)
    z = (fit.compliance - c_true) / fit.std_error
    rel = np.abs(fit.compliance / c_true - 1)
    r = comps["reachable"]
    return {
        "compliance within 5 % of the truth": bool(np.all(rel < 0.05)),
        "truth inside 3 standard errors": bool(np.all(np.abs(z) < 3)),
        "compliant model predicts held-out forces 5x better than rigid PCC": bool(hold_rms * 5 < rigid_rms),
        "adaptive beats feedback linearisation (reachable path)": bool(r.rmse_adaptive < r.rmse_fl),
        "kinematic estimate converges towards the camera's tip": bool(r.kin_error_end < 0.5 * r.kin_error_start),
        "adaptive beats feedback linearisation under the load (every held path)": bool(all(
            x["adaptive_load"] < x["fl_load"] for x in load_rows if x["held"])),
        "commands within [0, p_max]": bool(all(
            (c.adaptive.p_cmd.min() >= 0) and (c.adaptive.p_cmd.max() <= P_MAX + 1e-12) for c in comps.values())),
    }


def _force_lines(fit, hold_rms: float, rigid_rms: float, data) -> list[str]:
    """Section 6.1: the compliance identified against the truth, the held-out prediction."""
    c_true = np.asarray(COMPLIANCE)
    z = (fit.compliance - c_true) / fit.std_error
    return [
        "### 6.1 The tip under load", "",
        f"Thesis finger, base and junction compliance {COMPLIANCE[0]:g} and {COMPLIANCE[1]:g} rad/(N m) "
        f"(the truth), a load cell met at four poses (contact at 0.4..1.0 bar, pushed by up to 0.9 bar more), camera "
        f"{CAMERA['rate']:g} Hz, {CAMERA['noise'] * 1e3:g} mm noise; {len(data)} holds in contact.", "",
        "| joint | identified [rad/(N m)] | std. error | truth | z |", "|---|---|---|---|---|",
        *[f"| {name} | {fit.compliance[i]:.3f} | {fit.std_error[i]:.3f} | {c_true[i]:g} | {z[i]:+.2f} |"
          for i, name in enumerate(("base", "junction"))],
        "",
        f"Fitted on the forces up to the median; on the others the compliant model's tip RMS error is "
        f"{hold_rms * 1e3:.3f} mm against {rigid_rms * 1e3:.2f} mm for rigid PCC with the nominal lengths.", "",
    ]


def _control_lines(comps: dict, near) -> list[str]:
    """Section 6.3: both controllers on the reachable path and on the path as printed."""
    e = near.ellipse
    r = comps["reachable"]
    return [
        "### 6.3 Cartesian control", "",
        "Estimates at 70 % (lengths, masses, stiffness, damping, alpha), the compliance on, "
        f"{np.hypot(*FORCE):g} N from {FORCE_WINDOW[0]:g} to {FORCE_WINDOW[1]:g} s, the camera's latency "
        f"({CAMERA['latency'] * 1e3:g} ms) and noise; {DURATION:g} s, RMSE of the true tip over t >= {TRANSIENT:g} s. "
        "The path as printed leaves the reach of the 67 + 77 mm finger (by up to 22 mm: "
        "`softgrip workspace --thesis 6`); the reachable path is the largest copy of it that fits "
        f"around the same centre: amplitudes {e.amplitudes[0] * 1e3:.1f} x {e.amplitudes[1] * 1e3:.1f} mm "
        f"(scale {near.scale:.3f}). The thesis does not print its Table 5.2; this one stands alone.", "",
        "| path | adaptive Jacobian [mm] | feedback linearisation [mm] |", "|---|---|---|",
        *[f"| {k} | {c.rmse_adaptive * 1e3:.2f} | {c.rmse_fl * 1e3:.2f} |" for k, c in comps.items()],
        "",
        f"Kinematic estimate Y_k(q) L_hat against the true tip (reachable path): "
        f"{r.kin_error_start * 1e3:.1f} mm in the first second, {r.kin_error_end * 1e3:.2f} mm in the last.",
    ]


def _load_lines(load_rows: list, load_steps: list, load_figs: list, figs: list) -> list[str]:
    """Section 6.4 (not in the thesis): load rejection in the task space and the 5 mm step."""
    return [
        "", "### 6.4 Load rejection in the task space (not in the thesis)", "",
        "The adaptive Jacobian controller with its camera load observer (docs/control.md, \"Load rejection\"), "
        "the compliance identified in 6.1, against feedback linearisation, on paths the finger holds at rest "
        f"with and without the load; {DURATION:g} s, RMSE of the true tip over t >= {TRANSIENT:g} s, "
        f"{np.hypot(*FORCE):g} N along +x from {FORCE_WINDOW[0]:g} to {FORCE_WINDOW[1]:g} s. Plant `ideal`: "
        "no valve lag, no sensor noise or filter, a noise-free camera; `virtual`: this chapter's rig. "
        "Issue 24's targets: <= 0.5 mm without load, <= 1 mm with it, offset <= 0.2 mm one second after "
        "the load came on, the lengths within 1 %.", "",
        *cn.TABLE_HEADER, *[cn.row_line(x) for x in load_rows], "",
        *[f"![{p.stem}]({p.name})" for p in load_figs], "",
        "The 5 mm step of the reference (issue 24: within max(2 %, 0.2 mm) within 1 s, overshoot <= 10 %; "
        "`python bench/cartesian_step_study.py` for every finger):", "",
        *cn.STEP_HEADER, *[cn.step_line(x) for x in load_steps],
        "", *[f"![{p.stem}]({p.name})" for p in figs if p not in load_figs]]


def run(out: Path, *, quick: bool = False, progress: Optional[Callable] = None) -> ChapterReport:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    finger = Finger.thesis()
    step = (lambda d, label: progress(d, 5, label)) if progress else (lambda d, label: None)
    step(0, "force experiment")
    fit, hold_rms, rigid_rms, data = compliance_study(finger)
    step(1, "reachable path")
    reach_ref, near = reachable_thesis_path(finger)
    printed = cartesian.thesis_path()
    comps = {}
    step(2, "controllers, reachable path")
    comps["reachable"] = compare(finger, reach_ref, seed=62, q0=start_angles(finger, reach_ref),
                                 compliance=fit.compliance)
    step(3, "controllers, path as printed")
    comps["as_printed"] = compare(finger, printed, seed=63, q0=start_angles(finger, printed),
                                  compliance=fit.compliance)
    step(4, "load rejection: the numbers")
    load_rows, load_steps = cn.finger_rows("thesis", finger, fit.compliance,
                                           ("ideal",) if quick else ("ideal", "virtual"), seed=64)
    figs = _plots(out, comps, fit, data)
    load_figs = _load_plots(out, load_rows)
    figs += load_figs
    table = _rmse_table(out, comps)
    checks = _checks(fit, hold_rms, rigid_rms, comps, load_rows)
    lines = (_force_lines(fit, hold_rms, rigid_rms, data) + _control_lines(comps, near)
             + _load_lines(load_rows, load_steps, load_figs, figs))
    step(5, "done")
    return ChapterReport(chapter=6, title=TITLE, markdown="\n".join(lines), tables={"rmse": table},
                         figures=figs, checks=checks)
