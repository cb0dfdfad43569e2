"""Chapter 7 of the thesis: in-hand manipulation of a held object by two soft fingers.

The protocol of section 7.5: a 20 mm, 20 g square held between two thesis fingers whose bases
are 200 mm apart; the shaped-and-locked controller (Tables 6.1, 6.2) follows
X_Ed = (20, 0) mm and X_Ld = (10 + 10 sin 3t, 81 - 17 sin 3t) mm with 0.3 N on both fingertips
from t = 1 s. Steps:

1. both tips' references against both fingers' workspaces (``softgrip.hands.workspace``):
   reachable as printed from 3 bar, not under the rig's 2 bar (the nearest reachable locked
   path at 2 bar is reported);
2. the plant the thesis simulated (no valve lag, no sensor noise: none is mentioned), the
   printed references: RMSE of the locked and shaped systems next to Table 6.4, the object's
   own pose error, held throughout;
3. the same on the virtual rig (valve lag, flex and pressure noise and filter, a camera on
   each finger): held, RMSE beside;
4. too little gripping force and too little friction: the object drops, and the run says so;
5. a map over gripping-spring stiffness and friction of where the grasp holds;
6. figures like Figs 6-6 to 6-13 (both fingers' pressures), the object's pose, a GIF.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from ..hands import grasp, shaped_locked as grasp_control
from ..finger.model import Finger
from ..hands.workspace import THESIS_CHAPTER7_LOCKED, THESIS_CHAPTER7_SHAPED, check_grasp, nearest_reachable_grasp
from ..plot.grasp import animate, plot_grasp_map, plot_object, plot_pressures, plot_systems
from .report import ChapterReport

TITLE = "In-hand object manipulation with two soft fingers"

#: Table 6.4 (simulated, adaptive-sliding): RMSE [m] per axis (x, y).
TABLE_6_4 = {"locked": (0.56e-3, 4.7e-3), "shaped": (3.9e-3, 0.66e-3)}
DURATION = 10.0
#: The gripping spring's design point (the rule of grasp_control.gripping_spring_stiffness):
#: objects up to 50 g, friction assumed 0.8 (the plant's pads have 1.0), safety factor 2.
DESIGN_MASS, DESIGN_FRICTION, SAFETY = 0.050, 0.8, 2.0
RIG_P_MAX = 2.0


def design_stiffness(mass: float = DESIGN_MASS, friction: float = DESIGN_FRICTION,
                     safety: float = SAFETY) -> float:
    return grasp_control.gripping_spring_stiffness(mass, friction, THESIS_CHAPTER7_SHAPED[0], safety)


#: The gains on the thesis's plant: the default preset with the protocol's shaped damping and
#: sliding rates, the squeeze fed forward (docs/control.md, "In-hand manipulation"). The thesis
#: preset (Tables 6.1/6.2 read in SI) is run beside them.
GAINS = dict(preset="default", kd_E=2.0, k_E=4.0, lambda_2=6.0, lambda_1=6.0, kv_L=1.5,
             gripping_feedforward=True)
#: On the virtual rig: the same gains with the valve lag led and the flex filter's lag undone
#: (the "virtual_rig" preset: docs/control.md, "Holding the grasp through the valve lag").
RIG_GAINS = dict(preset="virtual_rig")


def controller(finger: Finger, gripping_stiffness: Optional[float] = None, plant: str = "ideal", **gains):
    K_s = design_stiffness() if gripping_stiffness is None else gripping_stiffness
    base = {} if gains.get("preset") == "thesis" else RIG_GAINS if plant == "virtual" else GAINS
    g = dict(base, p_max=grasp.P_MAX_THESIS, gripping_stiffness=K_s)
    g.update(gains)
    return grasp_control.ShapedLockedController(finger, finger, **g)


@lru_cache(maxsize=8)
def _start_angles(finger_key: tuple) -> np.ndarray:
    finger = Finger.from_dict(dict(finger_key))
    return grasp.start_angles(finger, finger, grasp.thesis_reference(), grasp.P_MAX_THESIS)


def run_protocol(finger: Finger, plant: str, duration: float = DURATION, seed: int = 71,
                 gripping_stiffness: Optional[float] = None, config: Optional[dict] = None, **gains):
    ref = grasp.thesis_reference()
    use_camera = plant == "virtual"
    K_s = design_stiffness() if gripping_stiffness is None else gripping_stiffness
    ctrl = controller(finger, K_s, plant, use_camera_tips=use_camera, **gains)
    rig = grasp.thesis_gripper(finger, finger, plant=plant, seed=seed, config=config)
    # the inverse kinematics once per finger (it is most of a run's cost), the squeeze per run
    q0 = _start_angles(tuple((k, tuple(v)) for k, v in finger.to_dict().items()))
    p0 = grasp.grasp_pressures(finger, finger, q0, ref, K_s * float(np.linalg.norm(ref.at(0.0)["xE"])))
    return grasp.simulate(rig, ctrl, ref, duration, q0=q0, p0=p0)


@dataclass
class GraspMap:
    stiffness: np.ndarray
    friction: np.ndarray
    held: np.ndarray
    drop_time: np.ndarray


def grasp_map(finger: Finger, stiffness, friction, duration: float) -> GraspMap:
    held = np.zeros((len(stiffness), len(friction)), dtype=bool)
    drop = np.full(held.shape, -1.0)
    for i, k in enumerate(stiffness):
        for j, mu in enumerate(friction):
            r = run_protocol(finger, "ideal", duration, gripping_stiffness=float(k),
                             config={"contact": {"friction": float(mu)}})
            held[i, j] = not r.dropped
            drop[i, j] = r.drop_time
    return GraspMap(np.asarray(stiffness, float), np.asarray(friction, float), held, drop)


def _reach(finger):
    t, locked = THESIS_CHAPTER7_LOCKED.sample(61)  # 2 degrees of phase per sample
    checks = {pm: check_grasp(finger, finger, t, locked, THESIS_CHAPTER7_SHAPED, pm)
              for pm in (RIG_P_MAX, grasp.P_MAX_THESIS)}
    near = nearest_reachable_grasp(finger, finger, THESIS_CHAPTER7_LOCKED, THESIS_CHAPTER7_SHAPED, RIG_P_MAX,
                                   samples=90)
    return checks, near


def _rmse_row(name, r):
    lx, ly = r.rmse_locked() * 1e3
    sx, sy = r.rmse_shaped() * 1e3
    ox, oy, oa = r.rmse_object()
    return {"run": name, "locked_x_mm": lx, "locked_y_mm": ly, "shaped_x_mm": sx, "shaped_y_mm": sy,
            "object_x_mm": ox * 1e3, "object_y_mm": oy * 1e3, "object_angle_deg": np.degrees(oa),
            "dropped": r.dropped, "drop_time_s": r.drop_time,
            "max_slip_mm": float(r.slip[-1].max() * 1e3)}


def _weak_grips(finger: Finger) -> dict:
    """Too little grip: the thesis preset, no gripping spring, friction 0.1."""
    return {
        "thesis preset (Tables 6.1/6.2 in SI)": run_protocol(finger, "ideal", 4.0, preset="thesis"),
        "no gripping spring": run_protocol(finger, "ideal", 4.0, gripping_stiffness=0.0),
        "friction 0.1": run_protocol(finger, "ideal", 4.0, config={"contact": {"friction": 0.1}}),
    }


def _figures(out: Path, finger: Finger, runs: dict, gmap) -> tuple[list, Path]:
    """The systems, pressures, object and grasp-map figures, and the grasp's animation."""
    figs = [plot_systems(runs, out / "ch7_systems.png"),
            plot_pressures(runs["thesis plant"], out / "ch7_pressures_thesis_plant.png", "(thesis plant)"),
            plot_pressures(runs["virtual rig"], out / "ch7_pressures_virtual_rig.png", "(virtual rig)"),
            plot_object(runs, out / "ch7_object.png"),
            plot_grasp_map(gmap.stiffness, gmap.friction, gmap.held, gmap.drop_time, out / "ch7_grasp_map.png",
                           rule=lambda m: grasp_control.gripping_spring_stiffness(
                               0.020, m, THESIS_CHAPTER7_SHAPED[0], 1.0))]
    return figs, animate(runs["thesis plant"], finger, finger, out / "ch7_grasp.gif", fps=5)


