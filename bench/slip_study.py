"""Slip: how fast the shaped-locked controller's slip detector raises the squeeze after a pad
starts to slide, how soon the slide stops, what it misses and how often it trips for nothing
(docs/control.md, "Slip").

Each run makes its grasp with the sequence (close, load, lift off the support) on an object
drawn from a seed (sides 17-24 mm, 5-20 g, pad friction 0.5-1.0; the controller is told
friction >= 0.5, mass <= 20 g) and holds it on the chapter-7 path. Slip is induced three ways:
  push     a step force down on the object, `--push` x its weight, from 1.5 s into the hold
           (pads of friction 0.5-0.7, where it can slide);
  heavy    an object 1.5-2.5 x heavier than the told bound (30-50 g), judged from the lift;
  slick    pads of friction 0.3-0.4, below the told bound (what the detector cannot see);
and held runs (no push, the told bounds true) of `--held` s count the false triggers. Truth is
the plant's contact state (softgrip.hands.slip: a pad sliding faster than 1 mm/s for at least 0.2 mm);
the controller reads only its pressures, angles and (virtual rig) camera tips. Prints per plant
and case: events, detected within 50 ms, latency (median / max), stop time (median / max)
against 50 ms + the valve lag, and false triggers per minute.

    python bench/slip_study.py [--runs 12] [--seed 23] [--held 60] [--workers 2]
"""
from __future__ import annotations

import argparse
from multiprocessing import Pool

import numpy as np

import softgrip
from softgrip.hands import grasp, shaped_locked as grasp_control, slip
from softgrip.experiments import chapter7

FINGER = softgrip.Finger.thesis()
TOLD = dict(regulate_squeeze=True, friction_min=0.5, object_mass=0.020, grip_margin=1.5,
            disturbance_max=0.0, grip_force_min=0.5, p_max=3.0)
CAP = {"ideal": 2.0, "virtual": 0.8}
#: the slowest chamber's valve lag [s] (the virtual rig's segment 2; the ideal plant has none)
VALVE_LAG = {"ideal": 0.0, "virtual": 0.05}
PUSH_AFTER = 1.5  # [s] into the hold


def draw(seed: int, runs: int, case: str) -> np.ndarray:
    """(runs, 3): side [m], mass [kg], friction for the case."""
    rng = np.random.default_rng(seed)
    side = rng.uniform(0.017, 0.024, runs)
    mass = rng.uniform(0.030, 0.050, runs) if case == "heavy" else rng.uniform(0.005, 0.020, runs)
    mu = {"slick": (0.30, 0.40), "push": (0.5, 0.7)}.get(case, (0.5, 1.0))
    mu = rng.uniform(*mu, runs)
    return np.column_stack([side, mass, mu])


def grasp_run(plant: str, side: float, mass: float, friction: float, seed: int, hold: float,
              push: float = 0.0, slip_on: bool = True, push_start: float = 1e300, detector=None):
    """One sequenced grasp held for `hold` s, a push [N] down on the object from push_start."""
    cfg = {"object": {"side": side, "mass": mass, "push": [0.0, push], "push_start": push_start},
           "contact": {"friction": friction}, "support": {"enabled": True}}
    rig = grasp.thesis_gripper(FINGER, FINGER, plant=plant, force=None, seed=seed, config=cfg)
    gains = dict(chapter7.RIG_GAINS if plant == "virtual" else chapter7.GAINS, **TOLD,
                 grip_force_max=CAP[plant], use_camera_tips=plant == "virtual",
                 sequence=dict(enabled=True, hold_time=hold), slip=dict(detector or {}, enabled=slip_on))
    c = grasp_control.ShapedLockedController(FINGER, FINGER, **gains)
    return grasp.simulate(rig, c, grasp.thesis_reference(), hold + 3.0)


def hold_start(r) -> float:
    phase = r.signals["grasp_phase"]
    k = np.flatnonzero(phase == 2)
    return float(r.t[k[0]]) if len(k) else float("inf")


def hold_end(r) -> float:
    k = np.flatnonzero(r.signals["grasp_phase"] >= 4)
    return float(r.t[k[0]]) if len(k) else float(r.t[-1])


