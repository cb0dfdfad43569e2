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

#: The keys of softgrip-rig's [controller.<name>] tables (apps/rig_config.cpp).
RIG_GAIN_KEYS: dict[str, tuple[str, ...]] = {
    "adaptive": ("Kv", "Kp", "Lambda", "preset", "Ld", "s_dead_zone", "leakage", "estimate_force",
                 "force_gain"),
    "pid": ("kp", "ki", "kd"),
}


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
    lines += [f"{k} = {_toml_value(v)}" for k, v in gains.items()]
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
    gains = dict(ctl.get(name, {}))
    bad = sorted(set(gains) - set(RIG_GAIN_KEYS[name]))
    if bad:
        raise ValueError(f"{path}: controller.{name}: unknown key(s) {bad}")
    return name, gains


def controller_from_gains(path, estimate, **extra):
    """The controller of a gains file for ``estimate`` (a Finger), e.g. for
    ``simulate_closed_loop``; ``extra`` (p_max, rate_limit, ...) is passed on."""
    from .. import control

    name, gains = load_gains(path)
    if name == "adaptive":
        return control.AdaptiveSlidingController(estimate, **gains, **extra)
    return control.PidController(estimate, **gains, **extra)