def _tables(out: Path, runs: dict, weak: dict, gmap) -> dict:
    """ch7_rmse.csv (one row per run) and ch7_grasp_map.csv (held and drop time per cell)."""
    rows = [_rmse_row(k, r) for k, r in {**runs, **weak}.items()]
    table = out / "ch7_rmse.csv"
    with open(table, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    map_csv = out / "ch7_grasp_map.csv"
    with open(map_csv, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["gripping_stiffness_N_per_m", "friction", "held", "drop_time_s"])
        for i, k in enumerate(gmap.stiffness):
            for j, m in enumerate(gmap.friction):
                w.writerow([f"{k:.4g}", f"{m:g}", int(gmap.held[i, j]), f"{gmap.drop_time[i, j]:.3f}"])
    return {"rmse": table, "grasp_map": map_csv}


def _checks(reach: dict, runs: dict, weak: dict, gmap) -> dict:
    ideal, virt = runs["thesis plant"], runs["virtual rig"]
    lim = TABLE_6_4
    return {
        "references reachable as printed from 3 bar": bool(reach[grasp.P_MAX_THESIS].reachable),
        "locked RMSE at or below Table 6.4 (thesis plant)": bool(np.all(ideal.rmse_locked() <= lim["locked"])),
        "shaped RMSE at or below Table 6.4 (thesis plant)": bool(np.all(ideal.rmse_shaped() <= lim["shaped"])),
        "object held throughout (thesis plant and virtual rig)": bool(not ideal.dropped and not virt.dropped),
        "object's pose tracked (centre within 2 mm RMS of X_L, thesis plant)":
            bool(np.all(ideal.rmse_object()[:2] <= 2e-3)),
        "too little grip or friction drops the object, and the run says so":
            bool(all(r.dropped for k, r in weak.items() if not k.startswith("thesis preset"))),
        "the map has both held and dropped grasps": bool(gmap.held.any() and (~gmap.held).any()),
        "commands within [0, p_max]": bool(all(r.p_cmd.min() >= 0 and r.p_cmd.max() <= grasp.P_MAX_THESIS + 1e-12
                                               for r in runs.values())),
    }


def _markdown(reach: dict, near, runs: dict, weak: dict, figs: list, gif: Path) -> str:
    lim = TABLE_6_4
    d2, d3 = reach[RIG_P_MAX].max_distance, reach[grasp.P_MAX_THESIS].max_distance
    e = near.ellipse

    def fmt(r, key):
        v = getattr(r, f"rmse_{key}")() * 1e3
        return f"{v[0]:.2f} | {v[1]:.2f}"

    lines = [
        "### 7.1 The references against both workspaces", "",
        f"Tip 1 = X_L + X_E/2 (finger 1, at +x), tip 2 = X_L - X_E/2. Under {RIG_P_MAX:g} bar finger 1's "
        f"path leaves its static workspace by up to {d2[0] * 1e3:.1f} mm (finger 2: {d2[1] * 1e3:.1f} mm); "
        f"under {grasp.P_MAX_THESIS:g} bar both are reachable (largest distance {max(d3) * 1e3:.2f} mm). The thesis "
        f"states no pressure bound, so its simulation is run at {grasp.P_MAX_THESIS:g} bar on the path as printed. "
        f"At {RIG_P_MAX:g} bar the nearest reachable locked path is the printed one scaled by {near.scale:.3f} "
        f"about a centre moved to ({e.centre[0] * 1e3:.1f}, {e.centre[1] * 1e3:.1f}) mm.", "",
        "### 7.5 Shaped and locked control of the held object", "",
        f"Thesis fingers (estimates exact), object 20 mm / 20 g, contact friction 1.0, 0.3 N down on both tips "
        f"from 1 s, {DURATION:g} s from rest at the reference's start (the grasp made: the chambers at the "
        f"pressures that hold it), gripping spring "
        f"K_s = {design_stiffness():.1f} N/m (rule: objects up to {DESIGN_MASS * 1e3:g} g, friction "
        f"{DESIGN_FRICTION:g}, safety {SAFETY:g}), fed forward at the reference width. Gains: the default "
        f"preset with shaped damping kd_E 2 N s/m, k_E 4 N/m, lambda 6 1/s, kv_L 1.5 N s/m on the thesis "
        f"plant; on the virtual rig its `virtual_rig` preset (the same, with the 30/50 ms valve lag led and "
        f"the flex filter's lag undone: docs/control.md). RMSE over the whole run (up to the drop) [mm]:", "",
        "| run | locked x | locked y | shaped x | shaped y | object x, y [mm], angle [deg] | dropped |",
        "|---|---|---|---|---|---|---|",
        f"| thesis, Table 6.4 | {lim['locked'][0] * 1e3:.2f} | {lim['locked'][1] * 1e3:.2f} | "
        f"{lim['shaped'][0] * 1e3:.2f} | {lim['shaped'][1] * 1e3:.2f} | not reported | no |",
        *[f"| {k} | {fmt(r, 'locked')} | {fmt(r, 'shaped')} | {r.rmse_object()[0] * 1e3:.2f}, "
          f"{r.rmse_object()[1] * 1e3:.2f}, {np.degrees(r.rmse_object()[2]):.2f} | "
          f"{'at %.2f s' % r.drop_time if r.dropped else 'no'} |" for k, r in {**runs, **weak}.items()],
        "",
        "The thesis preset (Tables 6.1/6.2 read in SI: kp 200 N/m, lambda 20 1/s) drives the "
        "pressures between 0 and p_max and loses the object within a fraction of a second. "
        "Weak grips: without the gripping spring, and with friction 0.1, the object slides out and "
        "falls (the rig's drop verdict); the map below shows where the grasp holds over K_s and the "
        "friction coefficient (dashed: the rule's K_s for the 20 g object with safety factor 1).", "",
        *[f"![{p.stem}]({p.name})" for p in figs], f"![{gif.stem}]({gif.name})"]
    return "\n".join(lines)


def run(out: Path, *, quick: bool = False, progress: Optional[Callable] = None) -> ChapterReport:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    finger = Finger.thesis()
    total = 6
    step = (lambda d, label: progress(d, total, label)) if progress else (lambda d, label: None)

    step(0, "references against both workspaces")
    reach, near = _reach(finger)
    step(1, "the plant the thesis simulated")
    runs = {"thesis plant": run_protocol(finger, "ideal")}
    step(2, "the virtual rig")
    runs["virtual rig"] = run_protocol(finger, "virtual")
    step(3, "too little grip")
    weak = _weak_grips(finger)
    step(4, "grip map")
    K = np.geomspace(1.0, 60.0, 4 if quick else 6)
    mu = np.array([0.1, 0.3, 0.6, 1.0]) if quick else np.array([0.1, 0.2, 0.4, 0.6, 0.8, 1.0])
    gmap = grasp_map(finger, K, mu, 3.0 if quick else 5.0)
    step(5, "figures")
    figs, gif = _figures(out, finger, runs, gmap)
    tables = _tables(out, runs, weak, gmap)
    checks = _checks(reach, runs, weak, gmap)
    markdown = _markdown(reach, near, runs, weak, figs, gif)
    step(6, "done")
    return ChapterReport(chapter=7, title=TITLE, markdown=markdown, tables=tables, figures=figs + [gif],
                         checks=checks)
