"""A study spec (TOML): what ``softgrip sweep`` / ``softgrip tune`` run (docs/sweep.md).

Parsed with tomllib; ``[study] kind`` picks the kind's tables (:data:`softgrip.study.kinds.KINDS`),
every key is checked against the parameters that exist (the finger's, the virtual rig's
settings table :func:`softgrip.settings.rig_settings`, the controllers' gains tables) and an
unknown key or distribution is refused as ``FILE:LINE: key: message``.
"""

from __future__ import annotations

from pathlib import Path

from .kinds import KINDS
from .spec_tables import CONTROLLER_KEYS, REFERENCES, TUNABLE, Parameter, SpecError, Study, read_toml

__all__ = ["SpecError", "Study", "Parameter", "load_spec", "parse_spec", "CONTROLLER_KEYS",
           "REFERENCES", "TUNABLE"]


def parse_spec(text: str, source: str = "<spec>") -> Study:
    """A :class:`Study` from the spec's TOML text; SpecError names the file, line and key."""
    doc, c = read_toml(text, source)
    kind = doc.get("study", {}).get("kind", "finger")
    if kind not in KINDS:
        c.fail("study.kind", f"unknown study kind {kind!r}; expected one of {list(KINDS)}")
    return KINDS[kind].parse(c, doc, source, text)


def load_spec(path) -> Study:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise SpecError(f"{path}: {exc.strerror}") from None
    return parse_spec(text, str(path))
