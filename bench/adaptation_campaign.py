"""The random-finger campaign of docs/control.md ("Results on fingers the controller was
not tuned on"): prints one line per preset / override / sensor chain, the rows of its table,
then the chapter-5 constrained run (the compliant obstacle) per controller, where the
composite law's free-tip assumption does not hold.

Run: python bench/adaptation_campaign.py [--seed 11]   (~15 s; the fingers, seeds, estimate
errors and metric are those of tests/python/test_adaptation_scaling.py, imported from there)
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
import numpy as np  # noqa: E402
import test_adaptation_scaling as T  # noqa: E402
import softgrip  # noqa: E402
from softgrip import _core
from softgrip.finger import control, references  # noqa: E402
from softgrip.experiments import chapter5  # noqa: E402


def row(label, preset, seed, rig=None, **gains):
    s = T.summary(T.campaign(preset, seed=seed, rig=rig, **gains)[0])
    n = 2 * T.N_FINGERS
    print(f"{label:44s} beats PID {round(s['wins'] * n)}/{n}  RMSE median {s['median_rmse']:.4f} "
          f"worst {s['worst_rmse']:.4f}  ratio to exact median {s['median_ratio']:.2f} "
          f"worst {s['worst_ratio']:.2f}  within 1.5x {round(s['within_1_5'] * n)}/{n}  "
          f"(PID median {s['median_pid']:.4f})")


def contact_rows():
    """Chapter 5's constrained protocol (thesis finger, estimate x0.7, the foam wall, 20 s,
    RMSE over t >= 5 s) for the presets: in contact the composite law learns the contact
    torque as stiffness."""
    f = softgrip.Finger.thesis()
    est = chapter5.controller_estimate(f)
    runs = {"pid": lambda: control.PidController(est),
            "thesis": lambda: control.AdaptiveSlidingController(est, preset="thesis"),
            "normalised (composite + lead)": lambda: control.AdaptiveSlidingController(est),
            "normalised, composite_weight 0": lambda: control.AdaptiveSlidingController(est, composite_weight=0.0),
            "gradient only": lambda: control.AdaptiveSlidingController(est, **T.GRADIENT_ONLY)}
    for name, make in runs.items():
        rig = _core.VirtualRig(f, chapter5.rig_config("constrained"))
        res = control.simulate_closed_loop(rig, make(), references.thesis_adaptive_constrained(), chapter5.DURATION)
        e = res.error[res.t >= chapter5.TRANSIENT]
        print(f"constrained (obstacle), {name:32s} RMSE {np.sqrt(np.mean(e ** 2)):.4f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=T.SEED, help="draw of the 20 fingers (default 11)")
    seed = ap.parse_args().seed
    row("thesis", "thesis", seed)
    row("gradient only (normalised before)", "normalised", seed, **T.GRADIENT_ONLY)
    row("normalised", "normalised", seed)
    row("normalised, 2nd-order chain + 3 ms + 10 mrad", "normalised", seed,
        rig={"flex_order": 2, "flex_delay": 0.003, "flex_noise": 0.01})
    contact_rows()
