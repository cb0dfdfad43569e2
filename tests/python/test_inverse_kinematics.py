"""Inverse kinematics and static equilibria against an independent model.

FK of the IK result is checked with the complex-number kinematics of planar_finger.py, the
static angles against scipy's fsolve on the numpy model's gravity torque, and the nearest
reachable point against a brute-force grid search over the angles with planar_finger's own
statics. Bugs these catch: a wrong sign of G in the holding pressure (the static set moves),
IK accepting a kinematic solution whose pressures exceed p_max, a nearest point that is only a
local minimum, a tolerance that reports a miss as reached.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import fsolve

import numpy_model
import planar_finger as pf
import softgrip
from softgrip.tip.inverse_kinematics import Reach, inverse_kinematics, static_angles

THESIS = softgrip.Finger.thesis()
P_MAX = 2.0
REACH = Reach(THESIS, p_max=P_MAX)
KINEMATIC = Reach(THESIS)
L = np.asarray(THESIS.lengths)


def _params(f):
    return (np.asarray(f.lengths), np.asarray(f.masses), np.asarray(f.stiffness),
            np.asarray(f.alpha), np.asarray(f.gravity))


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, P_MAX), st.floats(0.0, P_MAX))
def test_ik_of_a_statically_reachable_tip_returns_its_angles(p1, p2):
    q = static_angles(THESIS, [p1, p2])
    assume(np.all(q >= 1e-3))  # gravity bends segment 1 back when p1 is small: q < 0 is outside
    target = pf.tip(L, q)
    res = REACH.solve([target.real, target.imag])
    assert res.status == "reachable"
    assert abs(pf.tip(L, res.q) - target) <= 1e-9
    ph = pf.holding_pressures(_params(THESIS), res.q)
    assert np.all(ph >= -1e-6) and np.all(ph <= P_MAX + 1e-6)
    # the 2-segment map q -> tip is one-to-one here (det J < 0 but at q = 0), so the angles
    # come back, to the tip tolerance divided by the smallest singular value of J
    sigma = np.linalg.svd(THESIS.jacobian(q), compute_uv=False)[-1]
    np.testing.assert_allclose(res.q, q, atol=1e-6 + 1e-9 / sigma)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.01, 3.0), st.floats(0.01, 3.0))
def test_kinematic_ik_hits_any_tip_of_nonnegative_angles(q1, q2):
    target = pf.tip(L, np.array([q1, q2]))
    res = KINEMATIC.solve([target.real, target.imag], q_guess=[q1 + 0.1, q2 - 0.005])
    assert res.status == "reachable"
    assert np.all(res.q >= 0)
    assert abs(pf.tip(L, res.q) - target) <= 1e-9


def test_static_angles_match_fsolve_of_the_numpy_model():
    L_, mu, K, a, g = _params(THESIS)
    for p in ([0.5, 0.3], [1.8, 0.2], [1.0, 2.0], [2.0, 2.0]):
        def residual(q):
            G = numpy_model.dynamics(L_, mu, g, q, np.zeros(2))[2]
            return K * q + G - a * np.asarray(p)

        ref = fsolve(residual, a * np.asarray(p) / K, xtol=1e-14)
        np.testing.assert_allclose(static_angles(THESIS, p), ref, atol=1e-9)


def test_a_tip_beyond_the_length_is_nearest_to_the_straight_finger():
    # kinematic reach is the annulus-like set within sum(L) of the base; (0, 0.2) is nearest
    # to the straight finger's tip, at 0.2 - sum(L) exactly
    res = inverse_kinematics(THESIS, [0.0, 0.2])
    assert res.status == "unreachable"
    assert res.distance == pytest.approx(0.2 - L.sum(), abs=1e-9)
    np.testing.assert_allclose(res.q, 0.0, atol=1e-6)


def _brute_force_distance(target, params, p_max, q_upper, coarse=201, fine=81, best=8):
    """Min distance from target to tips of q in [0, q_upper]^2 whose holding pressures lie in
    [0, p_max]: a coarse grid, then fine grids around the best coarse points."""
    def search(a1, a2):
        Q = np.stack(np.meshgrid(a1, a2, indexing="ij"), axis=-1).reshape(-1, 2)
        p = pf.holding_pressures(params, Q)
        ok = np.all((p >= 0) & (p <= p_max), axis=1)
        d = np.abs(pf.tip(params[0], Q[ok]) - target)
        return d, Q[ok]

    a = [np.linspace(0, u, coarse) for u in q_upper]
    h = q_upper / (coarse - 1)
    d, Q = search(*a)
    out = d.min()
    for k in np.argsort(d)[:best]:
        q = Q[k]
        d2, _ = search(*[np.clip(np.linspace(q[i] - 2 * h[i], q[i] + 2 * h[i], fine), 0, q_upper[i])
                         for i in range(2)])
        out = min(out, d2.min())
    return out


@pytest.mark.parametrize("target", [(0.095, 0.113), (0.15, 0.0), (-0.03, 0.12), (0.0, 0.16)])
def test_unreachable_tip_reports_the_brute_force_distance(target):
    res = REACH.solve(target)
    assert res.status == "unreachable"
    d_grid = _brute_force_distance(complex(*target), _params(THESIS), P_MAX, REACH.q_upper)
    # the grid search overestimates the distance by at most its fine spacing times |J| (~4e-7 m)
    assert d_grid - 1e-6 <= res.distance <= d_grid + 1e-9
    assert abs(pf.tip(L, res.q) - complex(*target)) == pytest.approx(res.distance, abs=1e-12)
    ph = pf.holding_pressures(_params(THESIS), res.q)
    assert np.all(ph >= -1e-6) and np.all(ph <= P_MAX + 1e-6)


def test_pressure_limit_makes_a_kinematically_reachable_tip_unreachable():
    q = np.array([1.5, 2.5])  # needs ~2.4 bar and ~2.9 bar
    target = pf.tip(L, q)
    assert inverse_kinematics(THESIS, [target.real, target.imag]).status == "reachable"
    res = REACH.solve([target.real, target.imag])
    assert res.status == "unreachable" and res.distance > 1e-3
    assert np.all(res.pressures <= P_MAX + 1e-6)


def test_bad_target_is_refused():
    with pytest.raises(ValueError, match="tip"):
        REACH.solve([np.nan, 0.1])
    with pytest.raises(ValueError, match="p_max"):
        Reach(THESIS, p_max=-1.0)
