"""The Python Finger against an independent sympy derivation, scipy and physical laws."""

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st

import softgrip
from symbolic_model import SymbolicFinger

THESIS = softgrip.finger.model.THESIS_PARAMETERS
OTHER = dict(lengths=[0.05, 0.09], masses=[0.03, 0.012], stiffness=[0.11, 0.05],
             damping=[0.004, 0.002], alpha=[0.05, 0.09], gravity=[1.5, 9.0])

angle = st.floats(-2.5, 2.5).filter(lambda x: abs(x) > 0.05)


@pytest.fixture(scope="module", params=[THESIS, OTHER], ids=["thesis", "other"])
def pair(request):
    return softgrip.Finger(**request.param), SymbolicFinger(**request.param)


def test_mass_coriolis_gravity_match_symbolic_euler_lagrange(pair):
    finger, sym = pair
    rng = np.random.default_rng(0)
    for _ in range(40):
        q = rng.uniform(0.1, 2.5, 2) * rng.choice([-1, 1], 2)
        dq = rng.uniform(-3, 3, 2)
        np.testing.assert_allclose(finger.mass_matrix(q), sym.mass_matrix(q), rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(finger.coriolis(q, dq), sym.coriolis(q, dq), rtol=1e-8, atol=1e-13)
        np.testing.assert_allclose(finger.gravity_torque(q), sym.gravity_torque(q), rtol=1e-9, atol=1e-13)
        np.testing.assert_allclose(finger.tip(q), sym.tip(q), rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(finger.jacobian(q), sym.jacobian(q), rtol=1e-9, atol=1e-14)


@settings(max_examples=60, deadline=None)
@given(q1=angle, q2=angle, dq1=st.floats(-4, 4), dq2=st.floats(-4, 4),
       p1=st.floats(0, 2), p2=st.floats(0, 2))
def test_forward_dynamics_matches_symbolic_model(q1, q2, dq1, dq2, p1, p2):
    finger, sym = softgrip.Finger.thesis(), SymbolicFinger(**THESIS)
    q, dq, p = np.array([q1, q2]), np.array([dq1, dq2]), np.array([p1, p2])
    expected = sym.forward_dynamics(q, dq, p, (0.05, -0.1))
    got = finger.forward_dynamics(q, dq, p, f_ext=[0.05, -0.1])
    np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


@settings(max_examples=50, deadline=None)
@given(q=st.lists(st.floats(-3, 3), min_size=3, max_size=3),
       L=st.lists(st.floats(0.01, 0.2), min_size=3, max_size=3))
def test_tip_is_kinematic_regressor_times_lengths(q, L):
    f = softgrip.Finger(lengths=L, masses=[0.02] * 3, stiffness=[0.1] * 3, damping=[0.0] * 3, alpha=[0.1] * 3)
    np.testing.assert_allclose(f.kinematic_regressor(q) @ np.array(L), f.tip(q), atol=1e-15)


@settings(max_examples=50, deadline=None)
@given(q=st.lists(st.floats(-3, 3), min_size=2, max_size=2),
       dq=st.lists(st.floats(-5, 5), min_size=2, max_size=2),
       dqr=st.lists(st.floats(-5, 5), min_size=2, max_size=2),
       ddqr=st.lists(st.floats(-50, 50), min_size=2, max_size=2))
def test_regressor_identity(q, dq, dqr, ddqr):
    f = softgrip.Finger(**OTHER)
    Y = f.regressor(q, dq, dqr, ddqr)
    assert Y.shape == (2, 6)
    direct = (f.mass_matrix(q) @ ddqr + f.coriolis(q, dq) @ dqr + f.damping * dqr
              + f.gravity_torque(q) + f.stiffness * np.array(q))
    np.testing.assert_allclose(Y @ f.theta_d, direct, rtol=1e-10, atol=1e-14)


def test_simulation_matches_scipy_integration_of_symbolic_model():
    finger, sym = softgrip.Finger.thesis(), SymbolicFinger(**THESIS)
    q0, dq0 = np.array([0.4, 0.6]), np.zeros(2)
    pressure = lambda t: np.array([0.8 + 0.4 * np.sin(3 * t), 0.8 + 0.4 * np.sin(3 * t + 1.57)])
    dt, T = 1e-3, 0.2
    tr = softgrip.simulate(finger, q0, dq0, pressure, dt=dt, duration=T, method="rk4")
    fast = softgrip.simulate(finger, q0, dq0, pressure, dt=dt, duration=T)  # ros2, 1 ms steps

    def rhs(t, x):  # pressures held over each step, as simulate() does
        p = pressure(np.floor(t / dt + 1e-9) * dt)
        return np.concatenate([x[2:], sym.forward_dynamics(x[:2], x[2:], p)])

    ref = scipy.integrate.solve_ivp(rhs, (0, T), np.concatenate([q0, dq0]), method="Radau",
                                    t_eval=tr.t[::50], rtol=1e-8, atol=1e-10, max_step=dt)
    np.testing.assert_allclose(tr.q[::50], ref.y[:2].T, atol=2e-5)
    np.testing.assert_allclose(fast.q[::50], ref.y[:2].T, atol=1e-3)


def test_statics_settles_where_stiffness_and_gravity_balance_pressure():
    finger = softgrip.Finger(**OTHER)
    sym = SymbolicFinger(**OTHER)
    p = np.array([1.2, 0.7])
    tr = softgrip.simulate(finger, [0.3, 0.3], [0, 0], p, dt=1e-3, duration=20.0)
    q_eq = scipy.optimize.fsolve(lambda q: sym.K * q + sym.gravity_torque(q) - sym.alpha * p, tr.q[0])
    np.testing.assert_allclose(tr.q[-1], q_eq, atol=1e-6)


@pytest.mark.parametrize("n", [1, 4])
def test_other_segment_counts_work(n):
    f = softgrip.Finger(lengths=[0.05] * n, masses=[0.02] * n, stiffness=[0.08] * n,
                        damping=[0.003] * n, alpha=[0.07] * n)
    q = np.linspace(0.2, 0.9, n)
    assert f.tip(q).shape == (2,)
    assert f.jacobian(q).shape == (2, n)
    M = f.mass_matrix(q)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    tr = softgrip.simulate(f, q, np.zeros(n), np.full(n, 1.0), dt=1e-3, duration=0.5)
    assert tr.q.shape == (501, n) and np.all(np.isfinite(tr.q))
    # the default 1 ms ros2 steps agree with 8x finer ones once the fast transient has died
    fine = softgrip.simulate(f, q, np.zeros(n), np.full(n, 1.0), dt=1e-3, duration=0.5, substeps=8)
    np.testing.assert_allclose(tr.q[100:], fine.q[100:], atol=1e-3)
    np.testing.assert_allclose(f.tip(np.zeros(n)), [0.0, 0.05 * n], atol=1e-15)


def test_energy_parts_are_consistent_with_matrices():
    f = softgrip.Finger.thesis()
    q, dq = np.array([0.7, -0.4]), np.array([1.0, 2.0])
    e = f.energy(q, dq)
    assert e.kinetic == pytest.approx(0.5 * dq @ f.mass_matrix(q) @ dq, rel=1e-12)
    assert e.elastic == pytest.approx(0.5 * np.sum(f.stiffness * q**2), rel=1e-12)
    com = f.centres_of_mass(q)
    assert e.gravity == pytest.approx(-np.sum(f.masses * (com @ f.gravity)), rel=1e-12)
    assert e.total == pytest.approx(e.kinetic + e.gravity + e.elastic)


def test_centre_line_is_smooth_and_ends_at_tip():
    f = softgrip.Finger.thesis()
    q = np.array([1.0, -0.6])
    pts = f.centre_line(q, points_per_segment=41)
    np.testing.assert_allclose(pts[0], [0, 0], atol=0)
    np.testing.assert_allclose(pts[-1], f.tip(q), atol=1e-15)
    # arc length of the polyline approaches the finger's length
    assert np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)) == pytest.approx(0.144, rel=1e-4)


