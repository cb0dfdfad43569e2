"""Two fingers holding an object, thesis chapter 7: references, the plant the thesis simulated,
start angles, the closed loop and its scores.

The gripper frame has its origin midway between the finger bases (200 mm apart on x), y down;
finger 1 sits at +x and bends towards -x. A gripper reference is a locked path x_L(t) (the tips'
midpoint: where the object goes) and a shaped x_E(t) (tip 1 minus tip 2: the grasp width and
the tilt of the line between the tips). The controller (:mod:`softgrip.hands.shaped_locked`) is blind:
it reads both fingers' angles and pressures, never the object; :func:`simulate` logs the
object's truth for scoring, and says whether and when it dropped.

Examples
--------
>>> import softgrip
>>> from softgrip.hands import grasp, shaped_locked as grasp_control
>>> f = softgrip.Finger.thesis()
>>> rig = grasp.thesis_gripper(f, f, plant="ideal")
>>> ref = grasp.thesis_reference()
>>> ctrl = grasp_control.ShapedLockedController(f, f, preset="thesis", p_max=grasp.P_MAX_THESIS)
>>> run = grasp.simulate(rig, ctrl, ref, 1.0)
>>> run.locked.shape
(1000, 2)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from .. import _core
from ..rig.record import Record
from ..rig.views import RecordViews, run_fields
from .workspace import finger_base, to_finger
from ..tip.inverse_kinematics import inverse_kinematics

GraspReference = _core.GraspReference

__all__ = ["GraspReference", "sinusoid_reference", "thesis_reference", "P_MAX_THESIS",
           "IDEAL_FINGER", "THESIS_OBJECT", "UnreachableStart", "THESIS_FORCE", "thesis_gripper", "start_state", "start_angles", "grasp_pressures",
           "GraspResult", "simulate", "start_squeeze"]

#: The pressure bound [bar] under which the printed chapter-7 reference is reachable by the
#: thesis fingers (finger 1's tip leaves the 2 bar workspace by up to 18 mm:
#: softgrip.hands.workspace.check_grasp); the thesis states no bound.
P_MAX_THESIS = 3.0

#: The plant the thesis simulated: no valve lag, no sensor noise or filter (none is mentioned
#: in chapter 7). A VirtualRig config dict per finger.
IDEAL_FINGER = {"time_constant": [0.0], "rate_limit": 1e6, "flex_noise": 0.0, "flex_quantum": 0.0,
                "flex_cutoff": 0.0, "pressure_noise": 0.0}

#: The thesis object: a 20 mm square of 20 g, uniform (inertia m a^2 / 6).
THESIS_OBJECT = {"side": 0.020, "mass": 0.020}

#: 0.3 N on both fingertips from t = 1 s, downward (+y, along gravity); the thesis does not
#: print the direction; downward is what its locked-y RMSE (4.7 mm, against 0.56 mm in x) shows.
THESIS_FORCE = {"enabled": True, "start": 1.0, "force": [0.0, 0.3]}


def sinusoid_reference(locked_centre: Sequence[float], locked_amplitude: Sequence[float],
                       omega: Sequence[float] = (3.0, 3.0), phase: Sequence[float] = (0.0, 0.0),
                       shaped: Sequence[float] = (0.020, 0.0)) -> GraspReference:
    """x_L = centre + amplitude sin(omega t + phase) per axis, x_E constant [m, rad/s, rad]."""
    a = [np.asarray(v, dtype=float) for v in (locked_centre, locked_amplitude, omega, phase, shaped)]
    return _core.sinusoid_grasp_reference(*a)


def thesis_reference() -> GraspReference:
    """Eqs. (6-64), (6-65): x_E = (20, 0) mm, x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm."""
    return _core.thesis_grasp_reference()


def _merge(base: dict, extra: Optional[dict]) -> dict:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for k, v in (extra or {}).items():
        out[k] = dict(out.get(k, {}), **v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def thesis_gripper(finger1, finger2, plant: str = "ideal", p_max: float = P_MAX_THESIS,
                   force: Optional[dict] = THESIS_FORCE, seed: int = 7, config: Optional[dict] = None):
    """The chapter-7 gripper: the thesis object between two fingers, ``force`` on both tips.

    plant: "ideal" (what the thesis simulated: :data:`IDEAL_FINGER`) or "virtual" (the virtual
    rig's valve lag, sensor noise and filter, and its camera on both fingers). ``config`` is
    merged over the result (softgrip.hands.gripper.GripperRig keys)."""
    from .gripper import GripperRig

    if plant not in ("ideal", "virtual"):
        raise ValueError(f"thesis_gripper: plant must be 'ideal' or 'virtual', not {plant!r}")
    fingers = []
    for i in range(2):
        f = dict(IDEAL_FINGER) if plant == "ideal" else {"camera": {"enabled": True}}
        f.update({"p_max": p_max, "seed": seed + 101 * i})
        if force is not None:
            f["force"] = dict(force)
        fingers.append(f)
    cfg = _merge({"finger1": fingers[0], "finger2": fingers[1], "object": dict(THESIS_OBJECT)}, config)
    return GripperRig(finger1, finger2, cfg)


class UnreachableStart(ValueError):
    """A finger cannot put its tip where the reference starts (under the pressure bound)."""


def _start_tips(reference: GraspReference, width: Optional[float] = None):
    """The tips where the reference starts; with ``width`` [m] the tips that far apart along
    the reference's x_E (a grasp not yet made: the fingers open around the object)."""
    r = reference.at(0.0)
    xl, xe = np.asarray(r["xL"]), np.asarray(r["xE"])
    if width is not None:
        xe = width * xe / max(np.linalg.norm(xe), 1e-12)
    return xl + 0.5 * xe, xl - 0.5 * xe


def start_angles(finger1, finger2, reference: GraspReference, p_max: float = P_MAX_THESIS,
                 base_separation: float = 0.2, width: Optional[float] = None) -> np.ndarray:
    """Bending angles (4,) [rad] that put both tips where the reference starts (t = 0): each
    finger's inverse kinematics in its own frame, statically reachable under p_max. With
    ``width`` [m], the tips that far apart instead of the reference's x_E."""
    q = []
    for i, (f, tip) in enumerate(zip((finger1, finger2), _start_tips(reference, width))):
        ik = inverse_kinematics(f, to_finger(i, tip[None, :], base_separation)[0], p_max=p_max)
        if ik.status != "reachable":
            raise UnreachableStart(f"start_angles: finger {i + 1}'s start tip {tip * 1e3} mm is "
                             f"{ik.distance * 1e3:.2f} mm out of its reach under {p_max:g} bar")
        q.extend(ik.q)
    return np.array(q)


def grasp_pressures(finger1, finger2, q0, reference: GraspReference, squeeze: float = 0.0,
                    p_max: float = P_MAX_THESIS) -> np.ndarray:
    """Chamber pressures (4,) [bar] that hold the fingers at q0 (4,) while each tip presses
    ``squeeze`` [N] towards the other (a grasp already made: the object's faces take that
    force): alpha p = G(q) + K q + J^T f, clipped to [0, p_max]."""
    tips = _start_tips(reference)
    towards = (tips[1] - tips[0], tips[0] - tips[1])
    p = []
    for i, f in enumerate((finger1, finger2)):
        q = np.asarray(q0[2 * i:2 * i + 2], dtype=float)
        n = towards[i] / max(np.linalg.norm(towards[i]), 1e-12)
        f_local = squeeze * n * np.array([-1.0 if i == 0 else 1.0, 1.0])  # mirror finger 1
        tau = np.asarray(f.gravity_torque(q)) + np.asarray(f.stiffness) * q + np.asarray(f.jacobian(q)).T @ f_local
        p.extend(np.clip(tau / np.asarray(f.alpha), 0.0, p_max))
    return np.array(p)


def start_state(finger1, finger2, reference: GraspReference, p_max: float = P_MAX_THESIS,
                base_separation: float = 0.2, squeeze: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(q0, p0): :func:`start_angles` and their :func:`grasp_pressures` with ``squeeze``."""
    q0 = start_angles(finger1, finger2, reference, p_max, base_separation)
    return q0, grasp_pressures(finger1, finger2, q0, reference, squeeze, p_max)


@dataclass
class GraspResult(RecordViews):
    """Every signal of a gripper run; row k is sample k at ``t[k]``. Angles, pressures and
    commands are (k, 4): finger 1 segments 1, 2, then finger 2's. ``tip`` (k, 4) is the true
    tips (x1, y1, x2, y2) [m, gripper frame]; ``object`` (k, 3) the object's x, y [m] and angle
    [rad]; ``reference`` has xL, dxL, ddxL, xE, dxE, ddxE (k, 2) each. ``to_dataframe()`` and
    ``write_mcap(path)`` are views of its record (docs/views.md)."""

    t: np.ndarray
    q: np.ndarray
    q_meas: np.ndarray
    p_cmd: np.ndarray
    p_chamber: np.ndarray
    tip: np.ndarray
    object: np.ndarray
    object_velocity: np.ndarray
    normal_force: np.ndarray
    tangential_force: np.ndarray
    slip: np.ndarray
    in_contact: np.ndarray
    reference: dict
    fault: np.ndarray
    dropped: bool
    drop_time: float
    object_enabled: bool = True
    signals: dict = field(default_factory=dict)
    controller: str = ""
    record: Optional[Record] = None

    @classmethod
    def from_record(cls, rec: Record) -> "GraspResult":
        """The result of a gripper run from its record (two fingers of two segments)."""
        ref = {key: rec.stack(a, b) for key, (a, b) in {
            "xL": ("xL_ref", "yL_ref"), "dxL": ("dxL_ref", "dyL_ref"), "ddxL": ("ddxL_ref", "ddyL_ref"),
            "xE": ("xE_ref", "yE_ref"), "dxE": ("dxE_ref", "dyE_ref"), "ddxE": ("ddxE_ref", "ddyE_ref")}.items()}
        out = rec.outcome
        return cls(**run_fields(rec), tip=rec.per_finger_xy("x_tip", "y_tip"),
                   object=rec.stack("object_x", "object_y", "object_angle"),
                   object_velocity=rec.stack("object_dx", "object_dy", "object_dangle"),
                   normal_force=rec.stack("normal_force_c1", "normal_force_c2"),
                   tangential_force=rec.stack("tangential_force_c1", "tangential_force_c2"),
                   slip=rec.stack("slip_c1", "slip_c2"),
                   in_contact=rec.stack("in_contact_c1", "in_contact_c2").astype(bool),
                   reference=ref, dropped=bool(out.get("dropped", False)),
                   drop_time=float(out.get("drop_time", -1.0)), object_enabled=bool(out.get("object_enabled", True)))

    @property
    def locked(self) -> np.ndarray:
        """The tips' midpoint (k, 2) [m]: the locked system the thesis tracks."""
        return 0.5 * (self.tip[:, :2] + self.tip[:, 2:])

    @property
    def shaped(self) -> np.ndarray:
        """Tip 1 minus tip 2 (k, 2) [m]: the shaped system."""
        return self.tip[:, :2] - self.tip[:, 2:]

    def _keep(self, transient: float, until: Optional[float] = None) -> np.ndarray:
        keep = self.t >= transient
        if until is not None:
            keep &= self.t <= until
        if self.dropped:  # a dropped object's grasp is scored up to the drop only
            keep &= self.t < self.drop_time
        return keep

    def rmse_locked(self, transient: float = 0.0) -> np.ndarray:
        """RMSE per axis (x, y) of the locked system against x_L [m]."""
        k = self._keep(transient)
        return np.sqrt(np.mean((self.locked[k] - self.reference["xL"][k]) ** 2, axis=0))

    def rmse_shaped(self, transient: float = 0.0) -> np.ndarray:
        """RMSE per axis (x, y) of the shaped system against x_E [m]."""
        k = self._keep(transient)
        return np.sqrt(np.mean((self.shaped[k] - self.reference["xE"][k]) ** 2, axis=0))

    @property
    def object_error(self) -> np.ndarray:
        """Object pose error (k, 3): centre - x_L [m], and angle - the reference tilt of the line
        between the tips [rad], relative to their values at t = 0 (the object starts aligned
        with the tips)."""
        xe = self.reference["xE"]
        tilt = np.arctan2(xe[:, 1], xe[:, 0])
        angle = (self.object[:, 2] - self.object[0, 2]) - (tilt - tilt[0])
        return np.column_stack([self.object[:, :2] - self.reference["xL"], angle])

    def rmse_object(self, transient: float = 0.0) -> np.ndarray:
        """RMSE of the object's x, y [m] and angle [rad] against the reference."""
        k = self._keep(transient)
        return np.sqrt(np.mean(self.object_error[k] ** 2, axis=0))


def start_squeeze(controller, reference: GraspReference, gravity: float = 9.81) -> float:
    """The squeeze per pad [N] a grasp already made starts with: the spring's K_s |x_E(0)|, or
    under the grip-force law its target at t = 0 (the told mass's prior and the disturbance
    reserve, aim x margin x need, clipped: docs/control.md, "A grip-force law")."""
    g = controller.gains if hasattr(controller, "gains") else {}
    if not g.get("regulate_squeeze", False):
        return g.get("gripping_stiffness", 0.0) * float(np.linalg.norm(reference.at(0.0)["xE"]))
    a = float(np.linalg.norm(reference.at(0.0)["ddxL"]))
    need = (g["object_mass"] * (gravity + a) + g["disturbance_max"]) / (2.0 * g["friction_min"])
    return float(np.clip(g["grip_aim"] * g["grip_margin"] * need, g["grip_force_min"], g["grip_force_max"]))


def simulate(rig, controller, reference: GraspReference, duration: float, *,
             q0: Optional[Sequence[float]] = None, p0: Optional[Sequence[float]] = None) -> GraspResult:
    """Run a gripper controller on a GripperRig from rest at q0 (4 angles [rad]), the chambers at
    p0 (4 pressures [bar]; None: vented). Default (neither given): the grasp already made at the
    reference's start, :func:`start_state` with the rig's fingers and :func:`start_squeeze`. The object starts at rest between the tips.
    A controller whose gains enable the grasp sequence makes its own grasp: by default the
    fingers start open (``start_width``) at rest around the object, which rests on the rig's
    support (docs/control.md, "Made, held, placed")."""
    if not isinstance(reference, GraspReference):
        raise TypeError(f"a gripper controller follows a softgrip.hands.grasp.GraspReference (x_L, x_E), "
                        f"not a {type(reference).__name__}")
    cfg = rig.config
    if getattr(controller, "gains", {}).get("sequence", {}).get("enabled", False) and cfg["object_enabled"] \
            and not cfg["support"]["enabled"]:
        raise ValueError("a grasp sequence makes its grasp on an object that rests on a support: build the "
                         "GripperRig with config={'support': {'enabled': True}}")
    if q0 is None:
        q0, p_start = _default_start(rig, controller, reference)
        p0 = p_start if p0 is None else p0
    d = _core.simulate_grasp(rig, controller, reference, float(duration), np.asarray(q0, dtype=float),
                             None if p0 is None else np.asarray(p0, dtype=float))
    return GraspResult.from_record(Record.from_run(d, source=f"grasp.simulate({d['controller']})"))


def _default_start(rig, controller, reference: GraspReference) -> tuple[np.ndarray, np.ndarray]:
    """(q0, p0): the grasp already made at the reference's start, or, under a sequence, the
    fingers open around the object on its support, held there at rest."""
    cfg = rig.config
    p_max = min(cfg["finger1"]["p_max"], cfg["finger2"]["p_max"])
    sequence = getattr(controller, "gains", {}).get("sequence", {})
    if not sequence.get("enabled", False):
        return start_state(rig.finger_model(0), rig.finger_model(1), reference, p_max, cfg["base_separation"],
                           squeeze=start_squeeze(controller, reference) if cfg["object_enabled"] else 0.0)
    f1, f2 = rig.finger_model(0), rig.finger_model(1)
    q0 = start_angles(f1, f2, reference, p_max, cfg["base_separation"], width=sequence["start_width"])
    return q0, grasp_pressures(f1, f2, q0, reference, 0.0, p_max)
