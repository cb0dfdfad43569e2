"""softgrip: modelling, identification, simulation and control of fluid-driven soft grippers.

The heavy lifting is in the C++ core (``softgrip._core``); this package adds the Python
conveniences: numpy in and out, named results, identification, experiments, plotting and the
``softgrip`` command line. Units are SI except pressure, which is in bar.

Main entry points
-----------------
- :class:`Finger`, :func:`simulate`: the PCC model (thesis chapter 4) and open-loop runs.
- :class:`VirtualRig`, :mod:`softgrip.finger.excitation`, :class:`RigLog`: the simulated rig and its logs.
- :func:`identify`, :func:`validate`: parameters with standard errors from rig logs.
- :mod:`softgrip.finger.control`, :mod:`softgrip.finger.references`: PID and adaptive-sliding controllers,
  references, :func:`simulate_closed_loop` (thesis chapter 5).
- ``softgrip reproduce``: every implemented thesis experiment, as a Markdown report.

The subpackages are the domains (docs/architecture.md, "The Python package"): ``finger``,
``tip``, ``hands``, ``rig``, ``study``, ``plot``, ``experiments``, ``commands``, ``tracking``.
A module path from before that split imports through :mod:`softgrip.old_paths`, warning with
the new one.
"""

from . import old_paths
from ._core import Energy, VirtualRig, default_rig_config
from .finger import control, references
from .finger.control import (
    AdaptiveSlidingController,
    ClosedLoopResult,
    IdealRig,
    PidController,
    simulate_closed_loop,
)
from .finger.excitation import Protocol, multisine, ramp, run_on_rig, validation_sine
from .finger.identification import IdentificationResult, identify, load_parameters, save_parameters
from .finger.model import Finger
from .finger.simulate import Trajectory, simulate
from .finger.validation import ValidationResult, validate
from .rig import record
from .rig.dataframe import read_log, to_dataframe
from .rig.log import RigLog, RigLogError
from .rig.record import Record
from .tip import control as cartesian

old_paths.install()

__all__ = [
    "AdaptiveSlidingController",
    "ClosedLoopResult",
    "Energy",
    "Finger",
    "IdealRig",
    "IdentificationResult",
    "PidController",
    "Protocol",
    "Record",
    "RigLog",
    "RigLogError",
    "Trajectory",
    "ValidationResult",
    "VirtualRig",
    "control",
    "default_rig_config",
    "identify",
    "load_parameters",
    "multisine",
    "ramp",
    "read_log",
    "record",
    "references",
    "run_on_rig",
    "save_parameters",
    "simulate",
    "simulate_closed_loop",
    "to_dataframe",
    "validate",
    "validation_sine",
]
__version__ = "0.1.0"
