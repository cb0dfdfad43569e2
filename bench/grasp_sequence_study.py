"""Made, held, placed: the grasp sequence on objects the hand was not built around.

Each run draws an object (side, mass, pad friction) from a seed, sets it on a support between
the open fingers (34 mm apart) and runs the shaped-locked controller's sequence (close until
contact is felt, load, lift off the support, hold while the chapter-7 path moves it, place it
back, release, open): docs/control.md, "Made, held, placed". The controller is told only the
study's bounds (friction >= 0.5, mass <= 20 g), never the object. Both plants: the ideal one
(the thesis's) and the virtual rig (valve lags, noise, cameras), each with its own rig seeds.
Prints, per plant: objects held through the hold, placed (at rest on the support at the end),
the largest slip and how far from where it was picked each object was set down; then how long
after the pads' first touch (the plant's normal force) the contact was declared, finger 1's
fitted stiffness error less the two models' K - K_0 (share of K), and the plant's normal force
in the hold over the squeeze target.

    python bench/grasp_sequence_study.py [--runs 60] [--seed 5] [--hold 4] [--workers 2]
        [--estimate-scale 1.2] [--frozen-baseline] [--still-from-angles]
"""
from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control
from softgrip.experiments import chapter7
from softgrip.study.uncertainty import scaled_estimate

FINGER = softgrip.Finger.thesis()
#: what the controller is told: the study's bounds, and the grip's floor and cap
TOLD = dict(regulate_squeeze=True, friction_min=0.5, object_mass=0.020, grip_margin=1.5,
            disturbance_max=0.0, grip_force_min=0.5, p_max=3.0)
CAP = {"ideal": 2.0, "virtual": 0.8}


