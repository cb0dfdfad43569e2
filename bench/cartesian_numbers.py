"""The fingertip controllers' table of issue 24 (docs/control.md, "Load rejection: the numbers").

Per finger (the thesis finger, docs/control.md's three random fingers and three from --seed),
path (the chapter-6 path shrunk to fit, a 12 x 10 mm ellipse; both held at rest with and
without the load) and plant (ideal, virtual: softgrip.experiments.chapter6_load): the RMSE of the true
tip over t >= 2 s of 20 s without load and with 0.2 N along +x from 5 to 15 s, for the adaptive
Jacobian controller (load observer, the compliance identified from the load-cell holds) and
feedback linearisation; the mean offset one second after the load came on and the largest
length error then; and a 5 mm step's settling and overshoot.

    python bench/cartesian_numbers.py [--seed 24] [--plants ideal,virtual] [--fingers 7]
        [--set KEY=VALUE] [--lead]
"""

from __future__ import annotations

import argparse

from softgrip.experiments import chapter6_load as cn
from softgrip.experiments import chapter6

from cartesian_step_study import gains_arg


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=24)
    ap.add_argument("--plants", default="ideal,virtual")
    ap.add_argument("--fingers", type=int, default=7, help="how many of the fingers (in order)")
    ap.add_argument("--no-step", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a gain of the adaptive controller over the defaults, every run (repeatable)")
    ap.add_argument("--lead", action="store_true",
                    help="the valve lead told of each plant's valve lags (chapter6_load.VALVE_LAG)")
    a = ap.parse_args()
    cn.GAINS = dict(cn.GAINS, **gains_arg(a.set))
    cn.VALVE_LEAD = a.lead
    print(f"gains over the defaults: {cn.GAINS or 'none'}; valve lead: {a.lead}", flush=True)
    print("\n".join(cn.TABLE_HEADER), flush=True)
    steps = []
    for k, (name, f) in enumerate(cn.fingers(a.seed)[:a.fingers]):
        fit, *_ = chapter6.compliance_study(f)
        rows, st = cn.finger_rows(name, f, fit.compliance, a.plants.split(","), 100 + k, not a.no_step)
        for r in rows:
            print(cn.row_line(r), flush=True)
        steps += st
    if steps:
        print()
        print("\n".join(cn.STEP_HEADER))
        for s in steps:
            print(cn.step_line(s))


if __name__ == "__main__":
    main()
