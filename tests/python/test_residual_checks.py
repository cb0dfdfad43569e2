"""The timing check on synthetic residuals whose timing error is known: it recovers the
extra delay within its standard error, its z is standard normal without one, and the
parameter shift it reports is the bias an omitted delay causes (Frisch-Waugh, by hand)."""

import numpy as np
import pytest

from softgrip.finger.residual_checks import timing_check

DT = 1e-3


def synthetic(delta, seed, k=20000):
    """One channel: y = J theta + noise, fitted without the delay column while the data
    carry y(t - delta) ~ y - delta dy/dt. Returns (J, residual at the optimum, rate, bias)."""
    rng = np.random.default_rng(seed)
    t = np.arange(k) * DT
    # The last column can absorb part of the delay of the first (as K, D, alpha do).
    J = np.column_stack([np.sin(2 * np.pi * 0.7 * t), np.cos(2 * np.pi * 1.9 * t + 0.3),
                         np.sin(2 * np.pi * 4.1 * t + 1.0), np.cos(2 * np.pi * 0.7 * t + 0.4)])
    theta = np.array([1.0, 0.5, 0.2, 0.1])
    y = J @ theta
    rate = np.gradient(y, DT)
    data = y - delta * rate + 0.002 * rng.normal(size=k)
    fit = np.linalg.lstsq(J, data, rcond=None)[0]
    r = J @ fit - data  # residual = model - data, as in output error
    return J[:, None, :], r[:, None], rate[:, None], fit - theta


def test_recovers_a_known_extra_delay_and_the_bias_it_causes():
    J, r, rate, bias = synthetic(0.002, 1)
    tc = timing_check(J, r, rate, DT)
    assert tc.fired
    assert abs(tc.delay[0] - 0.002) < 3 * tc.std_error[0]
    # Modelling the delay would move the parameters back by the bias it caused.
    assert np.max(np.abs(bias)) > 5e-3  # the fit did absorb part of it
    np.testing.assert_allclose(-tc.parameter_shift, bias, atol=3e-4)


@pytest.mark.parametrize("seed", range(5))
def test_without_a_timing_error_z_is_small(seed):
    J, r, rate, _ = synthetic(0.0, 10 + seed)
    tc = timing_check(J, r, rate, DT)
    assert abs(tc.z[0]) < 3 and not tc.fired
