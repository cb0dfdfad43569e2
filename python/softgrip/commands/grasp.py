"""``softgrip grasp capacity``: what the two-finger hand can carry, from the model alone, as a
map over object mass x pad friction (docs/control.md, "What the hand can carry")."""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path

import numpy as np

from . import positive


def _numbers(what: str):
    """'a,b,c' or 'start:stop:count' -> floats > 0."""
    def parse(text: str):
        try:
            if ":" in text:
                a, b, n = text.split(":")
                values = np.linspace(float(a), float(b), int(n))
            else:
                values = np.array([float(v) for v in text.split(",")])
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what}: {text!r} is not 'a,b,c' or 'start:stop:count'") from None
        if values.size == 0 or not (np.isfinite(values).all() and (values > 0).all()):
            raise argparse.ArgumentTypeError(f"{what}: every value must be finite and > 0, got {text!r}")
        return values
    return parse


def _capacity(args) -> int:
    from . import UserError, finger_from_params
    from ..hands.capacity import GRAVITY, capacity
    from ..rig.log import atomic_write_text

    finger, _ = finger_from_params(args.params)
    side, sep = args.side * 1e-3, args.base_separation * 1e-3
    if side >= sep:
        raise UserError(f"--side {args.side} mm must be below --base-separation {args.base_separation} mm")
    rows = []
    for mu in args.friction:
        c = capacity(finger, args.p_max, side, float(mu), sep, args.contact_stiffness, args.disturbance,
                     args.acceleration, args.resolution, args.squeeze_max)
        rows.append((float(mu), c))
        print(f"friction {mu:.2f}: carries up to {1e3 * c.mass:.1f} g at p = {np.round(c.pressures, 3).tolist()} bar "
              f"(squeeze {c.normal_force:.3f} N per pad)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["mass_g", "friction", "need_per_pad_N", "capacity_g", "within_capacity"])
    for mu, c in rows:
        for m in args.masses:
            need = (m * 1e-3 * (GRAVITY + args.acceleration) + abs(args.disturbance)) / (2.0 * mu)
            w.writerow([f"{m:g}", f"{mu:g}", f"{need:.6g}", f"{1e3 * c.mass:.4g}", int(m * 1e-3 <= c.mass)])
    atomic_write_text(out / "capacity.csv", buf.getvalue())
    _plot(out / "capacity.png", rows, args)
    print(f"map: {out / 'capacity.csv'}, {out / 'capacity.png'}")
    return 0


def _plot(path, rows, args) -> None:
    from matplotlib.figure import Figure

    from ..plot.figure import save_figure

    mu = np.array([r[0] for r in rows])
    cap = np.array([1e3 * r[1].mass for r in rows])
    M, U = np.meshgrid(args.masses, mu)
    fig = Figure(figsize=(6, 4.5), layout="tight")
    ax = fig.subplots()
    ok = M <= cap[:, None]
    ax.scatter(M[ok], U[ok], marker="o", color="tab:green", label="within capacity")
    ax.scatter(M[~ok], U[~ok], marker="x", color="tab:red", label="beyond: no squeeze holds it")
    ax.plot(cap, mu, "k-", label="capacity")
    ax.set_xlabel("object mass [g]")
    ax.set_ylabel("pad friction coefficient")
    cap_note = "" if np.isinf(args.squeeze_max) else f", squeeze <= {args.squeeze_max:g} N"
    ax.set_title(f"what the hand carries: p_max {args.p_max:g} bar, side {args.side:g} mm{cap_note}")
    ax.legend(loc="lower right", fontsize=8)
    save_figure(fig, path, dpi=120)


def register(sub) -> None:
    p = sub.add_parser("grasp", help="what the two-finger hand can carry",
                       description="Grasp analyses of the two-finger hand from the model alone.")
    gsub = p.add_subparsers(dest="grasp_command", metavar="ANALYSIS", required=True)
    c = gsub.add_parser("capacity", help="the heaviest object per pad friction, and a mass x friction map",
                        description="The largest mass two identical mirrored fingers hold at any constant "
                                    "squeeze in [0, p_max], from their statics against the object's faces; "
                                    "an object's need per pad is (m g + |F| + m a) / (2 mu).")
    c.add_argument("--params", help="parameter JSON (softgrip identify --out); default: thesis finger")
    c.add_argument("--p-max", type=positive("--p-max"), default=2.0, help="pressure limit [bar] (default 2)")
    c.add_argument("--side", type=positive("--side"), default=20.0, help="object width [mm] (default 20)")
    c.add_argument("--base-separation", type=positive("--base-separation"), default=200.0,
                   help="distance between the finger bases [mm] (default 200)")
    c.add_argument("--friction", type=_numbers("--friction"), default=np.linspace(0.2, 1.0, 5),
                   help="pad friction coefficients: 'a,b,c' or 'start:stop:count' (default 0.2:1.0:5)")
    c.add_argument("--masses", type=_numbers("--masses"), default=np.linspace(10.0, 150.0, 15),
                   help="object masses of the map [g] (default 10:150:15)")
    c.add_argument("--disturbance", type=float, default=0.0, help="tip disturbance |F_dist| [N] (default 0)")
    c.add_argument("--acceleration", type=float, default=0.0, help="the path's largest acceleration [m/s^2]")
    c.add_argument("--contact-stiffness", type=positive("--contact-stiffness"), default=2000.0,
                   help="pad contact stiffness [N/m] (default 2000, the gripper rig's)")
    c.add_argument("--squeeze-max", type=positive("--squeeze-max"), default=np.inf,
                   help="the grip law's cap on each pad's force [N] (grip_force_max; default: none)")
    c.add_argument("--resolution", type=int, default=9, help="squeezes tried per chamber (default 9)")
    c.add_argument("--out", default="grasp-capacity", help="output folder (default grasp-capacity)")
    c.set_defaults(func=_capacity)
