"""The views every result that carries a record gets (docs/views.md): a pandas DataFrame and an
MCAP file, both made from the result's record (:meth:`to_record`), never from its own arrays;
and what every simulated run's result takes from its record (:func:`run_fields`)."""

from __future__ import annotations

__all__ = ["RecordViews", "run_fields"]


def run_fields(rec) -> dict:
    """The fields a simulated run's result (a finger's, a fingertip's, a gripper's) has from its
    record alike: time, the true and the measured angles, the commands, the chambers, the
    fault, the controller's signals and name, and the record itself."""
    return dict(t=rec.t, q=rec.flat("q_true"), q_meas=rec.flat("q"), p_cmd=rec.flat("p_cmd"),
                p_chamber=rec.flat("p_chamber"), fault=rec.fault, signals=rec.signals,
                controller=rec.settings.get("controller", ""), record=rec)


class RecordViews:
    """Mixin for a type with ``to_record()`` (by default its ``record`` attribute)."""

    def to_record(self):
        """The run's record (:class:`softgrip.rig.record.Record`)."""
        return self.record

    def to_dataframe(self):
        """The run's record as a DataFrame (:func:`softgrip.rig.dataframe.to_dataframe`)."""
        from .dataframe import to_dataframe

        return to_dataframe(self)

    def write_mcap(self, path):
        """The run's record as MCAP for Foxglove (:func:`softgrip.rig.mcap_log.write_mcap`)."""
        from .dataframe import _as_record
        from .mcap_log import write_mcap

        return write_mcap(_as_record(self), path)
