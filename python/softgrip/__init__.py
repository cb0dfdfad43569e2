"""softgrip: modelling, identification, simulation and control of fluid-driven soft grippers.

The heavy lifting is in the C++ core (``softgrip._core``); this package adds the Python
conveniences: numpy in and out, named results, identification, experiments, plotting and the
``softgrip`` command line. Units are SI except pressure, which is in bar.
"""

from ._core import Energy
from .finger import Finger
from .simulate import Trajectory, simulate

__all__ = ["Energy", "Finger", "Trajectory", "simulate"]
__version__ = "0.1.0"
