"""Identification: the "must show" of issue 3 on logs of the virtual rig with several seeds
and parameter sets other than Table 3.2, plus the laws its parts rest on."""

import json
import math

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger.identification import (denoise_pressure, equation_error, identify,
                                     load_parameters, save_parameters, spectral_covariance)
from softgrip.finger.excitation import multisine, ramp, run_on_rig
from softgrip.rig.log import RigLog

THESIS = softgrip.Finger.thesis()
OTHER = THESIS.replace(stiffness=[0.09, 0.05], damping=[0.004, 0.002], alpha=[0.06, 0.08])
HEAVY = THESIS.replace(masses=[0.03, 0.02], lengths=[0.06, 0.085], stiffness=[0.05, 0.08],
                       damping=[0.002, 0.0035], alpha=[0.07, 0.07])


def truth_of(f):
    return np.r_[f.stiffness, f.damping, f.alpha]


def rel_error(res, f):
    return res.values / truth_of(f) - 1.0


def z_scores(res, f):
    return (res.values - truth_of(f)) / res.std_errors


#: the fingers (Table 3.2 and two others) and seeds each protocol is identified on
FINGERS_AND_SEEDS = pytest.mark.parametrize("finger,seed", [(THESIS, 1), (THESIS, 2), (OTHER, 3), (HEAVY, 4)],
                                            ids=["thesis-1", "thesis-2", "other-3", "heavy-4"])


def identified(finger, seed, protocol):
    """The identification of ``protocol`` run on a virtual rig of ``finger``, and its relative errors."""
    res = identify(run_on_rig(_core.VirtualRig(finger, None, seed), protocol()), known=finger)
    return res, rel_error(res, finger)


@FINGERS_AND_SEEDS
def test_ramp_gives_K_alpha_within_5pc_ratio_within_1pc_and_flags_D(finger, seed):
    res, e = identified(finger, seed, ramp)
    assert np.all(np.abs(e[[0, 1, 4, 5]]) < 0.05), e
    ratio = (res.values[4:] / res.values[:2]) / (finger.alpha / finger.stiffness)
    assert np.all(np.abs(ratio - 1) < 0.01), ratio
    assert {"D_1", "D_2"} <= set(res.poorly_excited)
    assert any("D_1 is poorly excited" in w for w in res.warnings)
    assert {"K_1", "K_2", "alpha_1", "alpha_2"}.isdisjoint(res.poorly_excited)
    assert np.all(np.abs(z_scores(res, finger)) < 3), z_scores(res, finger)


@FINGERS_AND_SEEDS
def test_multisine_gives_K_alpha_within_2pc_and_D_within_10pc(finger, seed):
    res, e = identified(finger, seed, multisine)
    assert np.all(np.abs(e[[0, 1, 4, 5]]) < 0.02), e
    assert np.all(np.abs(e[[2, 3]]) < 0.10), e
    assert res.poorly_excited == []
    assert np.all(np.abs(z_scores(res, finger)) < 3), z_scores(res, finger)


def test_plain_least_squares_errors_would_be_far_too_small():
    """The residuals are strongly correlated (smoothing, the sensor filter, slow model error):
    the white-noise formula sigma^2 (A^T A)^-1 underestimates the errors several times."""
    from softgrip.finger.identification import _smooth

    log = run_on_rig(_core.VirtualRig(THESIS, None, 5), ramp())
    res = equation_error(log)
    q, dq, ddq, ps, _ = _smooth(log, 0.05, 30.0)
    Y = _core.stacked_regressor(THESIS, q, dq, ddq)
    known = (Y[:, :2] @ THESIS.masses).reshape(-1, 2)
    for i in range(2):
        A = np.column_stack([q[:, i], dq[:, i], -ps[:, i]])
        x = np.linalg.lstsq(A, -known[:, i], rcond=None)[0]
        e = A @ x + known[:, i]
        plain = np.sqrt(np.mean(e ** 2) * np.diag(np.linalg.inv(A.T @ A)))
        np.testing.assert_allclose(x, res.values[i::2], rtol=1e-9)
        assert np.all(res.std_errors[i::2] > 3 * plain), (res.std_errors[i::2], plain)


