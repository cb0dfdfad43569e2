"""The module paths softgrip had before its package was split by domain, still importable.

``import softgrip.grasp_capacity`` or ``from softgrip.plotting_grasp import plot_systems``
gives the module at its new path (the same object, ``softgrip.hands.capacity``) and a
DeprecationWarning naming that path. One meta-path finder serves the whole table, so an old
path can only mean the module the table names. ``softgrip.finger`` is not in it: that name is
now the finger's package, which still offers ``Finger``.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import types
import warnings

__all__ = ["MOVED", "install"]

#: old path -> new path, both under ``softgrip.``
MOVED: dict[str, str] = {
    "calibration": "finger.calibration",
    "cartesian": "tip.control",
    "cartesian_numbers": "experiments.chapter6_load",
    "chain_shape": "finger.chain_shape",
    "compliance": "finger.compliance",
    "control": "finger.control",
    "dataframe": "rig.dataframe",
    "excitation": "finger.excitation",
    "grasp": "hands.grasp",
    "grasp_capacity": "hands.capacity",
    "grasp_control": "hands.shaped_locked",
    "grasp_workspace": "hands.workspace",
    "gripper": "hands.gripper",
    "hand": "hands.hand",
    "identification": "finger.identification",
    "inverse_kinematics": "tip.inverse_kinematics",
    "live_feed": "rig.live_feed",
    "live_view": "rig.live_view",
    "mcap_log": "rig.mcap_log",
    "plotting": "plot.finger",
    "plotting_cartesian": "plot.tip",
    "plotting_grasp": "plot.grasp",
    "protocol": "rig.protocol",
    "record": "rig.record",
    "record_channels": "rig.channels",
    "record_events": "rig.events",
    "record_v0": "rig.record_v0",
    "record_views": "rig.views",
    "references": "finger.references",
    "reproduce": "experiments.reproduce",
    "residual_checks": "finger.residual_checks",
    "rig_mcap": "rig.mcap_wrapper",
    "rig_toml_calibration": "rig.toml_calibration",
    "riglog": "rig.log",
    "sandwich": "finger.sandwich",
    "sensor": "finger.sensor",
    "simulate": "finger.simulate",
    "slip": "hands.slip",
    "sweep": "study",
    "sweep.distributions": "study.distributions",
    "sweep.gains": "study.gains",
    "sweep.grasp_report": "study.grasp_report",
    "sweep.grasp_run": "study.grasp_run",
    "sweep.grasp_spec": "study.grasp_spec",
    "sweep.interrupt": "study.interrupt",
    "sweep.report": "study.report",
    "sweep.results": "study.results",
    "sweep.results_frame": "study.results_frame",
    "sweep.run": "study.run",
    "sweep.runner": "study.runner",
    "sweep.spec": "study.spec",
    "sweep.tune": "study.tune",
    "sweep.worst_logs": "study.worst_logs",
    "tip_reach": "tip.reach",
    "tip_step": "tip.step",
    "tip_stream": "rig.tip_stream",
    "uncertainty": "study.uncertainty",
    "validation": "finger.validation",
    "workspace": "tip.workspace",
}


def _caller_level() -> int:
    """The stack level of the import statement, above the import machinery's frames."""
    level, frame = 2, sys._getframe(2)
    while frame is not None and frame.f_code.co_filename.startswith("<frozen importlib"):
        frame, level = frame.f_back, level + 1
    return level


class _Alias(importlib.abc.Loader):
    def __init__(self, new: str):
        self.new = new

    def create_module(self, spec):
        warnings.warn(f"{spec.name} moved to {self.new}; import {self.new}", DeprecationWarning,
                      stacklevel=_caller_level())
        module = importlib.import_module(self.new)
        self.spec = module.__spec__
        return module

    def exec_module(self, module) -> None:
        module.__spec__ = self.spec  # the import machinery set the alias's spec on the real module


class _OldPaths(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if not fullname.startswith("softgrip.") or fullname[9:] not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, _Alias("softgrip." + MOVED[fullname[9:]]))


class _Package(types.ModuleType):
    """softgrip itself: importing an old path binds the module to its old name on the package,
    which must not replace a name the package exports (``softgrip.simulate`` is the function,
    the old ``softgrip.simulate`` module is ``softgrip.finger.simulate``)."""

    def __setattr__(self, name, value):
        if not (isinstance(value, types.ModuleType) and name in MOVED
                and not isinstance(self.__dict__.get(name, value), types.ModuleType)):
            super().__setattr__(name, value)


def install() -> None:
    """Put the finder first on ``sys.meta_path`` (once)."""
    sys.modules["softgrip"].__class__ = _Package
    if not any(isinstance(f, _OldPaths) for f in sys.meta_path):
        sys.meta_path.insert(0, _OldPaths())