@pytest.mark.parametrize("call, message", [
    (lambda f: f.tip([0.1, 0.2, 0.3]), r"q: expected shape \(2,\), got \(3,\)"),
    (lambda f: f.tip([[0.1, 0.2]]), r"q: expected shape \(2,\)"),
    (lambda f: f.mass_matrix([np.nan, 0.0]), r"q: entry 0 is nan"),
    (lambda f: f.forward_dynamics([0, 0], [0, 0], [1, 1], f_ext=[1, 2, 3]), r"f_ext: expected shape \(2,\)"),
    (lambda f: f.tip("abc"), r"q: expected an array of numbers"),
    (lambda f: softgrip.simulate(f, [0, 0], [0, 0], np.ones((5, 2)), dt=1e-3, duration=1.0), r"pressure: expected shape \(1000, 2\)"),
    (lambda f: softgrip.simulate(f, [0, 0], [0, 0], [1, np.inf], dt=1e-3, duration=0.01), r"pressure: non-finite value at step 0, column 1"),
    (lambda f: softgrip.simulate(f, [0, 0], [0, 0], [1, 1], dt=-1, duration=1.0), r"dt: expected a positive step"),
])
def test_bad_input_raises_value_error_naming_it(call, message):
    with pytest.raises(ValueError, match=message):
        call(softgrip.Finger.thesis())


