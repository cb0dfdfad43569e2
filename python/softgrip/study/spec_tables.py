"""What every kind of study spec shares (docs/sweep.md): the :class:`Study` and its
:class:`Parameter` s, the check of keys against the parameters that exist, and the tables
several kinds read the same way (a rig table, the controller tables).

Parsed with tomllib; every key is checked against the parameters that exist (the finger's,
the virtual rig's settings table :func:`softgrip.settings.rig_settings`, the controllers'
keyword arguments)
and an unknown key or distribution is refused as ``FILE:LINE: key: message``.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field
from typing import Any, Optional, Union

from . import distributions as D

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["SpecError", "Study", "Parameter", "read_toml", "CONTROLLER_KEYS", "REFERENCES", "TUNABLE"]


class SpecError(ValueError):
    """A spec the user must fix; the message starts with ``FILE:LINE: key:``."""


def _controller_keys() -> tuple[dict, dict]:
    """The keys of each finger controller a spec may set (its gains table's, declared once in
    C++, and the preset) and those ``softgrip tune`` may search: the numeric ones
    softgrip-rig's [controller.<name>] accepts that have a default value to search around."""
    from ..settings import controller_settings
    from .gains import RIG_GAIN_KEYS

    tables = controller_settings("dict")
    keys = {"adaptive": ("preset",) + tuple(tables["adaptive"].names()), "pid": tuple(tables["pid"].names())}
    tunable = {name: tuple(f.name for f in tables[name].fields
                           if f.name in RIG_GAIN_KEYS[name] and f.kind in ("number", "vector")
                           and f.default not in ([], None))
               for name in keys}
    return keys, tunable


#: Keyword arguments of each controller (softgrip.finger.control) a spec may set or draw.
CONTROLLER_KEYS: dict[str, tuple[str, ...]]
#: Gains ``softgrip tune`` may search: those softgrip-rig's [controller.<name>] tables accept.
TUNABLE: dict[str, tuple[str, ...]]
CONTROLLER_KEYS, TUNABLE = _controller_keys()
REFERENCES = ("thesis_adaptive_free", "thesis_adaptive_constrained", "thesis_pid")
FINGER_KEYS = ("lengths", "masses", "stiffness", "damping", "alpha")
ESTIMATE_KEYS = ("scale", "masses", "stiffness", "damping", "alpha")
#: Parameter groups that are top-level tables (any other group is a controller's name).
TABLE_GROUPS = ("finger", "rig", "estimate", "finger1", "finger2", "rig1", "rig2", "object", "contact")


@dataclass(frozen=True)
class Parameter:
    """One input of a run: ``group`` (finger, rig, estimate, or a controller's name), its key
    (dotted for nested rig tables, e.g. ``obstacle.stiffness``) and a constant or a
    distribution; ``per_segment``: it has one value per segment."""
    group: str
    key: str
    value: Any
    per_segment: bool

    @property
    def column(self) -> str:
        return f"{self.group}.{self.key}"


@dataclass
class Study:
    source: str
    text: str
    runs: int
    seed: int
    duration: float
    transient: float
    fail_rmse: float
    reference: Union[str, dict]
    controllers: list[str]
    q0: Optional[list[float]]
    batch: int
    parameters: list[Parameter] = field(default_factory=list)
    tune: Optional[dict] = None
    kind: str = "finger"
    #: finger studies: a hand of this many fingers (softgrip.hands.hand), each drawn on its own
    fingers: int = 1
    #: grasp studies: the chapter-7 plant, "ideal" or "virtual" (softgrip.hands.grasp.thesis_gripper)
    plant: str = "virtual"
    #: after the sweep, replay this many worst runs per controller into replay-ROW/ with their
    #: record as log.csv and log.mcap (softgrip.study.worst_logs); 0: none
    worst_logs: int = 0
    #: the rig tables whose noise seed each run draws (``<rig>.seed``), one per plant finger
    rigs: tuple[str, ...] = ("rig",)

    @property
    def grids(self) -> list[Parameter]:
        return [p for p in self.parameters if isinstance(p.value, D.Grid)]

    @property
    def cells(self) -> int:
        return D.grid_cells([p.value for p in self.grids])

    @property
    def total_runs(self) -> int:
        return self.runs * self.cells