def draw(seed: int, runs: int) -> np.ndarray:
    """(runs, 3): side [m], mass [kg], friction, uniform in 17-24 mm, 5-20 g, 0.5-1.0."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(0.017, 0.024, runs), rng.uniform(0.005, 0.020, runs),
                            rng.uniform(0.5, 1.0, runs)])


def run(args) -> dict:
    plant, (side, mass, friction), rig_seed, hold, told, sequence, scale, pose, *still = args
    cfg = {"object": {"side": side, "mass": mass}, "contact": {"friction": friction}, "support": {"enabled": sequence}}
    rig = grasp.thesis_gripper(FINGER, FINGER, plant=plant, force=None, seed=rig_seed, config=cfg)
    gains = dict(chapter7.RIG_GAINS if plant == "virtual" else chapter7.GAINS,
                 grip_force_max=CAP[plant], use_camera_tips=plant == "virtual",
                 sequence=dict(enabled=sequence, hold_time=hold, pose_baseline=pose,
                               **({"still_from_angles": True} if still and still[0] else {})))
    gains.update(told)  # (what the study tells wins: e.g. use_camera_tips = False)
    est = scaled_estimate(FINGER, scale)
    c = grasp_control.ShapedLockedController(est, est, **gains)
    r = grasp.simulate(rig, c, grasp.thesis_reference(), hold + 5.0 if sequence else hold)
    phase = r.signals["grasp_phase"]
    lifted = bool(np.any(phase == 2)) or not sequence
    done = bool(phase[-1] == 6)
    # the contact: the pads' first touch by the plant's normal force, and its declaration
    touch = float(r.t[np.argmax(np.any(r.normal_force > 0.0, axis=1))]) if np.any(r.normal_force > 0.0) else np.nan
    declared = float(r.t[np.argmax(phase == 1)]) if sequence and np.any(phase == 1) else np.nan
    at_hold = np.argmax(phase == 2) if lifted and sequence else -1
    fit = np.array([r.signals["stiffness_error_f1s1"][at_hold], r.signals["stiffness_error_f1s2"][at_hold]])
    # the squeeze the plant's pads get in the hold against the one the law asked for
    held = (phase == 2) & np.all(r.normal_force > 0.0, axis=1)
    squeeze = float(np.mean(r.normal_force[held]) / np.mean(r.signals["squeeze_target"][held])) if held.any() else np.nan
    return {"touch": touch, "declared": declared, "squeeze_ratio": squeeze,
            "fit_error": (fit - (np.asarray(FINGER.stiffness) - np.asarray(est.stiffness))) / np.asarray(FINGER.stiffness),
            "plant": plant, "side": side, "mass": mass, "friction": friction, "lifted": lifted,
            "dropped": r.dropped, "drop_time": r.drop_time, "done": done,
            "placed": done and not r.dropped and float(np.linalg.norm(r.object_velocity[-1, :2])) < 1e-3,
            "set_down_mm": float(np.linalg.norm(r.object[-1, :2] - r.object[0, :2]) * 1e3),
            "max_slip_mm": float(r.slip.max() * 1e3)}


def share(k: int, n: int) -> str:
    p = k / n
    return f"{k}/{n} ({100 * p:.1f} % ± {100 * np.sqrt(p * (1 - p) / n):.1f})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=60)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--hold", type=float, default=4.0, help="hold time [s] before placing")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--plants", default="ideal,virtual")
    ap.add_argument("--floor", type=float, default=TOLD["grip_force_min"], help="grip_force_min [N]")
    ap.add_argument("--margin", type=float, default=TOLD["grip_margin"], help="grip_margin")
    ap.add_argument("--no-sequence", action="store_true",
                    help="the grasp already made at the start, at the reference's 20 mm width (no support)")
    ap.add_argument("--estimate-scale", type=float, default=1.0,
                    help="the controller's finger model: masses, stiffness and damping times this")
    ap.add_argument("--frozen-baseline", action="store_true",
                    help="the free-motion baseline frozen at the touch (sequence.pose_baseline = false)")
    ap.add_argument("--still-from-angles", action="store_true",
                    help="the contact's standing still read from the tips' rates by the angles (sequence.still_from_angles)")
    a = ap.parse_args()
    told = dict(TOLD, grip_force_min=a.floor, grip_margin=a.margin)
    objects = draw(a.seed, a.runs)
    jobs = [(plant, tuple(o), 1000 * a.seed + 7 * i, a.hold, told, not a.no_sequence, a.estimate_scale,
             not a.frozen_baseline, a.still_from_angles) for plant in a.plants.split(",")
            for i, o in enumerate(objects)]
    with Pool(a.workers) as pool:
        rows = pool.map(run, jobs)
    print(f"objects: {a.runs} from seed {a.seed} (sides 17-24 mm, 5-20 g, friction 0.5-1.0), hold {a.hold:g} s, "
          f"grip_force_min {a.floor:g} N, grip_margin {a.margin:g}"
          f"{', the grasp made at the start (no sequence)' if a.no_sequence else ''}, "
          f"estimates x {a.estimate_scale:g}{', baseline frozen at the touch' if a.frozen_baseline else ''}"
          f"{', still from the angles' if a.still_from_angles else ''}\n")
    print("| plant | lifted | held through the hold | placed and released at rest | max slip [mm] (median / max) "
          "| set down from where picked [mm] (median / max) |")
    print("|---|---|---|---|---|---|")
    for plant in a.plants.split(","):
        rs = [r for r in rows if r["plant"] == plant]
        n = len(rs)
        slip = np.array([r["max_slip_mm"] for r in rs])
        down = np.array([r["set_down_mm"] for r in rs if r["placed"]] or [np.nan])
        print(f"| {plant} | {share(sum(r['lifted'] for r in rs), n)} | {share(sum(not r['dropped'] for r in rs), n)} "
              f"| {share(sum(r['placed'] for r in rs), n)} | {np.median(slip):.2f} / {slip.max():.2f} "
              f"| {np.nanmedian(down):.2f} / {np.nanmax(down):.2f} |")
    if not a.no_sequence:
        print("\n| plant | declared after the touch [s] (median / max) | > 0.24 s | finger 1's fit less K - K_0, "
              "share of K: segment 1, segment 2 (median / max of |.|) | the pads' normal force in the hold / "
              "the target (median / max) |")
        print("|---|---|---|---|---|")
        for plant in a.plants.split(","):
            rs = [r for r in rows if r["plant"] == plant]
            late = np.array([r["declared"] - r["touch"] for r in rs])
            fit = np.abs(np.array([r["fit_error"] for r in rs]))
            print(f"| {plant} | {np.nanmedian(late):.2f} / {np.nanmax(late):.2f} | {int(np.sum(late > 0.24))} "
                  f"| {100 * np.median(fit[:, 0]):.1f} / {100 * fit[:, 0].max():.1f} %, "
                  f"{100 * np.median(fit[:, 1]):.1f} / {100 * fit[:, 1].max():.1f} % "
                  f"| {np.nanmedian([r['squeeze_ratio'] for r in rs]):.2f} / {np.nanmax([r['squeeze_ratio'] for r in rs]):.2f} |")
    dropped = [r for r in rows if r["dropped"]]
    if dropped:
        print("\ndropped:")
        for r in dropped:
            print(f"  {r['plant']}: side {r['side'] * 1e3:.1f} mm, {r['mass'] * 1e3:.1f} g, mu {r['friction']:.2f}, "
                  f"at {r['drop_time']:.2f} s (lifted: {r['lifted']}; declared {r['declared'] - r['touch']:.2f} s "
                  f"after the touch, fit less K - K_0: {100 * r['fit_error'][0]:+.1f} %, {100 * r['fit_error'][1]:+.1f} % of K)")


if __name__ == "__main__":
    main()
