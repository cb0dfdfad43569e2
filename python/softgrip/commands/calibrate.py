"""``softgrip calibrate``: the flex and pressure sensors' calibration from a rig log
(docs/calibration.md), written as rig.toml's calibration tables; ``--compare`` the drift
between two sessions."""

from __future__ import annotations

import json
from pathlib import Path

from . import finger_from_params


def _calibrate_log(path, args):
    from ..finger.calibration import calibrate, read_jig_csv
    from ..rig.record import read

    finger, _ = finger_from_params(args.params, require_dynamics=False)
    jig = read_jig_csv(args.jig) if args.jig else None
    return calibrate(read(path), finger, jig=jig, settle=args.settle, min_hold=args.min_hold,
                     min_step=args.min_step, max_angle_se=args.max_angle_se)


def _load(path, args):
    """A calibration result: a JSON file (--json of an earlier run) or a log to calibrate."""
    from ..finger.calibration import Calibration

    if str(path).endswith(".json"):
        try:
            return Calibration.from_dict(json.loads(Path(path).read_text(encoding="utf-8")), str(path))
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: {exc}") from None
    return _calibrate_log(path, args)


def _print_estimates(cal) -> None:
    print(f"{'constant':<22} {'estimate':>13} {'std error':>11}  unit")
    units = {"offset": "rad", "scale": "1", "hysteresis": "rad", "drift": "rad/s"}
    for i, f in enumerate(cal.flex):
        for key, unit in units.items():
            print(f"{f'flex {i + 1} {key}':<22} {getattr(f, key):13.6g} {f.std_error[key]:11.3g}  {unit}")
        print(f"{'':<22} ({f.holds} holds, residual RMS {f.residual_rms:.3g} rad)")
    for i, p in enumerate(cal.pressure):
        print(f"{f'pressure {i + 1} offset':<22} {p.offset:13.6g} {p.std_error:11.3g}  bar ({p.samples} vented samples)")
    for note in cal.notes:
        print(f"note: {note}")


def _write_tables(cal, args) -> None:
    from ..rig.log import atomic_write_text
    from ..rig.toml_calibration import new_constants, read_segments, snippet, updated_config

    segments = read_segments(args.config)
    constants = new_constants(segments, cal)
    if args.out:
        text = Path(args.config).read_text(encoding="utf-8")
        atomic_write_text(args.out, updated_config(text, constants, args.config))
        print(f"calibrated config: {args.out} (a copy of {args.config}, its [[segment]] flex and pressure "
              f"offset_counts, rad_per_count changed; offsets as of t = {cal.t_end:.1f} s)")
    else:
        print(snippet(segments, constants, cal.source), end="")


def _compare(args) -> int:
    from ..finger.calibration import compare

    old, new = _load(args.compare[0], args), _load(args.compare[1], args)
    print(f"drift from {args.compare[0]} to {args.compare[1]}:")
    print(f"{'constant':<22} {'old':>12} {'new':>12} {'change':>12} {'std error':>10} {'z':>7}")
    changed = 0
    for name, a, b, d, se, z in compare(old, new):
        flag = "  changed" if abs(z) > args.z_changed else ""
        changed += bool(flag)
        print(f"{name:<22} {a:12.6g} {b:12.6g} {d:12.4g} {se:10.3g} {z:7.2f}{flag}")
    print(f"{changed} constants changed by more than {args.z_changed:g} standard errors")
    return 0


def _run(args) -> int:
    if args.compare:
        return _compare(args)
    if not args.log:
        raise ValueError("give a LOG to calibrate, or --compare OLD NEW")
    if args.out and not args.config:
        raise ValueError("--out writes a copy of --config: give the rig.toml the log was recorded with")
    cal = _calibrate_log(args.log, args)
    print(f"{args.log}: {cal.angle_source} angles, log to t = {cal.t_end:.1f} s; lengths from "
          f"{finger_from_params(args.params, require_dynamics=False)[1]}")
    _print_estimates(cal)
    if args.json:
        from ..rig.log import atomic_write_text

        atomic_write_text(args.json, json.dumps(cal.to_dict(), indent=2) + "\n")
        print(f"result: {args.json}")
    if args.config:
        _write_tables(cal, args)
    return 0


def register(sub) -> None:
    from ..finger.calibration import DEFAULT_MAX_ANGLE_SE, DEFAULT_MIN_HOLD, DEFAULT_MIN_STEP, DEFAULT_SETTLE

    p = sub.add_parser("calibrate", help="flex and pressure sensor calibration from a rig log (rig.toml tables)",
                       description="Fits each flex channel's offset, scale, hysteresis and drift from the "
                                   "holds of a calibration log (true angles from its camera tips through the "
                                   "inverse kinematics, or from --jig), each pressure channel's offset from its "
                                   "vented holds, prints them with standard errors and writes rig.toml's "
                                   "calibration tables (docs/calibration.md).")
    p.add_argument("log", nargs="?", help="the calibration log (a record; softgrip rig-sim --protocol calibration)")
    p.add_argument("--config", help="the rig.toml the log was recorded with (its calibration made the log's q, p)")
    p.add_argument("--out", help="write a copy of --config with the new calibration tables here")
    p.add_argument("--json", help="write the estimates with their standard errors here (for --compare)")
    p.add_argument("--jig", help="CSV t,segment,angle [s, 1-based, rad]: true angles from a jig, not the camera")
    p.add_argument("--params", help="JSON with the finger's lengths (identify --out); default: thesis")
    p.add_argument("--compare", nargs=2, metavar=("OLD", "NEW"),
                   help="drift between two sessions: two --json results or two logs")
    p.add_argument("--z-changed", type=float, default=3.0, help="|z| above which --compare calls a constant changed")
    p.add_argument("--settle", type=float, default=DEFAULT_SETTLE, help="s of each hold not used")
    p.add_argument("--min-hold", type=float, default=DEFAULT_MIN_HOLD, help="s a settled hold must last")
    p.add_argument("--min-step", type=float, default=DEFAULT_MIN_STEP, help="rad a move must exceed to set the backlash's side")
    p.add_argument("--max-angle-se", type=float, default=DEFAULT_MAX_ANGLE_SE,
                   help="rad: holds whose camera angle is less certain are left out")
    p.set_defaults(func=_run)
