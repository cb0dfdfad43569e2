"""``softgrip reproduce``: run the thesis chapters on the virtual rig and write one report.

Iterates the chapter registry (:mod:`softgrip.experiments`), shows a progress bar (tqdm) and
writes ``report.md`` in the output folder with a summary of every chapter's checks, each
available chapter's section (its figures and CSV tables sit beside the report) and a clear
line for every chapter that is not implemented yet or that failed.
"""

from __future__ import annotations

import datetime as _dt
import time
import traceback
from pathlib import Path
from typing import Iterable, Optional

from . import CHAPTERS, load_chapter
from ..rig.log import atomic_write_text

__all__ = ["reproduce"]


class _PlainBar:
    """The few tqdm methods _Progress uses, printing a line per 10 %."""

    def __init__(self, total: int):
        import sys

        self.total, self.n, self._shown, self._label, self._out = total, 0, -1, "", sys.stderr

    def set_postfix_str(self, label: str) -> None:
        self._label = label

    def refresh(self) -> None:
        decile = int(10 * self.n / max(self.total, 1))
        if decile != self._shown:
            self._shown = decile
            print(f"reproduce: {10 * decile:3d} % {self._label}", file=self._out, flush=True)

    def close(self) -> None:
        self.refresh()


class _Progress:
    """Maps a chapter's progress(done, total, label) onto one overall tqdm bar."""

    def __init__(self, chapters: int, enabled: bool):
        self.bar = None
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:  # tqdm is optional: plain progress lines instead
                self.bar = _PlainBar(100 * chapters)
            else:
                self.bar = tqdm(total=100 * chapters, unit="%", desc="reproduce",
                                bar_format="{l_bar}{bar}| {elapsed}<{remaining} {postfix}")
        self.base = 0

    def chapter(self, index: int, label: str) -> None:
        self.base = 100 * index
        if self.bar:
            self.bar.set_postfix_str(label)
            self.bar.n = self.base
            self.bar.refresh()

    def __call__(self, done: float, total: float, label: str = "") -> None:
        if self.bar and total > 0:
            self.bar.n = self.base + int(100 * min(max(done / total, 0.0), 1.0))
            if label:
                self.bar.set_postfix_str(label)
            self.bar.refresh()

    def close(self) -> None:
        if self.bar:
            self.bar.n = self.bar.total
            self.bar.close()


def reproduce(out: Path, chapters: Optional[Iterable[int]] = None, quick: bool = False,
              progress: bool = True) -> Path:
    """Run the chapters (default: all in the registry) into ``out``; returns report.md."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    numbers = sorted(CHAPTERS) if chapters is None else list(chapters)
    for c in numbers:
        if c not in CHAPTERS:
            raise ValueError(f"chapter {c}: no such thesis chapter; expected some of {sorted(CHAPTERS)}")
    bar = _Progress(len(numbers), progress)
    sections, summary = [], []
    try:
        for idx, number in enumerate(numbers):
            module = load_chapter(number)
            if module is None:
                bar.chapter(idx, f"chapter {number}: not implemented")
                summary.append(f"| {number} | not implemented yet | - | - |")
                sections.append(f"## Chapter {number}\n\n*Not implemented yet* "
                                f"(module `{CHAPTERS[number]}` is missing).\n")
                continue
            title = getattr(module, "TITLE", f"Chapter {number}")
            bar.chapter(idx, f"chapter {number}")
            folder = out / f"chapter{number}"
            folder.mkdir(parents=True, exist_ok=True)
            t0 = time.perf_counter()
            try:
                rep = module.run(folder, quick=quick, progress=bar)
            except Exception as exc:  # a failing chapter must not hide the others
                summary.append(f"| {number} | {title} | **failed**: {type(exc).__name__} | - |")
                sections.append(f"## Chapter {number}: {title}\n\n**Failed**: `{exc}`\n\n"
                                f"```\n{traceback.format_exc()}```\n")
                continue
            dt = time.perf_counter() - t0
            passed = sum(bool(v) for v in rep.checks.values())
            summary.append(f"| {number} | {rep.title} | {passed}/{len(rep.checks)} checks passed "
                           f"| {dt:.1f} s |")
            checks = "\n".join(f"- [{'x' if ok else ' '}] {name}" for name, ok in rep.checks.items())
            body = rep.markdown.replace("](", f"](chapter{number}/") if rep.markdown else ""
            sections.append(f"## Chapter {number}: {rep.title}\n\n{body}\n\n### Checks\n\n{checks}\n")
    finally:
        bar.close()
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = ("# softgrip: thesis reproduction on the virtual rig\n\n"
            f"Generated {stamp}{' (quick mode)' if quick else ''}. Each chapter's figures and "
            "tables are in its folder beside this report.\n\n"
            "| chapter | title | result | time |\n|---|---|---|---|\n" + "\n".join(summary) +
            "\n\n" + "\n".join(sections))
    return atomic_write_text(out / "report.md", text)
