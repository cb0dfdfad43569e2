"""A study's results on disk: one Parquet part per finished task, written as it arrives
(atomically: a part is complete or absent), merged into ``results.parquet`` and
``results.csv`` (one row per run and controller, sorted by run then controller's order).

``--resume`` reads the parts to know which runs are done; a run is in at most one part
because parts are written by the client as results arrive, once per finished future, and a
resumed study only submits the runs no part holds.
"""

from __future__ import annotations

import os
from pathlib import Path

import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq

__all__ = ["ResultStore", "rows_to_table"]


def rows_to_table(rows: list[dict]) -> pa.Table:
    """Rows (dicts) -> a table with the union of their keys (a key a row lacks: null there);
    pyarrow's from_pylist would take the first row's keys only."""
    names = list(dict.fromkeys(k for r in rows for k in r))
    return pa.table({k: [r.get(k) for r in rows] for k in names})


class ResultStore:
    SPEC = "spec.toml"

    def __init__(self, out, spec_text: str, resume: bool = False):
        self.dir = Path(out)
        self.parts = self.dir / "parts"
        spec_path = self.dir / self.SPEC
        if resume:
            if not spec_path.is_file():
                raise ValueError(f"--resume: {self.dir} holds no study ({self.SPEC} missing)")
            if spec_path.read_text() != spec_text:
                raise ValueError(f"--resume: {spec_path} differs from the spec given; resume "
                                 "the same study or use another --out")
        elif self.parts.exists() and any(self.parts.iterdir()):
            raise ValueError(f"--out {self.dir}: holds results already (use --resume, or another --out)")
        self.parts.mkdir(parents=True, exist_ok=True)
        spec_path.write_text(spec_text)

    def done_runs(self) -> set[int]:
        done: set[int] = set()
        for part in sorted(self.parts.glob("*.parquet")):
            done.update(pq.read_table(part, columns=["run"]).column("run").to_pylist())
        return done

    def write_part(self, rows: list[dict], name: str) -> None:
        if not rows:
            return
        tmp = self.parts / f".{name}.tmp"
        pq.write_table(rows_to_table(rows), tmp)
        os.replace(tmp, self.parts / f"{name}.parquet")  # atomic: a part is whole or absent

    def table(self, controllers: list[str]) -> pa.Table:
        """Every part's rows in one table, sorted by run then the controllers' order."""
        tables = [pq.read_table(p) for p in sorted(self.parts.glob("*.parquet"))]
        if not tables:
            return _EMPTY
        return _sorted(pa.concat_tables(tables, promote_options="default"), controllers)

    def finalize(self, controllers: list[str]) -> pa.Table:
        """Write results.parquet and results.csv and return their table.

        The parts are streamed in name order: a part holds one batch, a contiguous slice of
        the sorted runs to do, and is named by its first run, so name order is run order, and
        at most one row group (65 536 rows) of them is in memory while writing. Few row groups
        also make the table read back in a few chunks, not one per part (one row group per
        part made reading it back cost 59 MB for a 2.3 MB table: docs/benchmarks.md, "Sweep
        scaling"). Parts whose runs overlap (not written by this store) fall back to the sort
        of the whole."""
        parts = sorted(self.parts.glob("*.parquet"))
        if parts and self._stream(parts, controllers):
            return pq.read_table(self.dir / "results.parquet")
        t = self.table(controllers)
        pq.write_table(t, self.dir / "results.parquet")
        pacsv.write_csv(t, self.dir / "results.csv")
        return t

    def _stream(self, parts: list[Path], controllers: list[str]) -> bool:
        """Write the parts in name order, a row group at a time; False (the files left to be
        overwritten) at the first part whose runs do not all come after the previous part's."""
        schema = pa.unify_schemas([pq.read_schema(p) for p in parts], promote_options="default")
        last, group, rows = -1, [], 0
        with pq.ParquetWriter(self.dir / "results.parquet", schema) as pw, \
                pacsv.CSVWriter(self.dir / "results.csv", schema) as cw:
            for k, p in enumerate(parts):
                t = _sorted(_conform(pq.read_table(p), schema), controllers)
                if t.num_rows:
                    runs = t.column("run")
                    if runs[0].as_py() <= last:
                        return False
                    last = runs[-1].as_py()
                group.append(t)
                rows += t.num_rows
                if rows >= _ROW_GROUP or k == len(parts) - 1:
                    t = pa.concat_tables(group)  # one row group: read back as a few chunks, not one per part
                    pw.write_table(t, row_group_size=max(t.num_rows, 1))
                    cw.write_table(t)
                    group, rows = [], 0
        return True

    @staticmethod
    def read(out) -> pa.Table:
        return pq.read_table(Path(out) / "results.parquet")


_ROW_GROUP = 1 << 16  # rows per row group of results.parquet
_EMPTY = pa.table({"run": pa.array([], pa.int64()), "controller": pa.array([], pa.string())})


def _sorted(t: pa.Table, controllers: list[str]) -> pa.Table:
    order = {c: i for i, c in enumerate(controllers)}
    key = pa.array([order.get(c, len(order)) for c in t.column("controller").to_pylist()])
    t = t.append_column("_order", key).sort_by([("run", "ascending"), ("_order", "ascending")])
    return t.drop_columns(["_order"])


def _conform(t: pa.Table, schema: pa.Schema) -> pa.Table:
    """``t`` in ``schema``'s columns and types: a column it lacks is null, a null-typed one cast."""
    cols = [t.column(f.name).cast(f.type) if f.name in t.column_names else pa.nulls(len(t), f.type)
            for f in schema]
    return pa.Table.from_arrays(cols, schema=schema)

