"""Robustness studies and gain tuning at scale: ``softgrip sweep`` and ``softgrip tune``
(docs/sweep.md). A study spec (TOML) names the controllers, the reference, the duration and
distributions over rig and controller parameters; :func:`sweep` runs it on Dask distributed
(a LocalCluster by default, or the cluster of a given Client) and returns one row per run
and controller.
"""

from .gains import controller_from_gains, load_gains, write_gains
from .results_frame import results_frame
from .runner import local_client, sweep
from .spec import SpecError, Study, load_spec, parse_spec

__all__ = ["sweep", "local_client", "load_spec", "parse_spec", "Study", "SpecError",
           "load_gains", "write_gains", "controller_from_gains", "results_frame"]
