"""Issue 11, part 2: adaptation gains scaled to the finger, on fingers the controller was
not tuned on. Random fingers (lengths 50-90 mm, masses 10-30 g, K 0.04-0.10 N m/rad,
D 2-5 mN m s/rad, alpha 0.05-0.09 N m/bar, valve lags 20-80 ms), the controller's masses, K,
D 30 % off (x0.7 and x1.3; lengths and alpha known), free thesis reference, 20 s on the
virtual rig (C++ closed-loop simulator), RMSE of the true angle over t >= 10 s.

Compared with PID (Table 4.2) on the same finger and seed, and with the same adaptive
controller given the exact model. The thesis preset (one scalar Ld) is the mutant that must
fail. Numbers: docs/control.md, "Adaptation gains scaled to the finger".
"""

import numpy as np
import pytest

import softgrip
from softgrip import _core, control, references
from softgrip.uncertainty import random_finger, scaled_estimate

N_FINGERS = 20
SEED = 11
P_MAX = 3.0  # bar: the reference is reachable on every drawn finger (saturation is tested apart)
DURATION, AFTER = 20.0, 10.0


def draw_finger(rng):
    return random_finger(rng)  # the package's definition (softgrip.uncertainty), shared with sweeps


def scaled(f, k):
    return scaled_estimate(f, k)


def rmse_after(finger, lag, controller, seed, saturation=None):
    rig = _core.VirtualRig(finger, {"seed": seed, "time_constant": lag, "p_max": P_MAX})
    res = control.simulate_closed_loop(rig, controller, references.thesis_adaptive_free(), DURATION)
    late = res.t >= AFTER
    if saturation is not None:  # fraction of late samples with a command at p_max
        saturation.append(float(np.mean(np.any(res.p_cmd[late] >= P_MAX - 1e-9, axis=1))))
    e = res.error[late]
    return float(np.sqrt(np.mean(e ** 2)))  # both segments


def campaign(preset):
    """(adaptive, pid, exact-model adaptive) RMSE per run, runs = fingers x (0.7, 1.3), and
    the saturated fraction of every exact-model run."""
    rng = np.random.default_rng(SEED)
    rows, saturation = [], []
    for i in range(N_FINGERS):
        finger, lag = draw_finger(rng)
        seed = 100 + i
        pid = rmse_after(finger, lag, control.PidController(finger, p_max=P_MAX), seed)
        exact = rmse_after(finger, lag, control.AdaptiveSlidingController(finger, preset=preset, p_max=P_MAX),
                           seed, saturation)
        for k in (0.7, 1.3):
            est = scaled(finger, k)
            ad = rmse_after(finger, lag, control.AdaptiveSlidingController(est, preset=preset, p_max=P_MAX), seed)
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


def test_reference_is_reachable_on_every_drawn_finger(normalised_campaign):
    # P_MAX = 3 bar must not saturate the steady motion, or the campaign would measure the
    # anti-windup instead of the adaptation: after 10 s the exact-model controller commands
    # p_max in less than 1 % of the samples on every finger
    assert normalised_campaign[1].max() < 0.01


def summary(rows):
    ad, pid, exact = rows.T
    ratio = ad / exact
    return {"wins": float(np.mean(ad < pid)), "median_ratio": float(np.median(ratio)),
            "worst_ratio": float(ratio.max()), "median_rmse": float(np.median(ad)),
            "worst_rmse": float(ad.max())}


def test_normalised_gains_beat_pid_on_random_fingers(normalised, thesis):
    s, t = summary(normalised), summary(thesis)
    print("normalised", s, "\nthesis", t)
    assert s["wins"] >= 0.95
    # the mutant: the thesis's one scalar Ld (what softgrip ran before) fails the same bar
    assert t["wins"] < 0.95
    # and the normalised law tracks better in absolute terms, run by run at the median and
    # in the worst case (measured: 0.014 vs 0.027 rad median, 0.024 vs 0.049 worst)
    assert s["median_rmse"] < 0.7 * t["median_rmse"]
    assert s["worst_rmse"] < 0.7 * t["worst_rmse"]


def test_distance_to_the_exact_model_controller_is_reported_not_met(normalised, thesis):
    # Issue 11 asks for RMSE(t >= 10 s) within 1.5x of the same controller given the exact
    # model. That is NOT met (docs/control.md: median 3.3x, worst 10.9x; the thesis preset
    # 5.0x / 11.1x). What holds, and is held here so that a regression shows: the median
    # ratio of the normalised preset is below the thesis preset's.
    assert summary(normalised)["median_ratio"] < summary(thesis)["median_ratio"]


def test_robust_modifications_stop_the_noise_driven_drift_of_the_damping_estimate():
    # Holding still (no excitation) under 10 mrad flex noise, the gradient law's D column
    # Y_D^T s contains -Lambda^2 n^2 < 0 on average, so D_hat creeps up for ever without a
    # robust modification (thesis preset: +44 % at 30 s, +74 % at 240 s, still rising). With
    # the dead zone and leakage it settles and returns towards the estimate; the same
    # normalised gains without them keep drifting (the mutant).
    f = softgrip.Finger.thesis()
    ref = references.sinusoid(0.8, 0.0, 0.0)

    def damping_ratio(**kw):
        rig = _core.VirtualRig(f, {"seed": 4, "flex_noise": 0.01})
        c = control.AdaptiveSlidingController(f, **kw)
        res = control.simulate_closed_loop(rig, c, ref, 240.0, q0=[0.8, 0.8])
        d = res.signals["damping_hat_1"] / f.damping[0]
        return d[np.searchsorted(res.t, 60.0)], d[-1]

    d60, d240 = damping_ratio(preset="normalised")
    assert d240 < d60 and d240 < 1.15
    m60, m240 = damping_ratio(preset="normalised", s_dead_zone=0.0, leakage=0.0, force_leakage=0.0)
    assert m240 > 1.05 * m60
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
