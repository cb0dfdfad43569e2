"""softgrip.study.results.ResultStore.finalize streams the parts one at a time; its
results.parquet and results.csv must be what the one-piece merge writes (every part read,
concatenated with schema promotion, sorted by run then the controllers' order), written here
independently with pyarrow, for parts that differ in their columns and types, gaps in the runs
(a resumed study) and parts written in any order. Parts whose runs overlap fall back to it."""

from __future__ import annotations

from unittest import mock

import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq
from hypothesis import given, settings, strategies as st

from softgrip.study.results import ResultStore

CONTROLLERS = ["adaptive", "pid"]


def one_piece(parts_dir) -> pa.Table:
    t = pa.concat_tables([pq.read_table(p) for p in sorted(parts_dir.glob("*.parquet"))],
                         promote_options="default")
    rank = pa.array([CONTROLLERS.index(c) for c in t.column("controller").to_pylist()])
    t = t.append_column("_k", rank).sort_by([("run", "ascending"), ("_k", "ascending")])
    return t.drop_columns(["_k"])


def rows_of(runs, extra_key: bool, null_rmse: bool):
    rows = []
    for r in runs:
        for c in reversed(CONTROLLERS):  # not the controllers' order: the merge sorts them
            row = {"run": r, "controller": c, "rmse": None if null_rmse else 0.01 * r + len(c)}
            if extra_key:
                row["faults"] = r % 3
            rows.append(row)
    return rows


@settings(max_examples=25, deadline=None)
@given(sizes=st.lists(st.integers(1, 6), min_size=1, max_size=8), gaps=st.data(), order=st.randoms())
def test_the_streamed_merge_is_the_one_piece_merge(tmp_path_factory, sizes, gaps, order):
    out = tmp_path_factory.mktemp("study")
    store = ResultStore(out, "spec")
    batches, run = [], 0
    for size in sizes:
        run += gaps.draw(st.integers(0, 3))  # runs done before a resume
        batches.append(list(range(run, run + size)))
        run += size
    order.shuffle(batches)  # parts arrive as their tasks finish
    for k, b in enumerate(batches):
        store.write_part(rows_of(b, extra_key=k % 2 == 1, null_rmse=k % 3 == 2), f"runs-{b[0]:09d}")
    expected = one_piece(store.parts)
    with mock.patch.object(ResultStore, "table", side_effect=AssertionError("read whole, not streamed")):
        got = store.finalize(CONTROLLERS)
    assert got.equals(expected)
    assert pq.read_table(out / "results.parquet").equals(expected)
    written = out / "expected.csv"
    pacsv.write_csv(expected, written)
    assert (out / "results.csv").read_bytes() == written.read_bytes()


def test_parts_whose_runs_overlap_are_merged_by_the_whole_sort(tmp_path):
    store = ResultStore(tmp_path, "spec")
    store.write_part(rows_of([0, 5], False, False), "runs-000000000")
    store.write_part(rows_of([3], False, False), "runs-000000003")  # 3 lies inside the first part's range
    got = store.finalize(CONTROLLERS)
    assert got.column("run").to_pylist() == [0, 0, 3, 3, 5, 5]
    assert got.column("controller").to_pylist() == CONTROLLERS * 3
    assert pq.read_table(tmp_path / "results.parquet").equals(got)


def test_no_parts_give_an_empty_table_with_run_and_controller(tmp_path):
    got = ResultStore(tmp_path, "spec").finalize(CONTROLLERS)
    assert got.num_rows == 0 and got.column_names == ["run", "controller"]
