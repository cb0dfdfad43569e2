"""Closed-loop simulation: exact-model theory, the default virtual rig, faults, logs."""

import numpy as np
import pytest

import softgrip
from softgrip import _core
from softgrip.finger import control, references
from softgrip.experiments import chapter5


@pytest.fixture(scope="module")
def finger():
    return softgrip.Finger.thesis()


def scaled(f, k):
    return f.replace(masses=list(k * f.masses), stiffness=list(k * f.stiffness),
                     damping=list(k * f.damping))


def lyapunov_4_11(res, truth, estimate, gains):
    """V of eq. (4-11) from the run's logged state and estimates, written out independently of
    the controller: 1/2 s^T M s + 1/2 Dtheta^T Ld^-1 Dtheta + 1/2 D_q^T (Kp + Lambda Kv) D_q
    + 1/2 DF^T P DF, s = D_dq + Lambda D_q, P = 1/force_gain, M(q) from the model's inverse
    dynamics (M e_j = tau(q, 0, e_j) - tau(q, 0, 0)). Sample k pairs the state at t_k with the
    estimates the controller held then (after step k-1; the initial ones at k = 0)."""
    Kv, Kp, Lam, Ld, P = (gains[k] for k in ("Kv", "Kp", "Lambda", "Ld", "force_gain"))
    P = 1.0 / P
    theta = np.r_[truth.masses, truth.stiffness, truth.damping]
    names = [f"{kind}_hat_{i}" for kind in ("mass", "stiffness", "damping") for i in (1, 2)]
    est = np.column_stack([res.signals[n] for n in names])
    est = np.vstack([np.r_[estimate.masses, estimate.stiffness, estimate.damping], est[:-1]])
    f_hat = np.column_stack([res.signals["fx_hat"], res.signals["fy_hat"]])
    f_hat = np.vstack([np.zeros(2), f_hat[:-1]])
    V = np.empty(res.t.size)
    for k in range(res.t.size):
        q = res.q[k]
        eq = q - res.qd[k]
        s = res.dq[k] - res.dqd[k] + Lam * eq
        tau0 = truth.inverse_dynamics(q, np.zeros(2), np.zeros(2))
        M = np.column_stack([truth.inverse_dynamics(q, np.zeros(2), e) - tau0 for e in np.eye(2)])
        V[k] = (0.5 * s @ M @ s + 0.5 / Ld * np.sum((theta - est[k]) ** 2)
                + 0.5 * (Kp + Lam * Kv) * eq @ eq + 0.5 * P * np.sum((res.f_tip[k] - f_hat[k]) ** 2))
    return V


def test_exact_model_lyapunov_function_is_non_increasing_and_error_vanishes(finger):
    rig = control.IdealRig(finger, p_max=50.0)  # unclipped, as the proof assumes
    # the thesis law (Table 4.1, no dead zone or leakage), for which (4-11) is non-increasing
    c = control.AdaptiveSlidingController(finger, p_max=50.0, preset="thesis")
    res = control.simulate_closed_loop(rig, c, references.thesis_adaptive_free(), 8.0,
                                       q0=[0.4, 0.4], log_lyapunov=True)
    V = lyapunov_4_11(res, finger, finger, control.ADAPTIVE_GAINS)
    assert np.max(np.diff(V)) <= 1e-6 * V[0]
    np.testing.assert_allclose(res.lyapunov, V, rtol=1e-9)  # the binding's lyapunov() agrees
    early = np.abs(res.error[res.t < 0.5]).max(axis=0)
    late = np.abs(res.error[res.t > 7.0]).max(axis=0)
    assert np.all(late < 0.01 * early)


def test_closed_loop_log_becomes_a_rig_log_that_round_trips(finger, tmp_path):
    res = control.simulate_closed_loop(_core.VirtualRig(finger), control.PidController(finger),
                                       references.thesis_pid(), 0.5)
    log = res.to_riglog()
    path = log.write_csv(tmp_path / "run.csv")
    back = softgrip.rig.log.RigLog.read_csv(path)
    np.testing.assert_allclose(back.q, res.q_meas)
    np.testing.assert_allclose(back.p_cmd, res.p_cmd)
    np.testing.assert_allclose(back.qd, res.qd)
    assert "ctrl_integral_1" in back.columns and "x_tip" in back.columns  # as softgrip-rig names it


