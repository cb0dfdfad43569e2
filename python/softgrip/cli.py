"""The ``softgrip`` command line.

Subcommands come from modules, each with ``register(subparsers)`` that adds its parser and
sets ``func`` (a callable ``args -> exit code``) as the parser default:

- the modules listed in :data:`COMMAND_MODULES` (this file's own commands first), and
- every module of the package ``softgrip.commands`` if it exists, so a colleague adds a
  subcommand by adding ``python/softgrip/commands/<name>.py`` without touching this file.

Errors the user can fix (bad files, bad options) print one line ``softgrip <cmd>: error: ...``
and exit with status 2; nothing is written to ``--out`` then.
"""

from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import sys
import time
from pathlib import Path
from typing import Optional, Sequence

__all__ = ["main", "build_parser", "COMMAND_MODULES"]

#: Modules that provide subcommands (``register(subparsers)``), in the order of the help text.
COMMAND_MODULES: list[str] = ["softgrip.cli"]


class UserError(Exception):
    """An error the user can fix; printed without a traceback."""


# ---- identify ------------------------------------------------------------------------------


def _identify(args) -> int:
    from .identification import identify, load_parameters, save_parameters
    from .riglog import RigLog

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
        from .plotting import plot_identification

        plot_identification(res, log, args.plot)
        print(f"figure: {args.plot}")
    if args.out:
        save_parameters(res, args.out)
        print(f"parameters: {args.out}")
    return 0


def _sensor_chain(args):
    """The sensor chain of the identify flags; bad values are refused naming the flag."""
    from .sensor import SensorChain

    cutoff = args.sensor_cutoff if args.sensor_cutoff is not None else args.cutoff
    try:
        return SensorChain(order=args.sensor_order, cutoff=30.0 if cutoff is None else cutoff or None,
                           delay=args.sensor_delay or 0.0, family=args.sensor_family)
    except ValueError as exc:
        raise UserError(f"--sensor-*: {exc}") from None


def _candidates(args):
    """Shapes compared when estimating: all, unless --sensor-order/--sensor-family pin them."""
    from .identification import sensor_candidates

    return sensor_candidates(family=args.sensor_family if args.family_given else None,
                             order=args.sensor_order if args.order_given else None)


def _bounded(kind, lo, hi, unit, flag):
    def parse(text):
        try:
            v = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a{'n integer' if kind is int else ' number'}") from None
        if not (lo <= v <= hi):
            raise argparse.ArgumentTypeError(f"{text} {unit} is outside [{lo}, {hi}]".replace("  ", " "))
        return v

    parse.__name__ = flag
    return parse


