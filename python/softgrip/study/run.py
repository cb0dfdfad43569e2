"""One run of a study, whatever its kind: the rows of run ``index`` (one per controller,
sharing its inputs: a paired comparison), from inputs drawn from the study seed and the
index alone (:func:`softgrip.study.draw.draw_inputs`).
"""

from __future__ import annotations

from typing import Any, Optional

from .draw import draw_inputs
from .finger_run import METRICS, simulate_run
from .kinds import KINDS
from .spec_tables import Study

__all__ = ["draw_inputs", "run_index", "simulate_run", "METRICS"]


def run_index(study: Study, index: int, override: Optional[dict] = None) -> list[dict[str, Any]]:
    """The rows of run ``index``: one per controller of the study, sharing its inputs (a
    paired comparison), controller-specific inputs only in that controller's row."""
    return KINDS[study.kind].rows(study, index, override)
