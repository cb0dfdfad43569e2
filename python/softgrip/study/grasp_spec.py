"""The tables of a grasp study (``[study] kind = "grasp"``, docs/sweep.md "Grasp studies"):
two fingers holding an object, thesis chapter 7, under the shaped-locked controller.

Tables: ``[finger]`` (both fingers) and ``[finger1]``/``[finger2]`` (one each, over
``[finger]``), the same for ``[rig]``/``[rig1]``/``[rig2]`` (VirtualRig keys per finger),
``[object]``, ``[contact]``, ``[estimate]`` (both controllers' finger models) and
``[controller.shaped-locked]``. Unknown keys are refused as ``FILE:LINE: key: message``.
"""

from __future__ import annotations

from .spec_tables import (ESTIMATE_KEYS, FINGER_KEYS, Parameter, Study, _check_bounds, _check_types, _Checker, _param,
                   check_run_counts, controller_parameters, rig_parameters)

__all__ = ["parse_grasp", "GRASP_CONTROLLERS", "GRASP_REFERENCES", "OBJECT_KEYS", "CONTACT_KEYS"]

GRASP_STUDY_KEYS = {"kind": str, "runs": int, "seed": int, "duration": float, "transient": float,
                    "reference": (str, dict), "controllers": list, "batch": int, "plant": str,
                    "worst_logs": int}
GRASP_REFERENCES = ("thesis_grasp",)
#: softgrip.hands.grasp.sinusoid_reference's arguments: (x, y) pairs each [m, m, rad/s, rad, m]
SINUSOID_KEYS = ("locked_centre", "locked_amplitude", "omega", "phase", "shaped")
PLANTS = ("ideal", "virtual")


def _gripper_keys(group: str) -> tuple[str, ...]:
    """The keys of one table of the gripper's settings (plant/grasped_object.hpp), declared once."""
    from ..settings import gripper_settings

    return tuple(f.name.rpartition(".")[2] for f in gripper_settings().in_group(group))


OBJECT_KEYS = _gripper_keys("object")
CONTACT_KEYS = _gripper_keys("contact")
TABLES = ("study", "finger", "finger1", "finger2", "rig", "rig1", "rig2", "object", "contact", "estimate",
          "controller")


def _controller_keys() -> tuple[str, ...]:
    from ..settings import controller_settings  # the gains table, declared once in C++

    return ("preset", *sorted(controller_settings("dict")["shaped_locked"].names()))


#: Controllers of a grasp study and the keyword arguments a spec may set or draw.
GRASP_CONTROLLERS = {"shaped-locked": _controller_keys()}


def _grasp_study(c: _Checker, t: dict) -> dict:
    _check_types(c, t, GRASP_STUDY_KEYS)
    out = dict(kind="grasp", runs=t.get("runs", 100), seed=t.get("seed", 1),
               duration=float(t.get("duration", 10.0)), transient=float(t.get("transient", 0.0)),
               fail_rmse=float("nan"), reference=t.get("reference", "thesis_grasp"),
               controllers=t.get("controllers", ["shaped-locked"]), q0=None, batch=t.get("batch", 0),
               plant=t.get("plant", "virtual"), worst_logs=t.get("worst_logs", 0), rigs=("rig1", "rig2"))
    check_run_counts(c, out)
    if out["plant"] not in PLANTS:
        c.fail("study.plant", f"unknown plant {out['plant']!r}; expected one of {list(PLANTS)}")
    names = out["controllers"]
    if not names or len(set(names)) != len(names) or any(n not in GRASP_CONTROLLERS for n in names):
        c.fail("study.controllers", f"a grasp study runs distinct controllers of {sorted(GRASP_CONTROLLERS)}, "
                                    f"got {names!r}")
    ref = out["reference"]
    if isinstance(ref, str) and ref not in GRASP_REFERENCES:
        c.fail("study.reference", f"unknown grasp reference {ref!r}; expected one of {list(GRASP_REFERENCES)} "
                                  f"or a table {{ {', '.join(SINUSOID_KEYS)} }}")
    if isinstance(ref, dict):
        c.unknown(ref, "study.reference", SINUSOID_KEYS)
        for k in ("locked_centre", "locked_amplitude"):
            if k not in ref:
                c.fail("study.reference", f"sinusoid: missing {k}")
        for k, v in ref.items():
            if not (isinstance(v, list) and len(v) == 2
                    and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)):
                c.fail(f"study.reference.{k}", f"expected two numbers [x, y], got {v!r}")
    return out


def _table(c: _Checker, doc: dict, name: str) -> dict:
    t = doc.get(name, {})
    if not isinstance(t, dict):
        c.fail(name, "expected a table")
    return t


def _grasp_parameters(c: _Checker, doc: dict, controllers: list[str]) -> list[Parameter]:
    params: list[Parameter] = []
    for group in ("finger", "finger1", "finger2"):
        t = _table(c, doc, group)
        c.unknown(t, group, FINGER_KEYS)
        params += [_param(c, group, k, v, True) for k, v in t.items()]
    for group in ("rig", "rig1", "rig2"):
        params += rig_parameters(c, group, _table(c, doc, group))
    from ..settings import gripper_settings

    gripper = gripper_settings()
    for group, keys in (("object", OBJECT_KEYS), ("contact", CONTACT_KEYS), ("estimate", ESTIMATE_KEYS)):
        t = _table(c, doc, group)
        c.unknown(t, group, keys)
        for k, v in t.items():
            p = _param(c, group, k, v, False)
            if group != "estimate":  # the gripper's settings: constants checked against their bounds
                _check_bounds(c, f"{group}.{k}", gripper[f"{group}.{k}"], p.value)
            params.append(p)
    params += controller_parameters(c, _table(c, doc, "controller"), controllers, GRASP_CONTROLLERS)
    return params


def parse_grasp(c: _Checker, doc: dict, source: str, text: str) -> Study:
    """The :class:`Study` of a grasp spec (its TOML already read into ``doc``)."""
    c.unknown(doc, "", TABLES)
    study = _grasp_study(c, _table(c, doc, "study"))
    params = _grasp_parameters(c, doc, study["controllers"])
    return Study(source=source, text=text, parameters=params, tune=None, **study)
