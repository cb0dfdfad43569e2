"""Load rejection in the task space (docs/control.md, "Load rejection"): the adaptive Jacobian
controller with its camera load observer on chapter 6's compliant finger under a tip load.

The observer is checked against a second implementation written here in numpy: the same
Kalman filter, its measurement model from ``softgrip.finger.compliance.deflected_tips`` (the
identification's own deflection, not the C++ one), the capture angles interpolated from the
run's record. The claims (offset under the load, lengths not absorbing it) are checked on the
plant's true tip and true lengths.
"""

import numpy as np
import pytest

import softgrip
from softgrip.tip import control as cartesian
from softgrip.experiments import chapter6_load as cn
from softgrip.finger.compliance import deflected_tips
from softgrip.experiments import chapter6

COMPLIANCE = np.array(chapter6.COMPLIANCE)


def R(a):
    return np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])


def kin_regressor(q):
    """Y_k(q) (2, n): column i the chord of segment i for unit length (the PCC formula)."""
    cols, phi = [], 0.0
    for qi in q:
        if abs(qi) < 1e-3:
            ch = np.array([qi / 2 - qi ** 3 / 24, 1 - qi ** 2 / 6])
        else:
            ch = np.array([(1 - np.cos(qi)) / qi, np.sin(qi) / qi])
        cols.append(R(phi) @ ch)
        phi += qi
    return np.column_stack(cols)


class NumpyObserver:
    """tip_load_observer.hpp's filter, written again: z = (L, f), P, jumps on NIS > gate."""

    def __init__(self, L0, finger, s):
        n = len(L0)
        self.n, self.s, self.finger = n, s, finger
        self.z = np.r_[L0, 0.0, 0.0]
        self.P = np.diag(np.r_[(s["length_prior"] * np.asarray(L0)) ** 2, [s["force_prior"] ** 2] * 2])
        self.lo, self.hi = 0.5 * np.asarray(L0), 2.0 * np.asarray(L0)
        self.t_last, self.above, self.jumps = None, 0, 0

    def update(self, q, x, t):
        n, s = self.n, self.s
        dt = 0.0 if self.t_last is None else max(0.0, t - self.t_last)
        self.t_last = t
        self.P[:n, :n] += np.eye(n) * s["length_walk"] ** 2 * dt
        self.P[n:, n:] += np.eye(2) * s["force_walk"] ** 2 * dt
        L, f = self.z[:n], self.z[n:]
        w, beta = deflected_tips(self.finger.replace(lengths=list(L)), q[None], f[None], s["compliance"])
        w, beta = w[0], beta[0]
        Y = kin_regressor(q)
        R0, R01 = R(beta[0]), R(beta[0]) @ R(beta[1])
        e1 = Y[:, 0] * L[0]
        jw = R0 @ e1
        u0, u1 = np.array([w[1], -w[0]]), np.array([w[1] - jw[1], jw[0] - w[0]])
        H = np.column_stack([R0 @ Y[:, 0]] + [R01 @ Y[:, i] for i in range(1, n)]
                            + [s["compliance"][0] * np.outer(u0, u0) + s["compliance"][1] * np.outer(u1, u1)])
        r = s["camera_noise"] ** 2  # timing_noise 0: no velocity term
        nu = x - w
        S = H @ self.P @ H.T + r * np.eye(2)
        self.above = self.above + 1 if nu @ np.linalg.solve(S, nu) > s["jump_gate"] else 0
        if 0 < self.above < s["jump_confirm"]:
            return  # an outlier until the next sample confirms it
        if self.above >= s["jump_confirm"]:
            self.above, self.jumps = 0, self.jumps + 1
            self.P[n:, n:] += np.eye(2) * s["force_jump"] ** 2
            S = H @ self.P @ H.T + r * np.eye(2)
        K = self.P @ H.T @ np.linalg.inv(S)
        self.z = self.z + K @ nu
        A = np.eye(n + 2) - K @ H
        self.P = A @ self.P @ A.T + r * K @ K.T
        self.z[:n] = np.clip(self.z[:n], self.lo, self.hi)
        self.z[n:] = np.clip(self.z[n:], -1.0, 1.0)


# The controller's observer at its documented defaults (tip_load_observer.hpp), but compliance.
SETTINGS = {"compliance": COMPLIANCE, "camera_noise": 2e-4, "length_prior": 0.3, "length_walk": 1e-5,
            "force_prior": 0.02, "force_walk": 1e-4, "force_jump": 0.5, "jump_gate": 12.0, "jump_confirm": 2}


def replay(rec, observer):
    """Feed the record's camera samples to ``observer`` as the controller's tip estimator
    does: each new valid sample at the angles linearly interpolated at its capture time
    among the last 256 periods' measured angles. Returns the state after each period."""
    t, q = rec.t, rec.flat("q")
    c = rec.columns
    out, last = np.empty((len(t), observer.n + 2)), None
    for k in range(len(t)):
        if c["tip_valid"][k] > 0.5 and (last is None or (c["tip_seq"][k], c["tip_t"][k]) != last):
            last = (c["tip_seq"][k], c["tip_t"][k])
            lo = max(0, k - 255)
            qc = np.array([np.interp(c["tip_t"][k], t[lo:k + 1], q[lo:k + 1, i]) for i in range(q.shape[1])])
            observer.update(qc, np.array([c["tip_x"][k], c["tip_y"][k]]), c["tip_t"][k])
        out[k] = observer.z
    return out


