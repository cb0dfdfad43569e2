"""The random-finger campaign of docs/control.md ("Results on fingers the controller was
not tuned on"): prints one line per preset / override / sensor chain, the rows of its table.

Run: python bench/adaptation_campaign.py [--seed 11]   (~15 s; the fingers, seeds, estimate
errors and metric are those of tests/python/test_adaptation_scaling.py, imported from there)
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
import test_adaptation_scaling as T  # noqa: E402


def row(label, preset, seed, rig=None, **gains):
    s = T.summary(T.campaign(preset, seed=seed, rig=rig, **gains)[0])
    n = 2 * T.N_FINGERS
    print(f"{label:44s} beats PID {round(s['wins'] * n)}/{n}  RMSE median {s['median_rmse']:.4f} "
          f"worst {s['worst_rmse']:.4f}  ratio to exact median {s['median_ratio']:.2f} "
          f"worst {s['worst_ratio']:.2f}  within 1.5x {round(s['within_1_5'] * n)}/{n}  "
          f"(PID median {s['median_pid']:.4f})")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=T.SEED, help="draw of the 20 fingers (default 11)")
    seed = ap.parse_args().seed
    row("thesis", "thesis", seed)
    row("gradient only (normalised before)", "normalised", seed, **T.GRADIENT_ONLY)
    row("normalised", "normalised", seed)
    row("normalised, 2nd-order chain + 3 ms + 10 mrad", "normalised", seed,
        rig={"flex_order": 2, "flex_delay": 0.003, "flex_noise": 0.01})