class _Lines:
    """Line of each key in the TOML text (tomllib keeps none): table headers and ``key =``
    lines; a key inside an inline table gets its parent's line."""

    _HEADER = re.compile(r"^\s*\[\[?\s*([^\]]+?)\s*\]\]?")
    _KEY = re.compile(r"^\s*([A-Za-z0-9_\-\"'.]+)\s*=")

    def __init__(self, text: str):
        self.lines: dict[str, int] = {}
        table = ""
        for no, line in enumerate(text.splitlines(), 1):
            if m := self._HEADER.match(line):
                table = self._norm(m.group(1))
                self.lines.setdefault(table, no)
            elif m := self._KEY.match(line):
                key = self._norm(m.group(1))
                self.lines.setdefault(f"{table}.{key}" if table else key, no)

    @staticmethod
    def _norm(key: str) -> str:
        return ".".join(part.strip().strip("\"'") for part in key.split("."))

    def of(self, dotted: str) -> int:
        parts = dotted.split(".")
        for k in range(len(parts), 0, -1):
            if (line := self.lines.get(".".join(parts[:k]))) is not None:
                return line
        return 1


class _Checker:
    def __init__(self, source: str, text: str):
        self.source, self.lines = source, _Lines(text)

    def fail(self, key: str, msg: str):
        raise SpecError(f"{self.source}:{self.lines.of(key)}: {key}: {msg}")

    def unknown(self, table: dict, prefix: str, allowed) -> None:
        for k in table:
            if k not in allowed:
                self.fail(f"{prefix}.{k}" if prefix else k,
                          f"unknown key; expected one of {sorted(allowed)}")

    def value(self, key: str, v: Any):
        """A constant or a distribution (inline table with a distribution key)."""
        if isinstance(v, dict):
            try:
                return D.parse(v)
            except ValueError as exc:
                self.fail(key, str(exc))
        return v


def _rig_table():
    from ..settings import rig_settings

    return rig_settings()


def _rig_keys() -> dict[str, Any]:
    """The virtual rig's settings (its one table, softgrip.settings.rig_settings), nested
    tables as dotted keys, with defaults; not ``seed``: a run's noise seed derives from the
    study seed and its index."""
    return {f.name: f.default for f in _rig_table().fields if f.name != "seed"}


def per_segment_rig_keys() -> tuple[str, ...]:
    """Rig settings with one value per segment (the others are scalars or fixed-size vectors)."""
    return tuple(f.name for f in _rig_table().fields if f.per_segment)


def _check_bounds(c: "_Checker", key: str, setting, value: Any) -> None:
    """A constant out of the setting's bounds is refused here, at its line, not in a run
    (a number, or each number of a list); types are the rig's to check."""
    if isinstance(value, D.Distribution) or setting.kind in ("bool", "choice", "vec2_list"):
        return
    for x in value if isinstance(value, (list, tuple)) else [value]:
        if isinstance(x, (int, float)) and not isinstance(x, bool) and not setting.contains(x):
            unit = f" {setting.unit}" if setting.unit and setting.kind != "integer" else ""
            c.fail(key, f"{x}{unit} must be {setting.requirement}")


def _flatten(table: dict, nested: set[str], keys=()) -> dict[str, Any]:
    """The rig's nested tables (obstacle, force, ...) -> dotted keys; any other table is a value
    (a distribution, checked as one). A table whose keys are all the group's (``keys``) is
    the group's even when a key is also a distribution's name (``obstacle.normal``)."""
    out = {}
    for k, v in table.items():
        ours = isinstance(v, dict) and bool(v) and all(f"{k}.{kk}" in keys for kk in v)
        if k in nested and isinstance(v, dict) and (ours or not (set(v) & set(D.KINDS))):
            out.update({f"{k}.{kk}": vv for kk, vv in v.items()})
        else:
            out[k] = v
    return out


