"""Issue 11, part 2: adaptive control on fingers the controller was not tuned on. Random
fingers (lengths 50-90 mm, masses 10-30 g, K 0.04-0.10 N m/rad, D 2-5 mN m s/rad, alpha
0.05-0.09 N m/bar, valve lags 20-80 ms), the controller's masses, K, D and valve lags 30 % off
(x0.7 and x1.3; lengths and alpha known), free thesis reference, 20 s on the virtual rig (C++
closed-loop simulator), RMSE of the true angle over t >= 10 s.

Compared with PID (Table 4.2) on the same finger and seed, and with the same adaptive
controller given the exact model (and the true valve lags). The thesis preset (one scalar Ld)
and the gradient law without the composite term and the lead (what the normalised preset was
before) are the mutants that must fail. Numbers: docs/control.md, "Composite adaptation".
"""

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger import control, references
from softgrip.study.uncertainty import random_finger, scaled_estimate

N_FINGERS = 20
SEED = 11
P_MAX = 3.0  # bar: the reference is reachable on every drawn finger (saturation is tested apart)
DURATION, AFTER = 20.0, 10.0


def draw_finger(rng):
    return random_finger(rng)  # the package's definition (softgrip.study.uncertainty), shared with sweeps


def scaled(f, k):
    return scaled_estimate(f, k)


def rmse_after(finger, lag, controller, seed, saturation=None, rig=None):
    rig = _core.VirtualRig(finger, dict({"seed": seed, "time_constant": lag, "p_max": P_MAX}, **(rig or {})))
    res = control.simulate_closed_loop(rig, controller, references.thesis_adaptive_free(), DURATION)
    late = res.t >= AFTER
    if saturation is not None:  # fraction of late samples with a command at p_max
        saturation.append(float(np.mean(np.any(res.p_cmd[late] >= P_MAX - 1e-9, axis=1))))
    e = res.error[late]
    return float(np.sqrt(np.mean(e ** 2)))  # both segments


#: what the normalised preset ran before the composite law and the lead (the mutant)
GRADIENT_ONLY = dict(composite_weight=0.0, leakage=0.01, valve_lag=0.0, estimate_valve_lag=False)


def campaign(preset, seed=SEED, rig=None, **gains):
    """(adaptive, pid, exact-model adaptive) RMSE per run, runs = fingers x (0.7, 1.3), and
    the saturated fraction of every exact-model run. The valve lag the lead starts from is the
    estimate's too (x0.7, x1.3; the true one for the exact model), unless the gains switch the
    lead off."""
    rng = np.random.default_rng(seed)
    lead = preset == "normalised" and gains.get("valve_lag", None) != 0.0
    rows, saturation = [], []
    for i in range(N_FINGERS):
        finger, lag = draw_finger(rng)
        run_seed = 100 + i

        def adaptive(est, k):
            kw = dict(gains, valve_lag=[k * v for v in lag]) if lead else gains
            return control.AdaptiveSlidingController(est, preset=preset, p_max=P_MAX, **kw)

        pid = rmse_after(finger, lag, control.PidController(finger, p_max=P_MAX), run_seed, rig=rig)
        exact = rmse_after(finger, lag, adaptive(finger, 1.0), run_seed, saturation, rig=rig)
        for k in (0.7, 1.3):
            ad = rmse_after(finger, lag, adaptive(scaled(finger, k), k), run_seed, rig=rig)
            rows.append((ad, pid, exact))
    return np.array(rows), np.array(saturation)


@pytest.fixture(scope="module")
def normalised_campaign():
    return campaign("normalised")


@pytest.fixture(scope="module")
def normalised(normalised_campaign):
    return normalised_campaign[0]


@pytest.fixture(scope="module")
def thesis():
    return campaign("thesis")[0]


@pytest.fixture(scope="module")
def gradient_only():
    return campaign("normalised", **GRADIENT_ONLY)[0]


def test_reference_is_reachable_on_every_drawn_finger(normalised_campaign):
    # P_MAX = 3 bar must not saturate the steady motion, or the campaign would measure the
    # anti-windup instead of the adaptation: after 10 s the exact-model controller commands
    # p_max in less than 1 % of the samples on every finger
    assert normalised_campaign[1].max() < 0.01


def summary(rows):
    ad, pid, exact = rows.T
    ratio = ad / exact
    return {"wins": float(np.mean(ad < pid)), "within_1_5": float(np.mean(ratio <= 1.5)),
            "median_ratio": float(np.median(ratio)), "worst_ratio": float(ratio.max()),
            "median_rmse": float(np.median(ad)), "worst_rmse": float(ad.max()),
            "median_pid": float(np.median(pid))}


