"""Quick start: the thesis finger's kinematics and dynamics, and a pressure step.

Run:  python examples/quickstart.py [--out step.png]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import softgrip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="pressure_step.png", help="plot file (PNG)")
    args = parser.parse_args()

    finger = softgrip.Finger.thesis()
    q, dq = np.array([0.6, 0.9]), np.array([0.5, -0.3])
    np.set_printoptions(precision=6, suppress=False)
    print(finger)
    print(f"q = {q} rad, dq = {dq} rad/s")
    print("tip [m]         ", finger.tip(q))
    print("M [kg m^2]\n", finger.mass_matrix(q))
    print("C [kg m^2/s]\n", finger.coriolis(q, dq))
    print("G [N m]         ", finger.gravity_torque(q))

    # Step of 1 bar on both chambers from the straight finger, 3 s at 1 kHz.
    tr = softgrip.simulate(finger, [0, 0], [0, 0], [1.0, 1.0], dt=1e-3, duration=3.0)
    print(f"after 3 s: q = {tr.q[-1]} rad, tip = {finger.tip(tr.q[-1])} m")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(tr.t, np.degrees(tr.q))
    ax1.set(xlabel="t [s]", ylabel="bending angle [deg]", title="1 bar step on both chambers")
    ax1.legend(["segment 1 (upper)", "segment 2 (lower)"])
    for j, t in enumerate([0.0, 0.02, 0.04, 0.07, 0.1, 0.15, 0.3, 3.0]):
        pts = finger.centre_line(tr.q[int(round(t / 1e-3))]) * 1000
        ax2.plot(pts[:, 0], pts[:, 1], color=plt.cm.viridis(j / 7), label=f"t = {t:g} s")
    ax2.legend(fontsize=7)
    ax2.set(xlabel="x [mm]", ylabel="y [mm] (down)", title="centre line", aspect="equal")
    ax2.invert_yaxis()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
