"""Two-finger in-hand manipulation control (chapter 7): the shaped-and-locked controller and
the gripping-spring rule. Derivation and gains: docs/control.md, "In-hand manipulation".

The controller stacks both fingers: q, p and the command are (finger 1 segment 1, segment 2,
finger 2 segment 1, segment 2); finger 1 sits at x = +base_separation/2 and is mirrored. Its
reference is the locked system X_L (the tips' midpoint) and the shaped system X_E (tip 1 minus
tip 2), gripper frame, metres.
"""
from __future__ import annotations

from .. import _core

__all__ = ["ShapedLockedController", "gripping_spring_stiffness", "preset_gains"]


def ShapedLockedController(estimate1, estimate2, preset: str = "thesis", base_separation: float = 0.2,
                           **gains) -> _core.ShapedLockedController:
    """The shaped-locked controller started from the two fingers' models (softgrip.Finger, two
    segments each: lengths = L_hat(0), masses/K/D = theta_hat(0), alpha the pressure gains).

    preset: "thesis" (Tables 6.1, 6.2 read in SI), "default" (scaled to the thesis finger and
    a 1 kHz loop), "virtual_rig" (holds the chapter-7 grasp through the rig's 30/50 ms valve
    lags and 30 Hz flex filter; docs/control.md) or "slope_limited" (virtual_rig behind the
    rig supervisor's 20 bar/s command slope limit: a fifth of its task gains, a 3 ms lead,
    no flex-lag correction, the grip-force law capped at 0.8 N; docs/control.md, "Behind a slope limit"). Keyword gains override the preset (SI, gripper frame): kp_L [N/m],
    kv_L [N s/m], lambda_1 [1/s], Gamma_Lk, Gamma_Ld, P_L [m/N], k_E [N/m], kd_E [N s/m],
    lambda_2 [1/s], Gamma_Ed, P_E [m/N], gripping_stiffness [N/m] (see
    gripping_spring_stiffness), use_camera_tips (bool: without camera tips the lengths are not
    adapted), force_limit [N], length_/theta_ min/max factors, singularity_damping [m],
    singularity_band [m], velocity_cutoff_hz, p_max [bar], rate_limit [bar/s], valve_lag and
    valve_lag_segment2 [s] (< 0: valve_lag), pressure_loop_time [s], pressure_lead (bool: lead
    on the wanted pressure instead of the boost through the measured one), sensor_lag [s],
    gripping_feedforward (bool). An unknown key raises KeyError naming it.
    """
    return _core.ShapedLockedController(estimate1, estimate2, base_separation, dict(gains, preset=preset))


def gripping_spring_stiffness(max_object_mass: float, friction_coefficient: float, grasp_width: float,
                              safety_factor: float = 2.0, gravity: float = 9.81) -> float:
    """K_s [N/m] of eq. 6-63's virtual spring: the squeeze N = K_s w must hold the heaviest object
    by friction on two contacts, 2 mu N >= s m g, so K_s = s m g / (2 mu w)."""
    return _core.gripping_spring_stiffness(max_object_mass, friction_coefficient, grasp_width,
                                           safety_factor, gravity)


def preset_gains(preset: str = "thesis") -> dict:
    """The gains of a preset ("thesis", "default", "virtual_rig" or "slope_limited") as a dict."""
    return _core.shaped_locked_gains(preset)