def test_adaptive_beats_pid_and_comes_within_1_5x_of_the_exact_model(normalised):
    # Issue 11's bar, in at least 95 % of the 40 runs each. Measured (seed 11): wins 40/40,
    # ratio <= 1.5 in 40/40, median 1.03, worst 1.29; RMSE median 3.2 mrad against PID's 33.
    s = summary(normalised)
    print("normalised", s)
    assert s["wins"] >= 0.95
    assert s["within_1_5"] >= 0.95
    assert s["median_ratio"] < 1.15


def test_the_mutants_fail_the_same_bar(thesis, gradient_only):
    # the thesis's one scalar Ld, and the per-parameter gradient law without the composite term
    # and the lead (measured: 3.3x median, 10.9x worst, 30 % of runs within 1.5x)
    t, g = summary(thesis), summary(gradient_only)
    print("thesis", t, "\ngradient only", g)
    assert t["wins"] < 0.95 and t["within_1_5"] < 0.5
    assert g["within_1_5"] < 0.5 and g["median_ratio"] > 2.0


@pytest.mark.parametrize("rig,seed", [
    ({"flex_order": 2, "flex_delay": 0.003, "flex_noise": 0.01}, 11),  # not the chain it assumes
    ({}, 12),                                                         # other fingers
])
def test_the_bar_holds_on_other_sensor_chains_and_fingers(rig, seed):
    # A second-order flex chain with 3 ms of delay and 3x the noise (the controller still
    # assumes one 30 Hz section), and a second draw of 20 fingers. Measured: within 1.5x in
    # 40/40 and 40/40, medians 1.01 and 1.03; RMSE 5.0 and 2.8 mrad against PID's 29 and 34.
    s = summary(campaign("normalised", seed=seed, rig=rig)[0])
    print(rig, seed, s)
    assert s["wins"] >= 0.95
    assert s["within_1_5"] >= 0.95


def test_robust_modifications_stop_the_noise_driven_drift_of_the_damping_estimate():
    # Holding still (no excitation) under 10 mrad flex noise, the gradient law's D column
    # Y_D^T s contains -Lambda^2 n^2 < 0 on average, so D_hat creeps up for ever without a
    # robust modification (thesis preset: +48 % at 60 s, +74 % at 240 s, still rising). The
    # composite law's prior pull (through P, at the forgetting rate, along the unexcited
    # damping direction) holds it: measured 1.02 at 60 and 240 s. Its mutant, the per-parameter
    # gradient law without dead zone and leakage, keeps drifting (1.21 -> 1.36).
    f = softgrip.Finger.thesis()
    ref = references.sinusoid(0.8, 0.0, 0.0)

    def damping_ratio(**kw):
        rig = _core.VirtualRig(f, {"seed": 4, "flex_noise": 0.01})
        c = control.AdaptiveSlidingController(f, **kw)
        res = control.simulate_closed_loop(rig, c, ref, 240.0, q0=[0.8, 0.8])
        d = res.signals["damping_hat_1"] / f.damping[0]
        return d[np.searchsorted(res.t, 60.0)], d[-1]

    d60, d240 = damping_ratio(preset="normalised")
    assert abs(d60 - 1.0) < 0.05 and abs(d240 - 1.0) < 0.05
    m60, m240 = damping_ratio(preset="normalised", s_dead_zone=0.0, **GRADIENT_ONLY | {"leakage": 0.0})
    assert m240 > 1.05 * m60 and m240 > 1.2
    t60, t240 = damping_ratio(preset="thesis")
    assert t240 > 1.05 * t60


def test_standard_errors_of_an_identification_set_the_gains():
    # the layout `softgrip identify --out` writes; u_j = max(3 sigma_j, 0.1 |theta_j|), the
    # masses (no standard error) 0.3 |theta_j|, the damping plus K * 50 ms; Ld_j = 30 u_j^2
    f = softgrip.Finger.thesis()
    params = dict(f.to_dict(), std_errors={"stiffness": [0.004, 1e-5], "damping": [3e-4, 3e-4],
                                           "alpha": [1e-4, 1e-4]})
    theta_std = control.theta_std_from_parameters(params, 2)
    assert np.isnan(theta_std[:2]).all()
    c = control.AdaptiveSlidingController(f, theta_std=theta_std)
    u = np.array([0.3 * 0.020, 0.3 * 0.0251, 3 * 0.004, 0.1 * 0.070,
                  3 * 3e-4 + 0.068 * 0.05, 3 * 3e-4 + 0.070 * 0.05])
    np.testing.assert_allclose(c.Ld, 30.0 * u ** 2, rtol=1e-12)
    np.testing.assert_array_equal(control.AdaptiveSlidingController(f, preset="thesis").Ld, 0.001)
    with pytest.raises(ValueError, match="preset 'fast'"):
        control.AdaptiveSlidingController(f, preset="fast")
    with pytest.raises(ValueError, match="theta_std: expected shape"):
        control.AdaptiveSlidingController(f, theta_std=[0.1, 0.2])
    with pytest.raises(ValueError, match="std_errors.damping"):
        control.theta_std_from_parameters(dict(params, std_errors={"damping": [1e-4]}), 2)
