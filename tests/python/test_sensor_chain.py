"""The sensor chain model (softgrip.finger.sensor) against independent computations: the virtual
rig's recursion written out, scipy's analog frequency responses, exact delayed sines, the
ramp response that defines the group delay; and the virtual rig's configurable chain."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

import softgrip
from softgrip import _core
from softgrip.finger.excitation import run_on_rig, validation_sine
from softgrip.finger.sensor import SensorChain

DT = 1e-3


def rc_loop(x, dt, fc, order):
    """The virtual rig's sections written out: y_k = y_{k-1} + a (x_k - y_{k-1})."""
    a = 1.0 - math.exp(-2 * math.pi * fc * dt)
    for _ in range(order):
        y = np.empty_like(x)
        y[0] = x[0]
        for k in range(1, len(x)):
            y[k] = y[k - 1] + a * (x[k] - y[k - 1])
        x = y
    return x


@given(fc=st.floats(0.5, 500.0), dt=st.floats(1e-5, 1e-2))
@settings(max_examples=200, deadline=None)
def test_lowpass_coefficient_is_the_held_step_of_the_continuous_lag(fc, dt):
    """_core.lowpass_coefficient (the one C++ definition the rig, the virtual rig and
    SensorChain share) against the continuous lag y' = w (x - y) over a held step:
    1 - exp(-w dt), by its Taylor series where w dt < 1 (there 1 - exp() would cancel)."""
    x = 2 * math.pi * fc * dt
    if x < 1.0:
        exact, term = 0.0, -1.0
        for k in range(1, 40):
            term *= -x / k
            exact += term
    else:
        exact = 1.0 - math.exp(-x)
    assert _core.lowpass_coefficient(fc, dt) == pytest.approx(exact, rel=1e-14)
    b, a = SensorChain(order=1, cutoff=fc).coefficients(dt)
    assert b[0] == _core.lowpass_coefficient(fc, dt) and a[1] == pytest.approx(b[0] - 1.0, abs=2e-16)


def test_lowpass_coefficient_without_a_cutoff_passes_the_input():
    assert _core.lowpass_coefficient(0.0, 1e-3) == 1.0