@pytest.fixture(scope="module")
def loaded_run():
    f = softgrip.Finger.thesis()
    ref, _, _ = cn.ellipse_path(f)
    est = chapter6.scaled_estimate(f)
    # timing_noise 0: the twin needs no tip velocity (the record does not carry the controller's)
    ctrl = cartesian.CartesianAdaptiveController(est, p_max=cn.P_MAX, compliance=list(COMPLIANCE), timing_noise=0.0)
    run = cartesian.simulate(cn.rig(f, "ideal", 7), ctrl, ref, 16.0, q0=chapter6.start_angles(f, ref))
    return f, est, run


def test_the_observer_is_its_numpy_twin(loaded_run):
    f, est, run = loaded_run
    obs = NumpyObserver(np.asarray(est.lengths), f, SETTINGS)
    twin = replay(run.record, obs)
    L = np.column_stack([run.signals["length_hat_1"], run.signals["length_hat_2"]])
    F = np.column_stack([run.signals["fx_obs"], run.signals["fy_obs"]])
    assert np.max(np.abs(L - twin[:, :2])) < 1e-8
    assert np.max(np.abs(F - twin[:, 2:])) < 1e-6
    assert run.signals["load_jumps"][-1] == obs.jumps >= 1  # the load's arrival was taken as a jump


def test_the_load_is_rejected_and_the_lengths_do_not_absorb_it(loaded_run):
    f, _, run = loaded_run
    t, e = run.t, run.error
    on = (t >= chapter6.FORCE_WINDOW[0] + 1.0) & (t < 16.0)
    assert np.linalg.norm(e[on].mean(axis=0)) < 2e-4         # offset <= 0.2 mm 1 s after the load
    L = np.column_stack([run.signals["length_hat_1"], run.signals["length_hat_2"]])
    after = t >= chapter6.FORCE_WINDOW[0]
    assert np.max(np.abs(L[after] / np.asarray(f.lengths) - 1)) < 0.01   # never 1 % off under it
    keep = t >= chapter6.TRANSIENT
    assert np.sqrt(np.mean(np.sum(e[keep] ** 2, axis=1))) < 1e-3        # issue 24: <= 1 mm under load
    fo = np.column_stack([run.signals["fx_obs"], run.signals["fy_obs"]])
    assert np.linalg.norm(fo[t >= 6.0].mean(axis=0) - cn.FORCE) < 0.02  # the load, seen


def test_without_camera_frames_the_tip_is_the_curvature_only_kinematics_and_the_log_says_so():
    f = softgrip.Finger.thesis()
    ref, _, _ = cn.ellipse_path(f)
    cam = dict(chapter6.CAMERA, dropout_start=0.0, dropout_end=1e9)
    ctrl = cartesian.CartesianAdaptiveController(chapter6.scaled_estimate(f), p_max=cn.P_MAX,
                                                 compliance=list(COMPLIANCE))
    run = cartesian.simulate(cn.rig(f, "ideal", 8, np.zeros(2), camera=cam), ctrl, ref, 2.0,
                             q0=chapter6.start_angles(f, ref))
    s = run.signals
    assert np.all(s["tip_from_camera"] == 0) and np.all(run.camera["tip_valid"] == 0)
    est = np.column_stack([s["x_hat"], s["y_hat"]])
    kin = np.column_stack([s["xk_hat"], s["yk_hat"]])
    assert np.array_equal(est, kin)
    L = np.column_stack([s["length_hat_1"], s["length_hat_2"]])
    assert np.all(L == np.asarray(chapter6.scaled_estimate(f).lengths))  # nothing to learn from


def test_lost_frames_the_camera_carried_between_frames_beats_the_last_frame():
    """60 Hz, 25 ms late, 30 % of the frames lost, no load: the controller's tip (the last valid
    frame carried to now by the kinematics) is far nearer the true tip than that frame held."""
    f = softgrip.Finger.thesis()
    ref, _, _ = cn.ellipse_path(f)
    cam = dict(chapter6.CAMERA, drop_probability=0.3)
    ctrl = cartesian.CartesianAdaptiveController(chapter6.scaled_estimate(f), p_max=cn.P_MAX,
                                                 compliance=list(COMPLIANCE))
    run = cartesian.simulate(cn.rig(f, "ideal", 9, np.zeros(2), camera=cam), ctrl, ref, 12.0,
                             q0=chapter6.start_angles(f, ref))
    late = run.t >= 2.0
    valid = run.camera["tip_valid"] > 0.5
    assert 0.6 < valid[late].mean() < 0.8
    est = np.column_stack([run.signals["x_hat"], run.signals["y_hat"]])
    held = np.column_stack([run.camera["tip_x"], run.camera["tip_y"]])
    for k in range(1, len(held)):  # the last valid frame, as the controller had it
        if not valid[k]:
            held[k] = held[k - 1]
    rms = lambda d: float(np.sqrt(np.mean(np.sum(d[late] ** 2, axis=1))))  # noqa: E731
    assert rms(est - run.tip) < 0.2 * rms(held - run.tip)
    assert rms(est - run.tip) < 5e-5
