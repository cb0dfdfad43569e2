"""The random-finger campaign of docs/control.md ("Results on fingers the controller was
not tuned on"): prints one line per preset / override, the numbers of its table.

Run: python bench/adaptation_campaign.py   (~10 s; the fingers, seeds and metric are those
of tests/python/test_adaptation_scaling.py, imported from there)
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
import test_adaptation_scaling as T  # noqa: E402
from softgrip import control  # noqa: E402


def campaign(preset, **overrides):
    rng = np.random.default_rng(T.SEED)
    rows = []
    for i in range(T.N_FINGERS):
        f, lag = T.draw_finger(rng)
        seed = 100 + i
        pid = T.rmse_after(f, lag, control.PidController(f, p_max=T.P_MAX), seed)
        ex = T.rmse_after(f, lag, control.AdaptiveSlidingController(f, preset=preset, p_max=T.P_MAX, **overrides), seed)
        for k in (0.7, 1.3):
            est = T.scaled(f, k)
            ad = T.rmse_after(f, lag, control.AdaptiveSlidingController(est, preset=preset, p_max=T.P_MAX, **overrides), seed)
            rows.append((ad, pid, ex))
    ad, pid, ex = np.array(rows).T
    r = ad / ex
    print(f"{preset:10s} {str(overrides):24s} beats PID {np.sum(ad < pid)}/{len(ad)}  RMSE median {np.median(ad):.4f} "
          f"worst {ad.max():.4f}  ratio to exact median {np.median(r):.2f} worst {r.max():.2f}  "
          f"(PID median {np.median(pid):.4f}, exact median {np.median(ex):.4f})")


if __name__ == "__main__":
    campaign("thesis")
    campaign("normalised")
    campaign("normalised", force_leakage=0.0)
