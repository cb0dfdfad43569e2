"""``softgrip validate``: a model driven by a log's measured pressures, its RMSE beside
the thesis's Table 3.4."""

from __future__ import annotations

from . import UserError, bounded


def run(args) -> int:
    from ..finger.identification import load_parameters
    from ..rig.log import RigLog
    from ..finger.validation import THESIS_VALIDATION_RMSE, validate

    log = RigLog.read_csv(args.log)
    finger, data = load_parameters(args.params)
    chain = None
    stored = (data.get("identification") or {}).get("sensor")
    if args.cutoff is None and stored:  # the chain the parameters were identified with
        from ..finger.sensor import SensorChain

        keys = ("family", "order", "cutoff", "delay", "b", "a")
        try:
            chain = SensorChain(**{k: stored[k] for k in keys if k in stored})
        except (TypeError, ValueError) as exc:
            raise UserError(f"{args.params}: identification.sensor: {exc}") from None
        print(f"sensor chain from {args.params}: {chain.describe()}")
    cutoff = 30.0 if args.cutoff is None else args.cutoff
    res = validate(log, finger, cutoff=cutoff or None, skip=args.skip, chain=chain)
    print(f"{args.log}: model {args.params} driven by the measured pressures")
    print(f"{'segment':<8} {'RMSE [rad]':>11} {'max [rad]':>10} {'thesis Table 3.4':>17}")
    for i, (r, m) in enumerate(zip(res.rmse, res.max_error)):
        th = f"{THESIS_VALIDATION_RMSE[i]:.4f}" if i < len(THESIS_VALIDATION_RMSE) else "-"
        print(f"{i + 1:<8} {r:11.4f} {m:10.4f} {th:>17}")
    if args.plot:
        from ..plot.finger import plot_validation

        plot_validation(res, args.plot)
        print(f"figure: {args.plot}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("validate", help="simulate a model on a log's pressures, report RMSE (Table 3.4)")
    p.add_argument("log")
    p.add_argument("--params", required=True, help="parameter JSON (e.g. from identify --out)")
    p.add_argument("--plot", help="PNG like thesis Figs 3-10..3-13")
    p.add_argument("--cutoff", type=bounded(float, 0.0, 1e6, "Hz", "cutoff"),
                   help="flex sensor first-order low-pass [Hz] (0: none); default: the sensor "
                        "chain stored in --params by identify, else 30")
    p.add_argument("--skip", type=float, default=0.0, help="seconds excluded at the start")
    p.set_defaults(func=run)
