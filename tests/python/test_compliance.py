"""Compliance identification against an independent generator (compliance_generator.py).

Bugs these catch: a moment with the wrong sign or about the wrong point (c comes out biased or
negative), moments on the undeflected geometry (biased at large c F L), the deflection applied
after instead of before segment 2, standard errors too small (the truth falls outside 3 SE too
often) or from a wrong dof, and a model that only fits its own training forces (hold-out).
"""

import numpy as np
import pytest

import compliance_generator as gen
import planar_finger as pf
import softgrip
from softgrip.finger.compliance import ComplianceData, deflected_tips, identify_compliance

SEEDS = range(60)


def _fit(seed, **kw):
    rng = np.random.default_rng(seed)
    finger = gen.random_finger(rng)
    c = rng.uniform(0.5, 5.0, 2)
    d = gen.experiment(rng, np.asarray(finger.lengths), c, **kw)
    return finger, c, d, identify_compliance(finger, ComplianceData(d["q"], d["force"], d["tip"]))


def test_deflected_tips_match_the_independent_kinematics():
    rng = np.random.default_rng(7)
    finger = gen.random_finger(rng)
    L = np.asarray(finger.lengths)
    q = rng.uniform(0.0, 2.0, (20, 2))
    F = rng.uniform(-0.5, 0.5, (20, 2))
    c = np.array([4.0, 2.5])
    tips, beta = deflected_tips(finger, q, F, c)
    for k in range(20):
        z, b = pf.deflected_tip(L, q[k], c, F[k])
        assert abs(complex(*tips[k]) - z) < 1e-12
        np.testing.assert_allclose(beta[k], b, atol=1e-12)
    # zero compliance: the rigid PCC tip
    np.testing.assert_allclose(deflected_tips(finger, q, F, [0.0, 0.0])[0],
                               np.array([finger.tip(qk) for qk in q]), atol=1e-15)


@pytest.fixture(scope="module")
def fits():
    return [_fit(s) for s in SEEDS]


def test_compliances_within_5_percent_and_3_standard_errors(fits):
    rel = np.array([(res.compliance - c) / c for _, c, _, res in fits])
    z = np.array([(res.compliance - c) / res.std_error for _, c, _, res in fits])
    # 60 random fingers, c in [0.5, 5] rad/(N m), 120 samples each: c_0 is within 5 % in every
    # seed, c_1 (shorter lever, smaller moments) in 95 % (its SE reaches 5.7 % when c_1 ~ 0.5)
    assert np.mean(np.abs(rel) < 0.05) >= 0.95, rel
    assert np.all(np.abs(rel[:, 0]) < 0.05), rel[:, 0]
    assert np.mean(np.abs(z) <= 3) >= 0.95, z
    # calibration of the standard errors: z ~ N(0, 1); for 120 values the sample std has a
    # std of ~1/sqrt(240) = 0.065, so it lies in [0.79, 1.21] (+-3.3 sigma) and |mean| < 0.4
    # with probability > 99.9 % when they are right (SEs sqrt(2) too large or small: 0.77, 1.54)
    assert 0.79 < z.std() < 1.21, z.std()
    assert abs(z.mean()) < 0.4, z.mean()


def test_noise_estimate_is_the_camera_noise(fits):
    # residuals carry camera noise plus the angle noise through J_q (~0.07 mm here)
    s = np.array([res.noise_std for *_, res in fits])
    assert np.all((s > gen.CAMERA_NOISE * 0.85) & (s < gen.CAMERA_NOISE * 1.35)), s


def test_hold_out_forces_are_predicted_within_the_camera_noise():
    rng = np.random.default_rng(1234)
    for _ in range(5):
        finger = gen.random_finger(rng)
        L = np.asarray(finger.lengths)
        c = rng.uniform(0.5, 5.0, 2)
        d = gen.experiment(rng, L, c, poses=8, forces=12)
        small = np.linalg.norm(d["force"], axis=1) <= 0.3
        train = ComplianceData(d["q"][small], d["force"][small], d["tip"][small])
        res = identify_compliance(finger, train)
        test_q, test_f, test_tip = d["q"][~small], d["force"][~small], d["tip"][~small]
        pred = deflected_tips(finger, test_q, test_f, res.compliance)[0]
        rigid = np.array([finger.tip(q) for q in test_q])
        rms = np.sqrt(np.mean((pred - test_tip) ** 2))
        rms_rigid = np.sqrt(np.mean((rigid - test_tip) ** 2))
        assert rms <= 1.5 * gen.CAMERA_NOISE, rms
        assert rms_rigid > 3 * gen.CAMERA_NOISE, rms_rigid


def test_no_force_means_no_information():
    rng = np.random.default_rng(3)
    finger = gen.random_finger(rng)
    d = gen.experiment(rng, np.asarray(finger.lengths), np.array([1.0, 1.0]), poses=3, forces=4, f_max=0.0)
    res = identify_compliance(finger, ComplianceData(d["q"], d["force"], d["tip"]))
    assert res.warnings  # not identifiable / at the bound: said, not hidden


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError, match="force"):
        ComplianceData(np.zeros((3, 2)), np.zeros((2, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="tip"):
        ComplianceData(np.zeros((3, 2)), np.zeros((3, 2)), np.full((3, 2), np.nan))