def _check_types(c: _Checker, t: dict, keys: dict) -> None:
    """[study]: unknown keys and values of the wrong type refused."""
    c.unknown(t, "study", keys)
    for k, kind in keys.items():
        if k in t:
            v = t[k]
            ok = isinstance(v, kind) and not isinstance(v, bool)
            if kind is float:
                ok = isinstance(v, (int, float)) and not isinstance(v, bool)
            if not ok:
                c.fail(f"study.{k}", f"expected {getattr(kind, '__name__', 'a string or a table')}, got {v!r}")


def check_worst_logs(c: _Checker, n: int) -> None:
    if n < 0:
        c.fail("study.worst_logs", f"must be >= 0 (runs per controller to write as logs; 0: none), got {n}")


def check_run_counts(c: _Checker, out: dict) -> None:
    """The [study] checks every kind shares: worst_logs, runs, batch, transient within duration."""
    check_worst_logs(c, out["worst_logs"])
    if out["runs"] < 1:
        c.fail("study.runs", f"must be >= 1, got {out['runs']}")
    if out["batch"] < 0:
        c.fail("study.batch", f"must be >= 0 (0: automatic), got {out['batch']}")
    if not (0 <= out["transient"] < out["duration"]):
        c.fail("study.transient", f"must be in [0, duration = {out['duration']}) s, got {out['transient']}")


def rig_parameters(c: _Checker, group: str, table: dict) -> list[Parameter]:
    """The parameters of a rig table (``group``: rig, or rig1/rig2 of a grasp study), its
    nested tables flattened to dotted keys, each key checked against the rig's."""
    rig = _rig_table()
    rig_keys = _rig_keys()
    nested = {g.name for g in rig.groups}
    params = []
    for k, v in _flatten(table, nested, rig_keys).items():
        if k not in rig_keys:
            c.fail(f"{group}.{k}", f"unknown key; expected one of {sorted(rig_keys)}")
        p = _param(c, group, k, v, rig[k].per_segment)
        _check_bounds(c, f"{group}.{k}", rig[k], p.value)
        params.append(p)
    return params


def controller_parameters(c: _Checker, ctl: dict, controllers: list, known: dict) -> list[Parameter]:
    """The parameters of the [controller.NAME] tables: NAME one of ``known`` and of the study's
    controllers, each key one of ``known[NAME]``."""
    c.unknown(ctl, "controller", known)
    params = []
    for name, table in ctl.items():
        if not isinstance(table, dict):
            c.fail(f"controller.{name}", "expected a table")
        if name not in controllers:
            c.fail(f"controller.{name}", f"not in study.controllers {controllers}")
        groups = {k.partition(".")[0] for k in known[name] if "." in k}  # [controller.NAME.sequence]
        table = _flatten(table, groups, known[name])
        c.unknown(table, f"controller.{name}", known[name])
        params += [_param(c, name, k, v, False) for k, v in table.items()]
    return params


def _param(c: _Checker, group: str, key: str, v: Any, per_segment: bool) -> Parameter:
    where = f"{group if group in TABLE_GROUPS else 'controller.' + group}.{key}"
    value = c.value(where, v)
    if isinstance(value, D.Distribution):
        per_segment = per_segment and value.per_segment
    return Parameter(group, key, value, per_segment)


def read_toml(text: str, source: str) -> tuple[dict, _Checker]:
    """The spec's TOML as a dict and the checker that names its lines; SpecError when it is
    not TOML or has no [study] table."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{source}: {exc}") from None
    c = _Checker(source, text)
    if not isinstance(doc.get("study", {}), dict):
        c.fail("study", "expected a table [study]")
    return doc, c
