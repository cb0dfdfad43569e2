"""``softgrip workspace``: the finger's kinematic and static workspace, a Cartesian reference
checked against it, and the nearest reachable path of the same shape (docs/kinematics.md)."""

from __future__ import annotations

import json

import numpy as np

from . import finger_from_params, positive

#: Reference CSV: t [s] and x, y [m], or t and x_mm, y_mm [mm] (base frame).
REFERENCE_COLUMNS = (("x", "y", 1.0), ("x_mm", "y_mm", 1e-3))


def _user_error(msg: str):
    from . import UserError

    return UserError(msg)


def read_reference(path):
    """(t [s], xy [m]) of a reference CSV; errors name the file, line and column."""
    from ..rig.log import RigLog, RigLogError

    log = RigLog.read_csv(path, require=("t",))
    for cx, cy, scale in REFERENCE_COLUMNS:
        if cx in log.columns and cy in log.columns:
            return log.t, scale * np.column_stack([log.columns[cx], log.columns[cy]])
    raise RigLogError(str(path), "missing columns: expected x, y [m] or x_mm, y_mm [mm]; the "
                                 f"header has {list(log.columns)}", line=1)


def _workspace(args) -> int:
    from ..tip.inverse_kinematics import Reach
    from ..tip.workspace import THESIS_CHAPTER6_PATH, check_path, kinematic_tips, nearest_reachable_path, q_max, static_tips

    if args.check and args.thesis:
        raise _user_error("give --check REFERENCE.csv or --thesis 6, not both")
    finger, source = finger_from_params(args.params)
    mm = 1e3
    L = ", ".join(f"{v * mm:.1f}" for v in finger.lengths)
    print(f"finger: {source} (lengths {L} mm), p_max {args.p_max:g} bar")
    qm = q_max(finger, args.p_max)
    print("kinematic workspace: q in [0, q_max], q_max = alpha p_max / K = ("
          + ", ".join(f"{v:.3f}" for v in qm) + ") rad")
    print("static workspace: equilibria at p in [0, p_max]^n with q >= 0 "
          "(holding pressures (K q + G(q)) / alpha in [0, p_max])")
    reference = path = None
    if args.thesis:
        path = THESIS_CHAPTER6_PATH
        reference = ("thesis chapter 6 path x = 62 + 33 sin t mm, y = 113 + 26.5 sin(t + 1.57) mm",
                     *path.sample(args.samples))
    elif args.check:
        t, xy = read_reference(args.check)
        reference = (f"{args.check}: {len(t)} samples", t, xy)
    summary = {"finger": finger.to_dict(), "p_max_bar": args.p_max, "q_max_rad": qm.tolist()}
    check = nearest_xy = None
    if reference is not None:
        name, t, xy = reference
        check = check_path(finger, t, xy, args.p_max, reach=Reach(finger, p_max=args.p_max))
        _print_check(name, check)
        summary["check"] = {"max_distance_m": check.max_distance,
                            "max_kinematic_distance_m": float(check.kinematic_distance.max()),
                            "intervals": [dict(zip(("t_start", "t_end", "max_distance_m", "t_max"), iv))
                                          for iv in check.intervals]}
        if finger.n == 2:
            near = nearest_reachable_path(finger, path if path is not None else xy, args.p_max,
                                          margin=args.margin * 1e-3,
                                          max_shift=None if args.max_shift is None else args.max_shift * 1e-3)
            nearest_xy = _print_nearest(near, path, xy)
            summary["nearest_reachable_path"] = {
                "scale": near.scale, "centre_m": near.centre.tolist(), "shift_m": near.shift.tolist(),
                "margin_m": near.margin, **({"ellipse": near.ellipse.to_dict()} if near.ellipse else {})}
    if args.plot:
        from ..plot.tip import plot_workspace

        st, ok = static_tips(finger, args.p_max)
        plot_workspace(kinematic_tips(finger, args.p_max), st, ok, args.plot, check=check,
                       nearest=nearest_xy, title=f"{source}, p_max {args.p_max:g} bar")
        print(f"figure: {args.plot}")
    if args.out:
        from ..rig.log import atomic_write_text

        atomic_write_text(args.out, json.dumps(summary, indent=2) + "\n")
        print(f"summary: {args.out}")
    return 0


def _print_check(name, check) -> None:
    mm = 1e3
    print(f"reference: {name}, t {check.t[0]:.3f} .. {check.t[-1]:.3f} s")
    if check.reachable:
        print("inside the static workspace everywhere")
        return
    frac = np.mean(check.distance > 1e-6)
    print(f"leaves the static workspace in {len(check.intervals)} interval(s), {100 * frac:.0f} % "
          f"of the samples; max distance {check.max_distance * mm:.2f} mm "
          f"(to the kinematic workspace {check.kinematic_distance.max() * mm:.2f} mm)")
    for t0, t1, d, tm in check.intervals:
        print(f"  t = {t0:.3f} .. {t1:.3f} s: max distance {d * mm:.2f} mm at t = {tm:.3f} s")


def _print_nearest(near, ellipse_path, xy):
    mm = 1e3
    print(f"nearest reachable path (margin {near.margin * mm:.1f} mm): scale {near.scale:.3f}, "
          f"centre ({near.centre[0] * mm:.2f}, {near.centre[1] * mm:.2f}) mm, shift "
          f"({near.shift[0] * mm:.2f}, {near.shift[1] * mm:.2f}) mm")
    if near.ellipse is not None:
        e = near.ellipse
        print(f"  x = {e.centre[0] * mm:.3f} + {e.amplitudes[0] * mm:.3f} sin(2 pi t / {e.period:.4f}) mm, "
              f"y = {e.centre[1] * mm:.3f} + {e.amplitudes[1] * mm:.3f} sin(2 pi t / {e.period:.4f} "
              f"+ {e.phase:.4f}) mm")
        return e.sample(400)
    c0 = xy.mean(axis=0)
    return None, near.centre + near.scale * (xy - c0)



def register(sub) -> None:
    p = sub.add_parser("workspace", help="draw the finger's workspace, check a Cartesian reference",
                       description="Kinematic workspace (q in [0, alpha p_max / K]) and static "
                                   "workspace (equilibria under pressures in [0, p_max], q >= 0); "
                                   "with a reference, where and by how much it leaves the static "
                                   "workspace and the nearest reachable path of its shape.")
    p.add_argument("--params", help="parameter JSON (softgrip identify --out); default: thesis finger")
    p.add_argument("--p-max", type=positive("the pressure limit"), default=2.0, help="pressure limit [bar] (default 2)")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--check", metavar="REFERENCE.csv",
                     help="reference CSV: t [s] and x, y [m] (or x_mm, y_mm [mm]) in the base frame")
    src.add_argument("--thesis", type=int, choices=[6], help="the thesis chapter-6 path, one period")
    p.add_argument("--samples", type=int, default=315, help="--thesis: samples over the period (default 315)")
    p.add_argument("--margin", type=positive("the margin"), default=2.0,
                   help="nearest reachable path: distance kept from the workspace edge [mm] (default 2)")
    p.add_argument("--max-shift", type=float, help="nearest reachable path: largest centre shift [mm] "
                                                   "(default: any)")
    p.add_argument("--plot", metavar="W.png", help="write the figure here")
    p.add_argument("--out", metavar="W.json", help="write the check and the nearest path (JSON) here")
    p.set_defaults(func=_workspace)
