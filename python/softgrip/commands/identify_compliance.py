"""``softgrip identify-compliance``: the base and junction compliance from load-cell
experiments (thesis section 6.1, Fig 3-15; docs/identification.md "Compliance")."""

from __future__ import annotations

import json

import numpy as np

#: Force bins [N] of the printed error table.
FORCE_BINS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)


def _identify_compliance(args) -> int:
    from ..finger.compliance import identify_compliance, joint_names, read_compliance_csv
    from . import finger_from_params

    data = read_compliance_csv(args.log)
    finger, source = finger_from_params(args.params, require_dynamics=False)
    res = identify_compliance(finger, data)
    mm = 1e3
    print(f"{args.log}: {len(data)} steady-state samples, |F| up to "
          f"{np.linalg.norm(data.force, axis=1).max():.3g} N; lengths from {source}")
    print(f"{'joint':<11} {'c [rad/(N m)]':>14} {'std error':>10} {'rel':>7}")
    for name, c, se in zip(joint_names(finger.n), res.compliance, res.std_error):
        rel = f"{100 * se / c:6.2f}%" if c > 0 else "    inf"
        print(f"{name:<11} {c:14.5g} {se:10.3g} {rel:>7}")
    print(f"tip residual RMS: compliant {res.residual_rms * mm:.3f} mm, rigid PCC "
          f"{res.rigid_rms * mm:.3f} mm; camera noise estimate {res.noise_std * mm:.3f} mm")
    _print_error_table(res)
    for w in res.warnings:
        print(f"warning: {w}")
    if args.plot:
        from ..plot.tip import plot_compliance

        plot_compliance(res, args.plot)
        print(f"figure: {args.plot}")
    if args.out:
        from ..rig.log import atomic_write_text

        atomic_write_text(args.out, json.dumps(res.to_dict(), indent=2) + "\n")
        print(f"result: {args.out}")
    return 0


def _print_error_table(res) -> None:
    """RMS tip error per force bin, horizontal and vertical, rigid vs compliant (Fig 3-15)."""
    f = np.linalg.norm(res.force, axis=1)
    print(f"{'|F| [N]':<12} {'n':>4} {'rigid x':>9} {'rigid y':>9} {'compl. x':>9} {'compl. y':>9}  [mm RMS]")
    edges = list(FORCE_BINS)
    if f.max() > edges[-1]:
        edges.append(float(f.max()) * (1 + 1e-9))
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (f >= lo) & (f < hi) if hi != edges[-1] else (f >= lo) & (f <= hi)
        if not sel.any():
            continue
        er = np.sqrt(np.mean((res.tip[sel] - res.rigid_tip[sel]) ** 2, axis=0)) * 1e3
        ec = np.sqrt(np.mean((res.tip[sel] - res.predicted_tip[sel]) ** 2, axis=0)) * 1e3
        print(f"{lo:.2f}-{hi:.2f}    {int(sel.sum()):>4} {er[0]:9.3f} {er[1]:9.3f} {ec[0]:9.3f} {ec[1]:9.3f}")


def register(sub) -> None:
    p = sub.add_parser("identify-compliance",
                       help="base and junction compliance from load-cell experiments (thesis 6.1)",
                       description="Fits beta_j = c_j M_j (joint 0 the base, joint 1 the junction) to "
                                   "steady-state samples of flex angles, tip force and camera tip; "
                                   "prints c with standard errors and the rigid vs compliant tip "
                                   "error against force.")
    p.add_argument("log", help="CSV: t, q_1..q_n [rad], fx, fy [N], x_tip, y_tip [m] "
                               "(optional p_i [bar], cell_x, cell_y [m]); one row per steady state")
    p.add_argument("--params", help="JSON with the lengths (e.g. identify --out); default: thesis")
    p.add_argument("--out", help="write the result (JSON) here")
    p.add_argument("--plot", help="PNG of the tip error against force, horizontal and vertical")
    p.set_defaults(func=_identify_compliance)
