"""Controller gains as a TOML fragment that softgrip-rig's config accepts (its
``[controller]`` and ``[controller.<name>]`` tables, docs/rig.md) and that Python reads back
for :func:`softgrip.simulate_closed_loop` (:func:`load_gains`, :func:`controller_from_gains`).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any, Iterable

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["RIG_GAIN_KEYS", "write_gains", "load_gains", "controller_from_gains"]

from ..settings import controller_settings

_DICT = controller_settings("dict")  # the gains tables, declared once in C++
_FILE = controller_settings("file")
#: Keys of a table the rig config reads that are not gains fields (the preset's name).
_TABLE_KEYS = {"adaptive": ("preset",), "pid": ()}

#: The keys (Python's spelling) of softgrip-rig's [controller.<name>] tables: the gains
#: table's fields but those the rig sets itself (p_max, rate_limit), and the preset.
RIG_GAIN_KEYS: dict[str, tuple[str, ...]] = {
    name: _TABLE_KEYS[name] + tuple(f.name for f in _DICT[name].fields if not f.host_sets)
    for name in _TABLE_KEYS
}


def _scaled(v: Any, k: float) -> Any:
    if isinstance(v, bool) or isinstance(v, str):
        return v
    if isinstance(v, (list, tuple)):
        return [_scaled(x, k) for x in v]
    return float(v) * k if k != 1.0 else v


def _file_key(controller: str, key: str) -> tuple[str, float]:
    """The rig file's spelling of a dict key and the factor file = dict * factor."""
    if key in _TABLE_KEYS[controller]:
        return key, 1.0
    f = _DICT[controller][key]
    return (f.file_key or f.name), 1.0 / f.file_scale


def _dict_key(controller: str, key: str) -> tuple[str, float]:
    """The dict key of a rig file's key and the factor dict = file * factor; KeyError if none."""
    if key in _TABLE_KEYS[controller]:
        return key, 1.0
    i = _FILE[controller].names().index(key)  # ValueError: unknown
    f = _DICT[controller].fields[i]
    if f.host_sets:
        raise ValueError(key)
    return f.name, f.file_scale


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    x = float(v)
    if not math.isfinite(x):
        raise ValueError(f"gain {v!r}: not finite")
    return repr(x)


def write_gains(path, controller: str, gains: dict[str, Any], comments: Iterable[str] = ()) -> Path:
    """Write ``gains`` of ``controller`` ("adaptive" or "pid") as the rig config's tables;
    paste them over a rig.toml's [controller] tables, or read them with :func:`load_gains`."""
    if controller not in RIG_GAIN_KEYS:
        raise ValueError(f"controller {controller!r}: expected one of {sorted(RIG_GAIN_KEYS)}")
    bad = sorted(set(gains) - set(RIG_GAIN_KEYS[controller]))
    if bad:
        raise ValueError(f"gains {bad}: softgrip-rig's [controller.{controller}] accepts {list(RIG_GAIN_KEYS[controller])}")
    lines = [f"# {c}" for c in comments]
    lines += ["[controller]", f'name = "{controller}"', "", f"[controller.{controller}]"]
    for k, v in gains.items():
        key, factor = _file_key(controller, k)
        lines.append(f"{key} = {_toml_value(_scaled(v, factor))}")
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


def load_gains(path) -> tuple[str, dict[str, Any]]:
    """(controller name, gains) from a gains file or a whole rig config; keys other than the
    rig's controller gains are refused with their name."""
    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ValueError(f"{path}: {exc}") from None
    ctl = doc.get("controller")
    if not isinstance(ctl, dict) or "name" not in ctl:
        raise ValueError(f"{path}: no [controller] table with a name")
    name = {"adaptive_sliding": "adaptive"}.get(ctl["name"], ctl["name"])
    if name not in RIG_GAIN_KEYS:
        raise ValueError(f"{path}: controller.name {ctl['name']!r}: expected one of {sorted(RIG_GAIN_KEYS)}")
    gains, bad = {}, []
    for k, v in dict(ctl.get(name, {})).items():
        try:
            key, factor = _dict_key(name, k)
        except ValueError:
            bad.append(k)
            continue
        gains[key] = _scaled(v, factor)
    if bad:
        raise ValueError(f"{path}: controller.{name}: unknown key(s) {sorted(bad)}")
    return name, gains


def controller_from_gains(path, estimate, **extra):
    """The controller of a gains file for ``estimate`` (a Finger), e.g. for
    ``simulate_closed_loop``; ``extra`` (p_max, rate_limit, ...) is passed on."""
    from ..finger import control

    name, gains = load_gains(path)
    if name == "adaptive":
        return control.AdaptiveSlidingController(estimate, **gains, **extra)
    return control.PidController(estimate, **gains, **extra)
