"""The default `identify` (chain assumed, estimated when the timing check fires) on logs of
random fingers through sensor chains the virtual rig does not use (issue 26, item 1): are its
standard errors honest? The larger study is bench/identification_chain_study.py.

Logs from the independent generator (independent_rig.py: LSODA on the numpy finger model, a
digital scipy Butterworth/Bessel chain, the angle read late from the dense output); fingers
from softgrip.study.uncertainty.random_finger. z = (estimate - truth) / reported standard error.
"""

import math

import numpy as np
import pytest

import independent_rig as ir
from softgrip.finger.identification import identify
from softgrip.rig.log import RigLog
from softgrip.study.uncertainty import random_finger


def finger(seed):
    f, lags = random_finger(np.random.default_rng(seed))
    return ir.IndependentFinger(tuple(f.lengths), tuple(f.masses), tuple(f.stiffness),
                                tuple(f.damping), tuple(f.alpha), tuple(lags))


def log_of(f, chain, excitation, seed, trajectory):
    d = ir.generate(f, chain, excitation, seed=seed, trajectory=trajectory)
    return RigLog.from_arrays(t=d["t"], p=d["p"], q=d["q"])


MULTISINE = ir.Multisine(duration=20.0)
# Chains of the study's family: butter/bessel order 1-3, 15-45 Hz, 0-4 ms, with and without
# quantisation; each finger twice.
CASES = [
    (3, ir.Chain("bessel", 3, 38.0, 0.0025, quantum=0.0)),
    (3, ir.Chain("butter", 1, 18.0, 0.0035)),
    (8, ir.Chain("butter", 2, 42.0, 0.0005)),
    (8, ir.Chain("bessel", 2, 22.0, 0.0015, quantum=0.0)),
]


@pytest.fixture(scope="module")
def multisine_z():
    trajectories, zs = {}, []
    for k, (seed, chain) in enumerate(CASES):
        f = finger(seed)
        if seed not in trajectories:
            trajectories[seed] = ir.true_trajectory(f, MULTISINE)
        res = identify(log_of(f, chain, MULTISINE, 100 + k, trajectories[seed]), known=f.known())
        zs.append((res.values - f.truth) / res.std_errors)
        print(f"\n{chain}: chain {res.sensor.describe()} (estimated: {res.sensor_estimated}), "
              f"rel. error {np.array2string(100 * (res.values / f.truth - 1), precision=2)} %, "
              f"z {np.array2string(zs[-1], precision=2)}")
    return np.array(zs)


def test_default_identify_z_is_neither_too_wide_nor_too_narrow(multisine_z):
    """24 z-scores (4 logs x 6 parameters): honest errors give RMS(z) near 1. The bounds
    are what ~8 effectively independent z allow (K and alpha of a segment move together):
    chi-square(8) 0.5 % and 99.5 % points give RMS(z) in [0.39, 1.56]; errors 2x too wide
    (RMS ~0.5 at best here) or too narrow fail, and so does any |z| > 4."""
    Z = multisine_z
    rms = math.sqrt(float(np.mean(Z ** 2)))
    assert 0.39 <= rms <= 1.56, (rms, Z)
    assert np.max(np.abs(Z)) <= 4.0, Z


def test_on_a_ramp_a_quiet_check_does_not_make_D_exact():
    """On a ramp a delay reads as damping (both follow the rate): a slow chain assumed as
    the default one leaves D far off while the timing check stays quiet. The default's errors
    carry the prior on the assumed chain's delay, so D's z is honest; without it (the chain
    declared known: estimate_sensor=False) the same fit is many errors off."""
    f = finger(5)
    ramp = ir.Ramp()
    log = log_of(f, ir.Chain("butter", 3, 15.0, 0.004), ramp, 7, ir.true_trajectory(f, ramp))
    res = identify(log, known=f.known())
    told = identify(log, known=f.known(), estimate_sensor=False)
    z = (res.values - f.truth) / res.std_errors
    z_told = (told.values - f.truth) / told.std_errors
    print(f"\nramp: D error {np.array2string(100 * (res.values[2:4] / f.truth[2:4] - 1), precision=1)} %,"
          f" z {np.array2string(z, precision=2)}, chain declared known: z "
          f"{np.array2string(z_told, precision=1)}")
    assert not res.timing.fired and res.std_errors_unwidened is not None
    assert np.max(np.abs(z_told[2:4])) > 3  # the bias the prior is for
    # The slowest chain of the family (low-frequency delay ~25 ms, the assumed one 5.3 ms):
    # K_1 and alpha_1 stay ~2.6 errors off (the prior hardly moves them on a ramp)
    assert np.all(np.abs(z) <= 3.0), z
    assert np.max(np.abs(z[2:4])) < 0.5 * np.max(np.abs(z_told[2:4]))
    np.testing.assert_allclose(res.values, told.values, rtol=1e-12)  # only the errors differ
