"""An independent generator of compliance experiments (thesis section 6.1) for the tests.

Its own kinematics (planar_finger.py: complex numbers, the deflection solved with fsolve), its
own random fingers, compliances and load-cell forces; softgrip only builds the Finger object
the code under test needs (its kinematics is not used here). Noise: camera 0.2 mm per coordinate, flex angles 0.5 mrad, both Gaussian.
"""

from __future__ import annotations

import numpy as np

import planar_finger as pf

CAMERA_NOISE = 2e-4  # m
ANGLE_NOISE = 5e-4  # rad


def random_finger(rng):
    import softgrip

    L = rng.uniform(0.05, 0.10, 2)
    return softgrip.Finger.thesis().replace(lengths=L.tolist())


def experiment(rng, L, c, poses=10, forces=12, f_max=0.5, camera=CAMERA_NOISE, angle=ANGLE_NOISE,
               spread=np.pi / 3):
    """Samples at ``poses`` random bending angles (load-cell positions), each with ``forces``
    random tip forces of magnitude in [0, f_max] N pushing the tip back against its bending
    direction, within +-``spread`` of it (the cell intercepts the tip's path). Returns a dict
    of arrays (measured q, force, measured tip, true tip, true q)."""
    q_true, force = [], []
    for _ in range(poses):
        q = rng.uniform(0.2, 1.6, 2)
        phi = q.sum()  # tip tangent (sin phi, cos phi); the tip bends towards (cos phi, -sin phi)
        for _ in range(forces):
            a = np.pi - phi + rng.uniform(-spread, spread)  # around -(cos phi, -sin phi)
            force.append(rng.uniform(0, f_max) * np.array([np.cos(a), np.sin(a)]))
            q_true.append(q)
    q_true, force = np.array(q_true), np.array(force)
    z, _ = pf.deflected_tips(L, q_true, c, force)
    tip = np.column_stack([z.real, z.imag])
    return {"q": q_true + rng.normal(0, angle, q_true.shape), "force": force,
            "tip": tip + rng.normal(0, camera, tip.shape), "true_tip": tip, "q_true": q_true}