def test_equation_error_recovers_exact_parameters_from_exact_derivatives():
    """equation_error on a log where its method is exact: the angles are cubic polynomials of
    time (a cubic Savitzky-Golay fit returns them and their derivatives exactly) and the
    pressures solve eq. (3-19) for them (the model layer's inverse dynamics, tau = alpha p).
    The least squares (3-21)..(3-24) must then give K, D, alpha of the true finger to rounding:
    a wrong sign or column in the regression, a mis-assembled stacked regressor, or smoothing
    that shifts the pressures against the angles would not."""
    dt = 1e-3
    t = np.arange(0.0, 4.0, dt)
    coef = np.array([[0.3, 0.9, -0.2, 0.02], [1.2, -0.6, 0.25, -0.03]])  # q_i = sum c_j t^j
    powers = np.vander(t, 4, increasing=True)
    q = powers @ coef.T
    dq = powers[:, :3] @ (coef[:, 1:] * [1, 2, 3]).T
    ddq = powers[:, :2] @ (coef[:, 2:] * [2, 6]).T
    tau = np.array([OTHER.inverse_dynamics(q[k], dq[k], ddq[k]) for k in range(t.size)])
    log = RigLog.from_arrays(t, p=tau / OTHER.alpha, q=q)
    # A 5-sample window: smoothing the (non-polynomial) pressures then errs by about
    # (5 dt)^4 times their fourth derivative, ~1e-10 here.
    res = equation_error(log, known=OTHER, window=5 * dt, cutoff=None)
    assert res.method == "equation-error"
    np.testing.assert_allclose(res.values, truth_of(OTHER), rtol=1e-6)


def test_spectral_covariance_is_the_ordinary_one_for_white_residuals():
    rng = np.random.default_rng(2)
    k, p = 20000, 3
    J = rng.normal(size=(k, 1, p)) * np.array([1.0, 2.0, 0.5])
    r = rng.normal(0, 0.1, (k, 1))
    cov = spectral_covariance(J, r)
    ordinary = 0.01 * np.linalg.inv(J[:, 0].T @ J[:, 0])
    np.testing.assert_allclose(np.sqrt(np.diag(cov)), np.sqrt(np.diag(ordinary)), rtol=0.05)


def test_spectral_covariance_grows_with_residual_correlation():
    """AR(1) residuals with correlation a: the variance of a mean grows by (1+a)/(1-a)."""
    rng = np.random.default_rng(3)
    k, a = 40000, 0.9
    e = rng.normal(size=k)
    r = np.empty(k)
    r[0] = e[0]
    for t in range(1, k):
        r[t] = a * r[t - 1] + e[t]
    J = np.ones((k, 1, 1))
    var = spectral_covariance(J, r[:, None], smooth_hz=2.0)[0, 0]
    expected = np.var(r) / k * (1 + a) / (1 - a)
    assert var == pytest.approx(expected, rel=0.15)


def test_denoising_keeps_the_sines_and_removes_most_white_noise():
    rng = np.random.default_rng(4)
    t = np.arange(30000) * 1e-3
    clean = 1.0 + 0.3 * np.sin(2 * np.pi * 0.5 * t) + 0.1 * np.sin(2 * np.pi * 3.0 * t)
    noisy = clean + rng.normal(0, 0.005, t.size)
    den = denoise_pressure(noisy[:, None])[:, 0]
    assert np.sqrt(np.mean((den - clean) ** 2)) < 0.1 * 0.005


def test_parameter_file_round_trip_and_unknown_keys(tmp_path):
    log = run_on_rig(_core.VirtualRig(THESIS, None, 1), multisine(duration=10.0))
    res = identify(log)
    path = save_parameters(res, tmp_path / "p.json")
    finger, data = load_parameters(path)
    np.testing.assert_allclose(finger.stiffness, res.finger.stiffness)
    assert set(data["std_errors"]) == {"stiffness", "damping", "alpha"}
    assert data["identification"]["method"] == "output-error"
    data["stifness"] = [1, 2]
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(ValueError, match="unknown key.*stifness"):
        load_parameters(tmp_path / "bad.json")


