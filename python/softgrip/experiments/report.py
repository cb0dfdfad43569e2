"""What a chapter of ``softgrip reproduce`` hands back to the report writer."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class ChapterReport:
    """One chapter's results.

    Attributes
    ----------
    chapter : int
        Thesis chapter number (4 = modelling and identification, 5 = bending-angle control...).
    title : str
    markdown : str
        The chapter's section of the report (Markdown). Figures and tables are referenced by
        file name relative to the output folder.
    tables : dict[str, Path]
        CSV files written, by table name (e.g. ``"identified_parameters"``).
    figures : list[Path]
        PNG files written.
    checks : dict[str, bool]
        Named pass/fail checks the chapter made (e.g. ``"K within 5 %"``), shown in the summary.
    """

    chapter: int
    title: str
    markdown: str
    tables: dict[str, Path] = field(default_factory=dict)
    figures: list[Path] = field(default_factory=list)
    checks: dict[str, bool] = field(default_factory=dict)
