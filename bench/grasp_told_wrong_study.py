"""Told wrong: objects whose mass the shaped-locked controller is told 50 % off and whose pad
friction it is told 30 % off, held with the shaped and locked dynamic adaptation on and off.

The objects and the grasp are bench/grasp_sequence_study.py's (sides 17-24 mm, 5-20 g, pad
friction 0.5-1.0, set on a support, the grasp made, held for ``--hold`` s on the chapter-7 path,
placed and released), but the controller is told of each object: ``object_mass`` = m x
{0.5, 1.5} and ``friction_min`` = mu x {0.7, 1.3} (four tellings per object; x 1.3 tells a
friction the pads do not have, so the grip-force law squeezes less than the object needs
by its own rule). Adaptation off is ``Gamma_Ed = Gamma_Ld = 0`` (the dynamic adaptation of the
shaped and the locked systems; the length adaptation from the cameras stays). On and off run
the same object with the same rig seeds: the pairs differ only by the adaptation.

Held is the plant's verdict (``dropped``), never a number the controller computes. Prints per
plant and telling: held with adaptation on and off (binomial standard errors), the pairs
where one held and the other dropped, the largest slip of either pad (median of the runs)
and how often adaptation on slid less than off; then every object that one of them dropped.

    python bench/grasp_told_wrong_study.py [--runs 60] [--seed 47] [--hold 4] [--floor 0.5] [--workers 2]
        [--no-camera-tips]
"""
from __future__ import annotations

import argparse
import itertools
from multiprocessing import Pool

import numpy as np

from grasp_sequence_study import TOLD, draw, run, share

MASS_TOLD = (0.5, 1.5)
FRICTION_TOLD = (0.7, 1.3)
OFF = dict(Gamma_Ed=0.0, Gamma_Ld=0.0)


def told_run(args) -> dict:
    """One run: (plant, object, rig seed, hold, mass factor, friction factor, adaptation on, floor [N])."""
    plant, obj, rig_seed, hold, fm, ff, adapt, floor, *camera = args
    side, mass, friction = obj
    told = dict(TOLD, object_mass=fm * mass, friction_min=ff * friction, grip_force_min=floor,
                **({} if adapt else OFF), **({"use_camera_tips": False} if camera and not camera[0] else {}))
    row = run((plant, obj, rig_seed, hold, told, True, 1.0, True))
    return dict(row, mass_told=fm, friction_told=ff, adapt=adapt)


def jobs(objects: np.ndarray, seed: int, plants: list[str], hold: float, floor: float,
         camera: bool = True) -> list[tuple]:
    return [(plant, tuple(o), 1000 * seed + 7 * i, hold, fm, ff, adapt, floor, camera)
            for plant in plants for fm, ff in itertools.product(MASS_TOLD, FRICTION_TOLD)
            for adapt in (True, False) for i, o in enumerate(objects)]


def pairs(rows: list[dict], plant: str, fm: float, ff: float) -> list[tuple[dict, dict]]:
    """(on, off) per object of one plant and telling, in object order."""
    cell = [r for r in rows if r["plant"] == plant and r["mass_told"] == fm and r["friction_told"] == ff]
    on = [r for r in cell if r["adapt"]]
    off = [r for r in cell if not r["adapt"]]
    return list(zip(on, off))


def table(rows: list[dict], plants: list[str]) -> list[str]:
    lines = ["| plant | mass told | friction told | held, adaptation on | held, off | on held where off dropped "
             "| on dropped where off held | max slip on / off, median [mm] | on slid less than off |",
             "|---|---|---|---|---|---|---|---|---|"]
    for plant in plants:
        for fm, ff in itertools.product(MASS_TOLD, FRICTION_TOLD):
            ps = pairs(rows, plant, fm, ff)
            n = len(ps)
            lines.append(f"| {plant} | x {fm:g} | x {ff:g} | {share(sum(not a['dropped'] for a, _ in ps), n)} "
                         f"| {share(sum(not b['dropped'] for _, b in ps), n)} "
                         f"| {sum(not a['dropped'] and b['dropped'] for a, b in ps)} "
                         f"| {sum(a['dropped'] and not b['dropped'] for a, b in ps)} "
                         f"| {np.median([a['max_slip_mm'] for a, _ in ps]):.2f} / {np.median([b['max_slip_mm'] for _, b in ps]):.2f} "
                         f"| {share(sum(a['max_slip_mm'] < b['max_slip_mm'] for a, b in ps), n)} |")
    return lines


def drops(rows: list[dict], plants: list[str]) -> list[str]:
    out = []
    for plant in plants:
        for fm, ff in itertools.product(MASS_TOLD, FRICTION_TOLD):
            for a, b in pairs(rows, plant, fm, ff):
                if a["dropped"] or b["dropped"]:
                    when = lambda r: f"dropped at {r['drop_time']:.2f} s" if r["dropped"] else "held"  # noqa: E731
                    out.append(f"  {plant}, mass x {fm:g}, friction x {ff:g}: side {a['side'] * 1e3:.1f} mm, "
                               f"{a['mass'] * 1e3:.1f} g, mu {a['friction']:.2f}: on {when(a)}, off {when(b)}")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=60, help="objects per seed")
    ap.add_argument("--seed", type=int, default=47)
    ap.add_argument("--hold", type=float, default=4.0, help="hold time [s] before placing")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--plants", default="ideal,virtual")
    ap.add_argument("--floor", type=float, default=TOLD["grip_force_min"],
                    help="grip_force_min [N]: below the objects' need the telling decides the squeeze")
    ap.add_argument("--no-camera-tips", action="store_true",
                    help="the controller reads flex and pressures only (use_camera_tips = false)")
    a = ap.parse_args()
    plants = a.plants.split(",")
    with Pool(a.workers) as pool:
        rows = pool.map(told_run, jobs(draw(a.seed, a.runs), a.seed, plants, a.hold, a.floor, not a.no_camera_tips))
    print(f"objects: {a.runs} from seed {a.seed} (sides 17-24 mm, 5-20 g, friction 0.5-1.0), made on the support, "
          f"hold {a.hold:g} s, grip_force_min {a.floor:g} N{'; no camera tips' if a.no_camera_tips else ''}; told mass x {MASS_TOLD}, friction x {FRICTION_TOLD}; adaptation off: {OFF}\n")
    print("\n".join(table(rows, plants)))
    print("\nobjects dropped with adaptation on or off:")
    print("\n".join(drops(rows, plants)) or "  none")


if __name__ == "__main__":
    main()
