"""Holding the chapter-7 grasp through the valve lag (issue 13).

What is checked here:
- the valve-lag compensation of the shaped-locked controller (softgrip._core.PressureLoop) against
  an independent model: an exact first-order valve lag driven by its command, compared with
  scipy's continuous response of the transfer function the compensation promises;
- the thesis plant (no lag, no noise) with the protocol's gains still meets Table 6.4;
- the virtual-rig protocol: the grasp is NOT yet held (strict xfail: these fail the day the
  object is held, so that the expectation is updated with the fix). docs/control.md,
  "Holding the grasp through the valve lag", has the measurements.
"""

import numpy as np
import pytest
from scipy import signal

import softgrip
from softgrip import _core, grasp, grasp_control

T_V, T_D = 0.05, 0.005  # valve lag, wanted loop time [s]


def wanted(t):
    return 1.5 + 0.5 * np.sin(2 * np.pi * 3.0 * t) + 0.2 * np.sin(2 * np.pi * 7.0 * t)


def chamber_run(loop, dt, duration=0.6, compensate=True):
    """An exact first-order valve lag (T_V) over each step, its command held over the step."""
    t = np.arange(0.0, duration, dt)
    p, out = np.array([wanted(0.0)]), []
    for tk in t:
        out.append(p[0])
        pd = np.array([wanted(tk)])
        u = loop.command(dt, pd, p) if compensate else pd
        p = p + (-np.expm1(-dt / T_V)) * (u - p)
    return t, np.array(out)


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
        t, p = chamber_run(_core.PressureLoop(T_V, T_D, 1, 10.0, lead=lead), dt)
        keep = t > 0.1  # the lead starts at rest on p_d(0); the chamber is at p_d(0) too
        errs.append(np.max(np.abs(p - expected(t, den))[keep]))
    # first order in dt (the held command, the filter's Euler step): halving dt halves the error
    assert errs[1] < 1e-3, errs  # measured: boost 1.6e-4, lead 6.1e-4 bar at dt = 0.1 ms
    assert 1.6 < errs[0] / errs[1] < 2.4, errs
    # mutant: the bare valve lag misses the promised response by far more than the bound
    t, p = chamber_run(_core.PressureLoop(T_V, T_D, 1, 10.0, lead=lead), 1e-4, compensate=False)
    assert np.max(np.abs(p - expected(t, den))[t > 0.1]) > 50 * errs[1]


def test_lead_reads_no_pressure_and_is_off_without_a_lag():
    assert _core.PressureLoop(T_V, T_D, 4, 3.0, lead=True).enabled
    assert not _core.PressureLoop(T_V, T_D, 4, 3.0, lead=True).reads_pressures
    assert _core.PressureLoop(T_V, T_D, 4, 3.0).reads_pressures
    assert not _core.PressureLoop(0.0, T_D, 4, 3.0, lead=True).enabled
    with pytest.raises(ValueError, match="pressure_loop_time"):
        _core.PressureLoop(T_V, 0.0, 4, 3.0)


FINGER = softgrip.Finger.thesis()
PROTOCOL = dict(preset="default", p_max=3.0, gripping_stiffness=30.0, kd_E=2.0, k_E=4.0, lambda_2=6.0,
                lambda_1=6.0, kv_L=1.5, gripping_feedforward=True)
TABLE_6_4 = {"locked": (0.56e-3, 4.7e-3), "shaped": (3.9e-3, 0.66e-3)}  # x, y RMSE bounds [m]
#: the best compensation found (docs/control.md): lead through the valve lag, the flex filter's
#: RC lag undone on the angles
BEST = dict(valve_lag=0.05, pressure_loop_time=0.002, pressure_lead=True, sensor_lag=2.0 / (2 * np.pi * 30.0))


def run(plant, seed=7, **gains):
    rig = grasp.thesis_gripper(FINGER, FINGER, plant=plant, seed=seed)
    ctrl = grasp_control.ShapedLockedController(FINGER, FINGER, **dict(PROTOCOL, **gains))
    return grasp.simulate(rig, ctrl, grasp.thesis_reference(), 10.0)


def test_thesis_plant_meets_table_6_4():
    r = run("ideal")
    assert not r.dropped
    assert np.all(r.rmse_locked() <= TABLE_6_4["locked"]), r.rmse_locked()
    assert np.all(r.rmse_shaped() <= TABLE_6_4["shaped"]), r.rmse_shaped()


@pytest.mark.xfail(strict=True, reason="issue 13 open: the point-contact grasp's tilt mode (~10 Hz) is "
                   "faster than the rig's valve lag and flex filter let the loop act (docs/control.md)")
@pytest.mark.parametrize("gains", [dict(valve_lag=0.05, pressure_loop_time=0.01), BEST], ids=["boost", "best"])
@pytest.mark.parametrize("seed", [1, 7])
def test_virtual_rig_holds_the_object(gains, seed):
    r = run("virtual", seed=seed, **gains)
    assert not r.dropped, f"dropped at {r.drop_time:.2f} s"
    assert r.slip.max() < 2e-3, r.slip.max()
