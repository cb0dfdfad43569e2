"""``softgrip identify``: K, D and alpha with their standard errors from a rig log (thesis
4.2.1; docs/identification.md), the sensor chain assumed, given or estimated."""

from __future__ import annotations

import argparse
import time

from . import UserError, bounded


def run(args) -> int:
    from ..finger.identification import identify, load_parameters, save_parameters
    from ..rig.log import RigLog

    log = RigLog.read_csv(args.log)
    known = load_parameters(args.params, require_dynamics=False)[0] if args.params else None
    t0 = time.perf_counter()
    chain = _sensor_chain(args)
    # No --sensor-* flag: the chain is only assumed (identify then keeps the part of its
    # delay a quiet timing check leaves open in the standard errors).
    given = (args.order_given or args.family_given or args.sensor_cutoff is not None
             or args.cutoff is not None or args.sensor_delay is not None)
    res = identify(log, known=known, refine=not args.no_refine, sensor=chain if given else None,
                   estimate_sensor=args.estimate_sensor,
                   candidates=_candidates(args) if args.estimate_sensor is not False else None)
    elapsed = time.perf_counter() - t0
    print(f"{args.log}: {len(log)} samples, {log.n} segments, {log.t[-1] - log.t[0]:.1f} s")
    if known is None:
        print("known lengths/masses: thesis Table 3.2 (give --params KNOWN.json for your finger)")
    print(f"method: {res.method} ({elapsed:.2f} s)")
    print(f"{'parameter':<10} {'value':>12} {'std error':>11} {'rel':>7}  unit")
    for name, unit, v, se in res.table():
        rel = f"{100 * se / abs(v):6.2f}%" if v else "    inf"
        print(f"{name:<10} {v:12.6g} {se:11.3g} {rel:>7}  {unit}")
    if res.sensor_estimated_automatically:
        print("sensor chain: the timing check fired for the assumed one, so it was estimated and the fit "
              "redone (--no-estimate-sensor keeps the assumed chain)")
    if res.sensor is not None:
        how = "estimated" if res.sensor_estimated else "given"
        print(f"sensor chain ({how}): {res.sensor.describe()}, low-frequency delay "
              f"{1e3 * res.sensor.group_delay(log.dt):.2f} ms")
        if res.sensor_estimated:
            se = res.sensor_std_errors
            cut = "-" if se["cutoff"] is None else f"{se['cutoff']:.3g}"
            print(f"  cutoff std error {cut} Hz, delay std error "
                  f"{1e3 * se['delay']:.3g} ms; candidates compared (residual RMS):")
            for desc, rms in res.sensor_fits:
                print(f"    {rms:.5g} rad  {desc}")
    if res.timing is not None:
        print("timing check (extra delay per channel that would fit better): " + ", ".join(
            f"{1e3 * d:+.3f} ± {1e3 * e:.3f} ms" for d, e in zip(res.timing.delay,
                                                              res.timing.std_error))
              + (" -> FIRED, standard errors widened" if res.timing.fired else " -> ok"))
    unit = "rad" if res.method == "output-error" else "N m"
    print(f"condition number (equation-error regressor): {res.condition_number:.4g}")
    print("residual RMS: " + ", ".join(f"segment {i + 1} {r:.3g} {unit}"
                                       for i, r in enumerate(res.residual_rms)))
    for w in res.warnings:
        print(f"warning: {w}")
    if args.plot:
        from ..plot.finger import plot_identification

        plot_identification(res, log, args.plot)
        print(f"figure: {args.plot}")
    if args.out:
        save_parameters(res, args.out)
        print(f"parameters: {args.out}")
    return 0


def _sensor_chain(args):
    """The sensor chain of the identify flags; bad values are refused naming the flag."""
    from ..finger.sensor import SensorChain

    cutoff = args.sensor_cutoff if args.sensor_cutoff is not None else args.cutoff
    try:
        return SensorChain(order=args.sensor_order, cutoff=30.0 if cutoff is None else cutoff or None,
                           delay=args.sensor_delay or 0.0, family=args.sensor_family)
    except ValueError as exc:
        raise UserError(f"--sensor-*: {exc}") from None


def _candidates(args):
    """Shapes compared when estimating: all, unless --sensor-order/--sensor-family pin them."""
    from ..finger.identification import sensor_candidates

    return sensor_candidates(family=args.sensor_family if args.family_given else None,
                             order=args.sensor_order if args.order_given else None)


class _Given(argparse.Action):
    """Stores the value and remembers that the flag was given (it then pins the estimate)."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, {"sensor_order": "order_given", "sensor_family": "family_given"}[self.dest], True)


def register(sub) -> None:
    p = sub.add_parser("identify", help="identify K, D, alpha from a rig log (thesis 4.2.1)",
                       description="Equation-error least squares (eqs. 3-21..3-24), refined by "
                                   "output error; prints parameters with standard errors.")
    p.add_argument("log", help="rig log CSV (needs t, p_i, q_i)")
    p.add_argument("--params", help="JSON with the known lengths and masses (default: thesis)")
    p.add_argument("--out", help="write the identified parameters (JSON) here")
    p.add_argument("--plot", help="write a PNG of measured vs identified-model angles")
    p.add_argument("--no-refine", action="store_true", help="equation error only (the thesis method)")
    p.add_argument("--cutoff", type=bounded(float, 0.0, 1e6, "Hz", "cutoff"),
                   help="same as --sensor-cutoff (kept for old scripts)")
    g = p.add_argument_group("sensor chain (docs/identification.md)",
                             "what the flex reading went through: a pure delay, then a low-pass")
    g.add_argument("--sensor-order", type=bounded(int, 1, 4, "", "order"), default=1,
                   action=_Given, help="low-pass order 1..4 (default 1)")
    g.add_argument("--sensor-family", choices=["rc", "butter", "bessel"], default="rc",
                   action=_Given, help="rc: identical first-order sections like the virtual rig "
                                       "(default); butter, bessel: analog designs")
    g.add_argument("--sensor-cutoff", type=bounded(float, 0.0, 1e6, "Hz", "cutoff"),
                   help="corner [Hz] (0: no filter); default 30")
    g.add_argument("--sensor-delay", type=bounded(float, 0.0, 0.1, "s", "delay"),
                   help="pure delay [s], 0..0.1 (default 0)")
    est = g.add_mutually_exclusive_group()
    est.add_argument("--estimate-sensor", dest="estimate_sensor", action="store_const", const=True,
                     help="estimate the corner and delay with K, D, alpha and choose the order and "
                          "family by comparing fits (only among those pinned by --sensor-order/"
                          "--sensor-family when given); the flags above are the starting guess. "
                          "Default: only when the timing check fires for the assumed chain")
    est.add_argument("--no-estimate-sensor", dest="estimate_sensor", action="store_const", const=False,
                     help="keep the assumed chain even when the timing check says it does not fit")
    p.set_defaults(func=run, order_given=False, family_given=False)
