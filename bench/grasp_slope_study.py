"""Does the gripper hold its object behind the rig's slope limit? The offline twin's answer.

The rig's supervisor limits every valve command to 20 bar/s (examples/gripper.toml). This
study runs `softgrip-rig --gripper --offline` (the rig's own loop, bit-identical to it given
the same frames, on the virtual rig's plant: 30/50 ms valves, 3 mrad flex and 5 mbar pressure
noise, the 20 g object at friction 1.0) for 60 s on a reachable reference (the object moved
3 mm either side of the grasp's start at 1 rad/s) with the `slope_limited` preset, its task
gains scaled, against cases the controller is not told about: other valve lags, a delay in
the flex chain (what a busy host's late frames add), the object's mass and the pads' friction
told wrong. It prints a markdown table: how many seeds held the object for the whole run.

    python bench/grasp_slope_study.py [--seeds 6] [--scales 0.1,0.2,0.3,0.5] [--duration 60] [--apps build/apps]
    python bench/grasp_slope_study.py --settings virtual_rig   # the preset the rig had before
"""
from __future__ import annotations

import argparse
import re
import subprocess
import tempfile
from pathlib import Path

from softgrip.apps import executable

REPO = Path(__file__).resolve().parents[1]
REFERENCE = '"sine:0,0.0823,0.003,0.003,1,0.02,0"'
#: the example's own gains, replaced by the preset's (scaled below)
EXAMPLE_GAINS = ("lambda_1", "kv_L", "k_E", "kd_E", "lambda_2", "gripping_stiffness_N_per_m",
                 "gripping_feedforward")
#: slope_limited's scaled gains at scale 1 (= virtual_rig's)
FULL = {"kp_L": 4.0, "kv_L": 1.5, "k_E": 4.0, "kd_E": 2.0, "Gamma_Ed": 0.01}
#: what the controller is not told: (gains it is told, virtual rig keys)
CASES = {
    "nominal": ("", ""),
    "valves 20/40 ms": ("", "time_constant = [0.02, 0.04]"),
    "valves 45/70 ms": ("", "time_constant = [0.045, 0.07]"),
    "flex delay 4 ms": ("", "flex_delay = 0.004"),
    "flex delay 8 ms": ("", "flex_delay = 0.008"),
    "told 10 g": ("object_mass_kg = 0.01", ""),
    "told 30 g": ("object_mass_kg = 0.03", ""),
    "told mu 0.56": ("friction_min = 0.56", ""),
    "told mu 1.04": ("friction_min = 1.04", ""),
}
#: the virtual_rig preset's lead and flex-lag correction, for --settings virtual_rig
VIRTUAL_RIG = "pressure_loop_time_ms = 1\nsensor_lag_ms = 10.61"


def config(scale: float, told: str, plant: str, seed: int, settings: str) -> str:
    text = (REPO / "examples" / "gripper.toml").read_text()
    text = re.sub(r'(?m)^reference = "thesis-7"', f"reference = {REFERENCE}", text)
    for key in EXAMPLE_GAINS:
        text = re.sub(rf"(?m)^{key} = [^\n]*\n", "", text, count=1)
    told_keys = {"object_mass_kg": "0.02", "friction_min": "0.8"}
    for line in filter(None, told.split("\n")):
        told_keys[line.split(" = ")[0]] = line.split(" = ")[1]
    gains = "\n".join(f"{k} = {v * scale:.6g}" for k, v in FULL.items())
    gains += "\n" + "\n".join(f"{k} = {v}" for k, v in told_keys.items())
    if settings == "virtual_rig":
        gains += "\n" + VIRTUAL_RIG
    text = re.sub(r'(?m)^preset = "virtual_rig"[^\n]*', 'preset = "slope_limited"\n' + gains, text)
    return re.sub(r"(?m)^seed = 1\b", f"seed = {seed}\n{plant}", text)


def held(cfg: str, duration: float, workdir: Path, rig: Path) -> bool:
    path = workdir / "study.toml"
    path.write_text(cfg)
    run = subprocess.run([str(rig), "--config", str(path), "--gripper", "--offline",
                          "--duration", str(duration)], capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(run.stderr)
    return "object held" in run.stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--scales", default="0.1,0.2,0.3,0.5")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--settings", choices=("slope_limited", "virtual_rig"), default="slope_limited",
                    help="virtual_rig: the 1 ms lead and the flex-lag correction of the virtual_rig preset")
    ap.add_argument("--apps", type=Path, help="the directory of softgrip-rig (default: the installed one)")
    a = ap.parse_args()
    rig = a.apps / "softgrip-rig" if a.apps else executable("softgrip-rig")
    scales = [float(s) for s in a.scales.split(",")]
    print(f"{a.duration:g} s holds, offline twin, seeds 1..{a.seeds}, {a.settings} lead and flex settings")
    print("| case | " + " | ".join(f"gains x {s:g}" for s in scales) + " |")
    print("|---|" + "---|" * len(scales))
    with tempfile.TemporaryDirectory() as tmp:
        for name, (told, plant) in CASES.items():
            cells = []
            for scale in scales:
                n = sum(held(config(scale, told, plant, seed, a.settings), a.duration, Path(tmp), rig)
                        for seed in range(1, a.seeds + 1))
                cells.append(f"{n}/{a.seeds}")
            print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
