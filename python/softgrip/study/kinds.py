"""The kinds of study (``[study] kind``, docs/sweep.md): for each, how its spec is read, one
run's rows made, its table summarised and reported, a row replayed and its worst rows found.
A new kind is one entry here; the sweep, its report, replay and worst logs look it up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from . import finger_report, finger_run, finger_spec, grasp_report, grasp_run, grasp_spec

__all__ = ["StudyKind", "KINDS"]


@dataclass(frozen=True)
class StudyKind:
    #: (checker, TOML dict, source, text) -> Study
    parse: Callable
    #: (study, index, override) -> the rows of run ``index``, one per controller
    rows: Callable
    #: (table, study, folder name) -> summary.md's text
    summary: Callable
    #: (folder, study, table) -> the summary's path (and its figure beside it)
    write_report: Callable
    #: (folder, row, stored row, study, mcap) -> (replay folder, the replayed score or scores)
    replay: Callable
    #: (rows, controller) -> the controller's row numbers, worst first
    worst_rows: Callable


KINDS: dict[str, StudyKind] = {
    "finger": StudyKind(finger_spec.parse_finger, finger_run.finger_rows, finger_report.finger_summary,
                        finger_report.write_finger_report, finger_report.replay_finger, finger_report.worst_rows),
    "grasp": StudyKind(grasp_spec.parse_grasp, grasp_run.grasp_run_rows, grasp_report.grasp_summary,
                       grasp_report.write_grasp_report, grasp_report.replay_grasp, grasp_report.worst_rows),
}