def test_too_short_or_irregular_logs_are_refused():
    t = np.arange(50) * 1e-3
    short = RigLog.from_arrays(t=t, p=np.ones((50, 2)), q=np.zeros((50, 2)))
    with pytest.raises(ValueError, match="only 50 samples"):
        identify(short)
    t = np.cumsum(np.r_[0, np.full(199, 1e-3)])
    t[100:] += 0.01
    gap = RigLog.from_arrays(t=t, p=np.ones((200, 2)), q=np.zeros((200, 2)))
    with pytest.raises(ValueError, match="irregular sampling"):
        identify(gap)


def test_output_error_reaches_the_least_squares_optimum(monkeypatch):
    """Our Broyden/chord Gauss-Newton lands where scipy's trust-region least squares (run to
    tight tolerances on the same residual) does, within a fraction of a standard error."""
    from scipy import optimize

    import softgrip.finger.identification as ident

    log = run_on_rig(_core.VirtualRig(OTHER, None, 9), ramp())
    ee = equation_error(log, known=OTHER)
    ours = ident.output_error(log, ee, fine_substeps=1)

    def reference(residual, x0, scale, **_):
        fun = lambda x: residual(np.maximum(x, 1e-12), 1).reshape(-1)  # noqa: E731
        sol = optimize.least_squares(fun, x0, x_scale=scale, xtol=1e-12, ftol=1e-14,
                                     gtol=1e-14, diff_step=1e-6, bounds=(0, np.inf))
        r = residual(sol.x, 1)
        return ident._FitResult(sol.x, r, sol.jac.reshape(r.shape + (x0.size,)), sol.nfev,
                                True, "", False)

    monkeypatch.setattr(ident, "_gauss_newton", reference)
    exact = ident.output_error(log, ee, fine_substeps=1)
    assert np.all(np.abs(ours.values - exact.values) < 0.3 * ours.std_errors)


def test_standard_errors_are_calibrated_over_seeds():
    """docs/identification.md: the reported standard errors are calibrated (slightly
    conservative). Tested both ways over 30 seeds of a 10 s multisine (the identify()
    docstring's log; ~0.3-0.8 s each): per parameter, the 1-sigma and 2-sigma intervals must
    cover the truth about 68.3 % and 95.4 % of the time (binomial quantiles) and z must spread
    like N(0, 1) (chi-square quantiles of (n - 1) s^2). Family-wise level 1 % (Bonferroni over
    the 18 checks); the seeds are fixed, so the test is deterministic. These bounds catch
    errors ~1.7x too large or too small (std z outside [0.58, 1.47]). Known and measured, but
    finer than 30 seeds resolve: segment 1's errors are 1.45-1.6x too large (std z of K_1, D_1,
    alpha_1: 0.69, 0.64, 0.69 over seeds 1..40; 0.70, 0.61, 0.71 here, D_1 just inside its
    bound 0.58), segment 2's ~1.2x (std z 0.82-0.87); see docs/identification.md."""
    from scipy import stats

    seeds = range(101, 131)
    truth = truth_of(THESIS)
    Z = []
    for s in seeds:
        res = identify(run_on_rig(_core.VirtualRig(THESIS, None, s), multisine(duration=10.0)),
                       known=THESIS)
        Z.append((res.values - truth) / res.std_errors)
    Z = np.array(Z)
    n, m = Z.shape
    a = 0.01 / (3 * m)
    report = []
    for j, name in enumerate(res.names):
        z = Z[:, j]
        for width in (1.0, 2.0):
            p = math.erf(width / math.sqrt(2.0))
            k = int(np.sum(np.abs(z) < width))
            lo, hi = stats.binom.ppf(a / 2, n, p), stats.binom.ppf(1 - a / 2, n, p)
            report.append((name, f"|z| < {width:g}", k, lo, hi, lo <= k <= hi))
        s2 = (n - 1) * np.var(z, ddof=1)
        lo, hi = stats.chi2.ppf(a / 2, n - 1), stats.chi2.ppf(1 - a / 2, n - 1)
        report.append((name, "(n-1) s^2 of z", s2, lo, hi, lo <= s2 <= hi))
    print("\n".join(f"{r[0]:8s} {r[1]:15s} {r[2]:7.2f} in [{r[3]:.2f}, {r[4]:.2f}]" for r in report))
    assert all(r[5] for r in report), [r for r in report if not r[5]]
