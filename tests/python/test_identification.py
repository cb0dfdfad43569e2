"""Identification: the "must show" of issue 3 on logs of the virtual rig with several seeds
and parameter sets other than Table 3.2, plus the laws its parts rest on."""

import json

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.identification import (denoise_pressure, equation_error, identify,
                                     load_parameters, save_parameters, spectral_covariance)
from softgrip.protocols import multisine, ramp, run_on_rig
from softgrip.riglog import RigLog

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


@pytest.mark.parametrize("finger,seed", [(THESIS, 1), (THESIS, 2), (OTHER, 3), (HEAVY, 4)],
                         ids=["thesis-1", "thesis-2", "other-3", "heavy-4"])
def test_ramp_gives_K_alpha_within_5pc_ratio_within_1pc_and_flags_D(finger, seed):
    log = run_on_rig(_core.VirtualRig(finger, None, seed), ramp())
    res = identify(log, known=finger)
    e = rel_error(res, finger)
    assert np.all(np.abs(e[[0, 1, 4, 5]]) < 0.05), e
    ratio = (res.values[4:] / res.values[:2]) / (finger.alpha / finger.stiffness)
    assert np.all(np.abs(ratio - 1) < 0.01), ratio
    assert {"D_1", "D_2"} <= set(res.poorly_excited)
    assert any("D_1 is poorly excited" in w for w in res.warnings)
    assert {"K_1", "K_2", "alpha_1", "alpha_2"}.isdisjoint(res.poorly_excited)
    assert np.all(np.abs(z_scores(res, finger)) < 3), z_scores(res, finger)


@pytest.mark.parametrize("finger,seed", [(THESIS, 1), (THESIS, 2), (OTHER, 3), (HEAVY, 4)],
                         ids=["thesis-1", "thesis-2", "other-3", "heavy-4"])
def test_multisine_gives_K_alpha_within_2pc_and_D_within_10pc(finger, seed):
    log = run_on_rig(_core.VirtualRig(finger, None, seed), multisine())
    res = identify(log, known=finger)
    e = rel_error(res, finger)
    assert np.all(np.abs(e[[0, 1, 4, 5]]) < 0.02), e
    assert np.all(np.abs(e[[2, 3]]) < 0.10), e
    assert res.poorly_excited == []
    assert np.all(np.abs(z_scores(res, finger)) < 3), z_scores(res, finger)


def test_plain_least_squares_errors_would_be_far_too_small():
    """The residuals are strongly correlated (smoothing, the sensor filter, slow model error):
    the white-noise formula sigma^2 (A^T A)^-1 underestimates the errors several times."""
    from softgrip.identification import _smooth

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
    """On noise-free states with exact accelerations (forward dynamics), eq. (3-21) is solved
    exactly: an independent check of how the stacked regressor is assembled."""
    rng = np.random.default_rng(1)
    k = 400
    q = rng.uniform(-0.5, 2.0, (k, 2))
    dq = rng.normal(0, 2.0, (k, 2))
    p = rng.uniform(0, 2, (k, 2))
    ddq = np.array([OTHER.forward_dynamics(q[i], dq[i], p[i]) for i in range(k)])
    Y = _core.stacked_regressor(OTHER, q, dq, ddq)
    known = (Y[:, :2] @ OTHER.masses).reshape(k, 2)
    for i in range(2):
        A = np.column_stack([q[:, i], dq[:, i], -p[:, i]])
        x = np.linalg.lstsq(A, -known[:, i], rcond=None)[0]
        np.testing.assert_allclose(x, [OTHER.stiffness[i], OTHER.damping[i], OTHER.alpha[i]],
                                   rtol=1e-9)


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

    import softgrip.identification as ident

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
