"""A grasp study's runs against what the hand can carry (docs/sweep.md, "The drop map over
the capacity"): each run's object as a point in (pad friction, mass), held or dropped, beside
the capacity the model alone gives for that run's fingers, p_max, object width, disturbance
and path (softgrip.hands.capacity.capacity, docs/control.md "What the hand can carry").

The issue judges the controller by the objects below ``SHARE`` (80 %) of the capacity: those
it should hold. An object beyond the capacity cannot be held by any constant squeeze, so one
held there says the model is pessimistic for it.

What is taken from the run (its drawn inputs, ``draw_inputs``), not told by hand:
- the fingers: both must be the same finger (the capacity is that of two identical mirrored
  fingers); a run whose fingers differ is refused, naming the run;
- p_max: the controller's (the fingers' statics at any squeeze within it);
- the squeeze cap: the controller's grip_force_max when its grip-force law regulates the
  squeeze (the pads press no harder, whatever p_max allows), else none;
- the width, base separation and pad contact stiffness: the gripper's;
- the disturbance: the sum of the magnitudes of the tip forces the plant applies (the
  chapter-7 protocol's 0.3 N on each tip: 0.6 N, as the grip-force law's bound is told);
- the acceleration: the largest |d2 x_L / dt2| of the study's reference over the run.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyarrow as pa

from ..hands.capacity import capacity
from .draw import draw_inputs
from .grasp_run import build_controller, build_fingers, build_gripper, build_grasp_reference
from .spec_tables import Study

__all__ = ["SHARE", "CapacityContext", "run_context", "curve_frictions", "capacity_rows", "capacity_counts",
           "CSV_COLUMNS", "CURVE_POINTS"]

SHARE = 0.8
#: squeezes tried per chamber by the capacity (softgrip.hands.capacity.capacity's grid)
RESOLUTION = 9
CURVE_POINTS = 9  # frictions per capacity curve when the study's frictions are more
MAX_CONTEXTS = 3  # distinct fingers / widths / p_max a map computes curves for
CSV_COLUMNS = ("row", "run", "controller", "friction", "mass_kg", "side_m", "p_max_bar", "squeeze_max_N",
               "disturbance_N", "acceleration_m_s2", "capacity_kg", "capacity_exact", "share_of_capacity", "dropped", "drop_time", "error")


@dataclass(frozen=True)
class CapacityContext:
    """Everything but the friction that the capacity of a run depends on."""

    finger: tuple        # (masses, lengths, stiffness, damping, alpha, gravity) as tuples
    side: float          # [m]
    p_max: float         # [bar]
    disturbance: float   # [N]
    acceleration: float  # [m/s^2]
    base_separation: float  # [m]
    contact_stiffness: float  # [N/m]
    squeeze_max: float = np.inf  # [N] the grip law's cap on each pad's force (inf: none)


def _finger_key(f) -> tuple:
    return tuple(tuple(np.asarray(getattr(f, k), dtype=float).ravel().tolist())
                 for k in ("masses", "lengths", "stiffness", "damping", "alpha", "gravity"))


def _tip_disturbance(config: dict) -> float:
    total = 0.0
    for key in ("finger1", "finger2"):
        force = config[key].get("force") or {}
        if force.get("enabled", False):
            total += float(np.hypot(*np.asarray(force.get("force", (0.0, 0.0)), dtype=float)[:2]))
    return total


def _path_acceleration(study: Study) -> float:
    ref = build_grasp_reference(study)
    times = np.linspace(0.0, study.duration, max(2, int(study.duration * 1000) + 1))
    return float(max(np.linalg.norm(np.asarray(ref.at(float(t))["ddxL"])) for t in times))


def run_context(study: Study, run: int, controller: str, acceleration: float) -> tuple[CapacityContext, float, float]:
    """(context, friction, mass) of run ``run`` under ``controller``; ValueError naming the run
    when the capacity model cannot be applied to it."""
    values = draw_inputs(study, run)
    f1, f2 = build_fingers(values)
    if _finger_key(f1) != _finger_key(f2):
        raise ValueError(f"run {run}: finger1 and finger2 differ; the capacity (softgrip.hands.capacity) is that "
                         f"of two identical mirrored fingers, so this study gets no capacity map")
    cfg = build_gripper(study, values, (f1, f2)).config
    side, sep = float(cfg["object"]["side"]), float(cfg["base_separation"])
    if not 0.0 < side < sep:
        raise ValueError(f"run {run}: object.side {side!r} m must be > 0 and below the base separation {sep!r} m "
                         f"for the capacity's face at (separation - side) / 2")
    gains = build_controller(study, controller, values, (f1, f2)).gains
    cap = float(gains["grip_force_max"]) if gains.get("regulate_squeeze", False) else np.inf
    ctx = CapacityContext(_finger_key(f1), side, float(gains["p_max"]), _tip_disturbance(cfg), acceleration, sep,
                          float(cfg["contact"]["stiffness"]), cap)
    return ctx, float(cfg["contact"]["friction"]), float(cfg["object"]["mass"])


def curve_frictions(frictions) -> np.ndarray:
    """The frictions a context's curve is computed at: the study's own when there are at most
    CURVE_POINTS of them (a grid: every run's capacity exact), else CURVE_POINTS across their range."""
    mu = np.unique(np.asarray(frictions, dtype=float))
    return mu if mu.size <= CURVE_POINTS else np.linspace(mu[0], mu[-1], CURVE_POINTS)


def _curves(rows: list[dict], fingers: dict) -> dict:
    """Per context: (frictions, capacity [kg]) by the capacity API at curve_frictions."""
    curves = {}
    for ctx in sorted({r["_context"] for r in rows}, key=lambda c: (c.side, c.p_max)):
        mu = curve_frictions([r["friction"] for r in rows if r["_context"] == ctx])
        curves[ctx] = (mu, np.array([capacity(fingers[ctx.finger], ctx.p_max, ctx.side, float(m), ctx.base_separation,
                                              ctx.contact_stiffness, ctx.disturbance, ctx.acceleration,
                                              RESOLUTION, ctx.squeeze_max).mass for m in mu]))
    return curves


def capacity_rows(t: pa.Table, study: Study) -> tuple[list[dict], dict]:
    """One row per result row (CSV_COLUMNS) and the curves {context: (frictions, capacity [kg])}.
    A run's capacity is its context's curve at its friction: exact at the curve's frictions
    (``capacity_exact``), linear between them (the capacity API takes seconds per friction)."""
    acceleration = _path_acceleration(study)
    fingers, out = {}, []
    for k, r in enumerate(t.to_pylist()):
        ctx, mu, mass = run_context(study, int(r["run"]), r["controller"], acceleration)
        fingers.setdefault(ctx.finger, build_fingers(draw_inputs(study, int(r["run"])))[0])
        out.append({"row": k, "run": int(r["run"]), "controller": r["controller"], "friction": mu, "mass_kg": mass,
                    "side_m": ctx.side, "p_max_bar": ctx.p_max, "squeeze_max_N": ctx.squeeze_max,
                    "disturbance_N": ctx.disturbance,
                    "acceleration_m_s2": ctx.acceleration, "_context": ctx, "dropped": bool(r["dropped"]),
                    "drop_time": r["drop_time"], "error": r["error"] or ""})
    if (n := len({r["_context"] for r in out})) > MAX_CONTEXTS:
        raise ValueError(f"the study's runs have {n} different fingers, widths, p_max or squeeze caps; the map computes a capacity "
                         f"curve for each (seconds per friction), at most {MAX_CONTEXTS}")
    curves = _curves(out, fingers)
    for row in out:
        mu, cap = curves[row["_context"]]
        row["capacity_kg"] = float(np.interp(row["friction"], mu, cap))
        row["capacity_exact"] = bool(np.any(mu == row["friction"]))
        row["share_of_capacity"] = row["mass_kg"] / row["capacity_kg"] if row["capacity_kg"] > 0 else float("inf")
    return out, curves


def capacity_counts(rows: list[dict], controller: str) -> dict[str, int]:
    """Started runs of ``controller`` by their share of the capacity: below SHARE (and of
    those dropped), SHARE to 1, beyond 1 (and of those held)."""
    rs = [r for r in rows if r["controller"] == controller and not r["error"]]
    below = [r for r in rs if r["share_of_capacity"] <= SHARE]
    middle = [r for r in rs if SHARE < r["share_of_capacity"] <= 1.0]
    beyond = [r for r in rs if r["share_of_capacity"] > 1.0]
    return {"runs": len(rs), "below": len(below), "below_dropped": sum(r["dropped"] for r in below),
            "middle": len(middle), "middle_dropped": sum(r["dropped"] for r in middle),
            "beyond": len(beyond), "beyond_held": sum(not r["dropped"] for r in beyond)}
