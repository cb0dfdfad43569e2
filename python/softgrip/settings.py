"""The settings tables declared once in C++ (core/settings.hpp; the virtual rig's in
plant/virtual_rig_config.hpp), as Python sees them: what ``softgrip.study`` takes its rig keys
from and what ``scripts/gen_settings_docs.py`` writes docs' key tables from.

Each :class:`Setting` is one dotted key (``camera.rate``) with its kind, unit, default (the
struct's), bounds and one line of doc; :func:`tables` names every exported table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

__all__ = ["Setting", "Group", "SettingsTable", "rig_settings", "gripper_settings", "controller_settings",
           "tables"]


@dataclass(frozen=True)
class Setting:
    name: str
    kind: str  # number, integer, unsigned, bool, choice, vec2, vector, vec2_list
    unit: str
    default: Any
    lo: float
    hi: float
    lo_open: bool
    hi_open: bool
    requirement: str  # "> 0 bar", "an integer in [1, 4]"; "" for bool and choice
    doc: str
    choices: tuple[str, ...]
    per_segment: bool
    none_means_never: bool  # None (the default "never") is a value
    infinity_ok: bool = False  # +inf is a value ("none": no rate limit)
    file_key: str = ""  # a config file's spelling of the leaf ("valve_lag_ms"), "" : the name
    file_unit: str = ""
    file_scale: float = 1.0  # stored = written * file_scale
    host_sets: str = ""  # set by the host (the rig), not by a file: why

    @property
    def numeric(self) -> bool:
        return self.kind in ("number", "integer", "unsigned")

    def contains(self, v: float) -> bool:
        """v within the bounds (an integer kind: and integral)."""
        if self.none_means_never and v is None:
            return True
        if self.infinity_ok and v == math.inf:
            return True
        if not math.isfinite(v):
            return False
        if self.kind in ("integer", "unsigned") and v != math.floor(v):
            return False
        above = v > self.lo if self.lo_open else v >= self.lo
        below = v < self.hi if self.hi_open else v <= self.hi
        return above and below


@dataclass(frozen=True)
class Group:
    name: str
    doc: str
    enabled_when_given: bool
    documented_elsewhere: bool  # its keys are another table's (a gripper's finger1: the rig's)


@dataclass(frozen=True)
class SettingsTable:
    name: str
    fields: tuple[Setting, ...]
    groups: tuple[Group, ...]

    def __getitem__(self, name: str) -> Setting:
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(name)

    def names(self) -> list[str]:
        return [f.name for f in self.fields]

    def group(self, name: str) -> Optional[Group]:
        return next((g for g in self.groups if g.name == name), None)

    def in_group(self, group: str) -> list[Setting]:
        """The fields of one group ("object"), by their names in it ("mass")."""
        return [f for f in self.fields if f.name.rpartition(".")[0] == group]


def _table(name: str, raw: dict) -> SettingsTable:
    fields = tuple(Setting(**{**f, "choices": tuple(f["choices"])}) for f in raw["fields"])
    return SettingsTable(name, fields, tuple(Group(**g) for g in raw["groups"]))


def rig_settings() -> SettingsTable:
    """The virtual rig's settings (VirtualRig(config=...), softgrip-virtual-rig's [virtual_rig])."""
    from . import _core

    return _table("virtual_rig", _core.rig_settings())


def gripper_settings() -> SettingsTable:
    """The two-finger gripper's settings (GripperRig(config=...)): finger1/finger2 (each the
    virtual rig's keys), base_separation, object_enabled, object.*, contact.*."""
    from . import _core

    return _table("gripper", _core.gripper_settings())


def controller_settings(form: str = "dict") -> dict[str, SettingsTable]:
    """The controllers' gains tables (control/controller_settings.hpp) by the registry's gains
    name (``softgrip.finger.control.CONTROLLER_NAMES[i]["gains"]``: pid, adaptive, constant,
    cartesian_adaptive, cartesian_fl, shaped_locked). ``form``: "dict", the keys the Python
    controllers take; "file", softgrip-rig's TOML spelling (``valve_lag_ms``), where a
    field's ``file_scale`` turns the file's number into the dict's."""
    from . import _core

    if form not in ("dict", "file"):
        raise ValueError(f"form {form!r}: expected 'dict' or 'file'")
    return {name: _table(name, both[form]) for name, both in _core.controller_settings().items()}


#: The rig config table each controller's gains are written in (docs/rig.md).
RIG_GAINS_TABLE = {"shaped_locked": "gripper.shaped_locked"}


def tables() -> dict[str, SettingsTable]:
    """Every exported settings table by name (the docs generator writes one key table each):
    the virtual rig's and gripper's, and each controller's gains as softgrip-rig's TOML
    spells them, under the rig table's name (``controller.pid``, ``gripper.shaped_locked``)."""
    out = {"virtual_rig": rig_settings(), "gripper": gripper_settings()}
    for name, t in controller_settings("file").items():
        out[RIG_GAINS_TABLE.get(name, "controller." + name)] = t
    return out