@pytest.mark.parametrize("key, value, message", [
    ("masses", [0.02, -0.01], r"mass\[1\] = -0.01 must be finite and > 0"),
    ("lengths", [0.0, 0.07], r"length\[0\] = 0 must be finite and > 0"),
    ("damping", [0.001, np.nan], r"damping: entry 1 is nan"),
    ("alpha", [0.07], r"alpha: expected shape \(2,\)"),
])
def test_unphysical_parameters_are_refused_with_their_name(key, value, message):
    with pytest.raises(ValueError, match=message):
        softgrip.Finger.thesis().replace(**{key: value})


def test_from_dict_refuses_unknown_keys():
    with pytest.raises(ValueError, match="unknown key"):
        softgrip.Finger.from_dict({**THESIS, "stifness": [1, 1]})


def test_pressure_inputs_constant_array_and_callable_agree():
    f = softgrip.Finger.thesis()
    a = softgrip.simulate(f, [0, 0], [0, 0], 1.0, dt=1e-3, duration=0.2)
    b = softgrip.simulate(f, [0, 0], [0, 0], np.ones((200, 2)), dt=1e-3, duration=0.2)
    c = softgrip.simulate(f, [0, 0], [0, 0], lambda t: [1.0, 1.0], dt=1e-3, duration=0.2)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.q, c.q)


def test_cpp_core_and_plain_numpy_implementation_agree():
    import numpy_model

    f = softgrip.Finger(**OTHER)
    params = (f.lengths, f.masses, f.stiffness, f.damping, f.alpha, f.gravity)
    rng = np.random.default_rng(5)
    for _ in range(20):
        q, dq = rng.uniform(0.05, 2.0, 2) * rng.choice([-1, 1], 2), rng.uniform(-3, 3, 2)
        M, C, G, J, dJ = numpy_model.dynamics(f.lengths, f.masses, f.gravity, q, dq)
        np.testing.assert_allclose(f.mass_matrix(q), M, rtol=1e-9)
        np.testing.assert_allclose(f.coriolis(q, dq), C, rtol=1e-8, atol=1e-14)
        np.testing.assert_allclose(f.gravity_torque(q), G, rtol=1e-9)
        np.testing.assert_allclose(f.jacobian_dot(q, dq), dJ, rtol=1e-8, atol=1e-14)
        p = np.array([0.7, 1.1])
        np.testing.assert_allclose(f.forward_dynamics(q, dq, p), numpy_model.forward_dynamics(params, q, dq, p), rtol=1e-7)


def test_segment_frames_chain_segment_chords():
    f = softgrip.Finger.thesis()
    q = np.array([0.8, -1.3])
    frames = f.segment_frames(q)
    np.testing.assert_allclose(frames[:, 2], [0.0, 0.8, 0.8 - 1.3])
    np.testing.assert_allclose(frames[-1, :2], f.tip(q), atol=1e-16)
    # frame 2 is frame 1 moved by the chord of segment 1: L1 ((1 - cos q1)/q1, sin q1/q1)
    np.testing.assert_allclose(frames[1, :2], 0.067 * np.array([(1 - np.cos(0.8)) / 0.8, np.sin(0.8) / 0.8]), rtol=1e-14)


def test_thesis_finger_is_table_3_2():
    # The thesis's Table 3.2, written here from the thesis (segment 1 upper / segment 2
    # lower): the one C++ definition that Finger.thesis() and THESIS_PARAMETERS read.
    table = {"lengths": [0.067, 0.077], "masses": [0.020, 0.0251], "stiffness": [0.068, 0.07],
             "damping": [0.0029, 0.0029], "alpha": [0.076, 0.062], "gravity": [0.0, 9.81]}
    f = softgrip.Finger.thesis()
    for key, value in table.items():
        np.testing.assert_array_equal(THESIS[key], value, err_msg=key)
        np.testing.assert_array_equal(np.asarray(getattr(f, key)), value, err_msg=key)


def test_python_gain_constants_are_the_cpp_defaults():
    from softgrip.finger import control
    # Table 4.2 and Table 4.1 (+ the force gain), as the docs print them
    assert control.PID_GAINS == {"kp": 0.03, "ki": 1.2, "kd": (0.004, 0.0005)}
    assert control.ADAPTIVE_GAINS == {"Kv": 0.002, "Kp": 0.015, "Ld": 0.001, "Lambda": 10.0, "force_gain": 3.0}
