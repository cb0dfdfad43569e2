"""One finger: its PCC model (``model.Finger``), open-loop simulation, the excitation protocols,
the flex sensor chain, identification with its standard errors and checks, validation,
compliance, the sensors' calibration, and the bending-angle controllers with their references
and closed loop (thesis chapters 3 to 5).

``softgrip.finger.Finger`` is the model's class, so the package answers to the name the
model's module had.
"""

from .model import Finger

__all__ = ["Finger"]
