"""The 5 mm step of issue 24 item 3 per finger and plant (docs/control.md, "The 5 mm step").

Chapter 6's setting (estimates at 70 %, base and junction compliance, the controller given
the compliance identified from the load-cell holds; softgrip.experiments.chapter6_load): from rest at
the centre of each finger's 12 x 10 mm ellipse (or, where none is held, of its shrunk
chapter-6 path) after 8 s of adaptation, a 5 mm step of the
reference (no shaping), judged by the plant's true tip: when it first comes within
max(2 %, 0.2 mm) of the target, from when it stays there, the overshoot, the last second's
mean offset and largest error, and the largest distance from the start in the second before
the step (how far the tip wanders at rest). Target: within 1 s, overshoot <= 10 %.

    python bench/cartesian_step_study.py [--seed 24] [--plants ideal,virtual] [--fingers 7]
        [--set torque_gain=0] [--camera-noise-mm 0.2] [--lead] [--rig flex_noise=0]
"""

from __future__ import annotations

import argparse
import ast

from softgrip.experiments import chapter6_load as cn
from softgrip.experiments import chapter6


def gains_arg(items) -> dict:
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        if not value:
            raise SystemExit(f"--set {item!r}: expected KEY=VALUE")
        v = ast.literal_eval(value)
        out[key] = list(v) if isinstance(v, tuple) else v
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=24, help="the seed of the last three fingers")
    ap.add_argument("--plants", default="ideal,virtual")
    ap.add_argument("--fingers", type=int, default=7, help="how many of the fingers (in order)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a gain of the adaptive controller over the defaults (repeatable)")
    ap.add_argument("--camera-noise-mm", type=float, default=None,
                    help="the virtual rig's camera noise (default: chapter 6's 0.2 mm)")
    ap.add_argument("--lead", action="store_true",
                    help="the valve lead told of each plant's valve lags (chapter6_load.VALVE_LAG)")
    ap.add_argument("--rig", action="append", default=[], metavar="KEY=VALUE",
                    help="a key of the virtual plant's rig configuration (repeatable): flex_noise=0, ...")
    a = ap.parse_args()
    cn.VALVE_LEAD = a.lead
    overrides = gains_arg(a.rig)
    gains = gains_arg(a.set)
    camera = None if a.camera_noise_mm is None else dict(chapter6.CAMERA, noise=a.camera_noise_mm * 1e-3)
    print(f"gains over the defaults: {gains or 'none'}; valve lead: {a.lead}; camera noise: "
          f"{(camera or chapter6.CAMERA)['noise'] * 1e3:g} mm on the virtual plant (0 on the ideal); "
          f"virtual plant over chapter 6's: {overrides or 'none'}")
    print("\n".join(cn.STEP_HEADER), flush=True)
    for k, (name, f) in enumerate(cn.fingers(a.seed)[:a.fingers]):
        centre = cn.ellipse_path(f)[2]
        if centre is None:  # then the shrunk chapter-6 path's centre
            centre = cn.shrunk_path(f)[2]
        if centre is None:
            print(f"| {name} | - | no path held with and without the load: no start pose | | | | | |")
            continue
        fit, *_ = chapter6.compliance_study(f)
        for plant in a.plants.split(","):
            m = cn.step_response(f, centre, plant, 100 + k, fit.compliance, gains, camera, overrides)
            print(cn.step_line(dict(vars(m), finger=name, plant=plant)), flush=True)


if __name__ == "__main__":
    main()
