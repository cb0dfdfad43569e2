"""The views every result that carries a record gets (docs/views.md): a pandas DataFrame and an
MCAP file, both made from the result's record (:meth:`to_record`), never from its own arrays."""

from __future__ import annotations

__all__ = ["RecordViews"]


class RecordViews:
    """Mixin for a type with ``to_record()`` (or a ``record`` attribute)."""

    def to_dataframe(self):
        """The run's record as a DataFrame (:func:`softgrip.rig.dataframe.to_dataframe`)."""
        from .dataframe import to_dataframe

        return to_dataframe(self)

    def write_mcap(self, path):
        """The run's record as MCAP for Foxglove (:func:`softgrip.rig.mcap_log.write_mcap`)."""
        from .dataframe import _as_record
        from .mcap_log import write_mcap

        return write_mcap(_as_record(self), path)
