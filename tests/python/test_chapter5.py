"""softgrip reproduce chapter 5: the report, its table and figures."""

import csv

import numpy as np

from softgrip.experiments import chapter5, load_chapter


def test_chapter5_writes_rmse_table_figures_and_passes_its_checks(tmp_path):
    assert load_chapter(5) is chapter5
    calls = []
    report = chapter5.run(tmp_path, quick=True, progress=lambda d, t, s: calls.append((d, t)))
    assert report.chapter == 5
    assert calls[-1][0] == calls[-1][1]
    with report.tables["rmse"].open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 8
    thesis_rows = [r for r in rows if r["thesis_protocol"] == "True"]
    assert len(thesis_rows) == 4
    for r in thesis_rows:
        rmse = np.array([float(r["rmse_seg1"]), float(r["rmse_seg2"])])
        thesis = np.array([float(r["thesis_seg1"]), float(r["thesis_seg2"])])
        assert np.all(rmse < 4 * thesis), r  # same order as the real rig
    assert all(p.exists() and p.stat().st_size > 0 for p in report.figures)
    assert report.checks["no controller faults"]
    assert report.checks["commands within [0, p_max] and finite"]
    assert report.checks["adaptive beats PID, constrained, adaptive reference"]
    assert report.checks["adaptive beats PID, constrained, pid reference"]
    assert "Table 4.3" in report.markdown or "thesis" in report.markdown
