"""``softgrip rig-sim``: an excitation protocol on the virtual rig, its log written as the
record (CSV) or MCAP."""

from __future__ import annotations

import json
from pathlib import Path

from . import UserError, finger_from_params


def run(args) -> int:
    from .. import _core
    from ..finger.excitation import make_protocol, run_on_rig

    truth, _ = finger_from_params(args.truth)
    config = None
    if args.config:
        try:
            config = json.loads(Path(args.config).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise UserError(f"{args.config}: {exc}") from None
    rig = _core.VirtualRig(truth, config, args.seed)
    kw = {}
    if args.duration is not None:
        if args.protocol == "ramp":
            raise UserError("--duration: the ramp's duration follows from its slope")
        kw["duration"] = args.duration
    proto = make_protocol(args.protocol, n=truth.n, rate=1.0 / rig.period, **kw)
    log = run_on_rig(rig, proto, truth=args.truth_columns)
    if Path(args.out).suffix.lower() == ".mcap":  # the record as MCAP for Foxglove (docs/views.md)
        try:
            log.write_mcap(args.out)
        except RuntimeError as exc:  # the mcap package missing
            raise UserError(str(exc)) from None
    else:
        log.write_csv(args.out)
    print(f"{args.out}: {args.protocol}, {len(log)} samples, {proto.duration:.1f} s, seed {args.seed}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("rig-sim", help="run a protocol on the virtual rig and write its log")
    p.add_argument("--protocol", choices=["ramp", "multisine", "validation", "calibration"], default="ramp")
    p.add_argument("--out", required=True, help="log to write: the record as .csv, or .mcap (Foxglove)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--duration", type=float, help="seconds (multisine, validation)")
    p.add_argument("--truth", help="parameter JSON of the rig's true finger (default: thesis)")
    p.add_argument("--config", help="JSON of virtual-rig settings (docs/virtual_rig.md)")
    p.add_argument("--truth-columns", action="store_true",
                   help="also log true angles, chamber pressures, tip and tip force")
    p.set_defaults(func=run)