@pytest.mark.parametrize("kwargs,match", [
    (dict(order=5), "order = 5 must be an integer in \\[1, 4\\]"),
    (dict(order=1.5), "order"),
    (dict(family="cheby"), "family 'cheby' unknown"),
    (dict(cutoff=-3.0), "cutoff = -3.0 Hz"),
    (dict(cutoff=0.1), "cutoff = 0.1 Hz must be 0 \\(no filter\\) or finite and >= 0.5"),
    (dict(cutoff=float("nan")), "cutoff"),
    (dict(delay=-0.001), "delay = -0.001 s must be in"),
    (dict(delay=0.5), "delay = 0.5 s"),
    (dict(b=[0.5], a=[1.0, -0.4]), "DC gain"),
    (dict(b=[1.0], a=[1.0, -1.5, 0.0]), "not a stable filter"),
    (dict(b=[1.0]), "both b and a"),
])
def test_bad_chains_are_refused_naming_what_is_wrong(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SensorChain(**kwargs)


@pytest.mark.parametrize("order", [1, 2, 4])
def test_rc_chain_is_the_virtual_rigs_recursion(order):
    x = np.cumsum(np.random.default_rng(order).normal(size=500)) * 1e-2
    y = SensorChain(order=order, cutoff=25.0).apply(x, DT)
    np.testing.assert_allclose(y, rc_loop(x, DT, 25.0, order), atol=1e-12)


@pytest.mark.parametrize("family", ["butter", "bessel"])
@pytest.mark.parametrize("order", [2, 3, 4])
def test_butter_and_bessel_follow_the_analog_filter_in_the_finger_band(family, order):
    """Triangle-hold discretisation: within the band a finger moves in (<= 6 Hz) the
    discrete response equals scipy's analog one (signal.freqs) to 1e-3."""
    fc = 15.0
    b, a = SensorChain(order=order, cutoff=fc, family=family).coefficients(DT)
    design = signal.butter if family == "butter" else signal.bessel
    kw = {} if family == "butter" else {"norm": "phase"}
    ba, aa = design(order, 2 * np.pi * fc, analog=True, **kw)
    f = np.array([0.5, 2.0, 6.0])
    _, hd = signal.freqz(b, a, worN=f, fs=1 / DT)
    _, ha = signal.freqs(ba, aa, worN=2 * np.pi * f)
    # the triangle hold reads a linearly interpolated input: its own small delay is
    # ~(2 pi f dt)^2 / 12 relative, below 1e-3 here
    np.testing.assert_allclose(hd, ha, atol=1e-3)


@settings(max_examples=30, deadline=None)
@given(delay=st.floats(0.0, 0.005), f=st.floats(0.1, 6.0))
def test_fractional_delay_reads_the_sine_of_delay_seconds_ago(delay, f):
    t = np.arange(3000) * DT
    x = np.sin(2 * np.pi * f * t)
    y = SensorChain(cutoff=None, delay=delay).apply(x, DT, x0=0.0, dx0=2 * np.pi * f)
    exact = np.sin(2 * np.pi * f * (t - delay))
    # Catmull-Rom error ~ (2 pi f dt)^3 / 16 of the amplitude; the start uses the line, the
    # last sample's spline a linearly extrapolated next sample (error ~ (2 pi f dt)^2 / 8)
    np.testing.assert_allclose(y[10:-1], exact[10:-1], atol=2e-6)
    assert abs(y[-1] - exact[-1]) < 0.2 * (2 * np.pi * f * DT) ** 2


def test_delayed_reading_is_smooth_in_the_delay():
    """Output error differentiates the reading with respect to the delay: across a whole
    sample the derivative must not jump (a linear interpolation would)."""
    t = np.arange(400) * DT
    x = np.sin(2 * np.pi * 3 * t) + 0.3 * t
    ds = np.linspace(0.0015, 0.0025, 41)
    ys = np.array([SensorChain(cutoff=None, delay=d).apply(x, DT)[200] for d in ds])
    slope = np.diff(ys) / np.diff(ds)
    assert np.max(np.abs(np.diff(slope))) < 0.02 * np.max(np.abs(slope))


@pytest.mark.parametrize("chain", [SensorChain(order=3, cutoff=20.0, delay=0.0023),
                                   SensorChain(order=4, cutoff=12.0, family="bessel", delay=0.004),
                                   SensorChain(order=2, cutoff=40.0, family="butter")])
def test_a_ramp_is_read_group_delay_late_from_the_first_sample(chain):
    """The group delay is what a ramp is read late by; and a log that starts on that ramp
    (x0, dx0 given: the chain saw it before) has no start transient."""
    t = np.arange(1000) * DT
    x = 0.2 + 1.5 * t
    y = chain.apply(x, DT, x0=0.2, dx0=1.5)
    np.testing.assert_allclose(y, 0.2 + 1.5 * (t - chain.group_delay(DT)), atol=1e-9)


# ---- the virtual rig's configurable chain ----------------------------------------------------


@pytest.mark.parametrize("order,delay", [(1, 0.0), (2, 0.0035), (4, 0.001)])
def test_virtual_rig_flex_chain_is_delay_then_rc_sections(order, delay):
    """Noise and quantisation off: the reading is the true angle delayed (linear
    interpolation between samples, rest angle before the start) through ``order`` sections,
    computed here from the rig's own true-angle column."""
    finger = softgrip.Finger.thesis()
    cfg = {"flex_order": order, "flex_delay": delay, "flex_cutoff": 20.0, "flex_noise": 0.0,
           "flex_quantum": 0.0}
    log = run_on_rig(_core.VirtualRig(finger, cfg, 1), validation_sine(duration=1.0, settle=0.0),
                     truth=True)
    assert _core.VirtualRig(finger, cfg, 1).config["flex_order"] == order
    qt = log.columns["q_true_1"]
    t = log.t
    seen = np.interp(t - delay, t, qt, left=0.0)
    np.testing.assert_allclose(log.q[:, 0], rc_loop(seen, DT, 20.0, order), atol=1e-12)


@pytest.mark.parametrize("cfg,match", [({"flex_order": 0}, "flex_order = 0 must be an integer in \\[1, 4\\]"),
                                       ({"flex_order": 5}, "flex_order"),
                                       ({"flex_order": 2.5}, "flex_order: expected an integer"),
                                       ({"flex_delay": -0.001}, "flex_delay"),
                                       ({"flex_delay": 0.2}, "flex_delay = 0.2 s exceeds")])
def test_virtual_rig_refuses_bad_chain_keys_naming_them(cfg, match):
    with pytest.raises(ValueError, match=match):
        _core.VirtualRig(softgrip.Finger.thesis(), cfg)
