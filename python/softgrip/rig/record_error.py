"""The one error of a record or log that cannot be used, saying where: file, line, column."""

from __future__ import annotations

from typing import Optional

__all__ = ["RecordError"]


class RecordError(ValueError):
    """A record (or log) that cannot be used; ``path``, ``line`` and ``column`` say where."""

    def __init__(self, path: str, message: str, line: Optional[int] = None,
                 column: Optional[int] = None, name: Optional[str] = None):
        where = str(path)
        if line is not None:
            where += f":{line}"
            if column is not None:
                where += f":{column}"
        col = f" (column '{name}')" if name is not None else ""
        super().__init__(f"{where}: {message}{col}")
        self.path, self.line, self.column, self.name = str(path), line, column, name
