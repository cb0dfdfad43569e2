"""Holding the chapter-7 grasp through the valve lag (issue 13).

What is checked here:
- the valve-lag compensation of the shaped-locked controller (softgrip._core.PressureLoop) against
  an independent model: an exact first-order valve lag driven by its command, compared with
  scipy's continuous response of the transfer function the compensation promises;
- the thesis plant (no lag, no noise) with the protocol's gains still meets Table 6.4;
- the virtual-rig protocol with the "virtual_rig" preset holds the object for 10 s (seeds, and
  valve lags the controller is not told), and without each part of the fix it is lost.
  docs/control.md, "Holding the grasp through the valve lag", has the measurements.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy import signal

import softgrip
from softgrip import _core
from softgrip.hands import grasp, shaped_locked as grasp_control

T_V, T_D = 0.05, 0.005  # valve lag, wanted loop time [s]


def wanted(t):
    return 1.5 + 0.5 * np.sin(2 * np.pi * 3.0 * t) + 0.2 * np.sin(2 * np.pi * 7.0 * t)


def chamber_run(loop, dt, duration=0.6, compensate=True, lags=(T_V,)):
    """Exact first-order valve lags (one per chamber) over each step, the command held over it;
    every chamber is asked for the same wanted pressure."""
    lags = np.asarray(lags, dtype=float)
    t = np.arange(0.0, duration, dt)
    p, out = np.full(lags.size, wanted(0.0)), []
    for tk in t:
        out.append(p.copy())
        pd = np.full(lags.size, wanted(tk))
        u = loop.command(dt, pd, p) if compensate else pd
        p = p + (-np.expm1(-dt / lags)) * (u - p)
    out = np.array(out)
    return t, out[:, 0] if lags.size == 1 else out


def expected(t, den):
    """Continuous response of 1 / den(s) to the wanted pressure, started at rest at wanted(0)."""
    pd = wanted(t)
    _, y, _ = signal.lsim(signal.lti([1.0], den), pd - pd[0], t)
    return y + pd[0]


@pytest.mark.parametrize("lead", [False, True])
def test_compensated_chamber_follows_the_promised_transfer_function(lead):
    # boost: p = p_d / (1 + T_d s); lead: p = p_d / (1 + T_d s)^2 (pressure_loop.hpp)
    den = np.polymul([T_D, 1.0], [T_D, 1.0]) if lead else [T_D, 1.0]
    errs = []
    for dt in (2e-4, 1e-4):
        t, p = chamber_run(_core.PressureLoop([T_V], T_D, 10.0, lead=lead), dt)
        keep = t > 0.1  # the lead starts at rest on p_d(0); the chamber is at p_d(0) too
        errs.append(np.max(np.abs(p - expected(t, den))[keep]))
    # first order in dt (the held command, the filter's Euler step): halving dt halves the error
    assert errs[1] < 1e-3, errs  # measured: boost 1.6e-4, lead 6.1e-4 bar at dt = 0.1 ms
    assert 1.6 < errs[0] / errs[1] < 2.4, errs
    # mutant: the bare valve lag misses the promised response by far more than the bound
    t, p = chamber_run(_core.PressureLoop([T_V], T_D, 10.0, lead=lead), 1e-4, compensate=False)
    assert np.max(np.abs(p - expected(t, den))[t > 0.1]) > 50 * errs[1]


def test_each_chamber_is_compensated_with_its_own_lag():
    # the rig's segments: 30 and 50 ms; one lead for both would over-drive the 30 ms chamber
    lags = (0.03, 0.05)
    den = np.polymul([T_D, 1.0], [T_D, 1.0])
    t, p = chamber_run(_core.PressureLoop(list(lags), T_D, 10.0, lead=True), 1e-4, lags=lags)
    ref = expected(t, den)
    for j in range(2):
        assert np.max(np.abs(p[:, j] - ref)[t > 0.1]) < 1e-3, j
    # mutant: the 50 ms lead on the 30 ms chamber misses it by far more
    t, p = chamber_run(_core.PressureLoop([0.05, 0.05], T_D, 10.0, lead=True), 1e-4, lags=lags)
    assert np.max(np.abs(p[:, 0] - ref)[t > 0.1]) > 0.05


def test_lead_reads_no_pressure_and_is_off_without_a_lag():
    assert _core.PressureLoop([T_V] * 4, T_D, 3.0, lead=True).enabled
    assert not _core.PressureLoop([T_V] * 4, T_D, 3.0, lead=True).reads_pressures
    assert _core.PressureLoop([T_V] * 4, T_D, 3.0).reads_pressures
    assert not _core.PressureLoop([0.0] * 4, T_D, 3.0, lead=True).enabled
    with pytest.raises(ValueError, match=r"valve_lag\[1\]"):
        _core.PressureLoop([T_V, np.nan], T_D, 3.0)
    with pytest.raises(ValueError, match="pressure_loop_time"):
        _core.PressureLoop([T_V] * 4, 0.0, 3.0)


def unclipped_commands(lags, loop_time, p_max, lead, dt, p_d, p_meas, p0):
    """The compensation's laws as pressure_loop.hpp states them, written here again (numpy):
    boost u = p_meas + (T_v / T_d)(p_d - p_meas); lead u = p_f + T_v p_f' on the critically
    damped filter of p_d started at rest on p0 (exact step of the first stage, Euler on the
    second); both clipped to [0, p_max]."""
    lags = np.asarray(lags, dtype=float)
    if not lead:
        b = np.maximum(lags / loop_time, 1.0)
        return np.clip(p_meas + b * (p_d - p_meas), 0.0, p_max)
    a = -np.expm1(-dt / loop_time)
    z1 = z2 = np.asarray(p0, dtype=float)
    out = []
    for pk in p_d:
        z1 = z1 + a * (pk - z1)
        rate = (z1 - z2) / loop_time
        out.append(np.clip(z2 + lags * rate, 0.0, p_max))
        z2 = z2 + dt * rate
    return np.array(out)


@settings(max_examples=60, deadline=None)
@given(lead=st.booleans(), rate=st.floats(1.0, 200.0), seed=st.integers(0, 2**31 - 1),
       start=st.floats(0.0, 3.5))
def test_a_slope_limited_loop_never_asks_the_valve_for_more_than_the_slope(lead, rate, seed, start):
    # The rig's supervisor clips every valve command to its slope limit; a compensation that
    # outruns it is clipped behind the controller's back. Given the slope (rate_limit), the
    # loop's own commands stay within it from the take-over pressure on, and wherever the law
    # above moves slower than the slope, the command is the law's.
    rng = np.random.default_rng(seed)
    lags, dt, p_max = [0.03, 0.05], 1e-3, 3.0
    n = 400
    p_d = np.clip(1.2 + np.cumsum(rng.normal(0, 0.02, (n, 2)), axis=0), 0.0, p_max)
    p_meas = p_d + rng.normal(0, 0.005, (n, 2))
    loop = _core.PressureLoop(lags, 0.001, p_max, lead=lead, rate_limit=rate)
    p0 = np.full(2, start)
    loop.start_from(p0)
    u = np.array([loop.command(dt, p_d[k], p_meas[k]) for k in range(n)])
    step = rate * dt * (1 + 1e-12)
    prev = np.concatenate([[np.clip(p0, 0, p_max)], u[:-1]])
    assert np.all(np.abs(u - prev) <= step + 1e-12)
    assert np.all((u >= 0.0) & (u <= p_max))
    # where the law's own step is within the slope, the limited loop gives the law's command
    # (the lead's filter started at rest on p0, as start_from says)
    free = _core.PressureLoop(lags, 0.001, p_max, lead=lead)
    free.start_from(p0)
    law = np.array([free.command(dt, p_d[k], p_meas[k]) for k in range(n)])
    np.testing.assert_allclose(law, unclipped_commands(lags, 0.001, p_max, lead, dt, p_d, p_meas, p0), atol=1e-12)
    within = np.all(np.abs(np.diff(np.concatenate([[np.clip(p0, 0, p_max)], law]), axis=0)) <= rate * dt, axis=1)
    first_clip = int(np.argmin(within)) if not within.all() else n
    np.testing.assert_allclose(u[:first_clip], law[:first_clip], atol=1e-12)


FINGER = softgrip.Finger.thesis()
K_S = 30.0  # gripping_spring_stiffness(0.05 kg, mu 0.8, ...) with safety 2: the protocol's
PROTOCOL = dict(preset="default", p_max=3.0, gripping_stiffness=K_S, kd_E=2.0, k_E=4.0, lambda_2=6.0,
                lambda_1=6.0, kv_L=1.5, gripping_feedforward=True)
#: 15 % of the object's 20 mm side: margin over the 1.0-2.4 mm measured on these cases
#: (docs/control.md, "Holding the grasp through the valve lag"); the thesis reports no slip
SLIP_BOUND = 3e-3
TABLE_6_4 = {"locked": (0.56e-3, 4.7e-3), "shaped": (3.9e-3, 0.66e-3)}  # x, y RMSE bounds [m]
#: the thesis plant has no valve lag and no flex filter: nothing to compensate
NO_LAGS = dict(valve_lag=0.0, valve_lag_segment2=0.0, sensor_lag=0.0)


def run(plant, seed=7, rig=None, preset="virtual_rig", **gains):
    r = grasp.thesis_gripper(FINGER, FINGER, plant=plant, seed=seed, config=rig)
    ctrl = grasp_control.ShapedLockedController(FINGER, FINGER, preset=preset, p_max=3.0,
                                                gripping_stiffness=K_S, **gains)
    return grasp.simulate(r, ctrl, grasp.thesis_reference(), 10.0)


def test_virtual_rig_preset_is_the_protocol_plus_the_lag_compensation():
    g, d = grasp_control.preset_gains("virtual_rig"), grasp_control.preset_gains("default")
    for k, v in PROTOCOL.items():
        if k not in ("preset", "p_max", "gripping_stiffness"):
            assert g[k] == v, k
    assert g["pressure_lead"] and g["valve_lag"] == 0.03 and g["valve_lag_segment2"] == 0.05
    assert g["sensor_lag"] == pytest.approx(2.0 / (2 * np.pi * 30.0), rel=1e-12)
    assert not d["pressure_lead"] and d["valve_lag"] == 0.0 and d["sensor_lag"] == 0.0


@pytest.mark.parametrize("preset", ["default", "virtual_rig"])
def test_thesis_plant_meets_table_6_4(preset):
    gains = dict(PROTOCOL, **NO_LAGS) if preset == "default" else NO_LAGS
    gains.pop("preset", None), gains.pop("p_max", None), gains.pop("gripping_stiffness", None)
    r = run("ideal", preset=preset, **gains)
    assert not r.dropped
    assert np.all(r.rmse_locked() <= TABLE_6_4["locked"]), r.rmse_locked()
    assert np.all(r.rmse_shaped() <= TABLE_6_4["shaped"]), r.rmse_shaped()


@pytest.mark.parametrize("seed", [1, 3, 5])
def test_virtual_rig_holds_the_object(seed):
    r = run("virtual", seed=seed)
    assert not r.dropped, f"dropped at {r.drop_time:.2f} s"
    assert r.slip.max() < SLIP_BOUND, r.slip.max()
    assert np.all(r.rmse_shaped() < 2e-3) and np.all(r.rmse_locked() < 2e-3)


@pytest.mark.parametrize("lags", [(0.02, 0.033), (0.036, 0.06)], ids=["fast-valves", "slow-valves"])
def test_virtual_rig_holds_with_other_valve_lags(lags):
    # the controller keeps its 30/50 ms; the rig's valves are 1.5x faster or 1.2x slower
    cfg = {"finger1": {"time_constant": list(lags)}, "finger2": {"time_constant": list(lags)}}
    r = run("virtual", rig=cfg)
    assert not r.dropped, f"dropped at {r.drop_time:.2f} s"
    assert r.slip.max() < SLIP_BOUND, r.slip.max()


@pytest.mark.parametrize("mutant", [
    dict(valve_lag=0.05, pressure_lead=False, pressure_loop_time=0.01, valve_lag_segment2=-1.0, sensor_lag=0.0),
    dict(pressure_loop_time=0.004),  # a slower lead: 2 T_d = 8 ms of residual lag
], ids=["boost-prototype", "slow-lead"])
def test_without_the_fast_lead_the_object_is_dropped(mutant):
    # measured: dropped at 1.17 s and 1.32 s
    r = run("virtual", seed=1, **mutant)
    assert r.dropped and r.drop_time < 3.0, r.drop_time


def test_the_full_preset_is_not_for_a_plant_without_lags():
    # its lead over-drives chambers that have no lag: the thesis plant then drops the object
    assert run("ideal").dropped