@pytest.mark.parametrize("seed", [11, 12])
def test_adaptive_beats_pid_in_every_comparison_on_other_noise(finger, seed):
    """Chapter 5's ranking (docs/control.md: lower summed RMSE in all four same-reference
    comparisons, seed 5 in tests/python/test_chapter5.py) is not one noise realisation's:
    same rig (noise, lag, obstacle), estimates 30 % off, other seeds. The smallest margin, on
    the slow adaptive reference, is ~15 %."""
    for mode in ("free", "constrained"):
        for protocol in ("adaptive", "pid"):
            e = {kind: chapter5.run_one(kind, mode, protocol, duration=20.0, truth=finger,
                                        seed=seed).result for kind in ("adaptive_sliding", "pid")}
            summed = {k: np.sqrt(np.mean((r.q - r.qd)[r.t >= 5.0] ** 2, axis=0)).sum()
                      for k, r in e.items()}
            assert summed["adaptive_sliding"] < summed["pid"], (mode, protocol, summed)


@pytest.mark.parametrize("kind", ["adaptive_sliding", "pid"])
@pytest.mark.parametrize("unreachable", [3.0, -0.6])
def test_no_loss_of_stability_when_the_reference_needs_more_than_p_max_or_less_than_zero(
        finger, kind, unreachable):
    est = scaled(finger, 0.7)
    c = control.AdaptiveSlidingController(est) if kind != "pid" else control.PidController(est)
    # 5 s of an unreachable angle, then a smooth move back to a reachable one
    ref = references.smooth_step(unreachable, 0.6, t0=5.0, duration=1.0)
    res = control.simulate_closed_loop(_core.VirtualRig(finger, {"seed": 3}), c, ref, 14.0,
                                       q0=[0.3, 0.3])
    assert np.all(np.isfinite(res.p_cmd)) and np.all(np.isfinite(res.q))
    assert res.p_cmd.min() >= 0.0 and res.p_cmd.max() <= 2.0
    saturated = (res.p_cmd[res.t < 5.0] == (2.0 if unreachable > 1 else 0.0)).mean()
    assert saturated > 0.5  # the reference really asked for the impossible
    mid = np.abs(res.error[(res.t >= 8) & (res.t < 10)]).max(axis=0)
    late = np.abs(res.error[res.t >= 12]).max(axis=0)
    assert np.all(late < 0.1), late
    assert np.all(late <= mid + 0.01), (mid, late)


@pytest.mark.parametrize("kind", ["adaptive_sliding", "pid"])
def test_a_broken_flex_sensor_gives_zero_pressure_and_a_fault_never_nan(finger, kind):
    c = control.AdaptiveSlidingController(finger) if kind != "pid" else control.PidController(finger)
    rig = _core.VirtualRig(finger)
    rig.override_flex(1, float("nan"))
    res = control.simulate_closed_loop(rig, c, references.thesis_adaptive_free(), 0.2)
    assert np.all(np.isfinite(res.p_cmd))
    faulted = res.fault != 0
    assert faulted.mean() > 0.9
    assert np.all(res.p_cmd[faulted] == 0.0)
    assert all(np.all(np.isfinite(v)) for v in res.signals.values())


def test_mismatched_controller_and_rig_are_refused(finger):
    three = softgrip.Finger(lengths=[0.05] * 3, masses=[0.02] * 3, stiffness=[0.07] * 3,
                            damping=[0.003] * 3, alpha=[0.07] * 3)
    with pytest.raises(ValueError, match="controller"):
        control.simulate_closed_loop(_core.VirtualRig(finger), control.PidController(three,
                                     kd=0.001), references.thesis_pid(), 0.1)


def _free_motion_rmse(finger, rig_config, duration=6.0, **gains):
    """Free thesis reference from rest on the virtual rig, exact estimate (rig.toml's setup):
    RMSE of the true angle for t >= 2 s, per segment [rad]."""
    ctrl = control.AdaptiveSlidingController(finger, **gains)
    rig = _core.VirtualRig(finger, {"seed": 1, **rig_config})
    res = control.simulate_closed_loop(rig, ctrl, references.thesis_adaptive_free(), duration)
    return res.rmse(2.0)


def test_default_force_gain_keeps_a_margin_against_the_pneumatic_lag(finger):
    # F_hat' = P^-1 J s acts on the bending error like a proportional gain J^T P^-1 J (plus
    # an integral one), which the pneumatic lag (30/50 ms) limits: on this rig the loop
    # limit-cycles (~6 Hz, RMSE ~0.35 rad) from P^-1 ~ 10 N/m at the nominal lag and ~7 N/m
    # at 1.5x the lag (docs/control.md). The default must keep a factor 2 in gain and 1.5 in
    # lag; the 50 N/m the rig apps were first measured with failed both.
    lf = control.ADAPTIVE_GAINS["force_gain"]
    nominal = _free_motion_rmse(finger, {}, force_gain=lf)
    doubled = _free_motion_rmse(finger, {}, force_gain=2 * lf)
    slower = _free_motion_rmse(finger, {"time_constant": [0.045, 0.075]}, force_gain=lf)
    print("free-motion RMSE", nominal, "2x force gain", doubled, "1.5x lag", slower)
    for rmse in (nominal, doubled, slower):
        assert (rmse < 0.03).all(), rmse
