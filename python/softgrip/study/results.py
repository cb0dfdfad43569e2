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
        tables = [pq.read_table(p) for p in sorted(self.parts.glob("*.parquet"))]
        if not tables:
            return pa.table({"run": pa.array([], pa.int64()), "controller": pa.array([], pa.string())})
        t = pa.concat_tables(tables, promote_options="default")
        order = {c: i for i, c in enumerate(controllers)}
        key = pa.array([order.get(c, len(order)) for c in t.column("controller").to_pylist()])
        t = t.append_column("_order", key).sort_by([("run", "ascending"), ("_order", "ascending")])
        return t.drop_columns(["_order"])

    def finalize(self, controllers: list[str]) -> pa.Table:
        t = self.table(controllers)
        pq.write_table(t, self.dir / "results.parquet")
        pacsv.write_csv(t, self.dir / "results.csv")
        return t

    @staticmethod
    def read(out) -> pa.Table:
        return pq.read_table(Path(out) / "results.parquet")