def run(args) -> dict:
    plant, case, (side, mass, mu), seed, hold, push, slip_on, det = args
    if case == "push":
        # the hold's start from a run without the push (the sequence's clock is the plant's)
        t0 = hold_start(grasp_run(plant, side, mass, mu, seed, 0.5))
        r = grasp_run(plant, side, mass, mu, seed, PUSH_AFTER + 1.0, push * mass * 9.81, slip_on, t0 + PUSH_AFTER, det)
        after = t0 + PUSH_AFTER
    else:
        r = grasp_run(plant, side, mass, mu, seed, hold, 0.0, slip_on, detector=det)
        after = hold_start(r)
    rep = slip.judge(r, after=after)
    end = hold_end(r)
    keep = [k for k, o in enumerate(rep.onsets) if o < end]
    return {"plant": plant, "case": case, "dropped": r.dropped, "lifted": np.isfinite(after),
            "latencies": [rep.latencies[k] for k in keep], "stops": [rep.stops[k] for k in keep],
            "rose": [rep.rose[k] for k in keep], "false": rep.false_triggers,
            "minutes": max(0.0, end - after) / 60.0}


def stats(x) -> str:
    x = np.asarray([v for v in x if np.isfinite(v)])
    return f"{1e3 * np.median(x):.0f} / {1e3 * x.max():.0f}" if len(x) else "-"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=12, help="objects per case and plant")
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--held", type=float, default=60.0, help="held runs' hold [s]")
    ap.add_argument("--held-runs", type=int, default=3, help="held runs per plant")
    ap.add_argument("--push", type=float, default=2.0, help="the push, times the object's weight")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--plants", default="ideal,virtual")
    ap.add_argument("--off", action="store_true", help="the detector off (the grip-force law alone)")
    ap.add_argument("--trip-share", type=float, default=None, help="slip.trip_share (default: the gains')")
    ap.add_argument("--filter-time", type=float, default=None, help="slip.filter_time [s] (default: the gains')")
    ap.add_argument("--dwell-time", type=float, default=None, help="slip.dwell_time [s] (default: the gains')")
    a = ap.parse_args()
    det = {k: v for k, v in (("trip_share", a.trip_share), ("filter_time", a.filter_time),
                                         ("dwell_time", a.dwell_time)) if v is not None}
    jobs = []
    for plant in a.plants.split(","):
        for ci, case in enumerate(("push", "heavy", "slick")):
            for i, o in enumerate(draw(a.seed + ci, a.runs, case)):
                jobs.append((plant, case, tuple(o), 1000 * a.seed + 7 * i, 3.0, a.push, not a.off, det))
        for i, o in enumerate(draw(a.seed + 9, a.held_runs, "held")):
            jobs.append((plant, "held", tuple(o), 1000 * a.seed + 11 * i, a.held, 0.0, not a.off, det))
    with Pool(a.workers) as pool:
        rows = pool.map(run, jobs)
    print(f"seed {a.seed}: {a.runs} objects per case, push {a.push:g} x weight from {PUSH_AFTER:g} s into the hold, "
          f"{a.held_runs} held runs of {a.held:g} s per plant; detector {'off' if a.off else 'on'} {det or ''}\n")
    print("| plant | case | runs (dropped) | slip events | detected <= 50 ms | latency [ms] median / max "
          "| stopped <= 50 ms + valve lag | stop [ms] median / max | trips without a slip | false triggers per minute (held) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for plant in a.plants.split(","):
        for case in ("push", "heavy", "slick", "held"):
            rs = [r for r in rows if r["plant"] == plant and r["case"] == case and r["lifted"]]
            lat = [x for r in rs for x in r["latencies"]]
            stop = [x for r in rs for x in r["stops"]]
            budget = 0.05 + VALVE_LAG[plant]
            det = sum(np.isfinite(x) for x in lat)
            minutes = sum(r["minutes"] for r in rs)
            false = sum(r["false"] for r in rs)
            print(f"| {plant} | {case} | {len(rs)} ({sum(r['dropped'] for r in rs)}) | {len(lat)} | {det} "
                  f"| {stats(lat)} | {sum(s <= budget for s in stop)} | {stats(stop)} "
                  f"| {false} | {f'{false / minutes:.2f} ({minutes:.0f} min)' if case == 'held' and minutes else '-'} |")


if __name__ == "__main__":
    main()