class _Given(argparse.Action):
    """Stores the value and remembers that the flag was given (it then pins the estimate)."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        setattr(namespace, {"sensor_order": "order_given", "sensor_family": "family_given"}[self.dest], True)


def _validate(args) -> int:
    from .identification import load_parameters
    from .riglog import RigLog
    from .validation import THESIS_VALIDATION_RMSE, validate

    log = RigLog.read_csv(args.log)
    finger, data = load_parameters(args.params)
    chain = None
    stored = (data.get("identification") or {}).get("sensor")
    if args.cutoff is None and stored:  # the chain the parameters were identified with
        from .sensor import SensorChain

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
        from .plotting import plot_validation

        plot_validation(res, args.plot)
        print(f"figure: {args.plot}")
    return 0


def _rig_sim(args) -> int:
    from . import _core
    from .finger import Finger
    from .identification import load_parameters
    from .excitation import make_protocol, run_on_rig

    truth = load_parameters(args.truth)[0] if args.truth else Finger.thesis()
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


def _reproduce(args) -> int:
    from .reproduce import reproduce

    chapters = [int(c) for c in args.chapters] if args.chapters else None
    report = reproduce(Path(args.out), chapters, quick=args.quick, progress=not args.no_progress)
    print(f"report: {report}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("identify", help="identify K, D, alpha from a rig log (thesis 4.2.1)",
                       description="Equation-error least squares (eqs. 3-21..3-24), refined by "
                                   "output error; prints parameters with standard errors.")
    p.add_argument("log", help="rig log CSV (needs t, p_i, q_i)")
    p.add_argument("--params", help="JSON with the known lengths and masses (default: thesis)")
    p.add_argument("--out", help="write the identified parameters (JSON) here")
    p.add_argument("--plot", help="write a PNG of measured vs identified-model angles")
    p.add_argument("--no-refine", action="store_true", help="equation error only (the thesis method)")
    p.add_argument("--cutoff", type=_bounded(float, 0.0, 1e6, "Hz", "cutoff"),
                   help="same as --sensor-cutoff (kept for old scripts)")
    g = p.add_argument_group("sensor chain (docs/identification.md)",
                             "what the flex reading went through: a pure delay, then a low-pass")
    g.add_argument("--sensor-order", type=_bounded(int, 1, 4, "", "order"), default=1,
                   action=_Given, help="low-pass order 1..4 (default 1)")
    g.add_argument("--sensor-family", choices=["rc", "butter", "bessel"], default="rc",
                   action=_Given, help="rc: identical first-order sections like the virtual rig "
                                       "(default); butter, bessel: analog designs")
    g.add_argument("--sensor-cutoff", type=_bounded(float, 0.0, 1e6, "Hz", "cutoff"),
                   help="corner [Hz] (0: no filter); default 30")
    g.add_argument("--sensor-delay", type=_bounded(float, 0.0, 0.1, "s", "delay"),
                   help="pure delay [s], 0..0.1 (default 0)")
    est = g.add_mutually_exclusive_group()
    est.add_argument("--estimate-sensor", dest="estimate_sensor", action="store_const", const=True,
                     help="estimate the corner and delay with K, D, alpha and choose the order and "
                          "family by comparing fits (only among those pinned by --sensor-order/"
                          "--sensor-family when given); the flags above are the starting guess. "
                          "Default: only when the timing check fires for the assumed chain")
    est.add_argument("--no-estimate-sensor", dest="estimate_sensor", action="store_const", const=False,
                     help="keep the assumed chain even when the timing check says it does not fit")
    p.set_defaults(func=_identify, order_given=False, family_given=False)

    p = sub.add_parser("validate", help="simulate a model on a log's pressures, report RMSE (Table 3.4)")
    p.add_argument("log")
    p.add_argument("--params", required=True, help="parameter JSON (e.g. from identify --out)")
    p.add_argument("--plot", help="PNG like thesis Figs 3-10..3-13")
    p.add_argument("--cutoff", type=_bounded(float, 0.0, 1e6, "Hz", "cutoff"),
                   help="flex sensor first-order low-pass [Hz] (0: none); default: the sensor "
                        "chain stored in --params by identify, else 30")
    p.add_argument("--skip", type=float, default=0.0, help="seconds excluded at the start")
    p.set_defaults(func=_validate)

    p = sub.add_parser("rig-sim", help="run a protocol on the virtual rig and write its log")
    p.add_argument("--protocol", choices=["ramp", "multisine", "validation", "calibration"], default="ramp")
    p.add_argument("--out", required=True, help="log to write: the record as .csv, or .mcap (Foxglove)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--duration", type=float, help="seconds (multisine, validation)")
    p.add_argument("--truth", help="parameter JSON of the rig's true finger (default: thesis)")
    p.add_argument("--config", help="JSON of virtual-rig settings (docs/virtual_rig.md)")
    p.add_argument("--truth-columns", action="store_true",
                   help="also log true angles, chamber pressures, tip and tip force")
    p.set_defaults(func=_rig_sim)

    p = sub.add_parser("reproduce", help="run the thesis experiments on the virtual rig, write a report")
    p.add_argument("chapters", nargs="*", metavar="CHAPTER", help="chapter numbers (default: all)")
    p.add_argument("--out", default="reproduce-out", help="output folder (default reproduce-out)")
    p.add_argument("--quick", action="store_true", help="shorter runs (for smoke tests)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_reproduce)


# ---- plumbing -------------------------------------------------------------------------------


def _command_modules() -> list[str]:
    mods = list(COMMAND_MODULES)
    try:
        pkg = importlib.import_module("softgrip.commands")
    except ModuleNotFoundError:
        return mods
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        mods.append(f"softgrip.commands.{info.name}")
    return mods


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="softgrip", description="Soft gripper modelling, identification, simulation and "
                                     "control (thesis reproduction: softgrip reproduce).")
    parser.add_argument("--version", action="version", version=f"softgrip {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in _command_modules():
        module = sys.modules[__name__] if name == __name__ else importlib.import_module(name)
        module.register(sub)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    from .riglog import RigLogError

    try:
        return int(args.func(args) or 0)
    except (UserError, RigLogError, ValueError, KeyError, OSError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"softgrip {args.command}: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: one line and the shell's 128 + SIGINT, no traceback
        print(f"softgrip {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # python -m softgrip.cli
    sys.exit(main())
