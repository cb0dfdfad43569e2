"""Reference generators: values and analytic derivatives against independent computations."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.interpolate import CubicSpline

from softgrip.finger import references


@given(offset=st.floats(-1, 1), amplitude=st.floats(0, 1), omega=st.floats(0.1, 10),
       phase=st.floats(-3, 3), t=st.floats(0, 20))
@settings(max_examples=50, deadline=None)
def test_sinusoid_matches_its_formula_and_derivatives(offset, amplitude, omega, phase, t):
    r = references.sinusoid(offset, amplitude, omega, phase, n=2)
    q, dq, ddq = r.at(t)
    a = omega * t + phase
    np.testing.assert_allclose(q, offset + amplitude * np.sin(a), atol=1e-12)
    np.testing.assert_allclose(dq, amplitude * omega * np.cos(a), atol=1e-12)
    np.testing.assert_allclose(ddq, -amplitude * omega ** 2 * np.sin(a), atol=1e-10)


def test_thesis_pid_reference_has_the_printed_phase():
    q, _, _ = references.thesis_pid().at(0.5)
    np.testing.assert_allclose(q, [0.8 + 0.4 * np.sin(1.5), 0.8 + 0.4 * np.sin(1.5 + 1.57)])


def test_smooth_step_derivatives_match_numerical_differentiation():
    r = references.smooth_step([0.1, 0.3], [0.9, -0.2], t0=1.0, duration=0.8)
    t = np.linspace(0.0, 3.0, 30001)
    q, dq, ddq = r.sample(t)
    # the third derivative jumps at the ends of the step: skip the samples next to them there
    smooth = (np.abs(t - 1.0) > 2e-4) & (np.abs(t - 1.8) > 2e-4)
    np.testing.assert_allclose(dq, np.gradient(q, t, axis=0), atol=2e-6)
    np.testing.assert_allclose(ddq[smooth], np.gradient(dq, t, axis=0)[smooth], atol=5e-5)
    np.testing.assert_allclose(q[0], [0.1, 0.3])
    np.testing.assert_allclose(q[-1], [0.9, -0.2])


def test_spline_equals_scipy_natural_cubic_spline():
    rng = np.random.default_rng(0)
    ts = np.cumsum(rng.uniform(0.1, 0.6, 12))
    qs = rng.normal(size=(12, 2))
    r = references.spline(ts, qs)
    t = np.linspace(ts[0] + 1e-9, ts[-1] - 1e-9, 777)
    q, dq, ddq = r.sample(t)
    ref = CubicSpline(ts, qs, bc_type="natural")
    np.testing.assert_allclose(q, ref(t), atol=1e-12)
    np.testing.assert_allclose(dq, ref(t, 1), atol=1e-10)
    np.testing.assert_allclose(ddq, ref(t, 2), atol=1e-9)


def test_spline_from_file_reads_qd_columns(tmp_path):
    path = tmp_path / "ref.csv"
    t = np.linspace(0, 2, 9)
    with path.open("w") as fh:
        fh.write("t,qd_1,qd_2,comment\n")
        for ti in t:
            fh.write(f"{ti},{0.5 + 0.1 * ti},{0.2 * ti},x\n")
    r = references.spline_from_file(path)
    q, dq, _ = r.at(1.1)
    np.testing.assert_allclose(q, [0.61, 0.22], atol=1e-12)
    np.testing.assert_allclose(dq, [0.1, 0.2], atol=1e-12)


def test_spline_from_file_names_line_and_column_of_a_bad_number(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t,qd_1,qd_2\n0,0.1,0.2\n1,abc,0.3\n")
    with pytest.raises(ValueError, match=r"bad.csv:3:2: 'abc' is not a number \(column 'qd_1'\)"):
        references.spline_from_file(path)


def test_spline_refuses_time_that_does_not_increase():
    with pytest.raises(ValueError, match="sample 2"):
        references.spline([0.0, 1.0, 1.0], [[0, 0], [1, 1], [2, 2]])


def test_sinusoid_refuses_disagreeing_segment_counts():
    with pytest.raises(ValueError, match="disagree"):
        references.sinusoid([0.8, 0.8], [0.4, 0.4, 0.4], 2.0)
