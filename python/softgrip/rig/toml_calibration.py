"""rig.toml's calibration tables: read them, and write a copy with new ones (docs/calibration.md).

A rig log's ``q_i`` and ``p_i`` are the counts turned into units by the calibration the rig ran
with (``q = (counts - offset_counts) * rad_per_count``, docs/rig.md). A calibration found in
those units composes with it into new constants for the same counts:
``reading = offset + scale q_true`` gives ``offset_counts' = offset_counts + offset /
rad_per_count`` and ``rad_per_count' = rad_per_count / scale``; the pressure the same with
``scale = 1``. The copy changes those numbers of the first ``n`` ``[[segment]]`` tables (inline
``flex = { ... }`` or ``[segment.flex]`` tables) and nothing else, and is read back with
``tomllib`` to check that every other key kept its value.
"""

from __future__ import annotations

import re
from pathlib import Path

try:
    import tomllib
except ImportError:  # Python < 3.11: the same parser as a package
    import tomli as tomllib

__all__ = ["read_segments", "new_constants", "updated_config", "snippet"]

_NUMBER = r"[-+]?(?:\d[\d_]*\.?[\d_]*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf|nan)"


def read_segments(path) -> list:
    """The ``[[segment]]`` tables of a rig.toml (each a dict), refusing a file without them."""
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: {exc}") from None
    segs = data.get("segment")
    if not isinstance(segs, list) or not segs:
        raise ValueError(f"{path}: no [[segment]] tables (docs/rig.md)")
    for i, s in enumerate(segs):
        for table, unit in (("flex", "rad"), ("pressure", "bar")):
            for key in ("offset_counts", f"{unit}_per_count"):
                if not isinstance(s.get(table, {}).get(key), (int, float)):
                    raise ValueError(f"{path}: segment[{i + 1}].{table}.{key}: missing or not a number")
    return segs


def new_constants(segments: list, cal) -> list:
    """Per segment {'flex': {offset_counts, rad_per_count}, 'pressure': {offset_counts,
    bar_per_count}} of the calibration ``cal`` (its offsets as of the log's end)."""
    if len(segments) < len(cal.flex):
        raise ValueError(f"the config has {len(segments)} [[segment]] tables, the calibration {len(cal.flex)} channels")
    out = []
    for s, f, p in zip(segments, cal.flex, cal.pressure):
        rpc, bpc = s["flex"]["rad_per_count"], s["pressure"]["bar_per_count"]
        offset_now = f.offset + f.drift * cal.t_end
        out.append({"flex": {"offset_counts": s["flex"]["offset_counts"] + offset_now / rpc,
                             "rad_per_count": rpc / f.scale},
                    "pressure": {"offset_counts": s["pressure"]["offset_counts"] + p.offset / bpc,
                                 "bar_per_count": bpc}})
    return out


def _replace_key(line: str, key: str, value: float) -> tuple:
    pat = re.compile(rf"(\b{key}\s*=\s*){_NUMBER}")
    new, count = pat.subn(lambda m: m.group(1) + repr(float(value)), line, count=1)
    return new, count


def updated_config(text: str, constants: list, where: str = "config") -> str:
    """``text`` (a rig.toml) with the calibration numbers of its first segments replaced."""
    lines = text.splitlines(keepends=True)
    count, inside, table, done = -1, False, "", set()   # [[segment]] tables seen, in one now
    header = re.compile(r"^\s*(\[\[?)\s*([A-Za-z0-9_.\" ]+?)\s*\]\]?")
    for j, line in enumerate(lines):
        m = header.match(line)
        if m:
            name = m.group(2).replace(" ", "")
            if m.group(1) == "[[" and name == "segment":
                count, inside, table = count + 1, True, ""
            elif name in ("segment.flex", "segment.pressure"):
                table = name.split(".")[1]
            else:
                inside, table = inside and name.startswith("segment."), ""
            continue
        seg = count
        if not (inside and 0 <= seg < len(constants)):
            continue
        inline = re.match(r"^\s*(flex|pressure)\s*=\s*\{", line)
        which = inline.group(1) if inline else table
        if not which:
            continue
        for key, value in constants[seg][which].items():
            lines[j], replaced = _replace_key(lines[j], key, value)
            if replaced:
                done.add((seg, which, key))
    missing = [f"segment[{s + 1}].{w}.{k}" for s, c in enumerate(constants) for w in c for k in c[w]
               if (s, w, k) not in done]
    if missing:
        raise ValueError(f"{where}: could not find {', '.join(missing)} to replace (write them as numbers)")
    out = "".join(lines)
    _check_only_calibration_changed(text, out, constants, where)
    return out


def _check_only_calibration_changed(old: str, new: str, constants: list, where: str) -> None:
    a, b = tomllib.loads(old), tomllib.loads(new)
    for s, c in enumerate(constants):
        for w, kv in c.items():
            for k, v in kv.items():
                if b["segment"][s][w][k] != float(v):
                    raise ValueError(f"{where}: segment[{s + 1}].{w}.{k} did not take its new value")
                a["segment"][s][w][k] = b["segment"][s][w][k]
    if a != b:
        raise ValueError(f"{where}: rewriting the calibration changed other keys; edit the file by hand")


def snippet(segments: list, constants: list, source: str) -> str:
    """The new tables as lines to paste into each ``[[segment]]`` (other keys of the tables kept)."""
    out = [f"# softgrip calibrate {source}: paste into each [[segment]] (its other keys unchanged)"]
    for s, c in zip(segments, constants):
        out.append(f"# segment {s.get('name', '')!s}")
        for w in ("flex", "pressure"):
            kv = dict(s[w])
            kv.update(c[w])
            out.append(f"{w} = {{ " + ", ".join(f"{k} = {_toml(v)}" for k, v in kv.items()) + " }")
    return "\n".join(out) + "\n"


def _toml(v) -> str:
    return repr(float(v)) if isinstance(v, (int, float)) and not isinstance(v, bool) else repr(v)
