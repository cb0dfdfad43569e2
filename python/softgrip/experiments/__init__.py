"""The thesis experiments, one module per chapter, run by ``softgrip reproduce``.

A chapter module ``softgrip.experiments.chapterN`` provides

- ``TITLE``: str, the chapter's title;
- ``run(out: pathlib.Path, *, quick: bool = False, progress=None) -> ChapterReport``: runs the
  chapter's experiments on the virtual rig, writes its figures (PNG) and tables (CSV) into
  ``out`` and returns a :class:`~softgrip.experiments.report.ChapterReport`. ``progress`` is
  a callable ``progress(done: float, total: float, label: str)`` or None.

``CHAPTERS`` maps chapter numbers to module names; a chapter whose module is missing is
reported as not available rather than failing the whole reproduction.
"""

from __future__ import annotations

import importlib
from types import ModuleType

CHAPTERS: dict[int, str] = {
    4: "softgrip.experiments.chapter4",
    5: "softgrip.experiments.chapter5",
    6: "softgrip.experiments.chapter6",
    7: "softgrip.experiments.chapter7",
}


def load_chapter(number: int) -> ModuleType | None:
    """The module of a chapter, or None when that chapter is not implemented yet."""
    name = CHAPTERS.get(number)
    if name is None:
        raise ValueError(f"chapter {number}: no such thesis chapter; expected one of {sorted(CHAPTERS)}")
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name == name:
            return None
        raise
